//! Lexicographic solving: J_time dominates the objective by construction (J_dist and our
//! J_route stay below one step of J_time), so the optimum can be found in two phases:
//! 1. the earliest completion step c*: with horizon c the model is feasible exactly when
//!    some plan completes by step c (ψ must be 1 at the last step, Eq. 17). Each probe is a
//!    feasibility question (objective zero), searched by bisection between the lower bound
//!    of [`crate::analysis::bounds`] and a step known to be feasible;
//! 2. J_dist (and J_route) with the horizon fixed at c*, started from the probe's plan.
//!
//! The result is the optimum of the full model, with the same completion step.

use web_time::Instant;

use crate::formulation::{self, Formulation, ModelOptions};
use crate::plan::PlanStep;
use crate::scene::{Scene, SceneError};
use crate::solver::{MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus};

/// Totals over every phase of a lexicographic solve.
#[derive(Clone, Debug, Default)]
pub struct Phases {
    /// (horizon, status, seconds) of every feasibility probe.
    pub probes: Vec<(usize, SolveStatus, f64)>,
}

/// Adds a phase's counts to the totals. A count a backend does not report stays `None`: a
/// total is only as known as its parts.
fn add_stats(total: &mut SolveStats, part: &SolveStats, offset_secs: f64, first: bool) {
    let sum = |a: Option<u64>, b: Option<u64>| {
        if first {
            b
        } else {
            a.zip(b).map(|(x, y)| x + y)
        }
    };
    total.nodes = sum(total.nodes, part.nodes);
    total.lp_iterations = sum(total.lp_iterations, part.lp_iterations);
    if total.first_plan_seconds.is_none() {
        total.first_plan_seconds = part.first_plan_seconds.map(|s| s + offset_secs);
    }
}

/// Runs both phases. `known_feasible` is a plan known to be feasible (its states padded to
/// the scene's N + 1) and its completion step, if any; `lower` the lower bound on c*.
pub fn solve(
    scene: &Scene,
    model: ModelOptions,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    lower: usize,
    known_feasible: Option<(usize, Vec<PlanStep>)>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(Formulation, MilpSolution, Phases), super::PlanError> {
    let mut run = Run {
        scene,
        model,
        backend,
        options,
        started: Instant::now(),
        phases: Phases::default(),
        totals: SolveStats::default(),
    };
    match run.phase_one(lower, known_feasible, progress)? {
        PhaseOne::Earliest(hi, best) => {
            let (formulation, solution) = run.phase_two(hi, best, progress)?;
            Ok((formulation, solution, run.phases))
        }
        PhaseOne::Ended(ended) => {
            let (probe, solution) = *ended;
            Ok((probe, solution, run.phases))
        }
    }
}

/// What phase 1 found: the earliest feasible horizon with a plan that completes by it, or the
/// end of the solve (nothing feasible, out of time, a backend error) with the last probe.
enum PhaseOne {
    Earliest(usize, Option<Vec<PlanStep>>),
    Ended(Box<(Formulation, MilpSolution)>),
}

/// One lexicographic solve under way.
struct Run<'a> {
    scene: &'a Scene,
    model: ModelOptions,
    backend: &'a dyn MilpSolver,
    options: &'a SolveOptions,
    started: Instant,
    phases: Phases,
    totals: SolveStats,
}

impl Run<'_> {
    /// The time left of the limit (at least a millisecond).
    fn remaining(&self) -> Option<f64> {
        self.options
            .time_limit_secs
            .map(|limit| (limit - self.started.elapsed().as_secs_f64()).max(1e-3))
    }

    /// Whether the limit has passed: no probe starts then (each would overrun the user's
    /// budget by at least its presolve).
    fn out_of_time(&self) -> bool {
        self.options
            .time_limit_secs
            .is_some_and(|limit| self.started.elapsed().as_secs_f64() >= limit)
    }

    fn build(&self, horizon: usize) -> Result<Formulation, SceneError> {
        formulation::build(
            self.scene,
            ModelOptions {
                horizon: Some(horizon),
                ..self.model
            },
        )
    }

    /// Phase 1: bisection on the horizon. `hi` is feasible (with `best` a plan completing by
    /// it), or `hi = N` with feasibility unknown.
    fn phase_one(
        &mut self,
        lower: usize,
        known_feasible: Option<(usize, Vec<PlanStep>)>,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<PhaseOne, super::PlanError> {
        let n = self.scene.steps();
        let (mut hi, mut best) = match known_feasible {
            Some((h, steps)) => (h.min(n), Some(steps)),
            None => (n, None),
        };
        let mut lo = lower.min(hi);
        while lo < hi || best.is_none() {
            let c = if best.is_none() && lo >= hi {
                hi
            } else {
                lo + (hi - lo) / 2
            };
            let (probe, result) = if self.out_of_time() {
                let probe = self.build(c)?;
                let stats = SolveStats::for_model(&probe.milp);
                (
                    probe,
                    MilpSolution::without_values(SolveStatus::TimeLimit, stats),
                )
            } else {
                self.probe(c, progress)?
            };
            match result.status {
                SolveStatus::Optimal | SolveStatus::Feasible => {
                    hi = c;
                    let plan =
                        formulation::extract(self.scene, &probe, &result, self.backend.kind());
                    if plan.steps.is_empty() {
                        break;
                    }
                    best = Some(plan.steps);
                }
                SolveStatus::Infeasible if c < hi => lo = c + 1,
                // Not even the longest horizon is feasible, or out of time, or an error: that
                // is the solve's outcome.
                other => {
                    let stats = SolveStats {
                        seconds: self.started.elapsed().as_secs_f64(),
                        ..self.totals.clone()
                    };
                    let solution = MilpSolution {
                        status: other,
                        values: None,
                        objective: None,
                        stats,
                        message: result.message,
                    };
                    return Ok(PhaseOne::Ended(Box::new((probe, solution))));
                }
            }
        }
        Ok(PhaseOne::Earliest(hi, best))
    }

    /// Whether some plan completes by step `c`: the model cut there, objective zero.
    fn probe(
        &mut self,
        c: usize,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(Formulation, MilpSolution), super::PlanError> {
        let mut probe = self.build(c)?;
        probe.milp.objective.iter_mut().for_each(|w| *w = 0.0);
        probe.milp.objective_constant = 0.0;
        let probe_options = SolveOptions {
            time_limit_secs: self.remaining(),
            mip_start: None,
            ..self.options.clone()
        };
        let offset = self.started.elapsed().as_secs_f64();
        let result = self.backend.solve(&probe.milp, &probe_options, &mut |p| {
            progress(&Progress {
                seconds: p.seconds + offset,
                primal_bound: None,
                dual_bound: None,
                nodes: p.nodes,
            })
        })?;
        add_stats(
            &mut self.totals,
            &result.stats,
            offset,
            self.phases.probes.is_empty(),
        );
        self.phases
            .probes
            .push((c, result.status, result.stats.seconds));
        Ok((probe, result))
    }

    /// Phase 2: J_dist (and J_route) of the plans that complete at the earliest step, from the
    /// probe's plan. Where cutting the horizon keeps the objective, the model is built up to
    /// that step; otherwise over the whole horizon with completion by that step required
    /// (C_{c*} = 1, Eq. 26).
    fn phase_two(
        &mut self,
        hi: usize,
        best: Option<Vec<PlanStep>>,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(Formulation, MilpSolution), super::PlanError> {
        let formulation = if self.model.horizon_cut_is_exact() {
            self.build(hi)?
        } else {
            let whole = ModelOptions {
                horizon: None,
                ..self.model
            };
            let mut full = formulation::build(self.scene, whole)?;
            full.milp.columns[full.vars.complete[hi]].lower = 1.0;
            full
        };
        let mip_start = best.as_ref().and_then(|steps| {
            formulation::assignment(self.scene, &formulation, &steps[..=formulation.steps])
        });
        let final_options = SolveOptions {
            time_limit_secs: self.remaining(),
            mip_start,
            ..self.options.clone()
        };
        let offset = self.started.elapsed().as_secs_f64();
        let mut solution = crate::solver::solve_checked(
            self.backend,
            &formulation.milp,
            &final_options,
            &mut |p| {
                progress(&Progress {
                    seconds: p.seconds + offset,
                    ..*p
                })
            },
        )?;
        add_stats(
            &mut self.totals,
            &solution.stats,
            offset,
            self.phases.probes.is_empty(),
        );
        let built = SolveStats::for_model(&formulation.milp);
        solution.stats = SolveStats {
            seconds: self.started.elapsed().as_secs_f64(),
            binaries: built.binaries,
            continuous: built.continuous,
            constraints: built.constraints,
            binaries_presolved: solution.stats.binaries_presolved,
            constraints_presolved: solution.stats.constraints_presolved,
            mip_gap: solution.stats.mip_gap,
            ..self.totals.clone()
        };
        Ok((formulation, solution))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreported_counts_stay_unreported_in_the_totals() {
        let reported = SolveStats {
            nodes: Some(3),
            lp_iterations: Some(40),
            ..SolveStats::default()
        };
        let silent = SolveStats::default();
        let mut total = SolveStats::default();
        add_stats(&mut total, &reported, 0.0, true);
        add_stats(&mut total, &reported, 1.0, false);
        assert_eq!((total.nodes, total.lp_iterations), (Some(6), Some(80)));
        // A phase that does not report makes the total unknown, not a smaller number.
        add_stats(&mut total, &silent, 2.0, false);
        assert_eq!((total.nodes, total.lp_iterations), (None, None));
        let mut first_silent = SolveStats::default();
        add_stats(&mut first_silent, &silent, 0.0, true);
        assert_eq!(first_silent.nodes, None);
    }
}
