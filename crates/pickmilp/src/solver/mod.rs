//! Solver backends behind one trait, one file each (as good_lp's `solvers/`).
//!
//! A backend takes our [`Milp`] and returns a [`MilpSolution`]: a [`SolveStatus`] (what the
//! solve concluded) separate from a [`SolverError`] (the backend itself failed), and stats
//! in which a figure a backend cannot report is `None`, never a made-up 0.

mod capabilities;
#[cfg(feature = "cbc")]
mod cbc;
#[cfg(feature = "highs")]
mod highs;
mod microlp;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::milp::Milp;

pub use self::capabilities::Capabilities;
#[cfg(feature = "cbc")]
pub use self::cbc::CbcSolver;
#[cfg(feature = "highs")]
pub use self::highs::{solve_model_file, HighsSolver};
pub use self::microlp::MicrolpSolver;

/// Relative MIP gap at which a solve counts as optimal: the default of HiGHS and of the
/// paper's Gurobi, and the setting of the measurements the project compares against.
pub const DEFAULT_MIP_REL_GAP: f64 = 1e-4;

/// The backends this build has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// HiGHS (native builds with the `highs` feature).
    Highs,
    /// microlp, pure Rust (every build, also wasm32).
    Microlp,
    /// HiGHS compiled to WebAssembly (npm `highs`), run by the web app's solve worker. The
    /// core cannot run it by itself: the worker passes its own backend to
    /// [`crate::pipeline::solve_with`].
    #[serde(rename = "highs-wasm")]
    HighsWasm,
    /// CBC (COIN-OR Branch and Cut, native builds with the `cbc` feature): the second open
    /// solver of the paper's evaluation, whose cuts and heuristics really turn off.
    Cbc,
}

impl SolverKind {
    /// Name used on the command line and in plan files.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Highs => "highs",
            SolverKind::Microlp => "microlp",
            SolverKind::HighsWasm => "highs-wasm",
            SolverKind::Cbc => "cbc",
        }
    }

    /// Parses [`SolverKind::name`].
    pub fn from_name(name: &str) -> Option<SolverKind> {
        [
            SolverKind::Highs,
            SolverKind::Microlp,
            SolverKind::HighsWasm,
            SolverKind::Cbc,
        ]
        .into_iter()
        .find(|s| s.name() == name)
    }

    /// Whether this build includes the backend ([`SolverKind::HighsWasm`] never: it comes
    /// from the web app).
    pub fn is_available(self) -> bool {
        match self {
            SolverKind::Highs => cfg!(feature = "highs"),
            SolverKind::Microlp => true,
            SolverKind::HighsWasm => false,
            SolverKind::Cbc => cfg!(feature = "cbc"),
        }
    }

    /// The preferred backend of this build: HiGHS where compiled in, else microlp.
    pub fn default_for_build() -> SolverKind {
        if cfg!(feature = "highs") {
            SolverKind::Highs
        } else {
            SolverKind::Microlp
        }
    }

    /// The backend itself.
    pub fn backend(self) -> Result<Box<dyn MilpSolver>, SolverError> {
        match self {
            #[cfg(feature = "highs")]
            SolverKind::Highs => Ok(Box::new(HighsSolver)),
            #[cfg(not(feature = "highs"))]
            SolverKind::Highs => Err(SolverError::Unavailable("highs")),
            SolverKind::Microlp => Ok(Box::new(MicrolpSolver)),
            SolverKind::HighsWasm => Err(SolverError::Unavailable("highs-wasm")),
            #[cfg(feature = "cbc")]
            SolverKind::Cbc => Ok(Box::new(CbcSolver)),
            #[cfg(not(feature = "cbc"))]
            SolverKind::Cbc => Err(SolverError::Unavailable("cbc")),
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// Proven optimal within the relative MIP gap.
    Optimal,
    /// A feasible solution, optimality not proven (time limit).
    Feasible,
    /// Proven infeasible: no plan exists for this model and horizon.
    Infeasible,
    /// The time limit passed before any solution was found.
    TimeLimit,
    /// A node (or iteration) limit passed before any solution was found.
    NodeLimit,
    /// Stopped by the caller before any conclusion.
    Cancelled,
    /// The backend failed (numerical trouble, unbounded model, internal error).
    Error,
}

impl SolveStatus {
    /// Name used in plan files.
    pub fn name(self) -> &'static str {
        match self {
            SolveStatus::Optimal => "optimal",
            SolveStatus::Feasible => "feasible",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::TimeLimit => "time_limit",
            SolveStatus::NodeLimit => "node_limit",
            SolveStatus::Cancelled => "cancelled",
            SolveStatus::Error => "error",
        }
    }

    /// Whether the status comes with a solution.
    pub fn has_solution(self) -> bool {
        matches!(self, SolveStatus::Optimal | SolveStatus::Feasible)
    }
}

/// Which of a backend's own search techniques run: its defaults, or the paper's settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverProfile {
    /// The backend's defaults (with [`SolveOptions`]'s own switches).
    #[default]
    Default,
    /// The paper's settings (Sec. V: Gurobi's defaults, "but cut generation and feasibility
    /// pump disabled"), with the primal heuristics off too, as far as each backend lets one
    /// turn them off. [`MilpSolver::profile_note`] says what stayed on.
    Paper,
}

impl SolverProfile {
    /// Name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            SolverProfile::Default => "default",
            SolverProfile::Paper => "paper",
        }
    }

    /// Parses [`SolverProfile::name`].
    pub fn from_name(name: &str) -> Option<SolverProfile> {
        [SolverProfile::Default, SolverProfile::Paper]
            .into_iter()
            .find(|p| p.name() == name)
    }
}

/// HiGHS's switches that [`SolverProfile::Paper`] turns off (the same names natively and in
/// highs-js): cut separation at the nodes and every primal heuristic that has a switch.
pub const HIGHS_PAPER_OFF: &[&str] = &[
    "mip_allow_cut_separation_at_nodes",
    "mip_heuristic_run_feasibility_jump",
    "mip_heuristic_run_rins",
    "mip_heuristic_run_rens",
    "mip_heuristic_run_root_reduced_cost",
    "mip_heuristic_run_zi_round",
    "mip_heuristic_run_shifting",
];

/// HiGHS's `mip_heuristic_effort` under [`SolverProfile::Paper`]: no share of the search for
/// the heuristics.
pub const HIGHS_PAPER_HEURISTIC_EFFORT: f64 = 0.0;

/// What stays on in HiGHS (1.16) under [`SolverProfile::Paper`], read from its source: it has
/// no switch for these.
pub const HIGHS_PAPER_STAYS_ON: &str = "the separation rounds at the root (HiGHS has no switch for them; no patch is carried), the randomized rounding at the root and in the tree and the central rounding at the root (no switch), presolve, probing, symmetry detection, conflict analysis, reduced-cost fixing and restarts (none of them is a cut or a heuristic; the paper left presolve on too)";

/// [`MilpSolver::paper_settings`] of either HiGHS build (native or WebAssembly): what they set
/// and what stays on.
pub fn highs_paper_settings() -> String {
    format!(
        "off {}, mip_heuristic_effort = {HIGHS_PAPER_HEURISTIC_EFFORT}; still on: {HIGHS_PAPER_STAYS_ON}",
        HIGHS_PAPER_OFF.join(", ")
    )
}

/// Settings of one solve.
#[derive(Clone, Debug)]
pub struct SolveOptions {
    /// Wall-clock limit (s); `None` for none.
    pub time_limit_secs: Option<f64>,
    /// Threads the backend may use (HiGHS); 1 keeps runs reproducible and comparable.
    pub threads: usize,
    /// Relative MIP gap at which the solve stops as optimal.
    pub mip_rel_gap: f64,
    /// Seed of the backend's randomness (HiGHS `random_seed`).
    pub random_seed: u32,
    /// Also presolve separately to report the presolved model's size (costs a presolve).
    pub report_presolved_size: bool,
    /// Set to true from any thread to stop the solve.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Stop after this many branch-and-bound nodes (`None`: no limit). A count, so that a
    /// stopped solve ends at the same point on every machine (what tests need).
    pub node_limit: Option<u64>,
    /// A feasible assignment of every column to start from (a MIP start).
    pub mip_start: Option<Vec<f64>>,
    /// Run the backend's sub-MIP heuristics that search near the LP solution and near the
    /// incumbent for better plans (HiGHS's RENS and RINS). The fast mode turns them off when
    /// its start completes at the proven earliest step: the start is then at or near the
    /// optimum, and they only cost time (`docs/speed.md`).
    pub sub_mip_heuristics: bool,
    /// Let the backend restart its search after the root when it has fixed many columns
    /// (HiGHS's `mip_allow_restart`). The fast mode turns it off when its start completes at
    /// the proven earliest step: the restarts then repeat the root's cut rounds for little
    /// (`docs/speed.md`: 4 deliveries 8.0 s → 3.5 s on one instance).
    pub restarts: bool,
    /// Look only for plans whose objective is below this (HiGHS's `objective_bound`): a search
    /// that finds none ends `Infeasible`, meaning "none better than the cutoff". For a
    /// subproblem of a decomposition that already has an incumbent; backends that cannot use
    /// it ignore it (they are only slower).
    pub objective_cutoff: Option<f64>,
    /// The backend's own techniques: its defaults or the paper's settings.
    pub profile: SolverProfile,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            time_limit_secs: None,
            threads: 1,
            mip_rel_gap: DEFAULT_MIP_REL_GAP,
            random_seed: 0,
            report_presolved_size: false,
            cancel: None,
            node_limit: None,
            mip_start: None,
            sub_mip_heuristics: true,
            restarts: true,
            objective_cutoff: None,
            profile: SolverProfile::Default,
        }
    }
}

impl SolveOptions {
    /// Checks a time limit as every front end takes it (the CLI's `--time-limit`, the app's
    /// panel and JS API): a positive, finite number of seconds. `Err` says why, for the caller
    /// to prefix with its own name of the option.
    pub fn check_time_limit(secs: f64) -> Result<f64, String> {
        if secs.is_finite() && secs > 0.0 {
            Ok(secs)
        } else {
            Err(format!("must be a positive number of seconds, got {secs}"))
        }
    }

    /// Checks a relative MIP gap: in [0, 1). `Err` says why, as [`Self::check_time_limit`].
    pub fn check_mip_gap(gap: f64) -> Result<f64, String> {
        if gap.is_finite() && (0.0..1.0).contains(&gap) {
            Ok(gap)
        } else {
            Err(format!("must be a relative gap in [0, 1), got {gap}"))
        }
    }

    /// Whether the caller asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// A progress report during a solve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Seconds since the solve started.
    pub seconds: f64,
    /// Objective of the best solution so far.
    pub primal_bound: Option<f64>,
    /// Best proven lower bound.
    pub dual_bound: Option<f64>,
    /// Branch-and-bound nodes so far.
    pub nodes: Option<u64>,
}

/// What a solve measured. `None` where the backend cannot say.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SolveStats {
    /// Binary columns of the model as built.
    pub binaries: usize,
    /// Continuous columns of the model as built.
    pub continuous: usize,
    /// Rows of the model as built.
    pub constraints: usize,
    /// Binary columns after the backend's presolve.
    pub binaries_presolved: Option<usize>,
    /// Rows after the backend's presolve.
    pub constraints_presolved: Option<usize>,
    /// Wall-clock seconds of the solve.
    pub seconds: f64,
    /// Seconds until the first feasible solution.
    pub first_plan_seconds: Option<f64>,
    /// Seconds until the backend found the solution it returned (its last improvement): the
    /// paper's "time to find an optimal solution" when the solve ends optimal, beside
    /// `seconds`, the time to prove it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_plan_seconds: Option<f64>,
    /// Branch-and-bound nodes the backend had explored when it found that plan: how deep the
    /// search had to go for it (the paper's "integer solutions at shallower nodes").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_plan_nodes: Option<u64>,
    /// Branch-and-bound nodes.
    pub nodes: Option<u64>,
    /// Simplex iterations over the whole solve.
    pub lp_iterations: Option<u64>,
    /// Final relative MIP gap.
    pub mip_gap: Option<f64>,
    /// A proven lower bound on the objective of every plan, where the pipeline has one of its
    /// own (the large-table planner's, `crate::analysis::lower`); `mip_gap` is then the plan's
    /// distance from it, relative to the plan's objective.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective_bound: Option<f64>,
    /// Seconds to the backend's first progress report (for HiGHS, the end of its presolve),
    /// filled by a backend that reports progress through a channel of its own instead of the
    /// `progress` argument (the browser's HiGHS, whose callbacks run inside its blocking
    /// run). [`solve_checked`] needs it to know whether a second solve would fit the limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_report_seconds: Option<f64>,
    /// The time steps the solved model was built over (t = 0..=this), set when the plan is
    /// read from a model: fewer than the scene's `planning.steps` where the fast mode cut the
    /// horizon at a plan's completion, so that its counts are told apart from the whole
    /// horizon's (the Formulation tab's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps_built: Option<usize>,
    /// The optimum of the LP relaxation of the model as built over the whole horizon (no
    /// bound of the fast mode, no cut, no presolve), where the caller asked for it
    /// ([`crate::pipeline::root_lp_bound`]): how far below the optimum the formulation's
    /// relaxation starts the search, the paper's tightness argument.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_lp_bound: Option<f64>,
}

impl SolveStats {
    /// Stats with the model's size filled in and nothing measured yet.
    pub fn for_model(milp: &Milp) -> Self {
        Self {
            binaries: milp.binaries(),
            continuous: milp.continuous(),
            constraints: milp.rows.len(),
            ..Self::default()
        }
    }
}

/// The result of a solve.
#[derive(Clone, Debug)]
pub struct MilpSolution {
    /// How it ended.
    pub status: SolveStatus,
    /// Column values when `status` has a solution.
    pub values: Option<Vec<f64>>,
    /// Objective of `values` as the backend reports it (constant included).
    pub objective: Option<f64>,
    /// What was measured.
    pub stats: SolveStats,
    /// The backend's own words when `status` is [`SolveStatus::Error`].
    pub message: Option<String>,
}

impl MilpSolution {
    /// An end without values (infeasible, a limit, cancelled) and what was measured.
    pub fn without_values(status: SolveStatus, stats: SolveStats) -> Self {
        Self {
            status,
            values: None,
            objective: None,
            stats,
            message: None,
        }
    }

    /// A solve that ended in a backend error, with what it measured and why.
    pub fn error(stats: SolveStats, message: String) -> Self {
        Self {
            status: SolveStatus::Error,
            values: None,
            objective: None,
            stats,
            message: Some(message),
        }
    }
}

/// The backend could not run at all.
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    /// The backend is not compiled into this build.
    #[error("the {0} backend is not part of this build")]
    Unavailable(&'static str),
    /// An option is out of range.
    #[error("invalid solver option {option}: {reason}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// Why.
        reason: String,
    },
}

/// A MILP backend.
pub trait MilpSolver {
    /// Which backend this is.
    fn kind(&self) -> SolverKind;

    /// Version of the underlying solver, for reports.
    fn version(&self) -> String;

    /// Which of [`SolveOptions`] this backend honours beyond the time limit, the gap,
    /// cancelling and the node limit (which every backend must).
    fn capabilities(&self) -> Capabilities;

    /// Solves `milp`, calling `progress` now and then with the bounds so far.
    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError>;

    /// What [`SolverProfile::Paper`] sets in this backend and what stays on that it cannot turn
    /// off; `None` for a backend with no such switches (it runs its defaults).
    fn paper_settings(&self) -> Option<String> {
        None
    }

    /// What `profile` sets in this backend, and what stays on: the words a report prints beside
    /// its figures.
    fn profile_note(&self, profile: SolverProfile) -> String {
        match (profile, self.paper_settings()) {
            (SolverProfile::Default, _) => format!("{}: its defaults", self.version()),
            (SolverProfile::Paper, Some(settings)) => {
                format!("{}, the paper's settings: {settings}", self.version())
            }
            (SolverProfile::Paper, None) => format!(
                "{}: no switches for the paper's settings; it ran its defaults",
                self.version()
            ),
        }
    }
}

/// HiGHS's model status codes, the same in the native library and in its WebAssembly build
/// (`kHighsModelStatus*` of `highs_c_api.h`, `highs.constants.modelStatus` in highs-js).
pub mod highs_model_status {
    /// Solved to optimality (within the gap).
    pub const OPTIMAL: i32 = 7;
    /// Proven infeasible.
    pub const INFEASIBLE: i32 = 8;
    /// The time limit passed.
    pub const TIME_LIMIT: i32 = 13;
    /// An iteration limit passed.
    pub const ITERATION_LIMIT: i32 = 14;
    /// A node, leaf or solution limit passed (HiGHS reports `mip_max_nodes` this way).
    pub const SOLUTION_LIMIT: i32 = 16;
    /// Interrupted by a callback (our Cancel).
    pub const INTERRUPT: i32 = 17;
    /// The objective bound (our cutoff) was reached.
    pub const OBJECTIVE_BOUND: i32 = 11;
}

/// The one mapping of a HiGHS model status to ours, for both HiGHS backends. `Err` with the
/// code for a status that is an error (model, presolve or solve error, unbounded, unknown).
pub fn from_highs_status(
    model_status: i32,
    has_solution: bool,
    cancelled: bool,
) -> Result<SolveStatus, i32> {
    use highs_model_status as h;
    let stopped = |no_solution: SolveStatus| {
        if has_solution {
            SolveStatus::Feasible
        } else {
            no_solution
        }
    };
    match model_status {
        h::OPTIMAL => Ok(SolveStatus::Optimal),
        h::INFEASIBLE => Ok(SolveStatus::Infeasible),
        // Only with a cutoff: nothing better than it.
        h::OBJECTIVE_BOUND if !has_solution => Ok(SolveStatus::Infeasible),
        h::TIME_LIMIT => Ok(stopped(SolveStatus::TimeLimit)),
        h::ITERATION_LIMIT | h::SOLUTION_LIMIT => Ok(stopped(SolveStatus::NodeLimit)),
        h::INTERRUPT if cancelled => Ok(stopped(SolveStatus::Cancelled)),
        // Our callback interrupts only to cancel or at the deadline.
        h::INTERRUPT => Ok(stopped(SolveStatus::TimeLimit)),
        other => Err(other),
    }
}

/// How far (absolute, and relative to the objective) a backend's objective may differ from
/// the objective of the values it returns before the answer is distrusted.
const OBJECTIVE_MISMATCH: f64 = 1e-7;

/// Solves with `backend`, not trusting what it says about a MIP start. HiGHS (1.16 natively,
/// and the WebAssembly build) can carry a MIP start into its presolved model with the wrong
/// objective value (its log says "feasible in the reduced space" with a value the start does
/// not have); it then prunes with that value and claims as optimal a start that is not. The
/// symptom is always visible: the objective it reports is not the objective of the values it
/// returns. When that happens the answer is dropped and the model solved again without the
/// start, in the time that is left; when too little is left for that (less than the first
/// solve took to its first report, which is HiGHS's presolve: it does not stop for the time
/// limit there, so a retry would only overrun it), the first solve's values are kept with
/// their own objective and no claim of optimality.
pub fn solve_checked(
    backend: &dyn MilpSolver,
    milp: &Milp,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<MilpSolution, SolverError> {
    let started = web_time::Instant::now();
    let mut first_report_secs = None;
    let first = backend.solve(milp, options, &mut |p| {
        first_report_secs.get_or_insert(p.seconds);
        progress(p);
    })?;
    // The objective of the returned values, when the backend reported another for them.
    let misvalued = match (&first.values, first.objective, &options.mip_start) {
        (Some(x), Some(reported), Some(_)) if first.status.has_solution() => {
            let actual = milp.objective_value(x);
            ((reported - actual).abs() > OBJECTIVE_MISMATCH * (1.0 + actual.abs()))
                .then_some(actual)
        }
        _ => None,
    };
    let Some(actual) = misvalued else {
        return Ok(first);
    };
    // The backend's own clock counts too: it may have started before ours.
    let elapsed = started.elapsed().as_secs_f64().max(first.stats.seconds);
    let remaining = options.time_limit_secs.map(|limit| limit - elapsed);
    let needed = first_report_secs
        .or(first.stats.first_report_seconds)
        .unwrap_or(0.0)
        .max(MIN_RETRY_SECS);
    let misvalued_note = format!(
        "{} misvalued the MIP start (reported objective {:.9}, the start's is {:.9})",
        backend.version(),
        first.objective.unwrap_or(f64::NAN),
        actual,
    );
    if let Some(left) = remaining.filter(|&left| left < needed) {
        return Ok(distrusted(first, actual, elapsed, format!(
            "{misvalued_note}; {:.2} s of the time limit were left, too few to solve again (its first report took {needed:.2} s), so this is its plan with its own objective, not proven optimal",
            left.max(0.0)
        )));
    }
    let retry_options = SolveOptions {
        mip_start: None,
        time_limit_secs: remaining,
        ..options.clone()
    };
    let mut retry = backend.solve(milp, &retry_options, &mut |p| {
        progress(&Progress {
            seconds: p.seconds + elapsed,
            ..*p
        });
    })?;
    retry.stats.seconds += elapsed;
    retry.message = Some(format!("{misvalued_note} and was run again without it"));
    Ok(retry)
}

/// A misvalued answer kept for want of time: its values (which the caller still checks
/// against the rows), their own objective, and neither a claim of optimality nor a gap (the
/// backend pruned with the wrong value).
fn distrusted(first: MilpSolution, actual: f64, elapsed: f64, message: String) -> MilpSolution {
    MilpSolution {
        status: SolveStatus::Feasible,
        objective: Some(actual),
        stats: SolveStats {
            seconds: elapsed,
            mip_gap: None,
            ..first.stats
        },
        message: Some(message),
        ..first
    }
}

/// The least time (s) left of the limit for which [`solve_checked`] solves again after a
/// misvalued start; with less, the first answer is kept without its claim.
const MIN_RETRY_SECS: f64 = 0.1;

/// Checks the options every backend shares (also for backends outside this crate).
pub fn validate_options(options: &SolveOptions) -> Result<(), SolverError> {
    if let Some(limit) = options.time_limit_secs {
        SolveOptions::check_time_limit(limit).map_err(|reason| SolverError::InvalidOption {
            option: "time_limit_secs",
            reason,
        })?;
    }
    if !(options.mip_rel_gap.is_finite() && options.mip_rel_gap >= 0.0) {
        return Err(SolverError::InvalidOption {
            option: "mip_rel_gap",
            reason: format!("must be a non-negative number, got {}", options.mip_rel_gap),
        });
    }
    if options.threads == 0 {
        return Err(SolverError::InvalidOption {
            option: "threads",
            reason: "must be at least 1".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A backend that returns the MIP start it is given with a made-up objective, as HiGHS
    /// did on a misvalued start, and solves honestly without one. Its clock says
    /// `claimed_secs` for the misvalued solve and `first_report_secs` for its first report.
    struct Misvaluing {
        claimed_secs: f64,
        first_report_secs: f64,
        /// Reports the first progress in its stats, not through `progress` (as the
        /// browser's HiGHS does).
        reports_in_stats: bool,
    }

    impl MilpSolver for Misvaluing {
        fn kind(&self) -> SolverKind {
            SolverKind::Microlp
        }
        fn capabilities(&self) -> Capabilities {
            Capabilities::ALL
        }

        fn version(&self) -> String {
            "misvaluing".into()
        }
        fn solve(
            &self,
            milp: &Milp,
            options: &SolveOptions,
            progress: &mut dyn FnMut(&Progress),
        ) -> Result<MilpSolution, SolverError> {
            let report = |seconds| Progress {
                seconds,
                primal_bound: None,
                dual_bound: None,
                nodes: None,
            };
            match &options.mip_start {
                Some(start) => {
                    if !self.reports_in_stats {
                        progress(&report(self.first_report_secs));
                    }
                    Ok(MilpSolution {
                        status: SolveStatus::Optimal,
                        values: Some(start.clone()),
                        objective: Some(milp.objective_value(start) - 0.5),
                        stats: SolveStats {
                            seconds: self.claimed_secs,
                            mip_gap: Some(0.0),
                            first_report_seconds: self
                                .reports_in_stats
                                .then_some(self.first_report_secs),
                            ..SolveStats::for_model(milp)
                        },
                        message: None,
                    })
                }
                None => {
                    progress(&report(0.0));
                    MicrolpSolver.solve(milp, options, progress)
                }
            }
        }
    }

    #[test]
    fn a_misvalued_start_is_dropped_and_the_model_solved_again() {
        // min x + y, x + y ≥ 1, x, y binary; the start x = y = 1 is feasible, not optimal.
        let milp = crate::test_support::two_binaries(1.0);
        let options = SolveOptions {
            mip_start: Some(vec![1.0, 1.0]),
            ..SolveOptions::default()
        };
        let quick = Misvaluing {
            claimed_secs: 5.0,
            first_report_secs: 1.0,
            reports_in_stats: false,
        };
        let solution = solve_checked(&quick, &milp, &options, &mut |_| {}).expect("runs");
        assert_eq!(solution.status, SolveStatus::Optimal);
        assert_eq!(solution.objective, Some(1.0));
        assert!(solution.message.is_some_and(|m| m.contains("misvalued")));
        // With a limit, the retry gets what is left, and its reports count from the start.
        let limited = SolveOptions {
            time_limit_secs: Some(10.0),
            ..options.clone()
        };
        let mut reports = Vec::new();
        let solution =
            solve_checked(&quick, &milp, &limited, &mut |p| reports.push(p.seconds)).expect("runs");
        assert_eq!(solution.status, SolveStatus::Optimal);
        assert_eq!(reports.first(), Some(&1.0));
        assert!(reports[1..].iter().all(|&s| s >= 5.0), "{reports:?}");
        // Too little time left to solve again: the first values, their own objective, no
        // claim of optimality, and the limit kept.
        let late = Misvaluing {
            claimed_secs: 9.5,
            first_report_secs: 1.0,
            reports_in_stats: false,
        };
        // The same when the backend tells its first report's time in its stats only.
        let late_in_stats = Misvaluing {
            reports_in_stats: true,
            ..late
        };
        for backend in [&late, &late_in_stats] {
            let kept = solve_checked(backend, &milp, &limited, &mut |_| {}).expect("runs");
            assert_eq!(kept.status, SolveStatus::Feasible);
            assert_eq!(kept.values, Some(vec![1.0, 1.0]));
            assert_eq!(kept.objective, Some(2.0));
            assert_eq!(kept.stats.mip_gap, None);
            assert!(kept
                .message
                .is_some_and(|m| m.contains("misvalued") && m.contains("too few to solve again")));
        }
        // An honest answer is kept as it is.
        let honest = solve_checked(&MicrolpSolver, &milp, &options, &mut |_| {}).expect("runs");
        assert!(honest.message.is_none());
        assert_eq!(honest.objective, Some(1.0));
    }
}
