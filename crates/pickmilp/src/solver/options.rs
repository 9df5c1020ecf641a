//! The settings of one solve ([`SolveOptions`]) and of a backend's own search
//! ([`SolverProfile`], with what the paper's settings mean for HiGHS), checked the same way for
//! every backend ([`validate_options`]).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::SolverError;

/// Relative MIP gap at which a solve counts as optimal: the default of HiGHS and of the
/// paper's Gurobi, and the setting of the measurements the project compares against.
pub const DEFAULT_MIP_REL_GAP: f64 = 1e-4;

/// Which of a backend's own search techniques run: its defaults, or the paper's settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverProfile {
    /// The backend's defaults (with [`SolveOptions`]'s own switches).
    #[default]
    Default,
    /// The paper's settings (Sec. V: Gurobi's defaults, "but cut generation and feasibility
    /// pump disabled"), with the primal heuristics off too, as far as each backend lets one
    /// turn them off. [`super::MilpSolver::profile_note`] says what stayed on.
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

/// [`super::MilpSolver::paper_settings`] of either HiGHS build (native or WebAssembly): what they set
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
