//! The Compare tab: the three models (and the printed Hard models) solved one after another,
//! their sizes, search effort, times and objectives side by side, as a table and as bars.

use eframe::egui::{self, Color32, RichText};
use pickmilp::Plan;

use crate::solve::compare::{root_gap, CompareEntry, Comparison, TABLE_HEADER};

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
    /// Copy the table as Markdown (for slides and notes).
    pub copy_markdown: bool,
    /// Save the table as CSV.
    pub save_csv: bool,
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
    ui.label("The paper's claim: Hard and Hard+Soft need fewer binaries than the Baseline and find the same optimum sooner. Each model is solved in turn with the Plan tab's solver, fast mode and time limit; the table says what this scene shows.");
    ui.label(RichText::new("\"binaries\" counts each model over the scene's whole horizon, as the paper and the Formulation tab do; \"binaries solved\" counts the model the solve built, which the fast mode cuts at its first plan's completion (a different length for each model).").small());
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
    if c.is_done() {
        ui.horizontal(|ui| {
            actions.copy_markdown = ui
                .button("Copy table (Markdown)")
                .on_hover_text("For slides and notes: the table below, one row per model")
                .clicked();
            actions.save_csv = ui.button("Save table (CSV)…").clicked();
        });
    }
    table_ui(ui, c, shown, &mut actions);
    bars_ui(ui, c);
    search_curves_ui(ui, c);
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
                // What the claim is about first, so that it is in view in a narrow panel: the
                // exported table's columns, with the play button's beside the verdict.
                let titles = TABLE_HEADER[..2]
                    .iter()
                    .chain(&[""])
                    .chain(&TABLE_HEADER[2..]);
                for title in titles {
                    ui.strong(*title);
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
    ui.label(format!("{:.2}", s.seconds));
    ui.label(float(plan.j_time, 3));
    ui.label(float(s.root_lp_bound, 4))
        .on_hover_text("The optimum of the model's LP relaxation as built over the whole horizon: every column continuous, no cut, no presolve. The search starts from it.");
    ui.label(root_gap(plan).map_or("–".to_owned(), |g| format!("{:.1} %", 100.0 * g)))
        .on_hover_text("(optimum − LP bound) / optimum, for a proven optimum: how much of the way branch and bound has to close. A tighter formulation has a smaller root gap.");
    ui.label(cell(e.whole_binaries));
    ui.label(s.binaries.to_string());
    ui.label(cell(s.binaries_presolved));
    ui.label(s.constraints.to_string());
    ui.label(cell(s.nodes));
    ui.label(cell(s.lp_iterations));
    ui.label(float(plan.j_dist, 4));
    ui.label(float(plan.j_route, 3));
}

/// The search of every model on one plot: the incumbent (solid) and the bound (thin) against
/// the logarithm of time, each model in its colour, so that a class sees which formulation
/// closes its gap first.
fn search_curves_ui(ui: &mut egui::Ui, c: &Comparison) {
    let searched: Vec<(usize, &CompareEntry)> = c
        .entries
        .iter()
        .enumerate()
        .filter(|(_, e)| !e.search.is_empty())
        .collect();
    if searched.is_empty() {
        return;
    }
    ui.label(
        RichText::new("search: incumbent (thick) and bound (thin) against time, log axis").small(),
    );
    egui_plot::Plot::new("compare search")
        .height(BAR_CHART_HEIGHT * 1.5)
        .allow_scroll(false)
        .legend(egui_plot::Legend::default())
        .x_axis_label("s (log)")
        .x_axis_formatter(|mark, _| log_seconds_label(mark.value))
        .show(ui, |plot| {
            for (i, e) in searched {
                let at = |pick: fn(&pickmilp::solver::Progress) -> Option<f64>| -> Vec<[f64; 2]> {
                    e.search
                        .iter()
                        .filter_map(|p| {
                            pick(p).map(|v| [p.seconds.max(SEARCH_FROM_SECS).log10(), v])
                        })
                        .collect()
                };
                let name = e.label();
                plot.line(
                    egui_plot::Line::new(name.clone(), at(|p| p.primal_bound))
                        .color(model_color(i))
                        .width(2.5),
                );
                plot.line(
                    egui_plot::Line::new(name, at(|p| p.dual_bound))
                        .color(model_color(i))
                        .width(1.0),
                );
            }
        });
}

/// The earliest time the search curves show (s): the log axis starts there.
const SEARCH_FROM_SECS: f64 = 1e-3;

/// A mark of the log time axis (its value is log10 of seconds) as seconds.
fn log_seconds_label(log10_secs: f64) -> String {
    let secs = 10f64.powf(log10_secs);
    if secs >= 1.0 {
        format!("{secs:.0}")
    } else {
        let decimals = (-secs.log10().floor()).max(0.0) as usize;
        format!("{secs:.decimals$}")
    }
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
            "binaries over the whole horizon",
            (|e: &CompareEntry, _: &Plan| e.whole_binaries.map_or(0.0, |b| b as f64))
                as fn(&CompareEntry, &Plan) -> f64,
        ),
        ("time (s)", |_: &CompareEntry, p: &Plan| p.stats.seconds),
    ] {
        ui.label(RichText::new(title).small());
        let bars: Vec<egui_plot::Bar> = solved
            .iter()
            .map(|&(i, e, plan)| {
                egui_plot::Bar::new(i as f64, value(e, plan))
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
