//! The model solved one schedule at a time: for each way the grippers' grasps can follow each
//! other within the horizon, the model restricted to that schedule's grasp windows.
//!
//! Why: at a horizon where every schedule's legs are at their bounds (the fast mode's horizon
//! is cut to a start that completes at the completion bound), a schedule pins every pick, carry
//! and place step, and the restricted model closes at its root in a few hundredths of a second.
//! The model whole allows every schedule at once; its LP relaxation mixes them, its J_dist
//! bound stays near zero, and branch and bound takes seconds to tens of seconds (one gripper,
//! four to six deliveries; `docs/speed.md`).
//!
//! Exact: every plan that completes by the horizon follows exactly one schedule (each delivery
//! that must move is grasped once and by one gripper, each gripper's grasps follow each other;
//! `bounds::StepBounds::grasp_windows`), and its grasps lie inside that schedule's windows; so
//! the least optimum over the schedules is the model's. Each subproblem after the first gets the
//! incumbent's objective as its cutoff: one that finds nothing below it has no better plan.

use web_time::Instant;

use crate::bounds::{Schedule, StepBounds};
use crate::formulation::{restricted, Formulation};
use crate::scene::Scene;
use crate::solver::{
    self, MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus,
};

/// The most schedules solved one by one; past it the model is solved whole.
pub const MAX_SCHEDULES: usize = 5040;

/// The most steps of slack a schedule's gripper may have for the decomposition: with more,
/// the windows are wide and a subproblem is nearly as hard as the whole.
pub const MAX_SLACK_STEPS: usize = 1;

/// The schedules of `bounds` at the horizon of `formulation`, when decomposing pays: few
/// enough, and every one pinned or nearly (each subproblem then closes at or near its root).
pub fn worth_it(bounds: &StepBounds, formulation: &Formulation) -> Option<Vec<Schedule>> {
    let (schedules, slack) = bounds.schedules_that_fit(formulation.steps, MAX_SCHEDULES)?;
    (slack <= MAX_SLACK_STEPS && schedules.len() > 1).then_some(schedules)
}

/// Solves `formulation` one schedule at a time, the `start` (its schedule and column values)
/// first, and returns the best solution over all of them, `Optimal` when every schedule was
/// solved or cut off, with the totals of every subproblem in its stats.
pub fn solve(
    scene: &Scene,
    formulation: &Formulation,
    bounds: &StepBounds,
    schedules: &[Schedule],
    start: Option<(&Schedule, &[f64])>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<MilpSolution, solver::SolverError> {
    let started = Instant::now();
    let mut best: Option<(f64, Vec<f64>)> =
        start.map(|(_, x)| (formulation.milp.objective_value(x), x.to_vec()));
    // J_time of every plan that completes at the horizon, plus each pinned schedule's bound
    // on J_dist: a group whose bound the incumbent already beats is never solved. The most
    // promising first (the start's own first of all), so that the cutoff bites early.
    let j_time = formulation.steps as f64 / (scene.steps() + 1) as f64;
    let mut ordered: Vec<Group<'_>> = groups(schedules)
        .into_iter()
        .map(|members| {
            let lower = members
                .iter()
                .map(|s| {
                    bounds
                        .pinned_distance_bound(scene, s, formulation.steps)
                        .map_or(f64::NEG_INFINITY, |d| j_time + d)
                })
                .fold(f64::INFINITY, f64::min);
            let has_start = start.is_some_and(|(first, _)| members.contains(&first));
            Group {
                members,
                lower,
                has_start,
            }
        })
        .collect();
    ordered.sort_by(|a, b| {
        b.has_start
            .cmp(&a.has_start)
            .then(a.lower.total_cmp(&b.lower))
    });
    let mut totals = SolveStats::for_model(&formulation.milp);
    totals.first_plan_seconds = best.as_ref().map(|_| 0.0);
    let (mut nodes, mut iterations) = (Some(0u64), Some(0u64));
    let mut complete = true;
    let mut message = None;
    let mut gap: f64 = 0.0;
    for group in ordered {
        // Exact within the gap: every plan of the group costs at least `group.lower`.
        if best
            .as_ref()
            .is_some_and(|(b, _)| group.lower >= b - options.mip_rel_gap * b.abs())
        {
            continue;
        }
        if options.is_cancelled() {
            complete = false;
            break;
        }
        let remaining = options
            .time_limit_secs
            .map(|limit| limit - started.elapsed().as_secs_f64());
        if remaining.is_some_and(|r| r <= 0.0) {
            complete = false;
            break;
        }
        let Some(windows) = group_windows(bounds, &group.members, formulation.steps) else {
            complete = false;
            break;
        };
        let milp = restricted(formulation, &windows);
        let own_start = start.filter(|_| group.has_start).map(|(_, x)| x.to_vec());
        let sub_options = SolveOptions {
            time_limit_secs: remaining,
            objective_cutoff: best
                .as_ref()
                .filter(|_| own_start.is_none())
                .map(|(objective, _)| *objective),
            mip_start: own_start,
            ..options.clone()
        };
        let offset = started.elapsed().as_secs_f64();
        let incumbent = best.as_ref().map(|(o, _)| *o);
        let solution = solver::solve_checked(backend, &milp, &sub_options, &mut |p| {
            progress(&Progress {
                seconds: offset + p.seconds,
                primal_bound: match (p.primal_bound, incumbent) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                },
                dual_bound: None,
                nodes: p.nodes,
            })
        })?;
        nodes = nodes.zip(solution.stats.nodes).map(|(a, b)| a + b);
        iterations = iterations
            .zip(solution.stats.lp_iterations)
            .map(|(a, b)| a + b);
        message = solution.message.clone().or(message);
        // With a cutoff, a backend may still return a plan at or above it: that only says
        // there is none better below it, as "infeasible" does.
        let cut_off = sub_options
            .objective_cutoff
            .zip(solution.objective)
            .is_some_and(|(cutoff, objective)| objective >= cutoff);
        if cut_off {
            complete &= solution.status == SolveStatus::Optimal;
            continue;
        }
        match solution.status {
            SolveStatus::Optimal => {
                gap = gap.max(solution.stats.mip_gap.unwrap_or(options.mip_rel_gap))
            }
            // No plan in this schedule, or none better than the cutoff.
            SolveStatus::Infeasible => continue,
            SolveStatus::Feasible => complete = false,
            _ => {
                complete = false;
                continue;
            }
        }
        if let (Some(objective), Some(values)) = (solution.objective, solution.values) {
            if best.as_ref().is_none_or(|(b, _)| objective < *b) {
                if totals.first_plan_seconds.is_none() {
                    totals.first_plan_seconds = Some(offset + solution.stats.seconds);
                }
                best = Some((objective, values));
            }
        }
    }
    totals.seconds = started.elapsed().as_secs_f64();
    totals.nodes = nodes;
    totals.lp_iterations = iterations;
    let status = match (&best, complete) {
        (Some(_), true) => SolveStatus::Optimal,
        (Some(_), false) => SolveStatus::Feasible,
        (None, true) => SolveStatus::Infeasible,
        (None, false) if options.is_cancelled() => SolveStatus::Cancelled,
        (None, false) => SolveStatus::TimeLimit,
    };
    // Each subproblem closed within its own gap, so the whole within the largest of them.
    totals.mip_gap = (status == SolveStatus::Optimal).then_some(gap);
    let (objective, values) = best.map_or((None, None), |(o, x)| (Some(o), Some(x)));
    Ok(MilpSolution {
        status,
        values,
        objective,
        stats: totals,
        message,
    })
}

/// The most subproblems one decomposition solves: past it, schedules that share their first
/// deliveries are solved together (their windows joined).
pub const MAX_SUBPROBLEMS: usize = 120;

/// Schedules solved as one subproblem, with a lower bound on the objective of their plans.
struct Group<'a> {
    members: Vec<&'a Schedule>,
    lower: f64,
    has_start: bool,
}

/// The schedules in at most [`MAX_SUBPROBLEMS`] groups: each alone when they are few, else
/// grouped by each gripper's first k deliveries, for the least k that is few enough.
fn groups(schedules: &[Schedule]) -> Vec<Vec<&Schedule>> {
    let longest = schedules
        .iter()
        .flat_map(|s| s.iter().map(Vec::len))
        .max()
        .unwrap_or(0);
    for k in (1..=longest).rev() {
        let mut keys: Vec<Vec<&[usize]>> = Vec::new();
        let mut out: Vec<Vec<&Schedule>> = Vec::new();
        for s in schedules {
            let key: Vec<&[usize]> = s.iter().map(|o| &o[..k.min(o.len())]).collect();
            match keys.iter().position(|x| *x == key) {
                Some(g) => out[g].push(s),
                None => {
                    keys.push(key);
                    out.push(vec![s]);
                }
            }
        }
        if out.len() <= MAX_SUBPROBLEMS {
            return out;
        }
    }
    vec![schedules.iter().collect()]
}

/// The union of the members' windows.
fn group_windows(
    bounds: &StepBounds,
    members: &[&Schedule],
    horizon: usize,
) -> Option<Vec<Vec<crate::bounds::GraspWindow>>> {
    let mut joined: Option<Vec<Vec<crate::bounds::GraspWindow>>> = None;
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

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::formulation::{build, ModelOptions};
    use crate::solver::HighsSolver;

    #[test]
    fn one_schedule_at_a_time_gives_the_whole_models_optimum() {
        // Three deliveries over the wall at the completion bound: several orders fit, each
        // pinned. The least optimum over them must be the model's.
        let scene = crate::test_support::scene("three-deliveries");
        let bounds = crate::bounds::step_bounds(&scene, true);
        let cut = build(
            &scene,
            ModelOptions {
                tightened: true,
                horizon: Some(bounds.completion),
                ..ModelOptions::default()
            },
        )
        .expect("builds");
        let schedules = worth_it(&bounds, &cut).expect("several pinned schedules");
        assert!(schedules.len() > 1);
        let options = SolveOptions::default();
        let whole =
            solver::solve_checked(&HighsSolver, &cut.milp, &options, &mut |_| {}).expect("solves");
        let parts = solve(
            &scene,
            &cut,
            &bounds,
            &schedules,
            None,
            &HighsSolver,
            &options,
            &mut |_| {},
        )
        .expect("solves");
        assert_eq!(
            (whole.status, parts.status),
            (SolveStatus::Optimal, SolveStatus::Optimal)
        );
        let (a, b) = (
            whole.objective.unwrap_or(f64::NAN),
            parts.objective.unwrap_or(f64::NAN),
        );
        assert!(
            (a - b).abs() <= 2e-4 * a.abs(),
            "whole {a} vs one at a time {b}"
        );
        let values = parts.values.expect("values");
        assert!(cut
            .milp
            .check(&values, crate::MILP_CHECK_TOLERANCE)
            .is_empty());
        // Grouped schedules (the way many are solved) give it too.
        let grouped = groups(&schedules);
        assert!(grouped.iter().map(Vec::len).sum::<usize>() == schedules.len());
    }
}
