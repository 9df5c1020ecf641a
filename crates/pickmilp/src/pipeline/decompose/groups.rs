//! The schedules in groups, each solved as one subproblem: few enough subproblems, each with
//! the bounds that let the search skip it (the least J_time plus J_dist over its members, each
//! gripper's least part of J_dist).

use super::Problem;
use crate::analysis::bounds::StepBounds;
use crate::analysis::schedule::{GraspWindow, Schedule, ScheduleBound};
use crate::pipeline::schedule_rows;

/// The groups of schedules, each with its bounds (the least over its members of J_time plus
/// J_dist, and each gripper's least part of J_dist; [`StepBounds::schedule_lower_bounds`]), in
/// [`sort_groups`]' order.
pub(super) fn ordered_groups(problem: &Problem<'_>) -> Vec<Group> {
    let f = problem.formulation;
    let n = problem.scene.steps();
    let held_chains = f.options.ties_held_deliveries();
    let schedule_bounds: Vec<Option<ScheduleBound>> = problem
        .schedules
        .iter()
        .map(|s| {
            problem
                .bounds
                .schedule_lower_bounds(problem.scene, s, f.steps, held_chains)
        })
        .collect();
    // One gripper whose every schedule ends at the horizon: each alone is pinned and closes at
    // its root, where a group's joined windows are not.
    let pinned = f.vars.p_ee.len() == 1
        && schedule_bounds
            .iter()
            .all(|b| b.as_ref().is_some_and(|b| b.completion == f.steps));
    let most = if pinned {
        MAX_PINNED_SUBPROBLEMS
    } else {
        MAX_SUBPROBLEMS
    };
    let mut out: Vec<Group> = groups(problem.schedules, most)
        .into_iter()
        .map(|indices| {
            let members: Vec<&Schedule> = indices.iter().map(|&i| &problem.schedules[i]).collect();
            let member_bounds: Vec<&Option<ScheduleBound>> =
                indices.iter().map(|&i| &schedule_bounds[i]).collect();
            let lower = member_bounds
                .iter()
                .map(|b| b.as_ref().map_or(f64::NEG_INFINITY, |b| b.objective(n)))
                .fold(f64::INFINITY, f64::min);
            // Each gripper's least part over the members (each bounds that gripper alone).
            let distance_lower: Option<Vec<f64>> = member_bounds
                .iter()
                .map(|b| b.as_ref().map(|b| b.distance.clone()))
                .reduce(|a, b| a.zip(b).map(|(a, b)| schedule_rows::least_parts(&a, &b)))
                .flatten();
            let completion = member_bounds
                .iter()
                .map(|b| b.as_ref().map(|b| b.completion))
                .reduce(|a, b| a.zip(b).map(|(a, b)| a.min(b)))
                .flatten();
            let has_start = problem
                .start
                .is_some_and(|(first, _)| members.contains(&first));
            Group {
                windows: group_windows(problem.bounds, &members, f.steps),
                lower,
                distance_lower,
                schedule: (members.len() == 1).then(|| members[0].clone()),
                completion,
                has_start,
            }
        })
        .collect();
    sort_groups(&mut out);
    out
}

/// By bound, the least first (the group most likely to hold the optimum; once it is solved,
/// the others' bounds meet its objective more often and they are never solved); among equal
/// bounds the start's group first.
pub(super) fn sort_groups(groups: &mut [Group]) {
    groups.sort_by(|a, b| {
        a.lower
            .total_cmp(&b.lower)
            .then(b.has_start.cmp(&a.has_start))
    });
}

/// The most subproblems one decomposition solves: past it, schedules that share their first
/// deliveries are solved together (their windows joined).
pub(crate) const MAX_SUBPROBLEMS: usize = 120;

/// The most subproblems when every schedule is one gripper's and pinned (each pick, carry and
/// place step known): every order of six deliveries. Alone, such a schedule's model closes at
/// its root or is cut off by the incumbent in about a tenth of a second; a group of them with
/// their windows joined took 0.2–3.9 s (one gripper, six table deliveries: none of three proven
/// in 10 s in groups of two or three, all three alone; `docs/speed.md`).
pub(crate) const MAX_PINNED_SUBPROBLEMS: usize = 720;

/// Schedules (or sequences of grasps through buffer zones) solved as one subproblem: the union
/// of their windows (`None`: some member has none, and the group is left unsolved), a lower
/// bound on the objective of their plans, and whether the start is one of them.
pub(super) struct Group {
    pub(super) windows: Option<Vec<Vec<GraspWindow>>>,
    pub(super) lower: f64,
    /// Lower bounds on each gripper's part of J_dist (Eq. 29) in the group's plans.
    pub(super) distance_lower: Option<Vec<f64>>,
    /// The group's schedule when it has one alone.
    pub(super) schedule: Option<Schedule>,
    /// No plan of the group completes before this step.
    pub(super) completion: Option<usize>,
    pub(super) has_start: bool,
}

/// The schedules (by index) in at most `most` groups: each alone when they are few, else grouped
/// by each gripper's first k deliveries, for the least k that is few enough.
pub(super) fn groups(schedules: &[Schedule], most: usize) -> Vec<Vec<usize>> {
    let longest = schedules
        .iter()
        .flat_map(|s| s.iter().map(Vec::len))
        .max()
        .unwrap_or(0);
    let head = |i: usize, k: usize| -> Vec<&[usize]> {
        schedules[i].iter().map(|o| &o[..k.min(o.len())]).collect()
    };
    grouped_by_head(schedules.len(), longest, head, most)
}

/// Indices `0..count` in at most `most` groups of equal `head(i, k)` (what item i begins with,
/// up to k steps of it), for the largest k ≤ `longest` that is few enough; one group of all
/// when none is. Each alone when they are few.
pub(super) fn grouped_by_head<H: PartialEq>(
    count: usize,
    longest: usize,
    head: impl Fn(usize, usize) -> H,
    most: usize,
) -> Vec<Vec<usize>> {
    for k in (1..=longest).rev() {
        let mut heads: Vec<H> = Vec::new();
        let mut out: Vec<Vec<usize>> = Vec::new();
        for i in 0..count {
            let h = head(i, k);
            match heads.iter().position(|x| *x == h) {
                Some(g) => out[g].push(i),
                None => {
                    heads.push(h);
                    out.push(vec![i]);
                }
            }
        }
        if out.len() <= most {
            return out;
        }
    }
    vec![(0..count).collect()]
}

/// The union of the members' windows.
fn group_windows(
    bounds: &StepBounds,
    members: &[&Schedule],
    horizon: usize,
) -> Option<Vec<Vec<GraspWindow>>> {
    let mut joined: Option<Vec<Vec<GraspWindow>>> = None;
    for s in members {
        let w = bounds.schedule_windows(s, horizon)?;
        joined = Some(match joined {
            None => w,
            Some(mut j) => {
                for (a, b) in j.iter_mut().flatten().zip(w.iter().flatten()) {
                    for (x, y) in [
                        (&mut a.pick, &b.pick),
                        (&mut a.hold, &b.hold),
                        (&mut a.place, &b.place),
                    ] {
                        x.iter_mut().zip(y).for_each(|(x, y)| *x |= *y);
                    }
                }
                j
            }
        });
    }
    joined
}
