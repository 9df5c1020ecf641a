//! Solver backends behind one trait, one file each (as good_lp's `solvers/`).
//!
//! A backend takes our [`Milp`] and returns a [`MilpSolution`]: a [`SolveStatus`] (what the
//! solve concluded) separate from a [`SolverError`] (the backend itself failed), and stats
//! in which a figure a backend cannot report is `None`, never a made-up 0.

#[cfg(feature = "highs")]
mod highs;
mod microlp;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::milp::Milp;

#[cfg(feature = "highs")]
pub use self::highs::{solve_model_file, HighsSolver};
pub use self::microlp::MicrolpSolver;

/// Relative MIP gap at which a solve counts as optimal: the default of HiGHS and of the
/// paper's Gurobi, and the setting of the measurements the project compares against.
pub const DEFAULT_MIP_REL_GAP: f64 = 1e-4;

/// The backends this build has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// HiGHS (native builds with the `highs` feature).
    Highs,
    /// microlp, pure Rust (every build, also wasm32).
    Microlp,
    /// HiGHS compiled to WebAssembly (npm `highs`), run by the web app's solve worker. The
    /// core cannot run it by itself: the worker passes its own backend to
    /// [`crate::solve_with`].
    #[serde(rename = "highs-wasm")]
    HighsWasm,
}

impl SolverKind {
    /// Name used on the command line and in plan files.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Highs => "highs",
            SolverKind::Microlp => "microlp",
            SolverKind::HighsWasm => "highs-wasm",
        }
    }

    /// Parses [`SolverKind::name`].
    pub fn from_name(name: &str) -> Option<SolverKind> {
        [
            SolverKind::Highs,
            SolverKind::Microlp,
            SolverKind::HighsWasm,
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
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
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
            SolveStatus::Cancelled => "cancelled",
            SolveStatus::Error => "error",
        }
    }

    /// Whether the status comes with a solution.
    pub fn has_solution(self) -> bool {
        matches!(self, SolveStatus::Optimal | SolveStatus::Feasible)
    }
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
    /// A feasible assignment of every column to start from (a MIP start).
    pub mip_start: Option<Vec<f64>>,
    /// Run the backend's sub-MIP heuristics that search near the LP solution and near the
    /// incumbent for better plans (HiGHS's RENS and RINS). The fast mode turns them off when
    /// its start completes at the proven earliest step: the start is then at or near the
    /// optimum, and they only cost time (`docs/speed.md`).
    pub sub_mip_heuristics: bool,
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
            mip_start: None,
            sub_mip_heuristics: true,
        }
    }
}

impl SolveOptions {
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
    /// Branch-and-bound nodes.
    pub nodes: Option<u64>,
    /// Simplex iterations over the whole solve.
    pub lp_iterations: Option<u64>,
    /// Final relative MIP gap.
    pub mip_gap: Option<f64>,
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

    /// Solves `milp`, calling `progress` now and then with the bounds so far.
    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError>;
}

/// Checks the options every backend shares (also for backends outside this crate).
pub fn validate_options(options: &SolveOptions) -> Result<(), SolverError> {
    if let Some(limit) = options.time_limit_secs {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(SolverError::InvalidOption {
                option: "time_limit_secs",
                reason: format!("must be a positive number of seconds, got {limit}"),
            });
        }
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
