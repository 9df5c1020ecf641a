//! A joined plan whose grippers meet, mended by waiting: one gripper holds still for a few steps
//! somewhere in its own plan, and the others keep theirs.
//!
//! Why: the parts of a split schedule ([`super`]) are planned each without the others.
//! Where two paths cross at the same steps (both grippers over the same wall), the joined plan
//! collides. The gripper with slack can usually let the other pass by waiting. Its path, so its
//! J_dist, stays as it was, and so does the completion where the wait fits in its slack.
//! Planned again among the others' fixed plans, the same gripper takes 1.7–3.7 s of branch and
//! bound (two grippers, three deliveries, `docs/speed.md`); the waits are tried in milliseconds.
//!
//! Exact: a candidate counts only when its column values ([`crate::formulation::assignment`])
//! meet every bound and row of the restricted model. It is then one of the schedule's plans. The
//! split's bound, not this plan, is what proves a schedule's optimum.

use super::ScheduleModel;
use crate::plan::{Action, EndEffectorState, PlanStep};
use crate::start::MILP_CHECK_TOLERANCE;

/// How far apart two positions of a solver's plan may be and still be one (m): a solver leaves
/// a gripper that stays where it is within its tolerances of where it was.
const IDLE_TOLERANCE_M: f64 = 1e-7;

/// The most steps one wait may last: past it, a gripper that waits usually completes later
/// than the schedule allows, and each candidate costs a check of every row.
const MAX_WAIT_STEPS: usize = 8;

/// The cheapest plan of `model.milp` (the model restricted to one schedule) in which one
/// gripper of `joined` (the parts' plans read together, `steps + 1` states) waits after one of
/// its steps, for the fewest steps that give any plan, below `below` (the incumbent). The steps
/// it waits are taken from the idle ones nearest that step on one side, so its work keeps its
/// length. The deliveries the schedule gives a gripper wait with it. A wait whose boxes collide
/// (the verifier's test) is not tried further. `None` when no such wait gives a plan.
pub(super) fn waiting_plan(
    model: &ScheduleModel<'_>,
    joined: &[PlanStep],
    below: Option<f64>,
) -> Option<(f64, Vec<f64>)> {
    let ScheduleModel {
        scene,
        f,
        milp,
        schedule: carried,
    } = *model;
    for steps_waited in 1..=MAX_WAIT_STEPS {
        let mut best: Option<(f64, Vec<f64>)> = None;
        for (gripper, own) in carried.iter().enumerate() {
            let idle = idle_steps(joined, gripper, own);
            for at in 0..joined.len() {
                for later in [true, false] {
                    let wait = Wait {
                        gripper,
                        own,
                        at,
                        steps: steps_waited,
                        later,
                    };
                    let Some(steps) = waited(joined, &wait, &idle) else {
                        continue;
                    };
                    if !crate::verify::collisions(scene, &steps).is_empty() {
                        continue;
                    }
                    let Some(x) = crate::formulation::assignment(scene, f, &steps) else {
                        continue;
                    };
                    if !milp.check(&x, MILP_CHECK_TOLERANCE).is_empty() {
                        continue;
                    }
                    let objective = milp.objective_value(&x);
                    let better = [below, best.as_ref().map(|(o, _)| *o)]
                        .into_iter()
                        .flatten()
                        .all(|c| objective < c);
                    if better {
                        best = Some((objective, x));
                    }
                }
            }
        }
        if best.is_some() {
            return best;
        }
    }
    None
}

/// The steps at which gripper `i` (with the deliveries in `own`) only holds its state of the
/// step before: dropping one shifts the rest of its plan a step earlier.
fn idle_steps(steps: &[PlanStep], i: usize, own: &[usize]) -> Vec<usize> {
    (1..steps.len())
        .filter(|&t| {
            let (a, b) = (&steps[t - 1], &steps[t]);
            let same = |p: glam::DVec3, q: glam::DVec3| p.distance(q) <= IDLE_TOLERANCE_M;
            holding(&a.end_effectors[i]).is_some_and(|h| {
                let e = &b.end_effectors[i];
                (h.action, &h.delivery) == (e.action, &e.delivery) && same(h.position, e.position)
            }) && own.iter().all(|&j| same(a.deliveries[j], b.deliveries[j]))
        })
        .collect()
}

/// One wait: gripper `gripper` (and the deliveries in `own`) holds its state of step `at` for
/// `steps` more steps, and as many of its idle steps nearest `at` on one side are dropped
/// (`later`: after it, so the steps between come later; else before it, so they come earlier).
struct Wait<'a> {
    gripper: usize,
    own: &'a [usize],
    at: usize,
    steps: usize,
    later: bool,
}

/// `steps` with `wait` in them (`idle`: the gripper's idle steps, [`idle_steps`]); the other
/// grippers as they were. `None` where there are not so many idle steps there, or the state of
/// `at` cannot be held ([`holding`]).
fn waited(steps: &[PlanStep], wait: &Wait<'_>, idle: &[usize]) -> Option<Vec<PlanStep>> {
    let Wait {
        gripper: i,
        own,
        at,
        steps: wait,
        later,
    } = *wait;
    let held = holding(&steps.get(at)?.end_effectors[i])?;
    let dropped: Vec<usize> = if later {
        idle.iter()
            .copied()
            .filter(|&t| t > at)
            .take(wait)
            .collect()
    } else {
        idle.iter()
            .rev()
            .copied()
            .filter(|&t| t < at)
            .take(wait)
            .collect()
    };
    if dropped.len() < wait {
        return None;
    }
    // Gripper i's new timeline: the source step of each state, and whether it is held.
    let mut timeline: Vec<(usize, bool)> = Vec::with_capacity(steps.len());
    for t in (0..steps.len()).filter(|t| !dropped.contains(t)) {
        timeline.push((t, false));
        if t == at {
            timeline.extend(std::iter::repeat_n((at, true), wait));
        }
    }
    if timeline.len() != steps.len() {
        return None;
    }
    let out = steps
        .iter()
        .zip(&timeline)
        .map(|(step, &(source, holds))| {
            let mut out = step.clone();
            let from = &steps[source];
            out.end_effectors[i] = if holds {
                held.clone()
            } else {
                from.end_effectors[i].clone()
            };
            for &j in own {
                out.deliveries[j] = from.deliveries[j];
            }
            out
        })
        .collect();
    Some(out)
}

/// The state one step after `state` for a gripper that stays where it is: a carry goes on, a
/// release becomes a move. `None` for a pick: the delivery still rests there, and a carry
/// holds it lower (b^on below the gripper, not b^off).
fn holding(state: &EndEffectorState) -> Option<EndEffectorState> {
    let (action, delivery) = match state.action {
        Action::Pick => return None,
        Action::Carry => (Action::Carry, state.delivery.clone()),
        Action::Move | Action::Place | Action::SetDown => (Action::Move, None),
    };
    Some(EndEffectorState {
        position: state.position,
        action,
        delivery,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn state(x: f64, action: Action, delivery: Option<&str>) -> EndEffectorState {
        EndEffectorState {
            position: DVec3::new(x, 0.0, 0.0),
            action,
            delivery: delivery.map(str::to_string),
        }
    }

    /// Gripper 0 picks at step 1, carries to step 3 and places there; gripper 1 moves along.
    fn plan() -> Vec<PlanStep> {
        let zero = |x: f64| vec![DVec3::new(x, 0.0, 0.0)];
        let g0 = [
            state(0.0, Action::Move, None),
            state(1.0, Action::Pick, Some("A")),
            state(2.0, Action::Carry, Some("A")),
            state(3.0, Action::Place, Some("A")),
            state(3.0, Action::Move, None),
            state(3.0, Action::Move, None),
        ];
        let dlv = [1.0, 1.0, 2.0, 3.0, 3.0, 3.0];
        (0..6)
            .map(|t| PlanStep {
                t,
                end_effectors: vec![g0[t].clone(), state(10.0 + t as f64, Action::Move, None)],
                deliveries: zero(dlv[t]),
            })
            .collect()
    }

    /// Gripper 0 with delivery 0 holding step `at` for `steps` more steps.
    fn wait(at: usize, steps: usize, later: bool) -> Wait<'static> {
        Wait {
            gripper: 0,
            own: &[0],
            at,
            steps,
            later,
        }
    }

    #[test]
    fn a_wait_holds_the_carry_and_keeps_the_other_gripper_on_time() {
        let steps = plan();
        let own: &[usize] = &[0];
        let idle = idle_steps(&steps, 0, own);
        assert_eq!(idle, [4, 5]);
        // A pick cannot be held: the delivery hangs lower in a carry.
        assert!(waited(&steps, &wait(1, 1, true), &idle).is_none());
        let w = waited(&steps, &wait(2, 1, true), &idle).expect("a carry holds");
        assert_eq!(w.len(), steps.len());
        let actions: Vec<Action> = w.iter().map(|s| s.end_effectors[0].action).collect();
        use Action::{Carry, Move, Pick, Place};
        assert_eq!(actions, [Move, Pick, Carry, Carry, Place, Move]);
        let xs: Vec<f64> = w.iter().map(|s| s.end_effectors[0].position.x).collect();
        assert_eq!(xs, [0.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        let dlv: Vec<f64> = w.iter().map(|s| s.deliveries[0].x).collect();
        assert_eq!(dlv, [1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        assert_eq!(w[3].end_effectors[0].delivery.as_deref(), Some("A"));
        // The other gripper keeps its own steps.
        for (a, b) in w.iter().zip(&steps) {
            assert_eq!(a.end_effectors[1], b.end_effectors[1]);
        }
        // Three idle steps are not there; none before step 2.
        assert!(waited(&steps, &wait(2, 3, true), &idle).is_none());
        assert!(waited(&steps, &wait(2, 1, false), &idle).is_none());
        // Waiting at the start, before the pick: everything comes two steps later.
        let w = waited(&steps, &wait(0, 2, true), &idle).expect("two idle steps");
        let actions: Vec<Action> = w.iter().map(|s| s.end_effectors[0].action).collect();
        assert_eq!(actions, [Move, Move, Move, Pick, Carry, Place]);
        // Taking the idle steps from before: the place comes a step earlier.
        let w = waited(&steps, &wait(5, 1, false), &idle).expect("one idle step");
        let actions: Vec<Action> = w.iter().map(|s| s.end_effectors[0].action).collect();
        assert_eq!(actions, [Move, Pick, Carry, Place, Move, Move]);
    }
}
