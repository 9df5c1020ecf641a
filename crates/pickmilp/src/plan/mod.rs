//! The plan: the gripper trajectories, the deliveries' positions and the actions per step,
//! the objective's parts and the solve's stats, as written in `pickmilp-plan/1` files.

use glam::DVec3;
use serde::{Deserialize, Serialize};

mod csv;
mod reason;
#[cfg(feature = "schema")]
pub mod schema;

pub use csv::TRAJECTORY_CSV_HEADER;
pub use reason::{ObjectRef, Reason, ReasonKind};

use crate::milp::Model;
use crate::scene::Scene;
use crate::solver::{SolveStats, SolveStatus, SolverKind};

/// The format tag every plan file carries.
pub const PLAN_FORMAT: &str = "pickmilp-plan/1";

/// What a gripper does at a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Action {
    /// Moving without a delivery.
    Move,
    /// First step of a grasp: the gripper is at b^off above the resting delivery.
    Pick,
    /// The delivery hangs at b^on below the gripper.
    Carry,
    /// First step after a grasp: the delivery rests on its target, the gripper at b^off above.
    Place,
    /// First step after a grasp that ends in a buffer zone: the delivery rests on the zone's
    /// floor, the gripper at b^off above; a later `pick` grasps it again. This project's
    /// addition (scenes with `buffers`); plans without it read as before.
    #[serde(rename = "set_down")]
    SetDown,
}

impl Action {
    /// Whether the gripper holds its delivery at this step (pick or carry): the delivery
    /// moves with it over the segment to the next step.
    pub fn is_grasping(self) -> bool {
        matches!(self, Action::Pick | Action::Carry)
    }

    /// Whether this is the first step after a grasp, the delivery at rest (place or set-down).
    pub fn is_release(self) -> bool {
        matches!(self, Action::Place | Action::SetDown)
    }

    /// The action's name in plan files and CSV.
    pub fn name(self) -> &'static str {
        match self {
            Action::Move => "move",
            Action::Pick => "pick",
            Action::Carry => "carry",
            Action::Place => "place",
            Action::SetDown => "set_down",
        }
    }
}

/// A gripper's state at one step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EndEffectorState {
    /// Centre (m).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub position: DVec3,
    /// What it does.
    pub action: Action,
    /// The delivery concerned (its name), for every action but `move`.
    pub delivery: Option<String>,
}

/// The world at one step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PlanStep {
    /// Step index, 0..=N.
    pub t: usize,
    /// One entry per gripper, in scene order.
    pub end_effectors: Vec<EndEffectorState>,
    /// Centre of each delivery, in scene order (m).
    #[cfg_attr(feature = "schema", schemars(with = "Vec<[f64; 3]>"))]
    pub deliveries: Vec<DVec3>,
}

impl PlanStep {
    /// Step 0 of every plan of `scene`: everything where it starts, the grippers moving.
    pub fn start(scene: &Scene) -> PlanStep {
        PlanStep {
            t: 0,
            end_effectors: scene
                .end_effectors
                .iter()
                .map(|e| EndEffectorState {
                    position: e.start,
                    action: Action::Move,
                    delivery: None,
                })
                .collect(),
            deliveries: scene.deliveries.iter().map(|d| d.start).collect(),
        }
    }
}

/// A plan, as written by `pickmilp solve`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Plan {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// How the solve ended.
    pub status: SolveStatus,
    /// The model solved.
    pub model: Model,
    /// Whether the Hard model's own equations (31)–(33) were built as printed
    /// ([`crate::ModelOptions::printed_hard`]); plans written before the rename say
    /// `paper_exact`.
    #[serde(default, alias = "paper_exact")]
    pub printed_hard: bool,
    /// The backend.
    pub solver: SolverKind,
    /// Time step (s).
    pub dt: f64,
    /// Objective value reported by the solver.
    pub objective: Option<f64>,
    /// J_time (Eq. 28): steps before every delivery rests on its target, over N + 1.
    pub j_time: Option<f64>,
    /// J_dist (Eq. 29) of the trajectory.
    pub j_dist: Option<f64>,
    /// J_route (Eq. 33) as weighted in the objective; 0 for models without it.
    pub j_route: Option<f64>,
    /// First step from which every delivery rests on its target for good.
    pub completion_step: Option<usize>,
    /// What the solve measured.
    pub stats: SolveStats,
    /// Whether [`crate::verify()`] accepted the plan.
    pub verified: bool,
    /// What the verifier rejected, when it did.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<String>,
    /// Why there is no plan, when the checks before the solve could tell.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reasons: Vec<Reason>,
    /// A note on how the answer was reached: the backend's message when the status is
    /// `error`, or the pipeline's (a constructive plan kept when the solver stopped first, an
    /// optimum proven by the bounds alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// States t = 0..=N; empty when there is no solution.
    pub steps: Vec<PlanStep>,
}

impl Plan {
    /// Reads a plan file.
    pub fn from_json(text: &str) -> Result<Plan, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The plan as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Completion time in seconds, when there is a plan.
    pub fn completion_secs(&self) -> Option<f64> {
        self.completion_step.map(|c| c as f64 * self.dt)
    }

    /// The human-readable action list: one line per pick and place.
    pub fn action_lines(&self, scene: &Scene) -> Vec<String> {
        let mut lines = Vec::new();
        for step in &self.steps {
            for (i, ee) in step.end_effectors.iter().enumerate() {
                let verb = match ee.action {
                    Action::Pick => "picks",
                    Action::Place => "places",
                    Action::SetDown => "sets down",
                    Action::Move | Action::Carry => continue,
                };
                let gripper = scene.end_effectors.get(i).map_or("?", |e| e.name.as_str());
                let delivery = ee.delivery.as_deref().unwrap_or("?");
                let zone = if ee.action == Action::SetDown {
                    zone_holding(scene, step, delivery)
                        .map(|z| format!(" in {z}"))
                        .unwrap_or_default()
                } else {
                    String::new()
                };
                lines.push(format!(
                    "t={:.1} s  {gripper} {verb} {delivery}{zone}",
                    step.t as f64 * self.dt
                ));
            }
        }
        lines
    }
}

/// How far (m) a set-down delivery may be from a zone's floor and still be named as in it:
/// the verifier's position tolerance.
const ZONE_TOLERANCE_M: f64 = 1e-5;

/// The name of the buffer zone whose floor holds delivery `name` at `step`, if any.
fn zone_holding<'a>(scene: &'a Scene, step: &PlanStep, name: &str) -> Option<&'a str> {
    let j = scene.deliveries.iter().position(|d| d.name == name)?;
    let k = scene.zone_holding(j, *step.deliveries.get(j)?, ZONE_TOLERANCE_M)?;
    Some(scene.buffers[k].name.as_str())
}

/// Whether a solution value of a binary column is 1.
pub(crate) fn is_on(x: f64) -> bool {
    x > 0.5
}

/// The distance term of Eq. (29) for a trajectory, from the positions themselves.
pub fn distance_term(scene: &Scene, steps: &[PlanStep]) -> f64 {
    (0..scene.end_effectors.len())
        .map(|i| gripper_distance_term(scene, steps, i))
        .sum()
}

/// Gripper `i`'s part of the distance term of Eq. (29), from its positions.
pub fn gripper_distance_term(scene: &Scene, steps: &[PlanStep], i: usize) -> f64 {
    (0..scene.steps().min(steps.len().saturating_sub(1)))
        .map(|t| {
            let moved = steps[t + 1].end_effectors[i].position - steps[t].end_effectors[i].position;
            scene.distance_weight(t) * moved.abs().element_sum() / scene.planning.dt
        })
        .sum()
}

/// `steps` (the scene's N + 1 states) as a feasible plan of `scene` with its completion step
/// and J_time, not yet verified: for constructive plans checked outside a solve.
pub fn plan_of_steps(scene: &Scene, steps: Vec<PlanStep>) -> Plan {
    let completion_step = completion_step(scene, &steps);
    Plan {
        format: PLAN_FORMAT.into(),
        status: SolveStatus::Feasible,
        model: Model::Hard,
        printed_hard: false,
        solver: SolverKind::default_for_build(),
        dt: scene.planning.dt,
        objective: None,
        j_time: completion_step.map(|c| c as f64 / (scene.steps() + 1) as f64),
        j_dist: Some(distance_term(scene, &steps)),
        j_route: None,
        completion_step,
        stats: SolveStats::default(),
        verified: false,
        violations: Vec::new(),
        reasons: Vec::new(),
        message: None,
        steps,
    }
}

/// Extends a plan built over a shorter horizon to `steps + 1` states: everything waits where
/// it is.
pub fn pad_to(steps: &mut Vec<PlanStep>, last: usize) {
    while let Some(prev) = steps.last().filter(|s| s.t < last).cloned() {
        let mut next = prev;
        next.t += 1;
        for e in &mut next.end_effectors {
            e.action = Action::Move;
            e.delivery = None;
        }
        steps.push(next);
    }
}

/// Tolerance for "on its target" when reading a plan (m).
const AT_TARGET_TOLERANCE_M: f64 = 1e-5;

/// First step from which every delivery rests on its target, not held, to the end.
pub(crate) fn completion_step(scene: &Scene, steps: &[PlanStep]) -> Option<usize> {
    let done = |s: &PlanStep| {
        scene.deliveries.iter().enumerate().all(|(j, d)| {
            let held = s
                .end_effectors
                .iter()
                .any(|e| e.action.is_grasping() && e.delivery.as_deref() == Some(d.name.as_str()));
            !held && (s.deliveries[j] - d.target).abs().max_element() <= AT_TARGET_TOLERANCE_M
        })
    };
    let last_not_done = steps.iter().rposition(|s| !done(s));
    match last_not_done {
        None => Some(0),
        Some(t) if t + 1 < steps.len() => Some(t + 1),
        Some(_) => None,
    }
}
