//! Lexicographic solving: J_time dominates the objective by construction (J_dist and our
//! J_route stay below one step of J_time), so the optimum can be found in two phases:
//! 1. the earliest completion step c*: with horizon c the model is feasible exactly when
//!    some plan completes by step c (ψ must be 1 at the last step, Eq. 17). Each probe is a
//!    feasibility question (objective zero), searched by bisection between the lower bound
//!    of [`crate::bounds`] and a step known to be feasible;
//! 2. J_dist (and J_route) with the horizon fixed at c*, started from the probe's plan.
//!
//! The result is the optimum of the full model, with the same completion step.

use web_time::Instant;

use crate::formulation::{self, Formulation, ModelOptions};
use crate::scene::{Scene, SceneError};
use crate::solver::{MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus};

/// Totals over every phase of a lexicographic solve.
#[derive(Clone, Debug, Default)]
pub struct Phases {
    /// (horizon, status, seconds) of every feasibility probe.
    pub probes: Vec<(usize, SolveStatus, f64)>,
}

fn add_stats(total: &mut SolveStats, part: &SolveStats, offset_secs: f64) {
    total.nodes = Some(total.nodes.unwrap_or(0) + part.nodes.unwrap_or(0));
    total.lp_iterations = Some(total.lp_iterations.unwrap_or(0) + part.lp_iterations.unwrap_or(0));
    if total.first_plan_seconds.is_none() {
        total.first_plan_seconds = part.first_plan_seconds.map(|s| s + offset_secs);
    }
}

/// Runs both phases. `known_feasible` is a horizon (≤ N) with a known feasible plan and that
/// plan's column values for it, if any; `lower` the lower bound on c*.
pub fn solve(
    scene: &Scene,
    model: ModelOptions,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    lower: usize,
    known_feasible: Option<(usize, Vec<f64>)>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(Formulation, MilpSolution, Phases), crate::PlanError> {
    let started = Instant::now();
    let n = scene.steps();
    let mut phases = Phases::default();
    let mut totals = SolveStats::default();
    let remaining = |options: &SolveOptions| -> Option<f64> {
        options
            .time_limit_secs
            .map(|limit| (limit - started.elapsed().as_secs_f64()).max(1e-3))
    };
    let build = |horizon: usize| -> Result<Formulation, SceneError> {
        formulation::build(
            scene,
            ModelOptions {
                horizon: Some(horizon),
                ..model
            },
        )
    };
    // Phase 1: bisection on the horizon. `hi` is feasible (with `best` its values), or
    // `hi = N` with feasibility unknown.
    let (mut hi, mut best) = match known_feasible {
        Some((h, x)) => (h.min(n), Some(x)),
        None => (n, None),
    };
    let mut lo = lower.min(hi);
    while lo < hi || best.is_none() {
        let c = if best.is_none() && lo >= hi {
            hi
        } else {
            lo + (hi - lo) / 2
        };
        let mut probe = build(c)?;
        probe.milp.objective.iter_mut().for_each(|w| *w = 0.0);
        probe.milp.objective_constant = 0.0;
        let probe_options = SolveOptions {
            time_limit_secs: remaining(options),
            mip_start: None,
            ..options.clone()
        };
        let offset = started.elapsed().as_secs_f64();
        let result = backend.solve(&probe.milp, &probe_options, &mut |p| {
            progress(&Progress {
                seconds: p.seconds + offset,
                primal_bound: None,
                dual_bound: None,
                nodes: p.nodes,
            })
        })?;
        add_stats(&mut totals, &result.stats, offset);
        phases.probes.push((c, result.status, result.stats.seconds));
        match result.status {
            SolveStatus::Optimal | SolveStatus::Feasible => {
                hi = c;
                best = result.values;
                if best.is_none() {
                    break;
                }
            }
            SolveStatus::Infeasible if c < hi => lo = c + 1,
            // Not even the longest horizon is feasible, or out of time, or an error: that is
            // the solve's outcome.
            other => {
                let stats = SolveStats {
                    seconds: started.elapsed().as_secs_f64(),
                    ..totals
                };
                let solution = MilpSolution {
                    status: other,
                    values: None,
                    objective: None,
                    stats,
                    message: result.message,
                };
                return Ok((probe, solution, phases));
            }
        }
    }
    // Phase 2: J_dist at the earliest completion step, from the probe's plan.
    let formulation = build(hi)?;
    let final_options = SolveOptions {
        time_limit_secs: remaining(options),
        mip_start: best,
        ..options.clone()
    };
    let offset = started.elapsed().as_secs_f64();
    let mut solution = backend.solve(&formulation.milp, &final_options, &mut |p| {
        progress(&Progress {
            seconds: p.seconds + offset,
            ..*p
        })
    })?;
    add_stats(&mut totals, &solution.stats, offset);
    let built = SolveStats::for_model(&formulation.milp);
    solution.stats = SolveStats {
        seconds: started.elapsed().as_secs_f64(),
        binaries: built.binaries,
        continuous: built.continuous,
        constraints: built.constraints,
        binaries_presolved: solution.stats.binaries_presolved,
        constraints_presolved: solution.stats.constraints_presolved,
        mip_gap: solution.stats.mip_gap,
        ..totals
    };
    Ok((formulation, solution, phases))
}
