//! The scene: workspace, grippers, deliveries, obstacles and planning settings, as read from
//! a `pickmilp-scene/1` JSON file, and its validation.
//!
//! A scene is the only input a user gives, so everything that can be wrong with it is caught
//! here, with an error that names the field and the reason, before any model is built: a
//! planner that silently plans for a box it misread is worse than one that refuses.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::geometry::Aabb;

mod builder;
pub mod instances;
pub mod presets;
pub mod tables;
mod validate;

pub use builder::{SceneBuilder, DEFAULT_DT_SECS, DEFAULT_STEPS_PER_DELIVERY};
pub use validate::{SceneError, SceneErrorKind};

/// The format tag every scene file carries.
pub const SCENE_FORMAT: &str = "pickmilp-scene/1";

/// The largest `planning.steps` accepted: enough for 64 deliveries at the paper's 15 steps
/// each. The whole-scene MILP is capped on its own ([`crate::formulation::MAX_MILP_COLUMNS`]);
/// past that cap a scene is planned window by window, in memory linear in the steps, and
/// refusing early keeps a typo such as `3000000` from allocating gigabytes.
pub const MAX_STEPS: u64 = 2000;

/// The most grippers, deliveries and obstacles a scene may have, for the same reason:
/// collision pairs grow quadratically. The cap on deliveries is the planner's, not the whole
/// model's: a table too large for one MILP is planned window by window.
pub const MAX_END_EFFECTORS: usize = 8;
/// See [`MAX_END_EFFECTORS`].
pub const MAX_DELIVERIES: usize = 64;
/// See [`MAX_END_EFFECTORS`].
pub const MAX_OBSTACLES: usize = 128;
/// See [`MAX_END_EFFECTORS`].
pub const MAX_BUFFERS: usize = 8;

/// The default of `planning.max_grasps`: with a buffer zone, a delivery may be grasped twice
/// (to a buffer, then to its target), which is what a swap or a ring of targets needs.
pub const DEFAULT_MAX_GRASPS: u64 = 2;
/// The largest `planning.max_grasps` accepted: each grasp more multiplies the orders the
/// solver must rule out, and no rearrangement of a few boxes needs more than three.
pub const MAX_GRASPS: u64 = 4;

/// Geometric tolerance of validation (metres): boxes that touch within this are not
/// overlapping, boxes that stick out of the workspace by less are inside.
pub const SCENE_TOLERANCE_M: f64 = 1e-9;

/// A pick-and-place scene. Units: metres and seconds; every box is axis-aligned and given by
/// its centre and its full size; z = 0 is the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
    /// Zones where a delivery may be set down for a while on its way to its target (this
    /// project's addition to the paper, see [`Buffer`]). Without any, a delivery is put down
    /// only on its target, as in the paper.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub buffers: Vec<Buffer>,
    /// Time discretisation and objective weights.
    pub planning: Planning,
}

/// The workspace, as its two corners.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Smallest corner (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub min: DVec3,
    /// Largest corner (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub max: DVec3,
}

/// A gripper: the paper's end-effector i.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct EndEffector {
    /// Name used in plans and messages.
    pub name: String,
    /// Full size s^ee (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub size: DVec3,
    /// Centre at t = 0 (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub start: DVec3,
    /// Speed bound per axis, the paper's upper bound of |v^ee| (m/s).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub max_speed: DVec3,
}

/// A delivery: an object to move from `start` to `target`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Delivery {
    /// Name used in plans and messages.
    pub name: String,
    /// Full size s^dlv (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub size: DVec3,
    /// Centre at t = 0 (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub start: DVec3,
    /// Centre where it must rest at the end (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub target: DVec3,
    /// b^mgn of the paper: extra gap between gripper and delivery at the pick and place steps (m).
    #[serde(default)]
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub margin: DVec3,
}

/// A fixed obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Name used in messages.
    pub name: String,
    /// Centre (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub center: DVec3,
    /// Full size (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub size: DVec3,
}

/// A buffer zone: a box standing on the table or on top of an obstacle. A delivery whose
/// footprint fits inside the zone's may be set down there, resting on the zone's floor (its
/// bottom face), and grasped again later; it is done only on its target. The zone's height is
/// the room it claims above its floor; it does not limit what rests there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Buffer {
    /// Name used in plans and messages.
    pub name: String,
    /// Centre (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub center: DVec3,
    /// Full size (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub size: DVec3,
}

/// Time discretisation and objective settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Planning {
    /// Time step Δt (s).
    pub dt: f64,
    /// Number of steps N_stp; the plan has `steps + 1` states, t = 0..=N_stp.
    pub steps: u64,
    /// α of the distance weights w_t (Eq. 29): later moves cost up to (1 + α) times more.
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// The most grasps of one delivery when the scene has buffer zones (default
    /// [`DEFAULT_MAX_GRASPS`], at most [`MAX_GRASPS`]); without buffers every delivery is
    /// grasped once, as in the paper.
    #[serde(
        default = "default_max_grasps",
        skip_serializing_if = "is_default_max_grasps"
    )]
    pub max_grasps: u64,
}

fn default_alpha() -> f64 {
    1.0
}

fn default_max_grasps() -> u64 {
    DEFAULT_MAX_GRASPS
}

fn is_default_max_grasps(n: &u64) -> bool {
    *n == DEFAULT_MAX_GRASPS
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

    /// The buffer zones delivery `j` can be set down in: those its footprint fits.
    pub fn buffers_for(&self, j: usize) -> Vec<usize> {
        let d = &self.deliveries[j];
        (0..self.buffers.len())
            .filter(|&k| self.buffers[k].fits(d, &self.workspace))
            .collect()
    }

    /// The first buffer zone that fits delivery `j` and whose floor holds its centre `at`
    /// (within `tolerance_m` of the set-down range on every axis), if any.
    pub fn zone_holding(&self, j: usize, at: DVec3, tolerance_m: f64) -> Option<usize> {
        let d = &self.deliveries[j];
        self.buffers.iter().position(|zone| {
            zone.set_down_range(d, &self.workspace)
                .is_some_and(|(lo, hi)| {
                    (lo - at).max_element() <= tolerance_m && (at - hi).max_element() <= tolerance_m
                })
        })
    }

    /// Whether delivery `j` may be grasped more than once: some buffer zone fits it and
    /// `planning.max_grasps` allows a second grasp. The fast mode's one-grasp proofs do not
    /// hold for such a delivery.
    pub fn may_regrasp(&self, j: usize) -> bool {
        self.planning.max_grasps > 1 && !self.buffers_for(j).is_empty()
    }

    /// Whether any delivery may be grasped more than once ([`Scene::may_regrasp`]).
    pub fn has_regrasps(&self) -> bool {
        (0..self.deliveries.len()).any(|j| self.may_regrasp(j))
    }

    /// Indices of the deliveries every plan of every model must move, as a proof may assume
    /// ([`Delivery::must_move`]); the bounds and schedules count these.
    pub fn deliveries_that_must_move(&self) -> Vec<usize> {
        (0..self.deliveries.len())
            .filter(|&j| self.deliveries[j].must_move())
            .collect()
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

impl Buffer {
    /// The zone's box.
    pub fn aabb(&self) -> Aabb {
        Aabb::from_center_size(self.center, self.size)
    }

    /// Height of the zone's floor (m): where a delivery set down in it rests.
    pub fn floor_z(&self) -> f64 {
        self.center.z - 0.5 * self.size.z
    }

    /// The centres a delivery set down here can take (min, max): its footprint inside the
    /// zone's, its bottom on the floor (so min.z = max.z). `None` when it does not fit: wider
    /// or deeper than the zone, or taller than the workspace above the floor.
    pub fn set_down_range(&self, d: &Delivery, workspace: &Workspace) -> Option<(DVec3, DVec3)> {
        let zone = self.aabb();
        let half = d.half_size();
        let z = self.floor_z() + half.z;
        let lo = DVec3::new(zone.min.x + half.x, zone.min.y + half.y, z);
        let hi = DVec3::new(zone.max.x - half.x, zone.max.y - half.y, z);
        let fits = lo.x <= hi.x + SCENE_TOLERANCE_M
            && lo.y <= hi.y + SCENE_TOLERANCE_M
            && z + half.z <= workspace.max.z + SCENE_TOLERANCE_M;
        fits.then(|| (lo.min(hi), hi.max(lo)))
    }

    /// Whether delivery `d` can be set down here ([`Buffer::set_down_range`]).
    pub fn fits(&self, d: &Delivery, workspace: &Workspace) -> bool {
        self.set_down_range(d, workspace).is_some()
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
