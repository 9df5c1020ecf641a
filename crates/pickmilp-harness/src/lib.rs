//! PickMILP's test harness, outside the library users plan with: seeded generators of scenes
//! chosen to be nasty for the fast mode's proofs, the bench's rearrangement families, and the
//! differential harness that solves each scene in the default mode and as built and compares
//! what the two claim.
//!
//! The core keeps what a user of the library may want too: the paper's instance generator
//! (`pickmilp::scene::instances`), the large tables (`pickmilp::scene::tables`) and the check
//! of a plan against the fast mode's bounds (`pickmilp::analysis::proofs`), which the harness
//! runs on every plan it gets.
//!
//! The modules in dependency order: [`adversarial`] draws the mixed scenes, [`families`] the
//! targeted ones (and the mixed through [`adversarial`]), [`rearrangement`] the bench's swaps,
//! rings and blocked targets, [`differential`] compares the two modes on any of them.

pub mod adversarial;
pub mod differential;
pub mod families;
pub mod rearrangement;
