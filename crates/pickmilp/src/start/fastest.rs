//! The fastest plan in the model's own regions: a gripper takes its deliveries one by one, and
//! each leg (to a pick, or carrying to a place) takes the fewest steps the model allows,
//! searched with the reachable sets of `crate::analysis::reach` over the formulation's own
//! collision pairs (so the plan is one the model can represent; it is still checked row by row
//! and by the verifier before it is used).
//!
//! Why: the solve time of the fast mode is dominated by the horizon (its binaries grow with it),
//! and the horizon is cut to the completion step of the constructive plan. A plan that lifts,
//! travels and descends one axis at a time (`start::lift`) completes far later than the
//! optimum; this one completes at the optimum of a single gripper in most scenes.

use glam::DVec3;

use crate::analysis::reach::{Hold, Leg, Object, PairSide};
use crate::formulation::{Formulation, PairKind};
use crate::geometry::Aabb;
use crate::plan::{Action, EndEffectorState, PlanStep};
use crate::scene::{grasp_offset_off, grasp_offset_on, Scene};

use super::transfers::Transfer;

/// Orders tried for one gripper when there are too many deliveries to try them all.
const MAX_RANKED_ORDERS: usize = 24;

/// The objects constraining gripper `g` in a leg where `carried` (if any) moves with it and
/// every other delivery rests at `resting`; the other grippers stand at `grippers`.
fn objects(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    (resting, grippers): (&[DVec3], &[DVec3]),
    carried: Option<usize>,
) -> Vec<Object> {
    let pairs = &formulation.vars.pairs;
    let obstacle = |k: usize| scene.obstacles[k].center;
    // Gripper g's pairs first: each is an object keyed by the other thing.
    let mut objects: Vec<Object> = Vec::new();
    let mut key_of: Vec<(PairKind, usize)> = Vec::new();
    for p in pairs {
        let (other, moving_is_a, key) = match p.kind {
            PairKind::EeObs if p.a == g => (obstacle(p.b), true, p.b),
            PairKind::EeDlv if p.a == g && Some(p.b) != carried => (resting[p.b], true, p.b),
            PairKind::EeEe if p.a == g => (grippers[p.b], true, p.b),
            PairKind::EeEe if p.b == g => (grippers[p.a], false, p.a),
            _ => continue,
        };
        key_of.push((p.kind, key));
        objects.push(Object {
            faces: p.regions.regions.iter().map(|r| r.face).collect(),
            parts: vec![PairSide {
                regions: p.regions.clone(),
                delivery: None,
                moving_is_a,
                other,
            }],
        });
    }
    // Delivery pairs: linked to gripper 0's pair with the same other thing, or their own.
    for p in pairs {
        let (delivery, moving_is_a, other, linked_to) = match p.kind {
            PairKind::DlvObs => (p.a, true, obstacle(p.b), Some((PairKind::EeObs, p.b))),
            PairKind::DlvDlv if Some(p.b) != carried => {
                (p.a, true, resting[p.b], Some((PairKind::EeDlv, p.b)))
            }
            // The resting side is `a`: only its own binaries constrain the moving `b`.
            PairKind::DlvDlv if p.binary && Some(p.a) != carried => {
                (p.b, false, resting[p.a], None)
            }
            PairKind::EeDlv if p.a != g => (p.b, false, grippers[p.a], None),
            _ => continue,
        };
        if carried.is_some_and(|c| c != delivery) {
            continue; // that delivery rests for the whole leg
        }
        let part = PairSide {
            regions: p.regions.clone(),
            delivery: Some(delivery),
            moving_is_a,
            other,
        };
        if p.binary {
            objects.push(Object {
                faces: p.regions.regions.iter().map(|r| r.face).collect(),
                parts: vec![part],
            });
        } else if let Some(k) = linked_to.and_then(|key| key_of.iter().position(|&x| x == key)) {
            objects[k].parts.push(part);
        }
    }
    objects
}

/// States of a leg appended to `steps`: gripper `g` along `path`, with `action` on the way and
/// `last_action` at the end; a carried delivery follows at `on` on the way and `off` at the end.
fn append(
    scene: &Scene,
    steps: &mut Vec<PlanStep>,
    g: usize,
    path: &[DVec3],
    (action, last_action): (Action, Action),
    delivery: usize,
    carried: Option<(DVec3, DVec3)>,
) {
    for (n, &p) in path.iter().enumerate() {
        let last = n + 1 == path.len();
        let mut next = steps[steps.len() - 1].clone();
        next.t += 1;
        let act = if last { last_action } else { action };
        next.end_effectors[g] = EndEffectorState {
            position: p,
            action: act,
            delivery: (act != Action::Move).then(|| scene.deliveries[delivery].name.clone()),
        };
        if let Some((on, off)) = carried {
            next.deliveries[delivery] = if last { p - off } else { p - on };
        }
        steps.push(next);
    }
}

/// The plan of gripper `g` alone for one sequence of grasps (every other gripper waits at
/// its start), or `None` when a leg finds no way within `steps`.
pub(crate) fn plan_of_transfers(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    transfers: &[Transfer],
    steps: usize,
) -> Option<Vec<PlanStep>> {
    let planner = Planner {
        scene,
        formulation,
        g,
        grippers: scene.end_effectors.iter().map(|e| e.start).collect(),
    };
    let mut plan = vec![PlanStep::start(scene)];
    let mut held_last: Option<Hold> = None;
    for &Transfer { j, to, release } in transfers {
        let d = &scene.deliveries[j];
        let ee = &scene.end_effectors[g];
        let (on, off) = (grasp_offset_on(ee, d), grasp_offset_off(ee, d));
        // Held at the pick and at the place step: the delivery rests, `off` below.
        let resting = Some(Hold {
            delivery: j,
            offset: off,
        });
        let carrying = Some(Hold {
            delivery: j,
            offset: on,
        });
        let here = plan[plan.len() - 1].end_effectors[g].position;
        let rests_at = plan[plan.len() - 1].deliveries[j];
        let to_pick = planner.leg(
            &plan,
            None,
            steps,
            (here, rests_at + off),
            [held_last, None, resting],
        )?;
        append(
            scene,
            &mut plan,
            g,
            &to_pick,
            (Action::Move, Action::Pick),
            j,
            None,
        );
        let (from, to) = (rests_at + off, to + off);
        let to_place = planner.leg(
            &plan,
            Some(j),
            steps,
            (from, to),
            [resting, carrying, resting],
        )?;
        append(
            scene,
            &mut plan,
            g,
            &to_place,
            (Action::Carry, release),
            j,
            Some((on, off)),
        );
        held_last = resting;
    }
    Some(plan)
}

/// What the legs of one gripper's plan share.
struct Planner<'a> {
    scene: &'a Scene,
    formulation: &'a Formulation,
    g: usize,
    /// Where the other grippers wait (their starts).
    grippers: Vec<DVec3>,
}

impl Planner<'_> {
    /// The fewest-step leg from `from` to `to` after `plan` (carrying `carried`, if any),
    /// within what is left of `steps`.
    fn leg(
        &self,
        plan: &[PlanStep],
        carried: Option<usize>,
        steps: usize,
        (from, to): (DVec3, DVec3),
        holds: [Option<Hold>; 3],
    ) -> Option<Vec<DVec3>> {
        let budget = steps.checked_sub(plan.len() - 1)?;
        let resting = &plan[plan.len() - 1].deliveries;
        let f = self.formulation;
        let aabb = |(min, max): (DVec3, DVec3)| Aabb { min, max };
        let leg = Leg {
            objects: objects(self.scene, f, self.g, (resting, &self.grippers), carried),
            step: self.scene.end_effectors[self.g].max_speed * self.scene.planning.dt,
            range: aabb(f.ee_range[self.g]),
            dlv_range: f.dlv_range.iter().copied().map(aabb).collect(),
            sound: false,
            slack: 0.0,
        };
        leg.fastest(from, to, holds, budget)
    }
}

/// The L1 length of every gripper's path in `plan`.
pub(crate) fn path_length(plan: &[PlanStep]) -> f64 {
    plan.windows(2)
        .map(|w| {
            w[1].end_effectors
                .iter()
                .zip(&w[0].end_effectors)
                .map(|(b, a)| (b.position - a.position).abs().element_sum())
                .sum::<f64>()
        })
        .sum()
}

/// The fastest plan of gripper `g` alone over the orders `orders` (with buffer zones also
/// through them, [`super::transfers::candidates`]; the shorter path among equally fast ones),
/// unpadded; `None` when none fits in `steps`.
pub(crate) fn fastest_for(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    orders: &[Vec<usize>],
    steps: usize,
) -> Option<Vec<PlanStep>> {
    let mut best: Option<Vec<PlanStep>> = None;
    for transfers in super::transfers::candidates(scene, orders) {
        let limit = best.as_ref().map_or(steps, |b| b.len() - 1);
        if let Some(p) = plan_of_transfers(scene, formulation, g, &transfers, limit) {
            let better = best.as_ref().is_none_or(|b| {
                p.len() < b.len() || (p.len() == b.len() && path_length(&p) < path_length(b))
            });
            if better {
                best = Some(p);
            }
        }
    }
    best
}

/// The fastest plan of the first gripper alone over every order (the shorter path among
/// equally fast ones), with its completion step, padded (the gripper waits) to
/// `formulation.steps + 1` states; `None` when no order fits in the horizon. `formulation`
/// gives the regions.
pub fn fastest_plan(scene: &Scene, formulation: &Formulation) -> Option<(Vec<PlanStep>, usize)> {
    let to_move = scene.deliveries_to_move();
    let mut orders = crate::start::lift::orders(&to_move);
    if orders.len() == 1 && to_move.len() > 1 {
        // Too many deliveries for every order: the best few by the step bounds.
        let bounds =
            crate::analysis::bounds::step_bounds(scene, formulation.options.ties_held_deliveries());
        if let Some(legs) = &bounds.legs {
            orders =
                crate::analysis::schedule::ranked_orders(&legs[0], &to_move, MAX_RANKED_ORDERS);
        }
    }
    let mut plan = fastest_for(scene, formulation, 0, &orders, formulation.steps)?;
    let completion = plan.len() - 1;
    crate::plan::pad_to(&mut plan, formulation.steps);
    Some((plan, completion))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::{self, ModelOptions};

    #[cfg(feature = "highs")]
    #[test]
    fn the_fastest_plan_completes_at_the_optimum_and_is_a_mip_start() {
        // Three deliveries are left out of the optimum check: the model as built does not
        // prove them in a test's time (the differential harness covers the fast mode there).
        for name in [
            "two-deliveries-wall",
            "three-deliveries",
            "one-delivery",
            "low-shelf",
            "tall-wall",
        ] {
            let scene = crate::test_support::scene(name);
            let full = formulation::build(&scene, ModelOptions::default()).expect("builds");
            let (steps, completion) = fastest_plan(&scene, &full).expect("a plan");
            if name != "three-deliveries" {
                let optimum = crate::test_support::plain_optimum(&scene);
                assert_eq!(completion, optimum, "{name}");
            }
            assert!(completion >= crate::analysis::bounds::step_bounds(&scene, true).completion);
            assert_eq!(steps.len(), scene.steps() + 1, "{name}: padded");
            let short = formulation::build(
                &scene,
                ModelOptions {
                    horizon: Some(completion),
                    ..ModelOptions::default()
                },
            )
            .expect("builds");
            assert!(
                formulation::assignment(&scene, &short, &steps[..=completion]).is_some(),
                "{name}: not a MIP start"
            );
        }
    }

    #[test]
    fn bounds_among_a_cluster_of_posts_hold_for_a_real_plan() {
        // Five posts within one step of each other: the sets that bound a carry get widened
        // (past MAX_COMBINATIONS) and merged. Reading a path back through them found no
        // predecessor and called that "no path", 35 steps where the plan below takes 19 or so.
        let scene = crate::test_support::test_scene("differential-post-cluster");
        let full = formulation::build(&scene, ModelOptions::default()).expect("builds");
        let (steps, _) = fastest_plan(&scene, &full).expect("a plan");
        let plan = crate::test_support::verified_plan(&scene, steps);
        let broken = crate::analysis::proofs::bound_violations(&scene, &plan, true);
        assert!(broken.is_empty(), "{broken:?}");
        assert!(crate::why::explain::explain(&scene).is_empty());
    }
}
