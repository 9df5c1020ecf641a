//! microlp: the pure-Rust backend, available in every build including wasm32.
//!
//! microlp has no callbacks, but its searches can be interrupted by a time budget and
//! resumed without losing state. We run it in short slices: between slices we report
//! progress, check for cancellation and the overall time limit, and note when the first
//! feasible solution appeared (to the resolution of one slice).
//!
//! Version: microlp 0.7, chosen by measurement on this project's models (release build, one
//! solve at a time; 0.7 vs 0.6): one-delivery 0.05 vs 0.08 s, low-shelf 0.01 vs 0.05 s,
//! lift-through 1.4 vs 17.0 s, one box over the wall with 15 steps 0.44 vs 0.83 s, tall-wall
//! 13.8 vs 10.4 s. (On the project's earlier prototype formulation 0.6 had been faster.)

use std::time::Duration;

use microlp::{
    ComparisonOp, OptimizationDirection, Problem, ResumeOptions, SolveOutcome, TerminationReason,
};
use web_time::Instant;

use super::{
    validate_options, Capabilities, MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats,
    SolveStatus, SolverError, SolverKind,
};
use crate::milp::{ColumnKind, Milp, Sense};

/// Branch-and-bound nodes in one uninterrupted slice of the search; between slices progress is
/// reported and Cancel is checked. A count, not a duration: slices cut by time end at nodes
/// that depend on the machine's load, and a resumed search then took another path (two runs
/// of one scene gave two plans). The time limit stops the search only at the deadline. It also
/// lets microlp try the MIP start, which it does once right after the root LP and drops for
/// good when a slice's time runs out during it (as 50 ms slices did in WebAssembly).
const SLICE_NODES: u64 = 20;

/// The microlp backend.
#[derive(Clone, Copy, Debug, Default)]
pub struct MicrolpSolver;

impl MilpSolver for MicrolpSolver {
    fn kind(&self) -> SolverKind {
        SolverKind::Microlp
    }

    fn capabilities(&self) -> Capabilities {
        // One thread, no randomness, no cutoff, no heuristics (to switch, or to find a plan
        // without a start): branch and bound over a warm-started simplex, reporting between its
        // slices of nodes.
        Capabilities {
            threads: false,
            mip_start: true,
            objective_cutoff: false,
            random_seed: false,
            sub_mip_heuristics: false,
            restarts: false,
            presolved_size: false,
            paper_settings: false,
            progress: true,
            primal_heuristics: false,
        }
    }

    fn version(&self) -> String {
        "microlp 0.7".to_string()
    }

    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError> {
        validate_options(options)?;
        let mut stats = SolveStats::for_model(milp);
        let started = Instant::now();
        let (problem, vars, constant) = problem(milp);
        let deadline = options
            .time_limit_secs
            .map(|s| started + Duration::from_secs_f64(s));
        let remaining = |now: Instant| {
            deadline.map(|d| {
                d.saturating_duration_since(now)
                    .max(Duration::from_millis(1))
            })
        };
        let mut solve_options = microlp::SolveOptions::default();
        solve_options.time_limit = remaining(Instant::now());
        solve_options.node_limit = Some(slice_nodes(options, 0));
        solve_options.mip_gap = options.mip_rel_gap;
        if let Some(start) = options.mip_start.as_ref().filter(|s| s.len() == vars.len()) {
            let mut warm: Vec<(microlp::Variable, f64)> =
                vars.iter().copied().zip(start.iter().copied()).collect();
            warm.extend(constant.map(|c| (c, 1.0)));
            solve_options.warm_start = Some(warm);
        }
        let mut outcome: SolveOutcome = match problem.solve_with(solve_options) {
            Ok(o) => o,
            Err(e) => return Ok(finish_error(stats, started, e)),
        };
        let status = loop {
            let now = Instant::now();
            let seconds = now.duration_since(started).as_secs_f64();
            if outcome.solution().is_some() && stats.first_plan_seconds.is_none() {
                stats.first_plan_seconds = Some(seconds);
            }
            report(&outcome, seconds, progress);
            if let Some(status) = slice_end(&outcome, options, deadline.is_some_and(|d| now >= d)) {
                break status;
            }
            let mut resume = ResumeOptions::default();
            resume.time_limit = remaining(now);
            resume.node_limit = Some(slice_nodes(options, outcome.stats().nodes_solved));
            resume.mip_gap = Some(options.mip_rel_gap);
            outcome = match outcome.resume_with(resume) {
                Ok(o) => o,
                Err(e) => return Ok(finish_error(stats, started, e)),
            };
        };
        Ok(finish(&vars, &outcome, status, stats, started))
    }
}

/// Our MILP as a microlp problem, with one variable per column, and one more fixed at 1 that
/// carries the objective's constant (`None` when it is 0). Why: microlp has no objective
/// offset, and its relative MIP gap divides by its own objective. Without the constant (J_time's
/// (built + 1)/(N + 1), about 0.5) that objective is J_dist less the completion columns' part,
/// about −0.03, and the gap of 1e-4 asked for would have been about 18 times tighter than
/// HiGHS's, which is relative to the whole objective.
fn problem(milp: &Milp) -> (Problem, Vec<microlp::Variable>, Option<microlp::Variable>) {
    let mut problem = Problem::new(OptimizationDirection::Minimize);
    let vars: Vec<microlp::Variable> =
        milp.columns
            .iter()
            .zip(&milp.objective)
            .map(|(col, &cost)| match col.kind {
                ColumnKind::Binary if col.lower == 0.0 && col.upper == 1.0 => {
                    problem.add_binary_var(cost)
                }
                ColumnKind::Binary => problem
                    .add_integer_var(cost, (col.lower.round() as i32, col.upper.round() as i32)),
                ColumnKind::Continuous => problem.add_var(cost, (col.lower, col.upper)),
            })
            .collect();
    for row in &milp.rows {
        let expr: Vec<(microlp::Variable, f64)> =
            row.terms.iter().map(|&(c, a)| (vars[c], a)).collect();
        let op = match row.sense {
            Sense::Le => ComparisonOp::Le,
            Sense::Ge => ComparisonOp::Ge,
            Sense::Eq => ComparisonOp::Eq,
        };
        problem.add_constraint(expr, op, row.rhs);
    }
    let constant = (milp.objective_constant != 0.0)
        .then(|| problem.add_var(milp.objective_constant, (1.0, 1.0)));
    (problem, vars, constant)
}

/// Reports the incumbent, the bound and the nodes between two slices.
fn report(outcome: &SolveOutcome, seconds: f64, progress: &mut dyn FnMut(&Progress)) {
    let s = outcome.stats();
    let incumbent = outcome.solution().map(|sol| sol.objective());
    progress(&Progress {
        seconds,
        primal_bound: incumbent,
        dual_bound: s.best_bound,
        nodes: Some(s.nodes_solved),
    });
}

/// How the search ended after a slice, or `None` to resume it: proven, or stopped by the
/// caller, the deadline or the node limit. Any termination reason a later microlp adds is
/// treated as a slice end, and resumed.
fn slice_end(
    outcome: &SolveOutcome,
    options: &SolveOptions,
    out_of_time: bool,
) -> Option<SolveStatus> {
    if matches!(
        outcome.termination_reason(),
        TerminationReason::ProvenOptimal | TerminationReason::MipGap
    ) {
        return Some(SolveStatus::Optimal);
    }
    let out_of_nodes = options
        .node_limit
        .is_some_and(|n| outcome.stats().nodes_solved >= n);
    if !(options.is_cancelled() || out_of_time || out_of_nodes) {
        return None;
    }
    Some(
        match (outcome.solution().is_some(), options.is_cancelled()) {
            (true, _) => SolveStatus::Feasible,
            (false, true) => SolveStatus::Cancelled,
            (false, false) if out_of_time => SolveStatus::TimeLimit,
            (false, false) => SolveStatus::NodeLimit,
        },
    )
}

/// The solution and the search's counts.
fn finish(
    vars: &[microlp::Variable],
    outcome: &SolveOutcome,
    status: SolveStatus,
    mut stats: SolveStats,
    started: Instant,
) -> MilpSolution {
    let s = outcome.stats();
    stats.seconds = started.elapsed().as_secs_f64();
    stats.nodes = Some(s.nodes_solved);
    stats.lp_iterations = Some(s.lp_iterations);
    stats.mip_gap = s.gap;
    let Some(solution) = outcome.solution() else {
        return MilpSolution {
            status,
            values: None,
            objective: None,
            stats,
            message: None,
        };
    };
    let values: Vec<f64> = vars.iter().map(|&v| solution.var_value(v)).collect();
    MilpSolution {
        status,
        values: Some(values),
        objective: Some(solution.objective()),
        stats,
        message: None,
    }
}

/// The nodes of the next slice: [`SLICE_NODES`], or fewer where the caller's node limit comes
/// first (at least one, so that the search always moves).
fn slice_nodes(options: &SolveOptions, solved: u64) -> u64 {
    options.node_limit.map_or(SLICE_NODES, |limit| {
        limit.saturating_sub(solved).clamp(1, SLICE_NODES)
    })
}

fn finish_error(mut stats: SolveStats, started: Instant, e: microlp::Error) -> MilpSolution {
    stats.seconds = started.elapsed().as_secs_f64();
    match e {
        microlp::Error::Infeasible => MilpSolution {
            status: SolveStatus::Infeasible,
            values: None,
            objective: None,
            stats,
            message: None,
        },
        other => MilpSolution::error(stats, format!("microlp: {other}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::milp::Group;

    #[test]
    fn the_objectives_constant_is_counted_once_in_the_answer_and_the_reports() {
        // min 100 + x + 0.5 y, x + y ≥ 1.5, x, y integer in [0, 2]: x = 1, y = 1 or y = 2,
        // objective 101.
        let mut milp = Milp::default();
        let x = milp.add_column(
            "x".into(),
            0.0,
            2.0,
            ColumnKind::Binary,
            Group::Completion26,
        );
        let y = milp.add_column(
            "y".into(),
            0.0,
            2.0,
            ColumnKind::Binary,
            Group::Completion26,
        );
        milp.objective[x] = 1.0;
        milp.objective[y] = 0.5;
        milp.objective_constant = 100.0;
        milp.add_row(
            "r".into(),
            Group::Completion26,
            vec![(x, 1.0), (y, 1.0)],
            Sense::Ge,
            1.5,
        );
        let mut reports = Vec::new();
        let options = SolveOptions {
            mip_start: Some(vec![2.0, 0.0]),
            ..SolveOptions::default()
        };
        let solution = MicrolpSolver
            .solve(&milp, &options, &mut |p| reports.push(*p))
            .expect("runs");
        assert_eq!(solution.status, SolveStatus::Optimal);
        let objective = solution.objective.expect("objective");
        assert!((objective - 101.0).abs() < 1e-9, "{objective}");
        let values = solution.values.expect("values");
        assert_eq!(values.len(), 2, "one value per column of ours");
        assert!((milp.objective_value(&values) - objective).abs() < 1e-9);
        assert!(!reports.is_empty());
        for p in &reports {
            assert!(
                p.primal_bound
                    .is_none_or(|b| (101.0..=102.0 + 1e-9).contains(&b)),
                "{p:?}"
            );
            assert!(
                p.dual_bound
                    .is_none_or(|b| (100.0..=101.0 + 1e-9).contains(&b)),
                "{p:?}"
            );
        }
    }
}
