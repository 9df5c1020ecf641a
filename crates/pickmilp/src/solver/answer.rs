//! What a solve answers: how it ended ([`SolveStatus`]), what it measured ([`SolveStats`]), the
//! solution itself ([`MilpSolution`]) and the reports on the way ([`Progress`]).

use serde::{Deserialize, Serialize};

use crate::milp::Milp;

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

/// How far `objective` may be from the best (relative to it, at least 0) when no plan costs less
/// than `bound`: the gap of a solve, and of a plan beside a lower bound of ours.
pub fn relative_gap(objective: f64, bound: f64) -> f64 {
    ((objective - bound) / objective.abs().max(f64::MIN_POSITIVE)).max(0.0)
}

/// A relative gap in words, as a percentage: one decimal from 0.1 % on, two significant digits
/// below (a plan 0.013 % from its bound is not "within 0.0 %").
pub fn gap_percent(gap: f64) -> String {
    let percent = 100.0 * gap;
    if percent >= 0.1 || percent <= 0.0 || !percent.is_finite() {
        return format!("{percent:.1} %");
    }
    // Two significant digits: 0.013, 0.0021.
    let decimals = (1.0 - percent.log10().floor()) as usize;
    format!("{percent:.decimals$} %")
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
    /// own (the large-table planner's, the schedules left open by a stopped decomposition,
    /// `crate::analysis::lower`); `mip_gap` is then the plan's distance from it, relative to the
    /// plan's objective.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective_bound: Option<f64>,
    /// Seconds to the backend's first progress report (for HiGHS, the end of its presolve),
    /// filled by a backend that reports progress through a channel of its own instead of the
    /// `progress` argument (the browser's HiGHS, whose callbacks run inside its blocking
    /// run). [`super::solve_checked`] needs it to know whether a second solve would fit the limit.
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

#[cfg(test)]
mod tests {
    use super::gap_percent;

    #[test]
    fn a_gap_in_words_keeps_two_significant_digits_below_a_tenth_of_a_percent() {
        assert_eq!(gap_percent(0.023), "2.3 %");
        assert_eq!(gap_percent(0.001), "0.1 %");
        assert_eq!(gap_percent(0.000126), "0.013 %");
        assert_eq!(gap_percent(0.0000214), "0.0021 %");
        assert_eq!(gap_percent(0.0), "0.0 %");
        assert_eq!(gap_percent(f64::INFINITY), "inf %");
    }
}
