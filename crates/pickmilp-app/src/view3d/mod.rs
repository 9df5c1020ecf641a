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

pub mod animation;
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
    /// Draw the LP relaxation of the scene on screen (when one was solved) instead of the plan.
    pub show_relaxation: bool,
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
            // Off at first: a selected box's regions fill much of the view, and a newcomer
            // should see the scene and its plan first (the Formulation tab still points at
            // the regions of a hovered group).
            show_regions: false,
            show_relaxation: false,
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

/// Where `item` is drawn: a gripper or a delivery where the playhead's `frame` puts it (when
/// a plan plays), everything else where the scene has it; (centre, size) in metres. Picking
/// and the labels use it, so that what the pointer aims at is what is drawn there.
pub(crate) fn drawn_bounds(
    item: Item,
    scene: &Scene,
    frame: Option<&Frame>,
) -> Option<(DVec3, DVec3)> {
    let (center, size) = item.bounds(scene)?;
    let moved = match item {
        Item::Gripper(i) => frame.and_then(|f| f.end_effectors.get(i).copied()),
        Item::Delivery(j) => frame.and_then(|f| f.deliveries.get(j).copied()),
        _ => None,
    };
    Some((moved.unwrap_or(center), size))
}

/// What is on screen this frame: the projection and where the playhead puts the boxes.
pub(crate) struct OnScreen<'a> {
    /// The view's projection.
    pub projection: &'a Projection,
    /// The positions under the playhead, when a plan plays.
    pub frame: Option<&'a Frame>,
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
    /// The plan's paths: each gripper's in its colour, each delivery's (its centre) in its.
    pub paths: Vec<PathLine>,
    /// The paths of the compared models' plans, each in its model's colour.
    pub compared_paths: Vec<PathLine>,
    /// Boxes the formulation panel points at.
    pub highlight_items: Vec<Item>,
    /// Pair kinds whose regions the formulation panel points at.
    pub highlight_pairs: Vec<PairKind>,
    /// The LP relaxation's region values at the playhead's step, when the relaxation is
    /// drawn: each pair's (by kind and indices) values in its regions' order; each drawn region
    /// is shaded by its value (0: not drawn, 1: as a plan's). [`relaxed_regions_at`] makes it.
    pub relaxed_regions: Option<RelaxedRegions>,
    /// Whether wgpu drawing is available.
    pub wgpu: bool,
}

/// A line through a plan's steps, drawn over the scene (and into the SVG picture).
#[derive(Clone, Debug, PartialEq)]
pub struct PathLine {
    /// Its colour: the gripper's or the delivery's ([`gripper_color`], [`delivery_color`]),
    /// or a compared model's.
    pub color: Color32,
    /// The points, one per step.
    pub points: Vec<DVec3>,
    /// Stroke width (points).
    pub width: f32,
    /// Whether a dot marks each step (the grippers' paths: one dot per time step shows the
    /// speed; a delivery rests at most steps, so its dots would pile up).
    pub dots: bool,
}

/// Stroke width of a gripper's path (points).
const GRIPPER_PATH_WIDTH: f32 = 2.0;
/// Stroke width of a delivery's path (points): wider and lighter than a gripper's, as the
/// box it follows is wider than the gripper's centre.
const DELIVERY_PATH_WIDTH: f32 = 3.5;

/// The colours of the grippers' paths and names, in scene order (then again from the first).
const GRIPPER_COLORS: [Color32; 4] = [
    Color32::from_rgb(30, 70, 200),
    Color32::from_rgb(130, 40, 170),
    Color32::from_rgb(0, 120, 120),
    Color32::from_rgb(120, 80, 20),
];

/// The colours of the deliveries' paths and names (a target's name too), in scene order:
/// distinct from each other and from the grippers', the obstacles' and the problem's red.
const DELIVERY_COLORS: [Color32; 8] = [
    Color32::from_rgb(225, 115, 0),
    Color32::from_rgb(40, 145, 40),
    Color32::from_rgb(205, 40, 140),
    Color32::from_rgb(0, 145, 200),
    Color32::from_rgb(140, 135, 0),
    Color32::from_rgb(110, 90, 230),
    Color32::from_rgb(160, 70, 50),
    Color32::from_rgb(60, 125, 95),
];

/// Gripper `i`'s colour.
pub fn gripper_color(i: usize) -> Color32 {
    GRIPPER_COLORS[i % GRIPPER_COLORS.len()]
}

/// Delivery `j`'s colour.
pub fn delivery_color(j: usize) -> Color32 {
    DELIVERY_COLORS[j % DELIVERY_COLORS.len()]
}

/// Every path of `plan`: each gripper's centre and each delivery's centre through the steps,
/// in their colours; the deliveries first, so that the grippers' lines are drawn on top.
pub fn plan_paths(plan: &pickmilp::Plan) -> Vec<PathLine> {
    let grippers = plan.steps.first().map_or(0, |s| s.end_effectors.len());
    let deliveries = plan.steps.first().map_or(0, |s| s.deliveries.len());
    let delivery_points = (0..deliveries)
        .map(|j| {
            plan.steps
                .iter()
                .filter_map(|s| s.deliveries.get(j).copied())
                .collect()
        })
        .collect::<Vec<_>>();
    let gripper_points = (0..grippers)
        .map(|i| gripper_points(plan, i))
        .collect::<Vec<_>>();
    coloured_paths(&gripper_points, &delivery_points)
}

/// The paths of the LP relaxation's fractional positions, coloured as a plan's are.
pub fn relaxation_paths(relaxation: &pickmilp::pipeline::relaxation::Relaxation) -> Vec<PathLine> {
    coloured_paths(&relaxation.end_effectors, &relaxation.deliveries)
}

/// Gripper `i`'s path in its colour with a dot per step, delivery `j`'s in its own; the
/// deliveries first, so that the grippers' lines are drawn on top.
fn coloured_paths(grippers: &[Vec<DVec3>], deliveries: &[Vec<DVec3>]) -> Vec<PathLine> {
    let delivery_paths = deliveries.iter().enumerate().map(|(j, points)| PathLine {
        color: delivery_color(j).gamma_multiply(0.6),
        points: points.clone(),
        width: DELIVERY_PATH_WIDTH,
        dots: false,
    });
    let gripper_paths = grippers.iter().enumerate().map(|(i, points)| PathLine {
        color: gripper_color(i),
        points: points.clone(),
        width: GRIPPER_PATH_WIDTH,
        dots: true,
    });
    delivery_paths.chain(gripper_paths).collect()
}

/// The grippers' paths of `plan`, all in `color` (a compared model's).
pub fn gripper_paths_in(plan: &pickmilp::Plan, color: Color32) -> Vec<PathLine> {
    let grippers = plan.steps.first().map_or(0, |s| s.end_effectors.len());
    (0..grippers)
        .map(|i| PathLine {
            color,
            points: gripper_points(plan, i),
            width: GRIPPER_PATH_WIDTH,
            dots: true,
        })
        .collect()
}

/// Gripper `i`'s centre at each step of `plan`.
fn gripper_points(plan: &pickmilp::Plan, i: usize) -> Vec<DVec3> {
    plan.steps
        .iter()
        .filter_map(|s| s.end_effectors.get(i).map(|e| e.position))
        .collect()
}

/// The LP relaxation's region values at one step, by pair (kind, moving object, other).
pub type RelaxedRegions = std::collections::HashMap<(PairKind, usize, usize), Vec<f64>>;

/// `relaxation`'s region values at `step`, for [`Overlay::relaxed_regions`]: only the step
/// drawn, so that a frame copies a value per region, not the whole horizon.
pub fn relaxed_regions_at(
    relaxation: &pickmilp::pipeline::relaxation::Relaxation,
    step: usize,
) -> RelaxedRegions {
    relaxation
        .pairs
        .iter()
        .map(|p| {
            let values =
                p.z.iter()
                    .map(|per_t| per_t.get(step).copied().unwrap_or(0.0))
                    .collect();
            ((p.kind, p.a, p.b), values)
        })
        .collect()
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
            .on_hover_text(
                "Collision-free regions (Arantes): where a box's centre may be beside another; select a box to see its pairs' regions",
            );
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
    options.camera.set_aspect(
        rect.width() / rect.height(),
        scene.workspace.min.as_vec3(),
        scene.workspace.max.as_vec3(),
    );
    let projection = Projection::new(
        &options.camera,
        Vec2::new(rect.min.x, rect.min.y),
        Vec2::new(rect.width(), rect.height()),
    );
    let on_screen = OnScreen {
        projection: &projection,
        frame: overlay.frame.as_ref(),
    };
    let input = input::handle_input(
        ui, &response, &on_screen, options, runtime, scene, selection,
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
