//! A comparison of the models as data: which models, with which settings, and what each
//! solve gave. The app runs it (`app::compare`); the Compare tab draws it.

use pickmilp::formulation;
use pickmilp::{Model, Plan, Scene};

use super::job::SolveSettings;

/// One model of a comparison and, once its solve ended, what it gave.
#[derive(Clone, Debug)]
pub struct CompareEntry {
    /// How it is solved.
    pub settings: SolveSettings,
    /// The outcome as the core returned it (a refused plan keeps its steps here, for the
    /// rejected-plan mode only), or why the solve did not end with one.
    pub outcome: Option<Result<Plan, String>>,
    /// Binaries of the model over the scene's whole horizon, as the paper counts them and the
    /// Formulation tab shows them: the same horizon for every model, where a solve in the fast
    /// mode builds each model only up to its first plan's completion. `None` for a scene
    /// past [`COUNTED_MAX_COLUMNS`].
    pub whole_binaries: Option<usize>,
    /// The solve's progress reports (incumbent and bound over time), for the overlaid search
    /// curves.
    pub search: Vec<pickmilp::solver::Progress>,
}

pub use super::job::COUNTED_MAX_COLUMNS;

impl CompareEntry {
    /// The model's name in the table, e.g. `Hard (as printed)`.
    pub fn label(&self) -> String {
        model_label(self.settings.model, self.settings.printed_hard)
    }

    /// The outcome's plan if the verifier accepted it.
    pub fn verified_plan(&self) -> Option<&Plan> {
        match &self.outcome {
            Some(Ok(plan)) if plan.verified => Some(plan),
            _ => None,
        }
    }
}

/// The table's name of a model.
pub fn model_label(model: Model, printed: bool) -> String {
    let name = match model {
        Model::Baseline => "Baseline",
        Model::Hard => "Hard",
        Model::HardSoft => "Hard+Soft",
    };
    if printed && model != Model::Baseline {
        format!("{name} (as printed)")
    } else {
        name.to_string()
    }
}

/// A comparison of the models on one scene.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The scene compared (an edit makes the comparison stale, as it does a plan).
    pub scene: Scene,
    /// The models, in the order they are solved.
    pub entries: Vec<CompareEntry>,
    /// The entry being solved.
    pub running: Option<usize>,
    /// Whether the user cancelled it (the entries not solved stay empty).
    pub cancelled: bool,
}

impl Comparison {
    /// The models to compare with `base`'s solver, fast mode and time limit: the three
    /// models as this project builds them, then, if `printed`, the Hard models as printed.
    pub fn new(scene: Scene, base: &SolveSettings, printed: bool) -> Comparison {
        let mut kinds = vec![
            (Model::Baseline, false),
            (Model::Hard, false),
            (Model::HardSoft, false),
        ];
        if printed {
            kinds.extend([(Model::Hard, true), (Model::HardSoft, true)]);
        }
        let entries = kinds
            .into_iter()
            .map(|(model, printed_hard)| {
                let settings = SolveSettings {
                    model,
                    printed_hard,
                    report_presolved_size: true,
                    report_root_bound: true,
                    ..base.clone()
                };
                let whole_binaries = (formulation::estimated_columns(&scene)
                    <= COUNTED_MAX_COLUMNS)
                    .then(|| formulation::build(&scene, settings.model_options()).ok())
                    .flatten()
                    .map(|f| f.milp.binaries());
                CompareEntry {
                    settings,
                    outcome: None,
                    whole_binaries,
                    search: Vec::new(),
                }
            })
            .collect();
        Comparison {
            scene,
            entries,
            running: None,
            cancelled: false,
        }
    }

    /// Whether every entry has its outcome, or the comparison was cancelled.
    pub fn is_done(&self) -> bool {
        self.running.is_none()
            && (self.cancelled || self.entries.iter().all(|e| e.outcome.is_some()))
    }

    /// The table as rows of cells, a header first: what the Compare tab shows, for a slide or
    /// a spreadsheet ([`Comparison::to_markdown`], [`Comparison::to_csv`]).
    pub fn table(&self) -> Vec<Vec<String>> {
        let opt = |v: Option<String>| v.unwrap_or_default();
        let mut rows = vec![TABLE_HEADER.iter().map(|h| h.to_string()).collect()];
        for e in &self.entries {
            let mut row = vec![e.label()];
            match &e.outcome {
                Some(Ok(p)) => {
                    let s = &p.stats;
                    let verdict = match (p.verified, p.status.has_solution()) {
                        (true, _) => format!("verified, {}", p.status.name()),
                        (false, true) => "refused by the verifier".to_owned(),
                        (false, false) => p.status.name().to_owned(),
                    };
                    row.extend([
                        verdict,
                        format!("{:.3}", s.seconds),
                        opt(p.j_time.map(|v| format!("{v:.4}"))),
                        opt(s.root_lp_bound.map(|v| format!("{v:.4}"))),
                        opt(root_gap(p).map(|g| format!("{:.1} %", 100.0 * g))),
                        opt(e.whole_binaries.map(|b| b.to_string())),
                        s.binaries.to_string(),
                        opt(s.binaries_presolved.map(|b| b.to_string())),
                        s.constraints.to_string(),
                        opt(s.nodes.map(|n| n.to_string())),
                        opt(s.lp_iterations.map(|n| n.to_string())),
                        opt(p.j_dist.map(|v| format!("{v:.4}"))),
                        opt(p.j_route.map(|v| format!("{v:.4}"))),
                    ]);
                }
                Some(Err(why)) => row.push(format!("did not run: {why}")),
                None => row.push("not solved".to_owned()),
            }
            row.resize(TABLE_HEADER.len(), String::new());
            rows.push(row);
        }
        rows
    }

    /// [`Comparison::table`] as a Markdown table, with the scene's name above it.
    pub fn to_markdown(&self) -> String {
        let rows = self.table();
        let line = |cells: &[String]| {
            let cells: Vec<String> = cells
                .iter()
                .map(|c| c.replace('|', "\\|").replace('\n', " "))
                .collect();
            format!("| {} |\n", cells.join(" | "))
        };
        let mut md = format!("Models compared on the scene \"{}\"\n\n", self.scene.name);
        md += &line(&rows[0]);
        md += &format!("|{}\n", "---|".repeat(rows[0].len()));
        for row in &rows[1..] {
            md += &line(row);
        }
        md
    }

    /// [`Comparison::table`] as CSV (RFC 4180: cells with a comma, a quote or a line break
    /// quoted, quotes doubled).
    pub fn to_csv(&self) -> String {
        let quoted = |cell: &String| {
            if cell.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", cell.replace('"', "\"\""))
            } else {
                cell.clone()
            }
        };
        self.table()
            .iter()
            .map(|row| row.iter().map(quoted).collect::<Vec<_>>().join(",") + "\n")
            .collect()
    }
}

/// The root gap of a verified, proven optimum: how far below it the model's LP relaxation's
/// bound lies, relative to it.
pub fn root_gap(plan: &Plan) -> Option<f64> {
    let (optimum, bound) = (plan.objective?, plan.stats.root_lp_bound?);
    (plan.verified && plan.status == pickmilp::SolveStatus::Optimal && optimum.abs() > 0.0)
        .then(|| (optimum - bound) / optimum.abs())
}

/// The columns of [`Comparison::table`], as the Compare tab names them.
pub const TABLE_HEADER: [&str; 14] = [
    "model",
    "verdict",
    "time (s)",
    "J_time",
    "LP bound",
    "root gap",
    "binaries",
    "binaries solved",
    "binaries presolved",
    "rows solved",
    "nodes",
    "LP iterations",
    "J_dist",
    "J_route",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_exports_as_markdown_and_csv_with_every_row_complete() {
        let scene = pickmilp::scene::presets::default_scene();
        let mut c = Comparison::new(scene, &SolveSettings::default(), false);
        c.entries[1].outcome = Some(Err("a reason, with a comma".into()));
        let md = c.to_markdown();
        let table: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
        // Header, rule and one row per model, each with the header's cells.
        assert_eq!(table.len(), 2 + c.entries.len(), "{md}");
        let cells = table[0].matches('|').count();
        assert!(
            table.iter().all(|l| l.matches('|').count() == cells),
            "{md}"
        );
        assert!(
            md.contains("| Hard | did not run: a reason, with a comma |"),
            "{md}"
        );
        let csv = c.to_csv();
        assert_eq!(csv.lines().count(), 1 + c.entries.len());
        assert!(
            csv.contains("Hard,\"did not run: a reason, with a comma\""),
            "{csv}"
        );
        assert!(csv.starts_with("model,verdict,time (s),J_time,LP bound,root gap,binaries"));
    }
}
