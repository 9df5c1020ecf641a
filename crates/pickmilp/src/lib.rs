//! PickMILP's core: robotic pick-and-place planned as one mixed-integer linear program, after
//! Kogo, Takaya and Oyama, "Fast MILP-based Task and Motion Planning for Pick-and-Place with
//! Hard/Soft Constraints of Collision-Free Route".
//!
//! The modules are the stages, in dependency order: each uses only the ones before it (checked
//! by `cargo xtask layering`), which is mostly the order data flows through them:
//! [`geometry`] → [`scene`] (validated) → [`milp`] (solver-neutral) → [`solver`] (backends) →
//! [`plan`] (the plan as data) → [`verify`](mod@verify) (an independent geometric check; never the MILP) →
//! [`analysis`] (regions, reachable sets, bounds, schedules) → [`formulation`] (the models'
//! equations) → [`start`] (constructive plans) → [`why`] (why there is no plan) →
//! [`pipeline`] (the one place that runs them in order).
//!
//! This crate knows no UI and builds for `wasm32-unknown-unknown`; HiGHS is behind the
//! `highs` feature (on by default: it compiles HiGHS with cmake and needs libclang), CBC behind
//! `cbc` (Debian's `coinor-libcbc-dev`), and microlp, pure Rust, is always there.
//!
//! # Plan a scene
//!
//! A scene is read from `pickmilp-scene/1` JSON (or built, below); [`solve`] builds the model,
//! solves it and hands back a [`Plan`] that the independent [`verify()`] has checked:
//!
//! ```
//! use pickmilp::{Model, Scene, SolveRequest, SolveStatus, SolverKind};
//!
//! let scene = Scene::from_json(pickmilp::scene::presets::PRESETS[1].1)?; // "one-delivery"
//! let mut request = SolveRequest::fast(Model::Baseline);
//! request.solver = SolverKind::Microlp; // pure Rust; `SolverKind::Highs` with the feature
//! request.options.time_limit_secs = Some(30.0);
//! let plan = pickmilp::solve(&scene, &request, &mut |_progress| {})?;
//! assert_eq!(plan.status, SolveStatus::Optimal);
//! assert!(plan.verified);
//! for line in plan.action_lines(&scene) {
//!     println!("{line}"); // "t=1.0 s  gripper picks A", …
//! }
//! # Ok::<(), pickmilp::PlanError>(())
//! ```
//!
//! # Build a scene in code
//!
//! [`Scene::builder`] adds boxes one at a time and validates the result as a file is
//! validated: a bad box is a [`SceneError`] naming its field ([`scene::SceneBuilder`] has the
//! example).
//!
//! # Verify a plan
//!
//! [`verify()`] checks any plan, from any solver or hand-written, against the scene's geometry:
//!
//! ```
//! use pickmilp::{Plan, Scene};
//!
//! let scene = Scene::from_json(pickmilp::scene::presets::PRESETS[1].1)?;
//! let mut plan = pickmilp::solve(&scene, &Default::default(), &mut |_| {})?;
//! assert!(pickmilp::verify(&scene, &plan).is_valid());
//! // Teleport the box at step 1: the verifier names what is wrong.
//! plan.steps[1].deliveries[0].x += 0.3;
//! let verdict = pickmilp::verify(&scene, &plan);
//! assert!(!verdict.is_valid());
//! println!("{}", verdict.violations[0].message);
//! # let _: Plan = plan;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Export the model
//!
//! The model as built, for any MILP solver, as LP or MPS text:
//!
//! ```
//! use pickmilp::{formulation, Model, ModelOptions, Scene};
//!
//! let scene = Scene::from_json(pickmilp::scene::presets::PRESETS[0].1)?;
//! let options = ModelOptions { model: Model::Hard, ..ModelOptions::default() };
//! let built = formulation::build(&scene, options)?;
//! let lp = pickmilp::milp::export::to_lp(&built.milp, &scene.name);
//! assert!(lp.starts_with("\\") && lp.contains("Subject To"));
//! println!("{} rows, {} binaries", built.milp.rows.len(), built.milp.binaries());
//! # Ok::<(), pickmilp::SceneError>(())
//! ```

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

/// The crate README's example, compiled and run as a doctest (the repository's README shows the
/// same lines; `tests/cli.rs` checks they stay the same).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;

pub use formulation::{Model, ModelOptions};
pub use milp::Milp;
pub use pipeline::{solve, solve_observed, solve_with, PlanError, SolveRequest};
pub use plan::{Action, Plan};
pub use scene::{Scene, SceneError, SceneErrorKind};
pub use solver::{SolveOptions, SolveStatus, SolverKind};
pub use verify::{verify, Verification};
