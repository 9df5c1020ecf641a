//! The verifier accepts good plans and rejects hand-made bad ones, one test per property it
//! checks: the start, the workspace, speeds, grasp geometry and action sequences, rest (a
//! delivery that moves while nobody holds it), pair separation (a corner cut through an
//! obstacle, a delivery set down onto another), the targets, and the claimed completion and
//! J_time.

use glam::DVec3;
use pickmilp::plan::{Action, EndEffectorState, Plan, PlanStep, PLAN_FORMAT};
use pickmilp::scene::{grasp_offset_off, grasp_offset_on};
use pickmilp::solver::{SolveStats, SolveStatus, SolverKind};
use pickmilp::{verify, Model, Scene};
use serde_json::json;

fn scene(
    deliveries: serde_json::Value,
    obstacles: serde_json::Value,
    gripper_start: [f64; 3],
    steps: usize,
) -> Scene {
    let v = json!({
        "format": "pickmilp-scene/1",
        "name": "verifier test",
        "workspace": {"min": [0.0, -0.3, 0.0], "max": [0.8, 0.3, 0.4]},
        "end_effectors": [{"name": "g", "size": [0.04, 0.04, 0.04], "start": gripper_start, "max_speed": [0.4, 0.2, 0.2]}],
        "deliveries": deliveries,
        "obstacles": obstacles,
        "planning": {"dt": 0.5, "steps": steps, "alpha": 1.0}
    });
    Scene::from_json(&v.to_string()).expect("valid test scene")
}

/// Builds a one-gripper plan from gripper positions and actions; deliveries follow the
/// gripper exactly as the model says (b^off at pick and place, b^on while carried).
fn plan_from(scene: &Scene, waypoints: &[([f64; 3], Action, Option<usize>)]) -> Plan {
    let ee = &scene.end_effectors[0];
    let mut deliveries: Vec<DVec3> = scene.deliveries.iter().map(|d| d.start).collect();
    let mut steps = Vec::new();
    for (t, (p, action, j)) in waypoints.iter().enumerate() {
        let p = DVec3::from_array(*p);
        if let Some(j) = *j {
            let d = &scene.deliveries[j];
            match action {
                Action::Carry => deliveries[j] = p - grasp_offset_on(ee, d),
                Action::Place | Action::SetDown => deliveries[j] = p - grasp_offset_off(ee, d),
                Action::Pick | Action::Move => {}
            }
        }
        steps.push(PlanStep {
            t,
            end_effectors: vec![EndEffectorState {
                position: p,
                action: *action,
                delivery: j.map(|j| scene.deliveries[j].name.clone()),
            }],
            deliveries: deliveries.clone(),
        });
    }
    let n = scene.steps();
    let done = |s: &PlanStep| {
        scene.deliveries.iter().enumerate().all(|(j, d)| {
            (s.deliveries[j] - d.target).length() < 1e-9 && !s.end_effectors[0].action.is_grasping()
        })
    };
    let completion = (0..=n).rev().take_while(|&t| done(&steps[t])).last();
    Plan {
        format: PLAN_FORMAT.into(),
        status: SolveStatus::Optimal,
        model: Model::Hard,
        printed_hard: false,
        solver: SolverKind::Microlp,
        dt: scene.planning.dt,
        objective: None,
        j_time: completion.map(|c| c as f64 / (n + 1) as f64),
        j_dist: None,
        j_route: None,
        completion_step: completion,
        stats: SolveStats::default(),
        verified: false,
        violations: Vec::new(),
        reasons: Vec::new(),
        message: None,
        steps,
    }
}

fn messages(scene: &Scene, plan: &Plan) -> Vec<String> {
    verify(scene, plan)
        .violations
        .iter()
        .map(ToString::to_string)
        .collect()
}

/// One box moved 0.3 m in x with a lift, no obstacles: a valid plan, step by step.
fn simple() -> (Scene, Plan) {
    let s = scene(
        json!([{"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.2, 0.0, 0.025], "target": [0.4, 0.0, 0.025], "margin": [0.0, 0.0, 0.02]}]),
        json!([]),
        [0.2, 0.0, 0.09],
        5,
    );
    use Action::*;
    let p = plan_from(
        &s,
        &[
            ([0.2, 0.0, 0.09], Pick, Some(0)),
            ([0.2, 0.0, 0.1], Carry, Some(0)),
            ([0.3, 0.0, 0.1], Carry, Some(0)),
            ([0.4, 0.0, 0.07], Carry, Some(0)),
            ([0.4, 0.0, 0.09], Place, Some(0)),
            ([0.4, 0.0, 0.15], Move, None),
        ],
    );
    (s, p)
}

#[test]
fn accepts_a_valid_hand_made_plan() {
    let (s, p) = simple();
    assert_eq!(messages(&s, &p), Vec::<String>::new());
}

#[test]
fn rejects_a_speed_violation() {
    let (s, mut p) = simple();
    p.steps[5].end_effectors[0].position.z = 0.25; // 0.16 m up in one step; the limit is 0.1 m
    let m = messages(&s, &p);
    assert!(m.iter().any(|m| m.contains("above its limit")), "{m:?}");
}

#[test]
fn rejects_a_teleporting_delivery() {
    let (s, mut p) = simple();
    p.steps[5].deliveries[0].y = 0.1; // moves after the place step, with nobody holding it
    let m = messages(&s, &p);
    assert!(
        m.iter()
            .any(|m| m.contains("moves while no gripper holds it")),
        "{m:?}"
    );
}

#[test]
fn rejects_wrong_grasp_geometry_and_bad_action_sequences() {
    let (s, mut p) = simple();
    p.steps[2].end_effectors[0].position.z += 0.01; // no longer right above the carried box
    p.steps[2].end_effectors[0].action = Action::Move; // and lets go without placing
    p.steps[2].end_effectors[0].delivery = None;
    let m = messages(&s, &p);
    assert!(
        m.iter().any(|m| m.contains("lets go without a place step")),
        "{m:?}"
    );
    assert!(
        m.iter()
            .any(|m| m.contains("carries A without having picked it")),
        "{m:?}"
    );
}

#[test]
fn rejects_a_corner_cut_through_an_obstacle() {
    // The box already rests on its target; the gripper moves diagonally past a post. Both
    // ends of the segment are clear of the post, the segment is not.
    let s = scene(
        json!([{"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.7, 0.2, 0.025], "target": [0.7, 0.2, 0.025]}]),
        json!([{"name": "post", "center": [0.4, 0.0, 0.1], "size": [0.1, 0.1, 0.2]}]),
        [0.32, 0.02, 0.1],
        1,
    );
    let p = plan_from(
        &s,
        &[
            ([0.32, 0.02, 0.1], Action::Move, None),
            ([0.42, -0.08, 0.1], Action::Move, None),
        ],
    );
    let m = messages(&s, &p);
    assert_eq!(m.len(), 1, "{m:?}");
    assert!(m[0].contains("g and post collide"), "{m:?}");
    // It names the two boxes, for a viewer to draw them in red at that step.
    let v = &verify(&s, &p).violations[0];
    assert_eq!(v.t, Some(0));
    assert_eq!(
        v.objects,
        vec![
            pickmilp::plan::ObjectRef::EndEffector(0),
            pickmilp::plan::ObjectRef::Obstacle(0)
        ]
    );
    // A parallel move beside the post is clear.
    let s2 = scene(
        json!([{"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.7, 0.2, 0.025], "target": [0.7, 0.2, 0.025]}]),
        json!([{"name": "post", "center": [0.4, 0.0, 0.1], "size": [0.1, 0.1, 0.2]}]),
        [0.32, 0.08, 0.1],
        1,
    );
    let clear = plan_from(
        &s2,
        &[
            ([0.32, 0.08, 0.1], Action::Move, None),
            ([0.48, 0.08, 0.1], Action::Move, None),
        ],
    );
    assert_eq!(messages(&s2, &clear), Vec::<String>::new());
}

#[test]
fn rejects_a_delivery_set_down_onto_another() {
    // B still stands on A's target when A is placed there.
    let s = scene(
        json!([
            {"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.2, 0.0, 0.025], "target": [0.4, 0.0, 0.025], "margin": [0.0, 0.0, 0.02]},
            {"name": "B", "size": [0.05, 0.05, 0.05], "start": [0.41, 0.0, 0.025], "target": [0.41, 0.2, 0.025], "margin": [0.0, 0.0, 0.02]}
        ]),
        json!([]),
        [0.2, 0.0, 0.09],
        5,
    );
    use Action::*;
    let p = plan_from(
        &s,
        &[
            ([0.2, 0.0, 0.09], Pick, Some(0)),
            ([0.2, 0.0, 0.17], Carry, Some(0)),
            ([0.3, 0.0, 0.17], Carry, Some(0)),
            ([0.4, 0.0, 0.17], Carry, Some(0)),
            ([0.4, 0.0, 0.09], Place, Some(0)),
            ([0.4, 0.0, 0.15], Move, None),
        ],
    );
    let m = messages(&s, &p);
    assert!(
        m.iter().any(|m| m.starts_with("t=3: A and B collide")),
        "{m:?}"
    );
}

#[test]
fn rejects_plans_of_the_wrong_shape() {
    let (s, mut p) = simple();
    p.steps.pop();
    assert!(!verify(&s, &p).is_valid());
    let (s, mut p) = simple();
    p.format = "something else".into();
    assert!(!verify(&s, &p).is_valid());
    let (s, mut p) = simple();
    p.j_time = Some(0.0);
    let m = messages(&s, &p);
    assert!(m.iter().any(|m| m.contains("J_time")), "{m:?}");
}

#[test]
fn rejects_a_plan_that_does_not_start_where_the_scene_does() {
    let (s, mut p) = simple();
    p.steps[0].end_effectors[0].position.x += 0.01;
    p.steps[0].deliveries[0].y += 0.01;
    let m = messages(&s, &p);
    assert!(
        m.iter()
            .any(|m| m.contains("g does not start at its start position")),
        "{m:?}"
    );
    assert!(
        m.iter()
            .any(|m| m.contains("A does not start at its start position")),
        "{m:?}"
    );
}

#[test]
fn rejects_a_gripper_outside_the_workspace() {
    let (s, mut p) = simple();
    // Up to the ceiling and through it, within the speed limit (0.1 m per step in z).
    p.steps[5].end_effectors[0].position.z = 0.39;
    let m = messages(&s, &p);
    assert!(
        m.iter().any(|m| m.contains("g leaves the workspace")),
        "{m:?}"
    );
}

#[test]
fn rejects_a_delivery_left_off_its_target() {
    let (s, mut p) = simple();
    // Placed 1 cm short of the target, the gripper above it as for a true place.
    for t in 3..=5 {
        p.steps[t].end_effectors[0].position.x -= 0.01;
        p.steps[t].deliveries[0].x -= 0.01;
    }
    let m = messages(&s, &p);
    assert!(
        m.iter().any(|m| m.contains("A does not end on its target")),
        "{m:?}"
    );
}

#[test]
fn rejects_a_claimed_completion_or_j_time_that_is_not_the_plans() {
    let (s, mut p) = simple();
    assert_eq!(p.completion_step, Some(4));
    p.completion_step = Some(3);
    p.j_time = Some(3.0 / 6.0);
    let m = messages(&s, &p);
    assert!(
        m.iter()
            .any(|m| m.contains("completion step is 4, the plan says Some(3)")),
        "{m:?}"
    );
    assert!(
        m.iter()
            .any(|m| m.contains("J_time is 0.666667, the plan says Some(0.5)")),
        "{m:?}"
    );
}

/// One box set down in a buffer zone on its way, picked again, and placed on its target:
/// `zone` is the buffer's centre (its floor on the table), or no buffer at all.
fn set_down_on_the_way(zone: Option<[f64; 3]>) -> (Scene, Plan) {
    let mut v = json!({
        "format": "pickmilp-scene/1",
        "name": "buffer test",
        "workspace": {"min": [0.0, -0.3, 0.0], "max": [0.8, 0.3, 0.4]},
        "end_effectors": [{"name": "g", "size": [0.04, 0.04, 0.04], "start": [0.2, 0.0, 0.09], "max_speed": [0.4, 0.2, 0.2]}],
        "deliveries": [{"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.2, 0.0, 0.025], "target": [0.4, 0.0, 0.025], "margin": [0.0, 0.0, 0.02]}],
        "planning": {"dt": 0.5, "steps": 10, "alpha": 1.0}
    });
    if let Some(center) = zone {
        v["buffers"] = json!([{"name": "shelf spot", "center": center, "size": [0.1, 0.1, 0.01]}]);
    }
    let s = Scene::from_json(&v.to_string()).expect("valid test scene");
    use Action::*;
    let p = plan_from(
        &s,
        &[
            ([0.2, 0.0, 0.09], Pick, Some(0)),
            ([0.2, 0.0, 0.1], Carry, Some(0)),
            ([0.3, 0.1, 0.1], Carry, Some(0)),
            ([0.3, 0.15, 0.07], Carry, Some(0)),
            ([0.3, 0.15, 0.09], SetDown, Some(0)),
            ([0.3, 0.15, 0.09], Pick, Some(0)),
            ([0.3, 0.15, 0.1], Carry, Some(0)),
            ([0.4, 0.05, 0.1], Carry, Some(0)),
            ([0.4, 0.0, 0.07], Carry, Some(0)),
            ([0.4, 0.0, 0.09], Place, Some(0)),
            ([0.4, 0.0, 0.15], Move, None),
        ],
    );
    (s, p)
}

#[test]
fn accepts_a_set_down_in_a_buffer_zone_and_a_second_pick() {
    let (s, p) = set_down_on_the_way(Some([0.3, 0.15, 0.005]));
    assert_eq!(messages(&s, &p), Vec::<String>::new());
    assert_eq!(p.completion_step, Some(9));
}

#[test]
fn rejects_a_set_down_outside_every_buffer_zone() {
    for zone in [None, Some([0.6, -0.15, 0.005])] {
        let (s, p) = set_down_on_the_way(zone);
        let m = messages(&s, &p);
        assert!(
            m.iter()
                .any(|m| m.contains("t=4: g sets A down outside every buffer zone")),
            "{zone:?}: {m:?}"
        );
    }
}

#[test]
fn rejects_a_set_down_above_the_zones_floor() {
    let (s, mut p) = set_down_on_the_way(Some([0.3, 0.15, 0.005]));
    // The same moves 1 cm higher from the set-down to the second pick: the box hangs in the air.
    for t in 3..=6 {
        p.steps[t].end_effectors[0].position.z += 0.01;
        p.steps[t].deliveries[0].z += 0.01;
    }
    let m = messages(&s, &p);
    assert!(
        m.iter()
            .any(|m| m.contains("g sets A down outside every buffer zone")),
        "{m:?}"
    );
}

#[test]
fn rejects_a_place_off_the_target() {
    let (s, mut p) = set_down_on_the_way(Some([0.3, 0.15, 0.005]));
    p.steps[4].end_effectors[0].action = Action::Place;
    let m = messages(&s, &p);
    assert!(
        m.iter()
            .any(|m| m.contains("t=4: g places A off its target")),
        "{m:?}"
    );
}
