//! The app driven as a user drives it, through egui_kittest: by labels, clicks and drags.

use eframe::egui;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;
use glam::Vec2;
use pickmilp::{Action, SolveStatus, SolverKind};
use pickmilp_app::app::{RightTab, ShownPlan};
use pickmilp_app::document::Item;
use pickmilp_app::solve::job::SolveSettings;
use pickmilp_app::ui::timeline;
use pickmilp_app::view3d::camera::Projection;
use pickmilp_app::PickApp;

const SIZE: egui::Vec2 = egui::vec2(1400.0, 900.0);

fn harness() -> Harness<'static, PickApp> {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .build_eframe(|cc| PickApp::new(cc));
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    h
}

/// Screen position (points) of a world point in the app's 3D view.
fn on_screen(app: &PickApp, world: glam::DVec3) -> egui::Pos2 {
    let rect = app.rt.view_rect.expect("the view was drawn");
    let projection = Projection::new(
        &app.view.camera,
        Vec2::new(rect.min.x, rect.min.y),
        Vec2::new(rect.width(), rect.height()),
    );
    let (s, _) = projection
        .to_screen(world.as_vec3())
        .expect("in front of the camera");
    egui::pos2(s.x, s.y)
}

fn pointer(h: &mut Harness<'_, PickApp>, event: egui::Event) {
    h.input_mut().events.push(event);
    h.step();
}

fn press(pos: egui::Pos2, pressed: bool) -> egui::Event {
    egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    }
}

/// Drags from `from` to `to` in small moves, as a hand does.
fn drag(h: &mut Harness<'_, PickApp>, from: egui::Pos2, to: egui::Pos2) {
    pointer(h, egui::Event::PointerMoved(from));
    pointer(h, press(from, true));
    for k in 1..=10 {
        let p = from + (to - from) * (k as f32 / 10.0);
        pointer(h, egui::Event::PointerMoved(p));
    }
    pointer(h, press(to, false));
    h.run_steps(2);
}

/// The app on the bundled three-delivery scene, set to solve it with HiGHS as built (no fast
/// mode): a solve that runs for seconds, reporting as it goes.
fn three_deliveries_as_built() -> Harness<'static, PickApp> {
    let mut h = harness();
    let three = pickmilp::scene::presets::PRESETS
        .iter()
        .find(|(n, _)| *n == "three-deliveries")
        .expect("bundled")
        .1;
    h.state_mut()
        .import(three, "three-deliveries")
        .expect("valid preset");
    h.state_mut().settings.solver = SolverKind::Highs;
    h.state_mut().settings.fast = false;
    h
}

/// A bundled scene's JSON.
fn preset(name: &str) -> &'static str {
    pickmilp::scene::presets::PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("bundled")
        .1
}

/// The app `h` on the preset lift-through (the printed Hard model lifts A through B), set to
/// solve with HiGHS.
fn lift_through(mut h: Harness<'static, PickApp>) -> Harness<'static, PickApp> {
    h.state_mut()
        .import(preset("lift-through"), "lift-through")
        .expect("valid preset");
    h.state_mut().settings.solver = SolverKind::Highs;
    h.run_steps(2);
    h
}

/// Opens the Compare tab, ticks the printed Hard models and presses "Compare the models".
fn start_comparison_with_printed(h: &mut Harness<'_, PickApp>) {
    h.get_by_label("Compare").click();
    h.run_steps(2);
    h.get_by_label("also the Hard models as printed (Eqs. 31–33)")
        .click();
    h.run_steps(1);
    h.get_by_label("Compare the models").click();
    h.run_steps(1);
}

/// Steps the app until its comparison has ended (five solves of a small scene).
fn wait_for_comparison(h: &mut Harness<'_, PickApp>) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    while !h.state().comparison().is_some_and(|c| c.is_done()) {
        assert!(std::time::Instant::now() < deadline, "the comparison ends");
        std::thread::sleep(std::time::Duration::from_millis(50));
        h.step();
    }
}

/// Steps the app until its solve has ended, failing with `what` after `secs` seconds.
fn wait_for_solve(h: &mut Harness<'_, PickApp>, secs: u64, what: &str) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while h.state().rt.solve.is_some() {
        assert!(std::time::Instant::now() < deadline, "{what}");
        std::thread::sleep(std::time::Duration::from_millis(50));
        h.step();
    }
}

#[test]
fn clicking_selects_and_dragging_moves_a_delivery_on_the_table() {
    let mut h = harness();
    let before = h.state().scene.deliveries[0].start;
    let from = on_screen(h.state(), before);
    let to = on_screen(h.state(), before + glam::DVec3::new(0.0, -0.08, 0.0));
    drag(&mut h, from, to);
    let app = h.state();
    assert_eq!(app.selection, Some(Item::Delivery(0)));
    let after = app.scene.deliveries[0].start;
    assert!(
        (after.y - before.y) < -0.03,
        "moved along -y: {before} -> {after}"
    );
    assert_eq!(after.z, before.z, "a drag on the table keeps the height");
    // Snapped to the 1 cm grid.
    assert!(((after.y * 100.0).round() - after.y * 100.0).abs() < 1e-9);
}

#[test]
fn a_box_dragged_past_the_edge_stops_at_the_workspaces_edge() {
    let mut h = harness();
    let before = h.state().scene.deliveries[0].start;
    let from = on_screen(h.state(), before);
    // Far out along -y: the pointer leaves the workspace, the box does not.
    let to = on_screen(h.state(), before + glam::DVec3::new(0.0, -0.6, 0.0));
    drag(&mut h, from, to);
    let app = h.state();
    let d = &app.scene.deliveries[0];
    assert_eq!(app.scene.validate(), Ok(()), "still inside: {:?}", d.start);
    assert!(
        (d.start.y - 0.5 * d.size.y - app.scene.workspace.min.y).abs() < 1e-3,
        "against the edge: {:?}",
        d.start
    );
    // Whole tenths of a millimetre: printed as the decimals they are.
    for v in d.start.to_array() {
        let decimals = format!("{v}").split('.').nth(1).map_or(0, str::len);
        assert!(decimals <= 4, "{v}");
    }
}

#[test]
fn undo_restores_the_scene_before_a_drag_and_redo_replays_it() {
    let mut h = harness();
    let original = h.state().scene.clone();
    let start = original.deliveries[0].start;
    let from = on_screen(h.state(), start);
    let to = on_screen(h.state(), start + glam::DVec3::new(0.0, -0.06, 0.0));
    drag(&mut h, from, to);
    let moved = h.state().scene.clone();
    assert_ne!(moved, original);
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(h.state().scene, original);
    h.get_by_label("Redo").click();
    h.run_steps(2);
    assert_eq!(h.state().scene, moved);
}

#[test]
fn an_invalid_size_shows_the_error_and_keeps_the_last_valid_scene() {
    let mut h = harness();
    let valid = h.state().scene.clone();
    h.state_mut().selection = Some(Item::Delivery(0));
    h.state_mut().scene.deliveries[0].size.x = -0.05;
    h.run_steps(2);
    let app = h.state();
    let error = app.rt.error.as_ref().expect("the validator complains");
    assert_eq!(error.field, "deliveries[0].size");
    assert_eq!(
        app.rt.valid.as_ref(),
        Some(&valid),
        "the last valid scene is kept"
    );
    assert!(h.query_by_label_contains("the scene is invalid").is_some());
    assert!(
        !h.get_by_label("Solve").is_enabled_state(),
        "Solve waits for a valid scene"
    );
}

trait EnabledState {
    fn is_enabled_state(&self) -> bool;
}

impl EnabledState for egui_kittest::Node<'_> {
    fn is_enabled_state(&self) -> bool {
        !self.accesskit_node().is_disabled()
    }
}

#[test]
fn a_broken_import_keeps_the_scene_and_the_history() {
    let mut h = harness();
    let start = h.state().scene.deliveries[0].start;
    let from = on_screen(h.state(), start);
    let to = on_screen(h.state(), start + glam::DVec3::new(0.0, -0.06, 0.0));
    drag(&mut h, from, to);
    let edited = h.state().scene.clone();
    let result = h.state_mut().import(
        "{\"format\": \"pickmilp-scene/1\", \"workspace\": 3}",
        "broken.json",
    );
    assert!(result.is_err());
    h.run_steps(2);
    assert_eq!(h.state().scene, edited);
    assert!(h
        .query_by_label_contains("broken.json was not opened")
        .is_some());
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_ne!(
        h.state().scene,
        edited,
        "the undo history survived the failed import"
    );
}

#[test]
fn solve_on_the_default_scene_gives_a_verified_plan_and_its_timeline() {
    let mut h = harness();
    h.state_mut().settings.solver = SolverKind::Highs;
    h.get_by_label("Solve").click();
    h.run_steps(1);
    assert!(h.state().rt.solve.is_some(), "the solve runs on a thread");
    wait_for_solve(&mut h, 300, "the solve ends within its limit");
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    let app = h.state();
    let plan = app.current_plan().expect("a current, verified plan");
    assert!(plan.verified);
    assert_eq!(plan.status, SolveStatus::Optimal);
    for (i, _) in app.scene.end_effectors.iter().enumerate() {
        let actions: Vec<Action> = timeline::lane(plan, i).iter().map(|s| s.action).collect();
        assert!(actions.contains(&Action::Pick) && actions.contains(&Action::Place));
    }
    let picks = timeline::lane(plan, 0)
        .iter()
        .filter(|s| s.action == Action::Pick)
        .count();
    assert_eq!(picks, app.scene.deliveries.len(), "one pick per delivery");
    assert!(
        h.query_by_label("Play").is_some(),
        "the timeline's transport is shown"
    );
    assert!(h
        .query_all_by_label("optimal plan, verified")
        .next()
        .is_some());

    // Take the trajectory out as CSV, through the Plan menu and the save dialog.
    let path = std::env::temp_dir().join(format!(
        "pickmilp-app-{}-trajectory.csv",
        std::process::id()
    ));
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label("Save trajectory (CSV)…").click();
    // A new window is measured in its first frame and shown in the next.
    h.run_steps(4);
    assert!(
        h.query_by_label("File name").is_some(),
        "the save dialog is open"
    );
    // The proposed name replaced by an absolute path (the dialog joins it to its folder).
    h.get_by_label("File name")
        .set_text_value_accesskit(&path.to_string_lossy());
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let written = std::fs::read_to_string(&path).expect("the trajectory was written");
    let app = h.state();
    let plan = app.current_plan().expect("still the current plan");
    assert_eq!(written, plan.trajectory_csv(&app.scene));
    assert_eq!(written.lines().count(), 1 + plan.steps.len());
    let _ = std::fs::remove_file(&path);

    // And the view as a picture for slides: its boxes, and the plan's path of each gripper.
    let picture = path.with_extension("svg");
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label("Save picture of the view (SVG)…").click();
    h.run_steps(4);
    h.get_by_label("File name")
        .set_text_value_accesskit(&picture.to_string_lossy());
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let svg = std::fs::read_to_string(&picture).expect("the picture was written");
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(200)]);
    assert!(
        svg.matches("<polygon").count() > 6 * 4,
        "boxes drawn as faces"
    );
    assert_eq!(
        svg.matches("<polyline").count(),
        h.state().scene.end_effectors.len() + h.state().scene.deliveries.len(),
        "one path per gripper and one per delivery"
    );
    let _ = std::fs::remove_file(&picture);
}

/// The summary line the formulation panel must show for `scene`, from a build of the core's.
fn core_summary(app: &PickApp, scene: &pickmilp::Scene) -> String {
    let core = pickmilp::formulation::build(scene, app.settings.model_options()).expect("builds");
    format!(
        "{} rows, {} binaries, {} continuous",
        core.milp.rows.len(),
        core.milp.binaries(),
        core.milp.continuous()
    )
}

#[test]
fn the_formulation_panel_counts_are_the_cores_and_follow_an_edit() {
    let mut h = harness();
    h.get_by_label("Formulation").click();
    h.run_steps(3);
    let summary = core_summary(h.state(), &h.state().scene.clone());
    assert!(
        h.query_by_label_contains(&summary).is_some(),
        "panel shows {summary}"
    );
    // A shorter horizon is a smaller model: the panel's counts follow the edit.
    h.state_mut().scene.planning.steps -= 5;
    h.run_steps(3);
    let edited = core_summary(h.state(), &h.state().scene.clone());
    assert_ne!(edited, summary);
    assert!(
        h.query_by_label_contains(&edited).is_some(),
        "panel shows {edited} after the edit"
    );
    assert!(h.query_by_label_contains(&summary).is_none());
    // The big-M table: each group's M as the core reads it off the rows.
    assert!(h.query_by_label("Big-M constants").is_some());
    let core = pickmilp::formulation::build(&h.state().scene, h.state().settings.model_options())
        .expect("builds");
    let region = core
        .milp
        .big_m_groups()
        .into_iter()
        .find(|g| g.group == pickmilp::milp::Group::EeObsRegion18)
        .expect("region rows are big-M rows");
    assert!(h
        .query_all_by_label(&region.rows.to_string())
        .next()
        .is_some());
    assert!(h
        .query_all_by_label(&format!("{:.3}", region.needed_max))
        .next()
        .is_some());
    assert!(h
        .query_by_label_contains("we read the pick state as the first step of a grasp")
        .is_some());
    assert!(h
        .query_all_by_label_contains("in every model, not switchable")
        .next()
        .is_some());
}

#[test]
fn a_table_too_large_for_the_whole_model_says_so_in_the_formulation_tab() {
    // Not "the scene is not valid": it is, and Solve plans it window by window.
    let mut h = harness();
    h.state_mut().scene = pickmilp::scene::tables::generate(30, 1, 1).expect("a table");
    h.run_steps(3);
    // Said on the scene at once, before any Solve or tab.
    assert!(h
        .query_by_label_contains("Too large for one MILP: the whole model would have about")
        .is_some());
    assert!(h
        .query_by_label_contains("Solve plans it window by window.")
        .is_some());
    h.state_mut().settings.fast = false;
    h.run_steps(2);
    assert!(h
        .query_by_label_contains("Solve refuses it without the fast mode")
        .is_some());
    h.state_mut().settings.fast = true;
    h.run_steps(2);
    h.get_by_label("Formulation").click();
    h.run_steps(3);
    assert!(h
        .query_by_label_contains("whole model is not built")
        .is_some());
    assert!(h.query_by_label_contains("not valid").is_none());
}

#[test]
fn a_plan_made_window_by_window_shows_no_model_size_but_its_bound() {
    // No whole model was built: the panel says so instead of "0 binaries, 0 rows".
    let scene = pickmilp::scene::tables::generate(30, 1, 1).expect("a table");
    let mut plan =
        pickmilp::plan::plan_of_steps(&scene, vec![pickmilp::plan::PlanStep::start(&scene)]);
    plan.stats.objective_bound = Some(0.5);
    plan.stats.mip_gap = Some(0.04);
    let mut h = egui_kittest::Harness::new_ui(|ui| {
        pickmilp_app::ui::solve_ui::plan_summary_ui(ui, &plan, false, scene.steps());
    });
    h.run();
    assert_eq!(h.query_all_by_label("– (window by window)").count(), 3);
    assert!(h.query_by_label("0").is_none(), "no count of 0");
    assert!(h.query_by_label("0.500000").is_some(), "the lower bound");
}

#[test]
fn the_3d_view_draws_with_wgpu() {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .wgpu()
        .build_eframe(|cc| PickApp::new(cc));
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    assert!(h.state().rt.wgpu, "the app got a wgpu render state");
    let image = h.render().expect("renders");
    let rect = h.state().rt.view_rect.expect("view drawn");
    let delivery = on_screen(h.state(), h.state().scene.deliveries[0].start);
    // The delivery's orange is drawn where the delivery projects.
    let mut orange = 0;
    for dy in -4..=4 {
        for dx in -4..=4 {
            let p = image.get_pixel(
                (delivery.x as i32 + dx) as u32,
                (delivery.y as i32 + dy) as u32,
            );
            if p[0] > 180 && p[1] > 90 && p[1] < 190 && p[2] < 110 {
                orange += 1;
            }
        }
    }
    assert!(
        orange > 20,
        "delivery colour around {delivery:?}: {orange} pixels"
    );
    // The view is not a blank colour.
    let mut colours = std::collections::HashSet::new();
    for y in (rect.min.y as u32..rect.max.y as u32).step_by(7) {
        for x in (rect.min.x as u32..rect.max.x as u32).step_by(7) {
            colours.insert(image.get_pixel(x, y).0);
        }
    }
    assert!(colours.len() > 50, "{} distinct colours", colours.len());
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("app-native.png");
    image.save(&out).expect("screenshot written");
    eprintln!("screenshot: {}", out.display());
}

#[test]
fn cancel_stops_a_long_solve_and_the_ui_stays_live() {
    let mut h = three_deliveries_as_built();
    h.state_mut().settings.time_limit_secs = 600.0;
    h.run_steps(2);
    h.get_by_label("Solve").click();
    h.run_steps(2);
    assert!(h.state().rt.solve.is_some());
    // The UI answers while the solver works: a click on another tab takes effect, and the solve
    // (three deliveries as built, which no backend here proves in seconds) is still running.
    h.get_by_label("Formulation").click();
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("Where this project reads the paper differently")
            .is_some(),
        "the tab opened during the solve"
    );
    assert!(h.state().rt.solve.is_some(), "the solve is still running");
    h.get_by_label("Plan").click();
    h.run_steps(2);
    h.get_by_label("Cancel").click();
    wait_for_solve(&mut h, 30, "the solve stops soon after Cancel");
    let shown = h.state().shown.as_ref().expect("the outcome is shown");
    assert_eq!(shown.plan.status, SolveStatus::Cancelled);
    assert!(
        shown.plan.verified || shown.plan.steps.is_empty(),
        "a cancelled solve shows its best verified plan or none"
    );
}

#[test]
fn export_waits_for_a_verified_plan_of_the_scene_on_screen() {
    let mut h = harness();
    h.get_by_label("Export").click();
    h.run_steps(2);
    assert!(!h.get_by_label("Save trajectory (CSV)…").is_enabled_state());
    assert!(!h.get_by_label("Save plan (JSON)…").is_enabled_state());
}

#[test]
fn a_buffer_zone_added_by_its_button_turns_a_swap_into_a_plan_with_a_set_down() {
    let mut h = harness();
    let swap = include_str!("../../../tests/scenes/swap-without-buffer.json")
        .replace("\"steps\": 12", "\"steps\": 20");
    h.state_mut().import(&swap, "swap").expect("valid scene");
    h.state_mut().settings.solver = SolverKind::Highs;
    h.run_steps(2);
    h.get_by_label("+ Buffer").click();
    h.run_steps(2);
    assert_eq!(h.state().scene.buffers.len(), 1, "the button adds a zone");
    assert_eq!(h.state().selection, Some(Item::Buffer(0)));
    assert_eq!(
        h.state().scene.validate(),
        Ok(()),
        "placed where it is valid"
    );
    h.get_by_label("Solve").click();
    h.run_steps(1);
    wait_for_solve(&mut h, 300, "the swap solves within its limit");
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    let plan = h.state().current_plan().expect("a current, verified plan");
    assert!(plan.verified);
    let lane: Vec<Action> = timeline::lane(plan, 0).iter().map(|s| s.action).collect();
    assert!(lane.contains(&Action::SetDown), "{lane:?}");
    let picks = lane.iter().filter(|a| **a == Action::Pick).count();
    assert_eq!(picks, 3, "one delivery is picked again: {lane:?}");
}

#[test]
fn the_search_plot_shows_the_solvers_reports_and_stays_with_the_plan() {
    let mut h = three_deliveries_as_built();
    h.state_mut().settings.time_limit_secs = 3.0;
    h.run_steps(2);
    assert!(
        h.query_by_label("Search").is_none(),
        "no plot before a solve"
    );
    h.get_by_label("Solve").click();
    h.run_steps(1);
    wait_for_solve(&mut h, 120, "the solve ends at its limit");
    h.run_steps(3);
    let shown = h.state().shown.as_ref().expect("the outcome is shown");
    let reports = shown.search.len();
    assert!(
        reports >= 1,
        "the solve's reports are kept with its outcome"
    );
    // The last report outlives the solve, so that the JS API's listeners hear it even when it
    // came with the end.
    assert_eq!(
        h.state().rt.last_progress,
        shown.search.last().copied(),
        "the last report is kept past the solve's end"
    );
    assert!(
        shown
            .search
            .windows(2)
            .all(|w| w[0].seconds <= w[1].seconds),
        "in time order"
    );
    assert!(h.query_by_label("Search").is_some(), "the plot stays");
    assert!(
        h.query_by_label_contains(&format!(
            "{reports} report{} over",
            if reports == 1 { "" } else { "s" }
        ))
        .is_some(),
        "the plot says how many reports it draws"
    );
}

#[test]
fn the_printed_hard_models_rejected_plan_can_be_inspected_but_never_played_or_exported() {
    let mut h = lift_through(harness());
    h.state_mut().settings.model = pickmilp::Model::Hard;
    h.state_mut().settings.printed_hard = true;
    h.run_steps(2);
    h.get_by_label("Solve").click();
    h.run_steps(1);
    wait_for_solve(&mut h, 120, "the printed Hard model solves the small scene");
    h.run_steps(2);
    // The outcome is refused, and nothing of it is a plan.
    let shown = h.state().shown.as_ref().expect("the outcome is shown");
    assert!(!shown.plan.verified);
    assert!(
        shown.plan.steps.is_empty(),
        "the shown outcome has no steps"
    );
    assert!(h.state().current_plan().is_none());
    assert!(
        h.query_by_label_contains("REJECTED PLAN").is_none(),
        "not until asked"
    );
    // Inspect it: the banner, the collision listed, the boxes of the collision in red.
    h.get_by_label("Inspect the rejected plan").click();
    h.run_steps(2);
    let rejected = h.state().inspected().expect("inspecting").clone();
    let collision = rejected
        .violations
        .iter()
        .find(|v| v.message.contains("A and B collide"))
        .expect("the verifier names the collision");
    let t = collision.t.expect("at a step");
    assert_eq!(
        timeline::frame_at(&rejected.plan, h.state().playback.t_secs).map(|f| f.step),
        Some(t),
        "the playhead starts at the first violation"
    );
    assert_eq!(
        h.query_all_by_label_contains("REJECTED PLAN").count(),
        1,
        "the banner over the view, once"
    );
    assert!(h
        .query_by_label_contains(&format!("• t={t}: A and B collide"))
        .is_some());
    // Still nothing to play as a plan or to export, the picture of the view included.
    assert!(h.state().current_plan().is_none());
    h.get_by_label("Export").click();
    h.run_steps(2);
    assert!(!h.get_by_label("Save plan (JSON)…").is_enabled_state());
    assert!(!h.get_by_label("Save trajectory (CSV)…").is_enabled_state());
    assert!(!h
        .get_by_label("Save picture of the view (SVG)…")
        .is_enabled_state());
    // An edit ends it: the rejected plan belongs to the scene it was solved for.
    h.state_mut().scene.deliveries[1].start.y += 0.01;
    h.run_steps(2);
    assert!(h.state().inspected().is_none());
    assert!(h.query_by_label_contains("REJECTED PLAN").is_none());
}

#[test]
fn compare_solves_every_model_in_turn_with_the_clis_numbers_and_plays_any_of_them() {
    let mut h = lift_through(harness());
    start_comparison_with_printed(&mut h);
    assert!(h.state().comparison().is_some_and(|c| c.running.is_some()));
    wait_for_comparison(&mut h);
    h.run_steps(2);
    let c = h.state().comparison().expect("kept").clone();
    let labels: Vec<String> = c.entries.iter().map(|e| e.label()).collect();
    assert_eq!(
        labels,
        [
            "Baseline",
            "Hard",
            "Hard+Soft",
            "Hard (as printed)",
            "Hard+Soft (as printed)"
        ]
    );
    // Each number is the one the CLI's solve gives (`pickmilp solve` runs this request).
    for e in &c.entries {
        let plan = e.outcome.clone().expect("solved").expect("the solve ran");
        let direct =
            pickmilp::solve(&c.scene, &e.settings.request(), &mut |_| {}).expect("the same solve");
        let what = e.label();
        assert_eq!(plan.stats.binaries, direct.stats.binaries, "{what}");
        assert_eq!(plan.stats.constraints, direct.stats.constraints, "{what}");
        assert_eq!(plan.status, direct.status, "{what}");
        assert_eq!(plan.verified, direct.verified, "{what}");
        assert_eq!(plan.j_time, direct.j_time, "{what}");
        assert_eq!(
            plan.objective.map(|o| (o * 1e6).round()),
            direct.objective.map(|o| (o * 1e6).round()),
            "{what}"
        );
        assert!(
            h.query_all_by_label(&plan.stats.binaries.to_string())
                .count()
                > 0,
            "{what}: its binaries are in the table"
        );
    }
    // The Baseline has the most binaries, as in the paper; the printed Hard model's plan of
    // this scene is refused.
    let binaries = |i: usize| {
        c.entries[i]
            .outcome
            .as_ref()
            .and_then(|o| o.as_ref().ok())
            .map(|p| p.stats.binaries)
    };
    assert!(
        binaries(0) > binaries(1),
        "{:?} vs {:?}",
        binaries(0),
        binaries(1)
    );
    // Over the whole horizon (the paper's count, the same length for every model) Hard and
    // Hard+Soft have the same binaries, fewer than the Baseline, each the Formulation tab's.
    let whole: Vec<Option<usize>> = c.entries.iter().map(|e| e.whole_binaries).collect();
    assert!(whole[0] > whole[1] && whole[1] == whole[2], "{whole:?}");
    for e in &c.entries {
        let built =
            pickmilp::formulation::build(&c.scene, e.settings.model_options()).expect("builds");
        assert_eq!(
            e.whole_binaries,
            Some(built.milp.binaries()),
            "{}",
            e.label()
        );
        let plan = e.outcome.clone().expect("solved").expect("the solve ran");
        assert!(plan.stats.steps_built.is_some_and(|s| s <= c.scene.steps()));
    }
    assert!(c.entries[3].verified_plan().is_none());
    assert!(h.query_all_by_label("REFUSED").count() >= 1);
    // Every verified plan's paths are drawn; any can be played on the timeline.
    let verified = c
        .entries
        .iter()
        .filter(|e| e.verified_plan().is_some())
        .count();
    assert!(verified >= 3, "{verified}");
    h.get_all_by_label("play")
        .next()
        .expect("a play button")
        .click();
    h.run_steps(2);
    let playing = h.state().current_plan().expect("a plan on screen").clone();
    assert_eq!(
        Some(&playing),
        c.entries[0].verified_plan(),
        "the first row's plan"
    );
    assert!(h.query_by_label("playing").is_some());
    // The refused one opens in the rejected-plan mode, never as a plan.
    h.get_all_by_label("inspect")
        .next()
        .expect("an inspect button")
        .click();
    h.run_steps(2);
    assert!(h.state().inspected().is_some());
    h.get_by_label("Export").click();
    h.run_steps(2);
    assert!(
        !h.get_by_label("Save plan (JSON)…").is_enabled_state(),
        "nothing leaves while it is on screen"
    );
}

/// Whether an image of `size` pixels, read by `pixel`, has at least `min` pixels within 12 of
/// `rgb` inside `rect` (sampled every other pixel).
fn has_colour(
    size: (u32, u32),
    pixel: impl Fn(u32, u32) -> [u8; 4],
    rect: egui::Rect,
    rgb: [u8; 3],
    min: usize,
) -> bool {
    let mut n = 0;
    for y in (rect.min.y.max(0.0) as u32..(rect.max.y as u32).min(size.1)).step_by(2) {
        for x in (rect.min.x.max(0.0) as u32..(rect.max.x as u32).min(size.0)).step_by(2) {
            let p = pixel(x, y);
            if (0..3).all(|c| p[c].abs_diff(rgb[c]) <= 12) {
                n += 1;
            }
        }
    }
    n >= min
}

/// The README's screenshots, one per view (written to `target/screenshots/`): the solved
/// default scene with its timeline and search plot, the formulation, the comparison with its
/// paths in the models' colours, and the printed Hard model's rejected plan under its banner.
#[test]
fn screenshots_of_every_view_show_what_each_view_is_about() {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .wgpu()
        .build_eframe(|cc| PickApp::new(cc));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/screenshots");
    std::fs::create_dir_all(&dir).expect("screenshot folder");
    h.state_mut().settings.solver = SolverKind::Highs;
    h.run_steps(2);
    h.get_by_label("Solve").click();
    h.run_steps(1);
    wait_for_solve(&mut h, 120, "the default scene solves");
    h.state_mut().playback.playing = false;
    h.state_mut().playback.t_secs = 3.0;
    h.run_steps(3);
    let plan_view = h.render().expect("renders");
    plan_view.save(dir.join("plan.png")).expect("written");
    let view = h.state().rt.view_rect.expect("view drawn");
    assert!(
        has_colour(
            (plan_view.width(), plan_view.height()),
            |x, y| plan_view.get_pixel(x, y).0,
            view,
            [30, 70, 200],
            20
        ),
        "the plan's path is drawn"
    );

    h.get_by_label("Formulation").click();
    h.run_steps(3);
    let formulation_view = h.render().expect("renders");
    formulation_view
        .save(dir.join("formulation.png"))
        .expect("written");
    assert_eq!(h.state().right_tab, RightTab::Formulation);
    assert!(
        h.query_by_label_contains("Where this project reads the paper differently")
            .is_some(),
        "the Formulation tab's text is on screen"
    );
    // The picture is the tab, not the Plan view again: the right panel is another panel.
    let (w, height) = (formulation_view.width(), formulation_view.height());
    let (mut samples, mut changed) = (0, 0);
    for y in (0..height).step_by(4) {
        for x in (w * 2 / 3..w).step_by(4) {
            samples += 1;
            if plan_view.get_pixel(x, y) != formulation_view.get_pixel(x, y) {
                changed += 1;
            }
        }
    }
    assert!(
        changed * 10 > samples,
        "the right panel changed with the tab ({changed} of {samples} samples)"
    );

    let mut h = lift_through(h);
    start_comparison_with_printed(&mut h);
    wait_for_comparison(&mut h);
    h.run_steps(3);
    let compare_view = h.render().expect("renders");
    compare_view.save(dir.join("compare.png")).expect("written");
    let view = h.state().rt.view_rect.expect("view drawn");
    let [r, g, b, _] = pickmilp_app::ui::compare_ui::model_color(2).to_array();
    assert!(
        has_colour(
            (compare_view.width(), compare_view.height()),
            |x, y| compare_view.get_pixel(x, y).0,
            view,
            [r, g, b],
            5
        ),
        "Hard+Soft's path in its colour"
    );

    h.get_all_by_label("inspect")
        .next()
        .expect("the refused plan")
        .click();
    h.run_steps(3);
    let rejected_view = h.render().expect("renders");
    rejected_view
        .save(dir.join("rejected.png"))
        .expect("written");
    let whole = egui::Rect::from_min_size(egui::Pos2::ZERO, SIZE);
    assert!(
        has_colour(
            (rejected_view.width(), rejected_view.height()),
            |x, y| rejected_view.get_pixel(x, y).0,
            whole,
            [200, 20, 20],
            200
        ),
        "the red banner"
    );
    eprintln!("screenshots: {}", dir.display());
}

/// eframe's storage in memory, as the browser's local storage or the native file would hold it.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// The app on the preset one-delivery with its verified plan on screen, as a solve leaves it.
fn app_with_its_plan() -> PickApp {
    let mut app = PickApp::fresh(false);
    app.import(preset("one-delivery"), "one-delivery")
        .expect("valid preset");
    let settings = SolveSettings {
        solver: SolverKind::Highs,
        ..SolveSettings::default()
    };
    let plan = pickmilp::solve(&app.scene, &settings.request(), &mut |_| {}).expect("solves");
    assert!(plan.verified && !plan.steps.is_empty());
    app.shown = Some(ShownPlan {
        plan,
        scene: app.scene.clone(),
        search: Vec::new(),
    });
    assert!(app.current_plan().is_some());
    app
}

#[test]
fn a_new_scene_shows_no_result_of_the_old_one_and_the_status_line_follows_the_scene() {
    let mut h = harness();
    h.state_mut().settings.solver = SolverKind::Highs;
    h.get_by_label("Solve").click();
    h.run_steps(1);
    wait_for_solve(&mut h, 300, "the solve ends within its limit");
    h.state_mut().playback.playing = false;
    h.run_steps(2);
    assert!(h.query_by_label_contains("solved: optimal plan").is_some());
    // An edit: the plan is stale, and the status line says so instead of "solved".
    h.state_mut().scene.deliveries[0].start.y += 0.01;
    h.run_steps(2);
    assert!(h.query_by_label_contains("solved: optimal plan").is_none());
    assert!(h
        .query_by_label_contains("the plan on screen is stale")
        .is_some());
    assert!(h
        .query_by_label_contains("earlier version of the scene (stale)")
        .is_some());
    // Invalid: the status line says why, whatever the last notice was.
    h.state_mut().scene.deliveries[0].size.x = -0.05;
    h.run_steps(2);
    assert!(h
        .query_by_label_contains("scene invalid — deliveries[0].size")
        .is_some());
    h.state_mut().scene.deliveries[0].size.x = 0.05;
    // Another scene: nothing of the old one stays, not even as "earlier version".
    h.state_mut()
        .import(preset("ring"), "preset ring")
        .expect("valid preset");
    h.run_steps(2);
    assert!(h.state().shown.is_none());
    assert!(h.state().rt.last_progress.is_none());
    assert!(h.query_by_label_contains("earlier version").is_none());
    assert!(h.query_by_label_contains("stale").is_none());
    assert!(h.query_by_label_contains("Press Solve to plan").is_some());
}

#[test]
fn a_long_name_or_message_keeps_the_top_bar_on_one_line() {
    let mut h = harness();
    let undo = h.get_by_label("Undo").rect();
    let view = h.state().rt.view_rect.expect("the view was drawn");
    h.state_mut().scene.name = "a very long scene name ".repeat(20);
    h.state_mut().notify("a long message ".repeat(40), false);
    h.run_steps(3);
    assert_eq!(h.get_by_label("Undo").rect(), undo, "the buttons stay put");
    assert_eq!(
        h.state().rt.view_rect.expect("drawn"),
        view,
        "the top bar is as high as before"
    );
}

/// `app` saved as eframe saves it, then restored as the next session starts.
fn saved_and_restored(app: &mut PickApp) -> PickApp {
    let mut storage = MemoryStorage::default();
    eframe::App::save(app, &mut storage);
    PickApp::restored(Some(&storage))
}

#[test]
fn a_stored_plan_is_verified_again_on_restore_and_a_tampered_one_is_dropped() {
    // A plan that holds comes back as it was.
    let mut app = app_with_its_plan();
    let restored = saved_and_restored(&mut app);
    assert_eq!(
        restored.current_plan(),
        app.current_plan(),
        "a good plan is kept"
    );

    // A plan changed in storage, still flagged verified: a gripper jumps 0.3 m in one step.
    let mut app = app_with_its_plan();
    if let Some(shown) = &mut app.shown {
        let middle = shown.plan.steps.len() / 2;
        shown.plan.steps[middle].end_effectors[0].position.x += 0.3;
        assert!(shown.plan.verified, "the flag still claims it");
        assert!(
            !pickmilp::verify::verify(&shown.scene, &shown.plan).is_valid(),
            "the tampered plan breaks a rule"
        );
    }
    let restored = saved_and_restored(&mut app);
    assert!(
        restored.current_plan().is_none(),
        "a tampered plan is not shown as the verified plan"
    );
    assert!(
        restored.shown.as_ref().is_none_or(|s| !s.plan.verified),
        "nor kept as verified"
    );
    assert_eq!(restored.scene, app.scene, "the scene itself is restored");
}

#[test]
fn cancel_after_the_fast_modes_first_plan_ends_with_that_verified_plan() {
    // The ring of three in the fast mode with microlp: the constructive plan comes at once, the
    // search for the optimum takes far longer than the test waits.
    let mut h = harness();
    h.state_mut()
        .import(preset("ring"), "ring")
        .expect("valid preset");
    h.state_mut().settings.solver = SolverKind::Microlp;
    h.state_mut().settings.fast = true;
    h.state_mut().settings.time_limit_secs = 600.0;
    h.run_steps(2);
    h.get_by_label("Solve").click();
    h.run_steps(1);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while h.state().current_plan().is_none() {
        assert!(std::time::Instant::now() < deadline, "the first plan shows");
        assert!(h.state().rt.solve.is_some(), "the solve is still running");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.step();
    }
    let first = h.state().current_plan().cloned().expect("shown");
    assert!(first.verified && !first.steps.is_empty());
    assert!(h.state().rt.solve.is_some(), "cancelled while it runs");
    let ended_before = h.state().rt.finished.len();
    h.get_by_label("Cancel").click();
    wait_for_solve(&mut h, 60, "the solve stops soon after Cancel");
    h.run_steps(1);
    assert_eq!(h.state().rt.finished.len(), ended_before + 1, "one end");
    let ended = h.state_mut().rt.finished.pop();
    let plan = match ended {
        Some(Ok(plan)) => plan,
        other => panic!("the solve ends with a plan, not {other:?}"),
    };
    assert!(plan.verified && !plan.steps.is_empty(), "{plan:?}");
    assert!(plan.status.has_solution(), "status {}", plan.status.name());
    assert!(
        plan.objective
            .zip(first.objective)
            .is_some_and(|(end, start)| end <= start + 1e-6),
        "no worse than the first plan"
    );
    assert_eq!(
        h.state().current_plan(),
        Some(&plan),
        "what is handed out is what is on screen"
    );
}
