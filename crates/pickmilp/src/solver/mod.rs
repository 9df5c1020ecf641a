//! Solver backends behind one trait, one file each (as good_lp's `solvers/`).
//!
//! A backend takes our [`Milp`] and returns a [`MilpSolution`]: a [`SolveStatus`] (what the
//! solve concluded) separate from a [`SolverError`] (the backend itself failed), and stats
//! in which a figure a backend cannot report is `None`, never a made-up 0.

mod answer;
mod capabilities;
#[cfg(feature = "cbc")]
mod cbc;
mod checked;
#[cfg(feature = "highs")]
mod highs;
mod highs_status;
mod microlp;
mod options;

use serde::{Deserialize, Serialize};

use crate::milp::Milp;

pub use self::answer::{
    gap_percent, relative_gap, MilpSolution, Progress, SolveStats, SolveStatus,
};
pub use self::capabilities::Capabilities;
#[cfg(feature = "cbc")]
pub use self::cbc::CbcSolver;
pub use self::checked::solve_checked;
#[cfg(feature = "highs")]
pub use self::highs::{solve_model_file, HighsSolver};
pub use self::highs_status::{from_highs_status, highs_model_status};
pub use self::microlp::MicrolpSolver;
pub use self::options::{
    highs_paper_settings, validate_options, SolveOptions, SolverProfile, DEFAULT_MIP_REL_GAP,
    HIGHS_PAPER_HEURISTIC_EFFORT, HIGHS_PAPER_OFF, HIGHS_PAPER_STAYS_ON,
};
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
