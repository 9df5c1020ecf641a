//! A solve from the Solve button (or the JS API) to the plan on screen: start, poll every
//! frame, end.
//!
//! A verified plan that arrives while the solve goes on (the fast mode's constructive plan) is
//! shown at once and replaced at the end; a solve that stops without a plan of its own (Cancel
//! in the browser stops the worker, which then returns nothing) ends with it instead, so that
//! what Cancel leaves on screen is what the JS API's `solve()` resolves with. At the end a plan
//! that failed verification loses its
//! steps before it reaches the state: it is reported, never played (a copy with its steps is
//! kept apart for the rejected-plan mode, `super::rejected`). Every end, plan or not, is
//! queued in `Runtime::finished` for whoever asked (the web wrapper settles its promises from
//! it).

use eframe::egui;
use pickmilp::{Plan, Scene, SolveStatus};

use super::{PickApp, RightTab, ShownPlan, SolveResult};
use crate::solve::job::{self, JobEvent, JobRequest, JobTask, SolveSettings};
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
            task: JobTask::Solve,
        };
        let run = RunningSolve::start(ctx, request, &mut self.rt.workers)?;
        self.rt.solve = Some((run, scene));
        self.rt.solve_loads = self.rt.loads;
        self.rt.rejected.plan = None;
        self.rt.rejected.inspecting = false;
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
        if self.rt.solve_loads != self.rt.loads && !comparing {
            // A solve of a scene that was replaced since: its requester hears of its end,
            // the screen (another scene's now) never shows it.
            run.incumbent = None;
            if outcome.is_some() {
                self.rt.solve = None;
                self.rt.finished.push(Err(REPLACED.into()));
            }
            return;
        }
        if comparing {
            // One of the comparison's solves: its plans go to the comparison, not the screen.
            run.incumbent = None;
            if let Some(outcome) = outcome {
                let search = self
                    .rt
                    .solve
                    .take()
                    .map(|(run, _)| run.history)
                    .unwrap_or_default();
                self.end_comparison_solve(ctx, outcome, search);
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
        let result = self.end_solve(outcome, scene, run.history, run.best);
        self.rt.finished.push(result);
    }

    /// The end of a solve of `scene`: the status line, the plan on screen and the playhead.
    /// `best` is the last verified plan the solve reported on the way: a solve that stops
    /// without a plan of its own (Cancel in the browser, where the worker is stopped and
    /// returns nothing; or a backend that stopped before its first solution) ends with it, so
    /// that the plan on screen and the plan handed out are the same verified plan.
    pub(super) fn end_solve(
        &mut self,
        outcome: Outcome,
        scene: Scene,
        search: Vec<pickmilp::solver::Progress>,
        best: Option<Plan>,
    ) -> SolveResult {
        match outcome {
            Outcome::Finished(JobEvent::Done { plan }) => {
                let plan = match best {
                    Some(best) if stopped_without_a_plan(plan.status) => {
                        stopped_with(best, plan.status)
                    }
                    _ => *plan,
                };
                Ok(self.show_end(plan, scene, search))
            }
            Outcome::Finished(JobEvent::Failed { message }) => {
                self.notify(format!("the solve could not run: {message}"), true);
                Err(message)
            }
            Outcome::Finished(JobEvent::Relaxed { .. }) => {
                let message = "a relaxation ended where a solve was asked for".to_owned();
                self.notify(message.clone(), true);
                Err(message)
            }
            Outcome::Finished(JobEvent::Progress(_) | JobEvent::Incumbent { .. })
            | Outcome::Cancelled => match best {
                Some(best) => {
                    Ok(self.show_end(stopped_with(best, SolveStatus::Cancelled), scene, search))
                }
                None => {
                    let message = "cancelled; the solve was stopped without a plan".to_owned();
                    self.notify(message.clone(), true);
                    Err(message)
                }
            },
        }
    }

    /// Shows the plan a solve of `scene` ended with: a refused one without its steps (a copy
    /// kept apart for the rejected-plan mode), a verified one played from the start.
    fn show_end(
        &mut self,
        mut plan: Plan,
        scene: Scene,
        search: Vec<pickmilp::solver::Progress>,
    ) -> Plan {
        // Kept apart for the rejected-plan mode, before it loses its steps.
        self.keep_rejected(&plan, &scene);
        if !plan.verified {
            // A trajectory the verifier rejected is never shown, played or handed out.
            plan.steps.clear();
        }
        let text = match (plan.verified, plan.status) {
            (true, s) => match &plan.message {
                Some(m) if m.starts_with(STOPPED_NOTE) => m.clone(),
                _ => format!("solved: {} plan, verified", s.name()),
            },
            (false, s) if s.has_solution() => {
                "the solver's answer failed verification; it is not played (Plan panel: inspect it)"
                    .into()
            }
            (false, s) => format!("no plan ({})", s.name()),
        };
        self.notify_plan(text, !plan.verified);
        self.playback.t_secs = 0.0;
        self.playback.playing = plan.verified;
        if plan.verified {
            // A new plan is what the user asked to see: the relaxation gives way to it.
            self.view.show_relaxation = false;
        }
        self.shown = Some(ShownPlan {
            plan: plan.clone(),
            scene,
            search,
        });
        self.right_tab = RightTab::Solve;
        plan
    }
}

/// What the requester of a solve hears when the scene was replaced before the solve ended.
pub const REPLACED: &str =
    "the scene was replaced before this solve ended (a preset, Open or loadScene): its result belongs to the scene before and is not shown";

/// How the message of a plan a stopped solve ends with begins.
const STOPPED_NOTE: &str = "stopped";

/// Whether a solve that ended with `status` has no plan of its own although it was not proven
/// infeasible (the same test as the core's for its constructive plan).
fn stopped_without_a_plan(status: SolveStatus) -> bool {
    !status.has_solution() && status != SolveStatus::Infeasible
}

/// `best`, the last verified plan a solve reported, as the plan the solve ends with when it
/// stopped (`why`) without one of its own: its status stays its own (`feasible` for the fast
/// mode's first plan: it has its steps, it is not proven optimal; `cancelled` would say there
/// is no plan), its message says why it is the one.
fn stopped_with(mut best: Plan, why: SolveStatus) -> Plan {
    best.message = Some(format!(
        "{STOPPED_NOTE} ({}) before a plan of the solver's own: the best verified plan found so far ({})",
        why.name(),
        best.status.name()
    ));
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::job::SolveSettings;

    /// The app on the preset one-delivery and a verified plan of it (the core's solve).
    fn app_and_plan() -> (PickApp, Plan) {
        let mut app = PickApp::fresh(false);
        let json = pickmilp::scene::presets::PRESETS
            .iter()
            .find(|(n, _)| *n == "one-delivery")
            .map(|(_, j)| *j)
            .expect("bundled");
        app.import(json, "one-delivery").expect("valid preset");
        let settings = SolveSettings {
            solver: pickmilp::SolverKind::Highs,
            ..SolveSettings::default()
        };
        let plan = pickmilp::solve(&app.scene, &settings.request(), &mut |_| {}).expect("solves");
        assert!(plan.verified && !plan.steps.is_empty());
        (app, plan)
    }

    #[test]
    fn a_cancel_the_backend_answers_with_nothing_ends_with_the_best_verified_plan() {
        // The browser's Cancel: the worker is stopped, nothing comes back but the plan the
        // solve reported on the way (the fast mode's first plan).
        let (mut app, best) = app_and_plan();
        let scene = app.scene.clone();
        let result = app.end_solve(Outcome::Cancelled, scene, Vec::new(), Some(best.clone()));
        let plan = result.expect("the best verified plan, not an error");
        assert!(plan.verified && plan.steps == best.steps);
        assert_eq!(plan.status, best.status, "its own status: it has its steps");
        assert!(plan
            .message
            .as_deref()
            .is_some_and(|m| m.contains("cancelled")));
        assert_eq!(app.current_plan(), Some(&plan), "the one on screen");
        assert!(app.rt.notice.as_ref().is_some_and(|n| !n.is_error));

        // Without one, it is an error, and nothing is shown as a plan.
        let (mut app, _) = app_and_plan();
        let scene = app.scene.clone();
        let result = app.end_solve(Outcome::Cancelled, scene, Vec::new(), None);
        assert!(result.is_err_and(|e| e.contains("without a plan")));
        assert!(app.current_plan().is_none());
    }

    #[test]
    fn a_solve_that_stops_without_a_plan_of_its_own_ends_with_the_best_verified_plan() {
        let (mut app, best) = app_and_plan();
        let mut stopped = best.clone();
        stopped.status = SolveStatus::Cancelled;
        stopped.steps.clear();
        stopped.verified = false;
        let scene = app.scene.clone();
        let done = Outcome::Finished(JobEvent::Done {
            plan: Box::new(stopped),
        });
        let plan = app
            .end_solve(done, scene, Vec::new(), Some(best.clone()))
            .expect("a plan");
        assert!(plan.verified && plan.steps == best.steps);
        assert_eq!(app.current_plan(), Some(&plan));

        // A plan of the solver's own is the one it ends with.
        let (mut app, best) = app_and_plan();
        let mut own = best.clone();
        own.message = Some("the solver's own".into());
        let scene = app.scene.clone();
        let done = Outcome::Finished(JobEvent::Done {
            plan: Box::new(own.clone()),
        });
        let plan = app
            .end_solve(done, scene, Vec::new(), Some(best))
            .expect("a plan");
        assert_eq!(plan, own);
    }
}
