//! The pointer in the 3D view: click to select, drag a box to move it, drag elsewhere to orbit,
//! right- or middle-drag to pan, scroll to zoom.
//!
//! Dragging moves a box on the table plane; with Shift held it moves up and down; in the
//! front and side views (the camera nearly level) it moves in the view's plane. Picking and
//! dragging cast rays through the same [`Projection`] the shader draws with.

use eframe::egui;
use glam::{DVec3, Vec2, Vec3};
use pickmilp::Scene;

use super::camera::{ray_box, ray_plane, OrbitCamera, Projection};
use super::{drawn_bounds, OnScreen, ViewOptions, ViewRuntime, GRID_M};
use crate::document::Item;

/// Below this pitch (rad) the camera counts as level: drags move in the view's plane.
const LEVEL_PITCH_RAD: f32 = 0.3;

/// A drag in progress.
#[derive(Clone, Copy, Debug)]
pub struct Drag {
    item: Item,
    plane_point: Vec3,
    plane_normal: Vec3,
    /// Box centre minus the point grabbed.
    offset: Vec3,
    /// Move only along z.
    vertical_only: bool,
}

/// What the pointer did this frame.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct InputOutcome {
    /// The box under the pointer.
    pub hovered: Option<Item>,
    /// A drag is moving a box.
    pub dragging: bool,
    /// The scene changed.
    pub changed: bool,
}

/// Selection, dragging and the camera, from this frame's pointer over the view.
pub(super) fn handle_input(
    ui: &egui::Ui,
    response: &egui::Response,
    on_screen: &OnScreen<'_>,
    options: &mut ViewOptions,
    runtime: &mut ViewRuntime,
    scene: &mut Scene,
    selection: &mut Option<Item>,
) -> InputOutcome {
    let pointer = response
        .hover_pos()
        .or(response.interact_pointer_pos())
        .map(to_vec2);
    let projection = on_screen.projection;
    let mut out = InputOutcome {
        hovered: pointer.and_then(|p| pick(scene, on_screen, p)),
        ..InputOutcome::default()
    };
    if response.drag_started_by(egui::PointerButton::Primary) {
        let press = ui
            .input(|i| i.pointer.press_origin())
            .map(to_vec2)
            .or(pointer);
        let shift = ui.input(|i| i.modifiers.shift);
        runtime.drag = grab(scene, &options.camera, on_screen, press, shift, selection);
    }
    if response.dragged_by(egui::PointerButton::Primary) {
        match (runtime.drag, pointer) {
            (Some(drag), Some(p)) => {
                out.changed = drag_to(scene, projection, &drag, p, options.snap);
                out.dragging = true;
            }
            _ => {
                let d = response.drag_delta();
                options.camera.orbit(Vec2::new(d.x, d.y));
            }
        }
    }
    if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
    {
        let d = response.drag_delta();
        options.camera.pan(Vec2::new(d.x, d.y), projection.size.y);
    }
    if response.drag_stopped() {
        runtime.drag = None;
    }
    if response.clicked() {
        *selection = out.hovered;
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            options.camera.zoom(scroll);
        }
    }
    out
}

/// A screen point (points) as a vector.
fn to_vec2(p: egui::Pos2) -> Vec2 {
    Vec2::new(p.x, p.y)
}

/// A press at `press` on a box selects it and starts dragging it; elsewhere it starts none.
fn grab(
    scene: &Scene,
    camera: &OrbitCamera,
    on_screen: &OnScreen<'_>,
    press: Option<Vec2>,
    vertical_only: bool,
    selection: &mut Option<Item>,
) -> Option<Drag> {
    let p = press?;
    let item = pick(scene, on_screen, p)?;
    *selection = Some(item);
    start_drag(scene, camera, on_screen, item, p, vertical_only)
}

/// The box under the screen point `p`: the nearest hit.
fn pick(scene: &Scene, on_screen: &OnScreen<'_>, p: Vec2) -> Option<Item> {
    let (origin, dir) = on_screen.projection.ray(p);
    let mut best: Option<(f32, Item)> = None;
    for item in Item::all(scene) {
        let Some((center, size)) = drawn_bounds(item, scene, on_screen.frame) else {
            continue;
        };
        let (c, h) = (center.as_vec3(), (size * 0.5).as_vec3());
        if let Some(t) = ray_box(origin, dir, c - h, c + h) {
            // Prefer solid boxes over ghosts at equal distance.
            let t = if matches!(item, Item::Target(_)) {
                t + 1e-4
            } else {
                t
            };
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, item));
            }
        }
    }
    best.map(|(_, item)| item)
}

/// The drag of `item` grabbed at the screen point `p`: the plane it moves in (the table's,
/// or the view's when the camera is level or `vertical_only`) and where on the box it was held.
fn start_drag(
    scene: &Scene,
    camera: &OrbitCamera,
    on_screen: &OnScreen<'_>,
    item: Item,
    p: Vec2,
    vertical_only: bool,
) -> Option<Drag> {
    // Held where it is drawn: a box the playhead moved follows the pointer from there.
    let (center, _) = drawn_bounds(item, scene, on_screen.frame)?;
    let c = center.as_vec3();
    let forward = camera.forward();
    let level = camera.pitch_rad.abs() < LEVEL_PITCH_RAD;
    let plane_normal = if vertical_only || level {
        Vec3::new(forward.x, forward.y, 0.0).normalize_or(Vec3::Y)
    } else {
        Vec3::Z
    };
    let (origin, dir) = on_screen.projection.ray(p);
    let hit = ray_plane(origin, dir, c, plane_normal)?;
    Some(Drag {
        item,
        plane_point: c,
        plane_normal,
        offset: c - hit,
        vertical_only,
    })
}

/// Where a drag may put `item`'s centre: inside the workspace with the whole box (on each axis
/// where the box fits at all), on the tenth of a millimetre (a position typed as 0.415 stays
/// 0.415, never 0.41500000000000004).
fn kept_in_workspace(scene: &Scene, item: Item, center: DVec3) -> DVec3 {
    let Some((_, size)) = item.bounds(scene) else {
        return center;
    };
    let (lo, hi) = (
        scene.workspace.min + 0.5 * size,
        scene.workspace.max - 0.5 * size,
    );
    let fits = lo.cmple(hi);
    let clamped = DVec3::select(fits, center.clamp(lo.min(hi), hi.max(lo)), center);
    // Divided by an exact integer, so that the result is the double nearest the decimal.
    (clamped * POSITION_STEPS_PER_M).round() / POSITION_STEPS_PER_M
}

/// Dragged positions are whole multiples of 1 / this (m): a tenth of a millimetre, far below
/// what the plan's geometry resolves, and enough that positions print as the decimals they
/// are.
const POSITION_STEPS_PER_M: f64 = 10_000.0;

/// Moves the dragged box under the pointer; returns whether the scene changed.
fn drag_to(scene: &mut Scene, projection: &Projection, drag: &Drag, p: Vec2, snap: bool) -> bool {
    let (origin, dir) = projection.ray(p);
    let Some(hit) = ray_plane(origin, dir, drag.plane_point, drag.plane_normal) else {
        return false;
    };
    let Some((old, _)) = drag.item.bounds(scene) else {
        return false;
    };
    let target = (hit + drag.offset).as_dvec3();
    let mut new = if drag.vertical_only {
        DVec3::new(old.x, old.y, target.z)
    } else if drag.plane_normal == Vec3::Z {
        DVec3::new(target.x, target.y, old.z)
    } else {
        target
    };
    if snap {
        let moved = (new - old).abs().cmpgt(DVec3::splat(1e-12));
        let snapped = (new / GRID_M).round() * GRID_M;
        new = DVec3::select(moved, snapped, old);
    }
    new = kept_in_workspace(scene, drag.item, new);
    if (new - old).length_squared() < 1e-18 {
        return false;
    }
    drag.item.set_center(scene, new);
    true
}
