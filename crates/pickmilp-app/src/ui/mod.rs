//! The panels around the 3D view, each a function `*_ui` drawing into the `egui::Ui` it is
//! given: the scene list and the inspector (left), the solve settings and verdict and the
//! teaching panel (right), the timeline (bottom), the rejected-plan mode's banner and reasons, the comparison of the models.
//!
//! A panel gets the state it shows and edits as arguments and reports what the user asked for
//! in its return value; it owns nothing. The app decides where each panel goes and what
//! happens on Solve, so the panels can be read, and reused, one by one.

pub mod compare_ui;
pub mod formulation_ui;
pub mod inspector;
pub mod rejected_ui;
pub mod relaxation_ui;
pub mod solve_ui;
pub mod timeline;
