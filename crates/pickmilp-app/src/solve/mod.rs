//! One solve, as data and where it runs: natively on a thread, in the browser in a Web
//! Worker (with HiGHS compiled to WebAssembly).
//!
//! The request and the events are plain serde data ([`job`]), so that the very same solve
//! crosses a thread or a `postMessage` boundary; the app holds a [`runner::RunningSolve`] and
//! polls it every frame, so the UI never waits for the solver; a comparison of the models is
//! a list of such solves ([`compare`]). This layer stands on the core
//! crate alone: it neither draws nor knows the app.

pub mod compare;
#[cfg(target_arch = "wasm32")]
pub mod highs_js;
pub mod job;
pub mod link;
pub mod runner;
pub mod worker;
