//! The Compare tab: the three models (and the printed Hard models) solved one after another,
//! their sizes, search effort, times and objectives side by side, as a table and as bars.

use eframe::egui::{self, Color32, RichText};
use pickmilp::Plan;

use crate::solve::compare::{CompareEntry, Comparison};

/// One colour per model of a comparison, in its order (table swatch, bars, paths in 3D).
pub const MODEL_COLORS: [Color32; 5] = [
    Color32::from_rgb(120, 120, 120),
    Color32::from_rgb(31, 119, 180),
    Color32::from_rgb(44, 160, 44),
    Color32::from_rgb(214, 39, 40),
    Color32::from_rgb(148, 103, 189),
];

/// The colour of entry `i`.
pub fn model_color(i: usize) -> Color32 {
    MODEL_COLORS[i % MODEL_COLORS.len()]
}

/// Height of each bar chart (points).
const BAR_CHART_HEIGHT: f32 = 110.0;

/// What the user asked for in the tab.
#[derive(Clone, Copy, Debug, Default)]
pub struct CompareActions {
    /// "Compare the models" was pressed.
    pub start: bool,
    /// Cancel was pressed.
    pub cancel: bool,
    /// Play this entry's plan.
    pub show: Option<usize>,
    /// Inspect this entry's refused plan.
    pub inspect: Option<usize>,
}

/// The tab. `busy`: a solve of the Plan tab runs; `valid`: the scene can be solved; `shown`:
/// the plan on screen (its row is marked).
pub fn compare_ui(
    ui: &mut egui::Ui,
    comparison: Option<&Comparison>,
    printed: &mut bool,
    busy: bool,
    valid: bool,
    shown: Option<&Plan>,
) -> CompareActions {
    let mut actions = CompareActions::default();
    ui.label("The paper's argument: Hard and Hard+Soft need fewer binaries than the Baseline and find the same optimum sooner. Each model is solved in turn with the Plan tab's solver, fast mode and time limit.");
    ui.checkbox(printed, "also the Hard models as printed (Eqs. 31–33)")
        .on_hover_text("The printed Hard models may return plans the verifier refuses (the preset lift-through shows one)");
    let running = comparison.and_then(|c| c.running);
    ui.horizontal(|ui| {
        if running.is_some() {
            if ui.button("Cancel").clicked() {
                actions.cancel = true;
            }
        } else {
            let button = ui.add_enabled(!busy && valid, egui::Button::new("Compare the models"));
            actions.start = button.clicked();
        }
        if let (Some(c), Some(i)) = (comparison, running) {
            ui.spinner();
            ui.label(format!(
                "solving {} of {}: {}",
                i + 1,
                c.entries.len(),
                c.entries[i].label()
            ));
        }
    });
    let Some(c) = comparison else {
        return actions;
    };
    ui.separator();
    table_ui(ui, c, shown, &mut actions);
    bars_ui(ui, c);
    actions
}

/// An optional count or measure as the table writes it ("–" where the backend cannot say).
fn cell<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "–".to_string(), |x| x.to_string())
}

fn float(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_string(), |x| format!("{x:.digits$}"))
}

/// The table: one row per model.
fn table_ui(ui: &mut egui::Ui, c: &Comparison, shown: Option<&Plan>, actions: &mut CompareActions) {
    egui::ScrollArea::horizontal().show(ui, |ui| {
        egui::Grid::new("compare table")
            .striped(true)
            .show(ui, |ui| {
                for title in [
                    "model",
                    "verified",
                    "",
                    "binaries",
                    "rows",
                    "binaries presolved",
                    "nodes",
                    "LP iterations",
                    "time (s)",
                    "J_time",
                    "J_dist",
                    "J_route",
                ] {
                    ui.strong(title);
                }
                ui.end_row();
                for (i, e) in c.entries.iter().enumerate() {
                    row_ui(ui, i, e, c.running == Some(i), shown, actions);
                    ui.end_row();
                }
            });
    });
}

fn row_ui(
    ui: &mut egui::Ui,
    i: usize,
    e: &CompareEntry,
    running: bool,
    shown: Option<&Plan>,
    actions: &mut CompareActions,
) {
    ui.label(RichText::new(format!("• {}", e.label())).color(model_color(i)));
    let Some(outcome) = &e.outcome else {
        ui.label(if running { "solving…" } else { "–" });
        return;
    };
    let plan = match outcome {
        Ok(plan) => plan,
        Err(why) => {
            ui.colored_label(Color32::RED, why);
            return;
        }
    };
    if plan.verified {
        ui.colored_label(
            Color32::from_rgb(0, 140, 60),
            format!("yes, {}", plan.status.name()),
        );
        let on_screen = shown.is_some_and(|p| p == plan);
        let text = if on_screen { "playing" } else { "play" };
        if ui
            .add_enabled(!on_screen, egui::Button::new(text))
            .clicked()
        {
            actions.show = Some(i);
        }
    } else if plan.status.has_solution() {
        ui.colored_label(Color32::RED, "REFUSED");
        if plan.steps.is_empty() {
            ui.label("");
        } else if ui.button("inspect").clicked() {
            actions.inspect = Some(i);
        }
    } else {
        ui.label(plan.status.name());
        ui.label("");
    }
    let s = &plan.stats;
    ui.label(s.binaries.to_string());
    ui.label(s.constraints.to_string());
    ui.label(cell(s.binaries_presolved));
    ui.label(cell(s.nodes));
    ui.label(cell(s.lp_iterations));
    ui.label(format!("{:.2}", s.seconds));
    ui.label(float(plan.j_time, 3));
    ui.label(float(plan.j_dist, 4));
    ui.label(float(plan.j_route, 3));
}

/// Bars of the binaries as built and of the times, one per model in its colour.
fn bars_ui(ui: &mut egui::Ui, c: &Comparison) {
    let solved: Vec<(usize, &CompareEntry, &Plan)> = c
        .entries
        .iter()
        .enumerate()
        .filter_map(|(i, e)| match &e.outcome {
            Some(Ok(plan)) => Some((i, e, plan)),
            _ => None,
        })
        .collect();
    if solved.is_empty() {
        return;
    }
    for (title, value) in [
        (
            "binaries as built",
            (|p: &Plan| p.stats.binaries as f64) as fn(&Plan) -> f64,
        ),
        ("time (s)", |p: &Plan| p.stats.seconds),
    ] {
        ui.label(RichText::new(title).small());
        let bars: Vec<egui_plot::Bar> = solved
            .iter()
            .map(|&(i, e, plan)| {
                egui_plot::Bar::new(i as f64, value(plan))
                    .name(e.label())
                    .fill(model_color(i))
            })
            .collect();
        egui_plot::Plot::new(format!("compare {title}"))
            .height(BAR_CHART_HEIGHT)
            .allow_scroll(false)
            .allow_drag(false)
            .show_x(false)
            .x_axis_formatter(|_, _| String::new())
            .show(ui, |plot| {
                plot.bar_chart(egui_plot::BarChart::new(title, bars));
            });
    }
}
