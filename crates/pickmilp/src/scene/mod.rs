//! The scene: workspace, grippers, deliveries, obstacles and planning settings, as read from
//! a `pickmilp-scene/1` JSON file, and its validation.
//!
//! A scene is the only input a user gives, so everything that can be wrong with it is caught
//! here, with an error that names the field and the reason, before any model is built: a
//! planner that silently plans for a box it misread is worse than one that refuses.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::geometry::Aabb;

pub mod adversarial;
pub mod instances;
pub mod presets;
mod validate;

pub use validate::{SceneError, SceneErrorKind};

/// The format tag every scene file carries.
pub const SCENE_FORMAT: &str = "pickmilp-scene/1";

/// The largest `planning.steps` accepted. The MILP grows linearly in the step count; past
/// this it would not be solved in any reasonable time, and refusing early keeps a typo such
/// as `3000000` from allocating gigabytes.
pub const MAX_STEPS: u64 = 400;

/// The most grippers, deliveries and obstacles a scene may have, for the same reason:
/// collision pairs grow quadratically.
pub const MAX_END_EFFECTORS: usize = 8;
/// See [`MAX_END_EFFECTORS`].
pub const MAX_DELIVERIES: usize = 24;
/// See [`MAX_END_EFFECTORS`].
pub const MAX_OBSTACLES: usize = 64;

/// Geometric tolerance of validation (metres): boxes that touch within this are not
/// overlapping, boxes that stick out of the workspace by less are inside.
pub const SCENE_TOLERANCE_M: f64 = 1e-9;

/// A pick-and-place scene. Units: metres and seconds; every box is axis-aligned and given by
/// its centre and its full size; z = 0 is the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Always [`SCENE_FORMAT`].
    pub format: String,
    /// A short human-readable name.
    pub name: String,
    /// One sentence on what the scene shows (optional).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The box every object stays inside.
    pub workspace: Workspace,
    /// The grippers (the paper's end-effectors); at least one.
    pub end_effectors: Vec<EndEffector>,
    /// The objects to carry from their start to their target.
    pub deliveries: Vec<Delivery>,
    /// Fixed boxes nothing may touch.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Time discretisation and objective weights.
    pub planning: Planning,
}

/// The workspace, as its two corners.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Smallest corner (m).
    pub min: DVec3,
    /// Largest corner (m).
    pub max: DVec3,
}

/// A gripper: the paper's end-effector i.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndEffector {
    /// Name used in plans and messages.
    pub name: String,
    /// Full size s^ee (m).
    pub size: DVec3,
    /// Centre at t = 0 (m).
    pub start: DVec3,
    /// Speed bound per axis, the paper's upper bound of |v^ee| (m/s).
    pub max_speed: DVec3,
}

/// A delivery: an object to move from `start` to `target`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Delivery {
    /// Name used in plans and messages.
    pub name: String,
    /// Full size s^dlv (m).
    pub size: DVec3,
    /// Centre at t = 0 (m).
    pub start: DVec3,
    /// Centre where it must rest at the end (m).
    pub target: DVec3,
    /// b^mgn of the paper: extra gap between gripper and delivery at the pick and place steps (m).
    #[serde(default)]
    pub margin: DVec3,
}

/// A fixed obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Name used in messages.
    pub name: String,
    /// Centre (m).
    pub center: DVec3,
    /// Full size (m).
    pub size: DVec3,
}

/// Time discretisation and objective settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planning {
    /// Time step Δt (s).
    pub dt: f64,
    /// Number of steps N_stp; the plan has `steps + 1` states, t = 0..=N_stp.
    pub steps: u64,
    /// α of the distance weights w_t (Eq. 29): later moves cost up to (1 + α) times more.
    #[serde(default = "default_alpha")]
    pub alpha: f64,
}

fn default_alpha() -> f64 {
    1.0
}

impl Scene {
    /// Parses and validates a scene from JSON text.
    pub fn from_json(text: &str) -> Result<Scene, SceneError> {
        let scene = validate::parse(text)?;
        scene.validate()?;
        Ok(scene)
    }

    /// Checks everything a plan depends on; see [`SceneErrorKind`] for what is checked.
    pub fn validate(&self) -> Result<(), SceneError> {
        validate::validate(self)
    }

    /// The scene as pretty JSON, in the `pickmilp-scene/1` format.
    pub fn to_json(&self) -> String {
        // Serialising plain structs of numbers and strings cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Number of steps N_stp as an index type (valid scenes keep it ≤ [`MAX_STEPS`]).
    pub fn steps(&self) -> usize {
        self.planning.steps as usize
    }

    /// The weight w_t of J_dist (Eq. 29) on each axis of each gripper's speed over the step
    /// from t to t + 1: w_t = (1 + α)^{t/N − 1} / ((N + 1)² Σ_i ‖v̄_i‖₁), so that J_dist stays
    /// below 1/(N + 1), the smallest change of J_time. The one definition, for the objective,
    /// the plans and the bounds.
    pub fn distance_weight(&self, t: usize) -> f64 {
        let n = self.steps() as f64;
        let speed_sum: f64 = self
            .end_effectors
            .iter()
            .map(|e| e.max_speed.element_sum())
            .sum();
        (1.0 + self.planning.alpha).powf(t as f64 / n - 1.0) / ((n + 1.0) * (n + 1.0) * speed_sum)
    }

    /// Indices of the deliveries not already on their targets: the ones a plan must move.
    pub fn deliveries_to_move(&self) -> Vec<usize> {
        (0..self.deliveries.len())
            .filter(|&j| !self.deliveries[j].is_on_target())
            .collect()
    }
}

impl EndEffector {
    /// Half of the gripper's size (m).
    pub fn half_size(&self) -> DVec3 {
        0.5 * self.size
    }

    /// The gripper's box at its start.
    pub fn start_box(&self) -> Aabb {
        Aabb::from_center_size(self.start, self.size)
    }
}

impl Delivery {
    /// Half of the delivery's size (m).
    pub fn half_size(&self) -> DVec3 {
        0.5 * self.size
    }

    /// The delivery's box at its start.
    pub fn start_box(&self) -> Aabb {
        Aabb::from_center_size(self.start, self.size)
    }

    /// Whether it already rests on its target (within [`SCENE_TOLERANCE_M`]).
    pub fn is_on_target(&self) -> bool {
        (self.target - self.start).abs().max_element() <= SCENE_TOLERANCE_M
    }

    /// Whether every plan of every model must move it, as a proof may assume: farther from its
    /// target than [`crate::geometry::PROOF_SLACK_M`]. Closer, a solver's rounding can count it
    /// as resting on its target from the start, with no grasp at all.
    pub fn must_move(&self) -> bool {
        (self.target - self.start).abs().max_element() > crate::geometry::PROOF_SLACK_M
    }

    /// The delivery's box at its target.
    pub fn target_box(&self) -> Aabb {
        Aabb::from_center_size(self.target, self.size)
    }
}

impl Obstacle {
    /// The obstacle's box.
    pub fn aabb(&self) -> Aabb {
        Aabb::from_center_size(self.center, self.size)
    }
}

/// b^on_{i,j} of the paper: delivery centre to gripper centre while carried, (0, 0, (s^ee_z + s^dlv_z)/2).
pub fn grasp_offset_on(ee: &EndEffector, dlv: &Delivery) -> DVec3 {
    DVec3::new(0.0, 0.0, 0.5 * (ee.size.z + dlv.size.z))
}

/// b^off_{i,j} = b^on_{i,j} + b^mgn_j: the same offset at the pick and place steps.
pub fn grasp_offset_off(ee: &EndEffector, dlv: &Delivery) -> DVec3 {
    grasp_offset_on(ee, dlv) + dlv.margin
}
