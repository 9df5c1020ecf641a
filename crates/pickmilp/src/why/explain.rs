//! Why there is no plan: cheap checks, run before a solve, that prove a scene infeasible and
//! say so in words a user can act on, naming the objects involved.
//!
//! Each check is a proof, not a guess: it fires only when no plan of the model can exist.
//! - The horizon is shorter than the lower bound of [`crate::analysis::bounds`] (distance over speed).
//! - With one gripper, a cycle of targets: A's target is occupied by B at the start, B's by
//!   A (a swap), or longer chains, and no delivery of the cycle fits a buffer zone (or
//!   `planning.max_grasps` is 1). Such a delivery is carried once and put down only on its
//!   target (Eqs. 15–17), and one gripper holds one delivery, so the first delivery of the cycle
//!   to be placed finds its target still occupied. The message says what would help: a zone,
//!   and where one fits ([`crate::why::buffer_spot`]), or why the zones there do not.
//! - A gripper cannot get into grasp position over a delivery, at its start or its target:
//!   the position is above the workspace, or inside an obstacle.

use glam::DVec3;

pub use crate::plan::{ObjectRef, Reason, ReasonKind};

use crate::analysis::bounds::step_bounds;
use crate::analysis::passage::{passage, BodyPart};
use crate::geometry::Aabb;
use crate::geometry::PROOF_SLACK_M;
use crate::scene::{grasp_offset_off, grasp_offset_on, Scene};

/// Every reason the cheap checks find (empty: they found none, which proves nothing).
pub fn explain(scene: &Scene) -> Vec<Reason> {
    let mut reasons = Vec::new();
    unreachable_grasps(scene, &mut reasons);
    if reasons.is_empty() {
        no_passage(scene, &mut reasons);
    }
    target_cycles(scene, &mut reasons);
    let bounds = step_bounds(scene, true);
    let given = scene.steps();
    if bounds.completion > given {
        let dt = scene.planning.dt;
        let names = |o: &[usize]| {
            o.iter()
                .map(|&j| scene.deliveries[j].name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let order = match bounds.best_assignment.as_deref() {
            Some([one]) => format!(", even in the best order ({})", names(one)),
            Some(parts) => {
                let shares: Vec<String> = parts
                    .iter()
                    .zip(&scene.end_effectors)
                    .filter(|(p, _)| !p.is_empty())
                    .map(|(p, e)| format!("{}: {}", e.name, names(p)))
                    .collect();
                format!(
                    ", even with the best share of the work ({})",
                    shares.join("; ")
                )
            }
            None => String::new(),
        };
        reasons.push(Reason {
            kind: ReasonKind::HorizonTooShort { needed: bounds.completion, given },
            message: format!(
                "the horizon is too short: picking and placing every delivery at the grippers' top speeds takes at least {} steps ({:.1} s){order}, but planning.steps is {given} ({:.1} s)",
                bounds.completion,
                bounds.completion as f64 * dt,
                given as f64 * dt
            ),
            objects: (0..scene.deliveries.len()).map(ObjectRef::Delivery).collect(),
        });
    }
    reasons
}

fn size_text(size: DVec3) -> String {
    format!("{:.3} × {:.3} × {:.3} m", size.x, size.y, size.z)
}

fn obstacle_names(scene: &Scene, obstacles: &[usize]) -> String {
    if obstacles.is_empty() {
        return "the workspace".to_owned();
    }
    obstacles
        .iter()
        .map(|&k| format!("\"{}\"", scene.obstacles[k].name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Deliveries no gripper can carry from start to target, and deliveries no gripper can get
/// to, through any gap at all ([`crate::analysis::passage`]).
fn no_passage(scene: &Scene, reasons: &mut Vec<Reason>) {
    for (j, d) in scene
        .deliveries
        .iter()
        .enumerate()
        .filter(|(_, d)| d.must_move())
    {
        let mut blocked_by = Vec::new();
        let mut carried_size = DVec3::ZERO;
        let carriable = scene.end_effectors.iter().any(|ee| {
            let parts = [
                BodyPart {
                    offset: DVec3::ZERO,
                    half: d.size * 0.5,
                },
                BodyPart {
                    offset: grasp_offset_on(ee, d),
                    half: ee.size * 0.5,
                },
            ];
            carried_size = DVec3::new(
                d.size.x.max(ee.size.x),
                d.size.y.max(ee.size.y),
                d.size.z + ee.size.z,
            );
            match passage(scene, &parts, d.start, d.target) {
                Ok(()) => true,
                Err(b) => {
                    blocked_by = b.obstacles;
                    false
                }
            }
        });
        if !carriable {
            let mut objects = vec![ObjectRef::Delivery(j)];
            objects.extend(blocked_by.iter().map(|&k| ObjectRef::Obstacle(k)));
            reasons.push(Reason {
                kind: ReasonKind::NoPassage { delivery: Some(j) },
                message: format!(
                    "there is no collision-free way to carry \"{}\" from its start to its target: with the gripper on top it is {}, and {} leave no gap that wide or that high",
                    d.name,
                    size_text(carried_size),
                    obstacle_names(scene, &blocked_by)
                ),
                objects,
            });
            continue;
        }
        let reachable = scene.end_effectors.iter().any(|ee| {
            let parts = [BodyPart {
                offset: DVec3::ZERO,
                half: ee.size * 0.5,
            }];
            passage(scene, &parts, ee.start, d.start + grasp_offset_off(ee, d)).is_ok()
        });
        if !reachable {
            reasons.push(Reason {
                kind: ReasonKind::NoPassage { delivery: None },
                message: format!(
                    "no gripper can get to \"{}\": the obstacles leave no gap for it between its start and the delivery",
                    d.name
                ),
                objects: std::iter::once(ObjectRef::Delivery(j))
                    .chain((0..scene.end_effectors.len()).map(ObjectRef::EndEffector))
                    .collect(),
            });
        }
    }
}

fn unreachable_grasps(scene: &Scene, reasons: &mut Vec<Reason>) {
    for (j, d) in scene
        .deliveries
        .iter()
        .enumerate()
        .filter(|(_, d)| d.must_move())
    {
        for (place, centre) in [("start", d.start), ("target", d.target)] {
            let mut why = Vec::new();
            let reachable = scene.end_effectors.iter().any(|ee| {
                let grip = Aabb::from_center_size(centre + grasp_offset_off(ee, d), ee.size);
                let ws = &scene.workspace;
                let inside = grip.is_inside(ws.min, ws.max, PROOF_SLACK_M);
                let blocked = scene
                    .obstacles
                    .iter()
                    .position(|o| grip.penetration_depth(&o.aabb()) > PROOF_SLACK_M);
                if !inside {
                    why.push(format!(
                        "{} would stick out of the workspace above it",
                        ee.name
                    ));
                }
                if let Some(k) = blocked {
                    why.push(format!(
                        "{} would be inside \"{}\"",
                        ee.name, scene.obstacles[k].name
                    ));
                }
                inside && blocked.is_none()
            });
            if !reachable {
                let mut objects = vec![ObjectRef::Delivery(j)];
                objects.extend(scene.obstacles.iter().enumerate().filter_map(|(k, o)| {
                    let near = scene.end_effectors.iter().any(|ee| {
                        Aabb::from_center_size(centre + grasp_offset_off(ee, d), ee.size)
                            .penetration_depth(&o.aabb())
                            > PROOF_SLACK_M
                    });
                    near.then_some(ObjectRef::Obstacle(k))
                }));
                reasons.push(Reason {
                    kind: ReasonKind::Unreachable,
                    message: format!(
                        "no gripper can grasp \"{}\" at its {place}: {}",
                        d.name,
                        why.join("; ")
                    ),
                    objects,
                });
            }
        }
    }
}

fn target_cycles(scene: &Scene, reasons: &mut Vec<Reason>) {
    if scene.end_effectors.len() != 1 {
        // Two grippers can hold one delivery up while the other is placed: cycles are solvable.
        return;
    }
    let n = scene.deliveries.len();
    // blocks[j] = deliveries that stand on j's target at the start.
    let blocks: Vec<Vec<usize>> = (0..n)
        .map(|j| {
            let target = scene.deliveries[j].target_box();
            (0..n)
                .filter(|&k| {
                    k != j
                        && target.penetration_depth(&scene.deliveries[k].start_box())
                            > PROOF_SLACK_M
                })
                .collect()
        })
        .collect();
    // Depth-first search for cycles; report each once, starting from its smallest index.
    let mut seen: Vec<Vec<usize>> = Vec::new();
    for start in 0..n {
        let mut stack = vec![(start, vec![start])];
        while let Some((j, path)) = stack.pop() {
            for &k in &blocks[j] {
                if k == start {
                    let mut cycle = path.clone();
                    let min_pos = cycle
                        .iter()
                        .enumerate()
                        .min_by_key(|(_, &v)| v)
                        .map_or(0, |(p, _)| p);
                    cycle.rotate_left(min_pos);
                    if !seen.contains(&cycle) {
                        seen.push(cycle);
                    }
                } else if k > start && !path.contains(&k) {
                    let mut next = path.clone();
                    next.push(k);
                    stack.push((k, next));
                }
            }
        }
    }
    // A delivery of the cycle that may be set down in a buffer zone breaks it: it waits there
    // while the others are placed.
    seen.retain(|cycle| !cycle.iter().any(|&j| scene.may_regrasp(j)));
    for cycle in seen {
        let names: Vec<&str> = cycle
            .iter()
            .map(|&j| scene.deliveries[j].name.as_str())
            .collect();
        let chain: Vec<String> = cycle
            .iter()
            .zip(cycle.iter().cycle().skip(1))
            .map(|(&a, &b)| {
                format!(
                    "\"{}\"'s target is occupied by \"{}\"",
                    scene.deliveries[a].name, scene.deliveries[b].name
                )
            })
            .collect();
        reasons.push(Reason {
            kind: ReasonKind::TargetCycle { cycle: cycle.clone() },
            message: format!(
                "the targets form a cycle ({}): {}. Without a buffer zone a delivery is put down only on its target and one gripper holds one delivery, so the first of them to be placed finds its target occupied; {}",
                names.join(" → "),
                chain.join(", "),
                buffer_hint(scene, &cycle)
            ),
            objects: cycle.iter().map(|&j| ObjectRef::Delivery(j)).collect(),
        });
    }
}

/// What to do about a cycle: a buffer zone, where one would fit, or why the zones there are
/// not enough.
fn buffer_hint(scene: &Scene, cycle: &[usize]) -> String {
    if scene.planning.max_grasps < 2 && !scene.buffers.is_empty() {
        return format!(
            "planning.max_grasps is {}, so no delivery can be picked again from a buffer zone: raise it to 2",
            scene.planning.max_grasps
        );
    }
    if !scene.buffers.is_empty() {
        let smallest = cycle
            .iter()
            .map(|&j| &scene.deliveries[j])
            .min_by(|a, b| (a.size.x * a.size.y).total_cmp(&(b.size.x * b.size.y)));
        let zones: Vec<String> = scene
            .buffers
            .iter()
            .map(|z| format!("\"{}\" ({})", z.name, size_text(z.size)))
            .collect();
        return match smallest {
            Some(d) => format!(
                "the buffer zones {} are too small for any of them (\"{}\" needs a floor of at least {:.3} × {:.3} m with {:.3} m of room above it): make one larger, or add one",
                zones.join(", "),
                d.name,
                d.size.x,
                d.size.y,
                d.size.z
            ),
            None => String::new(),
        };
    }
    let centroid = cycle
        .iter()
        .map(|&j| scene.deliveries[j].start)
        .sum::<DVec3>()
        / cycle.len().max(1) as f64;
    let spot = cycle
        .iter()
        .find_map(|&j| crate::why::buffer_spot::free_spot(scene, j, centroid).map(|s| (j, s)));
    match spot {
        Some((j, (center, size))) => format!(
            "add a buffer zone (\"+ Buffer\" in the app, `buffers` in the scene): one of {} at [{:.3}, {:.3}, {:.3}] would hold \"{}\"",
            size_text(size),
            center.x,
            center.y,
            center.z,
            scene.deliveries[j].name
        ),
        None => "add a buffer zone (`buffers` in the scene), or move a target: the table has no free spot for one of them".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "highs")]
    #[test]
    fn a_delivery_touching_a_block_within_the_validators_tolerance_is_not_boxed_in() {
        // A block against the box's side, overlapping it by 0.5 nm (the validator allows 1 nm;
        // a solver's rounding far more). The bounds used to find the box in no region of that
        // pair, hence no chain, and declared the horizon too short.
        let mut scene = crate::test_support::scene("one-delivery");
        let d = &scene.deliveries[0];
        let face = d.start.x - 0.5 * d.size.x;
        scene.obstacles.push(crate::scene::Obstacle {
            name: "block".into(),
            center: DVec3::new(face - 0.01 + 5e-10, d.start.y, 0.025),
            size: DVec3::new(0.02, 0.05, 0.05),
        });
        scene
            .validate()
            .expect("valid: the overlap is within tolerance");
        assert!(explain(&scene).is_empty(), "{:?}", explain(&scene));
        let optimum = crate::test_support::plain_optimum(&scene);
        assert!(step_bounds(&scene, true).completion <= optimum);
    }

    #[test]
    fn a_delivery_already_on_its_target_needs_no_grasp() {
        // A box on its target under a ceiling so low that no gripper fits above it: nothing to
        // grasp, so nothing is impossible.
        let mut scene = crate::test_support::scene("one-delivery");
        let mut parked = scene.deliveries[0].clone();
        parked.name = "parked".into();
        parked.start = DVec3::new(0.6, 0.25, 0.025);
        parked.target = parked.start;
        scene.deliveries.push(parked);
        scene.obstacles.push(crate::scene::Obstacle {
            name: "ceiling".into(),
            center: DVec3::new(0.6, 0.25, 0.07),
            size: DVec3::new(0.1, 0.1, 0.04),
        });
        scene.validate().expect("valid");
        assert!(explain(&scene).is_empty(), "{:?}", explain(&scene));
        // The same box away from its target cannot be picked: that is a reason.
        scene.deliveries[1].target = DVec3::new(0.6, -0.25, 0.025);
        assert!(explain(&scene)
            .iter()
            .any(|r| r.kind == ReasonKind::Unreachable));
    }
}
