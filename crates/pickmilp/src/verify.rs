//! The independent verifier: checks a plan against the scene's geometry, never against the
//! MILP. A solver's answer is trusted only once it passes here (as microlp checks its
//! answers against a shadow model). One check per property: the plan's shape, the start,
//! the workspace, the speed limits, the grasps (actions and geometry), deliveries resting
//! unless held, every delivery on its target with J_time recomputed, and every straight
//! segment collision-free for every pair of boxes by an exact segment-versus-Minkowski-box
//! test. It knows the scene, the plan and the geometry, nothing else (`cargo xtask layering`).

use glam::DVec3;

use crate::geometry::{segment_penetration, Aabb};
use crate::plan::{Action, ObjectRef, Plan, PlanStep, PLAN_FORMAT};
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
    /// The boxes it is about, where the check names them (the two boxes of a collision), so
    /// that a viewer can draw them in red at that step.
    pub objects: Vec<ObjectRef>,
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
        self.push_about(t, Vec::new(), message);
    }

    fn push_about(&mut self, t: Option<usize>, objects: Vec<ObjectRef>, message: String) {
        // Keep reports readable: a broken plan can break the same rule at every step.
        if self.violations.len() < MAX_REPORTED {
            self.violations.push(PlanViolation {
                t,
                message,
                objects,
            });
        }
    }
}

/// The most violations reported for one plan.
const MAX_REPORTED: usize = 50;

/// Checks `plan` against `scene`.
pub fn verify(scene: &Scene, plan: &Plan) -> Verification {
    let mut out = Verification::default();
    if !check_shape(scene, plan, &mut out) {
        return out;
    }
    check_start(scene, &plan.steps, &mut out);
    check_workspace(scene, &plan.steps, &mut out);
    check_speeds(scene, &plan.steps, &mut out);
    check_grasps(scene, &plan.steps, &mut out);
    check_releases(scene, &plan.steps, &mut out);
    check_rest(scene, &plan.steps, &mut out);
    check_targets_and_j_time(scene, plan, &mut out);
    for v in collisions(scene, &plan.steps) {
        out.push_about(v.t, v.objects, v.message);
    }
    out
}

/// The format, a status with a plan, N + 1 well-formed steps with finite positions, the
/// scene's dt. `false` when the rest cannot be checked.
fn check_shape(scene: &Scene, plan: &Plan, out: &mut Verification) -> bool {
    let n = scene.steps();
    if plan.format != PLAN_FORMAT {
        out.push(
            None,
            format!("format is \"{}\", expected \"{PLAN_FORMAT}\"", plan.format),
        );
        return false;
    }
    if !plan.status.has_solution() {
        out.push(
            None,
            format!("status {} carries no plan", plan.status.name()),
        );
        return false;
    }
    if plan.steps.len() != n + 1 {
        out.push(
            None,
            format!("{} steps, the scene needs {}", plan.steps.len(), n + 1),
        );
        return false;
    }
    let (n_ee, n_dlv) = (scene.end_effectors.len(), scene.deliveries.len());
    for (t, step) in plan.steps.iter().enumerate() {
        if step.t != t || step.end_effectors.len() != n_ee || step.deliveries.len() != n_dlv {
            out.push(
                Some(t),
                "step has the wrong index or the wrong number of grippers or deliveries".into(),
            );
            return false;
        }
        let finite = step.end_effectors.iter().all(|e| e.position.is_finite())
            && step.deliveries.iter().all(|d| d.is_finite());
        if !finite {
            out.push(Some(t), "a position is not finite".into());
            return false;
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
    true
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).abs().max_element() <= POSITION_TOLERANCE_M
}

fn delivery_index(scene: &Scene, name: &Option<String>) -> Option<usize> {
    name.as_deref()
        .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
}

/// Everything starts where the scene says.
fn check_start(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    let first = &steps[0];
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
}

/// Every box stays inside the workspace at every step.
fn check_workspace(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    let ws = &scene.workspace;
    for step in steps {
        let boxes = scene
            .end_effectors
            .iter()
            .zip(&step.end_effectors)
            .map(|(ee, s)| (&ee.name, Aabb::from_center_half(s.position, ee.half_size())))
            .chain(
                scene
                    .deliveries
                    .iter()
                    .zip(&step.deliveries)
                    .map(|(d, &p)| (&d.name, Aabb::from_center_half(p, d.half_size()))),
            );
        for (name, b) in boxes {
            if !b.is_inside(ws.min, ws.max, POSITION_TOLERANCE_M) {
                out.push(Some(step.t), format!("{name} leaves the workspace"));
            }
        }
    }
}

/// No gripper moves more than `v̄ Δt` along an axis in one step.
fn check_speeds(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    for t in 0..steps.len() - 1 {
        for (i, ee) in scene.end_effectors.iter().enumerate() {
            let moved =
                (steps[t + 1].end_effectors[i].position - steps[t].end_effectors[i].position).abs();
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
}

/// Actions follow each other as a grasp does (pick, carry…, place), name a delivery of the
/// scene, and put the gripper in grasp position over it.
fn check_grasps(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    let n = steps.len() - 1;
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        for t in 0..=n {
            let state = &steps[t].end_effectors[i];
            let prev = (t > 0).then(|| &steps[t - 1].end_effectors[i]);
            if state.action == Action::Move {
                if state.delivery.is_some() {
                    out.push(Some(t), format!("{} moves but names a delivery", ee.name));
                }
                if prev.is_some_and(|p| p.action.is_grasping()) {
                    out.push(Some(t), format!("{} lets go without a place step", ee.name));
                }
                continue;
            }
            let Some(j) = delivery_index(scene, &state.delivery) else {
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
            let same_as_prev = prev.is_some_and(|p| {
                p.action.is_grasping() && delivery_index(scene, &p.delivery) == Some(j)
            });
            let (offset, problem) = match state.action {
                Action::Pick => (
                    grasp_offset_off(ee, dlv),
                    prev.is_some_and(|p| p.action.is_grasping()).then(|| {
                        format!(
                            "{} picks {} while still holding a delivery",
                            ee.name, dlv.name
                        )
                    }),
                ),
                Action::Carry => (
                    grasp_offset_on(ee, dlv),
                    (!same_as_prev).then(|| {
                        format!("{} carries {} without having picked it", ee.name, dlv.name)
                    }),
                ),
                Action::Place | Action::SetDown => (
                    grasp_offset_off(ee, dlv),
                    (!same_as_prev)
                        .then(|| format!("{} places {} without holding it", ee.name, dlv.name)),
                ),
                Action::Move => (DVec3::ZERO, None),
            };
            if let Some(problem) = problem {
                out.push(Some(t), problem);
            }
            if state.action.is_grasping() && t == n {
                out.push(
                    Some(t),
                    format!("{} still holds {} at the last step", ee.name, dlv.name),
                );
            }
            if !close(state.position, steps[t].deliveries[j] + offset) {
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
}

/// Where a grasp ends: a `place` puts the delivery on its target, a `set_down` inside a buffer
/// zone that fits it, resting on the zone's floor. Nothing is released anywhere else.
fn check_releases(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    for step in steps {
        for (ee, state) in scene.end_effectors.iter().zip(&step.end_effectors) {
            let Some(j) = delivery_index(scene, &state.delivery) else {
                continue;
            };
            let (d, at) = (&scene.deliveries[j], step.deliveries[j]);
            match state.action {
                Action::Place if !close(at, d.target) => out.push(
                    Some(step.t),
                    format!(
                        "{} places {} off its target (a set-down elsewhere must be in a buffer zone)",
                        ee.name, d.name
                    ),
                ),
                Action::SetDown if scene.zone_holding(j, at, POSITION_TOLERANCE_M).is_none() => out.push(
                    Some(step.t),
                    format!(
                        "{} sets {} down outside every buffer zone that fits it (or not on the zone's floor)",
                        ee.name, d.name
                    ),
                ),
                _ => {}
            }
        }
    }
}

/// A delivery is held by at most one gripper, and moves only over a segment it is held at.
fn check_rest(scene: &Scene, steps: &[PlanStep], out: &mut Verification) {
    let n = steps.len() - 1;
    for t in 0..=n {
        for (j, d) in scene.deliveries.iter().enumerate() {
            let holders = steps[t]
                .end_effectors
                .iter()
                .filter(|e| e.action.is_grasping() && delivery_index(scene, &e.delivery) == Some(j))
                .count();
            if holders > 1 {
                out.push(Some(t), format!("{} is held by {holders} grippers", d.name));
            }
            if t < n && !close(steps[t + 1].deliveries[j], steps[t].deliveries[j]) && holders == 0 {
                out.push(
                    Some(t),
                    format!("{} moves while no gripper holds it", d.name),
                );
            }
        }
    }
}

/// Every delivery ends on its target, and the plan's completion step and J_time are the ones
/// its states give.
fn check_targets_and_j_time(scene: &Scene, plan: &Plan, out: &mut Verification) {
    let steps = &plan.steps;
    let n = steps.len() - 1;
    for (j, d) in scene.deliveries.iter().enumerate() {
        if !close(steps[n].deliveries[j], d.target) {
            out.push(Some(n), format!("{} does not end on its target", d.name));
        }
    }
    let done_at = |t: usize| {
        scene.deliveries.iter().enumerate().all(|(j, d)| {
            let held = steps[t]
                .end_effectors
                .iter()
                .any(|e| e.action.is_grasping() && delivery_index(scene, &e.delivery) == Some(j));
            !held && close(steps[t].deliveries[j], d.target)
        })
    };
    let Some(c) = (0..=n).rev().take_while(|&t| done_at(t)).last() else {
        out.push(
            Some(n),
            "not every delivery rests on its target at the end".into(),
        );
        return;
    };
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

/// A box in the world at one step: which it is, name, centre, half size.
struct Body<'a> {
    object: ObjectRef,
    name: &'a str,
    center: DVec3,
    half: DVec3,
}

/// Every box of `scene` at `step`: grippers, deliveries, obstacles.
fn bodies<'a>(scene: &'a Scene, step: &PlanStep) -> Vec<Body<'a>> {
    let grippers = scene
        .end_effectors
        .iter()
        .zip(&step.end_effectors)
        .enumerate()
        .map(|(i, (ee, s))| Body {
            object: ObjectRef::EndEffector(i),
            name: &ee.name,
            center: s.position,
            half: ee.half_size(),
        });
    let deliveries = scene
        .deliveries
        .iter()
        .zip(&step.deliveries)
        .enumerate()
        .map(|(j, (d, &p))| Body {
            object: ObjectRef::Delivery(j),
            name: &d.name,
            center: p,
            half: d.half_size(),
        });
    let obstacles = scene.obstacles.iter().enumerate().map(|(k, o)| Body {
        object: ObjectRef::Obstacle(k),
        name: &o.name,
        center: o.center,
        half: 0.5 * o.size,
    });
    grippers.chain(deliveries).chain(obstacles).collect()
}

/// Every collision of two boxes along the straight segments between consecutive `steps`: each
/// pair of grippers, deliveries and obstacles (obstacles never with each other), by the exact
/// segment-versus-Minkowski-box test. Empty: collision-free. The constructive starts check
/// themselves with it too.
pub fn collisions(scene: &Scene, steps: &[PlanStep]) -> Vec<PlanViolation> {
    let mut out = Verification::default();
    let movable = scene.end_effectors.len() + scene.deliveries.len();
    for t in 0..steps.len().saturating_sub(1) {
        let (from, to) = (bodies(scene, &steps[t]), bodies(scene, &steps[t + 1]));
        for a in 0..movable {
            for b in (a + 1)..from.len() {
                let depth = segment_penetration(
                    from[a].center - from[b].center,
                    to[a].center - to[b].center,
                    from[a].half + from[b].half,
                );
                if depth > COLLISION_TOLERANCE_M {
                    out.push_about(
                        Some(t),
                        vec![from[a].object, from[b].object],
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
