//! The rows of `results.csv` and `progress.csv`: one per solve, and one per progress report.
//!
//! One row is one line; its fields are quoted and read by the csv crate (an instance named
//! from a user's file may hold a comma or a quote). The values are formatted here, as they
//! always were (`Display` of each number), so that the rows of earlier runs read the same and
//! merged shards compare byte for byte; an empty field means "the backend cannot say".

use std::collections::HashMap;

/// The columns of `results.csv`, in order.
pub const RESULT_COLUMNS: &[&str] = &[
    "instance",
    "deliveries",
    "steps",
    "model",
    "variant",
    "solver",
    "status",
    "seconds",
    "first_plan_seconds",
    "last_plan_seconds",
    "last_plan_nodes",
    "binaries",
    "binaries_presolved",
    "constraints",
    "constraints_presolved",
    "nodes",
    "lp_iterations",
    "mip_gap",
    "root_lp_bound",
    "objective",
    "j_time",
    "j_dist",
    "j_route",
    "completion_step",
    "verified",
    "threads",
    "time_limit",
];

/// Optional columns added to [`RESULT_COLUMNS`] after the first runs were recorded: a row of an
/// older run reads them as not measured, so that `pickmilp bench report` can write its report
/// again. (A run resumes only into rows of exactly its own columns.)
pub const LATER_COLUMNS: [&str; 3] = ["last_plan_seconds", "last_plan_nodes", "root_lp_bound"];

/// The columns of `progress.csv`.
pub const PROGRESS_COLUMNS: &[&str] = &[
    "instance",
    "steps",
    "model",
    "variant",
    "solver",
    "seconds",
    "primal_bound",
    "dual_bound",
];

/// What identifies one solve of a run: rerunning skips keys already in `results.csv`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Key {
    /// Instance name, e.g. `d2-i007`.
    pub instance: String,
    /// N_stp.
    pub steps: u64,
    /// Model name.
    pub model: String,
    /// `fixed` (this project's default), `printed` (the Hard models' Eqs. 31–33 as printed) or `tight` (with implied bounds).
    pub variant: String,
    /// Backend name.
    pub solver: String,
}

/// One solve.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultRow {
    /// Which solve.
    pub key: Key,
    /// Number of deliveries.
    pub deliveries: usize,
    /// Status name.
    pub status: String,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Seconds to the first feasible plan.
    pub first_plan_seconds: Option<f64>,
    /// Seconds to the plan the solve returned (its last improvement): the paper's "time to
    /// find an optimal solution" for an optimal solve.
    pub last_plan_seconds: Option<f64>,
    /// B&B nodes explored when that plan was found.
    pub last_plan_nodes: Option<u64>,
    /// Binaries as built.
    pub binaries: usize,
    /// Binaries after presolve.
    pub binaries_presolved: Option<usize>,
    /// Rows as built.
    pub constraints: usize,
    /// Rows after presolve.
    pub constraints_presolved: Option<usize>,
    /// B&B nodes.
    pub nodes: Option<u64>,
    /// Simplex iterations.
    pub lp_iterations: Option<u64>,
    /// Final relative gap.
    pub mip_gap: Option<f64>,
    /// The optimum of the model's LP relaxation as built (no cuts, no presolve): the root
    /// bound the paper's tightness argument is about. Only for the models as built (`fixed`,
    /// `printed`).
    pub root_lp_bound: Option<f64>,
    /// Objective.
    pub objective: Option<f64>,
    /// J_time.
    pub j_time: Option<f64>,
    /// J_dist.
    pub j_dist: Option<f64>,
    /// J_route.
    pub j_route: Option<f64>,
    /// Completion step.
    pub completion_step: Option<usize>,
    /// The verifier's verdict.
    pub verified: bool,
    /// Threads given to the backend.
    pub threads: usize,
    /// Time limit (s).
    pub time_limit: f64,
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// `fields` as one CSV line (no line break), each quoted where CSV needs it.
fn record_line(fields: &[String]) -> String {
    let mut out = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    out.write_record(fields)
        .expect("writing CSV into memory cannot fail");
    let bytes = out
        .into_inner()
        .expect("flushing CSV into memory cannot fail");
    let mut line = String::from_utf8(bytes).expect("the fields are UTF-8 strings");
    line.pop();
    line
}

/// The fields of one CSV line, its quotes read.
fn line_fields(line: &str) -> Result<Vec<String>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(line.as_bytes());
    match reader.records().next() {
        Some(Ok(record)) => Ok(record.iter().map(str::to_owned).collect()),
        Some(Err(e)) => Err(format!("not a CSV line: {e}")),
        None => Err("an empty line".to_owned()),
    }
}

impl ResultRow {
    /// The CSV line (without newline).
    pub fn to_csv(&self) -> String {
        let k = &self.key;
        record_line(&[
            k.instance.clone(),
            self.deliveries.to_string(),
            k.steps.to_string(),
            k.model.clone(),
            k.variant.clone(),
            k.solver.clone(),
            self.status.clone(),
            self.seconds.to_string(),
            opt(self.first_plan_seconds),
            opt(self.last_plan_seconds),
            opt(self.last_plan_nodes),
            self.binaries.to_string(),
            opt(self.binaries_presolved),
            self.constraints.to_string(),
            opt(self.constraints_presolved),
            opt(self.nodes),
            opt(self.lp_iterations),
            opt(self.mip_gap),
            opt(self.root_lp_bound),
            opt(self.objective),
            opt(self.j_time),
            opt(self.j_dist),
            opt(self.j_route),
            opt(self.completion_step),
            self.verified.to_string(),
            self.threads.to_string(),
            self.time_limit.to_string(),
        ])
    }

    /// Parses a CSV line written by [`ResultRow::to_csv`], given the header's column order.
    pub fn from_csv(header: &[&str], line: &str) -> Result<ResultRow, String> {
        let cells = line_fields(line)?;
        if cells.len() != header.len() {
            return Err(format!(
                "{} fields, the header has {}",
                cells.len(),
                header.len()
            ));
        }
        let map: HashMap<&str, &str> = header
            .iter()
            .copied()
            .zip(cells.iter().map(String::as_str))
            .collect();
        let get = |name: &str| -> Result<&str, String> {
            match map.get(name) {
                Some(cell) => Ok(*cell),
                // A column added after a run was made: that run did not measure it.
                None if LATER_COLUMNS.contains(&name) => Ok(""),
                None => Err(format!("no column {name}")),
            }
        };
        fn num<T: std::str::FromStr>(name: &str, s: &str) -> Result<T, String> {
            s.parse()
                .map_err(|_| format!("column {name}: cannot read {s:?}"))
        }
        fn opt_num<T: std::str::FromStr>(name: &str, s: &str) -> Result<Option<T>, String> {
            if s.is_empty() {
                Ok(None)
            } else {
                num(name, s).map(Some)
            }
        }
        Ok(ResultRow {
            key: Key {
                instance: get("instance")?.to_string(),
                steps: num("steps", get("steps")?)?,
                model: get("model")?.to_string(),
                variant: get("variant")?.to_string(),
                solver: get("solver")?.to_string(),
            },
            deliveries: num("deliveries", get("deliveries")?)?,
            status: get("status")?.to_string(),
            seconds: num("seconds", get("seconds")?)?,
            first_plan_seconds: opt_num("first_plan_seconds", get("first_plan_seconds")?)?,
            last_plan_seconds: opt_num("last_plan_seconds", get("last_plan_seconds")?)?,
            last_plan_nodes: opt_num("last_plan_nodes", get("last_plan_nodes")?)?,
            binaries: num("binaries", get("binaries")?)?,
            binaries_presolved: opt_num("binaries_presolved", get("binaries_presolved")?)?,
            constraints: num("constraints", get("constraints")?)?,
            constraints_presolved: opt_num("constraints_presolved", get("constraints_presolved")?)?,
            nodes: opt_num("nodes", get("nodes")?)?,
            lp_iterations: opt_num("lp_iterations", get("lp_iterations")?)?,
            mip_gap: opt_num("mip_gap", get("mip_gap")?)?,
            root_lp_bound: opt_num("root_lp_bound", get("root_lp_bound")?)?,
            objective: opt_num("objective", get("objective")?)?,
            j_time: opt_num("j_time", get("j_time")?)?,
            j_dist: opt_num("j_dist", get("j_dist")?)?,
            j_route: opt_num("j_route", get("j_route")?)?,
            completion_step: opt_num("completion_step", get("completion_step")?)?,
            verified: num("verified", get("verified")?)?,
            threads: num("threads", get("threads")?)?,
            time_limit: num("time_limit", get("time_limit")?)?,
        })
    }

    /// Whether the solve proved optimality with a verified plan.
    pub fn is_optimal(&self) -> bool {
        self.status == "optimal" && self.verified
    }

    /// Whether the solve was stopped by its time limit before a proof (with or without a
    /// plan): its time is a lower bound on the time to proof, censored data.
    pub fn stopped_by_limit(&self) -> bool {
        matches!(self.status.as_str(), "feasible" | "time_limit")
    }

    /// The model and variant as one label, e.g. `hard` or `hard (printed)`.
    pub fn label(&self) -> String {
        label(&self.key.model, &self.key.variant)
    }
}

/// The label of a model variant in tables and figures.
pub fn label(model: &str, variant: &str) -> String {
    match variant {
        "fixed" => model.to_string(),
        other => format!("{model} ({other})"),
    }
}

/// One progress report of one solve.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressRow {
    /// Which solve.
    pub key: Key,
    /// Seconds since the start of the solve.
    pub seconds: f64,
    /// Best objective so far.
    pub primal_bound: Option<f64>,
    /// Best bound so far.
    pub dual_bound: Option<f64>,
}

impl ProgressRow {
    /// The CSV line.
    pub fn to_csv(&self) -> String {
        let k = &self.key;
        record_line(&[
            k.instance.clone(),
            k.steps.to_string(),
            k.model.clone(),
            k.variant.clone(),
            k.solver.clone(),
            self.seconds.to_string(),
            opt(self.primal_bound),
            opt(self.dual_bound),
        ])
    }

    /// Parses [`ProgressRow::to_csv`].
    pub fn from_csv(line: &str) -> Result<ProgressRow, String> {
        let c = line_fields(line)?;
        if c.len() != PROGRESS_COLUMNS.len() {
            return Err(format!(
                "{} fields, expected {}",
                c.len(),
                PROGRESS_COLUMNS.len()
            ));
        }
        let f = |s: &String| -> Result<Option<f64>, String> {
            if s.is_empty() {
                Ok(None)
            } else {
                s.parse()
                    .map(Some)
                    .map_err(|_| format!("cannot read {s:?}"))
            }
        };
        Ok(ProgressRow {
            key: Key {
                instance: c[0].clone(),
                steps: c[1]
                    .parse()
                    .map_err(|_| format!("cannot read steps {:?}", c[1]))?,
                model: c[2].clone(),
                variant: c[3].clone(),
                solver: c[4].clone(),
            },
            seconds: f(&c[5])?.unwrap_or(0.0),
            primal_bound: f(&c[6])?,
            dual_bound: f(&c[7])?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(instance: &str) -> ResultRow {
        ResultRow {
            key: Key {
                instance: instance.to_owned(),
                steps: 30,
                model: "hard".into(),
                variant: "fixed".into(),
                solver: "highs".into(),
            },
            deliveries: 2,
            status: "optimal".into(),
            seconds: 1.5,
            first_plan_seconds: Some(0.25),
            last_plan_seconds: None,
            last_plan_nodes: Some(7),
            binaries: 120,
            binaries_presolved: None,
            constraints: 400,
            constraints_presolved: Some(310),
            nodes: Some(9),
            lp_iterations: None,
            mip_gap: Some(0.0),
            root_lp_bound: None,
            objective: Some(0.375),
            j_time: Some(0.35),
            j_dist: Some(0.025),
            j_route: None,
            completion_step: Some(10),
            verified: true,
            threads: 1,
            time_limit: 60.0,
        }
    }

    #[test]
    fn a_row_is_written_as_before_and_read_back_whatever_its_name() {
        // Plain fields: the line of the hand-written format, unchanged.
        let plain = row("d2-i000");
        assert_eq!(
            plain.to_csv(),
            "d2-i000,2,30,hard,fixed,highs,optimal,1.5,0.25,,7,120,,400,310,9,,0,,0.375,0.35,0.025,,10,true,1,60"
        );
        // A name with a comma and a quote is quoted, and read back whole.
        for name in ["d2-i000", "left, \"fast\""] {
            let r = row(name);
            assert_eq!(ResultRow::from_csv(RESULT_COLUMNS, &r.to_csv()), Ok(r));
        }
        let p = ProgressRow {
            key: row("a,b").key,
            seconds: 0.5,
            primal_bound: Some(1.25),
            dual_bound: None,
        };
        assert_eq!(p.to_csv(), "\"a,b\",30,hard,fixed,highs,0.5,1.25,");
        assert_eq!(ProgressRow::from_csv(&p.to_csv()), Ok(p));
        assert!(ResultRow::from_csv(RESULT_COLUMNS, "a,b").is_err());
    }
}
