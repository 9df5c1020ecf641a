//! The differential harness's families of scenes for the checks before a solve
//! (`pickmilp::why::explain`): where the carried body is not one rigid box, and where no single
//! gripper needs a passage from start to target.
//!
//! Why: a check that says "no plan exists" must hold under each model's own rules, and the
//! ways a check goes wrong are the ways a model lets the body change on the way: a grasp margin
//! that puts the gripper beside the box or higher at the pick and place steps, a gripper wider
//! or taller than its box, a box standing against a wall or under a shelf, a box set down in a
//! zone and carried on by another gripper of another shape. The mixed family
//! ([`crate::adversarial`]) draws these rarely; these families draw little else. Seeded and
//! independent per index, as the mixed family is.

use glam::DVec3;

use crate::adversarial::{resting, Draw};
use pickmilp::scene::instances::{instance_seed, SplitMix64};
use pickmilp::scene::{
    Buffer, Delivery, EndEffector, Obstacle, Planning, Scene, Workspace, DEFAULT_MAX_GRASPS,
    SCENE_FORMAT,
};

/// A family of generated scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// The mixed adversarial scenes of [`crate::adversarial`].
    Mixed,
    /// Grasps that are not one rigid body: sideways and vertical grasp margins, grippers wider
    /// and taller than their boxes, boxes against walls, under shelves and overhangs.
    Grasp,
    /// Hand-overs through buffer zones with two and three grippers of different shapes: a low
    /// bridge near the start that only a flat gripper passes under with its load, a slot near
    /// the target that only a narrow one fits.
    Handover,
}

impl Family {
    /// Every family, in the order `all` runs them.
    pub const ALL: [Family; 3] = [Family::Mixed, Family::Grasp, Family::Handover];

    /// The family's name on the command line and in `results.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Mixed => "mixed",
            Family::Grasp => "grasp",
            Family::Handover => "handover",
        }
    }

    /// The family of a name ([`Family::name`]).
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// The most draws spent looking for a valid scene before a case is given up.
const MAX_ATTEMPTS: usize = 64;

/// The scene `index` of family `family` in a run seeded `seed`, and the draws that go on from
/// it; `None` only when no valid scene came out of [`MAX_ATTEMPTS`] draws. The mixed family is
/// exactly [`crate::adversarial::scene`].
pub fn scene(family: Family, seed: u64, index: u64) -> Option<(Scene, Draw)> {
    let salt = match family {
        Family::Mixed => return crate::adversarial::scene(seed, index),
        Family::Grasp => 0x6A5F_0001,
        Family::Handover => 0x4A4D_0002,
    };
    let mut draw = Draw::new(SplitMix64::new(
        instance_seed(seed, 2, index as usize) ^ salt,
    ));
    for _ in 0..MAX_ATTEMPTS {
        let scene = match family {
            Family::Grasp => grasp_scene(&mut draw, seed, index),
            _ => handover_scene(&mut draw, seed, index),
        };
        if scene.validate().is_ok() {
            return Some((scene, draw));
        }
    }
    None
}

/// The workspace of both families: the mixed family's table, 0.3 or 0.4 m high.
fn workspace(draw: &mut Draw) -> Workspace {
    let height = if draw.chance(0.6) { 0.4 } else { 0.3 };
    Workspace {
        min: DVec3::new(0.0, -0.3, 0.0),
        max: DVec3::new(0.8, 0.3, height),
    }
}

/// A grasp margin (the format's margins are not negative): sideways in x or y, vertical, both,
/// or none; now and then one that spans a whole step.
fn margin(draw: &mut Draw) -> DVec3 {
    let side = if draw.chance(0.85) {
        draw.range(0.01, 0.05)
    } else {
        draw.range(0.1, 0.3)
    };
    match draw.weighted(&[1.0, 2.0, 2.0, 1.5, 1.0]) {
        0 => DVec3::ZERO,
        1 => DVec3::new(side, 0.0, 0.0),
        2 => DVec3::new(0.0, side, 0.0),
        3 => DVec3::new(0.0, 0.0, draw.range(0.01, 0.04)),
        _ => DVec3::new(0.0, side, draw.range(0.005, 0.03)),
    }
}

/// A gripper of `size` starting near the top of the workspace at (x, y).
fn gripper(name: String, size: DVec3, x: f64, y: f64, ws: &Workspace, speed: f64) -> EndEffector {
    EndEffector {
        name,
        size,
        start: DVec3::new(x, y, ws.max.z - 0.5 * size.z - 0.01),
        max_speed: DVec3::new(0.4, 0.2, 0.2) * speed,
    }
}

/// What stands around a resting box at `at` (its centre) of `size`: a wall against one of its
/// sides, a shelf over it lower than a gripper on top would need, or nothing.
fn surroundings(
    draw: &mut Draw,
    at: DVec3,
    size: DVec3,
    grip_height: f64,
    out: &mut Vec<Obstacle>,
) {
    let h = 0.5 * size;
    match draw.weighted(&[2.0, 2.0, 1.0]) {
        0 => {
            // A wall against one face, as high as the box or much higher.
            let tall = if draw.chance(0.5) {
                size.z + draw.range(0.0, 0.02)
            } else {
                draw.range(0.08, 0.25)
            };
            let thick = draw.range(0.02, 0.05);
            let along = draw.range(0.06, 0.2);
            let (center, wall) = match draw.weighted(&[1.0; 4]) {
                0 => (
                    DVec3::new(at.x - h.x - 0.5 * thick, at.y, 0.5 * tall),
                    DVec3::new(thick, along, tall),
                ),
                1 => (
                    DVec3::new(at.x + h.x + 0.5 * thick, at.y, 0.5 * tall),
                    DVec3::new(thick, along, tall),
                ),
                2 => (
                    DVec3::new(at.x, at.y - h.y - 0.5 * thick, 0.5 * tall),
                    DVec3::new(along, thick, tall),
                ),
                _ => (
                    DVec3::new(at.x, at.y + h.y + 0.5 * thick, 0.5 * tall),
                    DVec3::new(along, thick, tall),
                ),
            };
            out.push(Obstacle {
                name: format!("wall {}", out.len()),
                center,
                size: wall,
            });
        }
        1 => {
            // A shelf (an overhang) over the box, its bottom above the box's top by less than
            // the gripper's height (or by more, now and then), covering part of its footprint.
            let gap = if draw.chance(0.75) {
                draw.range(0.002, 0.9) * grip_height
            } else {
                grip_height + draw.range(0.0, 0.03)
            };
            let thick = draw.range(0.01, 0.03);
            let bottom = 2.0 * h.z + gap;
            let cover = draw.range(0.3, 1.2);
            let shift = if draw.chance(0.5) { 1.0 } else { -1.0 };
            let axis = if draw.chance(0.5) { 0 } else { 1 };
            let mut center = DVec3::new(at.x, at.y, bottom + 0.5 * thick);
            let mut shelf = DVec3::new(draw.range(0.06, 0.16), draw.range(0.06, 0.16), thick);
            shelf[axis] = draw.range(0.04, 0.12);
            // The shelf's near edge `cover` box widths in from the box's far side.
            center[axis] = at[axis] + shift * (h[axis] - cover * size[axis] + 0.5 * shelf[axis]);
            out.push(Obstacle {
                name: format!("shelf {}", out.len()),
                center,
                size: shelf,
            });
        }
        _ => {}
    }
}

/// One draw of a grasp scene: one or two grippers (wider or taller than the boxes, often),
/// one or two deliveries with margins, each start and target with its surroundings, and a low
/// wall across the middle now and then.
fn grasp_scene(draw: &mut Draw, seed: u64, index: u64) -> Scene {
    let ws = workspace(draw);
    let n_ee = if draw.chance(0.75) { 1 } else { 2 };
    let end_effectors: Vec<EndEffector> = (0..n_ee)
        .map(|i| {
            let size = draw.vec3((0.03, 0.09), (0.03, 0.09), (0.03, 0.12));
            let (x, y) = (draw.range(0.1, 0.7), draw.range(-0.2, 0.2));
            let speed = [1.0, 1.5, 0.75][draw.weighted(&[3.0, 1.0, 1.0])];
            gripper(format!("gripper {i}"), size, x, y, &ws, speed)
        })
        .collect();
    let grip_height = end_effectors
        .iter()
        .map(|e| e.size.z)
        .fold(f64::INFINITY, f64::min);
    let n_dlv = if n_ee == 1 && draw.chance(0.35) { 2 } else { 1 };
    let mut obstacles = Vec::new();
    let mut deliveries = Vec::new();
    for j in 0..n_dlv {
        let size = draw.vec3((0.03, 0.05), (0.03, 0.05), (0.03, 0.05));
        let side = if j == 0 { 1.0 } else { -1.0 };
        let start = resting(draw.range(0.1, 0.3), side * draw.range(0.0, 0.2), 0.0, size);
        let target = resting(draw.range(0.5, 0.7), side * draw.range(0.0, 0.2), 0.0, size);
        surroundings(draw, start, size, grip_height, &mut obstacles);
        if draw.chance(0.5) {
            surroundings(draw, target, size, grip_height, &mut obstacles);
        }
        deliveries.push(Delivery {
            name: ((b'A' + j as u8) as char).to_string(),
            size,
            start,
            target,
            margin: margin(draw),
        });
    }
    if draw.chance(0.3) {
        let tall = draw.range(0.05, ws.max.z - 0.1);
        let size = DVec3::new(draw.range(0.02, 0.05), 0.6, tall);
        obstacles.push(Obstacle {
            name: format!("wall {}", obstacles.len()),
            center: resting(0.4, 0.0, 0.0, size),
            size,
        });
    }
    let drawn = Drawn {
        workspace: ws,
        end_effectors,
        deliveries,
        obstacles,
    };
    finish(draw, format!("grasp {seed}/{index}"), drawn, 6.0)
}

/// One draw of a hand-over scene: a flat wide gripper and a narrow tall one (and now and then
/// a third of the default shape), one delivery (two now and then) under a low bridge near its
/// start or in a slot near its target, and a buffer zone between them.
fn handover_scene(draw: &mut Draw, seed: u64, index: u64) -> Scene {
    let ws = workspace(draw);
    let flat = draw.vec3((0.06, 0.09), (0.06, 0.09), (0.02, 0.035));
    let narrow = draw.vec3((0.025, 0.035), (0.025, 0.035), (0.07, 0.12));
    // The flat one on the start's side, the narrow one on the target's (drawn in that order).
    let mut end_effectors = Vec::new();
    for (name, size, x) in [("flat", flat, (0.05, 0.3)), ("narrow", narrow, (0.5, 0.75))] {
        let (x, y) = (draw.range(x.0, x.1), draw.range(-0.2, 0.2));
        end_effectors.push(gripper(name.into(), size, x, y, &ws, 1.0));
    }
    if draw.chance(0.3) {
        end_effectors.push(gripper(
            "third".into(),
            DVec3::splat(0.04),
            draw.range(0.3, 0.5),
            draw.range(-0.25, 0.25),
            &ws,
            [1.0, 1.5][draw.weighted(&[1.0, 1.0])],
        ));
    }
    let size = draw.vec3((0.025, 0.04), (0.025, 0.04), (0.02, 0.04));
    let start = resting(draw.range(0.08, 0.2), draw.range(-0.15, 0.15), 0.0, size);
    let target = resting(draw.range(0.6, 0.72), draw.range(-0.15, 0.15), 0.0, size);
    // A grasp margin above the box (half the time): the gripper then sits that much higher
    // while it holds it (b^off), so the bridge below leaves room for it too.
    let margin = if draw.chance(0.5) {
        DVec3::ZERO
    } else {
        DVec3::new(0.0, 0.0, draw.range(0.005, 0.02))
    };
    let mut obstacles = Vec::new();
    if draw.chance(0.8) {
        // A bridge over the start: the flat gripper with the box under it fits, the narrow
        // one does not (now and then neither does).
        let gap = size.z + margin.z + flat.z + draw.range(-0.01, 0.02);
        let bridge = DVec3::new(draw.range(0.08, 0.16), draw.range(0.15, 0.4), 0.02);
        obstacles.push(Obstacle {
            name: "bridge".into(),
            center: DVec3::new(start.x, start.y, gap + 0.5 * bridge.z),
            size: bridge,
        });
    }
    if draw.chance(0.8) {
        // A slot at the target between two tall posts: wide enough for the box and the
        // narrow gripper, now and then too narrow for the flat one.
        let width = size.y.max(narrow.y) + draw.range(0.001, 0.03);
        let post = DVec3::new(
            draw.range(0.03, 0.08),
            0.04,
            draw.range(0.1, ws.max.z - 0.05),
        );
        for s in [-1.0, 1.0] {
            obstacles.push(Obstacle {
                name: format!("post {}", obstacles.len()),
                center: resting(
                    target.x,
                    target.y + s * (0.5 * width + 0.5 * post.y),
                    0.0,
                    post,
                ),
                size: post,
            });
        }
    }
    let zone_size = DVec3::new(size.x * 1.6, size.y * 1.6, 0.01);
    let buffers = vec![Buffer {
        name: "buffer".into(),
        center: resting(
            draw.range(0.35, 0.45),
            draw.range(-0.2, 0.2),
            0.0,
            zone_size,
        ),
        size: zone_size,
    }];
    let mut deliveries = vec![Delivery {
        name: "A".into(),
        size,
        start,
        target,
        margin,
    }];
    if draw.chance(0.25) {
        let other = DVec3::splat(0.03);
        deliveries.push(Delivery {
            name: "B".into(),
            size: other,
            start: resting(draw.range(0.25, 0.35), draw.range(-0.25, 0.25), 0.0, other),
            target: resting(draw.range(0.45, 0.55), draw.range(-0.25, 0.25), 0.0, other),
            margin: DVec3::ZERO,
        });
    }
    let drawn = Drawn {
        workspace: ws,
        end_effectors,
        deliveries,
        obstacles,
    };
    let mut scene = finish(draw, format!("handover {seed}/{index}"), drawn, 10.0);
    scene.buffers = buffers;
    scene
}

/// The longest horizon the families draw: the plain model must finish within the harness's
/// time limit with two or three grippers.
const MAX_STEPS: f64 = 22.0;

/// What one draw placed: the workspace and the boxes in it.
struct Drawn {
    workspace: Workspace,
    end_effectors: Vec<EndEffector>,
    deliveries: Vec<Delivery>,
    obstacles: Vec<Obstacle>,
}

/// The scene `name` from what was drawn, with a horizon near what the moves need plus `detour`
/// steps (sometimes fewer than needed, on purpose).
fn finish(draw: &mut Draw, name: String, drawn: Drawn, detour: f64) -> Scene {
    let Drawn {
        workspace,
        end_effectors,
        deliveries,
        obstacles,
    } = drawn;
    let step = end_effectors[0].max_speed * 0.5;
    let steps_for = |d: DVec3| (d.abs() / step).max_element().ceil();
    let moves: f64 = deliveries
        .iter()
        .map(|d| steps_for(d.target - d.start) + 3.0)
        .sum::<f64>()
        + deliveries
            .first()
            .map_or(0.0, |d| steps_for(d.start - end_effectors[0].start));
    let steps = (moves + detour + draw.range(-4.0, 4.0))
        .round()
        .clamp(3.0, MAX_STEPS) as u64;
    Scene {
        format: SCENE_FORMAT.to_owned(),
        name,
        description: String::new(),
        workspace,
        end_effectors,
        deliveries,
        obstacles,
        buffers: Vec::new(),
        planning: Planning {
            dt: 0.5,
            steps,
            alpha: 1.0,
            max_grasps: DEFAULT_MAX_GRASPS,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_families_draw_what_they_promise() {
        for family in [Family::Grasp, Family::Handover] {
            let cases: Vec<Scene> = (0..200)
                .filter_map(|i| scene(family, 5, i).map(|(s, _)| s))
                .collect();
            assert!(
                cases.len() >= 190,
                "{family:?}: {} valid of 200",
                cases.len()
            );
            assert_eq!(
                scene(family, 5, 3).map(|(s, _)| s),
                scene(family, 5, 3).map(|(s, _)| s)
            );
            let count = |f: &dyn Fn(&Scene) -> bool| cases.iter().filter(|c| f(c)).count();
            let margin =
                |c: &Scene, f: &dyn Fn(DVec3) -> bool| c.deliveries.iter().any(|d| f(d.margin));
            match family {
                Family::Grasp => {
                    assert!(count(&|c| margin(c, &|m| m.x != 0.0 || m.y != 0.0)) > 60);
                    assert!(count(&|c| margin(c, &|m| m.z != 0.0)) > 40);
                    assert!(count(&|c| margin(c, &|m| m == DVec3::ZERO)) > 15);
                    let wider = |c: &Scene| {
                        c.end_effectors.iter().any(|e| {
                            c.deliveries
                                .iter()
                                .any(|d| e.size.x > d.size.x || e.size.y > d.size.y)
                        })
                    };
                    assert!(count(&wider) > 100);
                    assert!(
                        count(&|c| c.obstacles.iter().any(|o| o.name.starts_with("shelf"))) > 40
                    );
                    assert!(
                        count(&|c| c.obstacles.iter().any(|o| o.name.starts_with("wall"))) > 40
                    );
                    assert!(count(&|c| c.end_effectors.len() == 2) > 20);
                }
                _ => {
                    assert!(count(&|c| c.end_effectors.len() == 2) > 80);
                    assert!(count(&|c| c.end_effectors.len() == 3) > 20);
                    assert!(count(&|c| c.has_regrasps()) > 150);
                    assert!(count(&|c| c.obstacles.iter().any(|o| o.name == "bridge")) > 100);
                }
            }
        }
    }
}
