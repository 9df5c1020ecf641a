//! Step bounds for deliveries that may be set down in a buffer zone and grasped again
//! ([`Scene::may_regrasp`]), where the one-grasp legs of [`super::bounds`] do not hold. Each is a
//! proof for every plan of the model (and so is tested by the differential harness):
//! - the first grasp of a delivery is at its start (it rests until grasped, Eq. 13), and any
//!   later one in a zone it fits: no gripper grasps it before it can reach one of them;
//! - its grasps together carry it from its start to its target, every step moving it at most as
//!   far as the fastest gripper moves (the margin of the pick step is given back at the release),
//!   after its first grasp;
//! - with one gripper, the grasps follow each other (Eq. 6), each from where the delivery rests
//!   to its target or into a zone (Eq. 16 with the set-down term), and a delivery that has not
//!   been grasped yet still rests at its start, where nothing may be placed onto it (its pairs
//!   hold at the release step in every model but the printed Hard ones): a dynamic programme
//!   over which delivery rests where gives the least completion over every such sequence, each
//!   leg at its distance bound (zones as boxes: the spot inside is free).

use std::collections::HashMap;

use glam::DVec3;

use super::steps::chebyshev_lower_bound;
use crate::geometry::PROOF_SLACK_M;
use crate::scene::{grasp_offset_off, Scene};

/// The most deliveries and zones the dynamic programme enumerates (6^5 resting states).
const MAX_DP_DELIVERIES: usize = 5;
/// See [`MAX_DP_DELIVERIES`].
const MAX_DP_ZONES: usize = 4;

/// Where a delivery rests, as the programme tracks it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Rest {
    /// Not grasped yet: at its start.
    Start,
    /// Set down in zone k (somewhere on its floor).
    Zone(usize),
    /// On its target for good.
    Done,
}

/// Where every delivery rests, and where the gripper let go last (`None`: it has not yet;
/// else the delivery and its rest then).
type State = (Vec<Rest>, Option<(usize, Rest)>);

/// A grasp that can follow: delivery `j` from its rest `from` to `goal`.
#[derive(Clone, Copy, Debug)]
struct Move {
    j: usize,
    from: Rest,
    goal: Rest,
}

/// Where a depth-first walk over sequences stands: every delivery's rest, the last release
/// (as in [`State`]) and its step.
struct Stage {
    rests: Vec<Rest>,
    last: Option<(usize, Rest)>,
    t: usize,
}

/// A box of centres (min, max); a point has min = max.
type Spot = (DVec3, DVec3);

/// Steps at least between any centre of `a` and any of `b` at `speed`: the per-axis gap.
fn spot_steps(a: Spot, b: Spot, speed: DVec3, dt: f64) -> usize {
    let gap = (b.0 - a.1).max(a.0 - b.1).max(DVec3::ZERO);
    chebyshev_lower_bound(DVec3::ZERO, gap, speed, dt)
}

fn point(p: DVec3) -> Spot {
    (p, p)
}

/// Where delivery `j` rests at `rest` (a zone: its set-down range).
fn spot_of(scene: &Scene, j: usize, rest: Rest) -> Option<Spot> {
    let d = &scene.deliveries[j];
    match rest {
        Rest::Start => Some(point(d.start)),
        Rest::Done => Some(point(d.target)),
        Rest::Zone(k) => scene.buffers[k].set_down_range(d, &scene.workspace),
    }
}

/// The fastest speed of any gripper, per axis.
fn fastest(scene: &Scene) -> DVec3 {
    scene
        .end_effectors
        .iter()
        .fold(DVec3::ZERO, |s, e| s.max(e.max_speed))
}

/// `earliest_grasp[i][j]` for a delivery that may be grasped again: the least steps from
/// gripper i's start to a grasp position over its start (`at_start`, the one-grasp bound) or
/// over any zone it fits.
pub fn earliest_grasp(scene: &Scene, i: usize, j: usize, at_start: usize) -> usize {
    let (ee, d) = (&scene.end_effectors[i], &scene.deliveries[j]);
    let off = grasp_offset_off(ee, d);
    scene
        .buffers_for(j)
        .into_iter()
        .filter_map(|k| spot_of(scene, j, Rest::Zone(k)))
        .map(|(lo, hi)| {
            spot_steps(
                point(ee.start),
                (lo + off, hi + off),
                ee.max_speed,
                scene.planning.dt,
            )
        })
        .fold(at_start, usize::min)
}

/// `earliest_done[j]` for a delivery that may be grasped again: its first grasp (at its
/// start, no earlier than `first_grasp_at_start`, the least over the grippers) plus the steps
/// its grasps need to carry it to its target at the fastest gripper's speed.
pub fn earliest_done(scene: &Scene, j: usize, first_grasp_at_start: usize) -> usize {
    let d = &scene.deliveries[j];
    let carry = chebyshev_lower_bound(d.start, d.target, fastest(scene), scene.planning.dt).max(1);
    first_grasp_at_start + carry
}

/// Where the gripper is after the last release (`None`: at its start) and the grasp `next`:
/// the steps of the empty move to the pick and of the carry to the release, at their distance
/// bounds. `None` when a rest has no spot.
fn leg_steps(scene: &Scene, last: Option<(usize, Rest)>, next: Move) -> Option<(usize, usize)> {
    let Move { j, from, goal } = next;
    let ee = &scene.end_effectors[0];
    let dt = scene.planning.dt;
    let over = |m: usize, rest: Rest| -> Option<Spot> {
        let off = grasp_offset_off(ee, &scene.deliveries[m]);
        spot_of(scene, m, rest).map(|(lo, hi)| (lo + off, hi + off))
    };
    let at = match last {
        None => point(ee.start),
        Some((m, rest)) => over(m, rest)?,
    };
    let (pick, release) = (over(j, from)?, over(j, goal)?);
    let empty = spot_steps(at, pick, ee.max_speed, dt);
    let carry = spot_steps(pick, release, ee.max_speed, dt).max(1);
    Some((empty, carry))
}

/// The grasps that can follow in state `rests`: a delivery not yet grasped to its target or
/// into a zone it fits, one in a zone to its target; never onto a target a delivery not
/// grasped yet stands on.
fn next_grasps(scene: &Scene, rests: &[Rest], to_move: &[usize]) -> Vec<Move> {
    let mut out = Vec::new();
    for &j in to_move {
        let from = rests[j];
        if from == Rest::Done {
            continue;
        }
        if !blocked(scene, rests, j) {
            out.push(Move {
                j,
                from,
                goal: Rest::Done,
            });
        }
        if from == Rest::Start && scene.may_regrasp(j) {
            out.extend(scene.buffers_for(j).into_iter().map(|k| Move {
                j,
                from,
                goal: Rest::Zone(k),
            }));
        }
    }
    out
}

/// Whether the programme applies: one gripper, at most two grasps per delivery, nothing placed
/// onto a resting delivery (`held_chains`), few enough deliveries and zones.
fn applies(scene: &Scene, to_move: &[usize], held_chains: bool) -> bool {
    scene.end_effectors.len() == 1
        && scene.planning.max_grasps <= 2
        && held_chains
        && to_move.len() <= MAX_DP_DELIVERIES
        && scene.buffers.len() <= MAX_DP_ZONES
}

/// The resting state before any grasp: the deliveries to move at their starts.
fn initial(scene: &Scene, to_move: &[usize]) -> Vec<Rest> {
    (0..scene.deliveries.len())
        .map(|j| {
            if to_move.contains(&j) {
                Rest::Start
            } else {
                Rest::Done
            }
        })
        .collect()
}

/// With one gripper (and `held_chains`: nothing can be placed onto a resting delivery), the
/// least completion step over every sequence of grasps that moves the deliveries `to_move` to
/// their targets, each at most twice (`planning.max_grasps` ≤ 2), through the zones. `None`
/// where it does not apply (several grippers, more grasps, too many deliveries or zones) or
/// when no sequence exists (which proves nothing here; the cheap checks say why).
pub fn one_gripper_completion(
    scene: &Scene,
    to_move: &[usize],
    held_chains: bool,
) -> Option<usize> {
    if !applies(scene, to_move, held_chains) {
        return None;
    }
    // (rests, the last release) → least step.
    let mut layer: HashMap<State, usize> = HashMap::new();
    layer.insert((initial(scene, to_move), None), 0);
    let mut best: Option<usize> = None;
    // Every grasp moves one delivery one stage on (start → zone → target, or start → target),
    // so there are at most 2 |to_move| layers.
    for _ in 0..2 * to_move.len() {
        let mut next: HashMap<State, usize> = HashMap::new();
        for ((rests, last), &t) in &layer {
            for grasp in next_grasps(scene, rests, to_move) {
                let Some((empty, carry)) = leg_steps(scene, *last, grasp) else {
                    continue;
                };
                let Move { j, goal, .. } = grasp;
                let end = t + empty + carry;
                let mut after = rests.clone();
                after[j] = goal;
                if after.iter().all(|r| *r == Rest::Done) {
                    best = Some(best.map_or(end, |b| b.min(end)));
                }
                let entry = next.entry((after, Some((j, goal)))).or_insert(usize::MAX);
                *entry = (*entry).min(end);
            }
        }
        if next.is_empty() {
            break;
        }
        layer = next;
    }
    best
}

/// With one gripper, calls `visit` with every sequence of grasps of [`one_gripper_completion`]
/// whose legs, at their bounds, end by `horizon` (a grasp at its earliest each), until it
/// returns false. Every plan that completes by the horizon has its grasps of the deliveries
/// that must move in one of them (a grasp of a delivery already on its target only adds
/// time). `None` where the programme does not apply or there is nothing to move; `Some(false)`
/// when `visit` stopped it.
pub fn for_each_sequence(
    scene: &Scene,
    horizon: usize,
    held_chains: bool,
    visit: &mut dyn FnMut(&[Grasp]) -> bool,
) -> Option<bool> {
    let to_move = scene.deliveries_that_must_move();
    if to_move.is_empty() || !applies(scene, &to_move, held_chains) {
        return None;
    }
    let mut stack: Vec<Grasp> = Vec::new();
    Some(enumerate(
        scene,
        &to_move,
        horizon,
        Stage {
            rests: initial(scene, &to_move),
            last: None,
            t: 0,
        },
        &mut stack,
        visit,
    ))
}

/// One grasp of a sequence at its earliest: the delivery, its pick and release steps, and the
/// steps of its empty move and carry.
#[derive(Clone, Copy, Debug)]
pub struct Grasp {
    /// The delivery.
    pub j: usize,
    /// Where the grasp ends: `None` on the target, else in this zone.
    pub zone: Option<usize>,
    /// Its pick step at the earliest.
    pub pick: usize,
    /// Its release step at the earliest.
    pub release: usize,
    /// Steps of the empty move before the pick, at least.
    pub empty: usize,
    /// Steps from the pick to the release, at least.
    pub carry: usize,
}

/// Depth-first over the sequences from `stage` whose earliest schedule ends by `horizon`;
/// `visit` gets each complete one and returns false to stop. Returns false when stopped.
fn enumerate(
    scene: &Scene,
    to_move: &[usize],
    horizon: usize,
    stage: Stage,
    stack: &mut Vec<Grasp>,
    visit: &mut dyn FnMut(&[Grasp]) -> bool,
) -> bool {
    let Stage { rests, last, t } = stage;
    if rests.iter().all(|r| *r == Rest::Done) {
        return visit(stack);
    }
    for next in next_grasps(scene, &rests, to_move) {
        let Some((empty, carry)) = leg_steps(scene, last, next) else {
            continue;
        };
        let Move { j, goal, .. } = next;
        let (pick, release) = (t + empty, t + empty + carry);
        if release > horizon {
            continue;
        }
        let mut after = rests.clone();
        after[j] = goal;
        stack.push(Grasp {
            j,
            zone: match goal {
                Rest::Zone(k) => Some(k),
                _ => None,
            },
            pick,
            release,
            empty,
            carry,
        });
        let go_on = enumerate(
            scene,
            to_move,
            horizon,
            Stage {
                rests: after,
                last: Some((j, goal)),
                t: release,
            },
            stack,
            visit,
        );
        stack.pop();
        if !go_on {
            return false;
        }
    }
    true
}

/// Whether delivery `j`'s target is certainly occupied: a delivery not grasped yet stands
/// on it at its start (deeper than the proof slack).
fn blocked(scene: &Scene, rests: &[Rest], j: usize) -> bool {
    let target = scene.deliveries[j].target_box();
    rests.iter().enumerate().any(|(m, r)| {
        m != j
            && *r == Rest::Start
            && target.penetration_depth(&scene.deliveries[m].start_box()) > PROOF_SLACK_M
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_swap_needs_the_detour_through_the_zone() {
        let scene = crate::scene::presets::preset("swap")
            .expect("bundled")
            .expect("valid");
        let to_move = scene.deliveries_to_move();
        let with_zone = one_gripper_completion(&scene, &to_move, true).expect("applies");
        // A straight to B's start and B straight back is the one-grasp bound; the zone's
        // detour (and a second pick) make it longer.
        let mut direct = scene.clone();
        direct.deliveries[1].start.y += 0.2; // B off A's target: no cycle
        let without_cycle = one_gripper_completion(&direct, &to_move, true).expect("applies");
        assert!(with_zone > without_cycle, "{with_zone} vs {without_cycle}");
        assert!(with_zone <= 12, "the optimum completes at 12: {with_zone}");
        // No zone, no sequence: nothing to bound.
        let mut no_zone = scene.clone();
        no_zone.buffers.clear();
        assert_eq!(one_gripper_completion(&no_zone, &to_move, true), None);
    }
}
