//! HiGHS's model status read the same way by both HiGHS backends (the native library and the
//! web app's WebAssembly build).

use super::SolveStatus;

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
