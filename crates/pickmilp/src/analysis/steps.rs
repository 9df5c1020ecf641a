//! Step counts under the per-axis speed bound: the one piece of arithmetic every bound and
//! every constructive plan shares, below all of them.

use glam::DVec3;

use crate::geometry::PROOF_SLACK_M;

/// Slack (in steps) below which a ratio counts as a whole number of steps, so that
/// floating-point noise never raises a bound past a real plan.
const STEP_EPSILON: f64 = 1e-9;

/// Fewest steps to move from `from` to `to` under the per-axis speed bound, exactly: a plan
/// built with this many steps per move keeps the speed bound.
pub fn chebyshev_steps(from: DVec3, to: DVec3, max_speed: DVec3, dt: f64) -> usize {
    steps_for((to - from).abs(), max_speed * dt)
}

/// A lower bound on the steps from `from` to `to` under the per-axis speed bound that every
/// plan a backend can return keeps: the distance is first shortened by [`PROOF_SLACK_M`], so a
/// move that fits in k steps up to a solver's rounding counts as k steps.
pub fn chebyshev_lower_bound(from: DVec3, to: DVec3, max_speed: DVec3, dt: f64) -> usize {
    let distance = ((to - from).abs() - DVec3::splat(PROOF_SLACK_M)).max(DVec3::ZERO);
    steps_for(distance, max_speed * dt)
}

fn steps_for(distance: DVec3, step: DVec3) -> usize {
    let per_axis = distance / step;
    (0..3)
        .map(|a| (per_axis[a] - STEP_EPSILON).ceil().max(0.0) as usize)
        .max()
        .unwrap_or(0)
}
