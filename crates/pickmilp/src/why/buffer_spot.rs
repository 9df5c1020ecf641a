//! Where a buffer zone would fit: the hint a cycle of targets gives when the scene has no zone
//! that fits any delivery of the cycle. A hint, not a proof: the spot is clear of every box of
//! the scene at its start and at its targets, and a gripper fits above it; whether a plan then
//! exists is for the solver to say.

use glam::DVec3;

use crate::geometry::Aabb;
use crate::scene::{grasp_offset_off, Scene};

/// Room (m) the suggested zone leaves around the delivery's footprint on each side.
pub const SPOT_CLEARANCE_M: f64 = 0.01;

/// Grid step (m) of the search over the table.
const SEARCH_STEP_M: f64 = 0.01;

/// A zone on the table for delivery `j` (centre, size) clear of every obstacle, delivery start
/// and target, with room for every gripper in grasp position above; the one nearest to `near`.
/// `None` when the table has no such spot.
pub fn free_spot(scene: &Scene, j: usize, near: DVec3) -> Option<(DVec3, DVec3)> {
    let d = &scene.deliveries[j];
    let ws = &scene.workspace;
    let size = DVec3::new(
        d.size.x + 2.0 * SPOT_CLEARANCE_M,
        d.size.y + 2.0 * SPOT_CLEARANCE_M,
        d.size.z,
    );
    let blocking: Vec<Aabb> = scene
        .obstacles
        .iter()
        .map(|o| o.aabb())
        .chain(scene.deliveries.iter().map(|o| o.start_box()))
        .chain(scene.deliveries.iter().map(|o| o.target_box()))
        .collect();
    let clear = |b: &Aabb| blocking.iter().all(|o| b.penetration_depth(o) <= 0.0);
    let cells = |lo: f64, hi: f64, half: f64| {
        let n = ((hi - lo - 2.0 * half) / SEARCH_STEP_M).floor().max(-1.0) as i64;
        (0..=n).map(move |k| lo + half + k as f64 * SEARCH_STEP_M)
    };
    let z = ws.min.z + 0.5 * size.z;
    let mut best: Option<(f64, DVec3)> = None;
    for x in cells(ws.min.x, ws.max.x, 0.5 * size.x) {
        for y in cells(ws.min.y, ws.max.y, 0.5 * size.y) {
            let center = DVec3::new(x, y, z);
            let zone = Aabb::from_center_size(center, size);
            let resting = center.with_z(ws.min.z + 0.5 * d.size.z);
            let grippers_fit = scene.end_effectors.iter().all(|ee| {
                let grip = Aabb::from_center_size(resting + grasp_offset_off(ee, d), ee.size);
                grip.is_inside(ws.min, ws.max, 0.0) && clear(&grip)
            });
            if !clear(&zone) || !grippers_fit {
                continue;
            }
            let distance = (center - near).truncate().length();
            if best.is_none_or(|(b, _)| distance < b) {
                best = Some((distance, center));
            }
        }
    }
    best.map(|(_, center)| (center, size))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spot_suggested_for_a_swap_is_a_valid_zone_both_boxes_may_use() {
        let mut scene = crate::test_support::scene("swap");
        scene.buffers.clear();
        assert!(!scene.may_regrasp(0));
        let (center, size) =
            free_spot(&scene, 0, scene.deliveries[0].start).expect("the table has room");
        scene.buffers.push(crate::scene::Buffer {
            name: "suggested".into(),
            center,
            size,
        });
        scene.validate().expect("the suggested zone is valid");
        assert!(scene.may_regrasp(0) && scene.may_regrasp(1));
    }
}
