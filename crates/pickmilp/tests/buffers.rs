//! Buffer zones (this project's addition): a swap plans through a zone and verifies, the fast
//! mode keeps the model's optimum with a zone, a scene without one is still proven infeasible
//! and told where a zone would fit, a zone too small or a cap of one grasp is named, zones are
//! validated as boxes, and a scene without zones builds exactly the paper's model.

// These solve with HiGHS (or compare against it): the microlp-only build (`--no-default-features`,
// what the browser ships) runs the unit tests, the validation and the verifier tests.
#![cfg(feature = "highs")]

use pickmilp::formulation::{self, Model, ModelOptions};
use pickmilp::milp::Group;
use pickmilp::plan::Action;
use pickmilp::scene::presets::preset;
use pickmilp::scene::SceneErrorKind;
use pickmilp::solver::{SolveStatus, SolverKind};
use pickmilp::why::explain::ReasonKind;
use pickmilp::{solve, Plan, Scene, SolveRequest};

fn swap() -> Scene {
    preset("swap").expect("bundled").expect("valid")
}

fn run(scene: &Scene, request: SolveRequest) -> Plan {
    let mut request = request;
    request.solver = SolverKind::Highs;
    request.options.time_limit_secs = Some(120.0);
    solve(scene, &request, &mut |_| {}).expect("solve runs")
}

/// The model as built proves the same completion and objective as the fast plan `fast`, and its
/// plan keeps every bound and grasp window the fast mode fixed columns by.
fn same_optimum_as_built(scene: &Scene, fast: &Plan) {
    let plain = run(scene, SolveRequest::plain(Model::Hard));
    assert_eq!(plain.status, SolveStatus::Optimal);
    assert!(fast.verified && plain.verified, "{:?}", plain.violations);
    assert_eq!(plain.completion_step, fast.completion_step);
    let (f, p) = (
        fast.objective.expect("fast"),
        plain.objective.expect("plain"),
    );
    assert!((f - p).abs() <= 1e-4 * p.abs(), "fast {f} vs plain {p}");
    let broken = pickmilp::analysis::proofs::bound_violations(scene, &plain, true);
    assert!(broken.is_empty(), "{broken:?}");
}

fn cycle_message(plan: &Plan) -> &str {
    assert_eq!(plan.status, SolveStatus::Infeasible);
    plan.reasons
        .iter()
        .find(|r| matches!(r.kind, ReasonKind::TargetCycle { .. }))
        .map(|r| r.message.as_str())
        .unwrap_or_else(|| panic!("no cycle reason: {:?}", plan.reasons))
}

#[test]
fn a_swap_plans_through_the_buffer_zone_and_the_fast_mode_keeps_the_optimum() {
    let scene = swap();
    let fast = run(&scene, SolveRequest::fast(Model::Hard));
    assert_eq!(fast.status, SolveStatus::Optimal, "{:?}", fast.message);
    assert!(fast.verified, "{:?}", fast.violations);
    let actions: Vec<(Action, String)> = fast
        .steps
        .iter()
        .filter_map(|s| {
            let e = &s.end_effectors[0];
            (e.action != Action::Move && e.action != Action::Carry)
                .then(|| (e.action, e.delivery.clone().unwrap_or_default()))
        })
        .collect();
    let set_downs = actions
        .iter()
        .filter(|(a, _)| *a == Action::SetDown)
        .count();
    assert_eq!(set_downs, 1, "{actions:?}");
    // The delivery set down is picked again and placed.
    let (_, parked) = actions
        .iter()
        .find(|(a, _)| *a == Action::SetDown)
        .expect("one");
    let picks_of_parked = actions
        .iter()
        .filter(|(a, d)| *a == Action::Pick && d == parked)
        .count();
    assert_eq!(picks_of_parked, 2, "{actions:?}");
    assert_eq!(fast.completion_step, Some(12));

    // The regrasp bound is the optimum's completion step here: 12.
    same_optimum_as_built(&scene, &fast);
    let bounds = pickmilp::analysis::bounds::step_bounds(&scene, true);
    assert_eq!(bounds.completion, 12);
    assert!(pickmilp::analysis::schedule::regrasp_windows(&scene, 12, true).is_some());
}

#[test]
fn without_a_zone_the_swap_is_infeasible_and_told_where_one_would_fit() {
    let mut scene = swap();
    scene.buffers.clear();
    let plan = run(&scene, SolveRequest::fast(Model::Hard));
    let message = cycle_message(&plan);
    assert!(message.contains("add a buffer zone"), "{message}");
    assert!(message.contains("would hold"), "{message}");
    // The suggested zone itself is checked where it is made (`why::buffer_spot`'s tests).
}

#[test]
fn a_zone_too_small_and_a_cap_of_one_grasp_are_named() {
    let mut small = swap();
    small.buffers[0].size.x = 0.04;
    let message = cycle_message(&run(&small, SolveRequest::fast(Model::Hard))).to_string();
    assert!(message.contains("too small for any of them"), "{message}");

    let mut capped = swap();
    capped.planning.max_grasps = 1;
    let message = cycle_message(&run(&capped, SolveRequest::fast(Model::Hard))).to_string();
    assert!(message.contains("max_grasps is 1"), "{message}");
}

#[test]
fn only_scenes_with_zones_get_the_buffer_rows() {
    let count = |scene: &Scene, group: Group| {
        let f = formulation::build(scene, ModelOptions::default()).expect("builds");
        f.milp
            .group_counts()
            .into_iter()
            .find(|(g, _)| *g == group)
            .map_or(0, |(_, c)| c.rows)
    };
    let mut without = swap();
    without.buffers.clear();
    for group in [Group::BufferZone, Group::BufferSetDown, Group::GraspCap] {
        assert!(count(&swap(), group) > 0, "{group:?}");
        assert_eq!(count(&without, group), 0, "{group:?}");
    }
    // Two deliveries, one zone, steps 1..=N: 6 position rows and one set-down row per step.
    let n = swap().steps();
    assert_eq!(count(&swap(), Group::BufferZone), 2 * 6 * n);
    assert_eq!(count(&swap(), Group::BufferSetDown), 2 * n);
    assert_eq!(count(&swap(), Group::GraspCap), 2);
}

/// An edit of the swap scene, the error kind it must give and the field it must name.
type Case = (
    &'static str,
    Box<dyn Fn(&mut Scene)>,
    SceneErrorKind,
    &'static str,
);

#[test]
fn zones_are_validated_as_boxes_on_something() {
    let cases: [Case; 5] = [
        (
            "in the air",
            Box::new(|s| s.buffers[0].center.z = 0.1),
            SceneErrorKind::Buffer,
            "buffers[0].center",
        ),
        (
            "outside",
            Box::new(|s| s.buffers[0].center.x = 0.79),
            SceneErrorKind::OutsideWorkspace,
            "buffers[0]",
        ),
        (
            "same name",
            Box::new(|s| s.buffers[0].name = "A".into()),
            SceneErrorKind::Name,
            "buffers[0].name",
        ),
        (
            "flat",
            Box::new(|s| s.buffers[0].size.z = 0.0),
            SceneErrorKind::NonPositive,
            "buffers[0].size",
        ),
        (
            "no grasps",
            Box::new(|s| s.planning.max_grasps = 0),
            SceneErrorKind::Steps,
            "planning.max_grasps",
        ),
    ];
    for (what, edit, kind, field) in cases {
        let mut scene = swap();
        edit(&mut scene);
        let err = scene.validate().expect_err(what);
        assert_eq!(
            (err.kind, err.field.as_str()),
            (kind, field),
            "{what}: {err}"
        );
    }
    // On top of an obstacle that carries it, and not into one.
    let mut scene = swap();
    scene.obstacles.push(pickmilp::scene::Obstacle {
        name: "crate".into(),
        center: glam::DVec3::new(0.35, 0.15, 0.05),
        size: glam::DVec3::new(0.1, 0.1, 0.1),
    });
    let err = scene.validate().expect_err("the zone is inside the crate");
    assert_eq!(err.kind, SceneErrorKind::Buffer, "{err}");
    scene.buffers[0].center.z = 0.105;
    scene
        .validate()
        .expect("a zone on the crate's top is valid");
}

#[test]
fn plans_with_set_downs_round_trip_and_old_plans_read_as_before() {
    let mut scene = swap();
    scene.planning.steps = 14;
    let plan = run(&scene, SolveRequest::fast(Model::Hard));
    assert!(plan.verified, "{:?}", plan.violations);
    let json = plan.to_json();
    assert!(
        json.contains("\"set_down\""),
        "the action is written as set_down"
    );
    assert_eq!(Plan::from_json(&json).expect("reads back"), plan);
    // A scene without zones writes no `buffers` and no `max_grasps`: files stay as they were.
    let mut plain = swap();
    plain.buffers.clear();
    let text = plain.to_json();
    assert!(
        !text.contains("buffers") && !text.contains("max_grasps"),
        "{text}"
    );
}

#[test]
fn a_scene_with_a_zone_and_nothing_to_move_plans_at_once() {
    // Found by the differential harness: the lift start looked at the first delivery of an
    // empty order.
    let mut scene = swap();
    for d in &mut scene.deliveries {
        d.target = d.start;
    }
    let plan = run(&scene, SolveRequest::fast(Model::Hard));
    assert_eq!(plan.status, SolveStatus::Optimal);
    assert!(plan.verified, "{:?}", plan.violations);
    assert_eq!(plan.completion_step, Some(0));
}

#[test]
fn one_group_of_grasp_sequences_at_a_time_finds_the_models_optimum() {
    // The start of this seeded swap is not optimal, so the groups of sequences of grasps
    // through the zone must find what the model as built finds.
    let path = format!(
        "{}/../../tests/scenes/swap-seeded.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let scene = Scene::from_json(&std::fs::read_to_string(path).expect("test scene"))
        .expect("valid test scene");
    let fast = run(&scene, SolveRequest::fast(Model::Hard));
    assert_eq!(fast.status, SolveStatus::Optimal);
    same_optimum_as_built(&scene, &fast);
}
