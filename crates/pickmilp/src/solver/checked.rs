//! Don't trust the solver: an answer whose objective is not that of its values is dropped and the
//! model solved again ([`solve_checked`]).

use crate::milp::Milp;

use super::{
    MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus, SolverError,
};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Capabilities, MicrolpSolver, SolverKind};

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
