//! End-to-end solves: both backends agree, every plan is verified, the models agree on
//! J_time, the printed-hard Hard model's gaps are caught by the verifier, infeasibility is
//! proven, exported files mean what our model means, and solves are deterministic.

// These solve with HiGHS (or compare against it): the microlp-only build (`--no-default-features`,
// what the browser ships) runs the unit tests, the validation and the verifier tests.
#![cfg(feature = "highs")]

use pickmilp::formulation::{self, Model, ModelOptions};
use pickmilp::scene::presets::preset;
use pickmilp::solver::{SolveOptions, SolveStatus, SolverKind};
use pickmilp::{solve, Plan, Scene, SolveRequest};

fn load(name: &str) -> Scene {
    if let Some(scene) = preset(name) {
        return scene.expect("valid preset");
    }
    let path = format!(
        "{}/../../tests/scenes/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    Scene::from_json(&std::fs::read_to_string(&path).expect("test scene"))
        .expect("valid test scene")
}

fn run(scene: &Scene, model: Model, printed_hard: bool, solver: SolverKind, gap: f64) -> Plan {
    let mut request = SolveRequest::plain(model);
    request.model.printed_hard = printed_hard;
    request.solver = solver;
    request.options = SolveOptions {
        mip_rel_gap: gap,
        time_limit_secs: Some(120.0),
        ..SolveOptions::default()
    };
    solve(scene, &request, &mut |_| {}).expect("solve runs")
}

/// The fast exact mode on the Hard model with HiGHS, optionally lexicographic.
fn fast_request(gap: f64, lexicographic: bool) -> SolveRequest {
    let mut request = SolveRequest::fast(Model::Hard);
    request.solver = SolverKind::Highs;
    request.lexicographic = lexicographic;
    request.options.mip_rel_gap = gap;
    request
}

fn verified(plan: &Plan) -> &Plan {
    assert_eq!(plan.status, SolveStatus::Optimal, "{:?}", plan.message);
    assert!(
        plan.verified,
        "plan failed verification: {:?}",
        plan.violations
    );
    plan
}

/// Scenes small enough for microlp in a test run.
const SMALL: &[&str] = &["one-delivery", "low-shelf"];

#[test]
fn both_backends_find_the_same_optimum_on_small_scenes() {
    for name in SMALL {
        let scene = load(name);
        for model in [Model::Baseline, Model::Hard, Model::HardSoft] {
            let highs = run(&scene, model, false, SolverKind::Highs, 1e-7);
            let micro = run(&scene, model, false, SolverKind::Microlp, 1e-7);
            let (h, m) = (
                verified(&highs).objective.unwrap_or(f64::NAN),
                verified(&micro).objective.unwrap_or(f64::NAN),
            );
            assert!(
                (h - m).abs() <= 1e-6 * h.abs().max(1.0),
                "{name} {model:?}: highs {h} vs microlp {m}"
            );
            assert_eq!(
                highs.completion_step, micro.completion_step,
                "{name} {model:?}"
            );
        }
    }
}

#[test]
fn default_scene_models_agree_on_completion_and_hard_halves_the_binaries() {
    let scene = load("two-deliveries-wall");
    let plans: Vec<Plan> = [Model::Baseline, Model::Hard, Model::HardSoft]
        .into_iter()
        .map(|m| run(&scene, m, false, SolverKind::Highs, 1e-4))
        .collect();
    for p in &plans {
        verified(p);
    }
    assert_eq!(plans[0].completion_step, plans[1].completion_step);
    assert_eq!(
        plans[1].completion_step, plans[2].completion_step,
        "Hard+Soft must keep the optimal completion time"
    );
    let ratio = plans[1].stats.binaries as f64 / plans[0].stats.binaries as f64;
    assert!(
        (0.4..0.6).contains(&ratio),
        "Hard/Baseline binaries {ratio}"
    );
    // The paper's printed Hard model keeps the same binaries: the fix only changes rows.
    let exact = formulation::build(
        &scene,
        ModelOptions {
            model: Model::Hard,
            printed_hard: true,
            tightened: false,
            horizon: None,
        },
    )
    .expect("builds");
    assert_eq!(exact.milp.binaries(), plans[1].stats.binaries);
}

#[test]
fn presets_solve_to_verified_plans() {
    for name in ["two-grippers", "tall-wall", "low-shelf", "one-delivery"] {
        let plan = run(&load(name), Model::Hard, false, SolverKind::Highs, 1e-4);
        verified(&plan);
        assert!(
            plan.steps.iter().any(|s| s
                .end_effectors
                .iter()
                .any(|e| e.action == pickmilp::Action::Pick)),
            "{name}"
        );
    }
}

#[test]
fn printed_hard_hard_lifts_through_a_neighbour_and_the_verifier_catches_it() {
    let scene = load("lift-through");
    for model in [Model::Hard, Model::HardSoft] {
        let exact = run(&scene, model, true, SolverKind::Highs, 1e-4);
        assert_eq!(exact.status, SolveStatus::Optimal);
        assert!(!exact.verified, "the printed model's plan should collide");
        assert!(
            exact
                .violations
                .iter()
                .any(|v| v.contains("A and B collide")),
            "{:?}",
            exact.violations
        );
        let fixed = run(&scene, model, false, SolverKind::Highs, 1e-4);
        verified(&fixed);
        let baseline = run(&scene, Model::Baseline, false, SolverKind::Highs, 1e-4);
        assert_eq!(verified(&baseline).completion_step, fixed.completion_step);
        assert!(
            exact.completion_step < fixed.completion_step,
            "the shortcut is what made it faster"
        );
    }
}

#[test]
fn a_swap_is_proven_infeasible_and_the_paper_model_overlaps() {
    let scene = load("swap-without-buffer");
    for model in [Model::Baseline, Model::Hard, Model::HardSoft] {
        let plan = run(&scene, model, false, SolverKind::Highs, 1e-4);
        assert_eq!(plan.status, SolveStatus::Infeasible, "{model:?}");
        assert!(plan.steps.is_empty());
    }
    let exact = run(&scene, Model::Hard, true, SolverKind::Highs, 1e-4);
    assert!(
        exact.status.has_solution() && !exact.verified,
        "{:?}",
        exact.status
    );
}

#[test]
fn exported_lp_and_mps_have_our_optimum() {
    let scene = load("low-shelf");
    for model in [Model::Baseline, Model::HardSoft] {
        let options = ModelOptions {
            model,
            printed_hard: false,
            tightened: false,
            horizon: None,
        };
        let f = formulation::build(&scene, options).expect("builds");
        let ours = run(&scene, model, false, SolverKind::Highs, 1e-9)
            .objective
            .expect("optimum");
        let dir = std::env::temp_dir().join(format!("pickmilp-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        for (ext, text) in [
            ("lp", pickmilp::milp::export::to_lp(&f.milp, "t")),
            ("mps", pickmilp::milp::export::to_mps(&f.milp, "t")),
        ] {
            let path = dir.join(format!("model-{}.{ext}", model.name()));
            std::fs::write(&path, text).expect("write");
            let opts = SolveOptions {
                mip_rel_gap: 1e-9,
                ..SolveOptions::default()
            };
            let (status, objective) =
                pickmilp::solver::solve_model_file(&path, &opts).expect("HiGHS reads it");
            assert_eq!(status, SolveStatus::Optimal, "{ext}");
            let theirs = objective.expect("objective");
            assert!(
                (ours - theirs).abs() < 1e-7,
                "{ext} {model:?}: ours {ours}, file {theirs}"
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}

#[test]
fn same_scene_same_model_same_solver_same_plan() {
    let scene = load("two-grippers");
    let a = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-4);
    let b = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-4);
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.objective, b.objective);
    let scene = load("one-delivery");
    let a = run(&scene, Model::Hard, false, SolverKind::Microlp, 1e-4);
    let b = run(&scene, Model::Hard, false, SolverKind::Microlp, 1e-4);
    assert_eq!(a.steps, b.steps);
}

#[test]
fn a_plan_round_trips_through_json() {
    let plan = run(
        &load("one-delivery"),
        Model::Hard,
        false,
        SolverKind::Highs,
        1e-4,
    );
    let again = Plan::from_json(&plan.to_json()).expect("reads back");
    assert_eq!(plan, again);
}

#[test]
fn a_limit_without_a_plan_is_reported_as_such_and_a_verified_start_is_kept() {
    // Two deliveries over the wall, stopped after one node: microlp has no plan by then (a
    // count, not a time, so this ends the same way on every machine).
    let scene = load("two-deliveries-wall");
    let mut request = SolveRequest::plain(Model::Hard);
    request.solver = SolverKind::Microlp;
    request.options.node_limit = Some(1);
    let plan = solve(&scene, &request, &mut |_| {}).expect("runs");
    assert_eq!(plan.status, SolveStatus::NodeLimit);
    assert!(plan.steps.is_empty() && !plan.verified);
    // One box: its one schedule is solved whole (over the wall the schedules' bounds prove the
    // start optimal before any solve; see the next test).
    let scene = load("one-delivery");
    for solver in [SolverKind::Highs, SolverKind::Microlp] {
        // In the fast mode the constructive start is a verified plan: it is the answer, not
        // "no plan" (status feasible, exit 0 in the CLI).
        let mut request = SolveRequest::fast(Model::Hard);
        request.solver = solver;
        request.options.node_limit = Some(1);
        let backend = solver.backend().expect("backend");
        let mut offered = Vec::new();
        let plan = pickmilp::solve_observed(
            &scene,
            &request,
            &NoPlanBackend(backend.as_ref()),
            &mut |_| {},
            &mut |p| offered.push(p),
        )
        .expect("runs");
        assert_eq!(plan.status, SolveStatus::Feasible, "{solver:?}");
        assert!(plan.verified && !plan.steps.is_empty(), "{solver:?}");
        assert_eq!(Some(&plan.steps), offered.first().map(|p| &p.steps));
    }
}

#[test]
fn the_schedules_bounds_can_prove_the_start_optimal_without_a_solve() {
    // Two boxes over the wall at a gap of 1e-4: the start completes at the bound, and each
    // order's J_dist bound (the legs over the wall) comes within the gap of it, so no
    // subproblem is solved. The answer is still the model's optimum within that gap.
    let scene = load("two-deliveries-wall");
    let fast = solve(&scene, &fast_request(1e-4, false), &mut |_| {}).expect("solves");
    verified(&fast);
    assert_eq!(fast.stats.nodes, Some(0), "no subproblem was solved");
    let gap = fast.stats.mip_gap.expect("a gap");
    assert!(gap > 0.0 && gap <= 1e-4, "{gap}");
    let plain = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-7);
    let (a, b) = (
        verified(&plain).objective.unwrap_or(f64::NAN),
        fast.objective.unwrap_or(f64::NAN),
    );
    assert!(
        b >= a - 1e-7 * a.abs() && b <= a + 1e-4 * a.abs(),
        "plain {a} vs fast {b}"
    );
    assert_eq!(fast.completion_step, plain.completion_step);
}

/// A backend that runs the real one but throws its plan away, as a solver stopped before its
/// first incumbent does.
struct NoPlanBackend<'a>(&'a dyn pickmilp::solver::MilpSolver);

impl pickmilp::solver::MilpSolver for NoPlanBackend<'_> {
    fn kind(&self) -> SolverKind {
        self.0.kind()
    }
    fn capabilities(&self) -> pickmilp::solver::Capabilities {
        pickmilp::solver::Capabilities::ALL
    }

    fn version(&self) -> String {
        self.0.version()
    }
    fn solve(
        &self,
        milp: &pickmilp::Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&pickmilp::solver::Progress),
    ) -> Result<pickmilp::solver::MilpSolution, pickmilp::solver::SolverError> {
        let mut solution = self.0.solve(milp, options, progress)?;
        solution.status = SolveStatus::NodeLimit;
        solution.values = None;
        solution.objective = None;
        Ok(solution)
    }
}

#[test]
fn cheap_checks_explain_a_swap_and_a_short_horizon_without_solving() {
    // The checks before the solve, on the model as built (the fast mode runs them; `--plain`
    // does not).
    let checked = |scene: &Scene| {
        let mut request = SolveRequest::plain(Model::Hard);
        request.checks_before = true;
        request.solver = SolverKind::Highs;
        solve(scene, &request, &mut |_| {}).expect("solve runs")
    };
    let plan = checked(&load("swap-without-buffer"));
    assert_eq!(plan.status, SolveStatus::Infeasible);
    let cycle = plan.reasons.iter().find(|r| {
        matches!(
            r.kind,
            pickmilp::why::explain::ReasonKind::TargetCycle { .. }
        )
    });
    let cycle = cycle.unwrap_or_else(|| panic!("no cycle reason: {:?}", plan.reasons));
    assert!(cycle.message.contains("A → B"), "{}", cycle.message);
    assert_eq!(plan.stats.nodes, None, "no solver ran");

    let mut scene = load("two-deliveries-wall");
    scene.planning.steps = 6;
    let plan = checked(&scene);
    assert_eq!(plan.status, SolveStatus::Infeasible);
    let short = plan.reasons.iter().find_map(|r| match r.kind {
        pickmilp::why::explain::ReasonKind::HorizonTooShort { needed, given } => {
            Some((needed, given))
        }
        _ => None,
    });
    let (needed, given) = short.unwrap_or_else(|| panic!("no horizon reason: {:?}", plan.reasons));
    assert_eq!(given, 6);
    assert!(needed > 6 && needed <= 16, "{needed}");
}

#[test]
fn tightened_models_keep_the_optimum() {
    for name in ["one-delivery", "low-shelf", "two-grippers", "tall-wall"] {
        let scene = load(name);
        let plain = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-7);
        let request = fast_request(1e-7, false);
        let tight = solve(&scene, &request, &mut |_| {}).expect("solves");
        let (a, b) = (
            verified(&plain).objective.unwrap_or(f64::NAN),
            verified(&tight).objective.unwrap_or(f64::NAN),
        );
        assert!((a - b).abs() <= 1e-6, "{name}: {a} vs {b}");
        assert_eq!(tight.completion_step, plain.completion_step, "{name}");
        assert!(
            tight.stats.binaries <= plain.stats.binaries,
            "{name}: a shorter horizon has fewer binaries"
        );
    }
}

#[test]
fn lexicographic_hard_soft_keeps_the_full_horizons_objective() {
    // Phase 2 used to cut the horizon at the earliest completion, which drops J_route's cost
    // after it: another objective than the model's.
    let scene = load("differential-route-tail");
    let plain = run(&scene, Model::HardSoft, false, SolverKind::Highs, 1e-7);
    let mut request = fast_request(1e-7, true);
    request.model.model = Model::HardSoft;
    let lex = solve(&scene, &request, &mut |_| {}).expect("solves");
    verified(&lex);
    assert_eq!(lex.completion_step, plain.completion_step);
    let (a, b) = (
        verified(&plain).objective.unwrap_or(f64::NAN),
        lex.objective.unwrap_or(f64::NAN),
    );
    assert!((a - b).abs() <= 1e-6 * a.abs(), "{a} vs {b}");
}

#[test]
fn lexicographic_solving_finds_the_same_optimum() {
    let scene = load("two-grippers");
    let plain = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-6);
    let request = fast_request(1e-6, true);
    let lex = solve(&scene, &request, &mut |_| {}).expect("solves");
    verified(&lex);
    assert_eq!(lex.completion_step, plain.completion_step);
    let (a, b) = (
        plain.objective.unwrap_or(f64::NAN),
        lex.objective.unwrap_or(f64::NAN),
    );
    assert!((a - b).abs() <= 1e-5, "{a} vs {b}");
}

#[test]
fn an_infeasibility_only_the_solver_sees_is_traced_to_the_obstacle_rows() {
    // The tall wall, lowered under a low ceiling: a delivery alone fits over it, with the
    // gripper on top it does not, so the plan goes around and needs more steps than the
    // bounds (which follow the delivery alone over the top) say. One step short of the
    // optimum, the cheap checks pass and the solver has to prove it.
    let mut scene = load("tall-wall");
    scene.workspace.max.z = 0.28;
    scene.obstacles[0].center.z = 0.1;
    scene.obstacles[0].size.z = 0.2;
    let plan = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-4);
    let optimum = verified(&plan).completion_step.expect("completes");
    let bound = pickmilp::analysis::bounds::step_bounds(&scene, true).completion;
    assert!(
        optimum > bound,
        "the detour costs steps: optimum {optimum}, bound {bound}"
    );
    scene.planning.steps = (optimum - 1) as u64;
    assert!(pickmilp::why::explain::explain(&scene).is_empty());
    let plan = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-4);
    assert_eq!(plan.status, SolveStatus::Infeasible);
    let reason = plan.reasons.first().expect("a reason");
    match &reason.kind {
        pickmilp::why::explain::ReasonKind::SolverProved { groups } => {
            assert!(
                groups.iter().any(|g| g == "(18)"),
                "{groups:?}: {}",
                reason.message
            );
        }
        other => panic!("unexpected reason {other:?}"),
    }
    assert!(reason
        .message
        .contains("collision avoidance with the obstacles"));
}

#[test]
fn the_constructive_plan_is_offered_verified_and_no_better_than_the_optimum() {
    let scene = load("two-deliveries-wall");
    let request = fast_request(1e-4, false);
    let backend = request.solver.backend().expect("HiGHS");
    let mut offered = Vec::new();
    let best =
        pickmilp::solve_observed(&scene, &request, backend.as_ref(), &mut |_| {}, &mut |p| {
            offered.push(p)
        })
        .expect("solves");
    let first = offered.first().expect("a constructive plan");
    assert!(first.verified);
    assert_eq!(first.status, SolveStatus::Feasible);
    assert!(verified(&best).objective <= first.objective);
    assert!(best.completion_step <= first.completion_step);
}

#[test]
fn the_plain_optimum_keeps_every_step_bound_and_grasp_window() {
    // The windows and bounds fix columns in the fast mode; the optimum of the model solved as
    // built must never need a step outside them (one gripper and two).
    for name in ["one-delivery", "low-shelf", "tall-wall", "two-grippers"] {
        let scene = load(name);
        let plan = run(&scene, Model::Hard, false, SolverKind::Highs, 1e-6);
        verified(&plan);
        let broken = pickmilp::analysis::proofs::bound_violations(&scene, &plan, true);
        assert!(broken.is_empty(), "{name}: {broken:?}");
        let picks = plan
            .steps
            .iter()
            .flat_map(|s| &s.end_effectors)
            .filter(|e| e.action == pickmilp::Action::Pick)
            .count();
        assert_eq!(
            picks,
            scene.deliveries_to_move().len(),
            "{name}: one pick each"
        );
    }
}
