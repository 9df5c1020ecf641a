//! Geometry and step counting, before any MILP: the collision-free regions of a pair, the
//! reachable sets through them, the lower bounds on when things can happen and the schedules
//! they allow, how far a path must go round the obstacles, and whether any passage exists at all. Nothing here builds or reads a model.

pub(crate) mod assignment;
pub mod bounds;
pub(crate) mod detour;
pub(crate) mod lower;
pub(crate) mod passage;
pub mod proofs;
pub(crate) mod reach;
pub mod regions;
pub(crate) mod regrasp;
pub mod schedule;
pub(crate) mod steps;
