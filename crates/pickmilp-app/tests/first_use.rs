//! What a newcomer meets first, driven as a user drives it: the keys (Space, F1, Ctrl+S),
//! Scene → New, a plan file opened where a scene was expected, and the whole table in view
//! in a laptop's window.

use eframe::egui;
use egui_kittest::kittest::Queryable as _;
use egui_kittest::Harness;
use pickmilp::SolverKind;
use pickmilp_app::solve::job::SolveSettings;
use pickmilp_app::PickApp;

const SIZE: egui::Vec2 = egui::vec2(1400.0, 900.0);

/// The app on the preset one-delivery, paused, after two frames.
fn on_one_delivery() -> Harness<'static, PickApp> {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .build_eframe(|cc| PickApp::new(cc));
    let json = pickmilp::scene::presets::PRESETS
        .iter()
        .find(|(n, _)| *n == "one-delivery")
        .expect("bundled")
        .1;
    h.state_mut()
        .import(json, "one-delivery")
        .expect("valid preset");
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    h
}

/// The verified plan HiGHS makes of the scene on screen.
fn plan_of(app: &PickApp) -> pickmilp::Plan {
    let settings = SolveSettings {
        solver: SolverKind::Highs,
        ..SolveSettings::default()
    };
    let plan = pickmilp::solve(&app.scene, &settings.request(), &mut |_| {}).expect("solves");
    assert!(plan.verified && !plan.steps.is_empty());
    plan
}

/// Opens the plan HiGHS makes of the scene on screen as a plan file, as a user would; returns
/// it.
fn open_its_plan(h: &mut Harness<'static, PickApp>) -> pickmilp::Plan {
    let plan = plan_of(h.state());
    h.state_mut()
        .import(&plan.to_json(), "plan.json")
        .expect("the plan fits the scene on screen");
    plan
}

/// The 3D view's rectangle and projection as the app last drew it.
fn view_projection(app: &PickApp) -> (egui::Rect, pickmilp_app::view3d::camera::Projection) {
    let rect = app.rt.view_rect.expect("the view was drawn");
    let projection = pickmilp_app::view3d::camera::Projection::new(
        &app.view.camera,
        glam::Vec2::new(rect.min.x, rect.min.y),
        glam::Vec2::new(rect.width(), rect.height()),
    );
    (rect, projection)
}

#[test]
fn a_plan_file_of_the_scene_on_screen_opens_as_its_plan_and_plays_with_space() {
    let mut h = on_one_delivery();
    let plan = plan_of(h.state());
    // The file claims nothing the app trusts: its flag says unverified, the app verifies.
    let mut file = plan.clone();
    file.verified = false;
    h.state_mut()
        .import(&file.to_json(), "plan.json")
        .expect("the plan fits the scene on screen");
    h.run_steps(2);
    let shown = h.state().current_plan().expect("shown as the scene's plan");
    assert!(shown.verified);
    assert_eq!(shown.steps, plan.steps);
    assert!(h
        .query_by_label_contains("opened the plan plan.json")
        .is_some());

    h.state_mut().playback.playing = false;
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().playback.playing, "Space plays");
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(!h.state().playback.playing, "Space again pauses");
}

#[test]
fn a_plan_file_of_another_scene_is_named_a_plan_and_changes_nothing() {
    let mut h = on_one_delivery();
    let plan = plan_of(h.state());
    h.state_mut().new_scene();
    h.run_steps(2);
    let before = h.state().scene.clone();
    let refused = h
        .state_mut()
        .import(&plan.to_json(), "plan.json")
        .expect_err("another scene's plan");
    assert!(
        refused.contains("is a plan (pickmilp-plan/1), not a scene"),
        "{refused}"
    );
    assert!(refused.contains("the verifier refuses it"), "{refused}");
    h.run_steps(2);
    assert_eq!(h.state().scene, before);
    assert!(h.state().shown.is_none());
    assert!(h.query_by_label_contains("is a plan").is_some());
}

#[test]
fn scene_new_gives_a_table_with_one_box_and_nothing_of_the_last_scene() {
    let mut h = on_one_delivery();
    open_its_plan(&mut h);
    h.run_steps(1);
    h.get_by_label("Scene").click();
    h.run_steps(2);
    h.get_by_label("New").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.scene.name, "new scene");
    assert_eq!(app.scene.deliveries.len(), 1);
    assert_eq!(app.scene.end_effectors.len(), 1);
    assert!(app.scene.obstacles.is_empty() && app.scene.buffers.is_empty());
    assert!(app.scene.validate().is_ok(), "a new scene is valid at once");
    assert!(app.shown.is_none(), "no plan of the scene before");
    // One undo step back to the scene before.
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(h.state().scene.name, "one box");
}

#[test]
fn f1_lists_every_key_and_ctrl_s_asks_where_to_save() {
    let mut h = on_one_delivery();
    let keys = pickmilp_app::app::KEYS;
    let shown = |h: &Harness<'_, PickApp>, label: &str| h.query_all_by_label(label).count();
    let before: Vec<usize> = keys.iter().map(|(key, _)| shown(&h, key)).collect();
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    for ((key, what), before) in keys.iter().zip(before) {
        assert_eq!(shown(&h, key), before + 1, "{key} listed");
        assert_eq!(shown(&h, what), 1, "{what} listed");
    }
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(h.query_by_label("play or pause the plan").is_none());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(h.query_by_label("Save scene").is_some(), "the save dialog");
}

#[test]
fn the_whole_workspace_is_in_view_in_a_laptops_window() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|cc| PickApp::new(cc));
    h.run_steps(3);
    let app = h.state();
    let (rect, projection) = view_projection(app);
    assert!(
        rect.width() < rect.height() * 1.2,
        "a narrow view: {rect:?}"
    );
    let (min, max) = (
        app.scene.workspace.min.as_vec3(),
        app.scene.workspace.max.as_vec3(),
    );
    for k in 0..8 {
        let corner = glam::Vec3::new(
            if k & 1 == 0 { min.x } else { max.x },
            if k & 2 == 0 { min.y } else { max.y },
            if k & 4 == 0 { min.z } else { max.z },
        );
        let (s, _) = projection.to_screen(corner).expect("in front");
        assert!(
            rect.expand(1.0).contains(egui::pos2(s.x, s.y)),
            "corner {corner} at {s} outside the view {rect:?}"
        );
    }
}

#[test]
fn every_timeline_segment_says_what_it_is_under_the_pointer() {
    use pickmilp_app::ui::timeline;
    let mut h = on_one_delivery();
    let plan = open_its_plan(&mut h);
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    let lanes = h.get_by_label(timeline::TIMELINE_LANES_LABEL).rect();
    let pick = timeline::lane(&plan, 0)
        .into_iter()
        .find(|s| s.action == pickmilp::Action::Pick)
        .expect("the plan picks A");
    let left = lanes.min.x + timeline::LABEL_WIDTH;
    let width = lanes.max.x - timeline::LANES_RIGHT_MARGIN - left;
    let t_secs = (pick.first as f64 + 0.5) * plan.dt;
    let x = left + (t_secs / timeline::duration_secs(&plan)) as f32 * width;
    let pos = egui::pos2(x, lanes.min.y + timeline::LANE_HEIGHT * 0.5);
    h.input_mut().events.push(egui::Event::PointerMoved(pos));
    // egui shows a tooltip once the pointer has rested a moment.
    h.run_steps(60);
    let expected = format!("gripper: pick A, step {}", pick.first);
    assert!(
        h.query_by_label_contains(&expected).is_some(),
        "a tooltip {expected:?} at {pos:?}"
    );
}

#[test]
fn a_click_on_a_box_the_playhead_moved_selects_that_box() {
    use pickmilp_app::document::Item;
    use pickmilp_app::ui::timeline;
    let mut h = on_one_delivery();
    let plan = open_its_plan(&mut h);
    // Halfway through the carry: the box is drawn far from where the scene starts it.
    let carry = timeline::lane(&plan, 0)
        .into_iter()
        .find(|s| s.action == pickmilp::Action::Carry)
        .expect("the plan carries A");
    let t_secs = (carry.first + carry.last) as f64 * 0.5 * plan.dt;
    h.state_mut().playback.playing = false;
    h.state_mut().playback.t_secs = t_secs;
    h.run_steps(2);
    let drawn = timeline::frame_at(&plan, t_secs)
        .expect("a frame")
        .deliveries[0];
    let start = h.state().scene.deliveries[0].start;
    assert!(
        (drawn - start).length() > 0.1,
        "the box has moved: {drawn} {start}"
    );
    let app = h.state();
    let (_, projection) = view_projection(app);
    // Below its centre, clear of the gripper on top of it.
    let aim = drawn - glam::DVec3::new(0.0, 0.0, 0.015);
    let (s, _) = projection.to_screen(aim.as_vec3()).expect("in front");
    let at = egui::pos2(s.x, s.y);
    for event in [
        egui::Event::PointerMoved(at),
        egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers: egui::Modifiers::NONE,
        },
        egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers: egui::Modifiers::NONE,
        },
    ] {
        h.input_mut().events.push(event);
        h.step();
    }
    h.run_steps(1);
    assert_eq!(h.state().selection, Some(Item::Delivery(0)));
}

#[test]
fn export_saves_the_plan_as_an_animation_for_slides() {
    let mut h = on_one_delivery();
    let plan = open_its_plan(&mut h);
    h.run_steps(2);
    let path = std::env::temp_dir().join(format!("pickmilp-animation-{}.svg", std::process::id()));
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label("Save animation (SVG)…").click();
    h.run_steps(4);
    h.get_by_label("File name")
        .set_text_value_accesskit(&path.to_string_lossy());
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let svg = std::fs::read_to_string(&path).expect("the animation was written");
    let _ = std::fs::remove_file(&path);
    let frames = pickmilp_app::view3d::animation::frame_times(
        pickmilp_app::ui::timeline::duration_secs(&plan),
    )
    .len();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<animate ").count(), frames, "one per frame");
    assert!(svg.contains("delivery A"), "with a legend");
}

#[test]
fn natively_uncollected_results_are_bounded_and_the_newest_kept() {
    let mut h = on_one_delivery();
    for k in 0..40 {
        h.state_mut().rt.finished.push(Err(format!("end {k}")));
    }
    h.step();
    let finished = &h.state().rt.finished;
    assert!(finished.len() < 40, "bounded: {}", finished.len());
    assert_eq!(
        finished.last(),
        Some(&Err("end 39".to_owned())),
        "the newest kept"
    );
}
