//! One gripper's part of a split schedule, solved: the part's model (its rows, its costs, no
//! completion before a step), how its solve ended, and the clock every solve of a split shares.

use super::bound::{part_answer, PartAnswer};
use super::{Part, Tally};
use crate::formulation::Formulation;
use crate::milp::Milp;
use crate::solver::{MilpSolver, SolveOptions, SolveStatus, SolverError};

/// Gripper `i`'s part of `milp`: the rows whose unfixed columns are its own or shared, the
/// cost of its own and the shared columns only, and C_t = 0 for t < `not_before`.
pub(super) fn part_model(
    f: &Formulation,
    milp: &Milp,
    parts: &[Part],
    i: usize,
    not_before: usize,
) -> Milp {
    let own = |c: usize| matches!(parts[c], Part::Shared) || parts[c] == Part::Gripper(i);
    let fixed = |c: usize| milp.columns[c].lower == milp.columns[c].upper;
    let mut out = milp.clone();
    out.rows
        .retain(|r| r.terms.iter().all(|&(c, _)| own(c) || fixed(c)));
    // Each cost in the one part it belongs to (a fixed column's too), so that the parts'
    // objectives add up to the whole's with J_time counted once per part.
    for (c, cost) in out.objective.iter_mut().enumerate() {
        if !own(c) {
            *cost = 0.0;
        }
    }
    for &c in &f.vars.complete[..not_before.min(f.vars.complete.len())] {
        out.columns[c].upper = out.columns[c].upper.min(0.0);
        out.columns[c].lower = out.columns[c].lower.min(0.0);
    }
    out
}

/// `plan` (gripper `i`'s plan alone, the others still) as a start of its part `model` (the
/// columns labelled by `parts`): the columns of no row of the part within their bounds, the completion
/// flags C_t set from the first step at or after `not_before` at which every row of the part
/// holds; `None` when none does. Checked row by row, so a start is a plan of the part.
///
/// Why: a part's bound (its J_dist row, [`crate::pipeline::schedule_rows`]) is often within its
/// gap of its optimum, but without a plan HiGHS searches for one: a gripper with slack and one
/// delivery took 60–70 nodes (0.7–1.1 s) to a plan its fastest plan was as good as.
fn part_start(
    f: &Formulation,
    model: &Milp,
    parts: &[Part],
    i: usize,
    plan: &[f64],
    not_before: usize,
) -> Option<Vec<f64>> {
    let own = |c: usize| matches!(parts[c], Part::Shared) || parts[c] == Part::Gripper(i);
    let mut x = plan.to_vec();
    for (c, col) in model.columns.iter().enumerate() {
        if !own(c) {
            x[c] = x[c].clamp(col.lower, col.upper);
        }
    }
    let flags = &f.vars.complete;
    (not_before..flags.len()).find_map(|from| {
        for (t, &c) in flags.iter().enumerate() {
            x[c] = if t >= from { 1.0 } else { 0.0 };
        }
        model
            .check(&x, crate::start::MILP_CHECK_TOLERANCE)
            .is_empty()
            .then(|| x.clone())
    })
}

/// How a part's solve ended.
pub(super) enum Ended {
    /// Proven optimal within its gap.
    Optimal(PartAnswer),
    /// No plan: neither has the schedule.
    Infeasible,
    /// No plan below the cutoff it was given: its bound is at least that.
    CutOff,
    /// Stopped first (the time limit, a cancel) or not proven.
    Unproven,
}

/// The least share of the gap a part is asked to close, as a fraction of the whole's gap per
/// gripper: a quarter of an even share.
const LEAST_SHARE: f64 = 4.0;

/// What solving one part needs beside the part: the model, the backend, the clock and the
/// schedule's J_time and distance bounds (for the share of the gap each part is asked to close).
pub(super) struct PartSolver<'a> {
    /// The model the parts are of.
    pub f: &'a Formulation,
    /// The backend of every solve.
    pub backend: &'a dyn MilpSolver,
    /// The caller's options.
    pub options: &'a SolveOptions,
    /// What is left of the caller's time.
    pub clock: Clock<'a>,
    /// J_time at the schedule's earliest completion.
    pub time: f64,
    /// Each gripper's least J_dist in the schedule.
    pub distance_lower: &'a [f64],
}

/// One part to solve: gripper `gripper`'s part of `milp` (labelled by `parts`) with C_t = 0
/// before `not_before`, to close `share` of the objective, below `cutoff` if given.
pub(super) struct PartAsk<'a> {
    /// The model the part is cut from (the schedule's, or it with resting deliveries).
    pub milp: &'a Milp,
    /// Which part each of `milp`'s columns belongs to.
    pub parts: &'a [Part],
    /// The part's gripper.
    pub gripper: usize,
    /// No completion before this step.
    pub not_before: usize,
    /// The objective's share of the gap the part is asked to close.
    pub share: f64,
    /// Only plans below this are worth having.
    pub cutoff: Option<f64>,
    /// The gripper's plan alone (the others still), as column values of `milp`, where one was
    /// built: the part's start once its completion flags are set ([`part_start`]).
    pub plan: Option<&'a [f64]>,
}

impl PartSolver<'_> {
    /// The part `ask` describes, solved to close its share of the objective (at least a
    /// [`LEAST_SHARE`] of an even share of the gap).
    pub(super) fn solve(&self, ask: &PartAsk<'_>, tally: &mut Tally) -> Result<Ended, SolverError> {
        let PartAsk {
            milp,
            parts,
            gripper: i,
            not_before,
            share,
            cutoff,
            plan,
        } = *ask;
        let Some(left) = self.clock.left() else {
            return Ok(Ended::Unproven);
        };
        let model = part_model(self.f, milp, parts, i, not_before);
        let estimate = self.time + self.distance_lower.get(i).copied().unwrap_or(0.0);
        // Never nothing: a part asked to close exactly may search long; where the parts leave
        // more than the whole's gap, the caller solves the schedule whole.
        let gap = self.options.mip_rel_gap;
        let least = gap / (LEAST_SHARE * self.f.vars.p_ee.len() as f64);
        let part_options = SolveOptions {
            mip_rel_gap: (share / estimate).clamp(least, gap),
            objective_cutoff: cutoff,
            // A start at or above the cutoff proves nothing the cutoff does not.
            mip_start: plan
                .and_then(|x| part_start(self.f, &model, parts, i, x, not_before))
                .filter(|x| cutoff.is_none_or(|c| model.objective_value(x) < c)),
            ..left
        };
        let s = self.backend.solve(&model, &part_options, &mut |_| {})?;
        tally.add(&s);
        Ok(match s.status {
            SolveStatus::Infeasible if cutoff.is_some() => Ended::CutOff,
            SolveStatus::Infeasible => Ended::Infeasible,
            _ => part_answer(self.f, &model, s, part_options.mip_rel_gap)
                .map(|mut a| {
                    // At or above its cutoff a plan says only that none lies below it: HiGHS
                    // keeps such a plan but prunes by the cutoff, so its gap says nothing of
                    // the part's optimum there (microlp ignores the cutoff: its bound stands).
                    if let Some(c) = cutoff.filter(|&c| a.objective >= c) {
                        a.bound = a.bound.min(c);
                    }
                    a
                })
                .map_or(Ended::Unproven, Ended::Optimal),
        })
    }
}

/// The time a split may take: each solve gets what is left of the caller's limit, without
/// cutoff or start (the parts are other models than the caller's).
pub(super) struct Clock<'a> {
    /// The caller's options.
    pub options: &'a SolveOptions,
    /// When the split started.
    pub started: web_time::Instant,
}

impl Clock<'_> {
    /// The options of the next solve; `None` when no time is left or the solve was cancelled.
    pub(super) fn left(&self) -> Option<SolveOptions> {
        let elapsed = self.started.elapsed().as_secs_f64();
        let time_limit_secs = self.options.time_limit_secs.map(|l| l - elapsed);
        if self.options.is_cancelled() || time_limit_secs.is_some_and(|t| t <= 0.0) {
            return None;
        }
        Some(SolveOptions {
            time_limit_secs,
            objective_cutoff: None,
            mip_start: None,
            ..self.options.clone()
        })
    }
}
