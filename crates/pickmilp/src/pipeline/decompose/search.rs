//! The groups solved in turn against the incumbent: each group's bound checked first (one the
//! incumbent meets within the gap is never solved), a group of one schedule of several grippers
//! split one gripper at a time ([`super::super::split`]), the rest solved whole with the
//! incumbent as cutoff.

use web_time::Instant;

use super::groups::Group;
use super::PROVEN_BY_BOUNDS;
use crate::analysis::schedule::Schedule;
use crate::formulation::{restricted, Formulation};
use crate::milp::Milp;
use crate::pipeline::schedule_rows;
use crate::pipeline::split;
use crate::scene::Scene;
use crate::solver::{
    self, MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus,
};

/// Builds a start for one schedule, if it can.
pub(super) type Starter<'a> = &'a dyn Fn(&Schedule) -> Option<Vec<f64>>;

/// What every group of one decomposition shares: the scene, the model cut at its horizon, the
/// problem's start, how a schedule's own start is built, the backend and its settings.
pub(super) struct Search<'a> {
    /// The scene.
    pub(super) scene: &'a Scene,
    /// The model, cut at the horizon.
    pub(super) f: &'a Formulation,
    /// The start's column values, if any: the first incumbent.
    pub(super) start: Option<&'a [f64]>,
    /// A start of one schedule's own.
    pub(super) starter: Starter<'a>,
    /// The backend of every solve.
    pub(super) backend: &'a dyn MilpSolver,
    /// The caller's settings: its time limit is the whole search's.
    pub(super) options: &'a SolveOptions,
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
    /// The least bound of the groups whose turn ended unproven or never came (+∞ while none):
    /// every plan not ruled out is in one of them.
    open_lower: f64,
}

impl Progressed {
    /// A lower bound on every plan of the problem, with `waiting` the least bound of the groups
    /// still to come: those left open and waiting, and the best plan less the largest gap a
    /// settled group was ruled out within (each was beaten by an incumbent no better than the
    /// best is now). −∞ without a plan while some group is open (its plans are unknown below
    /// its bound, which is the term then).
    fn lower_bound(&self, waiting: f64, gap_tolerance: f64) -> f64 {
        let settled = self.best.as_ref().map_or(f64::INFINITY, |(b, _)| {
            b - self.gap.max(gap_tolerance) * b.abs()
        });
        self.open_lower.min(waiting).min(settled)
    }
}

/// One group's turn: the group, what its split left for its whole solve (its second turn), and
/// whether a split that leaves it open defers its whole solve (the first pass).
struct Turn<'a> {
    group: &'a Group,
    deferred: Option<Deferred>,
    defer: bool,
}

/// A turn's time: what is left of the caller's limit (`None`: no limit), and the seconds since
/// the search started, which its solves' progress is reported after.
#[derive(Clone, Copy)]
struct Clock {
    remaining: Option<f64>,
    offset: f64,
}

impl Clock {
    /// The clock after `secs` more were spent.
    fn after(self, secs: f64) -> Self {
        Self {
            remaining: self.remaining.map(|r| r - secs),
            offset: self.offset + secs,
        }
    }
}

/// What a group's split left open for its whole solve: the bound it proved and the plan it
/// joined, if any.
struct Deferred {
    lower: f64,
    start: Option<Vec<f64>>,
}

impl Search<'_> {
    /// Solves each group's restricted model in turn (in `sort_groups`' order), each after the
    /// first with the incumbent as its cutoff, skipping the groups whose bound the incumbent
    /// meets. A group whose split leaves it open is solved whole after every group's split: a
    /// plan joined in a later group may prune it (two grippers, four deliveries: 25 s → 14 s on
    /// `g2-d4-i000`).
    pub(super) fn solve_groups(
        &self,
        groups: Vec<Group>,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, solver::SolverError> {
        let started = Instant::now();
        let options = self.options;
        let mut state = Progressed {
            best: self
                .start
                .map(|x| (self.f.milp.objective_value(x), x.to_vec())),
            complete: true,
            gap: 0.0,
            counts: split::Tally::new(),
            first_plan_seconds: self.start.map(|_| 0.0),
            message: None,
            solved: false,
            joined_by: None,
            open_lower: f64::INFINITY,
        };
        // First every group's split (cheap), then the whole solves of the groups whose split
        // left them open: a plan joined in a later group may prune an earlier one.
        let mut open = Vec::new();
        // The least bound of the groups in `open`.
        let mut deferred_lower = f64::INFINITY;
        let mut passes = groups
            .into_iter()
            .map(|g| (g, None))
            .collect::<Vec<(Group, Option<Deferred>)>>();
        let mut stopped = false;
        for pass in 0..2 {
            let turns = std::mem::take(&mut passes);
            // The least bound from each turn on (the groups come by bound, but a split may
            // have raised a deferred one's).
            let mut from_here: Vec<f64> = turns.iter().map(|(g, d)| turn_lower(g, d)).collect();
            for k in (0..from_here.len().saturating_sub(1)).rev() {
                from_here[k] = from_here[k].min(from_here[k + 1]);
            }
            for (k, (group, deferred)) in turns.into_iter().enumerate() {
                // Exact within the gap: every plan of the group costs at least its bound; the
                // gap this leaves is the answer's too.
                let lower = turn_lower(&group, &deferred);
                let beaten = state.best.as_ref().and_then(|(b, _)| {
                    (lower >= b - options.mip_rel_gap * b.abs())
                        .then(|| solver::relative_gap(*b, lower))
                });
                if let Some(gap) = beaten {
                    state.gap = state.gap.max(gap);
                    continue;
                }
                let clock = Clock {
                    remaining: options
                        .time_limit_secs
                        .map(|limit| limit - started.elapsed().as_secs_f64()),
                    offset: started.elapsed().as_secs_f64(),
                };
                if options.is_cancelled() || clock.remaining.is_some_and(|r| r <= 0.0) {
                    state.complete = false;
                    state.open_lower = state.open_lower.min(from_here[k]).min(deferred_lower);
                    stopped = true;
                    break;
                }
                state.solved = true;
                // What every plan costs at least while this group is solved: the groups settled
                // so far were beaten by incumbents no better than the one now.
                let floor =
                    state.lower_bound(from_here[k].min(deferred_lower), options.mip_rel_gap);
                let turn = Turn {
                    group: &group,
                    deferred,
                    defer: pass == 0,
                };
                let mut report = |p: &Progress| {
                    progress(&Progress {
                        dual_bound: Some(floor).filter(|d| d.is_finite()),
                        ..*p
                    })
                };
                if let Some(d) = self.solve_group(turn, clock, &mut state, &mut report)? {
                    deferred_lower = deferred_lower.min(d.lower);
                    open.push((group, Some(d)));
                }
            }
            if stopped {
                break;
            }
            passes = std::mem::take(&mut open);
            deferred_lower = f64::INFINITY;
        }
        Ok(finish(self.f, state, started, options))
    }

    /// Solves one group's restricted model with the incumbent as cutoff, and takes what it
    /// finds. A group of one schedule of several grippers is split first ([`split`]); where
    /// that leaves it open and the turn defers, its whole solve is left for later and what the
    /// split found is returned; a deferred group's whole solve starts from its split's plan
    /// where that is still the incumbent.
    fn solve_group(
        &self,
        turn: Turn<'_>,
        clock: Clock,
        state: &mut Progressed,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<Option<Deferred>, solver::SolverError> {
        let (f, group, options) = (self.f, turn.group, self.options);
        // Every plan of the group costs at least this; raised by what its split proves.
        let mut group_lower = turn_lower(group, &turn.deferred);
        let Some(windows) = group.windows.as_ref() else {
            state.complete = false;
            state.open_lower = state.open_lower.min(group.lower);
            return Ok(None);
        };
        let mut milp = restricted(f, windows);
        if let Some(parts) = &group.distance_lower {
            schedule_rows::add_distance_bounds(f, parts, &mut milp);
        }
        let incumbent = state.best.as_ref().map(|(o, _)| *o);
        let own_start = self.start.filter(|_| group.has_start).map(<[f64]>::to_vec);
        // A group of one schedule gets a start of its own where one is built and it beats the
        // incumbent (a backend without heuristics, microlp, may otherwise search long for any
        // plan).
        let better_start = || {
            let schedule = group.schedule.as_ref()?;
            (self.starter)(schedule)
                .filter(|x| incumbent.is_none_or(|b| f.milp.objective_value(x) < b))
        };
        let mut mip_start = own_start.clone().or_else(better_start);
        let split_started = Instant::now();
        let split = match &turn.deferred {
            Some(_) => None,
            None => self.split_group(&milp, group, clock.remaining, incumbent)?,
        };
        let clock = clock.after(split_started.elapsed().as_secs_f64());
        if let Some(d) = turn.deferred {
            // The split's plan became the incumbent when it was the best. The group of the
            // problem's start is solved without cutoff: that plan, while still the incumbent,
            // is its start. The others are cut off at the incumbent, and a start must beat it
            // (at the cutoff, HiGHS may stop at its start within its absolute gap).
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
                seconds: clock.offset,
                primal_bound: [joined, incumbent].into_iter().flatten().reduce(f64::min),
                dual_bound: None,
                nodes: state.counts.nodes,
            });
            let lower = split.lower.max(group.lower);
            group_lower = group_lower.max(lower);
            if lower == f64::INFINITY {
                // The schedule has no plan (a part of it has none).
                return Ok(None);
            }
            if let Some((objective, values)) = split.plan {
                if objective - lower <= options.mip_rel_gap * objective.abs() {
                    state.gap = state.gap.max(solver::relative_gap(objective, lower));
                    take_better(state, objective, values, clock.offset, Some(&split.mends));
                    return Ok(None);
                }
                if incumbent.is_none_or(|b| objective < b) {
                    // A plan of the schedule: the incumbent of the groups after it.
                    take_better(
                        state,
                        objective,
                        values.clone(),
                        clock.offset,
                        Some(&split.mends),
                    );
                    mip_start = Some(values);
                }
            }
            if let Some(b) = incumbent.filter(|b| lower >= b - options.mip_rel_gap * b.abs()) {
                state.gap = state.gap.max(solver::relative_gap(b, lower));
                return Ok(None);
            }
            if turn.defer {
                return Ok(Some(Deferred {
                    lower,
                    start: mip_start,
                }));
            }
        }
        let sub_options = SolveOptions {
            time_limit_secs: clock.remaining,
            objective_cutoff: incumbent.filter(|_| own_start.is_none()),
            mip_start,
            // A subproblem's presolved size is not the model's (the answer reports none), and
            // HiGHS would presolve each one again for it.
            report_presolved_size: false,
            ..options.clone()
        };
        let mut report = Report {
            progress,
            offset: clock.offset,
            incumbent,
        };
        let proven = solve_whole(
            self.backend,
            &milp,
            &sub_options,
            options.mip_rel_gap,
            &mut report,
            state,
        )?;
        if !proven {
            state.open_lower = state.open_lower.min(group_lower);
        }
        Ok(None)
    }

    /// A group of one schedule of several grippers solved one gripper at a time ([`split`]),
    /// with `remaining` seconds and below `incumbent`; `None` where that does not apply.
    fn split_group(
        &self,
        milp: &Milp,
        group: &Group,
        remaining: Option<f64>,
        incumbent: Option<f64>,
    ) -> Result<Option<split::Split>, solver::SolverError> {
        let (Some(schedule), Some(completion)) = (group.schedule.as_ref(), group.completion) else {
            return Ok(None);
        };
        if !split::applies(self.f) {
            return Ok(None);
        }
        let grippers = self.f.vars.p_ee.len();
        let distance_lower = group
            .distance_lower
            .clone()
            .unwrap_or_else(|| vec![0.0; grippers]);
        let part_options = SolveOptions {
            time_limit_secs: remaining,
            report_presolved_size: false,
            ..self.options.clone()
        };
        let model = split::ScheduleModel {
            scene: self.scene,
            f: self.f,
            milp,
            schedule,
        };
        let known = split::ScheduleBounds {
            completion,
            distance_lower: &distance_lower,
            incumbent,
        };
        split::solve(&model, &known, self.backend, &part_options)
    }
}

/// The bound of a group's turn: its own, or what its split proved.
fn turn_lower(group: &Group, deferred: &Option<Deferred>) -> f64 {
    deferred.as_ref().map_or(group.lower, |d| d.lower)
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
/// or that the search did not end. Whether it ended proven (optimal, infeasible or cut off).
fn solve_whole(
    backend: &dyn MilpSolver,
    milp: &Milp,
    sub_options: &SolveOptions,
    gap: f64,
    report: &mut Report<'_>,
    state: &mut Progressed,
) -> Result<bool, solver::SolverError> {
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
    let proven = match solution.status {
        SolveStatus::Optimal if cut_off => return Ok(true),
        SolveStatus::Optimal => {
            state.gap = state.gap.max(solution.stats.mip_gap.unwrap_or(gap));
            true
        }
        // No plan in these schedules, or none better than the cutoff.
        SolveStatus::Infeasible => return Ok(true),
        _ => {
            state.complete = false;
            false
        }
    };
    if cut_off {
        return Ok(proven);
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
    Ok(proven)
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
    // Stopped: what every plan costs at least, from the groups left open; with a plan, how far
    // from the best it can be.
    if !state.complete {
        let lower = state.lower_bound(f64::INFINITY, options.mip_rel_gap);
        if lower.is_finite() {
            stats.objective_bound = Some(lower);
            stats.mip_gap = state
                .best
                .as_ref()
                .map(|(b, _)| solver::relative_gap(*b, lower));
        }
    }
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
