//! The 3D view: the table, the boxes, the targets, the regions and the plan's paths; orbit,
//! pan, zoom and the standard views; click to select, drag to move.
//!
//! One frame of the view is: the pointer's input (`input`: picking, dragging, the camera),
//! then what to draw ([`scene_geometry`], from the primitives of [`geometry`]), drawn by wgpu
//! ([`render`], `shaders/scene.wgsl`), then egui's paths, labels and legend on top
//! (`labels`). Picking, drawing and labels all use one [`camera::Projection`], so what is
//! under the mouse is what is drawn. The view edits the document (a dragged box moves in the
//! scene) and knows nothing of the panels or of solving: what it shows besides the scene comes
//! in as an [`Overlay`].

use std::sync::Arc;

use eframe::egui::{self, Color32, Sense};
use eframe::egui_wgpu;
use glam::{DVec3, Vec2};
use pickmilp::formulation::{Formulation, PairKind};
use pickmilp::Scene;
use serde::{Deserialize, Serialize};

pub mod camera;
pub mod geometry;
mod input;
mod labels;
pub mod render;
pub mod scene_geometry;
pub mod svg;

use camera::{OrbitCamera, Projection, ViewPreset};
pub use input::Drag;
use render::SceneCallback;
use scene_geometry::build_geometry;

use crate::document::Item;

/// Grid spacing of snapping and of the table grid (m).
pub const GRID_M: f64 = 0.01;
/// The view's background, behind the table.
const BACKGROUND: Color32 = Color32::from_rgb(236, 238, 242);

/// What the view shows and how it behaves; persisted with the app.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewOptions {
    /// The camera.
    pub camera: OrbitCamera,
    /// Draw the collision-free regions.
    pub show_regions: bool,
    /// Regions of every pair instead of those of the selected box.
    pub all_regions: bool,
    /// Snap dragged boxes to the grid.
    pub snap: bool,
    /// Names above the boxes.
    pub labels: bool,
    /// The plan's paths.
    pub paths: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            camera: OrbitCamera::default(),
            show_regions: true,
            all_regions: false,
            snap: true,
            labels: true,
            paths: true,
        }
    }
}

/// Where the moving boxes are at the instant shown (the timeline's playhead), and the step
/// that instant falls in.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Gripper centres (m).
    pub end_effectors: Vec<DVec3>,
    /// Delivery centres (m).
    pub deliveries: Vec<DVec3>,
    /// The step the instant falls in.
    pub step: usize,
}

/// Everything the view draws besides the scene itself.
#[derive(Default)]
pub struct Overlay<'a> {
    /// The box the validator complained about, and its message.
    pub problem: Option<(Item, String)>,
    /// Boxes a "why no plan" reason names.
    pub reason_items: Vec<Item>,
    /// The formulation of the last valid scene: its regions are drawn.
    pub formulation: Option<&'a Formulation>,
    /// Positions under the playhead, when a current plan is shown.
    pub frame: Option<Frame>,
    /// Each gripper's path through the plan's steps.
    pub paths: Vec<Vec<DVec3>>,
    /// The paths of the compared models' plans, each in its model's colour.
    pub compared_paths: Vec<(egui::Color32, Vec<DVec3>)>,
    /// Boxes the formulation panel points at.
    pub highlight_items: Vec<Item>,
    /// Pair kinds whose regions the formulation panel points at.
    pub highlight_pairs: Vec<PairKind>,
    /// Whether wgpu drawing is available.
    pub wgpu: bool,
}

/// What happened in the view this frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct ViewResponse {
    /// A drag is moving a box (the edit has not settled).
    pub dragging: bool,
    /// The scene changed.
    pub changed: bool,
    /// Where the view is on screen (points).
    pub rect: Option<egui::Rect>,
}

/// The view's state that lives only while the app runs.
#[derive(Clone, Debug, Default)]
pub struct ViewRuntime {
    /// The drag in progress.
    pub drag: Option<Drag>,
}

/// The toolbar above the view.
pub fn view_toolbar_ui(ui: &mut egui::Ui, options: &mut ViewOptions, scene: &Scene) {
    ui.horizontal_wrapped(|ui| {
        ui.label("View");
        for preset in ViewPreset::ALL {
            if ui.button(preset.label()).clicked() {
                let (min, max) = (scene.workspace.min.as_vec3(), scene.workspace.max.as_vec3());
                options.camera.fit(preset, min, max);
            }
        }
        ui.separator();
        ui.checkbox(&mut options.show_regions, "Regions")
            .on_hover_text("Collision-free regions (Arantes): where a box's centre may be");
        ui.add_enabled_ui(options.show_regions, |ui| {
            ui.checkbox(&mut options.all_regions, "of all pairs")
                .on_hover_text("Off: only the regions of the selected box's pairs");
        });
        ui.checkbox(&mut options.snap, "Snap 1 cm");
        ui.checkbox(&mut options.labels, "Labels");
        ui.checkbox(&mut options.paths, "Paths");
    });
}

/// The 3D view: draws, and handles selection, dragging and the camera.
pub fn view_ui(
    ui: &mut egui::Ui,
    options: &mut ViewOptions,
    runtime: &mut ViewRuntime,
    scene: &mut Scene,
    selection: &mut Option<Item>,
    overlay: &Overlay<'_>,
) -> ViewResponse {
    let size = ui.available_size().max(egui::vec2(64.0, 64.0));
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    let projection = Projection::new(
        &options.camera,
        Vec2::new(rect.min.x, rect.min.y),
        Vec2::new(rect.width(), rect.height()),
    );
    let input = input::handle_input(
        ui,
        &response,
        &projection,
        options,
        runtime,
        scene,
        selection,
    );

    let geometry = build_geometry(scene, options, *selection, input.hovered, overlay);
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, BACKGROUND);
    if overlay.wgpu {
        let callback = SceneCallback {
            clip_from_world: projection.clip_from_world,
            triangles: Arc::new(geometry.sorted_triangles(options.camera.eye())),
            lines: Arc::new(geometry.lines),
        };
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    } else {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "3D drawing needs wgpu, which this renderer does not provide",
            egui::FontId::proportional(16.0),
            Color32::DARK_RED,
        );
    }
    if options.paths {
        labels::draw_paths(&painter, &projection, overlay);
    }
    if options.labels {
        labels::draw_labels(&painter, &projection, scene, overlay);
    }
    labels::draw_problem(&painter, &projection, scene, overlay);
    labels::draw_legend(&painter, rect);
    labels::draw_hint(&painter, rect);
    ViewResponse {
        dragging: input.dragging,
        changed: input.changed,
        rect: Some(rect),
    }
}
