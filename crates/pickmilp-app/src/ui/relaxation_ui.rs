//! The LP relaxation's banner over the 3D view: what is drawn there is not a plan.

use eframe::egui::{self, Color32, RichText};
use pickmilp::pipeline::relaxation::Relaxation;

/// The banner's colour: neither the plan's nor the rejected plan's.
const RELAXATION_BLUE: Color32 = Color32::from_rgb(40, 80, 160);

/// What the banner says of `relaxation`.
pub fn relaxation_banner_text(relaxation: &Relaxation) -> String {
    format!(
        "LP RELAXATION of {}{}: every binary in [0, 1], bound {:.4}. Not a plan: fractional positions and grasps; the regions of the selected box shaded by their value.",
        relaxation.model.name(),
        if relaxation.printed_hard {
            " (as printed)"
        } else {
            ""
        },
        relaxation.objective
    )
}

/// The banner, on a blue strip across the panel.
pub fn relaxation_banner_ui(ui: &mut egui::Ui, relaxation: &Relaxation) {
    egui::Frame::new()
        .fill(RELAXATION_BLUE)
        .inner_margin(egui::Margin::symmetric(8, 4))
        .show(ui, |ui| {
            ui.label(
                RichText::new(relaxation_banner_text(relaxation))
                    .color(Color32::WHITE)
                    .strong(),
            );
        });
}
