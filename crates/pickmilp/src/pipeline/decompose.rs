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
//! `analysis::schedule`, `StepBounds::grasp_windows`), and its grasps lie inside that schedule's windows; so
//! the least optimum over the schedules is the model's. Each subproblem after the first gets the
//! incumbent's objective as its cutoff: one that finds nothing below it has no better plan. A
//! schedule of several grippers is first solved one gripper at a time ([`super::split`]), which
//! often proves it or its bound prunes it with no subproblem solved.

use web_time::Instant;

use super::{schedule_rows, split};
use crate::analysis::bounds::StepBounds;
use crate::analysis::schedule::{GraspWindow, Schedule, ScheduleBound};
use crate::formulation::{restricted, Formulation};
use crate::scene::Scene;
use crate::solver::{
    self, MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus,
};

/// The most schedules solved one by one; past it the model is solved whole.
pub const MAX_SCHEDULES: usize = 5040;

/// The most steps of slack a schedule may have for the decomposition with one gripper: with
/// more, the windows are wide and a subproblem is nearly as hard as the whole.
pub const MAX_SLACK_STEPS: usize = 1;

/// The schedules of `bounds` at the horizon of `formulation`, when decomposing pays: few
/// enough, and with one gripper every one pinned or nearly (each subproblem then closes at or
/// near its root). With several grippers, at any slack: the gripper with less work always has
/// slack, but a subproblem still fixes who does what in which order, which the whole model's LP
/// mixes (two grippers, three deliveries: 5/5 optimal in 8–40 s where the whole model proved
/// 2/5 in 60 s; `docs/speed.md`). Exact at any slack: see the module's doc.
pub fn worth_it(bounds: &StepBounds, formulation: &Formulation) -> Option<Vec<Schedule>> {
    let (schedules, slack) = bounds.schedules_that_fit(formulation.steps, MAX_SCHEDULES)?;
    let several_grippers = bounds.earliest_grasp.len() > 1;
    let pinned_enough = several_grippers || slack <= MAX_SLACK_STEPS;
    (pinned_enough && schedules.len() > 1).then_some(schedules)
}

/// What a decomposition solves: the model cut at its horizon, its bounds, the schedules that
/// fit, and the start (its schedule and column values), if any.
pub struct Problem<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The model, cut at the horizon.
    pub formulation: &'a Formulation,
    /// The scene's step bounds.
    pub bounds: &'a StepBounds,
    /// Every schedule that fits the horizon ([`worth_it`]).
    pub schedules: &'a [Schedule],
    /// The start: its schedule and its column values.
    pub start: Option<(&'a Schedule, &'a [f64])>,
}

/// The best solution so far and what the subproblems have told.
struct Progressed {
    best: Option<(f64, Vec<f64>)>,
    /// Every subproblem ended proven (optimal, infeasible or cut off).
    complete: bool,
    /// The largest gap of a subproblem that improved the incumbent, or between the answer and
    /// the bound of a group left unsolved.
    gap: f64,
    counts: split::Tally,
    first_plan_seconds: Option<f64>,
    message: Option<String>,
    /// Some group was handed to a solver (split or whole).
    solved: bool,
    /// How the best plan was mended, when it is a split's joined plan.
    joined_by: Option<Vec<split::Mend>>,
}

/// What the answer says when every group's bound met the start and no solver ran.
pub const PROVEN_BY_BOUNDS: &str = "proven optimal by the bounds alone: no schedule's lower bound \
     is below the constructive plan's objective less the gap, so no solver ran";

/// Solves the problem one group of schedules at a time, the least bound first, and returns the best
/// solution over all of them: `Optimal` when every group was solved, cut off or pruned by its
/// bound, with the totals of every subproblem in its stats.
pub fn solve(
    problem: &Problem<'_>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<MilpSolution, solver::SolverError> {
    let groups = ordered_groups(problem);
    let start = problem.start.map(|(_, x)| x);
    let starter =
        |schedule: &Schedule| schedule_rows::start(problem.scene, problem.formulation, schedule);
    solve_groups(
        (problem.scene, problem.formulation, &starter),
        groups,
        start,
        backend,
        options,
        progress,
    )
}

/// Builds a start for one schedule, if it can.
type Starter<'a> = &'a dyn Fn(&Schedule) -> Option<Vec<f64>>;

/// Solves each group's restricted model in turn (in [`sort_groups`]' order), each after the first with
/// the incumbent as its cutoff, skipping the groups whose bound the incumbent meets. A group
/// whose split leaves it open is solved whole after every group's split: a plan joined in a
/// later group may prune it (two grippers, four deliveries: 25 s → 14 s on `g2-d4-i000`).
fn solve_groups(
    (scene, f, starter): (&Scene, &Formulation, Starter<'_>),
    groups: Vec<Group>,
    start: Option<&[f64]>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<MilpSolution, solver::SolverError> {
    let started = Instant::now();
    let mut state = Progressed {
        best: start.map(|x| (f.milp.objective_value(x), x.to_vec())),
        complete: true,
        gap: 0.0,
        counts: split::Tally::new(),
        first_plan_seconds: start.map(|_| 0.0),
        message: None,
        solved: false,
        joined_by: None,
    };
    // First every group's split (cheap), then the whole solves of the groups whose split left
    // them open: a plan joined in a later group may prune an earlier one.
    let mut open = Vec::new();
    let mut passes = groups
        .into_iter()
        .map(|g| (g, None))
        .collect::<Vec<(Group, Option<Deferred>)>>();
    let mut stopped = false;
    for pass in 0..2 {
        for (group, deferred) in passes.drain(..) {
            // Exact within the gap: every plan of the group costs at least its bound; the
            // gap this leaves is the answer's too.
            let lower = deferred.as_ref().map_or(group.lower, |d| d.lower);
            let beaten = state.best.as_ref().and_then(|(b, _)| {
                (lower >= b - options.mip_rel_gap * b.abs())
                    .then(|| ((b - lower) / b.abs().max(f64::MIN_POSITIVE)).max(0.0))
            });
            if let Some(gap) = beaten {
                state.gap = state.gap.max(gap);
                continue;
            }
            let remaining = options
                .time_limit_secs
                .map(|limit| limit - started.elapsed().as_secs_f64());
            if options.is_cancelled() || remaining.is_some_and(|r| r <= 0.0) {
                state.complete = false;
                stopped = true;
                break;
            }
            let offset = started.elapsed().as_secs_f64();
            state.solved = true;
            let left = solve_group(
                (scene, f, start, starter),
                (&group, deferred, pass == 0),
                backend,
                options,
                (remaining, offset),
                &mut state,
                progress,
            )?;
            if let Some(d) = left {
                open.push((group, Some(d)));
            }
        }
        if stopped {
            break;
        }
        passes = std::mem::take(&mut open);
    }
    Ok(finish(f, state, started, options))
}

/// What a group's split left open for its whole solve: the bound it proved and the plan it
/// joined, if any.
struct Deferred {
    lower: f64,
    start: Option<Vec<f64>>,
}

/// Solves one group's restricted model with the incumbent as cutoff, and takes what it finds.
/// A group of one schedule of several grippers is split first ([`split`]); where that leaves
/// it open and `defer` is set, its whole solve is left for later and what the split found is
/// returned; a `deferred` group's whole solve starts from its split's plan where that is still
/// the incumbent.
fn solve_group(
    (scene, f, start, starter): (&Scene, &Formulation, Option<&[f64]>, Starter<'_>),
    (group, deferred, defer): (&Group, Option<Deferred>, bool),
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    (remaining, offset): (Option<f64>, f64),
    state: &mut Progressed,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Option<Deferred>, solver::SolverError> {
    let Some(windows) = group.windows.as_ref() else {
        state.complete = false;
        return Ok(None);
    };
    let mut milp = restricted(f, windows);
    if let Some(parts) = &group.distance_lower {
        schedule_rows::add_distance_bounds(f, parts, &mut milp);
    }
    let incumbent = state.best.as_ref().map(|(o, _)| *o);
    let own_start = start.filter(|_| group.has_start).map(<[f64]>::to_vec);
    // A group of one schedule gets a start of its own where one is built and it beats the
    // incumbent (a backend without heuristics, microlp, may otherwise search long for any plan).
    let better_start = || {
        let schedule = group.schedule.as_ref()?;
        starter(schedule).filter(|x| incumbent.is_none_or(|b| f.milp.objective_value(x) < b))
    };
    let mut mip_start = own_start.clone().or_else(better_start);
    let split_started = Instant::now();
    let split = match &deferred {
        Some(_) => None,
        None => split_group(
            (scene, f),
            &milp,
            group,
            backend,
            options,
            (remaining, incumbent),
        )?,
    };
    let split_secs = split_started.elapsed().as_secs_f64();
    let (remaining, offset) = (remaining.map(|r| r - split_secs), offset + split_secs);
    if let Some(d) = deferred {
        // The split's plan became the incumbent when it was the best. The group of the problem's
        // start is solved without cutoff: that plan, while still the incumbent, is its start.
        // The others are cut off at the incumbent, and a start must beat it (at the cutoff, HiGHS
        // may stop at its start within its absolute gap).
        let no_cutoff = own_start.is_some();
        mip_start = d.start.filter(|x| {
            let objective = milp.objective_value(x);
            incumbent.is_none_or(|b| objective < b || (no_cutoff && objective <= b))
        });
        mip_start = mip_start.or(own_start.clone());
    }
    if let Some(split) = split {
        state.counts.merge(split.counts);
        let joined = split.plan.as_ref().map(|(o, _)| *o);
        progress(&Progress {
            seconds: offset,
            primal_bound: [joined, incumbent].into_iter().flatten().reduce(f64::min),
            dual_bound: None,
            nodes: state.counts.nodes,
        });
        let lower = split.lower.max(group.lower);
        if lower == f64::INFINITY {
            // The schedule has no plan (a part of it has none).
            return Ok(None);
        }
        if let Some((objective, values)) = split.plan {
            if objective - lower <= options.mip_rel_gap * objective.abs() {
                state.gap = state
                    .gap
                    .max(((objective - lower) / objective.abs()).max(0.0));
                take_better(state, objective, values, offset, Some(&split.mends));
                return Ok(None);
            }
            if incumbent.is_none_or(|b| objective < b) {
                // A plan of the schedule: the incumbent of the groups after it.
                take_better(state, objective, values.clone(), offset, Some(&split.mends));
                mip_start = Some(values);
            }
        }
        if let Some(b) = incumbent.filter(|b| lower >= b - options.mip_rel_gap * b.abs()) {
            state.gap = state.gap.max(((b - lower) / b.abs()).max(0.0));
            return Ok(None);
        }
        if defer {
            return Ok(Some(Deferred {
                lower,
                start: mip_start,
            }));
        }
    }
    let sub_options = SolveOptions {
        time_limit_secs: remaining,
        objective_cutoff: incumbent.filter(|_| own_start.is_none()),
        mip_start,
        ..options.clone()
    };
    let mut report = Report {
        progress,
        offset,
        incumbent,
    };
    solve_whole(
        backend,
        &milp,
        &sub_options,
        options.mip_rel_gap,
        &mut report,
        state,
    )?;
    Ok(None)
}

/// Where a group's solves report: the caller's progress, their times after what ran before
/// (`offset`), their plans against the incumbent.
struct Report<'a> {
    progress: &'a mut dyn FnMut(&Progress),
    offset: f64,
    incumbent: Option<f64>,
}

/// A group's restricted model solved whole with `sub_options` (its cutoff, its start), and what
/// it finds taken: a better plan, the gap it closed within (`gap` when the backend cannot say),
/// or that the search did not end.
fn solve_whole(
    backend: &dyn MilpSolver,
    milp: &crate::milp::Milp,
    sub_options: &SolveOptions,
    gap: f64,
    report: &mut Report<'_>,
    state: &mut Progressed,
) -> Result<(), solver::SolverError> {
    let (offset, incumbent) = (report.offset, report.incumbent);
    let solution = solver::solve_checked(backend, milp, sub_options, &mut |p| {
        (report.progress)(&Progress {
            seconds: offset + p.seconds,
            primal_bound: match (p.primal_bound, incumbent) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            },
            dual_bound: None,
            nodes: p.nodes,
        })
    })?;
    state.counts.add(&solution);
    state.message = solution.message.clone().or(state.message.take());
    // With a cutoff, a backend may still return a plan at or above it: that only says there is
    // none better below it, as "infeasible" does.
    let cut_off = sub_options
        .objective_cutoff
        .zip(solution.objective)
        .is_some_and(|(cutoff, objective)| objective >= cutoff);
    match solution.status {
        SolveStatus::Optimal if cut_off => return Ok(()),
        SolveStatus::Optimal => {
            state.gap = state.gap.max(solution.stats.mip_gap.unwrap_or(gap));
        }
        // No plan in these schedules, or none better than the cutoff.
        SolveStatus::Infeasible => return Ok(()),
        _ => state.complete = false,
    }
    if cut_off {
        return Ok(());
    }
    if let (Some(objective), Some(values)) = (solution.objective, solution.values) {
        take_better(
            state,
            objective,
            values,
            offset + solution.stats.seconds,
            None,
        );
    }
    Ok(())
}

/// Makes a plan the incumbent when it is better.
fn take_better(
    state: &mut Progressed,
    objective: f64,
    values: Vec<f64>,
    seconds: f64,
    joined_by: Option<&[split::Mend]>,
) {
    if state.best.as_ref().is_none_or(|(b, _)| objective < *b) {
        state.first_plan_seconds = state.first_plan_seconds.or(Some(seconds));
        state.best = Some((objective, values));
        state.joined_by = joined_by.map(<[split::Mend]>::to_vec);
    }
}

/// How the best plan was reached when it is a split's joined plan, in words for the answer's
/// message.
fn joined_note(mends: &[split::Mend]) -> String {
    let how: Vec<&str> = mends.iter().map(|m| m.words()).collect();
    if how.is_empty() {
        "the grippers were planned one at a time and their plans joined".to_owned()
    } else {
        format!(
            "the grippers were planned one at a time and their plans joined: {}",
            how.join(", then ")
        )
    }
}

/// A group of one schedule of several grippers solved one gripper at a time ([`split`]);
/// `None` where that does not apply.
fn split_group(
    (scene, f): (&Scene, &Formulation),
    milp: &crate::milp::Milp,
    group: &Group,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    (remaining, incumbent): (Option<f64>, Option<f64>),
) -> Result<Option<split::Split>, solver::SolverError> {
    let (Some(schedule), Some(completion)) = (group.schedule.as_ref(), group.completion) else {
        return Ok(None);
    };
    if !split::applies(f) {
        return Ok(None);
    }
    let grippers = f.vars.p_ee.len();
    let distance_lower = group
        .distance_lower
        .clone()
        .unwrap_or_else(|| vec![0.0; grippers]);
    let part_options = SolveOptions {
        time_limit_secs: remaining,
        ..options.clone()
    };
    let model = split::ScheduleModel {
        scene,
        f,
        milp,
        schedule,
    };
    let known = split::ScheduleBounds {
        completion,
        distance_lower: &distance_lower,
        incumbent,
    };
    split::solve(&model, &known, backend, &part_options)
}

/// The solution the decomposition found, with its totals.
fn finish(
    f: &Formulation,
    state: Progressed,
    started: Instant,
    options: &SolveOptions,
) -> MilpSolution {
    let status = match (&state.best, state.complete) {
        (Some(_), true) => SolveStatus::Optimal,
        (Some(_), false) => SolveStatus::Feasible,
        (None, true) => SolveStatus::Infeasible,
        (None, false) if options.is_cancelled() => SolveStatus::Cancelled,
        (None, false) => SolveStatus::TimeLimit,
    };
    let mut stats = SolveStats::for_model(&f.milp);
    stats.seconds = started.elapsed().as_secs_f64();
    stats.first_plan_seconds = state.first_plan_seconds;
    stats.nodes = state.counts.nodes;
    stats.lp_iterations = state.counts.iterations;
    // Each subproblem closed within its own gap, so the whole within the largest of them.
    stats.mip_gap = (status == SolveStatus::Optimal).then_some(state.gap);
    let (objective, values) = state.best.map_or((None, None), |(o, x)| (Some(o), Some(x)));
    let proven_by_bounds = status == SolveStatus::Optimal && !state.solved;
    MilpSolution {
        status,
        values,
        objective,
        stats,
        message: state
            .message
            .or_else(|| proven_by_bounds.then(|| PROVEN_BY_BOUNDS.to_owned()))
            .or_else(|| state.joined_by.as_deref().map(joined_note)),
    }
}

/// The groups of schedules, each with its bounds (the least over its members of J_time plus
/// J_dist, and each gripper's least part of J_dist; [`StepBounds::schedule_lower_bounds`]), in
/// [`sort_groups`]' order.
fn ordered_groups(problem: &Problem<'_>) -> Vec<Group> {
    let f = problem.formulation;
    let n = problem.scene.steps();
    let held_chains = f.options.ties_held_deliveries();
    let mut out: Vec<Group> = groups(problem.schedules)
        .into_iter()
        .map(|members| {
            let member_bounds: Vec<Option<ScheduleBound>> = members
                .iter()
                .map(|s| {
                    problem
                        .bounds
                        .schedule_lower_bounds(problem.scene, s, f.steps, held_chains)
                })
                .collect();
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
fn sort_groups(groups: &mut [Group]) {
    groups.sort_by(|a, b| {
        a.lower
            .total_cmp(&b.lower)
            .then(b.has_start.cmp(&a.has_start))
    });
}

/// The most subproblems one decomposition solves: past it, schedules that share their first
/// deliveries are solved together (their windows joined).
pub const MAX_SUBPROBLEMS: usize = 120;

/// Schedules (or sequences of grasps through buffer zones) solved as one subproblem: the union
/// of their windows (`None`: some member has none, and the group is left unsolved), a lower
/// bound on the objective of their plans, and whether the start is one of them.
struct Group {
    windows: Option<Vec<Vec<GraspWindow>>>,
    lower: f64,
    /// Lower bounds on each gripper's part of J_dist (Eq. 29) in the group's plans.
    distance_lower: Option<Vec<f64>>,
    /// The group's schedule when it has one alone.
    schedule: Option<Schedule>,
    /// No plan of the group completes before this step.
    completion: Option<usize>,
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
    let head = |i: usize, k: usize| -> Vec<&[usize]> {
        schedules[i].iter().map(|o| &o[..k.min(o.len())]).collect()
    };
    grouped_by_head(schedules.len(), longest, head)
        .into_iter()
        .map(|members| members.into_iter().map(|i| &schedules[i]).collect())
        .collect()
}

/// Indices `0..count` in at most [`MAX_SUBPROBLEMS`] groups of equal `head(i, k)` (what item i
/// begins with, up to k steps of it), for the largest k ≤ `longest` that is few enough; one
/// group of all when none is. Each alone when they are few.
fn grouped_by_head<H: PartialEq>(
    count: usize,
    longest: usize,
    head: impl Fn(usize, usize) -> H,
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
        if out.len() <= MAX_SUBPROBLEMS {
            return out;
        }
    }
    vec![(0..count).collect()]
}

/// With buffer zones and one gripper, the model solved one group of sequences of grasps
/// through the zones at a time ([`crate::analysis::regrasp`]), when more than one and at most
/// [`MAX_SCHEDULES`] fit the horizon; `None` when that does not apply. Exact as the schedules
/// are: every plan that completes by the horizon has its grasps of the deliveries that must
/// move in one sequence, each inside that sequence's windows
/// ([`crate::analysis::schedule::regrasp_windows`]), so the least optimum over the groups is
/// the model's. `start` is the start's states and its column values, `completion_bound` the
/// scene's ([`StepBounds::completion`]).
pub fn solve_regrasp(
    scene: &Scene,
    (formulation, completion_bound): (&Formulation, usize),
    start: Option<(&[crate::plan::PlanStep], &[f64])>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Option<MilpSolution>, solver::SolverError> {
    use crate::analysis::{regrasp, schedule};
    let horizon = formulation.steps;
    let held_chains = formulation.options.ties_held_deliveries();
    let mut sequences: Vec<Vec<regrasp::Grasp>> = Vec::new();
    let finished = regrasp::for_each_sequence(scene, horizon, held_chains, &mut |seq| {
        sequences.push(seq.to_vec());
        sequences.len() <= MAX_SCHEDULES
    });
    if finished != Some(true) || sequences.len() < 2 {
        return Ok(None);
    }
    let keys: Vec<Vec<(usize, Option<usize>)>> = sequences
        .iter()
        .map(|s| s.iter().map(|g| (g.j, g.zone)).collect())
        .collect();
    let start_key = start.map(|(steps, _)| release_sequence(scene, steps));
    // Every plan of a group completes no earlier than the completion bound.
    let lower = completion_bound as f64 / (scene.steps() + 1) as f64;
    let longest = keys.iter().map(Vec::len).max().unwrap_or(0);
    let head = |i: usize, k: usize| &keys[i][..k.min(keys[i].len())];
    let mut groups: Vec<Group> = grouped_by_head(keys.len(), longest, head)
        .into_iter()
        .map(|members| {
            let mut windows = schedule::closed_for_sequences(scene, horizon);
            for &m in &members {
                schedule::open_sequence(&sequences[m], horizon, &mut windows);
            }
            Group {
                windows: Some(vec![windows]),
                lower,
                distance_lower: None,
                schedule: None,
                completion: Some(completion_bound),
                has_start: start_key
                    .as_ref()
                    .is_some_and(|k| members.iter().any(|&m| keys[m] == *k)),
            }
        })
        .collect();
    sort_groups(&mut groups);
    let values = start.map(|(_, x)| x);
    solve_groups(
        (scene, formulation, &|_: &Schedule| None),
        groups,
        values,
        backend,
        options,
        progress,
    )
    .map(Some)
}

/// Gripper 0's releases in `steps`, in order: the delivery, and the zone it is set down in
/// (`None`: placed on its target), as [`crate::analysis::regrasp::Grasp`] names them.
fn release_sequence(scene: &Scene, steps: &[crate::plan::PlanStep]) -> Vec<(usize, Option<usize>)> {
    use crate::plan::Action;
    let mut out = Vec::new();
    for step in steps {
        let Some(state) = step.end_effectors.first() else {
            continue;
        };
        let Some(j) = state
            .delivery
            .as_deref()
            .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
        else {
            continue;
        };
        let at = step.deliveries[j];
        match state.action {
            Action::Place => out.push((j, None)),
            Action::SetDown => {
                out.push((j, scene.zone_holding(j, at, crate::geometry::PROOF_SLACK_M)));
            }
            _ => {}
        }
    }
    out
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

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::solver::HighsSolver;

    /// Solves `cut` whole and one group of `schedules` at a time: both optimal, the same
    /// objective within the gap. Returns the decomposition's solution.
    fn parts_match_whole(
        scene: &Scene,
        bounds: &StepBounds,
        cut: &Formulation,
        schedules: &[Schedule],
    ) -> MilpSolution {
        let options = SolveOptions::default();
        let whole =
            solver::solve_checked(&HighsSolver, &cut.milp, &options, &mut |_| {}).expect("solves");
        let problem = Problem {
            scene,
            formulation: cut,
            bounds,
            schedules,
            start: None,
        };
        let parts = solve(&problem, &HighsSolver, &options, &mut |_| {}).expect("solves");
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
        parts
    }

    #[test]
    fn a_plan_the_bounds_prove_alone_says_no_solver_ran() {
        // The bench's d4-i001 (one gripper, four deliveries): every schedule's bound meets the
        // constructive plan within the gap, so the answer is proven with no solve and says so;
        // d4-i000 needs a solve and says nothing of the kind.
        let request = crate::pipeline::SolveRequest::fast(crate::formulation::Model::Hard);
        let note = |index: usize| {
            let scene = crate::test_support::bench_instance(4, index, 60, 1);
            let plan = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
            assert_eq!(plan.status, SolveStatus::Optimal);
            assert!(plan.verified, "{:?}", plan.violations);
            (plan.stats.nodes, plan.message)
        };
        assert_eq!(note(1), (Some(0), Some(PROVEN_BY_BOUNDS.to_owned())));
        let (nodes, message) = note(0);
        assert!(nodes.is_some_and(|n| n > 0), "{nodes:?}");
        assert_eq!(message, None);
    }

    /// How far two exact optima may differ (relative): the solvers' own tolerances.
    const EXACT_AGREE: f64 = 1e-7;

    #[test]
    fn a_group_its_split_leaves_open_is_solved_whole_after_the_others() {
        // g2-d2-i006 two steps past its bound, every solve asked to close exactly: no joined plan
        // is within that gap of its split's bound, so each split leaves its group open, and the
        // group is solved whole in the second pass, after every split. The least optimum is the
        // whole model's, to the solver's tolerance, not a joined plan's (within 1e-4 of it).
        let scene = crate::test_support::bench_instance(2, 6, 20, 2);
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion + 2);
        let schedules = worth_it(&bounds, &cut).expect("decomposes with two grippers");
        let exact = SolveOptions {
            mip_rel_gap: 0.0,
            ..SolveOptions::default()
        };
        let whole =
            solver::solve_checked(&HighsSolver, &cut.milp, &exact, &mut |_| {}).expect("solves");
        let optimum = whole.objective.expect("an optimum");
        let problem = Problem {
            scene: &scene,
            formulation: &cut,
            bounds: &bounds,
            schedules: &schedules,
            start: None,
        };
        let parts = solve(&problem, &HighsSolver, &exact, &mut |_| {}).expect("solves");
        assert_eq!(parts.status, SolveStatus::Optimal);
        // The best plan is the whole solve's, not a joined one: no note of a join.
        assert!(parts.message.is_none(), "{:?}", parts.message);
        let objective = parts.objective.expect("a plan");
        assert!(
            (objective - optimum).abs() <= EXACT_AGREE * optimum.abs(),
            "{objective} against the whole model's {optimum}"
        );
    }

    #[test]
    fn one_schedule_at_a_time_gives_the_whole_models_optimum() {
        // Three deliveries over the wall at the completion bound: several orders fit, each
        // pinned. The least optimum over them must be the model's.
        let scene = crate::test_support::scene("three-deliveries");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion);
        let schedules = worth_it(&bounds, &cut).expect("several pinned schedules");
        assert!(schedules.len() > 1);
        let parts = parts_match_whole(&scene, &bounds, &cut, &schedules);
        let values = parts.values.expect("values");
        assert!(cut
            .milp
            .check(&values, crate::start::MILP_CHECK_TOLERANCE)
            .is_empty());
        // Grouped schedules (the way many are solved) give it too.
        let grouped = groups(&schedules);
        assert!(grouped.iter().map(Vec::len).sum::<usize>() == schedules.len());
    }

    #[test]
    fn two_grippers_decompose_at_any_slack_and_keep_the_optimum() {
        // The bench's two-gripper instance g2-d2-i006, at the horizon its constructive start
        // completes at (two steps past the bound): there the schedules have slack, so one
        // gripper's rule (slack ≤ 1) would not decompose; with two it does, and the least
        // optimum over the schedules is the model's.
        let scene = crate::test_support::bench_instance(2, 6, 20, 2);
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let horizon = bounds.completion + 2;
        let cut = crate::test_support::tightened_cut(&scene, horizon);
        let (_, slack) = bounds
            .schedules_that_fit(cut.steps, MAX_SCHEDULES)
            .expect("schedules");
        assert!(
            slack > MAX_SLACK_STEPS,
            "slack {slack} at horizon {horizon}"
        );
        let schedules = worth_it(&bounds, &cut).expect("decomposes with two grippers");
        let parts = parts_match_whole(&scene, &bounds, &cut, &schedules);
        // The answer says how it was reached: a split's joined plan, and how it was mended.
        let message = parts.message.expect("a note on the answer");
        assert!(
            message.starts_with("the grippers were planned one at a time"),
            "{message}"
        );
    }
}
