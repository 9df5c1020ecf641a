//! The Compare view: the paper's argument in one button. The scene on screen is solved with
//! the Baseline, Hard and Hard+Soft (and, when asked, the Hard models as printed), one after
//! another in the solve worker, with the panel's solver, fast mode and time limit; the table
//! and the charts set their sizes, times and objectives side by side, each verified plan's
//! paths are drawn in the 3D view in the model's colour, and any of them can be played.
//!
//! Each solve is exactly the one `pickmilp solve SCENE --model M [--printed-hard] [--plain]`
//! makes (`SolveSettings::request`), so the numbers are the CLI's (the browser test checks
//! it). A refused plan (the printed Hard model's) stays a rejected plan: listed with its
//! verdict, inspectable in the rejected-plan mode, never played or shown as a plan.

use eframe::egui;
use serde::{Deserialize, Serialize};

use super::{PickApp, ShownPlan};
use crate::solve::compare::{CompareEntry, Comparison};
use crate::solve::job::{JobEvent, JobRequest, JobTask};
use crate::solve::runner::{Outcome, RunningSolve};

/// The Compare tab's state: the choice the user makes (saved with the session) and the last
/// comparison (runtime only: its solves are not saved, and a restored session compares again).
#[derive(Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CompareState {
    /// The Hard models as printed too.
    pub printed: bool,
    /// The last comparison of the models.
    #[serde(skip)]
    pub comparison: Option<Comparison>,
}

impl PickApp {
    /// Starts comparing the models on the working scene (the Compare tab and the JS API).
    pub fn start_comparison(&mut self, ctx: &egui::Context, printed: bool) -> Result<(), String> {
        self.start_comparison_with(ctx, self.settings.clone(), printed)
    }

    /// Starts comparing the models on the working scene with `base`'s solver, fast mode and
    /// time limit (the JS API's `compare()` brings its own).
    pub fn start_comparison_with(
        &mut self,
        ctx: &egui::Context,
        base: crate::solve::job::SolveSettings,
        printed: bool,
    ) -> Result<(), String> {
        self.can_solve(base.solver)?;
        self.compare.comparison = Some(Comparison::new(self.scene.clone(), &base, printed));
        self.next_comparison_solve(ctx)
    }

    /// The comparison of the scene on screen, if there is one.
    pub fn comparison(&self) -> Option<&Comparison> {
        self.compare
            .comparison
            .as_ref()
            .filter(|c| c.scene == self.scene)
    }

    /// Starts the first entry without an outcome; ends the comparison when there is none.
    fn next_comparison_solve(&mut self, ctx: &egui::Context) -> Result<(), String> {
        let Some(c) = &mut self.compare.comparison else {
            return Ok(());
        };
        let Some(i) = (!c.cancelled)
            .then(|| c.entries.iter().position(|e| e.outcome.is_none()))
            .flatten()
        else {
            c.running = None;
            let text = format!(
                "comparison done: {} models solved",
                c.entries.iter().filter(|e| e.outcome.is_some()).count()
            );
            self.notify(text, false);
            return Ok(());
        };
        let request = JobRequest {
            scene_json: c.scene.to_json(),
            settings: c.entries[i].settings.clone(),
            task: JobTask::Solve,
        };
        let scene = c.scene.clone();
        match RunningSolve::start(ctx, request, &mut self.rt.workers) {
            Ok(run) => {
                c.running = Some(i);
                self.rt.solve = Some((run, scene));
                Ok(())
            }
            Err(e) => {
                c.running = None;
                c.entries[i].outcome = Some(Err(e.clone()));
                Err(e)
            }
        }
    }

    /// Whether the running solve belongs to the comparison.
    pub(super) fn comparing(&self) -> bool {
        self.compare
            .comparison
            .as_ref()
            .is_some_and(|c| c.running.is_some())
    }

    /// The end of one of the comparison's solves: its outcome and its search are kept and the
    /// next starts.
    pub(super) fn end_comparison_solve(
        &mut self,
        ctx: &egui::Context,
        outcome: Outcome,
        search: Vec<pickmilp::solver::Progress>,
    ) {
        let Some(c) = &mut self.compare.comparison else {
            return;
        };
        let Some(i) = c.running.take() else {
            return;
        };
        let result = match outcome {
            Outcome::Finished(JobEvent::Done { plan }) => Ok(*plan),
            Outcome::Finished(JobEvent::Failed { message }) => Err(message),
            Outcome::Finished(JobEvent::Relaxed { .. }) => {
                Err("a relaxation where a solve was asked for".to_string())
            }
            Outcome::Finished(JobEvent::Progress(_) | JobEvent::Incumbent { .. })
            | Outcome::Cancelled => {
                c.cancelled = true;
                Err("cancelled".to_string())
            }
        };
        if matches!(&result, Ok(plan) if plan.status == pickmilp::SolveStatus::Cancelled) {
            c.cancelled = true;
        }
        c.entries[i].outcome = Some(result);
        c.entries[i].search = search;
        if let Err(e) = self.next_comparison_solve(ctx) {
            self.notify(format!("the comparison stopped: {e}"), true);
        }
    }

    /// Plays entry `i`'s verified plan: it becomes the plan on screen (the timeline's switch
    /// between the models). Returns whether it had one.
    pub fn show_compared(&mut self, i: usize) -> bool {
        let Some(c) = self.comparison() else {
            return false;
        };
        let Some(plan) = c.entries.get(i).and_then(CompareEntry::verified_plan) else {
            return false;
        };
        self.shown = Some(ShownPlan {
            plan: plan.clone(),
            scene: c.scene.clone(),
            search: Vec::new(),
        });
        self.rt.rejected.inspecting = false;
        self.playback.t_secs = 0.0;
        self.playback.playing = true;
        true
    }

    /// Inspects entry `i`'s refused plan in the rejected-plan mode.
    pub fn inspect_compared(&mut self, i: usize) -> bool {
        let Some(plan) = self
            .comparison()
            .and_then(|c| c.entries.get(i))
            .and_then(|e| match &e.outcome {
                Some(Ok(plan)) if !plan.verified && !plan.steps.is_empty() => Some(plan.clone()),
                _ => None,
            })
        else {
            return false;
        };
        let scene = self.scene.clone();
        self.keep_rejected(&plan, &scene);
        self.set_inspecting(true)
    }
}
