//! What the app derives from the working scene, each time it changes: whether it is valid
//! (and the last valid version), the model of the last valid scene for the current settings
//! (for the regions and the formulation panel), and whether the plan on screen still belongs to
//! the scene.
//!
//! The model is rebuilt only when the scene or the settings changed, and not during a drag:
//! the regions stay put under the mouse until the box is let go.

use pickmilp::formulation::{self, Formulation};
use pickmilp::Plan;

use super::PickApp;

impl PickApp {
    /// Validates the working scene if it changed since the last time.
    pub(super) fn revalidate(&mut self) {
        if self.rt.validated.as_ref() == Some(&self.scene) {
            return;
        }
        match self.scene.validate() {
            Ok(()) => {
                self.rt.error = None;
                self.rt.valid = Some(self.scene.clone());
            }
            Err(e) => self.rt.error = Some(e),
        }
        self.rt.validated = Some(self.scene.clone());
    }

    /// The model of the last valid scene for the current settings, rebuilt when either
    /// changed and no drag is in progress.
    pub(super) fn refresh_formulation(&mut self, dragging: bool) {
        let Some(valid) = &self.rt.valid else {
            return;
        };
        let options = self.settings.model_options();
        let fresh = self
            .rt
            .formulation
            .as_ref()
            .is_some_and(|(s, o, _)| s == valid && *o == options);
        if fresh || (dragging && self.rt.formulation.is_some()) {
            return;
        }
        let built = formulation::build(valid, options);
        self.rt.formulation = Some((valid.clone(), options, built));
    }

    /// The cached model, if it built.
    pub fn formulation(&self) -> Option<&Formulation> {
        self.rt
            .formulation
            .as_ref()
            .and_then(|(_, _, f)| f.as_ref().ok())
    }

    /// Why the last valid scene's model did not build (it is too large), if it did not.
    pub fn formulation_error(&self) -> Option<&pickmilp::SceneError> {
        self.rt
            .formulation
            .as_ref()
            .and_then(|(_, _, f)| f.as_ref().err())
    }

    /// What the scene's size means for Solve, said on the scene as soon as it is set (not
    /// first at Solve): past the whole model's column cap Solve plans it window by window in
    /// the fast mode and refuses it without; past the window planner's threshold the fast
    /// mode plans it window by window. `true` when Solve would refuse it.
    pub fn size_note(&self) -> Option<(String, bool)> {
        let scene = self.rt.valid.as_ref().filter(|_| self.rt.error.is_none())?;
        let columns = formulation::estimated_columns(scene);
        let request = self.settings.request();
        let windowed = request.constructive_start && !request.model.is_printed_hard();
        if columns > formulation::MAX_MILP_COLUMNS {
            let text = if windowed {
                format!(
                    "Too large for one MILP: the whole model would have about {columns} columns (it is built up to {}). Solve plans it window by window.",
                    formulation::MAX_MILP_COLUMNS
                )
            } else {
                format!(
                    "Too large for one MILP: the whole model would have about {columns} columns, more than the {} it is built up to. Solve refuses it without the fast mode (and a printed Hard model is always solved whole): turn the fast mode on to plan it window by window.",
                    formulation::MAX_MILP_COLUMNS
                )
            };
            return Some((text, !windowed));
        }
        (windowed && pickmilp::pipeline::rolling::needed(scene, None)).then(|| {
            (
                format!("A large table (the whole model would have about {columns} columns): Solve plans it window by window, with a first plan at once and better ones as it goes."),
                false,
            )
        })
    }

    /// The plan on screen, if it is verified and belongs to the working scene.
    pub fn current_plan(&self) -> Option<&Plan> {
        self.shown
            .as_ref()
            .filter(|s| s.plan.verified && s.scene == self.scene)
            .map(|s| &s.plan)
    }
}
