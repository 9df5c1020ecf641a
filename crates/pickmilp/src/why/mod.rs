//! Why there is no plan, in words a user can act on: the cheap checks before a solve, each a
//! proof ([`explain`]), and the diagnosis by relaxing families of rows when only the solver
//! proves infeasibility (`diagnose`).

pub(crate) mod buffer_spot;
pub(crate) mod diagnose;
pub mod explain;
