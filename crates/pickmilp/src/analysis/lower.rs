//! A lower bound on the objective of every plan of a scene, for any number of deliveries: the
//! honest bound beside a plan found without a proof of optimality (the large-table planner's),
//! from which the status says how far from the best the plan can be.
//!
//! J_time (Eq. 28) is the completion step over N + 1, so the step bounds' completion bounds it.
//! J_dist (Eq. 29) weighs each step's move by `w_t` ≥ the least weight: a delivery moves from
//! its start to its target only while held, and its gripper moves with it, so that gripper
//! travels at least the L1 distance between its pick and place positions; before the pick it
//! came empty from its own start or from another delivery's place. The bound ignores the
//! obstacles (detours only add), J_route (Eq. 33, never negative) and the grippers' waits;
//! with buffer zones it counts the carries alone.

use glam::DVec3;

use crate::analysis::bounds::StepBounds;
use crate::scene::{grasp_offset_off, Scene};

/// A lower bound on J_time + J_dist (+ J_route) of every plan of `scene` whose completion the
/// step bounds `bounds` bound (those of `scene` in the model planned).
pub fn objective_lower_bound(scene: &Scene, bounds: &StepBounds) -> f64 {
    completing_from(scene, bounds.completion)
}

/// A lower bound on J_time + J_dist (+ J_route) of every plan of `scene` that completes at step
/// `completion` or later: J_time there (Eq. 28) plus [`distance_lower_bound`].
pub fn completing_from(scene: &Scene, completion: usize) -> f64 {
    completion as f64 / (scene.steps() + 1) as f64 + distance_lower_bound(scene)
}

/// A lower bound on J_dist: the least weight times the L1 distance each delivery that must move
/// is carried, plus the least empty approach to its pick, over every gripper, over Δt.
pub fn distance_lower_bound(scene: &Scene) -> f64 {
    let n = scene.steps();
    let least_weight = scene
        .distance_weight(0)
        .min(scene.distance_weight(n.saturating_sub(1)));
    let l1 = |a: DVec3, b: DVec3| (b - a).abs().element_sum();
    let to_move = scene.deliveries_that_must_move();
    let travel: f64 = to_move
        .iter()
        .map(|&j| {
            let d = &scene.deliveries[j];
            scene
                .end_effectors
                .iter()
                .map(|ee| {
                    let off = grasp_offset_off(ee, d);
                    let pick = d.start + off;
                    let carried = l1(d.start, d.target);
                    // Where its gripper was before: its start or another delivery's place (with
                    // buffer zones also a set-down spot, which this does not bound).
                    if scene.has_regrasps() {
                        return carried;
                    }
                    let approach = to_move
                        .iter()
                        .filter(|&&a| a != j)
                        .map(|&a| {
                            l1(
                                scene.deliveries[a].target
                                    + grasp_offset_off(ee, &scene.deliveries[a]),
                                pick,
                            )
                        })
                        .fold(l1(ee.start, pick), f64::min);
                    carried + approach
                })
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    if travel.is_finite() {
        least_weight * travel / scene.planning.dt
    } else {
        0.0
    }
}
