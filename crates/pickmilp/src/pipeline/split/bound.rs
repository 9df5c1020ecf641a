//! The bounds a split's parts give its schedule: each part's answer read from its solve, the
//! cutoff that lets the last part prune the schedule, and the least objective of a plan of the
//! schedule from the parts' bounds (the argument is in the module doc of [`super`]).

use super::Aligned;
use crate::formulation::Formulation;
use crate::milp::Milp;
use crate::solver::SolveStatus;

/// One part's answer: its dual bound, its completion step and its values.
pub(super) struct PartAnswer {
    /// Its dual bound: no plan of the part costs less.
    pub bound: f64,
    /// Its plan's objective.
    pub objective: f64,
    /// The branch-and-bound nodes its solve took.
    pub nodes: u64,
    /// The step its plan completes at.
    pub completion: usize,
    /// Its plan's column values.
    pub values: Vec<f64>,
}

/// J_time (Eq. 28) of a plan that completes at `step`, as the model counts it (its constant
/// less the flags C_t, t ≥ `step`); `None` past the horizon, where no plan completes.
pub(super) fn time_term(f: &Formulation, step: usize) -> Option<f64> {
    let flags = f.vars.complete.get(step..)?;
    Some(f.milp.objective_constant + flags.iter().map(|&c| f.milp.objective[c]).sum::<f64>())
}

/// What the last part is asked when an incumbent is known: a cutoff such that a part with no
/// plan below it leaves every plan of the schedule that completes at `completion` at `lower` or
/// above (the incumbent less the gap: the caller then prunes the schedule).
#[derive(Clone, Copy)]
pub(super) struct PruneTarget {
    /// The cutoff the last part is solved with.
    pub cutoff: f64,
    /// What a part with no plan below it proves of the schedule.
    pub lower: f64,
}

/// How far above the target a cutoff is set: HiGHS prunes a node whose LP bound reaches the
/// cutoff, and that bound holds within its LP tolerances (1e-7), so "no plan below the
/// cutoff" proves the target with this to spare. Relative to the objective, at least 1.
const CUTOFF_MARGIN: f64 = 1e-5;

/// The [`PruneTarget`] of the last part, from the other parts' bounds β_i: every plan of the
/// schedule that completes at T = `completion` costs at least Σ_i β_i − (k − 1) J_time(T) (the
/// module doc), whatever step the parts' own plans completed at. `None` without an incumbent.
pub(super) fn prune_target(
    f: &Formulation,
    answers: &[Option<PartAnswer>],
    completion: usize,
    incumbent: Option<f64>,
    mip_rel_gap: f64,
) -> Option<PruneTarget> {
    let b = incumbent?;
    let time = time_term(f, completion)?;
    let others: Vec<&PartAnswer> = answers.iter().flatten().collect();
    let lower = b - mip_rel_gap * b.abs();
    let others_bound: f64 = others.iter().map(|a| a.bound).sum();
    let cutoff =
        lower - others_bound + others.len() as f64 * time + CUTOFF_MARGIN * b.abs().max(1.0);
    Some(PruneTarget { cutoff, lower })
}

/// A part's answer read from its solve: `None` unless proven optimal. `asked_gap` is the gap it
/// was asked to close, taken where the backend does not say which it closed.
pub(super) fn part_answer(
    f: &Formulation,
    model: &Milp,
    s: crate::solver::MilpSolution,
    asked_gap: f64,
) -> Option<PartAnswer> {
    let (SolveStatus::Optimal, Some(values)) = (s.status, s.values) else {
        return None;
    };
    let objective = model.objective_value(&values);
    // The gap the backend closed to (its claim, as "optimal" is).
    let gap = s.stats.mip_gap.unwrap_or(asked_gap).max(0.0);
    let completion = f
        .vars
        .complete
        .iter()
        .position(|&c| values[c] > 0.5)
        .unwrap_or(f.vars.complete.len());
    Some(PartAnswer {
        nodes: s.stats.nodes.unwrap_or(0),
        bound: s.objective.unwrap_or(objective).min(objective) - gap * objective.abs(),
        objective,
        completion,
        values,
    })
}

/// The least objective of a plan of the schedule, from the parts' answers aligned at the
/// completion `aligned.last` (see the module doc): the least over plans completing at `last`,
/// later, and earlier than it down to `completion` (those ruled out when the bound
/// `aligned.latest_bound` of the part `aligned.latest` that ended at `last` in its solve from
/// `completion` is above any plan of it completing before `last`).
pub(super) fn lower_bound(
    f: &Formulation,
    aligned: &Aligned,
    completion: usize,
    distance_lower: &[f64],
) -> f64 {
    let Aligned {
        answers,
        last,
        latest,
        latest_bound,
    } = aligned;
    let (last, latest, latest_bound) = (*last, *latest, *latest_bound);
    let k = answers.len() as f64;
    let distance_floor: f64 = distance_lower.iter().sum();
    let at_last = time_term(f, last).map_or(f64::INFINITY, |time| {
        answers.iter().map(|a| a.bound).sum::<f64>() - (k - 1.0) * time
    });
    let later = time_term(f, last + 1).map_or(f64::INFINITY, |time| time + distance_floor);
    let earlier_ruled_out = last == completion
        || time_term(f, last - 1)
            .is_some_and(|time| latest_bound > time + most_distance(f, latest));
    let earlier = match time_term(f, completion) {
        Some(time) if !earlier_ruled_out => time + distance_floor,
        _ => f64::INFINITY,
    };
    at_last.min(later).min(earlier)
}

/// The most gripper `i`'s part of J_dist can be: every step at its top speed on every axis.
fn most_distance(f: &Formulation, i: usize) -> f64 {
    f.vars.speed_slack[i]
        .iter()
        .zip(&f.vars.v_ee[i])
        .map(|(u, v)| {
            (0..3)
                .map(|a| {
                    let col = &f.milp.columns[v[a]];
                    f.milp.objective[u[a]] * col.lower.abs().max(col.upper.abs())
                })
                .sum::<f64>()
        })
        .sum()
}
