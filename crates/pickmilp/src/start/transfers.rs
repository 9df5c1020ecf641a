//! The sequences of grasps the constructive plans try: each order of the deliveries straight to
//! their targets, and, with buffer zones, each order whose first delivery is first set down in
//! a zone it fits and taken to its target after the others (how a swap or a ring of targets
//! gets a start). A set-down spot is the zone's centre, or the point of the zone nearest to the
//! delivery's start or its target (the fastest plans want a short detour).

use glam::DVec3;

use crate::plan::Action;
use crate::scene::Scene;

/// One grasp of a constructive plan: delivery `j` from where it rests to the centre `to`,
/// released there with `release` (a place on the target, or a set-down in a buffer zone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transfer {
    /// The delivery.
    pub j: usize,
    /// Its centre at the release.
    pub to: DVec3,
    /// `Place` (on its target) or `SetDown` (in a zone).
    pub release: Action,
}

/// The transfers of one order, every delivery straight to its target.
pub fn direct(scene: &Scene, order: &[usize]) -> Vec<Transfer> {
    order
        .iter()
        .map(|&j| Transfer {
            j,
            to: scene.deliveries[j].target,
            release: Action::Place,
        })
        .collect()
}

/// The set-down spots tried for delivery `j` in the zones it fits.
fn spots(scene: &Scene, j: usize) -> Vec<DVec3> {
    let d = &scene.deliveries[j];
    let mut out: Vec<DVec3> = Vec::new();
    for k in scene.buffers_for(j) {
        let Some((lo, hi)) = scene.buffers[k].set_down_range(d, &scene.workspace) else {
            continue;
        };
        for spot in [
            0.5 * (lo + hi),
            d.start.clamp(lo, hi),
            d.target.clamp(lo, hi),
        ] {
            if !out.contains(&spot) {
                out.push(spot);
            }
        }
    }
    out
}

/// Every sequence tried for `orders`: each order direct, and each order with its first
/// delivery parked first at each of its spots (when it may be grasped again).
pub fn candidates(scene: &Scene, orders: &[Vec<usize>]) -> Vec<Vec<Transfer>> {
    let mut out = Vec::new();
    for order in orders {
        out.push(direct(scene, order));
        let Some(&first) = order.first() else {
            continue;
        };
        if !scene.may_regrasp(first) {
            continue;
        }
        for spot in spots(scene, first) {
            let mut transfers = vec![Transfer {
                j: first,
                to: spot,
                release: Action::SetDown,
            }];
            transfers.extend(direct(scene, &order[1..]));
            transfers.extend(direct(scene, &[first]));
            out.push(transfers);
        }
    }
    out
}
