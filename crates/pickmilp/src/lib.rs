//! PickMILP's core: robotic pick-and-place planned as one mixed-integer linear program, after
//! Kogo, Takaya and Oyama, "Fast MILP-based Task and Motion Planning for Pick-and-Place with
//! Hard/Soft Constraints of Collision-Free Route".
//!
//! The modules are the stages, in the order data flows through them; each uses only the ones
//! above it (checked by `cargo xtask layering`):
//! [`geometry`] → [`scene`] (validated) → [`milp`] (solver-neutral) → [`solver`] (backends) →
//! [`plan`] (the plan as data) → [`verify`] (an independent geometric check; never the MILP) →
//! [`analysis`] (regions, reachable sets, bounds, schedules) → [`formulation`] (the models'
//! equations) → [`start`] (constructive plans) → [`why`] (why there is no plan) →
//! [`pipeline`] (the one place that runs them in order).
//!
//! This crate knows no UI and builds for `wasm32-unknown-unknown`; HiGHS is behind the
//! `highs` feature, microlp is always there.

pub mod analysis;
pub mod formulation;
pub mod geometry;
pub mod milp;
pub mod pipeline;
pub mod plan;
pub mod scene;
pub mod solver;
pub mod start;
pub mod verify;
pub mod why;

#[cfg(test)]
mod test_support;

pub use formulation::{Model, ModelOptions};
pub use milp::Milp;
pub use pipeline::{solve, solve_observed, solve_with, PlanError, SolveRequest};
pub use plan::{Action, Plan};
pub use scene::{Scene, SceneError, SceneErrorKind};
pub use solver::{SolveOptions, SolveStatus, SolverKind};
pub use verify::{verify, Verification};
