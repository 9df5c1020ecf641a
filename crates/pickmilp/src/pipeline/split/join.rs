//! The parts' plans of a split schedule joined into one plan of the schedule, and mended where
//! the grippers meet.
//!
//! Why: each part is planned without the other grippers, so the joined plan may collide. Most
//! collisions are mended cheaply: the coupling columns solved for with the rest fixed (a few
//! hundredths of a second), one gripper waiting a few steps ([`super::wait`], milliseconds), the
//! pinned gripper planned again among the others' plans (0.01–0.07 s), or the part of a gripper
//! with slack solved again with the others' deliveries that rest where they start (a part does
//! not see them otherwise: two grippers, three deliveries, about a second). Planning the gripper
//! with slack again among the others' plans, with its grasp windows whole, finds a plan where
//! the others do not, in 1.7–3.7 s; it comes last.
//!
//! Exact: every plan returned is a solution of the schedule's restricted model (solved for with
//! columns fixed, or derived and checked row by row). The split's bound, not these plans, is what
//! proves a schedule's optimum.

use super::bound::PartAnswer;
use super::part::Clock;
use super::{wait, Part, ScheduleModel, Tally};
use crate::milp::{Column, ColumnKind};
use crate::solver::{MilpSolver, SolveOptions, SolveStatus, SolverError};

/// A plan of the schedule: its objective and its column values.
pub(super) type Joined = (f64, Vec<f64>);

/// Solves gripper `i`'s part again with the others' resting deliveries in it; `None` when that
/// gives no proven plan.
pub(super) type Again<'a> =
    &'a mut dyn FnMut(usize, &mut Tally) -> Result<Option<PartAnswer>, SolverError>;

/// What the join may spend and what it must beat: the clock, the backend, the incumbent's
/// objective and the split's bound.
pub(super) struct Limits<'a> {
    /// What is left of the caller's time.
    pub clock: &'a Clock<'a>,
    /// The backend of every solve.
    pub backend: &'a dyn MilpSolver,
    /// The best plan's objective so far, if any: a plan is only worth having below it.
    pub incumbent: Option<f64>,
    /// The split's bound: a plan within the gap of it ends the join.
    pub lower: f64,
}

/// The parts' plans (`answers`, the columns labelled by `parts`) joined into a plan of
/// `model.milp` (the model restricted to its schedule), mended in
/// the order of the module doc until one is within the gap of the bound; the best plan found
/// below the incumbent, or `None`, and what gave the plan that ended the join (empty when none
/// came within the gap).
pub(super) fn join(
    model: &ScheduleModel<'_>,
    parts: &[Part],
    answers: &[PartAnswer],
    again: Again<'_>,
    limits: &Limits<'_>,
    tally: &mut Tally,
) -> Result<(Option<Joined>, Vec<Mend>), SolverError> {
    let milp = model.milp;
    let gap = limits.clock.options.mip_rel_gap;
    let within = |o: f64| o - limits.lower <= gap * o.abs();
    let mut best: Option<Joined> = None;
    let keep = |plan: Option<Joined>, best: &mut Option<Joined>| {
        let Some((objective, x)) = plan else {
            return false;
        };
        if cutoff(limits.incumbent, best).is_none_or(|c| objective < c) {
            *best = Some((objective, x));
        }
        within(objective)
    };
    let values: Vec<&[f64]> = answers.iter().map(|a| a.values.as_slice()).collect();
    let joined = together(model, parts, &values, limits, tally)?;
    if let Some(mend) = joined.as_ref().map(|(m, _)| *m) {
        if keep(joined.map(|(_, p)| p), &mut best) {
            return Ok((best, vec![mend]));
        }
    }
    // The gripper whose part closed soonest first (pinned, it is planned again in a few
    // nodes where it can keep out of the others' way), then the others.
    let mut order: Vec<usize> = (0..answers.len()).collect();
    order.sort_by_key(|&i| (answers[i].nodes, i));
    for (n, &free) in order.iter().enumerate() {
        if n > 0 {
            if let Some(a) = again(free, tally)? {
                let mut values = values.clone();
                values[free] = &a.values;
                let joined = together(model, parts, &values, limits, tally)?;
                if let Some(mend) = joined.as_ref().map(|(m, _)| *m) {
                    if keep(joined.map(|(_, p)| p), &mut best) {
                        return Ok((best, vec![Mend::Again, mend]));
                    }
                }
            }
        }
        let Some(options) = limits.clock.left() else {
            break;
        };
        let mut around = milp.clone();
        for (c, col) in around.columns.iter_mut().enumerate() {
            match parts[c] {
                Part::Gripper(i) if i != free => fix(col, values[i][c]),
                _ => {}
            }
        }
        // Only a plan better than the incumbent and the last one is worth having here (the
        // bound stands either way).
        let options = SolveOptions {
            objective_cutoff: cutoff(limits.incumbent, &best),
            ..options
        };
        let s = limits.backend.solve(&around, &options, &mut |_| {})?;
        tally.add(&s);
        if let (SolveStatus::Optimal | SolveStatus::Feasible, Some(x)) = (s.status, s.values) {
            if keep(Some((milp.objective_value(&x), x)), &mut best) {
                return Ok((best, vec![Mend::Replanned]));
            }
        }
    }
    Ok((best, Vec::new()))
}

/// The least of the incumbent's and the best plan's objectives.
fn cutoff(incumbent: Option<f64>, best: &Option<Joined>) -> Option<f64> {
    [incumbent, best.as_ref().map(|(o, _)| *o)]
        .into_iter()
        .flatten()
        .reduce(f64::min)
}

/// The plans `values` (one per gripper) as one: each column from its gripper's plan, the shared
/// ones where the plans agree; the rest (coupling, and shared columns the plans set apart)
/// solved for in `milp` with the others fixed. Where that has no plan, one gripper waiting a few
/// steps ([`wait::waiting_plan`]). The plan, and which of the two gave it.
fn together(
    model: &ScheduleModel<'_>,
    parts: &[Part],
    values: &[&[f64]],
    limits: &Limits<'_>,
    tally: &mut Tally,
) -> Result<Option<(Mend, Joined)>, SolverError> {
    let ScheduleModel { scene, f, milp, .. } = *model;
    let mut fixed = milp.clone();
    for (c, col) in fixed.columns.iter_mut().enumerate() {
        let value = match parts[c] {
            Part::Gripper(i) => Some(values[i][c]),
            Part::Shared => {
                let first = values[0][c];
                values
                    .iter()
                    .all(|v| (v[c] - first).abs() <= SHARED_AGREE)
                    .then_some(first)
            }
            Part::Coupling | Part::Unknown => None,
        };
        if let Some(x) = value {
            fix(col, x);
        }
    }
    let Some(options) = limits.clock.left() else {
        return Ok(None);
    };
    let s = limits.backend.solve(&fixed, &options, &mut |_| {})?;
    tally.add(&s);
    if let (SolveStatus::Optimal, Some(x)) = (s.status, s.values) {
        return Ok(Some((Mend::Coupling, (milp.objective_value(&x), x))));
    }
    // The plans read together: the coupling columns at the first plan's values (the states
    // read none of them).
    let mut x = values[0].to_vec();
    for (c, x) in x.iter_mut().enumerate() {
        if let Part::Gripper(i) = parts[c] {
            *x = values[i][c];
        }
    }
    let joined = crate::formulation::states(scene, f, &x);
    let waited = wait::waiting_plan(model, &joined, limits.incumbent);
    Ok(waited.map(|plan| (Mend::Waited, plan)))
}

/// What gave a joined plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mend {
    /// The coupling columns solved for, the parts' plans kept.
    Coupling,
    /// One gripper waiting.
    Waited,
    /// A part solved again with the resting deliveries (then one of the two above).
    Again,
    /// A gripper planned again among the others' plans.
    Replanned,
}

impl Mend {
    /// The mend in words, for a plan's message.
    pub(crate) fn words(self) -> &'static str {
        match self {
            Mend::Coupling => "the columns that couple them solved for",
            Mend::Waited => "one gripper waiting a few steps",
            Mend::Again => "a gripper's part solved again with the resting deliveries",
            Mend::Replanned => "a gripper planned again among the others' plans",
        }
    }
}

/// How far two parts' values of a shared column may differ and still be one value.
const SHARED_AGREE: f64 = 1e-9;

/// Fixes a column at a part's value (a binary rounded, a continuous one kept in its bounds).
fn fix(col: &mut Column, x: f64) {
    let x = if col.kind == ColumnKind::Binary {
        x.round()
    } else {
        x.clamp(col.lower, col.upper)
    };
    col.lower = x;
    col.upper = x;
}

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::analysis::schedule::Schedule;
    use crate::solver::HighsSolver;

    #[test]
    fn parts_that_meet_are_mended_by_a_part_that_sees_the_resting_deliveries() {
        // The bench's g2-d3-i000 at its completion bound, the schedule in which gripper 1 carries
        // C and gripper 2 carries B, then A. Alone, gripper 1's part (it has slack) passes the
        // grippers' paths at the same steps, and no wait of its plan mends that. Its part solved
        // again, with A and B resting where they start until gripper 2 may grasp them, gives a
        // plan that joins gripper 2's once gripper 1 waits a few steps. The joined plan is one of
        // the schedule's and within the gap of the split's bound, with no gripper planned again
        // among the others' plans. That is with the parts solved without a start: from gripper
        // 1's fastest plan alone (as `split::solve` starts them) its part's plan joins gripper
        // 2's after a wait, with no part solved again.
        let scene = crate::test_support::bench_instance(3, 0, 30, 2);
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion);
        let schedule: Schedule = vec![vec![2], vec![1, 0]];
        let windows = bounds
            .schedule_windows(&schedule, cut.steps)
            .expect("the schedule fits the completion bound");
        let mut milp = crate::formulation::restricted(&cut, &windows);
        let sb = bounds
            .schedule_lower_bounds(&scene, &schedule, cut.steps, true)
            .expect("bounds");
        // As the decomposition solves it: with its rows of J_dist bounds.
        crate::pipeline::schedule_rows::add_distance_bounds(&cut, &sb.distance, &mut milp);
        // As the fast mode solves at the completion bound: no sub-MIPs, no restarts.
        let options = SolveOptions {
            sub_mip_heuristics: false,
            restarts: false,
            ..SolveOptions::default()
        };
        let model = crate::pipeline::split::ScheduleModel {
            scene: &scene,
            f: &cut,
            milp: &milp,
            schedule: &schedule,
        };
        let known = crate::pipeline::split::ScheduleBounds {
            completion: sb.completion,
            distance_lower: &sb.distance,
            incumbent: None,
        };
        let split_from = |plans: &[Option<Vec<f64>>]| {
            let split = super::super::solve_from(&model, &known, &HighsSolver, &options, plans)
                .expect("solves")
                .expect("splits");
            super::super::tests::proven_plan(&milp, &split, options.mip_rel_gap);
            split.mends
        };
        assert_eq!(split_from(&[None, None]), [Mend::Again, Mend::Waited]);
        let started = crate::pipeline::split::solve(&model, &known, &HighsSolver, &options)
            .expect("solves")
            .expect("splits");
        assert_eq!(started.mends, [Mend::Waited]);
    }
}
