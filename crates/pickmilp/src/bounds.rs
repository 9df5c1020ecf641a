//! Lower bounds on when things can happen, from distances, speed limits and the obstacles.
//!
//! A gripper moves at most `v̄ Δt` per step along each axis, so going from `a` to `b` takes at
//! least `max_axis ceil(|b − a| / (v̄ Δt))` steps (a Chebyshev step count); going around the
//! obstacles takes at least the steps of [`crate::reach`]'s chains through their regions (a
//! wall to lift over adds the climb and the descent). From that: the earliest step a gripper
//! can pick a delivery, the earliest step a delivery can rest on its target, and (one gripper)
//! the earliest completion over every order of the deliveries. The bounds never exclude a
//! plan of the model (each says why in its function): fixing the binaries they rule out keeps
//! every feasible plan, and a bound above the horizon proves the scene infeasible and says by
//! how much.

use glam::DVec3;

use crate::geometry::PROOF_SLACK_M;
use crate::scene::{grasp_offset_off, Scene};

/// Slack (in steps) below which a ratio counts as a whole number of steps, so that
/// floating-point noise never raises a bound past a real plan.
const STEP_EPSILON: f64 = 1e-9;

/// The most deliveries whose orders are all enumerated for the completion bound (7! = 5040).
const MAX_ENUMERATED_DELIVERIES: usize = 7;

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

/// Step bounds of a scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepBounds {
    /// `earliest_grasp[i][j]`: gripper i cannot grasp delivery j before this step.
    pub earliest_grasp: Vec<Vec<usize>>,
    /// `earliest_done[j]`: delivery j cannot rest on its target before this step.
    pub earliest_done: Vec<usize>,
    /// No plan completes before this step.
    pub completion: usize,
    /// With one gripper, an order of the deliveries that attains `completion` in the bound.
    pub best_order: Option<Vec<usize>>,
    /// With one gripper (and few enough deliveries), the step bounds of each leg.
    pub legs: Option<Legs>,
}

/// Lower bounds on the legs of a one-gripper plan (steps).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Legs {
    /// The deliveries that must move.
    pub to_move: Vec<usize>,
    /// `carry[j]`: from the pick of delivery j to its place.
    pub carry: Vec<usize>,
    /// `between[a][b]`: from the place of a to the pick of b, empty.
    pub between: Vec<Vec<usize>>,
}

/// When a delivery can be picked, held and placed (one flag per step) in a plan that completes
/// by a given step.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraspWindow {
    /// The steps it can be picked at.
    pub pick: Vec<bool>,
    /// The steps it can be held at (pick and carry steps).
    pub hold: Vec<bool>,
    /// The steps it can be placed at.
    pub place: Vec<bool>,
}

impl StepBounds {
    /// With one gripper, each delivery's grasp window in plans that complete by `horizon`:
    /// over every order whose legs fit, the steps between the earliest schedule (each leg at
    /// its bound, from the start) and the latest one (each leg at its bound, back from the
    /// horizon). `None` with several grippers, or when no order fits.
    ///
    /// Why no plan of the model is lost: a delivery is grasped at most once, because a grasp
    /// that ends puts ψ to 1 (Eq. 16), ψ never falls again (Eq. 17) and ψ = 1 forbids a grasp
    /// (Eq. 15). One gripper holds one delivery at a time (Eq. 6), so the grasps of the
    /// deliveries that must move follow each other in some order, each from the delivery's
    /// start to its target, every leg at least its bound (grasps of deliveries already on their
    /// targets only add time between them). So each pick lies between the earliest schedule of
    /// its order and the latest one, and so do its carry and place steps.
    pub fn grasp_windows(&self, horizon: usize) -> Option<Vec<GraspWindow>> {
        let legs = self.legs.as_ref()?;
        let n_dlv = self.earliest_done.len();
        let steps = horizon + 1;
        let mut windows: Vec<GraspWindow> = (0..n_dlv)
            .map(|j| {
                let moves = legs.to_move.contains(&j);
                GraspWindow {
                    pick: vec![!moves; steps],
                    hold: vec![!moves; steps],
                    place: vec![!moves; steps],
                }
            })
            .collect();
        let mut any = false;
        let mut order = legs.to_move.clone();
        let n = order.len();
        permutations(&mut order, 0, &mut |o| {
            let (mut pick, mut place) = (vec![0; n], vec![0; n]);
            for k in 0..n {
                pick[k] = if k == 0 {
                    self.earliest_grasp[0][o[0]]
                } else {
                    place[k - 1] + legs.between[o[k - 1]][o[k]]
                };
                place[k] = pick[k] + legs.carry[o[k]];
            }
            if place[n - 1] > horizon {
                return;
            }
            any = true;
            let mut latest_place = horizon;
            for k in (0..n).rev() {
                let latest_pick = latest_place - legs.carry[o[k]];
                let w = &mut windows[o[k]];
                w.pick[pick[k]..=latest_pick].fill(true);
                w.hold[pick[k]..latest_place].fill(true);
                w.place[place[k]..=latest_place].fill(true);
                if k > 0 {
                    latest_place = latest_pick - legs.between[o[k - 1]][o[k]];
                }
            }
        });
        any.then_some(windows)
    }
}

/// Steps the delivery needs between its pick and its place step with gripper `i`: the gripper
/// moves exactly as far as the delivery does, a grasp lasts at least one step, and it goes
/// around the obstacles (`held[j]`, [`crate::reach::held_steps_lower_bound`]).
fn carry_steps(scene: &Scene, held: &[usize], i: usize, j: usize) -> usize {
    let (ee, d) = (&scene.end_effectors[i], &scene.deliveries[j]);
    chebyshev_lower_bound(d.start, d.target, ee.max_speed, scene.planning.dt)
        .max(1)
        .max(held[j])
}

/// The bounds of `scene` (valid scene). `held_chains`: whether the model keeps a held
/// delivery's consecutive positions in a common region of every obstacle pair at every held
/// step (every model but the printed Hard ones, whose links hold at carry steps only; see
/// [`crate::reach::held_steps_lower_bound`]); without it, a carry is bounded by distance alone.
pub fn step_bounds(scene: &Scene, held_chains: bool) -> StepBounds {
    let dt = scene.planning.dt;
    // Only deliveries that every plan must move count (`Delivery::must_move`).
    let must_move = |j: usize| scene.deliveries[j].must_move();
    let held: Vec<usize> = (0..scene.deliveries.len())
        .map(|j| {
            if !must_move(j) || !held_chains {
                0
            } else {
                crate::reach::held_steps_lower_bound(scene, j, scene.steps())
            }
        })
        .collect();
    let earliest_grasp: Vec<Vec<usize>> = scene
        .end_effectors
        .iter()
        .enumerate()
        .map(|(i, ee)| {
            scene
                .deliveries
                .iter()
                .map(|d| {
                    let pick = d.start + grasp_offset_off(ee, d);
                    chebyshev_lower_bound(ee.start, pick, ee.max_speed, dt).max(
                        crate::reach::gripper_steps_lower_bound(
                            scene,
                            i,
                            (ee.start, pick),
                            scene.steps(),
                        ),
                    )
                })
                .collect()
        })
        .collect();
    let earliest_done: Vec<usize> = (0..scene.deliveries.len())
        .map(|j| {
            if !must_move(j) {
                0
            } else {
                (0..scene.end_effectors.len())
                    .map(|i| earliest_grasp[i][j] + carry_steps(scene, &held, i, j))
                    .min()
                    .unwrap_or(0)
            }
        })
        .collect();
    let mut completion = earliest_done.iter().copied().max().unwrap_or(0);
    let mut best_order = None;
    let mut legs = None;
    let to_move: Vec<usize> = (0..scene.deliveries.len())
        .filter(|&j| must_move(j))
        .collect();
    if scene.end_effectors.len() == 1
        && !to_move.is_empty()
        && to_move.len() <= MAX_ENUMERATED_DELIVERIES
    {
        let ee = &scene.end_effectors[0];
        let pick =
            |j: usize| scene.deliveries[j].start + grasp_offset_off(ee, &scene.deliveries[j]);
        let place =
            |j: usize| scene.deliveries[j].target + grasp_offset_off(ee, &scene.deliveries[j]);
        // Empty moves from each place to each pick, around the obstacles.
        let n_dlv = scene.deliveries.len();
        let mut between = vec![vec![0; n_dlv]; n_dlv];
        for &a in &to_move {
            for &b in to_move.iter().filter(|&&b| b != a) {
                between[a][b] = chebyshev_lower_bound(place(a), pick(b), ee.max_speed, dt).max(
                    crate::reach::gripper_steps_lower_bound(
                        scene,
                        0,
                        (place(a), pick(b)),
                        scene.steps(),
                    ),
                );
            }
        }
        let mut order = to_move.clone();
        let mut best = usize::MAX;
        permutations(&mut order, 0, &mut |o| {
            // One gripper grasps one delivery at a time (Eq. 6): grasps follow each other.
            let mut t = earliest_grasp[0][o[0]];
            for (n, &j) in o.iter().enumerate() {
                if n > 0 {
                    t += between[o[n - 1]][j];
                }
                t += carry_steps(scene, &held, 0, j);
            }
            if t < best {
                best = t;
                best_order = Some(o.to_vec());
            }
        });
        completion = completion.max(best);
        legs = Some(Legs {
            carry: (0..n_dlv)
                .map(|j| carry_steps(scene, &held, 0, j))
                .collect(),
            to_move,
            between,
        });
    }
    StepBounds {
        earliest_grasp,
        earliest_done,
        completion,
        best_order,
        legs,
    }
}

/// Calls `visit` with every permutation of `items[k..]` (Heap's recursion on a prefix).
pub(crate) fn permutations(items: &mut Vec<usize>, k: usize, visit: &mut dyn FnMut(&[usize])) {
    if k == items.len() {
        visit(items);
        return;
    }
    for n in k..items.len() {
        items.swap(k, n);
        permutations(items, k + 1, visit);
        items.swap(k, n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::preset;

    #[test]
    fn chebyshev_counts_whole_steps() {
        let v = DVec3::new(0.4, 0.2, 0.2);
        assert_eq!(
            chebyshev_steps(DVec3::ZERO, DVec3::new(0.4, 0.0, 0.0), v, 0.5),
            2
        );
        assert_eq!(
            chebyshev_steps(DVec3::ZERO, DVec3::new(0.41, 0.0, 0.0), v, 0.5),
            3
        );
        assert_eq!(
            chebyshev_steps(DVec3::ZERO, DVec3::new(0.0, 0.0, 0.3), v, 0.5),
            3
        );
        assert_eq!(chebyshev_steps(DVec3::ONE, DVec3::ONE, v, 0.5), 0);
    }

    #[cfg(feature = "highs")]
    #[test]
    fn bounds_never_exceed_the_optimal_completion() {
        use crate::test_support::{plain_optimum, scene};
        for name in [
            "two-deliveries-wall",
            "one-delivery",
            "low-shelf",
            "tall-wall",
        ] {
            let scene = scene(name);
            let optimum = plain_optimum(&scene);
            let b = step_bounds(&scene, true);
            assert!(
                b.completion <= optimum,
                "{name}: bound {} above the optimum {optimum}",
                b.completion
            );
            assert!(b.completion >= 1, "{name}");
        }
    }

    #[test]
    fn at_the_bound_the_windows_pin_each_pick() {
        // Two deliveries over the wall, horizon 16 = the bound: each delivery is picked either
        // first or second, at one step per order.
        let scene = preset("two-deliveries-wall")
            .and_then(Result::ok)
            .expect("preset");
        let b = step_bounds(&scene, true);
        let windows = b.grasp_windows(b.completion).expect("one gripper");
        for w in &windows {
            let picks = w.pick.iter().filter(|&&p| p).count();
            assert!((1..=2).contains(&picks), "{picks} pick steps");
            assert!(w.hold.iter().filter(|&&h| h).count() < b.completion);
        }
        // A longer horizon widens them; one shorter than the bound has none.
        let wide = b.grasp_windows(b.completion + 4).expect("fits");
        assert!(wide[0].pick.iter().filter(|&&p| p).count() > 2);
        assert!(b.grasp_windows(b.completion - 1).is_none());
    }

    #[cfg(feature = "highs")]
    #[test]
    fn the_obstacles_make_the_bound_tight_over_a_wall() {
        // Distance over speed alone says 12 for the default scene; lifting each delivery over
        // the wall and the gripper back over it makes the bound the optimum.
        let scene = crate::test_support::scene("two-deliveries-wall");
        let optimum = crate::test_support::plain_optimum(&scene);
        assert_eq!(step_bounds(&scene, true).completion, optimum);
        let mut open = scene.clone();
        open.obstacles.clear();
        assert!(
            step_bounds(&open, true).completion < optimum,
            "the wall is what costs"
        );
    }
}
