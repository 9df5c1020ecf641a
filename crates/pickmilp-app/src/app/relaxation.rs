//! The LP relaxation of the scene on screen, for teaching: solved on request (Plan tab, or the
//! JS API), drawn in the 3D view in place of the plan when asked (the grippers' and the
//! deliveries' fractional paths, the selected box's regions shaded by their fractional
//! value), scrubbed by the same playhead. It is never a plan: it is drawn under its own banner,
//! never played as one, exported or handed out as a plan, and a relaxation of another version
//! of the scene is never drawn.

use eframe::egui;
use pickmilp::pipeline::relaxation::Relaxation;
use pickmilp::Scene;

use super::PickApp;
use crate::solve::job::{JobEvent, JobRequest, JobTask, SolveSettings};
use crate::solve::runner::{Outcome, RunningSolve};
use crate::ui::timeline;
use crate::view3d::Frame;

/// A relaxation and the scene it was solved for.
#[derive(Clone, Debug)]
pub struct ShownRelaxation {
    /// The relaxation.
    pub relaxation: Relaxation,
    /// The scene it relaxes.
    pub scene: Scene,
}

/// What a finished relaxation reports to whoever asked for it (the button or the JS API).
pub type RelaxationResult = Result<Relaxation, String>;

/// The LP relaxation's state, runtime only.
#[derive(Default)]
pub struct RelaxationState {
    /// The relaxation being solved, and the scene it relaxes.
    pub running: Option<(RunningSolve, Scene)>,
    /// The last relaxation solved, with its scene: drawn only while that is the scene on
    /// screen.
    pub shown: Option<ShownRelaxation>,
    /// Ends of relaxations not yet collected by their requester (the JS API).
    pub uncollected: Vec<RelaxationResult>,
}

impl PickApp {
    /// Starts solving the LP relaxation of the working scene's model (`settings`' model and
    /// solver; the relaxation is of the model as built, whatever the fast mode).
    pub fn start_relaxation(
        &mut self,
        ctx: &egui::Context,
        settings: SolveSettings,
    ) -> Result<(), String> {
        if self.rt.relaxation.running.is_some() {
            return Err("the relaxation is already being solved".into());
        }
        self.revalidate();
        if let Some(e) = &self.rt.error {
            return Err(format!("the scene is invalid: {e}"));
        }
        if !crate::solve::job::solver_available(settings.solver) {
            return Err(format!(
                "the solver {} is not part of this build",
                settings.solver.name()
            ));
        }
        let scene = self.scene.clone();
        let request = JobRequest {
            scene_json: scene.to_json(),
            settings,
            task: JobTask::Relaxation,
        };
        let run = RunningSolve::start(ctx, request, &mut self.rt.workers)?;
        self.rt.relaxation.running = Some((run, scene));
        Ok(())
    }

    /// Takes the running relaxation's end: kept for the scene it relaxes, shown at once.
    pub(super) fn poll_relaxation(&mut self) {
        let Some((run, _)) = &mut self.rt.relaxation.running else {
            return;
        };
        let Some(outcome) = run.poll(&mut self.rt.workers) else {
            return;
        };
        let Some((_, scene)) = self.rt.relaxation.running.take() else {
            return;
        };
        let result = match outcome {
            Outcome::Finished(JobEvent::Relaxed { relaxation }) => match relaxation {
                Some(relaxation) => {
                    let fresh = scene == self.scene;
                    self.rt.relaxation.shown = Some(ShownRelaxation {
                        relaxation: (*relaxation).clone(),
                        scene,
                    });
                    if fresh {
                        self.view.show_relaxation = true;
                        self.notify(
                            format!(
                                "LP relaxation solved: bound {:.4}; drawn in the view in place of the plan (Plan tab: untick to see the plan)",
                                relaxation.objective
                            ),
                            false,
                        );
                    }
                    Ok(*relaxation)
                }
                None => {
                    let message =
                        "the LP relaxation did not solve to optimality (no plan exists, or the limit)"
                            .to_owned();
                    self.notify(message.clone(), true);
                    Err(message)
                }
            },
            Outcome::Finished(JobEvent::Failed { message }) => {
                self.notify(format!("the relaxation could not run: {message}"), true);
                Err(message)
            }
            Outcome::Finished(_) | Outcome::Cancelled => Err("the relaxation was stopped".into()),
        };
        self.rt.relaxation.uncollected.push(result);
    }

    /// The relaxation of the scene on screen, if one was solved for this version of it.
    pub fn current_relaxation(&self) -> Option<&Relaxation> {
        self.rt
            .relaxation
            .shown
            .as_ref()
            .filter(|r| r.scene == self.scene)
            .map(|r| &r.relaxation)
    }

    /// The relaxation drawn in the view now: the scene's, asked for, and no rejected plan
    /// being inspected.
    pub fn drawn_relaxation(&self) -> Option<&Relaxation> {
        self.current_relaxation()
            .filter(|_| self.view.show_relaxation && self.inspected().is_none())
    }

    /// The plan's horizon for the playhead when the relaxation is drawn (s).
    pub(super) fn relaxation_duration_secs(&self, relaxation: &Relaxation) -> f64 {
        relaxation.states().saturating_sub(1) as f64 * self.scene.planning.dt
    }
}

/// The relaxation's positions at `t_secs` of a horizon of steps `dt_secs` long, interpolated
/// between the two steps around it, as the plan's frames are ([`timeline::interpolated_frame`]).
pub fn relaxation_frame(relaxation: &Relaxation, dt_secs: f64, t_secs: f64) -> Option<Frame> {
    timeline::interpolated_frame(relaxation.states(), dt_secs, t_secs, |k| {
        let state = |paths: &[Vec<glam::DVec3>]| paths.iter().map(|p| p[k]).collect();
        (
            state(&relaxation.end_effectors),
            state(&relaxation.deliveries),
        )
    })
}

impl PickApp {
    /// The Plan tab's LP relaxation section: solve it, its bound beside the plan's objective,
    /// and the toggle between it and the plan in the view.
    pub(super) fn relaxation_controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        ui.strong("LP relaxation").on_hover_text(
            "The model as built with every binary in [0, 1]: the root bound branch and bound starts from. Its solution shows why the bound is weak: fractional region values switch the big-M rows off and fractional grasps move the boxes, so a box can pass through an obstacle.",
        );
        let running = self.rt.relaxation.running.is_some();
        let valid = self.rt.error.is_none();
        let button = ui
            .add_enabled(
                valid && !running,
                egui::Button::new("Solve the LP relaxation"),
            )
            .on_hover_text(
                "Of the Plan tab's model, with its solver; drawn in the view in place of the plan",
            );
        if button.clicked() {
            let settings = self.settings.clone();
            if let Err(e) = self.start_relaxation(ui.ctx(), settings) {
                self.notify(e, true);
            }
        }
        if running {
            ui.label("solving the relaxation…");
        }
        let Some(r) = self.current_relaxation() else {
            return;
        };
        let (model, bound) = (r.model, r.objective);
        let plan_objective = self
            .current_plan()
            .filter(|p| p.model == model && p.status == pickmilp::SolveStatus::Optimal)
            .and_then(|p| p.objective);
        let text = match plan_objective {
            Some(optimum) if optimum > 0.0 => format!(
                "{}: bound {bound:.4}; the optimum {optimum:.4}, a root gap of {:.0} %",
                model.name(),
                100.0 * (optimum - bound) / optimum
            ),
            _ => format!("{}: bound {bound:.4}", model.name()),
        };
        ui.label(text);
        ui.checkbox(
            &mut self.view.show_relaxation,
            "Draw the relaxation instead of the plan",
        )
        .on_hover_text("The same playhead scrubs both; tick Regions and select a box to see its regions shaded by their fractional value");
    }
}
