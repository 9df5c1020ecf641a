//! A solve from the Solve button (or the JS API) to the plan on screen: start, poll every
//! frame, end.
//!
//! A verified plan that arrives while the solve goes on (the fast mode's constructive plan) is
//! shown at once and replaced at the end. At the end a plan that failed verification loses its
//! steps before it reaches the state: it is reported, never played (a copy with its steps is
//! kept apart for the rejected-plan mode, `super::rejected`). Every end, plan or not, is
//! queued in `Runtime::finished` for whoever asked (the web wrapper settles its promises from
//! it).

use eframe::egui;
use pickmilp::Scene;

use super::{PickApp, RightTab, ShownPlan, SolveResult};
use crate::solve::job::{self, JobEvent, JobRequest, SolveSettings};
use crate::solve::runner::{Outcome, RunningSolve};

impl PickApp {
    /// Starts a solve of the working scene with `settings` (the Solve button and the JS API).
    pub fn start_solve(
        &mut self,
        ctx: &egui::Context,
        settings: SolveSettings,
    ) -> Result<(), String> {
        self.can_solve(settings.solver)?;
        let scene = self.scene.clone();
        let request = JobRequest {
            scene_json: scene.to_json(),
            settings,
        };
        let run = RunningSolve::start(ctx, request, &mut self.rt.workers)?;
        self.rt.solve = Some((run, scene));
        self.rt.rejected = None;
        self.rt.inspecting = false;
        Ok(())
    }

    /// Whether a solve with `solver` can start now: none running, the working scene valid, the
    /// backend part of this build (a single solve and a comparison alike).
    pub(super) fn can_solve(&mut self, solver: pickmilp::SolverKind) -> Result<(), String> {
        if self.rt.solve.is_some() {
            return Err("a solve is already running".into());
        }
        self.revalidate();
        if let Some(e) = &self.rt.error {
            return Err(format!("the scene is invalid: {e}"));
        }
        if !job::solver_available(solver) {
            return Err(format!(
                "the solver {} is not part of this build",
                solver.name()
            ));
        }
        Ok(())
    }

    /// Asks the running solve to stop.
    pub fn cancel_solve(&mut self) {
        if let Some((run, _)) = &mut self.rt.solve {
            run.cancel(&mut self.rt.workers);
        }
    }

    /// Takes the running solve's news: shows a verified plan found on the way, and at the end
    /// shows the outcome and queues it for its requester.
    pub(super) fn poll_solve(&mut self, ctx: &egui::Context) {
        let comparing = self.comparing();
        let Some((run, _)) = &mut self.rt.solve else {
            return;
        };
        let outcome = run.poll(&mut self.rt.workers);
        // Kept past the solve's end, so that the report of a solve that ends within a frame is
        // still told (the JS API's progress listeners).
        if run.progress.is_some() {
            self.rt.last_progress = run.progress;
        }
        if comparing {
            // One of the comparison's solves: its plans go to the comparison, not the screen.
            run.incumbent = None;
            if let Some(outcome) = outcome {
                self.rt.solve = None;
                self.end_comparison_solve(ctx, outcome);
            }
            return;
        }
        if let Some(plan) = run.incumbent.take().filter(|p| p.verified) {
            // A verified plan while the solve goes on: show it now, replace it at the end.
            let scene = self
                .rt
                .solve
                .as_ref()
                .map(|(r, s)| (s.clone(), r.history.clone()));
            if let Some((scene, search)) = scene {
                self.shown = Some(ShownPlan {
                    plan,
                    scene,
                    search,
                });
                self.playback.t_secs = 0.0;
                self.playback.playing = true;
            }
        }
        let Some(outcome) = outcome else {
            return;
        };
        let Some((run, scene)) = self.rt.solve.take() else {
            return;
        };
        let result = self.end_solve(outcome, scene, run.history);
        self.rt.finished.push(result);
    }

    /// The end of a solve of `scene`: the status line, the plan on screen and the playhead.
    fn end_solve(
        &mut self,
        outcome: Outcome,
        scene: Scene,
        search: Vec<pickmilp::solver::Progress>,
    ) -> SolveResult {
        match outcome {
            Outcome::Finished(JobEvent::Done { plan }) => {
                let mut plan = *plan;
                // Kept apart for the rejected-plan mode, before it loses its steps.
                self.keep_rejected(&plan, &scene);
                if !plan.verified {
                    // A trajectory the verifier rejected is never shown, played or handed out.
                    plan.steps.clear();
                }
                let text = match (plan.verified, plan.status) {
                    (true, s) => format!("solved: {} plan, verified", s.name()),
                    (false, s) if s.has_solution() => {
                        "the solver's answer failed verification; it is not played (Plan panel: inspect it)".into()
                    }
                    (false, s) => format!("no plan ({})", s.name()),
                };
                self.notify(text, !plan.verified);
                self.playback.t_secs = 0.0;
                self.playback.playing = plan.verified;
                self.shown = Some(ShownPlan {
                    plan: plan.clone(),
                    scene,
                    search,
                });
                self.right_tab = RightTab::Solve;
                Ok(plan)
            }
            Outcome::Finished(JobEvent::Failed { message }) => {
                self.notify(format!("the solve could not run: {message}"), true);
                Err(message)
            }
            Outcome::Finished(JobEvent::Progress(_) | JobEvent::Incumbent { .. })
            | Outcome::Cancelled => {
                let message = "cancelled; the solve was stopped without a plan".to_owned();
                self.notify(message.clone(), true);
                Err(message)
            }
        }
    }
}
