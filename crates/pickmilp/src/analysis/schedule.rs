//! Schedules: who grasps what in which order. Every plan follows exactly one (each delivery that
//! must move is grasped once, by one gripper, and each gripper's grasps follow each other), so
//! the step bounds of each gripper's legs give, per schedule and per share of the work among the
//! grippers, when a plan can end, when each grasp can happen (the grasp windows), and what the
//! motion must at least cost.
//!
//! The subsets of the deliveries are enumerated per gripper (a dynamic programme over subsets and
//! last deliveries), the shares of the work over them; orders one by one only for the windows.

use glam::DVec3;

use super::bounds::{Legs, Splits, StepBounds, SubsetBounds};
use super::detour::{detours, Alternative, Detours, Way};
use crate::geometry::PROOF_SLACK_M;
use crate::plan::{Action, PlanStep};
use crate::scene::{grasp_offset_off, Scene};

/// The most deliveries one gripper's grasp windows enumerate the orders of (8! = 40 320);
/// past it the windows are left open (no column fixed), which is always sound.
pub(crate) const MAX_WINDOW_ORDER_DELIVERIES: usize = 8;

/// The most assignments of deliveries to grippers enumerated one by one (for the best few, the
/// constructive starts); past it only the optimal one is reported.
const MAX_ENUMERATED_ASSIGNMENTS: usize = 4096;

/// When a delivery can be picked, held and placed (one flag per step) by one gripper in a plan
/// that completes by a given step.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraspWindow {
    /// The steps it can be picked at.
    pub pick: Vec<bool>,
    /// The steps it can be held at (pick and carry steps).
    pub hold: Vec<bool>,
    /// The steps it can be placed at.
    pub place: Vec<bool>,
}

impl GraspWindow {
    pub(crate) fn closed(steps: usize) -> Self {
        Self {
            pick: vec![false; steps],
            hold: vec![false; steps],
            place: vec![false; steps],
        }
    }

    pub(crate) fn open(steps: usize) -> Self {
        Self {
            pick: vec![true; steps],
            hold: vec![true; steps],
            place: vec![true; steps],
        }
    }
}

impl StepBounds {
    /// Each gripper's grasp windows for each delivery in plans that complete by `horizon`
    /// (`[gripper][delivery]`): over every assignment of the deliveries to the grippers whose
    /// parts all fit, and every order of a gripper's part that fits, the steps between the
    /// earliest schedule (each leg at its bound, from the start) and the latest one (each leg
    /// at its bound, back from the horizon). `None` when the deliveries were too many to
    /// schedule, or when no assignment fits.
    ///
    /// Why no plan of the model is lost: a delivery is grasped at most once, because a grasp
    /// that ends puts ψ to 1 (Eq. 16), ψ never falls again (Eq. 17) and ψ = 1 forbids a grasp
    /// (Eq. 15); and by one gripper only, since a hand-over would put two grippers at the same
    /// grasp position at one step (Eqs. 11–12), which their own collision pair forbids. One
    /// gripper holds one delivery at a time (Eq. 6), so each gripper's grasps follow each other
    /// in some order, each from the delivery's start to its target, every leg at least its
    /// bound (grasps of deliveries already on their targets, and waiting for another gripper,
    /// only add time). So each pick lies between the earliest schedule of its order and the
    /// latest one, and so do its carry and place steps, for the gripper that makes it.
    pub fn grasp_windows(&self, horizon: usize) -> Option<Vec<Vec<GraspWindow>>> {
        let legs = self.legs.as_ref()?;
        let n_ee = legs.len();
        let n_dlv = self.earliest_done.len();
        let to_move = &legs.first().map(|l| l.to_move.clone())?;
        let n = to_move.len();
        let full = (1usize << n) - 1;
        let steps = horizon + 1;
        let subsets: Vec<SubsetBounds> = legs.iter().map(SubsetBounds::new).collect();
        // For each gripper, the best end of the others on each subset.
        let others: Vec<Splits> = (0..n_ee)
            .map(|i| {
                let rest: Vec<usize> = (0..n_ee).filter(|&g| g != i).collect();
                Splits::new(&subsets, &rest, full + 1)
            })
            .collect();
        let mut windows = closed_windows(n_ee, n_dlv, to_move, steps);
        let mut any = false;
        for i in 0..n_ee {
            for mask in 0..=full {
                if subsets[i].end[mask] > horizon || others[i].best(full & !mask) > horizon {
                    continue;
                }
                any = true;
                if mask == 0 {
                    continue;
                }
                let part: Vec<usize> = (0..n)
                    .filter(|&k| mask & (1 << k) != 0)
                    .map(|k| to_move[k])
                    .collect();
                if part.len() > MAX_WINDOW_ORDER_DELIVERIES {
                    return None;
                }
                let mut order = part.clone();
                permutations(&mut order, 0, &mut |o| {
                    fill_windows(&legs[i], o, horizon, &mut windows[i]);
                });
            }
        }
        any.then_some(windows)
    }
}

/// One way the grippers' grasps can follow each other: for each gripper, the deliveries it
/// grasps, in order. Every plan has exactly one (each delivery that must move is grasped once,
/// by one gripper; see [`StepBounds::grasp_windows`]).
pub type Schedule = Vec<Vec<usize>>;

impl StepBounds {
    /// Every schedule whose legs, at their bounds, fit in `horizon`, each gripper's order ending
    /// by it; `None` when the deliveries were too many to schedule or there are more than
    /// `limit` such schedules. With it, the largest slack of any gripper in any schedule (the
    /// steps its legs, at their bounds, end before the horizon: with none, each pick, carry and
    /// place step is known).
    pub fn schedules_that_fit(
        &self,
        horizon: usize,
        limit: usize,
    ) -> Option<(Vec<Schedule>, usize)> {
        let legs = self.legs.as_ref()?;
        let to_move = &legs.first()?.to_move;
        let n_ee = legs.len();
        let count = n_ee.checked_pow(to_move.len() as u32)?;
        if count > MAX_ENUMERATED_ASSIGNMENTS {
            return None;
        }
        let mut out: Vec<Schedule> = Vec::new();
        let mut slack = 0;
        for code in 0..count {
            let mut parts = vec![Vec::new(); n_ee];
            let mut c = code;
            for &j in to_move {
                parts[c % n_ee].push(j);
                c /= n_ee;
            }
            // Every order of each part that fits, combined.
            let mut per_gripper: Vec<Vec<Vec<usize>>> = Vec::new();
            for (i, part) in parts.iter().enumerate() {
                if part.len() > MAX_WINDOW_ORDER_DELIVERIES {
                    return None;
                }
                let mut fitting = Vec::new();
                permutations(&mut part.clone(), 0, &mut |o| {
                    let end = legs[i].sequence_end(o);
                    if end <= horizon {
                        if !part.is_empty() {
                            slack = slack.max(horizon - end);
                        }
                        fitting.push(o.to_vec());
                    }
                });
                if fitting.is_empty() {
                    break;
                }
                per_gripper.push(fitting);
            }
            if per_gripper.len() < n_ee {
                continue;
            }
            let mut index = vec![0usize; n_ee];
            loop {
                out.push(
                    (0..n_ee)
                        .map(|i| per_gripper[i][index[i]].clone())
                        .collect(),
                );
                if out.len() > limit {
                    return None;
                }
                let mut k = 0;
                while k < n_ee {
                    index[k] += 1;
                    if index[k] < per_gripper[k].len() {
                        break;
                    }
                    index[k] = 0;
                    k += 1;
                }
                if k == n_ee {
                    break;
                }
            }
        }
        Some((out, slack))
    }

    /// The grasp windows (`[gripper][delivery]`) of the plans that follow `schedule` and
    /// complete by `horizon`: each gripper's own order only, and no grasp of another gripper's
    /// delivery. Exact for those plans by the argument of [`StepBounds::grasp_windows`].
    pub fn schedule_windows(
        &self,
        schedule: &Schedule,
        horizon: usize,
    ) -> Option<Vec<Vec<GraspWindow>>> {
        let legs = self.legs.as_ref()?;
        let to_move = &legs.first()?.to_move;
        let steps = horizon + 1;
        let n_dlv = self.earliest_done.len();
        let mut windows = closed_windows(legs.len(), n_dlv, to_move, steps);
        for (i, order) in schedule.iter().enumerate() {
            if !order.is_empty() {
                fill_windows(legs.get(i)?, order, horizon, &mut windows[i]);
            }
        }
        Some(windows)
    }
}

impl StepBounds {
    /// Lower bounds on the plans that follow `schedule` and complete by `horizon`: the step
    /// they complete at (J_time, Eq. 28, is at least it over N + 1) and each gripper's part of
    /// their J_dist (Eq. 29); `None` without legs, or when the schedule does not fit. `held_chains` as for
    /// [`super::bounds::step_bounds`].
    ///
    /// Why they hold: each gripper's legs take at least their step bounds, so its k-th pick or
    /// place is no earlier than the sum of the bounds before it and no later than the horizon
    /// less the bounds after it, and a plan completes no earlier than its last place. At its
    /// pick and place steps a gripper is exactly over the delivery's start and target (Eqs.
    /// 11–12), at t = 0 at its start. Between two such waypoints it travels along each axis at
    /// least the distance of one of the leg's alternatives (`super::detour`): its own box
    /// around the obstacles (its path rows (22) hold in every model), and while it carries,
    /// also the delivery's (with `held_chains`: the delivery's positions at its held steps
    /// share regions), less the grasp margin at both ends (Eqs. 10–12: the gripper is the
    /// margin higher at the pick and place steps than while it carries). An alternative that
    /// the leg's steps cannot cover at top speed is no way this plan takes. It moves at most
    /// `v̄ Δt` per step on each axis, and J_dist's weights never decrease with t (α ≥ 0); so
    /// each axis's distance costs at least what it costs covered at top speed from the earliest
    /// step the leg can begin: a plan that begins later or waits pays each unit of distance at
    /// a step no earlier. Distances are shortened by the proof slack.
    pub fn schedule_lower_bounds(
        &self,
        scene: &Scene,
        schedule: &Schedule,
        horizon: usize,
        held_chains: bool,
    ) -> Option<ScheduleBound> {
        let legs = self.legs.as_ref()?;
        let mut distance = vec![0.0; schedule.len()];
        let mut completion = 0;
        for (i, order) in schedule.iter().enumerate() {
            if order.is_empty() {
                continue;
            }
            let l = legs.get(i)?;
            let end = l.sequence_end(order);
            if end > horizon {
                return None;
            }
            completion = completion.max(end);
            let ee = &scene.end_effectors[i];
            let over = |j: usize, p: DVec3| p + grasp_offset_off(ee, &scene.deliveries[j]);
            let step = ee.max_speed * scene.planning.dt;
            // Each leg from the earliest step it can begin (`t`) to the latest it can end.
            let mut leg = |t0: usize, t1: usize, ways: &[Detours]| {
                let latest_end = horizon - (end - t1);
                distance[i] += leg_cost(scene, ways, t0, latest_end - t0, step);
            };
            let (mut t, mut at) = (0, ee.start);
            for (k, &j) in order.iter().enumerate() {
                let d = &scene.deliveries[j];
                let (pick, place) = (over(j, d.start), over(j, d.target));
                let to_pick = if k == 0 {
                    l.first[j]
                } else {
                    l.between[order[k - 1]][j]
                };
                leg(
                    t,
                    t + to_pick,
                    &[detours(scene, ee.half_size(), (at, pick))],
                );
                t += to_pick;
                let mut carried = vec![detours(scene, ee.half_size(), (pick, place))];
                if held_chains {
                    carried.push(
                        detours(scene, d.half_size(), (d.start, d.target)).shortened(d.margin),
                    );
                }
                leg(t, t + l.carry[j], &carried);
                t += l.carry[j];
                at = place;
            }
        }
        Some(ScheduleBound {
            completion,
            distance,
        })
    }
}

/// Lower bounds on the plans that follow one schedule ([`StepBounds::schedule_lower_bounds`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduleBound {
    /// No plan completes before this step.
    pub completion: usize,
    /// Each gripper's part of J_dist (Eq. 29) is at least this.
    pub distance: Vec<f64>,
}

impl ScheduleBound {
    /// The bound on the objective J_time + J_dist (+ J_route ≥ 0) of a scene of `steps` = N.
    pub fn objective(&self, steps: usize) -> f64 {
        self.completion as f64 / (steps + 1) as f64 + self.distance.iter().sum::<f64>()
    }
}

/// The least J_dist of one leg of one gripper that begins no earlier than step `t0` and takes
/// at most `steps` steps of at most `step` per axis, over the alternatives of every one of its
/// `detours` (each set bounds alone; the straight way always holds).
///
/// The alternatives of a set are timed: a path is beyond the face of one alternative (R) at
/// the last step it is on its start's side of the obstacle, beyond that of one (R', maybe R)
/// at the first step it is on the end's side, and crosses the obstacle's width in between
/// (`super::detour`). So it takes at least the steps out to R's face, across, and back from
/// R''s face, and it travels at least the way of R and that of R'. A pair of alternatives
/// whose steps the leg does not have is no way this plan takes: a way round the end of a wall
/// that is shorter than the climb over it but needs a step more is not the bound of a leg
/// that has no step to spare.
fn leg_cost(scene: &Scene, detours: &[Detours], t0: usize, steps: usize, step: DVec3) -> f64 {
    let slack = DVec3::splat(PROOF_SLACK_M);
    let fast = step + slack;
    let cost = |w: &Way| {
        let w = w.shortened(slack);
        (0..3)
            .map(|a| way_cost(scene, t0, w.axes[a], (step[a], fast[a])))
            .sum::<f64>()
    };
    let reach = steps as f64 * fast;
    let fits = |w: &Way| w.shortened(slack).total().cmple(reach).all();
    // The fewest steps that cover `distance` (less the proof slack) along axis `a`.
    let steps_for = |distance: f64, a: usize| {
        let d = distance - PROOF_SLACK_M;
        if d > 0.0 {
            (d / fast[a]).ceil() as usize
        } else {
            0
        }
    };
    let mut best = detours
        .iter()
        .map(|d| cost(&d.straight))
        .fold(0.0, f64::max);
    for set in detours.iter().flat_map(|d| &d.sets) {
        let across = steps_for(set.crossing, set.axis);
        let fitting: Vec<(&Alternative, f64)> = set
            .alternatives
            .iter()
            .filter(|a| fits(&a.way))
            .map(|a| (a, cost(&a.way)))
            .collect();
        let mut least: Option<f64> = None;
        for (k, &(r, r_cost)) in fitting.iter().enumerate() {
            for (k2, &(r2, r2_cost)) in fitting.iter().enumerate() {
                let timed =
                    steps_for(r.to_face, r.axis) + across + steps_for(r2.from_face, r2.axis);
                if timed > steps {
                    continue;
                }
                let c = if k == k2 { r_cost } else { r_cost.max(r2_cost) };
                least = Some(least.map_or(c, |l| l.min(c)));
            }
        }
        // A set none of whose alternatives fits says the leg is impossible; that is for the
        // step bounds to prove, not for a cost bound: it then bounds nothing.
        if let Some(least) = least {
            best = best.max(least);
        }
    }
    best
}

/// The least J_dist (on one axis of one gripper) of a way `[out, back]` from step `t0` on: out
/// at top speed from `t0`, back at top speed from the first step the way out can have been
/// covered in (`fast`: the step's length with the proof slack, so that step comes no later).
fn way_cost(scene: &Scene, t0: usize, [out, back]: [f64; 2], (step, fast): (f64, f64)) -> f64 {
    let out_steps = if out > 0.0 && fast > 0.0 {
        (out / fast).ceil() as usize
    } else {
        0
    };
    early_cost(scene, t0, out, step) + early_cost(scene, t0 + out_steps, back, step)
}

/// The least J_dist (on one axis of one gripper) of covering `distance` from step `t0` on, at
/// most `step` per step: at top speed, the weights growing with t. Divided by Δt: J_dist weighs
/// speeds. Motion past the scene's horizon N is not counted.
fn early_cost(scene: &Scene, t0: usize, distance: f64, step: f64) -> f64 {
    let mut left = distance;
    let mut cost = 0.0;
    for t in t0..scene.steps() {
        if left <= 0.0 {
            break;
        }
        let moved = left.min(step);
        cost += scene.distance_weight(t) * moved / scene.planning.dt;
        left -= moved;
    }
    cost
}

/// The schedule `steps` follow: for each gripper, the deliveries it picks, in the order of
/// their first pick step.
pub fn schedule_of(scene: &Scene, steps: &[PlanStep]) -> Schedule {
    let mut out: Schedule = vec![Vec::new(); scene.end_effectors.len()];
    for step in steps {
        for (i, e) in step.end_effectors.iter().enumerate() {
            if e.action != Action::Pick {
                continue;
            }
            let Some(j) = e
                .delivery
                .as_deref()
                .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
            else {
                continue;
            };
            if scene.deliveries[j].must_move() && !out[i].contains(&j) {
                out[i].push(j);
            }
        }
    }
    out
}

/// Marks in `windows` the steps of one order's earliest and latest schedules, when it fits.
/// Windows `[gripper][delivery]` that allow nothing for the deliveries to move (to be opened
/// where a schedule allows) and everything for the others (no plan needs to grasp them, and
/// no column of theirs is fixed).
fn closed_windows(
    grippers: usize,
    deliveries: usize,
    to_move: &[usize],
    steps: usize,
) -> Vec<Vec<GraspWindow>> {
    (0..grippers)
        .map(|_| {
            (0..deliveries)
                .map(|j| {
                    if to_move.contains(&j) {
                        GraspWindow::closed(steps)
                    } else {
                        GraspWindow::open(steps)
                    }
                })
                .collect()
        })
        .collect()
}

/// The most sequences of grasps through buffer zones enumerated for [`regrasp_windows`]; past
/// it there are no windows.
const MAX_REGRASP_SEQUENCES: usize = 20_000;

/// With buffer zones and one gripper, its grasp windows (`[0][delivery]`) in plans that
/// complete by `horizon`: over every sequence of grasps of `super::regrasp` whose legs, at
/// their bounds, end by the horizon, each grasp's pick, hold and release steps between the
/// earliest schedule (from the start) and the latest (back from the horizon). Exact for the
/// reasons of the regrasp bound. `None` where that does not apply, or the sequences are too
/// many.
pub fn regrasp_windows(
    scene: &crate::scene::Scene,
    horizon: usize,
    held_chains: bool,
) -> Option<Vec<Vec<GraspWindow>>> {
    let to_move = scene.deliveries_that_must_move();
    let mut windows = closed_windows(1, scene.deliveries.len(), &to_move, horizon + 1);
    let mut sequences = 0usize;
    let finished = super::regrasp::for_each_sequence(scene, horizon, held_chains, &mut |seq| {
        sequences += 1;
        open_sequence(seq, horizon, &mut windows[0]);
        sequences <= MAX_REGRASP_SEQUENCES
    })?;
    (finished && sequences > 0).then_some(windows)
}

/// Opens, in `windows` (one gripper's, per delivery), each grasp of `seq` between its earliest
/// step and its latest (each leg at its bound, back from `horizon`).
pub fn open_sequence(seq: &[super::regrasp::Grasp], horizon: usize, windows: &mut [GraspWindow]) {
    let mut latest_release = horizon;
    for g in seq.iter().rev() {
        let latest_pick = latest_release - g.carry;
        let w = &mut windows[g.j];
        w.pick[g.pick..=latest_pick].fill(true);
        w.hold[g.pick..latest_release].fill(true);
        w.place[g.release..=latest_release].fill(true);
        latest_release = latest_pick.saturating_sub(g.empty);
    }
}

/// Closed windows for one gripper, open for the deliveries that need not move.
pub fn closed_for_sequences(scene: &crate::scene::Scene, horizon: usize) -> Vec<GraspWindow> {
    let to_move = scene.deliveries_that_must_move();
    closed_windows(1, scene.deliveries.len(), &to_move, horizon + 1).remove(0)
}

fn fill_windows(legs: &Legs, o: &[usize], horizon: usize, windows: &mut [GraspWindow]) {
    let n = o.len();
    let (mut pick, mut place) = (vec![0; n], vec![0; n]);
    for k in 0..n {
        pick[k] = if k == 0 {
            legs.first[o[0]]
        } else {
            place[k - 1] + legs.between[o[k - 1]][o[k]]
        };
        place[k] = pick[k] + legs.carry[o[k]];
    }
    if place[n - 1] > horizon {
        return;
    }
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
}

/// The best few assignments of the deliveries to move to the grippers, by their bound: each
/// gripper's part in its best order, with the latest gripper's end, earliest first. For the
/// constructive starts. Empty when the deliveries were too many to schedule.
pub fn best_assignments(bounds: &StepBounds, limit: usize) -> Vec<(usize, Vec<Vec<usize>>)> {
    let Some(legs) = bounds.legs.as_ref() else {
        return Vec::new();
    };
    let n_ee = legs.len();
    let n = legs[0].to_move.len();
    let subsets: Vec<SubsetBounds> = legs.iter().map(SubsetBounds::new).collect();
    let count = n_ee.checked_pow(n as u32).unwrap_or(usize::MAX);
    let mut out: Vec<(usize, Vec<Vec<usize>>)> = Vec::new();
    if count > MAX_ENUMERATED_ASSIGNMENTS {
        if let Some(a) = &bounds.best_assignment {
            out.push((bounds.completion, a.clone()));
        }
        return out;
    }
    for code in 0..count {
        // Delivery k goes to gripper (code / n_ee^k) mod n_ee.
        let mut masks = vec![0usize; n_ee];
        let mut c = code;
        for k in 0..n {
            masks[c % n_ee] |= 1 << k;
            c /= n_ee;
        }
        let end = (0..n_ee)
            .map(|i| subsets[i].end[masks[i]])
            .max()
            .unwrap_or(0);
        let parts = (0..n_ee)
            .map(|i| subsets[i].order[masks[i]].clone())
            .collect();
        out.push((end, parts));
    }
    out.sort_by_key(|(end, _)| *end);
    out.truncate(limit);
    out
}

/// Up to `limit` orders of `deliveries` for one gripper, the least sequence end (by `legs`)
/// first: every order when there are at most `MAX_WINDOW_ORDER_DELIVERIES`, else the best
/// one of the subset bound and the given order. For constructive plans, which try them.
pub fn ranked_orders(legs: &Legs, deliveries: &[usize], limit: usize) -> Vec<Vec<usize>> {
    if deliveries.len() <= MAX_WINDOW_ORDER_DELIVERIES {
        let mut all: Vec<(usize, Vec<usize>)> = Vec::new();
        permutations(&mut deliveries.to_vec(), 0, &mut |o| {
            all.push((legs.sequence_end(o), o.to_vec()));
        });
        all.sort();
        all.truncate(limit);
        return all.into_iter().map(|(_, o)| o).collect();
    }
    let mask: usize = deliveries
        .iter()
        .filter_map(|j| legs.to_move.iter().position(|k| k == j))
        .fold(0, |m, k| m | (1 << k));
    let best = SubsetBounds::new(legs).order[mask].clone();
    if best == deliveries {
        vec![best]
    } else {
        vec![best, deliveries.to_vec()]
    }
}

/// Calls `visit` with every permutation of `items[k..]` (Heap's recursion on a prefix).
pub fn permutations(items: &mut Vec<usize>, k: usize, visit: &mut dyn FnMut(&[usize])) {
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
