//! Lower bounds on when things can happen, from distances, speed limits and the obstacles.
//!
//! A gripper moves at most `v̄ Δt` per step along each axis, so going from `a` to `b` takes at
//! least `max_axis ceil(|b − a| / (v̄ Δt))` steps (a Chebyshev step count); going around the
//! obstacles takes at least the steps of `crate::analysis::reach`'s chains through their regions (a
//! wall to lift over adds the climb and the descent). From that: the earliest step a gripper
//! can pick a delivery, the earliest step a delivery can rest on its target, and (one gripper)
//! the earliest completion over every order of the deliveries. The bounds never exclude a
//! plan of the model (each says why in its function): fixing the binaries they rule out keeps
//! every feasible plan, and a bound above the horizon proves the scene infeasible and says by
//! how much.

use glam::DVec3;

use crate::scene::{grasp_offset_off, Scene};

pub use super::steps::{chebyshev_lower_bound, chebyshev_steps};

/// The most deliveries to move for which every assignment to the grippers and every order is
/// considered (the subsets are enumerated: 2^12 per gripper); past it only distances bound.
const MAX_SCHEDULED_DELIVERIES: usize = 12;

/// Step bounds of a scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepBounds {
    /// `earliest_grasp[i][j]`: gripper i cannot grasp delivery j before this step.
    pub earliest_grasp: Vec<Vec<usize>>,
    /// `earliest_done[j]`: delivery j cannot rest on its target before this step.
    pub earliest_done: Vec<usize>,
    /// No plan completes before this step.
    pub completion: usize,
    /// An assignment of the deliveries to the grippers, each with its order, that attains
    /// `completion` in the bound (with one gripper: the best order); `None` when the
    /// deliveries were too many to schedule.
    pub best_assignment: Option<Vec<Vec<usize>>>,
    /// The step bounds of each gripper's legs (when the deliveries were few enough).
    pub legs: Option<Vec<Legs>>,
}

/// Lower bounds on the legs of one gripper's part of a plan (steps).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Legs {
    /// The deliveries that must move (the same for every gripper).
    pub to_move: Vec<usize>,
    /// `first[j]`: from the start to the pick of delivery j (`earliest_grasp` of this gripper).
    pub first: Vec<usize>,
    /// `carry[j]`: from the pick of delivery j to its place.
    pub carry: Vec<usize>,
    /// `between[a][b]`: from the place of a to the pick of b, empty.
    pub between: Vec<Vec<usize>>,
}

impl Legs {
    /// The step at which this gripper places the last of `order`, every leg at its bound
    /// (0 for no delivery).
    pub fn sequence_end(&self, order: &[usize]) -> usize {
        let mut t = 0;
        for (n, &j) in order.iter().enumerate() {
            t += if n == 0 {
                self.first[j]
            } else {
                self.between[order[n - 1]][j]
            };
            t += self.carry[j];
        }
        t
    }
}

/// Steps the delivery needs between its pick and its place step with gripper `i`: the gripper
/// moves exactly as far as the delivery does, a grasp lasts at least one step, and it goes
/// around the obstacles (`held[j]`, [`super::reach::held_steps_lower_bound`]).
fn carry_steps(scene: &Scene, held: &[usize], i: usize, j: usize) -> usize {
    let (ee, d) = (&scene.end_effectors[i], &scene.deliveries[j]);
    chebyshev_lower_bound(d.start, d.target, ee.max_speed, scene.planning.dt)
        .max(1)
        .max(held[j])
}

/// The bounds of `scene` (valid scene). `held_chains`: whether the model keeps a held
/// delivery's consecutive positions in a common region of every obstacle pair at every held
/// step (every model but the printed Hard ones, whose links hold at carry steps only; see
/// `super::reach::held_steps_lower_bound`); without it, a carry is bounded by distance alone.
pub fn step_bounds(scene: &Scene, held_chains: bool) -> StepBounds {
    let dt = scene.planning.dt;
    // Only deliveries that every plan must move count (`Delivery::must_move`).
    let must_move = |j: usize| scene.deliveries[j].must_move();
    let held = held_steps(scene, held_chains);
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
                        super::reach::gripper_steps_lower_bound(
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
    // A delivery that may be set down in a buffer zone and grasped again (`may_regrasp`) can
    // be picked wherever it was set down and carried in several legs: the one-grasp bounds do
    // not hold for it, and it gets those of `regrasp` instead; no schedule is built for a
    // scene that has one.
    let first_at_start = |j: usize| {
        (0..scene.end_effectors.len())
            .map(|i| earliest_grasp[i][j])
            .min()
            .unwrap_or(0)
    };
    let earliest_done: Vec<usize> = (0..scene.deliveries.len())
        .map(|j| {
            if !must_move(j) {
                0
            } else if scene.may_regrasp(j) {
                super::regrasp::earliest_done(scene, j, first_at_start(j))
            } else {
                (0..scene.end_effectors.len())
                    .map(|i| earliest_grasp[i][j] + carry_steps(scene, &held, i, j))
                    .min()
                    .unwrap_or(0)
            }
        })
        .collect();
    let earliest_grasp: Vec<Vec<usize>> = earliest_grasp
        .iter()
        .enumerate()
        .map(|(i, per_delivery)| {
            per_delivery
                .iter()
                .enumerate()
                .map(|(j, &t)| {
                    if scene.may_regrasp(j) {
                        super::regrasp::earliest_grasp(scene, i, j, t)
                    } else {
                        t
                    }
                })
                .collect()
        })
        .collect();
    let mut bounds = StepBounds {
        completion: earliest_done.iter().copied().max().unwrap_or(0),
        earliest_grasp,
        earliest_done,
        best_assignment: None,
        legs: None,
    };
    let to_move = scene.deliveries_that_must_move();
    if scene.has_regrasps() {
        if let Some(c) = super::regrasp::one_gripper_completion(scene, &to_move, held_chains) {
            bounds.completion = bounds.completion.max(c);
        }
    }
    if to_move.len() > MAX_SCHEDULED_DELIVERIES && !scene.has_regrasps() {
        let legs: Vec<Legs> = (0..scene.end_effectors.len())
            .map(|i| gripper_legs(scene, &held, &bounds.earliest_grasp[i], i, &to_move))
            .collect();
        bounds.completion = bounds.completion.max(relaxed_completion(&legs));
    }
    if !to_move.is_empty() && to_move.len() <= MAX_SCHEDULED_DELIVERIES && !scene.has_regrasps() {
        let legs: Vec<Legs> = (0..scene.end_effectors.len())
            .map(|i| gripper_legs(scene, &held, &bounds.earliest_grasp[i], i, &to_move))
            .collect();
        let subsets: Vec<SubsetBounds> = legs.iter().map(SubsetBounds::new).collect();
        let full = (1usize << to_move.len()) - 1;
        let everyone: Vec<usize> = (0..legs.len()).collect();
        let splits = Splits::new(&subsets, &everyone, full + 1);
        // Every gripper's grasps follow each other (Eq. 6), each delivery is grasped once and
        // by one gripper (see `grasp_windows`): the best split's latest end bounds completion.
        bounds.completion = bounds.completion.max(splits.best(full));
        let mut assignment = vec![Vec::new(); legs.len()];
        let mut mask = full;
        for g in (0..legs.len()).rev() {
            let part = splits.part[g][mask];
            assignment[g] = subsets[g].order[part].clone();
            mask &= !part;
        }
        bounds.best_assignment = Some(assignment);
        bounds.legs = Some(legs);
    }
    bounds
}

/// A bound on completion for any number of deliveries (no regrasps), where the orders are too
/// many to enumerate. A gripper's end is the sum of its legs (Eq. 6: one grasp at a time):
/// for each delivery it moves, the empty leg from its predecessor (the gripper's start or the
/// delivery it placed before) and the carry. So the grippers' sequences together give every
/// delivery one predecessor, each start and each delivery used at most once: an assignment
/// ([`super::assignment`]), whose least cost (each leg at the cheapest gripper's bound) the
/// grippers' ends add up to at least; the latest end is at least that shared evenly.
pub(crate) fn relaxed_completion(legs: &[Legs]) -> usize {
    let Some(to_move) = legs.first().map(|l| &l.to_move) else {
        return 0;
    };
    let (g, n) = (legs.len(), to_move.len());
    // Rows: the grippers' starts, then the deliveries as predecessors; columns: the deliveries
    // as successors, then one end per gripper (a sequence's last delivery, or none).
    let mut cost = vec![vec![Some(0u64); n + g]; g + n];
    for (col, &b) in to_move.iter().enumerate() {
        for (i, l) in legs.iter().enumerate() {
            cost[i][col] = Some((l.first[b] + l.carry[b]) as u64);
        }
        for (row, &a) in to_move.iter().enumerate() {
            cost[g + row][col] = (a != b).then(|| {
                legs.iter()
                    .map(|l| (l.between[a][b] + l.carry[b]) as u64)
                    .min()
                    .unwrap_or(0)
            });
        }
    }
    let total = super::assignment::least_assignment(&cost).unwrap_or(0) as usize;
    total.div_ceil(g)
}

/// The legs of every gripper among the deliveries that must move, for any number of them (the
/// large-table planner orders the deliveries by them); `None` with buffer zones, whose
/// deliveries may be carried in several legs.
pub fn all_legs(scene: &Scene, bounds: &StepBounds, held_chains: bool) -> Option<Vec<Legs>> {
    if scene.has_regrasps() {
        return None;
    }
    let held = held_steps(scene, held_chains);
    let to_move = scene.deliveries_that_must_move();
    Some(
        (0..scene.end_effectors.len())
            .map(|i| gripper_legs(scene, &held, &bounds.earliest_grasp[i], i, &to_move))
            .collect(),
    )
}

/// `held[j]`: the least steps delivery j is held, around the obstacles (0 for one that need
/// not move, or without `held_chains`).
fn held_steps(scene: &Scene, held_chains: bool) -> Vec<usize> {
    (0..scene.deliveries.len())
        .map(|j| {
            if !scene.deliveries[j].must_move() || !held_chains {
                0
            } else {
                super::reach::held_steps_lower_bound(scene, j, scene.steps())
            }
        })
        .collect()
}

/// The legs of gripper `i` among the deliveries `to_move`.
fn gripper_legs(
    scene: &Scene,
    held: &[usize],
    first: &[usize],
    i: usize,
    to_move: &[usize],
) -> Legs {
    let ee = &scene.end_effectors[i];
    let dt = scene.planning.dt;
    let at = |j: usize, p: DVec3| p + grasp_offset_off(ee, &scene.deliveries[j]);
    let n_dlv = scene.deliveries.len();
    // Empty moves from each place to each pick, around the obstacles.
    let mut between = vec![vec![0; n_dlv]; n_dlv];
    for &a in to_move {
        for &b in to_move.iter().filter(|&&b| b != a) {
            let (from, to) = (
                at(a, scene.deliveries[a].target),
                at(b, scene.deliveries[b].start),
            );
            between[a][b] = chebyshev_lower_bound(from, to, ee.max_speed, dt).max(
                super::reach::gripper_steps_lower_bound(scene, i, (from, to), scene.steps()),
            );
        }
    }
    Legs {
        to_move: to_move.to_vec(),
        first: first.to_vec(),
        carry: (0..n_dlv).map(|j| carry_steps(scene, held, i, j)).collect(),
        between,
    }
}

/// For one gripper, the least step at which it can have done each subset of the deliveries to
/// move (indexed by a bitmask over `to_move`), with the order that attains it.
pub(crate) struct SubsetBounds {
    /// `end[mask]`: the least sequence end over every order of the subset.
    pub(crate) end: Vec<usize>,
    /// `order[mask]`: an order attaining it (indices into the scene's deliveries).
    pub(crate) order: Vec<Vec<usize>>,
}

impl SubsetBounds {
    /// Dynamic programming over (subset, last delivery): the best way to do a subset ending
    /// with a given delivery extends the best way to do the subset without it.
    pub(crate) fn new(legs: &Legs) -> Self {
        let n = legs.to_move.len();
        let full = 1usize << n;
        let mut best = vec![vec![usize::MAX; n]; full];
        let mut parent = vec![vec![usize::MAX; n]; full];
        for (k, &j) in legs.to_move.iter().enumerate() {
            best[1 << k][k] = legs.first[j] + legs.carry[j];
        }
        for mask in 1..full {
            for last in 0..n {
                let t = best[mask][last];
                if t == usize::MAX {
                    continue;
                }
                for next in (0..n).filter(|&k| mask & (1 << k) == 0) {
                    let (a, b) = (legs.to_move[last], legs.to_move[next]);
                    let end = t + legs.between[a][b] + legs.carry[b];
                    let grown = mask | (1 << next);
                    if end < best[grown][next] {
                        best[grown][next] = end;
                        parent[grown][next] = last;
                    }
                }
            }
        }
        let mut end = vec![0; full];
        let mut order = vec![Vec::new(); full];
        for mask in 1..full {
            let Some((last, &t)) = best[mask].iter().enumerate().min_by_key(|(_, &t)| t) else {
                continue;
            };
            end[mask] = t;
            let (mut m, mut k) = (mask, last);
            let mut reversed = Vec::new();
            while k != usize::MAX {
                reversed.push(legs.to_move[k]);
                let p = parent[m][k];
                m &= !(1 << k);
                k = p;
            }
            reversed.reverse();
            order[mask] = reversed;
        }
        Self { end, order }
    }
}

/// `split[g][mask]`: the least, over every way to share the subset `mask` among the grippers
/// `0..=g`, of the latest gripper's end — and how to share it (the last gripper's part).
pub(crate) struct Splits {
    pub(crate) end: Vec<Vec<usize>>,
    pub(crate) part: Vec<Vec<usize>>,
}

impl Splits {
    /// Over the grippers listed in `grippers`, in that order.
    pub(crate) fn new(subsets: &[SubsetBounds], grippers: &[usize], full: usize) -> Self {
        let mut end: Vec<Vec<usize>> = Vec::new();
        let mut part: Vec<Vec<usize>> = Vec::new();
        for (g, &i) in grippers.iter().enumerate() {
            let mut e = vec![usize::MAX; full];
            let mut p = vec![0; full];
            for mask in 0..full {
                // Every submask `t` of `mask` as gripper i's part.
                let mut t = mask;
                loop {
                    let mine = subsets[i].end[t];
                    let rest = if g == 0 {
                        if mask == t {
                            0
                        } else {
                            usize::MAX
                        }
                    } else {
                        end[g - 1][mask & !t]
                    };
                    let both = mine.max(rest);
                    if both < e[mask] {
                        e[mask] = both;
                        p[mask] = t;
                    }
                    if t == 0 {
                        break;
                    }
                    t = (t - 1) & mask;
                }
            }
            end.push(e);
            part.push(p);
        }
        Self { end, part }
    }

    /// The least end for `mask` over every gripper (`usize::MAX` with no gripper).
    pub(crate) fn best(&self, mask: usize) -> usize {
        self.end
            .last()
            .map_or(if mask == 0 { 0 } else { usize::MAX }, |e| e[mask])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::schedule::{best_assignments, ranked_orders, GraspWindow};
    use crate::scene::presets::preset;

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
        let windows = b.grasp_windows(b.completion).expect("fits");
        for w in &windows[0] {
            let picks = w.pick.iter().filter(|&&p| p).count();
            assert!((1..=2).contains(&picks), "{picks} pick steps");
            assert!(w.hold.iter().filter(|&&h| h).count() < b.completion);
        }
        // A longer horizon widens them; one shorter than the bound has none.
        let wide = b.grasp_windows(b.completion + 4).expect("fits");
        assert!(wide[0][0].pick.iter().filter(|&&p| p).count() > 2);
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

    #[test]
    fn the_assignment_bound_never_exceeds_the_enumerated_one() {
        use crate::scene::instances::{generate, instance_seed, with_grippers, PAPER_RANGES};
        for deliveries in 2..=6 {
            for index in 0..6 {
                for grippers in [1, 2] {
                    let seed = instance_seed(3, deliveries, index);
                    let scene =
                        with_grippers(generate(deliveries, seed, None, &PAPER_RANGES), grippers);
                    let bounds = step_bounds(&scene, true);
                    let legs = all_legs(&scene, &bounds, true).expect("no zones");
                    let relaxed = relaxed_completion(&legs);
                    // Every order is one assignment: the least over orders is at least it.
                    let case = format!("{deliveries} deliveries, {grippers} grippers, #{index}");
                    assert!(
                        relaxed <= bounds.completion,
                        "{case}: {relaxed} > {}",
                        bounds.completion
                    );
                    assert!(
                        relaxed * 2 > bounds.completion,
                        "{case}: {relaxed} is far too weak"
                    );
                }
            }
        }
    }

    #[test]
    fn two_grippers_share_the_work_in_the_bound_and_the_windows() {
        // Two boxes crossing the table in opposite directions, a gripper beside each start:
        // shared, each gripper does its own box; alone, one gripper does both in a row.
        let scene = preset("two-grippers").and_then(Result::ok).expect("preset");
        let both = step_bounds(&scene, true);
        let mut alone = scene.clone();
        alone.end_effectors.truncate(1);
        let one = step_bounds(&alone, true);
        assert!(
            both.completion < one.completion,
            "{} vs {}",
            both.completion,
            one.completion
        );
        // The best share gives each gripper one delivery.
        let parts = both.best_assignment.clone().expect("scheduled");
        assert_eq!(parts.iter().map(Vec::len).collect::<Vec<_>>(), vec![1, 1]);
        // The best assignments come sorted, the best first, equal to the bound.
        let ranked = best_assignments(&both, 8);
        assert_eq!(ranked.first().map(|(end, _)| *end), Some(both.completion));
        assert!(ranked.windows(2).all(|w| w[0].0 <= w[1].0));
        // At the bound each gripper has something to do in some share that fits.
        let windows = both.grasp_windows(both.completion).expect("fits");
        assert_eq!(windows.len(), 2);
        let open = |w: &GraspWindow| w.pick.iter().any(|&p| p);
        let per_gripper: Vec<usize> = windows
            .iter()
            .map(|w| w.iter().filter(|w| open(w)).count())
            .collect();
        assert!(per_gripper.iter().all(|&c| c >= 1), "{per_gripper:?}");
    }

    #[test]
    fn ranked_orders_start_with_the_best_and_cover_every_order_of_few() {
        let scene = preset("three-deliveries")
            .and_then(Result::ok)
            .expect("preset");
        let b = step_bounds(&scene, true);
        let legs = &b.legs.as_ref().expect("scheduled")[0];
        let all = ranked_orders(legs, &legs.to_move, 100);
        assert_eq!(all.len(), 6);
        assert_eq!(legs.sequence_end(&all[0]), b.completion);
        assert!(all
            .windows(2)
            .all(|w| legs.sequence_end(&w[0]) <= legs.sequence_end(&w[1])));
        assert_eq!(ranked_orders(legs, &legs.to_move, 2).len(), 2);
    }
}
