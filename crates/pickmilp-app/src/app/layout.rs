//! Where the panels go and what each is given: the menu bar on top, the scene list and the
//! inspector on the left, the solve and formulation tabs on the right, the timeline at the
//! bottom and the 3D view in the middle.
//!
//! The panels themselves (`crate::ui`, `crate::view3d`) own nothing; this is where the app's
//! state is lent to them and where what they report (Solve pressed, a group hovered, a box
//! dragged) comes back into the state.

use eframe::egui::{self, Color32, RichText};
use pickmilp::formulation::Formulation;
use pickmilp::Plan;

use super::{relaxation_frame, CachedFormulation, PickApp, RightTab};
use crate::document::{files, share, Item};
use crate::ui::compare_ui::{compare_ui, model_color};
use crate::ui::formulation_ui::{self, formulation_ui};
use crate::ui::inspector::{inspector_ui, planning_ui, scene_list_ui};
use crate::ui::rejected_ui::{rejected_banner_ui, violations_ui};
use crate::ui::relaxation_ui::relaxation_banner_ui;
use crate::ui::solve_ui::{plan_summary_ui, search_plot_ui, solve_settings_ui, STALE_COLOR};
use crate::ui::timeline::{self, playhead_ui, timeline_ui};
use crate::view3d::animation::{animated_svg, frame_times};
use crate::view3d::svg::view_svg;
use crate::view3d::{
    gripper_paths_in, plan_paths, relaxation_paths, relaxed_regions_at, view_toolbar_ui, view_ui,
    Overlay,
};

/// Widest a side panel gets (points): the 3D view keeps most of the window.
const MAX_SIDE_PANEL_POINTS: f32 = 460.0;
/// The widest the scene's name gets in the top bar (points); longer names are cut short.
const SCENE_NAME_MAX_WIDTH: f32 = 240.0;

/// Height (points) of the rejected plan's list of reasons under its timeline.
const REJECTED_REASONS_HEIGHT: f32 = 120.0;

/// The picture's size (points) before the view has been drawn once.
const DEFAULT_PICTURE_SIZE: glam::Vec2 = glam::Vec2::new(1200.0, 800.0);

impl PickApp {
    /// Lays the panels out and draws them; returns whether a drag in the 3D view is moving a
    /// box (the edit has not settled).
    pub(super) fn panels_ui(&mut self, ui: &mut egui::Ui) -> bool {
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui));
        egui::Panel::left("scene")
            .resizable(true)
            .default_size(300.0)
            .max_size(MAX_SIDE_PANEL_POINTS)
            .show(ui, |ui| self.left_ui(ui));
        egui::Panel::right("solve")
            .resizable(true)
            .default_size(360.0)
            .max_size(MAX_SIDE_PANEL_POINTS)
            .show(ui, |ui| self.right_ui(ui));
        egui::Panel::bottom("timeline")
            .resizable(false)
            .show(ui, |ui| self.bottom_ui(ui));
        egui::CentralPanel::default_margins()
            .show(ui, |ui| self.central_ui(ui))
            .inner
    }

    /// Taking the plan out: as the plan file, or its trajectory as CSV. Only the verified plan
    /// of the scene on screen (`current_plan`); with none, the items are greyed out.
    fn plan_menu_ui(&mut self, ui: &mut egui::Ui) {
        let stem = files::file_stem(&self.scene.name);
        // Nothing leaves while a rejected plan is on screen, lest it be mistaken for the plan.
        let has_plan = self.current_plan().is_some() && self.inspected().is_none();
        ui.menu_button("Export", |ui| {
            if ui
                .add_enabled(has_plan, egui::Button::new("Save plan (JSON)…"))
                .clicked()
            {
                if let Some(json) = self.current_plan().map(Plan::to_json) {
                    self.rt
                        .files
                        .save("Save plan", &format!("{stem}-plan.json"), json);
                }
                ui.close();
            }
            // A picture would carry a rejected trajectory out of the app.
            let inspecting = self.inspected().is_some();
            if ui
                .add_enabled(
                    !inspecting,
                    egui::Button::new("Save picture of the view (SVG)…"),
                )
                .on_disabled_hover_text("Leave the rejected plan first: it is never exported")
                .clicked()
            {
                let svg = self.view_picture();
                self.rt
                    .files
                    .save("Save picture", &format!("{stem}-view.svg"), svg);
                ui.close();
            }
            if ui
                .add_enabled(has_plan, egui::Button::new("Save animation (SVG)…"))
                .on_hover_text("The plan played in a loop as one animated SVG picture, with a legend: opens in a browser and in slides that embed SVG")
                .clicked()
            {
                if let Some(svg) = self.plan_animation() {
                    self.rt
                        .files
                        .save("Save animation", &format!("{stem}-animation.svg"), svg);
                }
                ui.close();
            }
            if ui
                .add_enabled(has_plan, egui::Button::new("Save trajectory (CSV)…"))
                .clicked()
            {
                let csv = self
                    .current_plan()
                    .map(|plan| plan.trajectory_csv(&self.scene));
                if let Some(csv) = csv {
                    self.rt
                        .files
                        .save("Save trajectory", &format!("{stem}-trajectory.csv"), csv);
                }
                ui.close();
            }
            ui.separator();
            // The model of the scene on screen as built (what the Formulation tab counts), for
            // another solver or a class's own reading: the CLI's `export`, here too. Written
            // only when asked: a large model's text takes a moment.
            let has_model = self.formulation().is_some() && self.rt.error.is_none();
            let model_name = self.settings.model.name();
            for (label, ext) in [("Save the model (LP)…", "lp"), ("Save the model (MPS)…", "mps")] {
                if ui
                    .add_enabled(has_model, egui::Button::new(label))
                    .on_disabled_hover_text(
                        "The scene's model is not built (invalid, or too large for one MILP)",
                    )
                    .on_hover_text(
                        "The model of the scene on screen over its whole horizon, with the Plan tab's model (and the fast mode's bounds when it is on): what the Formulation tab counts",
                    )
                    .clicked()
                {
                    let title = format!("{} ({model_name})", self.scene.name);
                    let text = self.formulation().map(|f| {
                        if ext == "lp" {
                            pickmilp::milp::export::to_lp(&f.milp, &title)
                        } else {
                            pickmilp::milp::export::to_mps(&f.milp, &title)
                        }
                    });
                    if let Some(text) = text {
                        self.rt.files.save(
                            "Save the model",
                            &format!("{stem}-{model_name}.{ext}"),
                            text,
                        );
                    }
                    ui.close();
                }
            }
        });
    }

    fn menu_ui(&mut self, ui: &mut egui::Ui) {
        // One line that never wraps: a long name or message is cut short (whole on hover), so
        // the buttons stay where the pointer left them.
        ui.horizontal(|ui| {
            ui.heading(RichText::new("PickMILP").strong());
            ui.menu_button("Scene", |ui| {
                if ui
                    .button("New")
                    .on_hover_text("One gripper and one box on an empty table")
                    .clicked()
                {
                    self.new_scene();
                    ui.close();
                }
                ui.menu_button("Presets", |ui| {
                    for (name, json) in pickmilp::scene::presets::PRESETS {
                        if ui.button(*name).on_hover_text(preset_line(json)).clicked() {
                            let _ = self.import(json, &format!("preset {name}"));
                            ui.close();
                        }
                    }
                });
                if ui
                    .button("Open…")
                    .on_hover_text("Ctrl+O: a scene, or a plan of the scene on screen")
                    .clicked()
                {
                    self.rt.files.open();
                    ui.close();
                }
                if ui.button("Save…").on_hover_text("Ctrl+S").clicked() {
                    self.save_scene_dialog();
                    ui.close();
                }
                if ui
                    .button("Copy share link")
                    .on_hover_text(
                        "The scene and the Plan tab's model, solver, fast mode and time limit",
                    )
                    .clicked()
                {
                    let link =
                        share::share_link(&self.scene.to_json(), &self.settings.link_params());
                    ui.ctx().copy_text(link);
                    self.notify("share link copied to the clipboard".into(), false);
                    ui.close();
                }
            });
            self.plan_menu_ui(ui);
            ui.menu_button("Help", |ui| {
                if ui.button("Keys").on_hover_text("F1").clicked() {
                    self.rt.show_keys = true;
                    ui.close();
                }
            });
            let can_undo = self.rt.history.can_undo(&self.scene);
            if ui
                .add_enabled(can_undo, egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                self.rt.history.undo(&mut self.scene);
            }
            let can_redo = self.rt.history.can_redo();
            if ui
                .add_enabled(can_redo, egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z")
                .clicked()
            {
                self.rt.history.redo(&mut self.scene);
            }
            ui.separator();
            let name = self.scene.name.clone();
            ui.scope(|ui| {
                ui.set_max_width(SCENE_NAME_MAX_WIDTH);
                ui.add(egui::Label::new(RichText::new(&name).strong()).truncate())
                    .on_hover_text(&name);
            });
            if let Some(n) = self.status_line() {
                ui.separator();
                let color = if n.is_error {
                    Color32::RED
                } else if n.about_plan && self.shown.as_ref().is_some_and(|s| s.scene != self.scene)
                {
                    STALE_COLOR
                } else {
                    ui.visuals().text_color()
                };
                ui.add(egui::Label::new(RichText::new(&n.text).color(color)).truncate())
                    .on_hover_text(&n.text);
            }
        });
    }

    fn left_ui(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            if !self.scene.description.is_empty() {
                ui.label(RichText::new(&self.scene.description).italics());
                ui.separator();
            }
            let problem = self
                .rt
                .error
                .as_ref()
                .and_then(|e| Item::from_field(&e.field));
            scene_list_ui(ui, &mut self.scene, &mut self.selection, problem);
            ui.separator();
            inspector_ui(ui, &mut self.scene, self.selection, self.rt.error.as_ref());
            ui.separator();
            egui::CollapsingHeader::new("Planning and workspace")
                .default_open(true)
                .show(ui, |ui| {
                    planning_ui(ui, &mut self.scene);
                });
            if let Some(e) = &self.rt.error {
                ui.separator();
                ui.colored_label(
                    Color32::RED,
                    format!("Problem: the scene is invalid — {}: {}", e.field, e.message),
                );
                ui.label(
                    RichText::new(
                        "Solving and the regions use the last valid scene until this is fixed.",
                    )
                    .small(),
                );
            } else if let Some((text, refused)) = self.size_note() {
                ui.separator();
                let color = if refused { Color32::RED } else { STALE_COLOR };
                ui.colored_label(color, text);
            }
        });
    }

    fn right_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.right_tab, RightTab::Solve, "Plan");
            ui.selectable_value(&mut self.right_tab, RightTab::Formulation, "Formulation");
            ui.selectable_value(&mut self.right_tab, RightTab::Compare, "Compare");
        });
        ui.separator();
        // Each tab keeps its own scroll position.
        egui::ScrollArea::vertical()
            .id_salt(self.right_tab)
            .show(ui, |ui| match self.right_tab {
                RightTab::Solve => {
                    let running = self.rt.solve.as_ref().map(|(r, _)| r);
                    let valid = self.rt.error.is_none();
                    let actions = solve_settings_ui(ui, &mut self.settings, running, valid);
                    if actions.solve {
                        let settings = self.settings.clone();
                        if let Err(e) = self.start_solve(ui.ctx(), settings) {
                            self.notify(e, true);
                        }
                    }
                    if actions.cancel {
                        self.cancel_solve();
                    }
                    // The search: live while a solve runs, then with its plan.
                    let search = match (&self.rt.solve, &self.shown) {
                        (Some((run, _)), _) => Some(run.history.as_slice()),
                        (None, Some(shown)) => Some(shown.search.as_slice()),
                        (None, None) => None,
                    };
                    if let Some(history) = search.filter(|h| !h.is_empty()) {
                        search_plot_ui(ui, history);
                    }
                    if let Some(shown) = &self.shown {
                        ui.separator();
                        plan_summary_ui(
                            ui,
                            &shown.plan,
                            shown.scene != self.scene,
                            shown.scene.steps(),
                        );
                    }
                    self.rejected_controls_ui(ui);
                    self.relaxation_controls_ui(ui);
                }
                RightTab::Compare => self.compare_tab_ui(ui),
                RightTab::Formulation => {
                    let step = self.current_plan().and_then(|p| {
                        timeline::frame_at(p, self.playback.t_secs).map(|f| (p, f.step))
                    });
                    let scene = self.rt.valid.clone().unwrap_or_else(|| self.scene.clone());
                    let built = self.formulation().ok_or(self.formulation_error());
                    let response = formulation_ui(ui, &scene, built, step);
                    self.rt.highlight = response.hovered;
                }
            });
    }

    /// The Compare tab, and what its buttons ask for.
    fn compare_tab_ui(&mut self, ui: &mut egui::Ui) {
        let busy = self.rt.solve.is_some() && !self.comparing();
        let valid = self.rt.error.is_none();
        let shown = self.current_plan().cloned();
        let comparison = self.comparison().cloned();
        let actions = compare_ui(
            ui,
            comparison.as_ref(),
            &mut self.compare.printed,
            busy,
            valid,
            shown.as_ref(),
        );
        if actions.start {
            if let Err(e) = self.start_comparison(ui.ctx(), self.compare.printed) {
                self.notify(e, true);
            }
        }
        if actions.cancel {
            if let Some(c) = &mut self.compare.comparison {
                c.cancelled = true;
            }
            self.cancel_solve();
        }
        if let Some(i) = actions.show {
            self.show_compared(i);
        }
        if let Some(i) = actions.inspect {
            self.inspect_compared(i);
        }
        if let Some(c) = &comparison {
            if actions.copy_markdown {
                ui.ctx().copy_text(c.to_markdown());
                self.notify(
                    "the comparison's table was copied as Markdown".into(),
                    false,
                );
            }
            if actions.save_csv {
                let name = format!("{}-compare.csv", files::file_stem(&c.scene.name));
                self.rt.files.save("Save the comparison", &name, c.to_csv());
            }
        }
    }

    /// The Plan panel's way into and out of the rejected-plan mode.
    fn rejected_controls_ui(&mut self, ui: &mut egui::Ui) {
        if self.rejected_plan().is_none() {
            return;
        }
        let inspecting = self.inspected().is_some();
        let (text, hover) = if inspecting {
            (
                "Leave the rejected plan",
                "Back to the scene; nothing of it is kept as a plan",
            )
        } else {
            (
                "Inspect the rejected plan",
                "For teaching: draw the trajectory the verifier refused, with its violations in red at their steps. It stays marked as rejected and is never played as a plan, exported or handed out by the JS API.",
            )
        };
        if ui.button(text).on_hover_text(hover).clicked() {
            self.set_inspecting(!inspecting);
        }
    }

    fn bottom_ui(&mut self, ui: &mut egui::Ui) {
        if let Some(rejected) = self.inspected().cloned() {
            // The banner is over the view (`central_ui`); the timeline only plays it.
            timeline_ui(ui, &rejected.plan, &self.scene, &mut self.playback);
            let step = timeline::frame_at(&rejected.plan, self.playback.t_secs).map(|f| f.step);
            egui::ScrollArea::vertical()
                .max_height(REJECTED_REASONS_HEIGHT)
                .show(ui, |ui| {
                    if let Some(t) = violations_ui(ui, &rejected.violations, step) {
                        self.playback.t_secs = t as f64 * rejected.plan.dt;
                        self.playback.playing = false;
                    }
                });
            return;
        }
        let relaxed = self
            .drawn_relaxation()
            .map(|r| self.relaxation_duration_secs(r));
        if let (None, Some(duration)) = (self.current_plan(), relaxed) {
            // No plan: the playhead alone scrubs the relaxation.
            playhead_ui(ui, &mut self.playback, duration);
            return;
        }
        let Some(plan) = self.current_plan().cloned() else {
            let text = match &self.shown {
                Some(s) if s.scene != self.scene => {
                    "The result belongs to an earlier version of the scene: press Solve again."
                }
                Some(_) => "No verified plan to play.",
                None => "Press Solve to plan; the timeline of the plan appears here.",
            };
            ui.label(RichText::new(text).weak());
            return;
        };
        timeline_ui(ui, &plan, &self.scene, &mut self.playback);
    }

    /// The 3D view with its toolbar, and everything it shows besides the scene.
    fn central_ui(&mut self, ui: &mut egui::Ui) -> bool {
        view_toolbar_ui(ui, &mut self.view, &self.scene);
        if self.inspected().is_some() {
            rejected_banner_ui(ui);
        } else if let Some(r) = self.drawn_relaxation() {
            relaxation_banner_ui(ui, r);
        }
        let mut overlay = self.overlay_parts();
        overlay.formulation = built(&self.rt.formulation);
        let response = view_ui(
            ui,
            &mut self.view,
            &mut self.rt.view,
            &mut self.scene,
            &mut self.selection,
            &overlay,
        );
        self.rt.view_rect = response.rect;
        response.dragging
    }

    /// What the 3D view shows besides the scene, but for the formulation's regions (the caller
    /// adds them, borrowing only that field): the problem, the reasons, the plan under the
    /// playhead and its paths, the formulation panel's highlights.
    fn overlay_parts(&self) -> Overlay<'static> {
        let inspected = self.inspected();
        let plan = inspected.map(|r| &r.plan).or(self.current_plan());
        let relaxed = self.drawn_relaxation();
        // The relaxation, when asked for, in place of the plan (never both: one is a plan).
        let (frame, paths) = match relaxed {
            Some(r) => (
                relaxation_frame(r, self.scene.planning.dt, self.playback.t_secs),
                relaxation_paths(r),
            ),
            None => (
                plan.and_then(|p| timeline::frame_at(p, self.playback.t_secs)),
                plan.map(plan_paths).unwrap_or_default(),
            ),
        };
        let relaxed_regions = relaxed
            .zip(frame.as_ref())
            .map(|(r, f)| relaxed_regions_at(r, f.step));
        let (highlight_items, highlight_pairs) = match self.rt.highlight {
            Some(g) => formulation_ui::highlight(g, &self.scene),
            None => (vec![], vec![]),
        };
        // A comparison: every verified plan's paths in its model's colour.
        let compared_paths = self
            .comparison()
            .map(|c| {
                c.entries
                    .iter()
                    .enumerate()
                    .filter_map(|(i, e)| e.verified_plan().map(|p| (i, p)))
                    .flat_map(|(i, p)| gripper_paths_in(p, model_color(i)))
                    .collect()
            })
            .unwrap_or_default();
        let mut reason_items = self.reason_items();
        // A rejected plan: the boxes of the violations at the step under the playhead, in red.
        if let (Some(rejected), Some(f)) = (inspected, &frame) {
            reason_items.extend(
                rejected
                    .violations
                    .iter()
                    .filter(|v| v.t == Some(f.step))
                    .flat_map(|v| v.objects.iter().copied().map(Item::from_object)),
            );
        }
        Overlay {
            problem: self.problem(),
            reason_items,
            formulation: None,
            frame,
            paths,
            compared_paths,
            highlight_items,
            highlight_pairs,
            relaxed_regions,
            wgpu: self.rt.wgpu,
        }
    }

    /// The 3D view as it is on screen, as an SVG picture.
    fn view_picture(&self) -> String {
        let mut overlay = self.overlay_parts();
        overlay.formulation = built(&self.rt.formulation);
        let size = self.rt.view_rect.map_or(DEFAULT_PICTURE_SIZE, |r| {
            glam::Vec2::new(r.width(), r.height())
        });
        view_svg(&self.scene, &self.view, &overlay, size)
    }

    /// The plan on screen played as an animated SVG, the view's size and camera; none without
    /// a verified plan of the scene on screen.
    fn plan_animation(&self) -> Option<String> {
        let plan = self.current_plan()?.clone();
        let mut overlay = self.overlay_parts();
        overlay.formulation = built(&self.rt.formulation);
        // The plan's own paths, whatever the view draws now (the relaxation is never exported).
        overlay.paths = plan_paths(&plan);
        overlay.relaxed_regions = None;
        let size = self.rt.view_rect.map_or(DEFAULT_PICTURE_SIZE, |r| {
            glam::Vec2::new(r.width(), r.height())
        });
        let duration = timeline::duration_secs(&plan);
        let frames: Vec<_> = frame_times(duration)
            .into_iter()
            .filter_map(|t| timeline::frame_at(&plan, t).map(|f| (t, f)))
            .collect();
        Some(animated_svg(
            &self.scene,
            &self.view,
            &mut overlay,
            &frames,
            duration,
            size,
        ))
    }

    /// The box the validator complains about, and its message.
    fn problem(&self) -> Option<(Item, String)> {
        self.rt.error.as_ref().and_then(|e| {
            Item::from_field(&e.field).map(|i| (i, format!("{}: {}", e.field, e.message)))
        })
    }

    /// The boxes the shown plan's "why no plan" reasons name, if it belongs to this scene.
    fn reason_items(&self) -> Vec<Item> {
        self.shown
            .as_ref()
            .filter(|s| s.scene == self.scene)
            .map(|s| {
                s.plan
                    .reasons
                    .iter()
                    .flat_map(|r| r.objects.iter().copied().map(Item::from_object))
                    .collect()
            })
            .unwrap_or_default()
    }
}

/// A preset's line in the menu: the first sentence of its description.
fn preset_line(json: &str) -> String {
    // Drawn every frame the menu is open: the one field is read, the scene not validated.
    let description = serde_json::from_str::<serde_json::Value>(json)
        .ok()
        .and_then(|v| v.get("description")?.as_str().map(str::to_owned))
        .unwrap_or_default();
    match description.find(". ") {
        Some(end) => description[..=end].to_owned(),
        None => description,
    }
}

/// The formulation of the last valid scene, if it built. It takes the one field, so that the
/// view can borrow the rest of the app mutably beside it.
fn built(formulation: &Option<CachedFormulation>) -> Option<&Formulation> {
    formulation.as_ref().and_then(|(_, _, f)| f.as_ref().ok())
}
