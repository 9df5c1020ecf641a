//! PickMILP's app: lay out a pick-and-place scene, see the collision-free regions, solve and
//! watch the plan — natively (HiGHS and microlp) and in the browser (HiGHS compiled to
//! WebAssembly, the default, or microlp, in a Web Worker).
//!
//! A library with thin mains (`main.rs` for the app, `bin/worker.rs` for the browser's solve
//! worker), so that tests drive the very same app through egui_kittest. The core crate
//! `pickmilp` does all the planning and verification; this crate only shows and edits.

pub mod app;
pub mod camera;
pub mod document;
pub mod files;
pub mod formulation_ui;
pub mod geometry;
#[cfg(target_arch = "wasm32")]
pub mod highs_js;
pub mod inspector;
pub mod job;
pub mod render;
pub mod runner;
pub mod share;
pub mod solve_ui;
pub mod timeline;
pub mod view3d;
pub mod web;
pub mod worker;

pub use app::PickApp;
