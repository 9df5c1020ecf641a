//! PickMILP's core: robotic pick-and-place planned as one mixed-integer linear program, after
//! Kogo, Takaya and Oyama, "Fast MILP-based Task and Motion Planning for Pick-and-Place with
//! Hard/Soft Constraints of Collision-Free Route".
//!
//! Data flows one way:
//! [`Scene`] (validated) → [`formulation::build`] (one [`Model`]) → [`Milp`] (solver-neutral)
//! → a [`solver::MilpSolver`] backend → [`solver::MilpSolution`] → [`Plan`] →
//! [`verify()`] (an independent geometric check; never the MILP itself).
//!
//! This crate knows no UI and builds for `wasm32-unknown-unknown`; HiGHS is behind the
//! `highs` feature, microlp is always there.

pub mod bounds;
pub mod decompose;
pub mod diagnose;
pub mod differential;
pub mod explain;
pub mod export;
pub mod formulation;
pub mod geometry;
pub mod heuristic;
pub mod instances;
pub mod lexicographic;
pub mod milp;
pub mod passage;
pub mod plan;
pub mod presets;
pub mod reach;
pub mod regions;
pub mod scene;
pub mod shared_work;
pub mod solver;
pub mod verify;

#[cfg(all(test, feature = "highs"))]
mod test_support;

pub use formulation::{Model, ModelOptions};
pub use milp::Milp;
pub use plan::{Action, Plan};
pub use scene::{Scene, SceneError, SceneErrorKind};
pub use solver::{SolveOptions, SolveStatus, SolverKind};
pub use verify::{verify, Verification};

/// Why [`solve`] could not run (as opposed to a solve that ran and found no plan, which is a
/// [`Plan`] with a [`SolveStatus`]).
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The backend could not run.
    #[error(transparent)]
    Solver(#[from] solver::SolverError),
}

/// What to solve with.
#[derive(Clone, Debug)]
pub struct SolveRequest {
    /// Model and its variant.
    pub model: ModelOptions,
    /// Backend.
    pub solver: SolverKind,
    /// Backend settings.
    pub options: SolveOptions,
    /// Build a constructive plan first ([`heuristic`]): when the model can represent it, its
    /// completion step becomes the horizon and the plan the MIP start. Exact: the optimum is
    /// the one of the full horizon.
    pub constructive_start: bool,
    /// Solve in two phases ([`lexicographic`]): the earliest completion step first, then the
    /// distance with the horizon fixed there. Exact.
    pub lexicographic: bool,
    /// Say why there is no plan: the cheap checks of [`explain`] before the solve (when one
    /// proves the scene infeasible, no solver runs) and [`diagnose`] after a solver's proof of
    /// infeasibility. Off for the differential harness's reference side; the checks never run
    /// for the printed Hard models (they are proofs about the corrected ones).
    pub explain: bool,
}

impl SolveRequest {
    /// The default of `pickmilp solve` and the app: the fast exact mode (bounds, constructive
    /// start, horizon cut) on `model`, with the checks before the solve.
    pub fn fast(model: Model) -> Self {
        Self {
            model: ModelOptions {
                model,
                tightened: true,
                ..ModelOptions::default()
            },
            constructive_start: true,
            ..Self::default()
        }
    }

    /// `model` solved as built over the scene's whole horizon (`--plain`).
    pub fn plain(model: Model) -> Self {
        Self {
            model: ModelOptions {
                model,
                ..ModelOptions::default()
            },
            ..Self::default()
        }
    }
}

impl Default for SolveRequest {
    fn default() -> Self {
        Self {
            model: ModelOptions::default(),
            solver: SolverKind::default_for_build(),
            options: SolveOptions::default(),
            constructive_start: false,
            lexicographic: false,
            explain: true,
        }
    }
}

/// A constructive plan as a MIP start: the model it starts (cut at the plan's completion
/// step where that is exact, [`ModelOptions::horizon_cut_is_exact`]), the completion step, the
/// column values, and the plan's states padded to the scene's N + 1.
struct Start {
    formulation: formulation::Formulation,
    completion: usize,
    values: Vec<f64>,
    steps: Vec<plan::PlanStep>,
}

/// The constructive start, or `None` when there is no such plan or the model cannot represent
/// it. The plans are tried earliest-completing first: with several grippers the shared work of
/// [`shared_work`], the fastest legs of the first gripper in the model's own regions
/// ([`reach`]) and the lift-travel-descend plan ([`heuristic`]), which also covers scenes the
/// others cannot.
fn constructive_start(
    scene: &Scene,
    full: &formulation::Formulation,
) -> Result<Option<Start>, SceneError> {
    let bounds = bounds::step_bounds(scene, full.options.ties_held_deliveries());
    let mut candidates: Vec<_> = shared_work::shared_plans(scene, full, &bounds);
    candidates.extend(
        [
            reach::fastest_plan(scene, full),
            heuristic::constructive_plan(scene, scene.steps()),
        ]
        .into_iter()
        .flatten(),
    );
    candidates.sort_by_key(|(_, completion)| *completion);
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

/// The plan of a MIP start, verified: status `feasible`; `None` when it fails the row check or
/// the verifier.
fn start_plan(
    scene: &Scene,
    formulation: &formulation::Formulation,
    start: &[f64],
    solver: SolverKind,
) -> Option<Plan> {
    let solution = solver::MilpSolution {
        status: SolveStatus::Feasible,
        objective: Some(formulation.milp.objective_value(start)),
        stats: solver::SolveStats::for_model(&formulation.milp),
        values: Some(start.to_vec()),
        message: None,
    };
    let mut plan = plan::extract(scene, formulation, &solution, solver);
    let rows_hold = formulation
        .milp
        .check(start, MILP_CHECK_TOLERANCE)
        .is_empty();
    plan.verified = rows_hold && verify(scene, &plan).violations.is_empty();
    plan.verified.then_some(plan)
}

/// Tolerance of the row-by-row check of a solver's answer against our own MILP.
pub const MILP_CHECK_TOLERANCE: f64 = 1e-5;

/// Relative tolerance of the check that a solver's objective is that of its values.
pub const OBJECTIVE_CHECK_TOLERANCE: f64 = 1e-6;

/// Builds the model, solves it and verifies the plan. The returned plan's `verified` says
/// whether [`verify()`] accepted it; when it did not, `violations` says why, and such a plan
/// must not be shown or written as valid.
///
/// Unless the model is a printed Hard one (which reproduces the paper, flaws included), the
/// cheap checks of [`explain`] run first: when one proves the scene infeasible, the plan comes
/// back `infeasible` with its reasons and no solver runs.
pub fn solve(
    scene: &Scene,
    request: &SolveRequest,
    progress: &mut dyn FnMut(&solver::Progress),
) -> Result<Plan, PlanError> {
    let backend = request.solver.backend()?;
    solve_with(scene, request, backend.as_ref(), progress)
}

/// [`solve`] with a backend given by the caller (the web app's HiGHS-in-WebAssembly);
/// `request.solver` names it in the plan. Everything else is the same: the checks before, the
/// row-by-row check of the answer and the verifier after.
pub fn solve_with(
    scene: &Scene,
    request: &SolveRequest,
    backend: &dyn solver::MilpSolver,
    progress: &mut dyn FnMut(&solver::Progress),
) -> Result<Plan, PlanError> {
    solve_observed(scene, request, backend, progress, &mut |_| {})
}

/// [`solve_with`], also handing `incumbent` the constructive start's plan (verified) before
/// the backend starts, so that an app can show a plan at once.
pub fn solve_observed(
    scene: &Scene,
    request: &SolveRequest,
    backend: &dyn solver::MilpSolver,
    progress: &mut dyn FnMut(&solver::Progress),
    incumbent: &mut dyn FnMut(Plan),
) -> Result<Plan, PlanError> {
    let mut formulation = formulation::build(scene, request.model)?;
    let mut options = request.options.clone();
    if request.explain && !request.model.is_printed_hard() {
        let reasons = explain::explain(scene);
        if !reasons.is_empty() {
            let solution = solver::MilpSolution {
                status: SolveStatus::Infeasible,
                values: None,
                objective: None,
                stats: solver::SolveStats::for_model(&formulation.milp),
                message: None,
            };
            let mut plan = plan::extract(scene, &formulation, &solution, request.solver);
            plan.reasons = reasons;
            return Ok(plan);
        }
    }
    let mut known_feasible = None;
    let mut verified_start = None;
    let step_bounds = bounds::step_bounds(scene, request.model.ties_held_deliveries());
    let earliest_completion = step_bounds.completion;
    if request.constructive_start {
        if let Some(start) = constructive_start(scene, &formulation)? {
            if let Some(plan) = start_plan(scene, &start.formulation, &start.values, request.solver)
            {
                incumbent(plan.clone());
                verified_start = Some(plan);
            }
            // At the proven earliest completion the start is at or near the optimum: the
            // sub-MIP searches for better plans, and restarts of the search, only cost time.
            let at_bound = start.completion <= earliest_completion;
            options.sub_mip_heuristics = !at_bound;
            options.restarts = !at_bound;
            formulation = start.formulation;
            options.mip_start = Some(start.values);
            known_feasible = Some((start.completion, start.steps));
        }
    }
    let solution = if request.lexicographic {
        let (f, solution, _) = lexicographic::solve(
            scene,
            request.model,
            backend,
            &request.options,
            earliest_completion,
            known_feasible,
            progress,
        )?;
        formulation = f;
        solution
    } else if let Some(schedules) = request
        .constructive_start
        .then(|| decompose::worth_it(&step_bounds, &formulation))
        .flatten()
    {
        let start_schedule = known_feasible
            .as_ref()
            .map(|(_, steps)| bounds::schedule_of(scene, steps));
        let start = start_schedule.as_ref().zip(options.mip_start.as_deref());
        decompose::solve(
            scene,
            &formulation,
            &step_bounds,
            &schedules,
            start,
            backend,
            &options,
            progress,
        )?
    } else {
        solver::solve_checked(backend, &formulation.milp, &options, progress)?
    };
    if !solution.status.has_solution() && solution.status != SolveStatus::Infeasible {
        // A verified plan is never thrown away: the solver stopped (time limit, cancel, a
        // failure) before it had a plan of its own, but the start is a plan of the model.
        if let Some(mut plan) = verified_start {
            plan.stats = solution.stats.clone();
            plan.message = Some(format!(
                "the solver stopped ({}) before a plan of its own; this is the verified constructive plan, not proven optimal",
                solution.status.name()
            ));
            return Ok(plan);
        }
    }
    let mut plan = plan::extract(scene, &formulation, &solution, request.solver);
    if let Some(values) = solution
        .values
        .as_ref()
        .filter(|_| solution.status.has_solution())
    {
        // Don't trust the solver: its answer must satisfy our own rows before we read a plan
        // from it, and the plan must pass the geometric verifier.
        let broken = formulation.milp.check(values, MILP_CHECK_TOLERANCE);
        plan.violations.extend(
            broken
                .iter()
                .take(10)
                .map(|v| format!("solver answer breaks {} by {:.2e}", v.name, v.amount)),
        );
        // Nor its objective: it must be that of the values it returned.
        if let Some(reported) = solution.objective {
            let actual = formulation.milp.objective_value(values);
            if (reported - actual).abs() > OBJECTIVE_CHECK_TOLERANCE * (1.0 + actual.abs()) {
                plan.violations.push(format!(
                    "the solver reports objective {reported:.9} for values whose objective is {actual:.9}"
                ));
            }
        }
        let verdict = verify(scene, &plan);
        plan.violations
            .extend(verdict.violations.iter().map(ToString::to_string));
        plan.verified = plan.violations.is_empty();
    }
    if solution.status == SolveStatus::Infeasible
        && request.explain
        && plan.reasons.is_empty()
        && !request.model.is_printed_hard()
    {
        plan.reasons.push(diagnose::diagnose(
            scene,
            &formulation.milp,
            formulation.steps,
            backend,
            &request.options,
        ));
    }
    Ok(plan)
}
