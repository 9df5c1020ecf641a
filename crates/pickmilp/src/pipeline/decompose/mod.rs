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

//!
//! The files: [`groups`] gathers the schedules (or, with buffer zones, the sequences of grasps,
//! [`regrasp`]) into at most [`groups::MAX_SUBPROBLEMS`] groups with their bounds; [`search`] solves the
//! groups in turn against the incumbent.

mod groups;
mod regrasp;
mod search;
#[cfg(all(test, feature = "highs"))]
mod tests;

use super::schedule_rows;
use crate::analysis::bounds::StepBounds;
use crate::analysis::schedule::Schedule;
use crate::formulation::Formulation;
use crate::scene::Scene;
use crate::solver::{self, MilpSolution, MilpSolver, Progress, SolveOptions};

pub(crate) use regrasp::{sequences_that_fit, solve_regrasp, RegraspProblem};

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
    let groups = groups::ordered_groups(problem);
    let starter =
        |schedule: &Schedule| schedule_rows::start(problem.scene, problem.formulation, schedule);
    let search = search::Search {
        scene: problem.scene,
        f: problem.formulation,
        start: problem.start.map(|(_, x)| x),
        starter: &starter,
        backend,
        options,
    };
    search.solve_groups(groups, progress)
}
