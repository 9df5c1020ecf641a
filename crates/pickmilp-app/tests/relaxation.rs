//! The LP relaxation view, driven as a teacher drives it: solved from the Plan tab, drawn in
//! place of the plan under its banner, scrubbed by the playhead, never a plan, never shown for
//! another version of the scene.

use eframe::egui;
use egui_kittest::kittest::Queryable as _;
use egui_kittest::Harness;
use pickmilp::SolverKind;

/// The app on the default scene (the wall), solving with HiGHS.
fn harness() -> Harness<'static, pickmilp_app::PickApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .wgpu()
        .build_eframe(|cc| pickmilp_app::PickApp::new(cc));
    h.state_mut().settings.solver = SolverKind::Highs;
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    h
}

/// Steps the app until its relaxation has been solved, failing after `secs` seconds.
fn wait_for_relaxation(h: &mut Harness<'_, pickmilp_app::PickApp>, secs: u64) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while h.state().rt.relaxation.running.is_some() {
        assert!(std::time::Instant::now() < deadline, "the relaxation ends");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(2);
}

#[test]
fn the_relaxation_is_drawn_in_place_of_the_plan_and_only_for_its_scene() {
    let mut h = harness();
    h.get_by_label("Solve the LP relaxation").click();
    h.run_steps(1);
    wait_for_relaxation(&mut h, 120);
    let app = h.state();
    let r = app.drawn_relaxation().expect("drawn at once").clone();
    let scene = app.scene.clone();
    let backend = SolverKind::Highs.backend().expect("HiGHS");
    let bound =
        pickmilp::pipeline::root_lp_bound(&scene, app.settings.model_options(), backend.as_ref())
            .expect("builds")
            .expect("solves");
    assert!((r.objective - bound).abs() < 1e-9, "the core's root bound");
    assert!(h.query_by_label_contains("LP RELAXATION of hard").is_some());
    assert!(app.current_plan().is_none(), "it is not a plan");
    // The playhead scrubs it: the gripper is drawn where the relaxation has it.
    h.state_mut().playback.t_secs = 2.0;
    h.run_steps(2);
    let dt = scene.planning.dt;
    let frame = pickmilp_app::app::relaxation_frame(&r, dt, 2.0).expect("a frame");
    assert_eq!(
        frame.end_effectors[0],
        r.end_effectors[0][(2.0 / dt) as usize]
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/screenshots");
    std::fs::create_dir_all(&dir).expect("screenshot folder");
    h.state_mut().view.show_regions = true;
    h.state_mut().selection = Some(pickmilp_app::document::Item::Gripper(0));
    h.run_steps(3);
    h.render()
        .expect("renders")
        .save(dir.join("relaxation.png"))
        .expect("written");
    // Untick: the view is the scene again, the banner gone.
    h.get_by_label("Draw the relaxation instead of the plan")
        .click();
    h.run_steps(2);
    assert!(h.state().drawn_relaxation().is_none());
    assert!(h.query_by_label_contains("LP RELAXATION").is_none());
    h.get_by_label("Draw the relaxation instead of the plan")
        .click();
    h.run_steps(2);
    assert!(h.state().drawn_relaxation().is_some());
    // An edit: the relaxation belongs to the scene before, and is never drawn for this one.
    h.state_mut().scene.deliveries[0].start.y += 0.01;
    h.run_steps(2);
    assert!(h.state().drawn_relaxation().is_none());
    assert!(h.query_by_label_contains("LP RELAXATION").is_none());
    assert!(h
        .query_by_label("Draw the relaxation instead of the plan")
        .is_none());
}

#[test]
fn with_a_plan_on_screen_the_relaxation_names_the_root_gap() {
    let mut h = harness();
    h.state_mut().settings.model = pickmilp::Model::Baseline;
    h.get_by_label("Solve").click();
    h.run_steps(1);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    while h.state().rt.solve.is_some() {
        assert!(std::time::Instant::now() < deadline, "the solve ends");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(2);
    let optimum = h
        .state()
        .current_plan()
        .filter(|p| p.status == pickmilp::SolveStatus::Optimal)
        .and_then(|p| p.objective)
        .expect("an optimum");
    h.get_by_label("Solve the LP relaxation").click();
    h.run_steps(1);
    wait_for_relaxation(&mut h, 120);
    let r = h.state().current_relaxation().expect("solved").clone();
    assert_eq!(r.model, pickmilp::Model::Baseline);
    assert!(r.objective < optimum);
    let gap = 100.0 * (optimum - r.objective) / optimum;
    assert!(h
        .query_by_label_contains(&format!("a root gap of {gap:.0} %"))
        .is_some());
    // The plan is still the app's; a new solve's plan takes the view back.
    assert!(h.state().current_plan().is_some());
    assert!(h.state().drawn_relaxation().is_some());
    h.get_by_label("Solve").click();
    h.run_steps(1);
    while h.state().rt.solve.is_some() {
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    h.run_steps(2);
    assert!(h.state().current_plan().is_some());
    assert!(
        h.state().drawn_relaxation().is_none(),
        "the new plan is drawn"
    );
    assert!(
        h.state().current_relaxation().is_some(),
        "the relaxation is kept"
    );
}
