//! Why there is no plan, as data: what the checks before a solve ([`crate::why::explain`]) and
//! the diagnosis after one ([`crate::why::diagnose`]) found, written into the plan file. No code
//! here finds a reason; this is only what one says.

use serde::{Deserialize, Serialize};

/// An object of the scene a reason is about, for highlighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", tag = "kind", content = "index")]
pub enum ObjectRef {
    /// A gripper, by index.
    EndEffector(usize),
    /// A delivery, by index.
    Delivery(usize),
    /// An obstacle, by index.
    Obstacle(usize),
}

/// Which check found the reason.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ReasonKind {
    /// `planning.steps` is below the number of steps the moves need.
    HorizonTooShort {
        /// Steps needed at least.
        needed: usize,
        /// Steps the scene has.
        given: usize,
    },
    /// Deliveries whose targets are occupied by each other, in cycle order.
    TargetCycle {
        /// Delivery indices.
        cycle: Vec<usize>,
    },
    /// A grasp position no gripper can take.
    Unreachable,
    /// No collision-free motion at all joins two places: a gap too narrow (or too low) for
    /// the gripper, alone or with its load (see `crate::analysis::passage`).
    NoPassage {
        /// The delivery that cannot be carried, or `None` when the gripper cannot even get
        /// to it.
        delivery: Option<usize>,
    },
    /// The solver proved the model infeasible; these groups' rows rule every plan out
    /// (empty: no single family does, see `crate::why::diagnose`).
    SolverProved {
        /// Equation labels of the relaxed family that made the model feasible.
        groups: Vec<String>,
    },
}

/// One reason why a scene has no plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Reason {
    /// The check.
    #[serde(flatten)]
    pub kind: ReasonKind,
    /// In words.
    pub message: String,
    /// The objects involved.
    pub objects: Vec<ObjectRef>,
}
