//! The one place that runs the stages in order: the checks before the solve ([`crate::why`]),
//! the model ([`crate::formulation`]), the constructive start ([`crate::start`]), the solve by
//! the one strategy chosen for it (whole, one schedule or one sequence of grasps through buffer
//! zones at a time, or lexicographically), the answer checked against our own rows and by the
//! verifier, and why there is no plan.

pub(crate) mod decompose;
pub(crate) mod lexicographic;
pub mod relaxation;
pub mod rolling;
pub(crate) mod schedule_rows;
mod split;

use crate::analysis::bounds::{self, StepBounds};
use crate::formulation::{self, Formulation, Model, ModelOptions};
use crate::plan::Plan;
use crate::scene::{Scene, SceneError};
use crate::solver::{self, MilpSolution, SolveOptions, SolveStatus, SolverKind};
use crate::start::{self, MILP_CHECK_TOLERANCE};
use crate::verify::verify;
use crate::why::{diagnose, explain};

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
    /// Build a constructive plan first ([`crate::start`]): when the model can represent it, its
    /// completion step becomes the horizon and the plan the MIP start. Exact: the optimum is
    /// the one of the full horizon.
    pub constructive_start: bool,
    /// Solve in two phases (`lexicographic`): the earliest completion step first, then the
    /// distance with the horizon fixed there. Exact.
    pub lexicographic: bool,
    /// Run the cheap checks of [`explain`] before the solve: when one proves the scene
    /// infeasible, no solver runs. On in the fast mode; off for the model as built (`--plain`,
    /// the differential harness's reference side); never for the printed Hard models (the
    /// checks are proofs about the corrected ones).
    pub checks_before: bool,
    /// Say why there is no plan after a solver's proof of infeasibility (`diagnose`: the
    /// model relaxed, group by group). Not a claim of its own: only words for one.
    pub diagnose: bool,
    /// A plan of the scene to start from (its states t = 0..=N), tried with the constructive
    /// plans (with `constructive_start`): when it completes earliest and the model can represent
    /// it, it is the MIP start and cuts the horizon, verified first like the others. The
    /// large-table planner hands a window its current steps so.
    pub known_plan: Option<Vec<crate::plan::PlanStep>>,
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
            checks_before: true,
            ..Self::default()
        }
    }

    /// `model` solved as built over the scene's whole horizon (`--plain`): no bound, no start,
    /// no check before the solve.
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
            checks_before: false,
            diagnose: true,
            known_plan: None,
        }
    }
}

/// Relative tolerance of the check that a solver's objective is that of its values.
pub const OBJECTIVE_CHECK_TOLERANCE: f64 = 1e-6;

/// Builds the model, solves it and verifies the plan. The returned plan's `verified` says
/// whether [`verify()`] accepted it; when it did not, `violations` says why, and such a plan
/// must not be shown or written as valid.
///
/// With `request.checks_before`, unless the model is a printed Hard one (which reproduces the
/// paper, flaws included), the cheap checks of [`explain`] run first: when one proves the scene
/// infeasible, the plan comes back `infeasible` with its reasons and no solver runs.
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
    // The time limit is the caller's budget for the whole call: the bounds, the start and the
    // checks before the solve spend it too, and the solver gets what is left.
    if request.constructive_start
        && !request.model.is_printed_hard()
        && rolling::needed(scene, request.model.horizon)
    {
        // Too large for the whole-scene model: planned window by window, never refused.
        scene.validate()?;
        return rolling::solve(scene, request, backend, progress, incumbent);
    }
    let budget = Budget::start(request.options.time_limit_secs);
    let formulation = formulation::build(scene, request.model)?;
    if let Some(plan) = checks_before(scene, request, &formulation) {
        return Ok(plan);
    }
    let step_bounds = bounds::step_bounds(scene, request.model.ties_held_deliveries());
    let start = if request.constructive_start {
        // Many deliveries: the window-by-window first plan is one start more.
        let known = request.known_plan.clone().or_else(|| {
            (scene.deliveries.len() >= rolling::FIRST_PLAN_FROM_DELIVERIES)
                .then(|| rolling::first_plan(scene, request, backend, &step_bounds))
                .flatten()
        });
        start::constructive_start(scene, &formulation, &step_bounds, known.as_deref())?
    } else {
        None
    };
    let verified_start = start.as_ref().and_then(|s| s.plan(scene, request.solver));
    if let Some(plan) = &verified_start {
        incumbent(plan.clone());
    }
    // The fast mode's own lower bound: in every progress report beside the solver's, and the
    // bound of a plan the solve could not prove.
    let lower = proven_lower_bound(scene, request, &step_bounds);
    let mut progress = |p: &solver::Progress| {
        let mut p = *p;
        if let Some(lower) = lower {
            p.dual_bound = Some(p.dual_bound.map_or(lower, |d| d.max(lower)));
        }
        progress(&p);
    };
    let progress: &mut dyn FnMut(&solver::Progress) = &mut progress;
    let mut request = request.clone();
    let (formulation, solution) = if budget.is_spent() {
        let stats = solver::SolveStats::for_model(&formulation.milp);
        (
            formulation,
            MilpSolution::without_values(SolveStatus::TimeLimit, stats),
        )
    } else {
        request.options.time_limit_secs = budget.left();
        let prepared = Prepared::new(&request, formulation, start, &step_bounds);
        run_solver(scene, &request, backend, prepared, progress)?
    };
    request.options.time_limit_secs = budget.left();
    let mut plan = formulation::extract(scene, &formulation, &solution, request.solver);
    check_answer(scene, &formulation, &solution, &mut plan);
    if let Some(mut kept) = keep_verified_start(&solution, &plan, verified_start) {
        bound_unproven(&mut kept, lower, request.options.mip_rel_gap);
        return Ok(kept);
    }
    bound_unproven(&mut plan, lower, request.options.mip_rel_gap);
    if solution.status == SolveStatus::Infeasible
        && request.diagnose
        && plan.reasons.is_empty()
        && !request.model.is_printed_hard()
        && !budget.is_spent()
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

/// The lower bound on every plan's objective the fast mode may claim
/// ([`crate::analysis::lower::objective_lower_bound`]: the step bounds' completion and the
/// distances every delivery and gripper must travel), `None` where it does not apply: outside
/// the fast mode (the model as built is solved as built), for the printed Hard models (the
/// bounds are proofs about the corrected ones), and lexicographically (the first phase reports
/// bounds on its own objective, not the model's).
fn proven_lower_bound(
    scene: &Scene,
    request: &SolveRequest,
    step_bounds: &StepBounds,
) -> Option<f64> {
    let applies =
        request.constructive_start && !request.lexicographic && !request.model.is_printed_hard();
    applies.then(|| crate::analysis::lower::objective_lower_bound(scene, step_bounds))
}

/// A verified plan the solve found but could not prove (`feasible`) gets the fast mode's lower
/// bound `lower` as its bound, and the gap to it, where the solver proved no smaller gap, so
/// that it says how far from the best it can be; one within `gap_tolerance` of the bound is
/// proven optimal by it.
fn bound_unproven(plan: &mut Plan, lower: Option<f64>, gap_tolerance: f64) {
    let (Some(lower), Some(objective)) = (lower, plan.objective) else {
        return;
    };
    if plan.status != SolveStatus::Feasible || !plan.verified {
        return;
    }
    let gap = solver::relative_gap(objective, lower);
    // The solver's own gap where it proved more (both bound every plan of the model).
    if plan.stats.mip_gap.is_some_and(|g| g <= gap) {
        return;
    }
    plan.stats.objective_bound = Some(lower);
    plan.stats.mip_gap = Some(gap);
    if gap <= gap_tolerance {
        plan.status = SolveStatus::Optimal;
        plan.message = Some(format!(
            "proven optimal by the lower bound (the step bounds and the distances every delivery must travel): {lower:.6}"
        ));
    }
}

/// The optimum of the LP relaxation of `scene`'s model as built with `model`'s options over
/// the whole horizon, without the fast mode's bounds (every column continuous; no cut, no
/// presolve of ours), solved by `backend` with its defaults: the same number for every
/// backend, up to its tolerances. `None` when the relaxation did not solve to optimality.
/// It bounds every plan of the model from below, and its distance from the optimum is the
/// formulation's root gap.
pub fn root_lp_bound(
    scene: &Scene,
    model: ModelOptions,
    backend: &dyn solver::MilpSolver,
) -> Result<Option<f64>, PlanError> {
    Ok(relaxation::relax(scene, model, backend, &SolveOptions::default())?.map(|r| r.objective))
}

/// What is left of a time limit given for a whole call ([`solve_observed`]).
struct Budget {
    started: web_time::Instant,
    limit_secs: Option<f64>,
}

impl Budget {
    fn start(limit_secs: Option<f64>) -> Self {
        Self {
            started: web_time::Instant::now(),
            limit_secs,
        }
    }

    /// The seconds left (`None`: no limit), at least [`MIN_SOLVE_SECS`] while any are.
    fn left(&self) -> Option<f64> {
        self.limit_secs
            .map(|l| (l - self.started.elapsed().as_secs_f64()).max(MIN_SOLVE_SECS))
    }

    /// Seconds since the call started.
    fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Whether the limit has passed.
    fn is_spent(&self) -> bool {
        self.limit_secs
            .is_some_and(|l| self.started.elapsed().as_secs_f64() >= l)
    }
}

/// The least time limit handed to a backend (s): the checks of `SolveOptions` refuse 0.
const MIN_SOLVE_SECS: f64 = 1e-3;

/// The plan `infeasible` with its reasons when a check before the solve proves there is none
/// (never for the printed Hard models: the checks are proofs about the corrected ones).
fn checks_before(scene: &Scene, request: &SolveRequest, formulation: &Formulation) -> Option<Plan> {
    if !request.checks_before || request.model.is_printed_hard() {
        return None;
    }
    let reasons = explain::explain(scene);
    if reasons.is_empty() {
        return None;
    }
    let stats = solver::SolveStats::for_model(&formulation.milp);
    let solution = MilpSolution::without_values(SolveStatus::Infeasible, stats);
    let mut plan = formulation::extract(scene, formulation, &solution, request.solver);
    plan.reasons = reasons;
    Some(plan)
}

/// The model to solve and what is known of it before the solve: the start's model where there
/// is a start (cut at its completion where that is exact), else the full one; the backend's
/// settings with the start as MIP start; the start's completion and states.
struct Prepared<'a> {
    formulation: Formulation,
    options: SolveOptions,
    known_feasible: Option<(usize, Vec<crate::plan::PlanStep>)>,
    step_bounds: &'a StepBounds,
}

impl<'a> Prepared<'a> {
    /// `full` solved from `start` where there is one.
    fn new(
        request: &SolveRequest,
        full: Formulation,
        start: Option<start::Start>,
        step_bounds: &'a StepBounds,
    ) -> Self {
        let mut options = request.options.clone();
        let Some(s) = start else {
            return Self {
                formulation: full,
                options,
                known_feasible: None,
                step_bounds,
            };
        };
        // At the proven earliest completion the start is at or near the optimum: the sub-MIP
        // searches for better plans, and restarts of the search, only cost time.
        let at_bound = s.completion <= step_bounds.completion;
        options.sub_mip_heuristics = !at_bound;
        options.restarts = !at_bound;
        options.mip_start = Some(s.values);
        Self {
            formulation: s.formulation,
            options,
            known_feasible: Some((s.completion, s.steps)),
            step_bounds,
        }
    }
}

/// How the model is solved: chosen once, from the request, the scene and the prepared model.
enum Strategy {
    /// Two phases, the earliest completion and then the distance (`lexicographic`).
    Lexicographic,
    /// One group of schedules at a time (`decompose::solve`): where the start completes at or
    /// near the bound and that pays (`decompose::worth_it`).
    BySchedule(Vec<crate::analysis::schedule::Schedule>),
    /// With buffer zones, one group of sequences of grasps through them at a time
    /// (`decompose::solve_regrasp`).
    BySequence(Vec<Vec<crate::analysis::regrasp::Grasp>>),
    /// The model whole; in the fast mode with rows that bound each gripper's part of J_dist
    /// over the schedules (`schedule_rows::with_distance_bounds`).
    Whole {
        /// Add the distance-bound rows where they apply.
        distance_bounds: bool,
    },
}

impl Strategy {
    /// The strategy for `prepared`: the request's lexicographic mode; else, in the fast mode
    /// (`constructive_start`), by schedule or by sequence where that applies; else whole.
    fn choose(scene: &Scene, request: &SolveRequest, prepared: &Prepared<'_>) -> Self {
        if request.lexicographic {
            return Strategy::Lexicographic;
        }
        if !request.constructive_start {
            return Strategy::Whole {
                distance_bounds: false,
            };
        }
        let f = &prepared.formulation;
        if let Some(schedules) = decompose::worth_it(prepared.step_bounds, f) {
            return Strategy::BySchedule(schedules);
        }
        if scene.has_regrasps() {
            if let Some(sequences) = decompose::sequences_that_fit(scene, f) {
                return Strategy::BySequence(sequences);
            }
        }
        Strategy::Whole {
            distance_bounds: true,
        }
    }
}

/// Solves `prepared` by the strategy [`Strategy::choose`] picks for it, from its start where
/// there is one. Returns the model solved and the solution.
fn run_solver(
    scene: &Scene,
    request: &SolveRequest,
    backend: &dyn solver::MilpSolver,
    prepared: Prepared<'_>,
    progress: &mut dyn FnMut(&solver::Progress),
) -> Result<(Formulation, MilpSolution), PlanError> {
    let strategy = Strategy::choose(scene, request, &prepared);
    let Prepared {
        formulation,
        options,
        known_feasible,
        step_bounds,
    } = prepared;
    let start_steps = known_feasible.as_ref().map(|(_, steps)| steps.as_slice());
    let solution = match strategy {
        Strategy::Lexicographic => {
            let (f, solution, _) = lexicographic::solve(
                scene,
                request.model,
                backend,
                &request.options,
                step_bounds.completion,
                known_feasible,
                progress,
            )?;
            return Ok((f, solution));
        }
        Strategy::BySchedule(schedules) => {
            let start_schedule =
                start_steps.map(|steps| crate::analysis::schedule::schedule_of(scene, steps));
            let problem = decompose::Problem {
                scene,
                formulation: &formulation,
                bounds: step_bounds,
                schedules: &schedules,
                start: start_schedule.as_ref().zip(options.mip_start.as_deref()),
            };
            decompose::solve(&problem, backend, &options, progress)?
        }
        Strategy::BySequence(sequences) => {
            let problem = decompose::RegraspProblem {
                scene,
                formulation: &formulation,
                sequences,
                completion_bound: step_bounds.completion,
                start: start_steps.zip(options.mip_start.as_deref()),
            };
            decompose::solve_regrasp(&problem, backend, &options, progress)?
        }
        Strategy::Whole { distance_bounds } => {
            let bounded = distance_bounds
                .then(|| {
                    schedule_rows::with_distance_bounds(
                        scene,
                        step_bounds,
                        &formulation,
                        decompose::MAX_SCHEDULES,
                    )
                })
                .flatten();
            let milp = bounded.as_ref().unwrap_or(&formulation.milp);
            solver::solve_checked(backend, milp, &options, progress)?
        }
    };
    Ok((formulation, solution))
}

/// A verified plan is never thrown away: the verified start is the result, `feasible`, with
/// the reason as its message, when the solver stopped (a time or node limit, cancel, a
/// failure) before a plan of its own, when its plan failed our row check or the verifier, or
/// when it says "infeasible" although the start (checked against every row of the model before
/// it was handed over) is a plan of it. `None`: the solver's answer stands.
fn keep_verified_start(
    solution: &MilpSolution,
    plan: &Plan,
    verified_start: Option<Plan>,
) -> Option<Plan> {
    let why = if solution.status.has_solution() {
        if plan.verified {
            return None;
        }
        format!(
            "the solver's plan was refused ({}); this is the verified constructive plan, not proven optimal",
            plan.violations.join("; ")
        )
    } else if solution.status == SolveStatus::Infeasible {
        "the solver reported the model infeasible, but the constructive plan satisfies every row of it and passes the verifier; this is that plan, not proven optimal".to_owned()
    } else {
        format!(
            "the solver stopped ({}) before a plan of its own; this is the verified constructive plan, not proven optimal",
            solution.status.name()
        )
    };
    let mut kept = verified_start?;
    kept.status = SolveStatus::Feasible;
    kept.stats = solution.stats.clone();
    kept.message = Some(why);
    Some(kept)
}

/// Don't trust the solver: its answer must satisfy our own rows before a plan is read from
/// it, its objective must be that of its values, and the plan must pass the verifier.
fn check_answer(
    scene: &Scene,
    formulation: &Formulation,
    solution: &MilpSolution,
    plan: &mut Plan,
) {
    let Some(values) = solution
        .values
        .as_ref()
        .filter(|_| solution.status.has_solution())
    else {
        return;
    };
    let broken = formulation.milp.check(values, MILP_CHECK_TOLERANCE);
    plan.violations.extend(
        broken
            .iter()
            .take(10)
            .map(|v| format!("solver answer breaks {} by {:.2e}", v.name, v.amount)),
    );
    if let Some(reported) = solution.objective {
        let actual = formulation.milp.objective_value(values);
        if (reported - actual).abs() > OBJECTIVE_CHECK_TOLERANCE * (1.0 + actual.abs()) {
            plan.violations.push(format!(
                "the solver reports objective {reported:.9} for values whose objective is {actual:.9}"
            ));
        }
    }
    let verdict = verify(scene, plan);
    plan.violations
        .extend(verdict.violations.iter().map(ToString::to_string));
    plan.verified = plan.violations.is_empty();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::milp::Milp;
    use crate::solver::{MilpSolver, Progress, SolveStats, SolverError};

    /// A backend that lies: it answers every model with `answer`, whatever the model says,
    /// after one progress report with the dual bound `report` where that is set.
    struct Liar {
        answer: fn(&Milp) -> MilpSolution,
        report: Option<f64>,
    }

    impl MilpSolver for Liar {
        fn kind(&self) -> SolverKind {
            SolverKind::Microlp
        }
        fn capabilities(&self) -> crate::solver::Capabilities {
            crate::solver::Capabilities::ALL
        }

        fn version(&self) -> String {
            "liar".into()
        }
        fn solve(
            &self,
            milp: &Milp,
            _: &SolveOptions,
            progress: &mut dyn FnMut(&Progress),
        ) -> Result<MilpSolution, SolverError> {
            if let Some(dual_bound) = self.report {
                progress(&Progress {
                    seconds: 0.0,
                    primal_bound: None,
                    dual_bound: Some(dual_bound),
                    nodes: None,
                });
            }
            Ok((self.answer)(milp))
        }
    }

    fn solve_with_liar(answer: fn(&Milp) -> MilpSolution) -> Plan {
        let scene = crate::test_support::scene("one-delivery");
        let mut request = SolveRequest::fast(Model::Hard);
        request.solver = SolverKind::Microlp;
        let liar = Liar {
            answer,
            report: None,
        };
        solve_with(&scene, &request, &liar, &mut |_| {}).expect("runs")
    }

    /// The strategy `request` gets on `scene`, in words.
    fn strategy(scene: &Scene, request: &SolveRequest) -> &'static str {
        let f = formulation::build(scene, request.model).expect("builds");
        let bounds = bounds::step_bounds(scene, request.model.ties_held_deliveries());
        let start = if request.constructive_start {
            start::constructive_start(scene, &f, &bounds, None).expect("starts")
        } else {
            None
        };
        let prepared = Prepared::new(request, f, start, &bounds);
        match Strategy::choose(scene, request, &prepared) {
            Strategy::Lexicographic => "lexicographic",
            Strategy::BySchedule(_) => "by schedule",
            Strategy::BySequence(_) => "by sequence",
            Strategy::Whole {
                distance_bounds: true,
            } => "whole, with distance rows",
            Strategy::Whole {
                distance_bounds: false,
            } => "whole",
        }
    }

    #[test]
    fn the_strategy_is_chosen_once_from_the_request_and_the_scene() {
        let three = crate::test_support::scene("three-deliveries");
        let fast = SolveRequest::fast(Model::Hard);
        // Several orders pinned at the start's completion: one schedule at a time.
        assert_eq!(strategy(&three, &fast), "by schedule");
        // The model as built is solved whole, with nothing added.
        assert_eq!(strategy(&three, &SolveRequest::plain(Model::Hard)), "whole");
        let lexicographic = SolveRequest {
            lexicographic: true,
            ..fast.clone()
        };
        assert_eq!(strategy(&three, &lexicographic), "lexicographic");
        // One order only: whole, with the distance rows.
        let one = crate::test_support::scene("one-delivery");
        assert_eq!(strategy(&one, &fast), "whole, with distance rows");
        // Two boxes trading places through a buffer zone: one sequence of grasps at a time.
        let swap = crate::test_support::scene("swap");
        assert_eq!(strategy(&swap, &fast), "by sequence");
    }

    #[test]
    fn a_plan_the_solve_could_not_prove_says_how_far_from_the_best_it_can_be() {
        // The swap through its buffer zone, cancelled before any group of sequences is solved:
        // the answer is the verified constructive plan, feasible, and its bound is the fast
        // mode's lower bound, reported in the progress too.
        let scene = crate::test_support::scene("swap");
        let mut request = SolveRequest::fast(Model::Hard);
        request.solver = SolverKind::Microlp;
        request.options.cancel = Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
            true,
        )));
        let mut duals = Vec::new();
        let plan = solve_with(&scene, &request, &crate::solver::MicrolpSolver, &mut |p| {
            duals.push(p.dual_bound)
        })
        .expect("runs");
        assert_eq!(plan.status, SolveStatus::Feasible, "{:?}", plan.message);
        assert!(plan.verified, "{:?}", plan.violations);
        let lower = crate::analysis::lower::objective_lower_bound(
            &scene,
            &bounds::step_bounds(&scene, true),
        );
        assert_eq!(plan.stats.objective_bound, Some(lower));
        let objective = plan.objective.expect("a plan");
        assert!(lower > 0.0 && lower <= objective, "{lower} vs {objective}");
        let gap = plan.stats.mip_gap.expect("a gap");
        assert!(
            (gap - (objective - lower) / objective).abs() < 1e-12,
            "{gap}"
        );
        assert!(
            duals.iter().all(|d| d.is_some_and(|d| d >= lower)),
            "{duals:?}"
        );
        // The model as built is solved as built: no bound of ours.
        let mut plain = SolveRequest::plain(Model::Hard);
        plain.options = request.options.clone();
        let plan =
            solve_with(&scene, &plain, &crate::solver::MicrolpSolver, &mut |_| {}).expect("runs");
        assert_eq!(plan.stats.objective_bound, None);
        // A backend's report with a weaker bound than ours reaches the caller with ours.
        duals.clear();
        let reporting = Liar {
            answer: |milp| {
                MilpSolution::without_values(SolveStatus::TimeLimit, SolveStats::for_model(milp))
            },
            report: Some(0.0),
        };
        request.options.cancel = None;
        let one = crate::test_support::scene("one-delivery");
        let lower_one =
            crate::analysis::lower::objective_lower_bound(&one, &bounds::step_bounds(&one, true));
        solve_with(&one, &request, &reporting, &mut |p| {
            duals.push(p.dual_bound)
        })
        .expect("runs");
        assert_eq!(duals, [Some(lower_one)]);
    }

    #[test]
    fn a_verified_start_outlives_a_solver_that_calls_the_model_infeasible() {
        let plan = solve_with_liar(|milp| {
            MilpSolution::without_values(SolveStatus::Infeasible, SolveStats::for_model(milp))
        });
        assert_eq!(plan.status, SolveStatus::Feasible);
        assert!(plan.verified, "{:?}", plan.violations);
        assert!(!plan.steps.is_empty());
        assert!(plan
            .message
            .as_deref()
            .is_some_and(|m| m.contains("reported the model infeasible")));
    }

    #[test]
    fn a_verified_start_outlives_a_solver_answer_that_breaks_the_rows() {
        // Every column at 0: the gripper at the origin, nothing on its target.
        let plan = solve_with_liar(|milp| MilpSolution {
            status: SolveStatus::Optimal,
            values: Some(vec![0.0; milp.columns.len()]),
            objective: Some(0.0),
            stats: SolveStats::for_model(milp),
            message: None,
        });
        assert_eq!(plan.status, SolveStatus::Feasible);
        assert!(plan.verified, "{:?}", plan.violations);
        assert!(plan
            .message
            .as_deref()
            .is_some_and(|m| m.contains("was refused")));
    }
}
