//! Why there is no plan: cheap checks, run before a solve, that prove a scene infeasible and
//! say so in words a user can act on, naming the objects involved.
//!
//! Each check is a proof, not a guess: it fires only when no plan of the model can exist, under
//! the rules of every model it runs for (the Baseline, Hard and Hard+Soft as built, with zones
//! and several grippers; never the printed Hard models, whose pick and place steps confine no
//! delivery). What each assumes:
//! - **Grasp positions**: the first grasp of a delivery starts at its start and the last ends
//!   at its target, with the gripper at b^off (Eqs. 11–12, 14–17, zones included), inside the
//!   workspace (its column bounds) and outside every obstacle (its own region rows, every
//!   model). Tolerance: the proof slack, towards "reachable".
//! - **Passages** (`crate::analysis::passage`, free space over-approximated on a grid, never
//!   the body): the delivery on its own must get from start to target (its pairs with the
//!   obstacles hold at every step, and at every held step it moves along segments in one region
//!   per pair: Eqs. 20/24 in the Baseline, the held links of 31 in Hard); with its gripper
//!   straight on top only where the model holds it so throughout (no grasp margin and one body
//!   for every grasp); and some gripper on its own must get from its start to the grasp
//!   position (Eqs. 18/22, every model). Other deliveries and grippers are left out: they only
//!   take space away.
//! - **Cycles of targets**, with one gripper: A's target is occupied by B at the start, B's by
//!   A (a swap), or longer chains, and no delivery of the cycle fits a buffer zone (or
//!   `planning.max_grasps` is 1). Such a delivery is carried once and put down only on its
//!   target (Eqs. 15–17), and one gripper holds one delivery, so the first delivery of the cycle
//!   to be placed finds its target still occupied. The message says what would help: a zone,
//!   and where one fits (`why::buffer_spot`, a hint, never a claim), or why the zones
//!   there do not. With several grippers one can hold a delivery up while another places: the
//!   check does not run.
//! - **The horizon** is shorter than the completion bound of [`crate::analysis::bounds`], whose
//!   chains through the obstacle regions hold in these models (the differential harness checks
//!   them against every verified plan of the model as built).

use glam::DVec3;

pub use crate::plan::{ObjectRef, Reason, ReasonKind};

use crate::analysis::bounds::step_bounds;
use crate::analysis::passage::{BodyPart, Passages};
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

/// Deliveries that cannot get from start to target through any gap at all, and deliveries no
/// gripper can get to ([`crate::analysis::passage`]).
///
/// What moves is over-approximated, never the body: the delivery on its own always (in every
/// model but the printed Hard ones, each of its straight segments keeps out of every obstacle,
/// whoever holds it and however often it is set down in a zone), and the delivery with its
/// gripper straight on top only where and as the model holds it so ([`rigid_carry_blocked`]):
/// at the carry steps, from within a step of the start to within a step of the target (with a
/// grasp margin the gripper sits beside or above the box at the pick and place steps, so a
/// wide gripper can take a box standing against a wall from the side and slide it out), and
/// never through a zone, where another gripper of another size can carry it on.
fn no_passage(scene: &Scene, reasons: &mut Vec<Reason>) {
    // Many deliveries and grippers share a size: each body's free space is built once.
    let mut passages = Passages::default();
    for (j, d) in scene
        .deliveries
        .iter()
        .enumerate()
        .filter(|(_, d)| d.must_move())
    {
        let alone = [BodyPart {
            offset: DVec3::ZERO,
            half: d.size * 0.5,
        }];
        if let Err(blocked) = passages.point_to_point(scene, &alone, d.start, d.target) {
            reasons.push(no_way(
                scene,
                j,
                &blocked.obstacles,
                format!("on its own it is {}", size_text(d.size)),
            ));
            continue;
        }
        if let Some(blocked) = rigid_carry_blocked(scene, j, &mut passages) {
            let mut sizes: Vec<String> = scene
                .end_effectors
                .iter()
                .map(|ee| {
                    size_text(DVec3::new(
                        d.size.x.max(ee.size.x),
                        d.size.y.max(ee.size.y),
                        d.size.z + ee.size.z,
                    ))
                })
                .collect();
            sizes.sort();
            sizes.dedup();
            let sizes = sizes.join(" or ");
            reasons.push(no_way(
                scene,
                j,
                &blocked,
                format!(
                    "at every carry step its gripper is straight on top of it, and together they are {sizes}; no such body gets from within a step of its start to within a step of its target"
                ),
            ));
            continue;
        }
        let reachable = scene.end_effectors.iter().any(|ee| {
            let parts = [BodyPart {
                offset: DVec3::ZERO,
                half: ee.size * 0.5,
            }];
            passages
                .point_to_point(scene, &parts, ee.start, d.start + grasp_offset_off(ee, d))
                .is_ok()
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

/// "There is no collision-free way to carry …": the reason, with what was too large.
fn no_way(scene: &Scene, j: usize, blocked_by: &[usize], what: String) -> Reason {
    let mut objects = vec![ObjectRef::Delivery(j)];
    objects.extend(blocked_by.iter().map(|&k| ObjectRef::Obstacle(k)));
    Reason {
        kind: ReasonKind::NoPassage { delivery: Some(j) },
        message: format!(
            "there is no collision-free way to carry \"{}\" from its start to its target: {what}, and {} leave no gap that wide or that high",
            scene.deliveries[j].name,
            obstacle_names(scene, blocked_by)
        ),
        objects,
    }
}

/// The obstacles that block delivery `j` with its gripper straight on top (b^on, Eq. 10) for
/// every gripper, where that body must get through (see [`no_passage`]); `None` when some
/// gripper can carry it so, or when the model need not move that body at all.
///
/// At its carry steps a delivery is held at b^on, box and gripper one rigid body whose every
/// segment keeps out of the obstacles (each part's own region rows). The pick and place steps
/// hold the gripper at b^off instead, and in the step after the pick and the one before the
/// place the delivery moves by at most its gripper's `v̄ Δt` plus the margin on each axis (the
/// big-M of Eq. 13 says no more). So the rigid body must get from within that reach of the
/// start to within that reach of the target; with no margin, from the start itself (b^off is
/// b^on there). Where the reach spans start to target, the pick step may be followed by the
/// place step and no carry step is needed. Not through a zone: there the body, and where it
/// rests between grasps, changes.
fn rigid_carry_blocked(scene: &Scene, j: usize, passages: &mut Passages) -> Option<Vec<usize>> {
    let d = &scene.deliveries[j];
    if scene.may_regrasp(j) {
        return None;
    }
    let mut blocked_by = Vec::new();
    for ee in &scene.end_effectors {
        let reach = ee.max_speed * scene.planning.dt + d.margin + DVec3::splat(PROOF_SLACK_M);
        let (from, to) = if d.margin == DVec3::ZERO {
            ((d.start, d.start), (d.target, d.target))
        } else if (d.target - d.start).abs().cmple(reach).all() {
            return None;
        } else {
            (
                (d.start - reach, d.start + reach),
                (d.target - reach, d.target + reach),
            )
        };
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
        match passages.between(scene, &parts, from, to) {
            Ok(()) => return None,
            Err(b) => {
                for k in b.obstacles {
                    if !blocked_by.contains(&k) {
                        blocked_by.push(k);
                    }
                }
            }
        }
    }
    blocked_by.sort_unstable();
    Some(blocked_by)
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

    #[cfg(feature = "highs")]
    #[test]
    fn a_side_grasp_under_a_shelf_is_not_called_impossible() {
        // The gripper on top of the box does not fit under the shelf; with its margin it takes
        // the box from beside the shelf, and the Baseline as built has a verified plan.
        let scene = crate::test_support::test_scene("passage-side-grasp-under-shelf");
        assert!(explain(&scene).is_empty(), "{:?}", explain(&scene));
        let request = crate::pipeline::SolveRequest::plain(crate::formulation::Model::Baseline);
        let plan = crate::solve(&scene, &request, &mut |_| {}).expect("runs");
        assert_eq!(plan.status, crate::solver::SolveStatus::Optimal);
        assert!(plan.verified, "{:?}", plan.violations);
    }

    #[test]
    fn a_load_held_rigidly_is_checked_whole_and_one_with_a_margin_on_its_own() {
        // Over a 0.33 m wall in a 0.4 m workspace the box passes alone (0.38 m), not with the
        // gripper on top (0.42 m).
        let mut scene = crate::test_support::scene("one-delivery");
        scene.obstacles = vec![crate::scene::Obstacle {
            name: "wall".into(),
            center: DVec3::new(0.4, 0.0, 0.165),
            size: DVec3::new(0.04, 0.6, 0.33),
        }];
        scene.end_effectors[0].start.x = 0.2;
        scene.deliveries[0].margin = DVec3::ZERO;
        scene.validate().expect("valid");
        let passage_reasons = |s: &Scene| {
            explain(s)
                .into_iter()
                .filter(|r| r.kind == ReasonKind::NoPassage { delivery: Some(0) })
                .count()
        };
        // No margin: the gripper is on top from pick to place, and that body cannot pass.
        assert_eq!(passage_reasons(&scene), 1);
        // A vertical margin: the gripper is higher at the pick and place steps, on top at every
        // carry step, and the carry must still cross the wall.
        scene.deliveries[0].margin = DVec3::new(0.0, 0.0, 0.02);
        assert_eq!(passage_reasons(&scene), 1, "{:?}", explain(&scene));
        // A margin that spans the way in one step: the pick step may be followed by the place
        // step, no carry step holds the body whole, and only the box on its own is a proof (it
        // passes).
        scene.end_effectors[0].max_speed.x = 0.8;
        scene.deliveries[0].margin = DVec3::new(0.0, 0.1, 0.02);
        scene.validate().expect("valid");
        let reasons = explain(&scene);
        assert!(
            !reasons.iter().any(|r| r.kind == ReasonKind::Unreachable),
            "the grasp positions are reachable: {reasons:?}"
        );
        assert_eq!(passage_reasons(&scene), 0, "{reasons:?}");
    }

    #[test]
    fn a_box_that_cannot_pass_on_its_own_has_no_way_whatever_holds_it() {
        // A wall as high as the workspace, across the table: not even the box alone passes,
        // whatever its margin, however many grippers and zones.
        let mut scene = crate::test_support::scene("one-delivery");
        let ws = scene.workspace;
        scene.obstacles.push(crate::scene::Obstacle {
            name: "wall".into(),
            center: DVec3::new(0.5, 0.5 * (ws.min.y + ws.max.y), 0.5 * ws.max.z),
            size: DVec3::new(0.04, ws.max.y - ws.min.y, ws.max.z),
        });
        scene.deliveries[0].margin = DVec3::new(0.0, 0.03, 0.0);
        scene.end_effectors[0].start.x = 0.2;
        scene.validate().expect("valid");
        let reasons = explain(&scene);
        assert!(
            reasons
                .iter()
                .any(|r| r.kind == ReasonKind::NoPassage { delivery: Some(0) }),
            "{reasons:?}"
        );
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
