//! The whole scene's MILP inside the large-table planner, where it is small over a short
//! horizon: first at the earliest completion the step bounds allow, then over the best plan's.
//!
//! Why the earliest completion first: J_time (Eq. 28) dominates the objective (J_dist stays below
//! 1/(N + 1), the smallest change of J_time), so a plan that completes earlier is better than any
//! that completes later, whatever its motion. The windows keep the order of their first plan's
//! rounds and rarely move the completion; the whole model over that completion starts from that
//! plan and spends its time on the motion. Three grippers and six deliveries: the windows ended
//! at 19 and 21 steps, where the model cut at the bound's 16 steps has plans (found in a quarter
//! of a second to a few seconds); their gaps fell from 15.9 % and 23.8 % to the J_dist share.
//!
//! Exact: the model cut at a horizon T holds every plan that completes by T
//! ([`crate::formulation::ModelOptions::horizon_cut_is_exact`]). The fast mode's "no plan" at T
//! is a proof (every "no plan" of it is), so no plan completes by T and every plan costs at least
//! J_time(T + 1) plus the distance bound: the planner's bound rises with it. While a cut model
//! has no plan yet, its solver's dual bound holds only for plans completing by T, so the bound
//! reported is the smaller of it and that of the plans completing later. Once the cut model has
//! a plan, its optimum is the scene's (a plan completing later costs more than any completing by
//! T), so its proven bound is the scene's.

use crate::analysis::lower;
use crate::formulation;
use crate::plan::Plan;
use crate::solver::{Progress, SolveStatus};

use super::{Planner, WHOLE_AT_COMPLETION_MAX_COLUMNS};

/// The most seconds one solve of the whole model gets here, and its share of what is left of a
/// time limit: the windows need the rest.
const WHOLE_MODEL_SECS: f64 = 30.0;
const WHOLE_MODEL_SHARE: f64 = 0.5;

/// How one solve of the whole model cut at a horizon ended.
enum Cut {
    /// It proved that no plan completes by the horizon.
    NoPlanBy,
    /// It found a plan completing by the horizon (kept when better), proven optimal or not.
    Planned {
        /// The plan is proven optimal.
        proven: bool,
    },
    /// It ended with neither (its time, cancel, or a failure).
    Open,
}

impl Planner<'_> {
    /// The whole scene's MILP cut at the earliest completion not yet ruled out, one step later
    /// after each proof that no plan completes by it, up to the best plan's completion, until a
    /// cut has a plan or ends open. Where the model is small over the best plan's completion
    /// ([`WHOLE_AT_COMPLETION_MAX_COLUMNS`]), cutting the horizon is exact (every model but
    /// Hard+Soft), and the backend finds plans without a start (a cut before the best plan's
    /// completion has none; microlp spent its share of the time there without a plan, where
    /// the windows first and the model over the plan's completion then gained three grippers'
    /// six deliveries 20.0 % → 15.9 % from the bound in 30 s). Whether the plan is now proven
    /// optimal.
    pub(super) fn earliest_first(
        &mut self,
        progress: &mut dyn FnMut(&Progress),
        incumbent: &mut dyn FnMut(Plan),
    ) -> bool {
        if !self.backend.capabilities().primal_heuristics {
            return false;
        }
        let Some(completion) = self.small_whole_model() else {
            return false;
        };
        let mut horizon = self.earliest_completion;
        while horizon < completion && !self.stopped() {
            match self.whole_cut_at(horizon, progress, incumbent) {
                Cut::NoPlanBy => {
                    self.rule_out_completion_by(horizon);
                    horizon += 1;
                }
                Cut::Planned { proven } => return proven,
                Cut::Open => return false,
            }
        }
        false
    }

    /// The whole scene's MILP over the best plan's completion step, from that plan, where that
    /// model is small and cutting the horizon is exact: it finds what no window holds (grippers
    /// working at once across the windows' boundaries) and can prove a plan optimal. Its answer
    /// is verified here like a window's. Whether the plan is now proven optimal (nothing is left
    /// to repair).
    pub(super) fn whole_model(
        &mut self,
        progress: &mut dyn FnMut(&Progress),
        incumbent: &mut dyn FnMut(Plan),
    ) -> bool {
        let Some(completion) = self.small_whole_model() else {
            return false;
        };
        matches!(
            self.whole_cut_at(completion, progress, incumbent),
            Cut::Planned { proven: true }
        )
    }

    /// The best plan's completion step, where the whole model over it is small and cutting
    /// the horizon is exact, and the solve goes on.
    fn small_whole_model(&self) -> Option<usize> {
        if !self.request.model.horizon_cut_is_exact() || self.stopped() {
            return None;
        }
        let completion = self.best.as_ref().and_then(|(b, _)| b.completion_step)?;
        (formulation::estimated_columns_over(self.scene, completion)
            <= WHOLE_AT_COMPLETION_MAX_COLUMNS)
            .then_some(completion)
    }

    /// Every plan completes after step `horizon`: the bound's J_time rises to it.
    fn rule_out_completion_by(&mut self, horizon: usize) {
        self.earliest_completion = self.earliest_completion.max(horizon + 1);
        self.bound = self
            .bound
            .max(lower::completing_from(self.scene, horizon + 1));
        self.describe_best();
    }

    /// The best plan so far (the whole model's or the windows') described against the bound,
    /// which may have risen.
    fn describe_best(&mut self) {
        if let Some((best, objective)) = &self.best {
            let (mut best, objective) = (best.clone(), *objective);
            self.describe(&mut best, objective);
            self.best = Some((best, objective));
        }
    }

    /// The fast mode on the scene's model cut at `horizon`, started from the best plan where it
    /// completes by then, within its share of the budget; its plan offered, its proof taken.
    fn whole_cut_at(
        &mut self,
        horizon: usize,
        progress: &mut dyn FnMut(&Progress),
        incumbent: &mut dyn FnMut(Plan),
    ) -> Cut {
        let Some((best, best_objective)) = &self.best else {
            return Cut::Open;
        };
        let best_objective = *best_objective;
        let mut request = self.request.clone();
        request.model.horizon = Some(horizon);
        // A candidate start among the fast mode's own (used where it completes by the horizon).
        request.known_plan = Some(best.steps.clone());
        // The checks before the solve ran already.
        request.checks_before = false;
        // A cutoff would turn "nothing better" into "no plan by the horizon".
        request.options.objective_cutoff = None;
        request.options.time_limit_secs = Some(self.budget.left().map_or(WHOLE_MODEL_SECS, |l| {
            (l * WHOLE_MODEL_SHARE).min(WHOLE_MODEL_SECS)
        }));
        let started = self.budget.elapsed();
        // A dual bound of the cut model bounds the plans completing by the horizon; those
        // completing later cost at least `later`. With the best plan within the horizon, the
        // cut model holds it and its bound is the scene's.
        let within = best.completion_step.is_some_and(|c| c <= horizon);
        let later = if within {
            f64::INFINITY
        } else {
            lower::completing_from(self.scene, horizon + 1)
        };
        let bound = self.bound;
        // Its reports in the whole solve's terms: only incumbents better than the plan in hand,
        // and its bound where it is higher.
        let mut report = |p: &Progress| {
            progress(&Progress {
                seconds: started + p.seconds,
                primal_bound: p.primal_bound.filter(|&v| v < best_objective),
                dual_bound: Some(scene_bound(p.dual_bound, later, bound)),
                nodes: p.nodes,
            })
        };
        let Ok(whole) = super::super::solve_observed(
            self.scene,
            &request,
            self.backend,
            &mut report,
            &mut |_| {},
        ) else {
            return Cut::Open;
        };
        match whole.status {
            SolveStatus::Infeasible => return Cut::NoPlanBy,
            // A proof of the cut model with a plan is one for the scene (see the module's doc):
            // its optimum bounds every plan, less its gap.
            SolveStatus::Optimal => {
                if let Some(objective) = whole.objective {
                    let gap = whole
                        .stats
                        .mip_gap
                        .unwrap_or(self.request.options.mip_rel_gap);
                    self.bound = self.bound.max(objective - gap * objective.abs());
                }
            }
            _ => {}
        }
        let proven = whole.status == SolveStatus::Optimal;
        let planned = whole.completion_step.is_some();
        if let Some(plan) = self.finish(whole.steps) {
            self.offer(plan, progress, incumbent);
        }
        self.describe_best();
        if planned || within {
            Cut::Planned { proven }
        } else {
            Cut::Open
        }
    }
}

/// The scene's bound while a cut model is solved: the cut's dual bound `cut` holds for the plans
/// completing by its horizon, `later` for the others, `known` for all.
fn scene_bound(cut: Option<f64>, later: f64, known: f64) -> f64 {
    cut.map_or(known, |d| d.min(later).max(known))
}

#[cfg(test)]
mod tests {
    use super::scene_bound;

    #[test]
    fn a_cut_models_bound_counts_only_below_the_plans_completing_later() {
        // An infeasible cut reports +∞: the plans completing later bound the scene.
        assert_eq!(scene_bound(Some(f64::INFINITY), 0.5, 0.3), 0.5);
        assert_eq!(scene_bound(Some(0.4), 0.5, 0.3), 0.4);
        assert_eq!(scene_bound(Some(0.2), 0.5, 0.3), 0.3);
        assert_eq!(scene_bound(None, 0.5, 0.3), 0.3);
    }
}
