//! A constructive plan: the first gripper takes the deliveries one by one, in the order that
//! needs the fewest steps, lifting each above everything in its way, travelling straight and
//! setting it down. It is what a person would program by hand, and it is often far from
//! optimal, but it is a real, verified plan: as a MIP start it hands branch and bound an
//! incumbent from the first node, and its completion step bounds the optimal one, so the
//! model's horizon can be cut to it.
//!
//! With buffer zones, one delivery may first be set down in a zone and taken to its target
//! last but where the order puts it: that is how a swap or a ring of targets gets a start. Of
//! every plan tried, the shortest whose segments are collision-free
//! ([`crate::verify::collisions`]) is the start.
//!
//! It gives up (returns `None`) where lifting over everything is impossible (a wall too tall,
//! a shelf overhead): the solver then starts from nothing, as it would anyway.

use glam::DVec3;

use crate::analysis::bounds::chebyshev_steps;
use crate::plan::{Action, EndEffectorState, PlanStep};
use crate::scene::{grasp_offset_off, grasp_offset_on, Scene};

use super::transfers::Transfer;

/// Gap kept above the highest box when travelling over it (m).
pub(crate) const TRAVEL_CLEARANCE_M: f64 = 0.005;

/// The most deliveries whose orders are all tried (5! = 120).
const MAX_ORDERED_DELIVERIES: usize = 5;

/// Builds the state sequence as the gripper moves.
struct Tape<'a> {
    scene: &'a Scene,
    steps: Vec<PlanStep>,
}

impl Tape<'_> {
    fn last(&self) -> &PlanStep {
        &self.steps[self.steps.len() - 1]
    }

    /// Moves gripper 0 in a straight line to `to` at top speed, in whole steps; the last
    /// state gets `final_action`, the others `action`. A held delivery follows at `offset`.
    fn travel(
        &mut self,
        to: DVec3,
        action: Action,
        final_action: Action,
        held: Option<(usize, DVec3, DVec3)>,
    ) {
        let ee = &self.scene.end_effectors[0];
        let from = self.last().end_effectors[0].position;
        let k = chebyshev_steps(from, to, ee.max_speed, self.scene.planning.dt);
        for s in 1..=k {
            let p = if s == k {
                to
            } else {
                from + (to - from) * (s as f64 / k as f64)
            };
            let mut next = self.last().clone();
            next.t += 1;
            let act = if s == k { final_action } else { action };
            next.end_effectors[0] = EndEffectorState {
                position: p,
                action: act,
                delivery: held.map(|(j, _, _)| self.scene.deliveries[j].name.clone()),
            };
            if let Some((j, on, off)) = held {
                next.deliveries[j] = match act {
                    Action::Carry => p - on,
                    Action::Place | Action::SetDown => p - off,
                    Action::Pick | Action::Move => next.deliveries[j],
                };
            }
            if act == Action::Move {
                next.end_effectors[0].delivery = None;
            }
            self.steps.push(next);
        }
    }
}

/// The highest top of every obstacle and every resting delivery but `skip` (m).
pub(crate) fn highest_top(scene: &Scene, deliveries: &[DVec3], skip: Option<usize>) -> f64 {
    let obstacles = scene.obstacles.iter().map(|o| o.center.z + 0.5 * o.size.z);
    let resting = deliveries
        .iter()
        .enumerate()
        .filter(|(j, _)| Some(*j) != skip)
        .map(|(j, p)| p.z + scene.deliveries[j].half_size().z);
    obstacles.chain(resting).fold(0.0, f64::max)
}

/// The plan for one sequence of legs, or `None` where it cannot lift high enough.
fn lift_legs(scene: &Scene, legs: &[Transfer]) -> Option<Vec<PlanStep>> {
    let ee = &scene.end_effectors[0];
    let ceiling = scene.workspace.max.z - ee.half_size().z;
    let first = PlanStep::start(scene);
    let mut tape = Tape {
        scene,
        steps: vec![first],
    };
    for &Transfer { j, to, release } in legs {
        let d = &scene.deliveries[j];
        let (on, off) = (grasp_offset_on(ee, d), grasp_offset_off(ee, d));
        let pick = tape.last().deliveries[j] + off;
        let place = to + off;
        let resting = tape.last().deliveries.clone();
        // Travelling empty: the gripper's bottom clears every top.
        let free_z = highest_top(scene, &resting, None) + TRAVEL_CLEARANCE_M + ee.half_size().z;
        // Carrying: the delivery's bottom clears every other top.
        let carry_z =
            highest_top(scene, &resting, Some(j)) + TRAVEL_CLEARANCE_M + on.z + d.half_size().z;
        if free_z > ceiling || carry_z > ceiling || pick.z > ceiling || place.z > ceiling {
            return None;
        }
        let here = tape.last().end_effectors[0].position;
        let mut up = free_z.max(here.z);
        let (dt, speed) = (scene.planning.dt, ee.max_speed);
        let empty_segments = chebyshev_steps(here, here.with_z(up), speed, dt)
            + chebyshev_steps(here.with_z(up), pick.with_z(up), speed, dt)
            + chebyshev_steps(pick.with_z(up), pick, speed, dt);
        if tape.last().end_effectors[0].action.is_release() && empty_segments < 3 {
            // From a release to the next pick in fewer than three moves: the delivery held at
            // the release (and the one held at the pick) ties the gripper's regions to its own
            // (Eqs. 31–32), and such a short path shares no region at consecutive steps
            // (Eqs. 22–23). Rise, travel and descend instead.
            up = here.z.max(pick.z) + TRAVEL_CLEARANCE_M;
            if up > ceiling {
                return None;
            }
        }
        tape.travel(
            DVec3::new(here.x, here.y, up),
            Action::Move,
            Action::Move,
            None,
        );
        tape.travel(
            DVec3::new(pick.x, pick.y, up),
            Action::Move,
            Action::Move,
            None,
        );
        if tape.last().end_effectors[0].position == pick {
            // Already there: this state becomes the pick step.
            let last = tape.steps.len() - 1;
            tape.steps[last].end_effectors[0] = EndEffectorState {
                position: pick,
                action: Action::Pick,
                delivery: Some(d.name.clone()),
            };
        } else {
            tape.travel(pick, Action::Move, Action::Pick, None);
            let last = tape.steps.len() - 1;
            tape.steps[last].end_effectors[0].delivery = Some(d.name.clone());
        }
        let lift = carry_z.max(pick.z);
        let held = Some((j, on, off));
        tape.travel(
            DVec3::new(pick.x, pick.y, lift),
            Action::Carry,
            Action::Carry,
            held,
        );
        tape.travel(
            DVec3::new(place.x, place.y, lift),
            Action::Carry,
            Action::Carry,
            held,
        );
        if tape.last().end_effectors[0].position == place {
            return None; // a grasp must end with a place step one move later
        }
        tape.travel(place, Action::Carry, release, held);
    }
    Some(tape.steps)
}

/// Every order of `items` (all permutations), or just `items` past the enumeration cap.
pub(crate) fn orders(items: &[usize]) -> Vec<Vec<usize>> {
    if items.len() > MAX_ORDERED_DELIVERIES {
        return vec![items.to_vec()];
    }
    let mut out = Vec::new();
    crate::analysis::schedule::permutations(&mut items.to_vec(), 0, &mut |o| out.push(o.to_vec()));
    out
}

/// The shortest constructive plan over every order, with its completion step, padded (the
/// gripper waits) to `steps + 1` states; `None` if none fits in `steps` or none exists.
pub fn constructive_plan(scene: &Scene, steps: usize) -> Option<(Vec<PlanStep>, usize)> {
    let to_move = scene.deliveries_to_move();
    let mut plans: Vec<Vec<PlanStep>> = super::transfers::candidates(scene, &orders(&to_move))
        .iter()
        .filter_map(|legs| lift_legs(scene, legs))
        .collect();
    // Shortest first (stable: the first order of equal length wins, as before).
    plans.sort_by_key(Vec::len);
    let mut plan = plans
        .into_iter()
        .find(|p| crate::verify::collisions(scene, p).is_empty())?;
    let completion = plan.len() - 1;
    if completion > steps {
        return None;
    }
    crate::plan::pad_to(&mut plan, steps);
    Some((plan, completion))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::{Model, ModelOptions};
    use crate::plan::Plan;
    use crate::solver::{SolveStatus, SolverKind};

    #[test]
    fn the_constructive_plan_is_verified_and_a_valid_mip_start() {
        // Where nothing can be lifted over everything, the heuristic gives up, as documented.
        for name in ["low-shelf", "tall-wall"] {
            let scene = crate::test_support::scene(name);
            assert!(constructive_plan(&scene, scene.steps()).is_none(), "{name}");
        }
        for name in [
            "two-deliveries-wall",
            "three-deliveries",
            "one-delivery",
            "lift-through",
            "swap",
            "ring",
        ] {
            let scene = crate::test_support::scene(name);
            let (steps, completion) = constructive_plan(&scene, scene.steps())
                .unwrap_or_else(|| panic!("{name}: no constructive plan"));
            assert!(
                completion >= crate::analysis::bounds::step_bounds(&scene, true).completion,
                "{name}"
            );
            // As a plan of the scene, it passes the verifier.
            let plan = Plan {
                format: crate::plan::PLAN_FORMAT.into(),
                status: SolveStatus::Feasible,
                model: Model::Hard,
                printed_hard: false,
                solver: SolverKind::Highs,
                dt: scene.planning.dt,
                objective: None,
                j_time: Some(completion as f64 / (scene.steps() + 1) as f64),
                j_dist: None,
                j_route: None,
                completion_step: Some(completion),
                stats: Default::default(),
                verified: false,
                violations: Vec::new(),
                reasons: Vec::new(),
                message: None,
                steps: steps.clone(),
            };
            let verdict = crate::verify::verify(&scene, &plan);
            assert!(verdict.is_valid(), "{name}: {:?}", verdict.violations);
            // As a MIP start, it satisfies every row of every model with the horizon cut to it.
            for model in [Model::Baseline, Model::Hard, Model::HardSoft] {
                let f = crate::formulation::build(
                    &scene,
                    ModelOptions {
                        model,
                        printed_hard: false,
                        tightened: true,
                        horizon: Some(completion),
                    },
                )
                .expect("builds");
                let x = crate::formulation::assignment(&scene, &f, &steps[..=completion]);
                assert!(
                    x.is_some(),
                    "{name} {model:?}: the constructive plan is not a MIP start"
                );
            }
        }
    }
}
