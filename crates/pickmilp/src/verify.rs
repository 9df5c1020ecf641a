//! The independent verifier: checks a plan against the scene's geometry, never against the
//! MILP. A solver's answer is trusted only once it passes here (as microlp checks its
//! answers against a shadow model): bounds, speed limits, grasp geometry, deliveries moving
//! only while held, every straight segment collision-free for every pair of boxes by an exact
//! segment-versus-Minkowski-box test, every delivery on its target, J_time recomputed.

use glam::DVec3;

use crate::geometry::{segment_penetration, Aabb};
use crate::plan::{Action, Plan, PLAN_FORMAT};
use crate::scene::{grasp_offset_off, grasp_offset_on, Scene};

/// How far (m) a position may be from where it should be and still count as there: solver
/// feasibility tolerances (about 1e-7 to 1e-6 on rows whose big-M is under a metre) stay
/// well below it, and it is far below anything physical.
pub const POSITION_TOLERANCE_M: f64 = 1e-5;

/// How deep (m) two boxes may overlap and still count as touching.
pub const COLLISION_TOLERANCE_M: f64 = 1e-5;

/// One thing wrong with a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanViolation {
    /// The step (or the first step of the segment) where it happens.
    pub t: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for PlanViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.t {
            Some(t) => write!(f, "t={t}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// The verifier's verdict: empty means the plan is valid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Verification {
    /// Everything found wrong, in step order per check.
    pub violations: Vec<PlanViolation>,
}

impl Verification {
    /// Whether the plan passed.
    pub fn is_valid(&self) -> bool {
        self.violations.is_empty()
    }

    fn push(&mut self, t: Option<usize>, message: String) {
        // Keep reports readable: a broken plan can break the same rule at every step.
        if self.violations.len() < MAX_REPORTED {
            self.violations.push(PlanViolation { t, message });
        }
    }
}

/// The most violations reported for one plan.
const MAX_REPORTED: usize = 50;

/// A box in the world at one step: name, centre, half size.
struct Body<'a> {
    name: &'a str,
    center: DVec3,
    half: DVec3,
}

/// Checks `plan` against `scene`.
pub fn verify(scene: &Scene, plan: &Plan) -> Verification {
    let mut out = Verification::default();
    let n = scene.steps();
    if plan.format != PLAN_FORMAT {
        out.push(
            None,
            format!("format is \"{}\", expected \"{PLAN_FORMAT}\"", plan.format),
        );
        return out;
    }
    if !plan.status.has_solution() {
        out.push(
            None,
            format!("status {} carries no plan", plan.status.name()),
        );
        return out;
    }
    if plan.steps.len() != n + 1 {
        out.push(
            None,
            format!("{} steps, the scene needs {}", plan.steps.len(), n + 1),
        );
        return out;
    }
    let n_ee = scene.end_effectors.len();
    let n_dlv = scene.deliveries.len();
    for (t, step) in plan.steps.iter().enumerate() {
        if step.t != t || step.end_effectors.len() != n_ee || step.deliveries.len() != n_dlv {
            out.push(
                Some(t),
                "step has the wrong index or the wrong number of grippers or deliveries".into(),
            );
            return out;
        }
        let finite = step.end_effectors.iter().all(|e| e.position.is_finite())
            && step.deliveries.iter().all(|d| d.is_finite());
        if !finite {
            out.push(Some(t), "a position is not finite".into());
            return out;
        }
    }
    if (plan.dt - scene.planning.dt).abs() > 1e-12 {
        out.push(
            None,
            format!(
                "dt {} differs from the scene's {}",
                plan.dt, scene.planning.dt
            ),
        );
    }
    let delivery_index = |name: &Option<String>| -> Option<usize> {
        name.as_deref()
            .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
    };
    let close = |a: DVec3, b: DVec3| (a - b).abs().max_element() <= POSITION_TOLERANCE_M;

    // Start.
    let first = &plan.steps[0];
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        if !close(first.end_effectors[i].position, ee.start) {
            out.push(
                Some(0),
                format!("{} does not start at its start position", ee.name),
            );
        }
    }
    for (j, d) in scene.deliveries.iter().enumerate() {
        if !close(first.deliveries[j], d.start) {
            out.push(
                Some(0),
                format!("{} does not start at its start position", d.name),
            );
        }
    }

    // Workspace and speed.
    let ws = &scene.workspace;
    for step in &plan.steps {
        for (i, ee) in scene.end_effectors.iter().enumerate() {
            let b = Aabb {
                center: step.end_effectors[i].position,
                half_size: ee.half_size(),
            };
            if !b.is_inside(ws.min, ws.max, POSITION_TOLERANCE_M) {
                out.push(Some(step.t), format!("{} leaves the workspace", ee.name));
            }
        }
        for (j, d) in scene.deliveries.iter().enumerate() {
            let b = Aabb {
                center: step.deliveries[j],
                half_size: d.half_size(),
            };
            if !b.is_inside(ws.min, ws.max, POSITION_TOLERANCE_M) {
                out.push(Some(step.t), format!("{} leaves the workspace", d.name));
            }
        }
    }
    for t in 0..n {
        for (i, ee) in scene.end_effectors.iter().enumerate() {
            let moved = (plan.steps[t + 1].end_effectors[i].position
                - plan.steps[t].end_effectors[i].position)
                .abs();
            let limit = ee.max_speed * scene.planning.dt;
            for a in 0..3 {
                if moved[a] > limit[a] + POSITION_TOLERANCE_M {
                    out.push(
                        Some(t),
                        format!(
                            "{} moves {:.4} m along axis {a} in one step, above its limit {:.4} m",
                            ee.name, moved[a], limit[a]
                        ),
                    );
                }
            }
        }
    }

    // Actions, grasp geometry and who holds what.
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        for t in 0..=n {
            let state = &plan.steps[t].end_effectors[i];
            let prev = (t > 0).then(|| &plan.steps[t - 1].end_effectors[i]);
            let j = delivery_index(&state.delivery);
            if state.action == Action::Move {
                if state.delivery.is_some() {
                    out.push(Some(t), format!("{} moves but names a delivery", ee.name));
                }
                if prev.is_some_and(|p| p.action.is_grasping()) {
                    out.push(Some(t), format!("{} lets go without a place step", ee.name));
                }
                continue;
            }
            let Some(j) = j else {
                out.push(
                    Some(t),
                    format!(
                        "{} {:?} names no delivery of the scene",
                        ee.name, state.action
                    ),
                );
                continue;
            };
            let dlv = &scene.deliveries[j];
            let same_as_prev = prev
                .is_some_and(|p| p.action.is_grasping() && delivery_index(&p.delivery) == Some(j));
            let offset = match state.action {
                Action::Pick => {
                    if prev.is_some_and(|p| p.action.is_grasping()) {
                        out.push(
                            Some(t),
                            format!(
                                "{} picks {} while still holding a delivery",
                                ee.name, dlv.name
                            ),
                        );
                    }
                    grasp_offset_off(ee, dlv)
                }
                Action::Carry => {
                    if !same_as_prev {
                        out.push(
                            Some(t),
                            format!("{} carries {} without having picked it", ee.name, dlv.name),
                        );
                    }
                    grasp_offset_on(ee, dlv)
                }
                Action::Place => {
                    if !same_as_prev {
                        out.push(
                            Some(t),
                            format!("{} places {} without holding it", ee.name, dlv.name),
                        );
                    }
                    grasp_offset_off(ee, dlv)
                }
                Action::Move => DVec3::ZERO,
            };
            if state.action.is_grasping() && t == n {
                out.push(
                    Some(t),
                    format!("{} still holds {} at the last step", ee.name, dlv.name),
                );
            }
            if !close(state.position, plan.steps[t].deliveries[j] + offset) {
                out.push(
                    Some(t),
                    format!(
                        "{} is not in grasp position over {} ({:?})",
                        ee.name, dlv.name, state.action
                    ),
                );
            }
        }
    }
    for t in 0..=n {
        for (j, d) in scene.deliveries.iter().enumerate() {
            let holders = plan.steps[t]
                .end_effectors
                .iter()
                .filter(|e| e.action.is_grasping() && delivery_index(&e.delivery) == Some(j))
                .count();
            if holders > 1 {
                out.push(Some(t), format!("{} is held by {holders} grippers", d.name));
            }
            if t < n
                && !close(plan.steps[t + 1].deliveries[j], plan.steps[t].deliveries[j])
                && holders == 0
            {
                out.push(
                    Some(t),
                    format!("{} moves while no gripper holds it", d.name),
                );
            }
        }
    }

    // Every delivery on its target at the end, and J_time.
    let last = &plan.steps[n];
    for (j, d) in scene.deliveries.iter().enumerate() {
        if !close(last.deliveries[j], d.target) {
            out.push(Some(n), format!("{} does not end on its target", d.name));
        }
    }
    let done_at = |t: usize| {
        scene.deliveries.iter().enumerate().all(|(j, d)| {
            let held = plan.steps[t]
                .end_effectors
                .iter()
                .any(|e| e.action.is_grasping() && delivery_index(&e.delivery) == Some(j));
            !held && close(plan.steps[t].deliveries[j], d.target)
        })
    };
    let completion = (0..=n).rev().take_while(|&t| done_at(t)).last();
    match completion {
        Some(c) => {
            let j_time = c as f64 / (n + 1) as f64;
            if plan.completion_step != Some(c) {
                out.push(
                    None,
                    format!(
                        "completion step is {c}, the plan says {:?}",
                        plan.completion_step
                    ),
                );
            }
            if plan.j_time.is_none_or(|j| (j - j_time).abs() > 1e-9) {
                out.push(
                    None,
                    format!("J_time is {j_time:.6}, the plan says {:?}", plan.j_time),
                );
            }
        }
        None => out.push(
            Some(n),
            "not every delivery rests on its target at the end".into(),
        ),
    }

    // Collisions along every segment, for every pair.
    for v in collisions(scene, &plan.steps) {
        out.push(v.t, v.message);
    }
    out
}

/// Every collision of two boxes along the straight segments between consecutive `steps`: each
/// pair of grippers, deliveries and obstacles (obstacles never with each other), by the exact
/// segment-versus-Minkowski-box test. Empty: collision-free.
pub fn collisions(scene: &Scene, steps: &[crate::plan::PlanStep]) -> Vec<PlanViolation> {
    let mut out = Verification::default();
    let n_ee = scene.end_effectors.len();
    let n_dlv = scene.deliveries.len();
    let bodies = |s: usize| -> Vec<Body<'_>> {
        let step = &steps[s];
        let mut v = Vec::new();
        for (i, ee) in scene.end_effectors.iter().enumerate() {
            v.push(Body {
                name: &ee.name,
                center: step.end_effectors[i].position,
                half: ee.half_size(),
            });
        }
        for (j, d) in scene.deliveries.iter().enumerate() {
            v.push(Body {
                name: &d.name,
                center: step.deliveries[j],
                half: d.half_size(),
            });
        }
        for o in &scene.obstacles {
            v.push(Body {
                name: &o.name,
                center: o.center,
                half: 0.5 * o.size,
            });
        }
        v
    };
    for t in 0..steps.len().saturating_sub(1) {
        let (from, to) = (bodies(t), bodies(t + 1));
        // Obstacles never collide with each other; every other pair is checked.
        let movable = n_ee + n_dlv;
        for a in 0..movable {
            for b in (a + 1)..from.len() {
                let depth = segment_penetration(
                    from[a].center - from[b].center,
                    to[a].center - to[b].center,
                    from[a].half + from[b].half,
                );
                if depth > COLLISION_TOLERANCE_M {
                    out.push(
                        Some(t),
                        format!(
                            "{} and {} collide between t={t} and t={} ({:.4} m deep)",
                            from[a].name,
                            from[b].name,
                            t + 1,
                            depth
                        ),
                    );
                }
            }
        }
    }
    out.violations
}
