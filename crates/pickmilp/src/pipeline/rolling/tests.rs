//! The large-table planner's tests: first plans, repairs, the whole model inside it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::*;
use crate::formulation::Model;
use crate::scene::tables;
use crate::solver::SolverKind;

/// The fast mode on `scene` with HiGHS, stopped through `cancel` once `stop_after` plans
/// have come; every plan handed out, and the result.
fn solve_until(scene: &Scene, stop_after: usize) -> (Vec<Plan>, Plan) {
    let cancel = Arc::new(AtomicBool::new(false));
    let mut request = SolveRequest::fast(Model::Hard);
    request.solver = SolverKind::Highs;
    request.options.cancel = Some(cancel.clone());
    let backend = request.solver.backend().expect("HiGHS");
    let mut seen: Vec<Plan> = Vec::new();
    let plan =
        crate::pipeline::solve_observed(scene, &request, backend.as_ref(), &mut |_| {}, &mut |p| {
            seen.push(p);
            if seen.len() >= stop_after {
                cancel.store(true, Ordering::Relaxed);
            }
        })
        .expect("runs");
    (seen, plan)
}

#[test]
fn a_table_of_thirty_gets_a_verified_plan_at_once_and_cancel_keeps_it() {
    let scene = tables::generate(30, 1, 5).expect("a table");
    assert!(
        needed(&scene, None),
        "thirty deliveries are past the whole model"
    );
    let (seen, plan) = solve_until(&scene, 1);
    assert_eq!(seen.len(), 1);
    assert!(plan.verified && verify(&scene, &plan).is_valid());
    assert_eq!(plan.status, SolveStatus::Feasible);
    assert_eq!(plan.objective, seen[0].objective);
    let bound = plan.stats.objective_bound.expect("a bound");
    let objective = plan.objective.expect("an objective");
    assert!(
        bound > 0.0 && bound <= objective,
        "{bound} against {objective}"
    );
    assert!(plan
        .message
        .as_deref()
        .is_some_and(|m| m.contains("% of the best possible")));
}

#[test]
fn every_improvement_is_verified_and_better_than_the_one_before() {
    let scene = tables::generate(12, 1, 2).expect("a table");
    assert!(needed(&scene, None));
    let (seen, plan) = solve_until(&scene, 3);
    assert!(seen.len() >= 2, "the windows improve the first plan");
    for pair in seen.windows(2) {
        assert!(
            pair[1].objective < pair[0].objective,
            "{:?}",
            pair.iter().map(|p| p.objective).collect::<Vec<_>>()
        );
    }
    for p in &seen {
        assert!(verify(&scene, p).is_valid());
    }
    assert_eq!(plan.objective, seen.last().and_then(|p| p.objective));
}

#[test]
fn two_grippers_share_a_large_table() {
    let scene = tables::generate(16, 2, 3).expect("a table");
    assert!(needed(&scene, None));
    let (_, plan) = solve_until(&scene, 1);
    assert!(plan.verified && verify(&scene, &plan).is_valid());
    let busy = (0..2).filter(|&i| {
        plan.steps
            .iter()
            .any(|s| s.end_effectors[i].action == crate::plan::Action::Pick)
    });
    assert_eq!(busy.count(), 2, "both grippers carry");
}

#[test]
fn a_cycle_of_targets_is_proven_without_a_zone_and_only_reported_with_one() {
    // Two boxes of a large table trade places: with no zone the check before the solve
    // proves it impossible; with a zone on the wall the model may have a plan, and the
    // windows, which set nothing down, say they found none, and that it proves nothing.
    let mut scene = tables::generate(13, 1, 4).expect("a table");
    let (a, b) = (scene.deliveries[0].start, scene.deliveries[1].start);
    scene.deliveries[0].target = b;
    scene.deliveries[1].target = a;
    assert!(needed(&scene, None));
    let (_, plan) = solve_until(&scene, 1);
    assert_eq!(plan.status, SolveStatus::Infeasible);
    assert!(!plan.reasons.is_empty());
    scene.buffers.push(crate::scene::Buffer {
        name: "on the wall".into(),
        center: glam::DVec3::new(0.4, 0.0, 0.175),
        size: glam::DVec3::new(0.05, 0.1, 0.05),
    });
    scene.validate().expect("valid with a zone");
    let (seen, plan) = solve_until(&scene, 1);
    assert!(seen.is_empty());
    assert_eq!(plan.status, SolveStatus::Error);
    assert!(plan.steps.is_empty() && !plan.verified);
    let message = plan.message.unwrap_or_default();
    assert!(
        message.contains("cycle") && message.contains("no proof"),
        "{message}"
    );
}

#[test]
fn a_window_spliced_back_as_it_was_changes_nothing() {
    let scene = tables::generate(12, 1, 2).expect("a table");
    let (seen, _) = solve_until(&scene, 1);
    let steps = &seen[0].steps;
    let c = seen[0].completion_step.expect("complete");
    let marks = window::boundaries(steps, c);
    let (from, to) = window_at(&scene, steps, &marks, 2, 2).expect("a window");
    let moved = window::picked_between(&scene, steps, from, to);
    assert_eq!(moved.len(), 2);
    let local = window::local_states(&moved, &steps[from..=to]);
    let spliced = window::splice(&scene, steps, (from, to), &moved, &local).expect("splices");
    assert_eq!(spliced.len(), steps.len());
    for (a, b) in spliced.iter().zip(steps) {
        assert_eq!(a.deliveries, b.deliveries);
        for (x, y) in a.end_effectors.iter().zip(&b.end_effectors) {
            assert!(x.position.distance(y.position) < 1e-12);
        }
    }
}

#[test]
fn the_whole_model_over_the_first_plans_completion_proves_a_small_table_optimal() {
    // Two deliveries: the model over the windows' plan's completion is small; its optimum,
    // found from that plan, is the fast mode's optimum of the whole scene, and a proof.
    let scene = tables::generate(2, 1, 7).expect("a table");
    let mut request = SolveRequest::fast(Model::Hard);
    request.solver = SolverKind::Highs;
    let backend = request.solver.backend().expect("HiGHS");
    let (mut planner, first) = planner_with_first_plan(&scene, &request, backend.as_ref());
    let first_objective = first.objective.expect("objective");
    let bound_before = planner.bound;
    let mut handed = Vec::new();
    assert!(
        planner.whole_model(&mut |_| {}, &mut |p| handed.push(p)),
        "two deliveries close"
    );
    let plan = planner.result();
    assert!(plan.verified && verify(&scene, &plan).is_valid());
    assert_eq!(plan.status, SolveStatus::Optimal);
    let objective = plan.objective.expect("objective");
    assert!(objective <= first_objective);
    assert!(plan.stats.objective_bound.expect("bound") >= bound_before);
    assert_is_the_fast_modes_optimum(&scene, &request, objective);
}

/// The fast mode solves `scene` whole to an optimum that `objective` meets within the gap.
fn assert_is_the_fast_modes_optimum(scene: &Scene, request: &SolveRequest, objective: f64) {
    let whole = crate::pipeline::solve(scene, request, &mut |_| {}).expect("runs");
    assert_eq!(whole.status, SolveStatus::Optimal);
    let reference = whole.objective.expect("objective");
    assert!(
        (objective - reference).abs() <= request.options.mip_rel_gap * reference + 1e-9,
        "{objective} vs the whole scene's {reference}"
    );
}

/// A planner of `scene` (fast mode, HiGHS, no time limit) holding the windows' first plan, and
/// that plan.
fn planner_with_first_plan<'a>(
    scene: &'a Scene,
    request: &'a SolveRequest,
    backend: &'a dyn MilpSolver,
) -> (Planner<'a>, Plan) {
    let step_bounds = bounds::step_bounds(scene, true);
    let mut planner = Planner {
        scene,
        request,
        backend,
        budget: Budget::start(None),
        bound: lower::objective_lower_bound(scene, &step_bounds),
        earliest_completion: step_bounds.completion,
        best: None,
        window_secs: WINDOW_SECS,
    };
    let first = planner
        .finish(planner.first_plan(&step_bounds).expect("a first plan"))
        .expect("verified");
    planner.offer(first.clone(), &mut |_| {}, &mut |_| {});
    (planner, first)
}

/// The table of two grippers and four deliveries the tests of the earliest completion use, the
/// fast mode's request on `solver` and its backend.
fn two_grippers_four_boxes(solver: SolverKind) -> (Scene, SolveRequest, Box<dyn MilpSolver>) {
    let scene = tables::generate(4, 2, 1).expect("a table");
    let mut request = SolveRequest::fast(Model::Hard);
    request.solver = solver;
    let backend = request.solver.backend().expect("a backend built in");
    (scene, request, backend)
}

#[test]
fn the_earliest_completion_first_finds_what_the_windows_order_misses() {
    // Two grippers, four deliveries: the windows' first plan works in rounds of one delivery per
    // gripper and completes at step 22; the model cut at the step bounds' 15 has the optimum.
    let (scene, request, backend) = two_grippers_four_boxes(SolverKind::Highs);
    let (mut planner, first) = planner_with_first_plan(&scene, &request, backend.as_ref());
    let earliest = planner.earliest_completion;
    assert!(first.completion_step.expect("completes") > earliest + 2);
    let mut handed = Vec::new();
    assert!(planner.earliest_first(&mut |_| {}, &mut |p| handed.push(p)));
    let plan = planner.result();
    assert!(plan.verified && verify(&scene, &plan).is_valid());
    assert_eq!(plan.status, SolveStatus::Optimal);
    assert_eq!(plan.completion_step, Some(earliest));
    assert_eq!(handed.last().and_then(|p| p.objective), plan.objective);
    let objective = plan.objective.expect("objective");
    assert!(objective < first.objective.expect("objective"));
    // The fast mode on the whole scene (small enough for it) agrees.
    assert!(!needed(&scene, None));
    assert_is_the_fast_modes_optimum(&scene, &request, objective);
}

#[test]
fn a_backend_that_needs_a_start_is_not_given_a_cut_without_one() {
    // microlp finds no plan without a start: the cut before the windows' completion is left to
    // backends with primal heuristics, and the windows go first, as before.
    let (scene, request, backend) = two_grippers_four_boxes(SolverKind::Microlp);
    let (mut planner, first) = planner_with_first_plan(&scene, &request, backend.as_ref());
    let (mut handed, mut reports) = (0, 0);
    assert!(!planner.earliest_first(&mut |_| reports += 1, &mut |_| handed += 1));
    assert_eq!((handed, reports), (0, 0), "no solve ran");
    assert_eq!(planner.result().objective, first.objective);
}

#[test]
fn each_completion_the_cut_model_rules_out_raises_the_bound() {
    // The same table with a weaker start: no plan is known to complete before two steps
    // earlier than the step bounds say. The cuts there and one step later have no plan (the
    // fast mode proves it), each proof raises the bound's J_time, and the cut at the step
    // bounds' completion has the optimum, which the raised bound never passes.
    let (scene, request, backend) = two_grippers_four_boxes(SolverKind::Highs);
    let (mut planner, _) = planner_with_first_plan(&scene, &request, backend.as_ref());
    let earliest = planner.earliest_completion;
    planner.earliest_completion = earliest - 2;
    planner.bound = lower::completing_from(&scene, earliest - 2);
    let mut bounds_seen = Vec::new();
    assert!(planner.earliest_first(&mut |p| bounds_seen.extend(p.dual_bound), &mut |_| {}));
    assert_eq!(
        planner.earliest_completion, earliest,
        "two completions ruled out"
    );
    let plan = planner.result();
    assert_eq!(plan.completion_step, Some(earliest));
    let objective = plan.objective.expect("objective");
    let bound = plan.stats.objective_bound.expect("a bound");
    assert!(bound >= lower::completing_from(&scene, earliest) && bound <= objective);
    assert!(
        bounds_seen.iter().all(|&b| b <= objective),
        "{bounds_seen:?}"
    );
}
