//! The rejected-plan mode's panels: the banner that says what is on screen, and the
//! verifier's reasons, each a link to its step.

use eframe::egui::{self, Color32, RichText};
use pickmilp::verify::PlanViolation;

/// The banner over a rejected plan: it must never be mistaken for a plan.
pub const REJECTED_BANNER: &str =
    "REJECTED PLAN: the verifier refused it. Shown for inspection only; it is not a plan, is never exported and is not handed out by the JS API.";

/// The red of the rejected-plan mode.
const REJECTED_RED: Color32 = Color32::from_rgb(200, 20, 20);

/// Most reasons listed (the verifier reports at most 50).
const MAX_LISTED: usize = 50;

/// The banner, on a red strip across the panel.
pub fn rejected_banner_ui(ui: &mut egui::Ui) {
    egui::Frame::new()
        .fill(REJECTED_RED)
        .inner_margin(egui::Margin::symmetric(8, 4))
        .show(ui, |ui| {
            ui.label(
                RichText::new(REJECTED_BANNER)
                    .color(Color32::WHITE)
                    .strong(),
            );
        });
}

/// The verifier's reasons; the one at `step` in bold. Returns the step of a reason clicked.
pub fn violations_ui(
    ui: &mut egui::Ui,
    violations: &[PlanViolation],
    step: Option<usize>,
) -> Option<usize> {
    let mut go_to = None;
    ui.label(RichText::new(format!(
        "Why the verifier refused it ({} violation{}; click one to go to its step):",
        violations.len(),
        if violations.len() == 1 { "" } else { "s" }
    )));
    for v in violations.iter().take(MAX_LISTED) {
        let mut text = RichText::new(format!("• {v}")).color(REJECTED_RED);
        if v.t.is_some() && v.t == step {
            text = text.strong();
        }
        match v.t {
            Some(t) => {
                if ui.link(text).clicked() {
                    go_to = Some(t);
                }
            }
            None => {
                ui.label(text);
            }
        }
    }
    go_to
}
