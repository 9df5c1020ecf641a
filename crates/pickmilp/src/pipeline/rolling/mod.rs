//! The large-table planner: scenes whose whole MILP is too large to build
//! ([`crate::formulation::MAX_MILP_COLUMNS`]) are planned window by window, never refused.
//!
//! 1. **A first plan at once**, in time polynomial in the deliveries: a tour through them by
//!    their leg bounds (`order`), cut into windows of one delivery per gripper; each window's
//!    scene (`window::window_scene`: the others at rest as obstacles) gets the constructive
//!    start of [`crate::start`] (the paper's MILP only where that has none), and the windows'
//!    plans are joined end to end. The joined plan is verified before anyone sees it.
//! 2. **Better plans while the user watches** (a large-neighbourhood search with the paper's
//!    MILP as the repair): a window of a few consecutive deliveries of the plan is freed, the
//!    rest kept as it is; the window's scene is solved by the fast exact mode within a few
//!    seconds, over a horizon as long as the window takes now (so its old steps are a plan of
//!    it); its plan is spliced in (`window::splice`), and the whole plan is kept when it
//!    passes the verifier with a smaller objective. Windows sweep the plan, and grow when a
//!    sweep finds nothing.
//!    Where the whole model is small over the plan's completion (several grippers and a few
//!    deliveries), it is first cut at the earliest completion not ruled out (`whole`): a plan
//!    found there beats every plan completing later, and a proof that none completes by a step
//!    raises the bound.
//! 3. **An honest bound** (`crate::analysis::lower`): the plan's status says how far from the
//!    best it can be; `optimal` only when the plan meets the bound.
//!
//! Every plan handed out (to `incumbent`) has passed the verifier; each is better than the one
//! before, so stopping (the time limit, cancel) keeps the best so far.

mod order;
mod whole;
mod window;

use crate::analysis::bounds::{self, StepBounds};
use crate::analysis::lower;
use crate::formulation::{self, ModelOptions, MAX_MILP_COLUMNS};
use crate::plan::ObjectRef;
use crate::plan::{pad_to, plan_of_steps, Plan, PlanStep};
use crate::scene::{Scene, SceneError};
use crate::solver::{MilpSolver, Progress, SolveOptions, SolveStatus};
use crate::start;
use crate::verify::{collisions, verify};

use super::{Budget, PlanError, SolveRequest};

/// Seconds each window's MILP may take at most: enough for the fast mode to close a window of a
/// few deliveries, little enough that a sweep moves on.
const WINDOW_SECS: f64 = 2.0;

/// The most seconds a window's MILP gets once rounds of shorter ones found nothing better.
const MAX_WINDOW_SECS: f64 = 16.0;

/// The most deliveries per gripper in a repair window: past about four the window's MILP
/// rarely closes within [`WINDOW_SECS`].
const MAX_WINDOW_PER_GRIPPER: usize = 4;

/// Steps of a first window's horizon beyond three times its lower bound, when no
/// lift-travel-descend plan says how long it takes.
const SPARE_WINDOW_STEPS: usize = 10;

/// Relative objective change below which a plan does not count as better (rounding).
const IMPROVEMENT_TOLERANCE: f64 = 1e-12;

/// How often a window is planned again with the resting deliveries its plan hit as obstacles.
const MAX_REPLANS: usize = 3;

/// The whole model's size (estimated columns) from which this planner plans a scene instead:
/// past it HiGHS spends tens of seconds in presolve before any plan of its own (8 deliveries on
/// one gripper, about 168 000 columns: 33 s), where the windows' first plan takes a tenth of a
/// second and improves from there.
pub const WHOLE_MODEL_MAX_COLUMNS: usize = 150_000;

/// The fewest deliveries for which the fast mode also tries this planner's first plan as a
/// start of the whole model: below, the constructive starts of [`crate::start`] cover it.
pub const FIRST_PLAN_FROM_DELIVERIES: usize = 6;

/// Whether `scene` goes to this planner: its whole model (over `horizon` steps when given, else
/// the scene's) is past [`WHOLE_MODEL_MAX_COLUMNS`] (and, past [`MAX_MILP_COLUMNS`], could not be
/// built at all).
pub fn needed(scene: &Scene, horizon: Option<usize>) -> bool {
    formulation::estimated_columns_over(scene, formulation::steps_built(scene, horizon))
        > WHOLE_MODEL_MAX_COLUMNS.min(MAX_MILP_COLUMNS)
}

/// The largest whole model (estimated columns over the plan's completion) that the planner
/// solves once its first plan cuts the horizon (`Planner::whole_model`): three grippers with
/// six deliveries over their 20 steps are about 40 000 columns (one of three such tables
/// gained 20.0 % → 15.9 % from the bound within 30 s, `docs/speed.md`). One gripper with eight
/// deliveries over its 60 steps is about 85 000, half the 168 000-column model whose presolve
/// alone took 33 s, while its windows bring it within 0.1 % of the bound in 10 s: it stays with
/// the windows.
pub const WHOLE_AT_COMPLETION_MAX_COLUMNS: usize = 60_000;

/// This planner's first plan of `scene` (verified, its states t = 0..=N), or `None`: a start the
/// fast mode tries on a whole model.
/// `step_bounds`: the scene's, as the pipeline has them already.
pub(super) fn first_plan(
    scene: &Scene,
    request: &SolveRequest,
    backend: &dyn MilpSolver,
    step_bounds: &StepBounds,
) -> Option<Vec<PlanStep>> {
    let planner = Planner {
        scene,
        request,
        backend,
        budget: Budget::start(request.options.time_limit_secs),
        bound: 0.0,
        earliest_completion: step_bounds.completion,
        best: None,
        window_secs: WINDOW_SECS,
    };
    let steps = planner.first_plan(step_bounds).ok()?;
    planner.finish(steps).map(|p| p.steps)
}

/// Plans a large table: a first plan, then better ones until the time limit, cancel, or a
/// sweep of the largest windows finds nothing better. `Err` only for a scene or backend that
/// cannot run; a table the planner finds no plan for comes back `error`, with what failed, and
/// that is no proof that none exists.
pub(super) fn solve(
    scene: &Scene,
    request: &SolveRequest,
    backend: &dyn MilpSolver,
    progress: &mut dyn FnMut(&Progress),
    incumbent: &mut dyn FnMut(Plan),
) -> Result<Plan, PlanError> {
    let budget = Budget::start(request.options.time_limit_secs);
    let held_chains = request.model.ties_held_deliveries();
    let step_bounds = bounds::step_bounds(scene, held_chains);
    let bound = lower::objective_lower_bound(scene, &step_bounds);
    let mut planner = Planner {
        scene,
        request,
        backend,
        budget,
        bound,
        earliest_completion: step_bounds.completion,
        best: None,
        window_secs: WINDOW_SECS,
    };
    if request.checks_before {
        let reasons = crate::why::explain::explain(scene);
        if !reasons.is_empty() {
            return Ok(planner.infeasible(reasons));
        }
    }
    let first = match planner.first_plan(&step_bounds) {
        Ok(steps) => steps,
        Err(why) => return Ok(planner.no_plan(why)),
    };
    let Some(plan) = planner.finish(first) else {
        return Ok(planner.no_plan("the joined windows failed the verifier".into()));
    };
    planner.offer(plan, progress, incumbent);
    planner.improve(progress, incumbent);
    Ok(planner.result())
}

/// The state of one large-table solve.
struct Planner<'a> {
    scene: &'a Scene,
    request: &'a SolveRequest,
    backend: &'a dyn MilpSolver,
    budget: Budget,
    /// The lower bound on every plan's objective.
    bound: f64,
    /// No plan completes before this step: the step bounds' completion, raised by each proof
    /// that no plan completes by a step ([`whole`]).
    earliest_completion: usize,
    /// The best verified plan so far, with its objective.
    best: Option<(Plan, f64)>,
    /// The time limit of each window's MILP: [`WINDOW_SECS`], doubled by each round of
    /// repairs that found nothing, up to [`MAX_WINDOW_SECS`].
    window_secs: f64,
}

impl Planner<'_> {
    /// The first plan's states: the tour cut into windows of one delivery per gripper, each
    /// planned by a constructive start of its own scene (or its MILP), joined end to end.
    fn first_plan(&self, step_bounds: &StepBounds) -> Result<Vec<PlanStep>, String> {
        let scene = self.scene;
        // The tour and its windows use no buffer zone: the legs are those of direct carries.
        let direct = Scene {
            buffers: Vec::new(),
            ..scene.clone()
        };
        let legs = if scene.has_regrasps() {
            let direct_bounds =
                bounds::step_bounds(&direct, self.request.model.ties_held_deliveries());
            bounds::all_legs(
                &direct,
                &direct_bounds,
                self.request.model.ties_held_deliveries(),
            )
        } else {
            bounds::all_legs(
                scene,
                step_bounds,
                self.request.model.ties_held_deliveries(),
            )
        };
        let legs = legs.ok_or("no leg bounds")?;
        let tour = order::tour(scene, &legs[0]).ok_or(
            "the targets and starts of the deliveries block each other in a cycle; the large-table planner sets nothing down in a buffer zone",
        )?;
        let mut steps = vec![PlanStep::start(scene)];
        for chunk in tour.chunks(scene.end_effectors.len()) {
            let state = steps.last().cloned().ok_or("no state")?;
            let local = self.first_window(&state, chunk).map_err(|why| {
                let names: Vec<&str> = chunk
                    .iter()
                    .map(|&j| scene.deliveries[j].name.as_str())
                    .collect();
                format!("no plan for the window of {}: {why}", names.join(", "))
            })?;
            window::append(&mut steps, chunk, &local);
            if steps.len() > scene.steps() + 1 {
                return Err(format!(
                    "the windows' plans need more than the scene's {} steps",
                    scene.steps()
                ));
            }
        }
        Ok(steps)
    }

    /// A plan of one first window (states 0..=its completion): the constructive start of the
    /// window's scene, or its MILP when there is none.
    fn first_window(&self, state: &PlanStep, chunk: &[usize]) -> Result<Vec<PlanStep>, String> {
        // How long the window may take: the lift-travel-descend plan's length, or a multiple of
        // its bound, on the window over the whole scene's horizon.
        let keep = window::near(self.scene, state, chunk);
        let probe = window::window_scene(self.scene, state, (chunk, &keep), self.scene.steps());
        let probe_bounds = bounds::step_bounds(&probe, self.request.model.ties_held_deliveries());
        let lift = start::lift::constructive_plan(&probe, self.scene.steps());
        let steps = lift.map_or(3 * probe_bounds.completion + SPARE_WINDOW_STEPS, |(_, c)| c);
        self.window_plan(state, chunk, steps.max(1), None)
    }

    /// A plan of the window that starts at `state`, moves `window` and takes at most `steps`
    /// (its states 0..=completion): without `known`, the constructive start of its scene (the
    /// MILP where there is none); with `known` (the whole plan's states over the window, a
    /// plan of it), its MILP started from them. The window's scene holds the resting
    /// deliveries near it ([`window::near`]); when the plan hits another, that one joins them
    /// and the window is planned again.
    fn window_plan(
        &self,
        state: &PlanStep,
        window: &[usize],
        steps: usize,
        known: Option<&[PlanStep]>,
    ) -> Result<Vec<PlanStep>, String> {
        let known_local = known.map(|k| window::local_states(window, k));
        let mut keep = window::near(self.scene, state, window);
        for _ in 0..=MAX_REPLANS {
            let sub = window::window_scene(self.scene, state, (window, &keep), steps);
            sub.validate().map_err(|e| e.to_string())?;
            let built = if known.is_none() {
                constructive(&sub, self.request).map_err(|e| e.to_string())?
            } else {
                None
            };
            let local = match built {
                Some(local) => local,
                None => {
                    let plan = self
                        .solve_window(&sub, known_local.clone())
                        .map_err(|e| e.to_string())?;
                    local_steps(&plan)
                        .ok_or_else(|| format!("its MILP ended {}", plan.status.name()))?
                }
            };
            let hit: Vec<usize> = collisions(self.scene, &window::joined(state, window, &local))
                .iter()
                .flat_map(|v| v.objects.iter())
                .filter_map(|o| match o {
                    ObjectRef::Delivery(j) if !window.contains(j) && !keep.contains(j) => Some(*j),
                    _ => None,
                })
                .collect();
            if hit.is_empty() {
                return Ok(local);
            }
            keep.extend(hit);
            keep.sort_unstable();
            keep.dedup();
        }
        Err(format!(
            "its plans kept hitting resting deliveries after {MAX_REPLANS} replans"
        ))
    }

    /// The window's scene solved by the fast exact mode, within `window_secs` and what is
    /// left of the budget.
    fn solve_window(&self, sub: &Scene, known: Option<Vec<PlanStep>>) -> Result<Plan, PlanError> {
        let mut request = SolveRequest::fast(self.request.model.model);
        request.model.printed_hard = false;
        request.solver = self.request.solver;
        request.checks_before = false;
        request.diagnose = false;
        request.known_plan = known;
        // The earliest completion first, then the distance: on a window's small model this
        // closes far sooner than the weighted objective at once (a window of two deliveries:
        // 1.1 s against 18 s).
        request.lexicographic = true;
        request.options = SolveOptions {
            time_limit_secs: Some(
                self.budget
                    .left()
                    .map_or(self.window_secs, |l| l.min(self.window_secs)),
            ),
            mip_start: None,
            objective_cutoff: None,
            report_presolved_size: false,
            ..self.request.options.clone()
        };
        super::solve_with(sub, &request, self.backend, &mut |_| {})
    }

    /// The whole plan of `steps` (cut or padded to N + 1 states), verified; `None` when it is
    /// not a plan of the scene.
    fn finish(&self, mut steps: Vec<PlanStep>) -> Option<Plan> {
        let n = self.scene.steps();
        steps.truncate(n + 1);
        pad_to(&mut steps, n);
        let mut plan = plan_of_steps(self.scene, steps);
        plan.model = self.request.model.model;
        plan.solver = self.request.solver;
        plan.objective = plan.j_time.zip(plan.j_dist).map(|(t, d)| t + d);
        plan.verified = plan.completion_step.is_some() && verify(self.scene, &plan).is_valid();
        plan.verified.then_some(plan)
    }

    /// Keeps `plan` when it is better than the best so far, and hands it out.
    fn offer(
        &mut self,
        mut plan: Plan,
        progress: &mut dyn FnMut(&Progress),
        incumbent: &mut dyn FnMut(Plan),
    ) -> bool {
        let Some(objective) = plan.objective else {
            return false;
        };
        if let Some((_, best)) = &self.best {
            if objective >= best - IMPROVEMENT_TOLERANCE * best.abs() {
                return false;
            }
        }
        self.describe(&mut plan, objective);
        progress(&Progress {
            seconds: self.budget.elapsed(),
            primal_bound: Some(objective),
            dual_bound: Some(self.bound),
            nodes: None,
        });
        incumbent(plan.clone());
        self.best = Some((plan, objective));
        true
    }

    /// The status, stats and message of a plan of objective `objective`.
    fn describe(&self, plan: &mut Plan, objective: f64) {
        let gap = crate::solver::relative_gap(objective, self.bound);
        plan.stats.objective_bound = Some(self.bound);
        plan.stats.mip_gap = Some(gap);
        plan.stats.seconds = self.budget.elapsed();
        plan.stats.first_plan_seconds = Some(
            self.best
                .as_ref()
                .and_then(|(p, _)| p.stats.first_plan_seconds)
                .unwrap_or(plan.stats.seconds),
        );
        let optimal = gap <= self.request.options.mip_rel_gap;
        plan.status = if optimal {
            SolveStatus::Optimal
        } else {
            SolveStatus::Feasible
        };
        plan.message = Some(if optimal {
            "planned window by window (the table is too large for one MILP); the plan meets the lower bound, so it is optimal".to_owned()
        } else {
            format!(
                "planned window by window (the table is too large for one MILP); within {} of the best possible (a lower bound from the step bounds and the distances every delivery must travel)",
                crate::solver::gap_percent(gap)
            )
        });
    }

    /// Repairs windows of the best plan while time is left: each window size sweeps the plan
    /// from its start; a sweep that finds nothing better moves to larger windows.
    fn improve(&mut self, progress: &mut dyn FnMut(&Progress), incumbent: &mut dyn FnMut(Plan)) {
        let grippers = self.scene.end_effectors.len();
        // A round: every window size from one delivery (with several grippers such a window may
        // give its delivery to another: three grippers, six deliveries, 27 % → 24 % from the
        // bound), each swept until it finds nothing; once the windows of one delivery per
        // gripper find nothing, the whole model over the plan's completion is tried once (where
        // it is small). When a whole round finds nothing, the windows get twice the time, while
        // there is time. Before any window, where the whole model is small and the backend finds
        // plans without a start, it is cut at the earliest completion the step bounds allow
        // ([`whole`]): the windows keep their first plan's rounds, and a plan that completes
        // earlier beats any that completes later.
        let mut whole_tried = false;
        if self.earliest_first(progress, incumbent) {
            return;
        }
        while self.window_secs <= MAX_WINDOW_SECS {
            let mut size = 1;
            while size <= MAX_WINDOW_PER_GRIPPER * grippers {
                match self.sweep(size, progress, incumbent) {
                    None => return,
                    Some(true) => {}
                    Some(false) => size += 1,
                }
                // Once windows of one delivery per gripper find nothing, the whole model.
                if size > grippers && !whole_tried {
                    whole_tried = true;
                    if self.whole_model(progress, incumbent) {
                        return;
                    }
                }
            }
            self.window_secs *= 2.0;
        }
    }

    /// One sweep of the plan by windows of `size` deliveries: whether any was better; `None`
    /// when the solve must stop.
    fn sweep(
        &mut self,
        size: usize,
        progress: &mut dyn FnMut(&Progress),
        incumbent: &mut dyn FnMut(Plan),
    ) -> Option<bool> {
        let mut improved = false;
        for k in 0.. {
            if self.stopped() {
                return None;
            }
            let (best, _) = self.best.as_ref()?;
            let steps = best.steps.clone();
            let completion = best.completion_step.unwrap_or(steps.len() - 1);
            let marks = window::boundaries(&steps, completion);
            let Some(span) = window_at(self.scene, &steps, &marks, k, size) else {
                break;
            };
            if let Some(plan) = self.repair(&steps, span) {
                improved |= self.offer(plan, progress, incumbent);
            }
        }
        Some(improved)
    }

    /// The plan `steps` with the window between the boundaries `span` solved again; `None`
    /// when the window's MILP finds no plan or the spliced plan fails the verifier.
    fn repair(&self, steps: &[PlanStep], (from, to): (usize, usize)) -> Option<Plan> {
        let window = window::picked_between(self.scene, steps, from, to);
        let local = self
            .window_plan(&steps[from], &window, to - from, Some(&steps[from..=to]))
            .ok()?;
        let spliced = window::splice(self.scene, steps, (from, to), &window, &local)?;
        self.finish(spliced)
    }

    fn stopped(&self) -> bool {
        self.budget.is_spent() || self.request.options.is_cancelled()
    }

    /// The best plan (its `seconds` those of the whole solve), or a plan without steps when
    /// there is none.
    fn result(self) -> Plan {
        let seconds = self.budget.elapsed();
        match self.best {
            Some((mut plan, _)) => {
                plan.stats.seconds = seconds;
                plan
            }
            None => self.no_plan("no plan".into()),
        }
    }

    /// The answer when a check before the solve proves there is no plan: `infeasible`, with its
    /// reasons.
    fn infeasible(&self, reasons: Vec<crate::plan::Reason>) -> Plan {
        let mut plan = self.no_plan(String::new());
        plan.status = SolveStatus::Infeasible;
        plan.message = None;
        plan.reasons = reasons;
        plan
    }

    /// The answer when no plan was found: status `error`, what failed, and that it proves
    /// nothing.
    fn no_plan(&self, why: String) -> Plan {
        let mut plan = plan_of_steps(self.scene, Vec::new());
        plan.status = SolveStatus::Error;
        plan.model = self.request.model.model;
        plan.solver = self.request.solver;
        plan.j_time = None;
        plan.j_dist = None;
        plan.completion_step = None;
        plan.stats.seconds = self.budget.elapsed();
        plan.stats.objective_bound = Some(self.bound);
        plan.message = Some(format!(
            "the table is too large for one MILP and the window-by-window planner found no plan: {why}; this is no proof that none exists"
        ));
        plan
    }
}

/// The `k`-th window of `size` deliveries: from the boundary `marks[k]` to the first later
/// boundary by which at least `size` deliveries have been picked (fewer at the end of the
/// plan); `None` past the last.
fn window_at(
    scene: &Scene,
    steps: &[PlanStep],
    marks: &[usize],
    k: usize,
    size: usize,
) -> Option<(usize, usize)> {
    let &from = marks.get(k)?;
    let mut to = None;
    for &m in &marks[k + 1..] {
        to = Some(m);
        if window::picked_between(scene, steps, from, m).len() >= size {
            break;
        }
    }
    to.map(|to| (from, to))
}

/// The constructive start of a window's scene as its states up to its completion, verified.
fn constructive(sub: &Scene, request: &SolveRequest) -> Result<Option<Vec<PlanStep>>, SceneError> {
    let options = ModelOptions {
        model: request.model.model,
        tightened: true,
        ..ModelOptions::default()
    };
    let full = formulation::build(sub, options)?;
    let sub_bounds = bounds::step_bounds(sub, options.ties_held_deliveries());
    let Some(s) = start::constructive_start(sub, &full, &sub_bounds, None)? else {
        return Ok(None);
    };
    Ok(s.plan(sub, request.solver).as_ref().and_then(local_steps))
}

/// A verified plan's states up to its completion.
fn local_steps(plan: &Plan) -> Option<Vec<PlanStep>> {
    let c = plan.completion_step?;
    (plan.verified && plan.steps.len() > c).then(|| plan.steps[..=c].to_vec())
}

#[cfg(all(test, feature = "highs"))]
mod tests;
