//! The scene panel: the list of boxes, add / duplicate / delete, and the inspector with the
//! numeric fields of the selected box and of the planning settings.

use eframe::egui::{self, Color32, DragValue, RichText};
use glam::DVec3;
use pickmilp::{Scene, SceneError};

use crate::document::{self, Item, NewItem};

/// Drag speed of length fields (m per point dragged).
const LENGTH_SPEED_M: f64 = 0.002;

/// Three labelled fields for a vector; each is named "<label> x" etc. for screen readers and
/// tests. Returns whether a value changed.
pub fn vec3_ui(ui: &mut egui::Ui, label: &str, value: &mut DVec3, speed: f64, unit: &str) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            ui.label(RichText::new(*name).weak());
            let accessible = format!("{label} {name}");
            let response = ui.add(
                DragValue::new(&mut value[axis])
                    .speed(speed)
                    .max_decimals(4)
                    .suffix(unit),
            );
            response.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::SpinButton, true, accessible.clone())
            });
            changed |= response.changed();
        }
    });
    changed
}

/// The list of boxes with add, duplicate and delete.
pub fn scene_list_ui(
    ui: &mut egui::Ui,
    scene: &mut Scene,
    selection: &mut Option<Item>,
    problem: Option<Item>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Add");
        for (label, kind) in [
            ("+ Delivery", NewItem::Delivery),
            ("+ Obstacle", NewItem::Obstacle),
            ("+ Buffer", NewItem::Buffer),
            ("+ Gripper", NewItem::Gripper),
        ] {
            if ui.button(label).clicked() {
                *selection = Some(document::add(scene, kind));
            }
        }
    });
    ui.horizontal(|ui| {
        let has = selection.is_some_and(|s| s.exists(scene));
        if ui
            .add_enabled(has, egui::Button::new("Duplicate"))
            .clicked()
        {
            if let Some(s) = *selection {
                *selection = document::duplicate(scene, s);
            }
        }
        if ui
            .add_enabled(has, egui::Button::new("Delete"))
            .on_hover_text("Del")
            .clicked()
        {
            if let Some(s) = selection.take() {
                document::delete(scene, s);
            }
        }
    });
    for item in Item::all(scene) {
        if matches!(item, Item::Target(_)) {
            continue;
        }
        let mut text = RichText::new(format!("{} · {}", item.name(scene), item.kind_label()));
        if problem == Some(item)
            || (problem.is_some_and(
                |p| matches!((p, item), (Item::Target(a), Item::Delivery(b)) if a == b),
            ))
        {
            text = text.color(Color32::RED);
        }
        let selected = *selection == Some(item)
            || matches!((*selection, item), (Some(Item::Target(a)), Item::Delivery(b)) if a == b);
        if ui.selectable_label(selected, text).clicked() {
            *selection = Some(item);
        }
    }
}

/// The inspector of the selected box. Returns whether the scene changed.
pub fn inspector_ui(
    ui: &mut egui::Ui,
    scene: &mut Scene,
    selection: Option<Item>,
    error: Option<&SceneError>,
) -> bool {
    let mut changed = false;
    let Some(item) = selection.filter(|s| s.exists(scene)) else {
        ui.label(RichText::new("Click a box to edit it.").weak());
        return false;
    };
    ui.strong(format!("{} ({})", item.name(scene), item.kind_label()));
    let name_row = |ui: &mut egui::Ui, name: &mut String| {
        ui.horizontal(|ui| {
            let label = ui.label("name");
            ui.text_edit_singleline(name)
                .labelled_by(label.id)
                .changed()
        })
        .inner
    };
    match item {
        Item::Gripper(i) => {
            let e = &mut scene.end_effectors[i];
            changed |= name_row(ui, &mut e.name);
            changed |= vec3_ui(ui, "start", &mut e.start, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "size", &mut e.size, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "max speed", &mut e.max_speed, 0.005, " m/s");
        }
        Item::Delivery(j) | Item::Target(j) => {
            let d = &mut scene.deliveries[j];
            changed |= name_row(ui, &mut d.name);
            changed |= vec3_ui(ui, "start", &mut d.start, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "target", &mut d.target, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "size", &mut d.size, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "margin", &mut d.margin, 0.001, " m");
        }
        Item::Obstacle(k) => {
            let o = &mut scene.obstacles[k];
            changed |= name_row(ui, &mut o.name);
            changed |= vec3_ui(ui, "center", &mut o.center, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "size", &mut o.size, LENGTH_SPEED_M, " m");
        }
        Item::Buffer(k) => {
            let o = &mut scene.buffers[k];
            changed |= name_row(ui, &mut o.name);
            changed |= vec3_ui(ui, "center", &mut o.center, LENGTH_SPEED_M, " m");
            changed |= vec3_ui(ui, "size", &mut o.size, LENGTH_SPEED_M, " m");
            ui.label(
                RichText::new("A delivery whose footprint fits may be set down here, on the zone's floor, and picked again.")
                    .small()
                    .weak(),
            );
        }
    }
    if let Some(e) = error.filter(|e| Item::from_field(&e.field).is_some_and(|p| same_box(p, item)))
    {
        ui.colored_label(Color32::RED, format!("Problem: {}: {}", e.field, e.message));
    }
    changed
}

fn same_box(a: Item, b: Item) -> bool {
    match (a, b) {
        (Item::Delivery(x) | Item::Target(x), Item::Delivery(y) | Item::Target(y)) => x == y,
        _ => a == b,
    }
}

/// The planning settings and the workspace. Returns whether the scene changed.
pub fn planning_ui(ui: &mut egui::Ui, scene: &mut Scene) -> bool {
    let mut changed = false;
    let p = &mut scene.planning;
    egui::Grid::new("planning").num_columns(2).show(ui, |ui| {
        let l = ui.label("steps N");
        changed |= ui
            .add(DragValue::new(&mut p.steps).range(1..=pickmilp::scene::MAX_STEPS))
            .labelled_by(l.id)
            .changed();
        ui.end_row();
        let l = ui.label("Δt");
        changed |= ui
            .add(
                DragValue::new(&mut p.dt)
                    .speed(0.01)
                    .range(0.01..=10.0)
                    .suffix(" s"),
            )
            .labelled_by(l.id)
            .changed();
        ui.end_row();
        let l = ui.label("α (distance weight)");
        changed |= ui
            .add(DragValue::new(&mut p.alpha).speed(0.01).range(0.0..=100.0))
            .labelled_by(l.id)
            .changed();
        ui.end_row();
        let l = ui.label("grasps per delivery");
        changed |= ui
            .add(DragValue::new(&mut p.max_grasps).range(1..=pickmilp::scene::MAX_GRASPS))
            .labelled_by(l.id)
            .on_hover_text("With buffer zones: how often one delivery may be picked up (a set-down in a zone, then the target).")
            .changed();
        ui.end_row();
    });
    changed |= vec3_ui(
        ui,
        "workspace min",
        &mut scene.workspace.min,
        LENGTH_SPEED_M,
        " m",
    );
    changed |= vec3_ui(
        ui,
        "workspace max",
        &mut scene.workspace.max,
        LENGTH_SPEED_M,
        " m",
    );
    changed
}
