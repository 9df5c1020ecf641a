//! The solve panel: model, solver and limits; Solve and Cancel; live progress; the stats and
//! the verifier's verdict of the last solve; and why there is no plan, when there is none.

use eframe::egui::{self, Color32, RichText};
use pickmilp::{Model, Plan, SolveStatus, SolverKind};

use crate::solve::job::{self, SolveSettings, MAX_TIME_LIMIT_SECS};
use crate::solve::runner::RunningSolve;

/// What the user asked for in the panel this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolveActions {
    /// Solve was pressed.
    pub solve: bool,
    /// Cancel was pressed.
    pub cancel: bool,
}

/// Backends this build offers.
pub fn available_solvers() -> Vec<SolverKind> {
    [
        SolverKind::Highs,
        SolverKind::HighsWasm,
        SolverKind::Microlp,
    ]
    .into_iter()
    .filter(|s| job::solver_available(*s))
    .collect()
}

/// The model choices: the paper's three in this project's reading, and the Hard models with
/// their own equations as printed (the Baseline has none of its own that we read differently).
const MODELS: [(Model, bool, &str); 5] = [
    (Model::Baseline, false, "Baseline"),
    (Model::Hard, false, "Hard"),
    (Model::HardSoft, false, "Hard+Soft"),
    (Model::Hard, true, "Hard, Eqs. (31)–(32) as printed"),
    (
        Model::HardSoft,
        true,
        "Hard+Soft, Eqs. (31)–(33) as printed",
    ),
];

fn model_label(settings: &SolveSettings) -> &'static str {
    MODELS
        .iter()
        .find(|(m, p, _)| *m == settings.model && *p == settings.printed_hard)
        .map_or("?", |(_, _, l)| l)
}

/// The settings and the Solve / Cancel buttons.
pub fn solve_settings_ui(
    ui: &mut egui::Ui,
    settings: &mut SolveSettings,
    running: Option<&RunningSolve>,
    scene_valid: bool,
) -> SolveActions {
    model_and_solver_ui(ui, settings);
    limits_ui(ui, settings);
    let actions = buttons_ui(ui, running.is_none(), scene_valid);
    if let Some(run) = running {
        progress_ui(ui, run);
    }
    actions
}

/// The model and the backend.
fn model_and_solver_ui(ui: &mut egui::Ui, settings: &mut SolveSettings) {
    egui::ComboBox::from_label("Model")
        .selected_text(model_label(settings))
        .show_ui(ui, |ui| {
            for (model, printed_hard, label) in MODELS {
                let selected = settings.model == model && settings.printed_hard == printed_hard;
                if ui.selectable_label(selected, label).clicked() {
                    settings.model = model;
                    settings.printed_hard = printed_hard;
                }
            }
        });
    egui::ComboBox::from_label("Solver")
        .selected_text(settings.solver.name())
        .show_ui(ui, |ui| {
            for s in available_solvers() {
                ui.selectable_value(&mut settings.solver, s, s.name());
            }
        });
}

/// The time limit and the fast exact mode.
fn limits_ui(ui: &mut egui::Ui, settings: &mut SolveSettings) {
    ui.horizontal(|ui| {
        let l = ui.label("Time limit");
        ui.add(
            egui::DragValue::new(&mut settings.time_limit_secs)
                .range(0.5..=MAX_TIME_LIMIT_SECS)
                .speed(0.5)
                .suffix(" s"),
        )
        .labelled_by(l.id);
    });
    ui.add_enabled_ui(!settings.printed_hard, |ui| {
        ui.checkbox(&mut settings.fast, "Fast exact mode")
            .on_hover_text(
                "Tightened bounds, a constructive plan as MIP start and the horizon cut to its \
                 completion; the optimum is the same as without. A table too large for one MILP is \
                 planned window by window instead: a plan at once, better ones as they are found, and \
                 the status says how far from the best it can be. The printed Hard models always solve plain.",
            );
        // What each setting does, said where it is set (a class switches it to see the
        // difference, and should not be surprised by it).
        let what = if settings.fast && !settings.printed_hard {
            "On: the same optimum, sooner. The bounds often let the solver prove it at the root, so the search may show one report, or none."
        } else {
            "Off: the model as built over the whole horizon, as the paper solves it. Slower: within the time limit it may stop with a worse plan than the fast mode proves optimal (the status then gives its gap)."
        };
        ui.label(RichText::new(what).small());
    });
}

/// Solve (when no solve runs and the scene is valid) and Cancel (while one runs).
fn buttons_ui(ui: &mut egui::Ui, idle: bool, scene_valid: bool) -> SolveActions {
    let mut actions = SolveActions::default();
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                idle && scene_valid,
                egui::Button::new(RichText::new("Solve").strong()),
            )
            .on_disabled_hover_text(if scene_valid {
                "A solve is running"
            } else {
                "Fix the scene first"
            })
            .clicked()
        {
            actions.solve = true;
        }
        if ui.add_enabled(!idle, egui::Button::new("Cancel")).clicked() {
            actions.cancel = true;
        }
    });
    actions
}

/// The running solve: its solver and time, and the backend's latest bounds and node count.
fn progress_ui(ui: &mut egui::Ui, run: &RunningSolve) {
    ui.horizontal(|ui| {
        ui.spinner();
        ui.label(format!(
            "{}solving with {}: {:.1} s",
            if run.cancel_requested {
                "cancelling, "
            } else {
                ""
            },
            run.request.settings.solver.name(),
            run.elapsed_secs()
        ));
    });
    if let Some(p) = run.progress {
        let fmt = |v: Option<f64>| v.map_or("–".to_owned(), |v| format!("{v:.4}"));
        ui.label(format!(
            "incumbent {} · bound {}",
            fmt(p.primal_bound),
            fmt(p.dual_bound)
        ));
        if let (Some(pb), Some(db)) = (p.primal_bound, p.dual_bound) {
            let gap = (pb - db).abs() / pb.abs().max(1e-9);
            ui.label(format!("gap {:.1} %", gap * 100.0));
        }
        if let Some(n) = p.nodes {
            ui.label(format!("{n} nodes"));
        }
    }
}

/// Height of the search plot (points).
const SEARCH_PLOT_HEIGHT: f32 = 150.0;
/// Radius of the search plot's markers (points).
const SEARCH_MARKER_RADIUS: f32 = 2.0;
/// The incumbent's colour in the search plot (the timeline's carry orange).
const INCUMBENT_COLOR: Color32 = Color32::from_rgb(235, 150, 40);
/// The bound's colour in the search plot.
const BOUND_COLOR: Color32 = Color32::from_rgb(60, 120, 220);

/// The least span of the search plot's objective axis, as a share of the objective: a gap of
/// 0 % (incumbent and bound equal) is drawn as the two lines on each other, not blown up to
/// fill the plot at a span of 1e-7.
const SEARCH_MIN_SPAN: f64 = 0.02;

/// The objective range the search plot shows at least: the reports' range, widened around its
/// middle to [`SEARCH_MIN_SPAN`] of the objective where it is narrower.
pub fn search_y_range(incumbent: &[[f64; 2]], bound: &[[f64; 2]]) -> (f64, f64) {
    let (lo, hi) = incumbent
        .iter()
        .chain(bound)
        .map(|p| p[1])
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let least = SEARCH_MIN_SPAN * lo.abs().max(hi.abs()).max(1e-9);
    let middle = 0.5 * (lo + hi);
    (lo.min(middle - 0.5 * least), hi.max(middle + 0.5 * least))
}

/// The search as the solver reported it: the incumbent's objective and the proven bound over
/// the seconds of the solve (as `pickmilp bench` writes them to `progress.csv`), and the last
/// gap. Drawn with egui_plot; a report the backend could not make (no incumbent yet, no bound)
/// leaves its point out.
pub fn search_plot_ui(ui: &mut egui::Ui, history: &[pickmilp::solver::Progress]) {
    egui::CollapsingHeader::new("Search")
        .default_open(true)
        .show(ui, |ui| {
            let series = |pick: fn(&pickmilp::solver::Progress) -> Option<f64>| -> Vec<[f64; 2]> {
                history
                    .iter()
                    .filter_map(|p| pick(p).map(|v| [p.seconds, v]))
                    .collect()
            };
            let incumbent = series(|p| p.primal_bound);
            let bound = series(|p| p.dual_bound);
            let last = history.last();
            let gap = last.and_then(|p| {
                let (pb, db) = (p.primal_bound?, p.dual_bound?);
                Some((pb - db).abs() / pb.abs().max(1e-9))
            });
            ui.label(format!(
                "{} report{} over {:.1} s{}",
                history.len(),
                if history.len() == 1 { "" } else { "s" },
                last.map_or(0.0, |p| p.seconds),
                gap.map_or(String::new(), |g| format!(" · gap {:.2} %", g * 100.0))
            ));
            let (y_lo, y_hi) = search_y_range(&incumbent, &bound);
            egui_plot::Plot::new("search plot")
                .height(SEARCH_PLOT_HEIGHT)
                .include_y(y_lo)
                .include_y(y_hi)
                .legend(egui_plot::Legend::default())
                .x_axis_label("s")
                .y_axis_label("objective")
                .allow_scroll(false)
                .show(ui, |plot| {
                    for (name, points, color) in [
                        ("incumbent", incumbent, INCUMBENT_COLOR),
                        ("bound", bound, BOUND_COLOR),
                    ] {
                        // Markers too: a short solve may report once, and a line needs two.
                        plot.points(
                            egui_plot::Points::new(name, points.clone())
                                .color(color)
                                .radius(SEARCH_MARKER_RADIUS),
                        );
                        plot.line(egui_plot::Line::new(name, points).color(color));
                    }
                });
        });
}

/// The colour of a result that belongs to an earlier version of the scene.
pub const STALE_COLOR: Color32 = Color32::from_rgb(200, 120, 0);

/// The outcome of the last solve; `scene_steps` is the horizon of the scene it was solved for
/// (the model's counts say whether they are the whole horizon's).
pub fn plan_summary_ui(ui: &mut egui::Ui, plan: &Plan, stale: bool, scene_steps: usize) {
    verdict_ui(ui, plan, stale);
    stats_ui(ui, plan, scene_steps);
    for v in plan.violations.iter().take(8) {
        ui.colored_label(Color32::RED, format!("- {v}"));
    }
    if !plan.reasons.is_empty() {
        ui.strong("Why there is no plan");
        for r in &plan.reasons {
            ui.colored_label(Color32::from_rgb(180, 30, 30), format!("• {}", r.message));
        }
    }
    if let Some(m) = &plan.message {
        ui.label(format!("note: {m}"));
    }
}

/// The verdict in colour, what solved which model, and the objective of a verified plan.
fn verdict_ui(ui: &mut egui::Ui, plan: &Plan, stale: bool) {
    // A feasible plan with a proven bound says how far from the best it can be.
    let within = plan.stats.mip_gap.filter(|g| g.is_finite()).map(|g| {
        format!(
            "feasible plan, verified: within {} of the best possible",
            pickmilp::solver::gap_percent(g)
        )
    });
    let (text, color) = match (plan.status, plan.verified) {
        (_, true) if stale => (
            "plan of an earlier version of the scene (stale)",
            STALE_COLOR,
        ),
        // "No plan exists" was proven of the scene before the edit, not of this one.
        (_, false) if stale => (
            "result of an earlier version of the scene (stale): press Solve again",
            STALE_COLOR,
        ),
        (SolveStatus::Optimal, true) => ("optimal plan, verified", Color32::from_rgb(0, 140, 60)),
        (_, true) => (
            within
                .as_deref()
                .unwrap_or("feasible plan, verified (not proven optimal)"),
            Color32::from_rgb(0, 120, 160),
        ),
        (s, false) if s.has_solution() => ("the solver's answer FAILED verification", Color32::RED),
        (SolveStatus::Infeasible, false) => ("no plan exists for this scene", Color32::RED),
        (_, false) => ("no plan", Color32::RED),
    };
    ui.colored_label(color, RichText::new(text).strong());
    ui.label(format!(
        "status {} · {} · {}{}",
        plan.status.name(),
        plan.solver.name(),
        plan.model.name(),
        if plan.printed_hard {
            " (as printed)"
        } else {
            ""
        }
    ));
    if plan.verified {
        if let (Some(done), Some(jt), Some(jd)) = (plan.completion_secs(), plan.j_time, plan.j_dist)
        {
            ui.label(format!(
                "all placed at {done:.2} s · J_time {jt:.4} · J_dist {jd:.4}"
            ));
        }
    }
}

/// The model's size and the solve's statistics.
fn stats_ui(ui: &mut egui::Ui, plan: &Plan, scene_steps: usize) {
    let s = &plan.stats;
    // The fast mode builds the model only up to its first plan's completion: its counts are
    // then those of a shorter model than the Formulation tab's (the whole horizon's).
    // Short, so that the grid keeps the panel's width; the why is in the hover text.
    let horizon = match s.steps_built {
        Some(built) if built < scene_steps => {
            format!("t = 0..{built} of 0..{scene_steps} (cut)")
        }
        Some(built) => format!("t = 0..{built} (whole)"),
        None => "–".to_owned(),
    };
    let opt = |v: Option<u64>| v.map_or("–".to_owned(), |v| v.to_string());
    // Planned window by window: there is no whole model to count.
    let windowed = s.constraints == 0 && s.objective_bound.is_some();
    let size = |n: usize| {
        if windowed {
            "– (window by window)".to_owned()
        } else {
            n.to_string()
        }
    };
    egui::Grid::new("solve stats")
        .num_columns(2)
        .show(ui, |ui| {
            for (k, v) in [
                (
                    "binaries",
                    format!(
                        "{}{}",
                        size(s.binaries),
                        s.binaries_presolved
                            .map_or(String::new(), |b| format!(" ({b} after presolve)"))
                    ),
                ),
                ("continuous", size(s.continuous)),
                ("rows", size(s.constraints)),
                ("model built", horizon.clone()),
                ("nodes", opt(s.nodes)),
                ("LP iterations", opt(s.lp_iterations)),
                ("seconds", format!("{:.2}", s.seconds)),
                (
                    "first plan after",
                    s.first_plan_seconds
                        .map_or("–".to_owned(), |t| format!("{t:.2} s")),
                ),
                (
                    "MIP gap",
                    s.mip_gap
                        .map_or("–".to_owned(), |g| format!("{:.2} %", g * 100.0)),
                ),
                (
                    "lower bound",
                    s.objective_bound
                        .map_or("–".to_owned(), |b| format!("{b:.6}")),
                ),
            ] {
                ui.label(k);
                let value = ui.label(v);
                if k == "model built" {
                    value.on_hover_text(
                        "The steps the solved model was built over. \"cut\": the fast mode cut the horizon at its first plan's completion, so these counts are of a shorter model than the Formulation tab's (which counts the whole horizon); the optimum is the same.",
                    );
                }
                ui.end_row();
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_gap_is_drawn_flat_not_blown_up() {
        // Incumbent and bound equal to 1e-7: the axis spans 2 % of the objective.
        let (lo, hi) = search_y_range(&[[0.0, 0.5]], &[[0.0, 0.5 - 1e-7]]);
        assert!((hi - lo - 0.01).abs() < 1e-9, "{lo}..{hi}");
        assert!(lo < 0.5 - 1e-7 && 0.5 < hi);
        // A wide range is kept as it is.
        assert_eq!(search_y_range(&[[0.0, 0.9]], &[[0.0, 0.1]]), (0.1, 0.9));
        assert_eq!(search_y_range(&[], &[]), (0.0, 1.0));
    }
}
