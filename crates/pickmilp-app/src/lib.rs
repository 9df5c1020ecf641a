//! PickMILP's app: lay out a pick-and-place scene, see the collision-free regions, solve and
//! watch the plan — natively (HiGHS and microlp) and in the browser (HiGHS compiled to
//! WebAssembly, the default, or microlp, in a Web Worker).
//!
//! A library with thin mains (`main.rs` for the app, `bin/worker.rs` for the browser's solve
//! worker), so that tests drive the very same app through egui_kittest. The core crate
//! `pickmilp` does all the planning and verification; this crate only shows and edits.
//!
//! The modules are layers, each using only those below it, so that each can be read (and
//! tested) without the ones above:
//!
//! - [`document`] and [`solve`]: the user's scene and one solve of it, on the core alone;
//! - [`view3d`]: the 3D view, drawing and editing the document;
//! - [`ui`]: the side and bottom panels, over the document, the solve and the view's types;
//! - [`app`]: [`PickApp`], which owns the state and lays the panels out;
//! - `web` (in the browser only): the wrapper around [`PickApp`] that starts it on the page
//!   and adds the `window.pickmilp` JS API; nothing else knows of it.

pub mod app;
pub mod document;
pub mod solve;
pub mod ui;
pub mod view3d;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::PickApp;
