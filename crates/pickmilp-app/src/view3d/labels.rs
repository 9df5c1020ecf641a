//! What egui paints over the wgpu drawing: the plan's paths, the names above the boxes, the
//! validator's message at the box it is about, the legend and the mouse hint.
//!
//! Text and thin strokes are egui's job (crisp, in the UI's font); they are placed with the
//! same [`Projection`] as the triangles, so a label sits on its box.

use eframe::egui::{self, Color32};
use glam::DVec3;
use pickmilp::Scene;

use super::camera::Projection;
use super::geometry::{palette, with_alpha};
use super::{delivery_color, drawn_bounds, gripper_color, Overlay};
use crate::document::Item;

/// The plan's paths ([`Overlay::paths`]) over the compared models' ones, a dot at each step
/// of a gripper's.
pub(super) fn draw_paths(painter: &egui::Painter, projection: &Projection, overlay: &Overlay<'_>) {
    for path in overlay.compared_paths.iter().chain(&overlay.paths) {
        let points: Vec<egui::Pos2> = path
            .points
            .iter()
            .filter_map(|p| projection.to_screen(p.as_vec3()))
            .map(|(s, _)| egui::pos2(s.x, s.y))
            .collect();
        painter.add(egui::Shape::line(
            points.clone(),
            egui::Stroke::new(path.width, path.color),
        ));
        if path.dots {
            for p in points {
                painter.circle_filled(p, 2.5, path.color);
            }
        }
    }
}

/// The name of each box (a target as its delivery's name with a prime), the world point
/// above it where the label goes (where the playhead puts the box) and its colour: a
/// gripper's or a delivery's own (its path's), the others' [`LABEL_COLOR`].
pub(super) fn label_anchors(scene: &Scene, overlay: &Overlay<'_>) -> Vec<(String, DVec3, Color32)> {
    let mut out = Vec::new();
    for item in Item::all(scene) {
        let Some((center, size)) = drawn_bounds(item, scene, overlay.frame.as_ref()) else {
            continue;
        };
        let top = center + DVec3::new(0.0, 0.0, size.z * 0.5 + 0.01);
        let text = match item {
            Item::Target(j) => format!("{}'", scene.deliveries[j].name),
            _ => item.name(scene),
        };
        let color = match item {
            Item::Gripper(i) => gripper_color(i),
            Item::Delivery(j) | Item::Target(j) => delivery_color(j),
            _ => LABEL_COLOR,
        };
        out.push((text, top, color));
    }
    out
}

/// The name above each box ([`label_anchors`]).
pub(super) fn draw_labels(
    painter: &egui::Painter,
    projection: &Projection,
    scene: &Scene,
    overlay: &Overlay<'_>,
) {
    for (text, top, color) in label_anchors(scene, overlay) {
        let Some((s, _)) = projection.to_screen(top.as_vec3()) else {
            continue;
        };
        painter.text(
            egui::pos2(s.x, s.y),
            egui::Align2::CENTER_BOTTOM,
            text,
            egui::FontId::proportional(13.0),
            color,
        );
    }
}

/// The labels' colour.
pub(super) const LABEL_COLOR: Color32 = Color32::from_rgb(20, 20, 30);

/// The validator's message in a red bubble beside the top of the box it is about.
pub(super) fn draw_problem(
    painter: &egui::Painter,
    projection: &Projection,
    scene: &Scene,
    overlay: &Overlay<'_>,
) {
    let Some((item, message)) = &overlay.problem else {
        return;
    };
    let Some((center, size)) = item.bounds(scene) else {
        return;
    };
    let top = (center + DVec3::new(0.0, 0.0, size.z * 0.5)).as_vec3();
    let Some((s, _)) = projection.to_screen(top) else {
        return;
    };
    let galley = painter.layout(
        message.clone(),
        egui::FontId::proportional(14.0),
        Color32::WHITE,
        280.0,
    );
    let pos = egui::pos2(s.x + 12.0, s.y - 30.0);
    let bg = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
    painter.rect_filled(bg, 4.0, Color32::from_rgb(180, 20, 20));
    painter.galley(pos, galley, Color32::WHITE);
}

/// What the colours mean, in the view's bottom left corner.
pub(super) fn draw_legend(painter: &egui::Painter, rect: egui::Rect) {
    let entries = [
        ("gripper", palette::GRIPPER),
        ("delivery", palette::DELIVERY),
        ("target (ghost, A')", with_alpha(palette::DELIVERY, 0.5)),
        ("obstacle", palette::OBSTACLE),
        ("buffer zone (hatched)", palette::BUFFER),
        ("region beyond x / y / z faces", palette::REGION_AXES[0]),
        ("problem", palette::PROBLEM),
    ];
    let mut pos = egui::pos2(
        rect.min.x + 8.0,
        rect.max.y - 8.0 - 16.0 * entries.len() as f32,
    );
    for (name, c) in entries {
        let color = Color32::from_rgba_unmultiplied(
            (c[0] * 255.0) as u8,
            (c[1] * 255.0) as u8,
            (c[2] * 255.0) as u8,
            (c[3].max(0.5) * 255.0) as u8,
        );
        painter.rect_filled(
            egui::Rect::from_min_size(pos, egui::vec2(12.0, 12.0)),
            2.0,
            color,
        );
        painter.text(
            pos + egui::vec2(16.0, 6.0),
            egui::Align2::LEFT_CENTER,
            name,
            egui::FontId::proportional(12.0),
            Color32::from_rgb(40, 40, 50),
        );
        pos.y += 16.0;
    }
}

/// How to use the mouse, in the view's top right corner.
pub(super) fn draw_hint(painter: &egui::Painter, rect: egui::Rect) {
    painter.text(
        rect.right_top() + egui::vec2(-8.0, 8.0),
        egui::Align2::RIGHT_TOP,
        "drag a box to move it (Shift: up/down) · drag elsewhere to orbit · right-drag to pan · scroll to zoom",
        egui::FontId::proportional(12.0),
        Color32::from_rgb(90, 90, 100),
    );
}
