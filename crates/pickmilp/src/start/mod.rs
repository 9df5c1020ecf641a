//! The constructive plans: a real, verified plan built before any solve, used as the MIP start
//! and to cut the horizon to its completion step (where that is exact).
//!
//! Three builders, tried earliest-completing first: with several grippers the shared work of
//! `shared`, the fastest legs of the first gripper in the model's own regions ([`fastest`]),
//! and the lift-travel-descend plan (`lift`), which covers scenes the others cannot.

pub mod fastest;
pub(crate) mod lift;
pub(crate) mod shared;
pub(crate) mod transfers;

use crate::analysis::bounds::StepBounds;
use crate::formulation::{self, Formulation, ModelOptions};
use crate::plan::{Plan, PlanStep};
use crate::scene::{Scene, SceneError};
use crate::solver::{MilpSolution, SolveStats, SolveStatus, SolverKind};

/// Tolerance of the row-by-row check of a start and of a solver's answer against our MILP.
pub const MILP_CHECK_TOLERANCE: f64 = 1e-5;

/// A constructive plan as a MIP start: the model it starts (cut at the plan's completion
/// step where that is exact, [`ModelOptions::horizon_cut_is_exact`]), the completion step, the
/// column values, and the plan's states padded to the scene's N + 1.
pub struct Start {
    /// The model the start is an assignment of.
    pub formulation: Formulation,
    /// The plan's completion step.
    pub completion: usize,
    /// A value for every column, checked against every row.
    pub values: Vec<f64>,
    /// The plan's states, t = 0..=N.
    pub steps: Vec<PlanStep>,
}

/// The constructive start, or `None` when there is no such plan or the model cannot represent
/// it. `known`: a plan of the scene given by the caller (states t = 0..=N), one candidate more.
pub fn constructive_start(
    scene: &Scene,
    full: &Formulation,
    bounds: &StepBounds,
    known: Option<&[PlanStep]>,
) -> Result<Option<Start>, SceneError> {
    let mut candidates: Vec<_> = shared::shared_plans(scene, full, bounds);
    if let Some(steps) = known.filter(|s| s.len() == scene.steps() + 1) {
        if let Some(c) = crate::plan::completion_step(scene, steps) {
            candidates.push((steps.to_vec(), c));
        }
    }
    candidates.extend(
        [
            fastest::fastest_plan(scene, full),
            lift::constructive_plan(scene, scene.steps()),
        ]
        .into_iter()
        .flatten(),
    );
    candidates.sort_by_key(|(_, completion)| *completion);
    // A plan completing after the model's horizon (a caller's cut) is no start of it.
    candidates.retain(|(_, completion)| *completion <= full.steps);
    for (steps, completion) in candidates {
        let candidate = if full.options.horizon_cut_is_exact() {
            formulation::build(
                scene,
                ModelOptions {
                    horizon: Some(completion),
                    ..full.options
                },
            )?
        } else {
            full.clone()
        };
        let states = &steps[..=candidate.steps];
        if let Some(values) = formulation::assignment(scene, &candidate, states) {
            return Ok(Some(Start {
                formulation: candidate,
                completion,
                values,
                steps,
            }));
        }
    }
    Ok(None)
}

impl Start {
    /// The start as a plan, verified: status `feasible`; `None` when it fails the row check or
    /// the verifier.
    pub fn plan(&self, scene: &Scene, solver: SolverKind) -> Option<Plan> {
        let solution = MilpSolution {
            status: SolveStatus::Feasible,
            objective: Some(self.formulation.milp.objective_value(&self.values)),
            stats: SolveStats::for_model(&self.formulation.milp),
            values: Some(self.values.clone()),
            message: None,
        };
        let mut plan = formulation::extract(scene, &self.formulation, &solution, solver);
        let rows_hold = self
            .formulation
            .milp
            .check(&self.values, MILP_CHECK_TOLERANCE)
            .is_empty();
        plan.verified = rows_hold && crate::verify::verify(scene, &plan).is_valid();
        plan.verified.then_some(plan)
    }
}
