//! Every kind of scene error: the right kind, the right field, and no panic.

use pickmilp::scene::MAX_STEPS;
use pickmilp::{Scene, SceneErrorKind as K};
use serde_json::{json, Value};

fn base() -> Value {
    json!({
        "format": "pickmilp-scene/1",
        "name": "test",
        "workspace": {"min": [0.0, -0.3, 0.0], "max": [0.8, 0.3, 0.4]},
        "end_effectors": [{"name": "g", "size": [0.04, 0.04, 0.04], "start": [0.4, 0.0, 0.3], "max_speed": [0.4, 0.2, 0.2]}],
        "deliveries": [
            {"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.15, 0.1, 0.025], "target": [0.65, -0.1, 0.025], "margin": [0.0, 0.0, 0.02]},
            {"name": "B", "size": [0.05, 0.05, 0.05], "start": [0.2, -0.12, 0.025], "target": [0.6, 0.12, 0.025]}
        ],
        "obstacles": [{"name": "wall", "center": [0.4, 0.0, 0.075], "size": [0.05, 0.5, 0.15]}],
        "planning": {"dt": 0.5, "steps": 30, "alpha": 1.0}
    })
}

fn expect(value: Value, kind: K, field: &str) {
    let text = value.to_string();
    let err = Scene::from_json(&text).expect_err("scene should be refused");
    assert_eq!(err.kind, kind, "{err}");
    assert!(
        err.field.starts_with(field),
        "field {:?} should start with {field:?}: {err}",
        err.field
    );
    assert!(!err.message.is_empty());
}

fn with(mut v: Value, pointer: &str, new: Value) -> Value {
    *v.pointer_mut(pointer)
        .unwrap_or_else(|| panic!("no {pointer}")) = new;
    v
}

#[test]
fn base_scene_is_valid_and_round_trips() {
    let scene = Scene::from_json(&base().to_string()).expect("valid");
    let again = Scene::from_json(&scene.to_json()).expect("valid");
    assert_eq!(scene, again);
    assert_eq!(
        scene.deliveries[1].margin,
        glam::DVec3::ZERO,
        "margin defaults to zero"
    );
}

#[test]
fn malformed_json_names_line_and_column() {
    let err =
        Scene::from_json("{\n  \"format\": \"pickmilp-scene/1\",\n  oops\n}").expect_err("refused");
    assert_eq!(err.kind, K::Syntax);
    assert!(err.message.contains("line 3"), "{err}");
    let err = Scene::from_json(&format!("{} trailing", base())).expect_err("refused");
    assert_eq!(err.kind, K::Syntax);
    assert_eq!(Scene::from_json("").expect_err("refused").kind, K::Syntax);
}

#[test]
fn unknown_missing_and_mistyped_fields() {
    let mut v = base();
    v["deliveries"][0]["colour"] = json!("red");
    expect(v, K::UnknownField, "deliveries[0]");
    let mut v = base();
    v["planning"].as_object_mut().map(|o| o.remove("dt"));
    expect(v, K::MissingField, "planning");
    expect(
        with(base(), "/deliveries/0/size", json!("big")),
        K::WrongType,
        "deliveries[0].size",
    );
    expect(
        with(base(), "/deliveries/0/size", json!([0.05, 0.05])),
        K::WrongType,
        "deliveries[0].size",
    );
    expect(
        with(base(), "/planning/steps", json!(-3)),
        K::WrongType,
        "planning.steps",
    );
    expect(
        with(base(), "/planning/steps", json!(1e30)),
        K::WrongType,
        "planning.steps",
    );
}

#[test]
fn format_tag_is_checked() {
    expect(
        with(base(), "/format", json!("pickmilp-scene/2")),
        K::Format,
        "format",
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    // JSON cannot spell NaN; an overflowing literal is refused by the parser itself.
    assert!(Scene::from_json(&base().to_string().replace("0.65", "1e999")).is_err());
    let mut scene = Scene::from_json(&base().to_string()).expect("valid");
    scene.deliveries[0].size.x = f64::NAN;
    assert_eq!(scene.validate().expect_err("refused").kind, K::NonFinite);
    let mut scene = Scene::from_json(&base().to_string()).expect("valid");
    scene.planning.dt = f64::INFINITY;
    let err = scene.validate().expect_err("refused");
    assert_eq!(
        (err.kind, err.field.as_str()),
        (K::NonFinite, "planning.dt")
    );
}

#[test]
fn non_positive_sizes_speeds_and_dt() {
    expect(
        with(base(), "/deliveries/1/size", json!([0.0, 0.05, 0.05])),
        K::NonPositive,
        "deliveries[1].size",
    );
    expect(
        with(base(), "/obstacles/0/size", json!([0.05, -0.5, 0.15])),
        K::NonPositive,
        "obstacles[0].size",
    );
    expect(
        with(base(), "/end_effectors/0/max_speed", json!([0.4, 0.0, 0.2])),
        K::NonPositive,
        "end_effectors[0].max_speed",
    );
    expect(
        with(base(), "/planning/dt", json!(0.0)),
        K::NonPositive,
        "planning.dt",
    );
}

#[test]
fn negative_margins_and_alpha() {
    expect(
        with(base(), "/deliveries/0/margin", json!([0.0, 0.0, -0.01])),
        K::Negative,
        "deliveries[0].margin",
    );
    expect(
        with(base(), "/planning/alpha", json!(-1.0)),
        K::Negative,
        "planning.alpha",
    );
}

#[test]
fn step_counts_are_capped_before_anything_is_built() {
    expect(
        with(base(), "/planning/steps", json!(0)),
        K::Steps,
        "planning.steps",
    );
    expect(
        with(base(), "/planning/steps", json!(MAX_STEPS + 1)),
        K::Steps,
        "planning.steps",
    );
    expect(
        with(base(), "/planning/steps", json!(3_000_000_000_u64)),
        K::Steps,
        "planning.steps",
    );
}

#[test]
fn oversized_models_are_refused_with_their_size() {
    let mut v = with(base(), "/planning/steps", json!(MAX_STEPS));
    let deliveries: Vec<Value> = (0..12)
        .map(|j| {
            let x = 0.03 + 0.06 * (j % 6) as f64;
            let y = if j < 6 { -0.2 } else { 0.2 };
            json!({"name": format!("d{j}"), "size": [0.05, 0.05, 0.05], "start": [x, y, 0.025], "target": [x + 0.42, y, 0.025]})
        })
        .collect();
    v["deliveries"] = Value::Array(deliveries);
    v["obstacles"] = json!([]);
    let scene = Scene::from_json(&v.to_string()).expect("valid scene");
    let err = pickmilp::formulation::build(&scene, Default::default()).expect_err("too large");
    assert_eq!(err.kind, K::TooLarge);
    assert!(err.message.contains("columns"), "{err}");
}

#[test]
fn counts_and_names() {
    expect(
        with(base(), "/end_effectors", json!([])),
        K::Count,
        "end_effectors",
    );
    expect(
        with(base(), "/deliveries", json!([])),
        K::Count,
        "deliveries",
    );
    expect(
        with(base(), "/deliveries/1/name", json!("A")),
        K::Name,
        "deliveries[1].name",
    );
    expect(
        with(base(), "/obstacles/0/name", json!("g")),
        K::Name,
        "obstacles[0].name",
    );
    expect(
        with(base(), "/deliveries/0/name", json!("  ")),
        K::Name,
        "deliveries[0].name",
    );
}

#[test]
fn workspace_and_boxes_outside_it() {
    expect(
        with(base(), "/workspace/max", json!([0.8, -0.3, 0.4])),
        K::Workspace,
        "workspace",
    );
    expect(
        with(base(), "/deliveries/0/start", json!([0.9, 0.1, 0.025])),
        K::OutsideWorkspace,
        "deliveries[0].start",
    );
    expect(
        with(base(), "/deliveries/0/target", json!([0.65, -0.1, 0.01])),
        K::OutsideWorkspace,
        "deliveries[0].target",
    );
    expect(
        with(base(), "/end_effectors/0/start", json!([0.4, 0.0, 0.39])),
        K::OutsideWorkspace,
        "end_effectors[0].start",
    );
    expect(
        with(base(), "/obstacles/0/center", json!([0.4, 0.1, 0.075])),
        K::OutsideWorkspace,
        "obstacles[0]",
    );
}

#[test]
fn overlaps_at_the_start() {
    expect(
        with(base(), "/deliveries/1/start", json!([0.17, 0.1, 0.025])),
        K::Overlap,
        "deliveries[1].start",
    );
    expect(
        with(base(), "/deliveries/0/start", json!([0.41, 0.1, 0.025])),
        K::Overlap,
        "obstacles[0]",
    );
    expect(
        with(base(), "/end_effectors/0/start", json!([0.4, 0.0, 0.16])),
        K::Overlap,
        "obstacles[0]",
    );
    // Touching is not overlapping.
    let touching = with(base(), "/deliveries/1/start", json!([0.2, 0.15, 0.025]));
    assert!(Scene::from_json(&touching.to_string()).is_ok());
}

#[test]
fn targets_inside_obstacles_or_each_other() {
    expect(
        with(base(), "/deliveries/0/target", json!([0.42, 0.0, 0.1])),
        K::TargetOverlap,
        "deliveries[0].target",
    );
    expect(
        with(base(), "/deliveries/1/target", json!([0.63, -0.1, 0.025])),
        K::TargetOverlap,
        "deliveries[1].target",
    );
}

#[test]
fn every_bundled_preset_is_valid() {
    for (name, json) in pickmilp::scene::presets::PRESETS {
        Scene::from_json(json).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn a_gripper_too_slow_to_count_its_steps_is_refused_by_name() {
    // A positive, finite speed so small that a step count of the bounds would be usize::MAX
    // (on wasm32, 1e-12 m/s was enough), and the sums over subsets would wrap in release.
    for speed in [1e-300, 1e-12, 1e-7] {
        expect(
            with(
                base(),
                "/end_effectors/0/max_speed",
                json!([0.4, speed, 0.2]),
            ),
            K::TooSlow,
            "end_effectors[0].max_speed",
        );
    }
    // A time step that short does the same, at any speed; named at the gripper.
    expect(
        with(base(), "/planning/dt", json!(1e-300)),
        K::TooSlow,
        "end_effectors[0].max_speed",
    );
    // Slow, but within the supported count (0.6 m in 1e6 steps of 0.5 s): accepted.
    let slow = with(
        base(),
        "/end_effectors/0/max_speed",
        json!([0.4, 2e-6, 0.2]),
    );
    Scene::from_json(&slow.to_string()).expect("slow but countable");
}
