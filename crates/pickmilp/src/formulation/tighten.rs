//! The fast mode's bounds in the model: columns that no plan can use fixed to 0, and each
//! gripper's position at step t bounded by where it can be. Every fixing is a proof that no plan
//! of the model is lost, said at each one; the differential harness tests them
//! (the differential harness, `pickmilp_harness::differential`).

use glam::DVec3;

use super::Builder;

/// Fixes what the step bounds rule out (with one gripper, picks, grasps and places outside
/// their windows, [`crate::analysis::bounds::StepBounds::grasp_windows`]) and bounds each gripper's
/// position at step t by the box it can reach from its start in t steps.
pub(super) fn tighten(b: &mut Builder<'_>) {
    let bounds = crate::analysis::bounds::step_bounds(b.scene, b.options.ties_held_deliveries());
    let dt = b.scene.planning.dt;
    for (i, ee) in b.scene.end_effectors.iter().enumerate() {
        for t in 1..=b.steps {
            // Eq. (4) with |v| ≤ v̄: t steps move at most v̄ Δt t, widened by the proof slack
            // so that a solver's rounding of the speeds is never cut off.
            let reach = ee.max_speed * dt * t as f64 + DVec3::splat(crate::geometry::PROOF_SLACK_M);
            for a in 0..3 {
                let col = &mut b.milp.columns[b.vars.p_ee[i][t][a]];
                col.lower = col.lower.max(ee.start[a] - reach[a]);
                col.upper = col.upper.min(ee.start[a] + reach[a]);
            }
        }
        // Exact: a grasp puts gripper i at the pick position (Eq. 11), which it cannot reach
        // before `earliest_grasp` (a lower bound on its steps from its start, around the
        // obstacles, erring towards "reachable" by the proof slack).
        for j in 0..b.scene.deliveries.len() {
            for t in 0..bounds.earliest_grasp[i][j].min(b.steps + 1) {
                b.milp.columns[b.vars.grasp[i][j][t]].upper = 0.0;
            }
        }
    }
    // Exact: ψ = 1 puts a delivery that must move on its target (Eq. 14), which takes a
    // grasp and a carry at least (Eqs. 13, 16); a delivery within the slack of its target is
    // left free.
    for j in 0..b.scene.deliveries.len() {
        for t in 0..bounds.earliest_done[j].min(b.steps) {
            b.milp.columns[b.vars.at_target[j][t]].upper = 0.0;
        }
    }
    // Exact: C_t = 1 needs every ψ_t = 1 (Eq. 26), so not before the latest earliest_done, nor
    // before the best share of the deliveries among the grippers ends, each gripper's grasps
    // following each other (Eq. 6).
    for t in 0..bounds.completion.min(b.steps + 1) {
        b.milp.columns[b.vars.complete[t]].upper = 0.0;
    }
    // Exact: see `StepBounds::grasp_windows` (each delivery is grasped at most once and by one
    // gripper, Eqs. 11–17, and each gripper's grasps follow each other, every leg at least its
    // bound).
    // With buffer zones, the windows of `analysis::regrasp` (over every sequence of grasps
    // through the zones, one gripper).
    let held_chains = b.options.ties_held_deliveries();
    let windows = bounds
        .grasp_windows(b.steps)
        .or_else(|| crate::analysis::schedule::regrasp_windows(b.scene, b.steps, held_chains));
    if let Some(windows) = windows {
        for (i, per_gripper) in windows.iter().enumerate() {
            for (j, w) in per_gripper.iter().enumerate() {
                for t in 0..=b.steps {
                    for (allowed, col) in [
                        (w.pick[t], b.vars.pick[i][j][t]),
                        (w.hold[t], b.vars.grasp[i][j][t]),
                        (w.place[t], b.vars.place[i][j][t]),
                    ] {
                        if !allowed {
                            b.milp.columns[col].upper = 0.0;
                        }
                    }
                }
            }
        }
    }
}
