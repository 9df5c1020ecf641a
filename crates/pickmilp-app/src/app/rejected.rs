//! The rejected-plan mode, for teaching: a trajectory the verifier refused, kept so that a
//! class can see *why* (the printed Hard model lifting a box through its neighbour).
//!
//! The app's rule stands: a plan that failed verification is never played, exported or handed
//! out. So the rejected trajectory never enters [`super::ShownPlan`] (whose plan loses its
//! steps, as before) and never becomes [`PickApp::current_plan`], which is what the Export
//! menu, the JS API's `plan()` and the plan events read. It lives beside them, in the
//! runtime only (not saved with the session), with the verifier's violations recomputed from
//! the scene it was solved for, and is drawn only while the user asks to inspect it, under a
//! banner that says what it is.

use pickmilp::verify::{verify, PlanViolation};
use pickmilp::{Plan, Scene};

use super::PickApp;

/// A plan the verifier refused, with the scene it was solved for and why.
#[derive(Clone, Debug)]
pub struct RejectedPlan {
    /// The trajectory as the solver returned it (with its steps).
    pub plan: Plan,
    /// The scene it was solved for.
    pub scene: Scene,
    /// The verifier's violations, each at its step and naming its boxes where it can.
    pub violations: Vec<PlanViolation>,
}

/// The rejected-plan mode's state, runtime only: the refused plan of the last solve, if it had
/// a trajectory, and whether the user is inspecting it.
#[derive(Default)]
pub struct RejectedState {
    /// The last solve's plan if the verifier refused it.
    pub plan: Option<RejectedPlan>,
    /// Whether it is being inspected.
    pub inspecting: bool,
}

impl PickApp {
    /// Keeps `plan` (refused by the verifier, still with its steps) for inspection, or forgets
    /// the last one when `plan` has no trajectory to show.
    pub(super) fn keep_rejected(&mut self, plan: &Plan, scene: &Scene) {
        self.rt.rejected.inspecting = false;
        self.rt.rejected.plan = (!plan.verified && !plan.steps.is_empty()).then(|| RejectedPlan {
            violations: verify(scene, plan).violations,
            plan: plan.clone(),
            scene: scene.clone(),
        });
    }

    /// The rejected plan of the scene on screen, if the last solve of it produced one.
    pub fn rejected_plan(&self) -> Option<&RejectedPlan> {
        self.rt
            .rejected
            .plan
            .as_ref()
            .filter(|r| r.scene == self.scene)
    }

    /// The rejected plan while it is being inspected (and still belongs to the scene on
    /// screen): what the 3D view and the timeline draw instead of a plan.
    pub fn inspected(&self) -> Option<&RejectedPlan> {
        self.rejected_plan().filter(|_| self.rt.rejected.inspecting)
    }

    /// Starts (`on`) or ends the inspection; starting puts the playhead on the first step
    /// with a violation, paused. Returns whether there is a rejected plan to inspect.
    pub fn set_inspecting(&mut self, on: bool) -> bool {
        let Some(rejected) = self.rejected_plan() else {
            self.rt.rejected.inspecting = false;
            return false;
        };
        if on && !self.rt.rejected.inspecting {
            let first = rejected.violations.iter().filter_map(|v| v.t).min();
            self.playback.t_secs = first.unwrap_or(0) as f64 * rejected.plan.dt;
            self.playback.playing = false;
        }
        self.rt.rejected.inspecting = on;
        true
    }
}
