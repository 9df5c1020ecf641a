//! Adversarial scenes for the differential harness ([`crate::differential`]):
//! seeded, chosen to be nasty for the fast mode's tricks. Clusters of small posts within one
//! step of each other, boxes snapped face to face with obstacles and with each other, low
//! ceilings and shelves, targets against the workspace's sides, one to three grippers of
//! different speeds, deliveries already on their targets, margins, α ≠ 1, horizons near what
//! the moves need (some too short on purpose), and buffer zones (on the table or a shelf, some
//! too small, with swaps that need them and cases that do not).

use glam::DVec3;

use pickmilp::scene::instances::{instance_seed, SplitMix64};
use pickmilp::scene::{
    Buffer, Delivery, EndEffector, Obstacle, Planning, Scene, Workspace, DEFAULT_MAX_GRASPS,
    SCENE_FORMAT,
};

/// Draws with the knobs the generator needs.
pub struct Draw(SplitMix64);

impl Draw {
    /// Draws from `rng`.
    pub(super) fn new(rng: SplitMix64) -> Self {
        Self(rng)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0.uniform((0.0, 1.0))
    }
    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform((lo, hi))
    }
    /// Each axis uniform in its own [lo, hi), drawn x, then y, then z.
    pub fn vec3(&mut self, x: (f64, f64), y: (f64, f64), z: (f64, f64)) -> DVec3 {
        let x = self.range(x.0, x.1);
        let y = self.range(y.0, y.1);
        DVec3::new(x, y, self.range(z.0, z.1))
    }
    /// An index drawn with the given weights.
    pub fn weighted(&mut self, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        let mut x = self.unit() * total;
        for (i, w) in weights.iter().enumerate() {
            if x < *w {
                return i;
            }
            x -= w;
        }
        weights.len() - 1
    }
}

/// Grid the snapped scenes put every coordinate on (m): what a user gets from an editor
/// snapping to centimetres, and what puts boxes exactly face to face.
const SNAP_M: f64 = 0.01;

/// The most draws spent looking for a valid scene before a case is given up.
const MAX_ATTEMPTS: usize = 64;

/// The scene `index` of a run seeded `seed`, and the draws that go on from it (for whatever
/// else a case needs): independent of every other index, the same on every machine. `None`
/// only when no valid scene came out of [`MAX_ATTEMPTS`] draws.
pub fn scene(seed: u64, index: u64) -> Option<(Scene, Draw)> {
    let mut draw = Draw(SplitMix64::new(
        instance_seed(seed, 0, index as usize) ^ 0xD1FF_E4E7,
    ));
    for _ in 0..MAX_ATTEMPTS {
        let mut scene = adversarial_scene(&mut draw, seed, index);
        if scene.validate().is_ok() {
            with_buffer(&mut scene, seed, index);
            return Some((scene, draw));
        }
    }
    None
}

/// The chance that a case gets a buffer zone.
const BUFFER_CHANCE: f64 = 0.25;

/// With [`BUFFER_CHANCE`], a buffer zone on the table or on a shelf (sometimes too small for
/// every delivery), and with one or more deliveries sometimes a swap of the first two, which
/// needs it, and the steps a detour to it takes. Its own draws, so that every case without a
/// zone is the scene earlier versions drew for the same seed and index. The scene stays as
/// it was when no valid zone comes out of [`MAX_ATTEMPTS`] draws.
fn with_buffer(scene: &mut Scene, seed: u64, index: u64) {
    let mut draw = Draw(SplitMix64::new(
        instance_seed(seed, 1, index as usize) ^ 0xB0FF_E125,
    ));
    if !draw.chance(BUFFER_CHANCE) {
        return;
    }
    for _ in 0..MAX_ATTEMPTS {
        let mut candidate = scene.clone();
        let widest = candidate
            .deliveries
            .iter()
            .fold(DVec3::ZERO, |s, d| s.max(d.size));
        let room = if draw.chance(0.2) {
            0.8 // too small for the widest delivery, maybe for all
        } else {
            1.0 + draw.range(0.0, 1.0)
        };
        let size = DVec3::new(widest.x * room, widest.y * room, draw.range(0.005, 0.03));
        let shelves: Vec<&Obstacle> = candidate
            .obstacles
            .iter()
            .filter(|o| o.name.starts_with("shelf"))
            .collect();
        let center = match shelves.first() {
            Some(o) if draw.chance(0.3) => DVec3::new(
                o.center.x + draw.range(-0.5, 0.5) * (o.size.x - size.x).max(0.0),
                o.center.y + draw.range(-0.5, 0.5) * (o.size.y - size.y).max(0.0),
                o.center.z + 0.5 * o.size.z + 0.5 * size.z,
            ),
            _ => resting(draw.range(0.05, 0.75), draw.range(-0.25, 0.25), 0.0, size),
        };
        candidate.buffers.push(Buffer {
            name: "buffer".into(),
            center,
            size,
        });
        if candidate.deliveries.len() > 1 && draw.chance(0.5) {
            let (a, b) = (
                candidate.deliveries[0].clone(),
                candidate.deliveries[1].clone(),
            );
            candidate.deliveries[1].start = a
                .target
                .with_z(a.target.z - 0.5 * a.size.z + 0.5 * b.size.z);
            candidate.deliveries[1].target =
                a.start.with_z(a.start.z - 0.5 * a.size.z + 0.5 * b.size.z);
        }
        let detour = draw.range(4.0, 12.0).round() as u64;
        candidate.planning.steps = (candidate.planning.steps + detour).min(MAX_STEPS_WITH_BUFFER);
        if candidate.validate().is_ok() {
            *scene = candidate;
            return;
        }
    }
}

/// The longest horizon of a case with a buffer zone: the detour and the second grasp take
/// steps, and the plain model must still finish within the harness's time limit.
const MAX_STEPS_WITH_BUFFER: u64 = 30;

/// The box of an object resting with its bottom at `floor` (m).
pub(super) fn resting(x: f64, y: f64, floor: f64, size: DVec3) -> DVec3 {
    DVec3::new(x, y, floor + 0.5 * size.z)
}

/// One draw of an adversarial scene (possibly invalid: the caller draws again). The draws
/// happen in a fixed order, so that a seed and an index always name the same scene.
fn adversarial_scene(draw: &mut Draw, seed: u64, index: u64) -> Scene {
    let snap = draw.chance(0.6);
    let height = [0.4, 0.3, 0.25][draw.weighted(&[6.0, 2.0, 2.0])];
    let workspace = Workspace {
        min: DVec3::new(0.0, -0.3, 0.0),
        max: DVec3::new(0.8, 0.3, height),
    };
    let (obstacles, shelf_tops) = obstacles(draw, height);
    let end_effectors = grippers(draw, height);
    // Few enough deliveries for the plain model to finish: the point is the tricks, not size.
    let n_dlv = match end_effectors.len() {
        1 => 1 + draw.weighted(&[3.5, 4.5, 2.0]),
        2 => 1 + draw.weighted(&[1.0, 1.0]),
        _ => 1,
    };
    let mut deliveries: Vec<Delivery> = (0..n_dlv)
        .map(|j| delivery(draw, j, &obstacles, &shelf_tops))
        .collect();
    // A blocked target: a delivery starts where another must go.
    if deliveries.len() > 1 && draw.chance(0.15) {
        let t = deliveries[0].target;
        let floor = t.z - 0.5 * deliveries[0].size.z;
        let s1 = deliveries[1].size;
        deliveries[1].start = resting(t.x + draw.range(-0.02, 0.02), t.y, floor, s1);
    }
    let dt = if draw.chance(0.8) { 0.5 } else { 0.4 };
    let mut scene = Scene {
        format: SCENE_FORMAT.to_owned(),
        name: format!("adversarial {seed}/{index}"),
        description: String::new(),
        workspace,
        end_effectors,
        deliveries,
        obstacles,
        buffers: Vec::new(),
        planning: Planning {
            dt,
            steps: 1,
            alpha: [1.0, 0.0, 0.5, 3.0][draw.weighted(&[6.0, 1.5, 1.0, 1.5])],
            max_grasps: DEFAULT_MAX_GRASPS,
        },
    };
    if snap {
        snap_scene(&mut scene);
    }
    scene.planning.steps = horizon(draw, &scene);
    scene
}

/// The obstacles, each feature drawn with its own chance: a wall across the table (full, or
/// with a gap at one end), a cluster of small posts within one step of each other, a low
/// ceiling over part of the table, a shelf in mid-air. With the tops of the shelves.
fn obstacles(draw: &mut Draw, height: f64) -> (Vec<Obstacle>, Vec<(DVec3, DVec3)>) {
    let mut out = Vec::new();
    let mut shelf_tops: Vec<(DVec3, DVec3)> = Vec::new();
    if draw.chance(0.4) {
        let tall = draw.range(0.04, (height - 0.2).clamp(0.05, 0.2));
        let length = if draw.chance(0.5) {
            0.6
        } else {
            draw.range(0.3, 0.5)
        };
        let y = if length >= 0.6 {
            0.0
        } else {
            (0.3 - 0.5 * length) * if draw.chance(0.5) { 1.0 } else { -1.0 }
        };
        let size = DVec3::new(draw.range(0.02, 0.06), length, tall);
        out.push(("wall", resting(draw.range(0.3, 0.5), y, 0.0, size), size));
    }
    if draw.chance(0.35) {
        let centre = DVec3::new(draw.range(0.1, 0.7), draw.range(-0.2, 0.2), 0.0);
        for _ in 0..(3 + draw.weighted(&[1.0, 1.0, 1.0])) {
            let size = DVec3::new(
                draw.range(0.015, 0.04),
                draw.range(0.015, 0.04),
                draw.range(0.03, 0.15),
            );
            let at = centre + DVec3::new(draw.range(-0.08, 0.08), draw.range(-0.08, 0.08), 0.0);
            out.push(("post", resting(at.x, at.y, 0.0, size), size));
        }
    }
    if draw.chance(0.2) {
        let size = DVec3::new(
            draw.range(0.1, 0.4),
            draw.range(0.2, 0.6),
            draw.range(0.03, 0.08),
        );
        let centre = DVec3::new(
            draw.range(0.2, 0.6),
            draw.range(-0.1, 0.1),
            height - 0.5 * size.z,
        );
        out.push(("ceiling", centre, size));
    }
    if draw.chance(0.25) {
        let size = DVec3::new(draw.range(0.1, 0.25), draw.range(0.1, 0.25), 0.02);
        let centre = DVec3::new(
            draw.range(0.15, 0.65),
            draw.range(-0.15, 0.15),
            draw.range(0.06, 0.14),
        );
        shelf_tops.push((centre, size));
        out.push(("shelf", centre, size));
    }
    let obstacles = out
        .into_iter()
        .enumerate()
        .map(|(k, (name, center, size))| Obstacle {
            name: format!("{name} {k}"),
            center,
            size,
        })
        .collect();
    (obstacles, shelf_tops)
}

/// One to three grippers of three sizes, most at the default speed, some faster or slower,
/// starting near the top of the workspace.
fn grippers(draw: &mut Draw, height: f64) -> Vec<EndEffector> {
    let n_ee = 1 + draw.weighted(&[5.0, 3.5, 1.5]);
    (0..n_ee)
        .map(|i| {
            let size = DVec3::splat([0.03, 0.04, 0.05][draw.weighted(&[1.0, 2.0, 1.0])]);
            let factor = [1.0, 1.5, 2.0, 0.5][draw.weighted(&[4.0, 1.0, 1.0, 1.0])];
            EndEffector {
                name: format!("gripper {i}"),
                size,
                start: DVec3::new(
                    draw.range(0.05, 0.75),
                    draw.range(-0.25, 0.25),
                    height - 0.5 * size.z - draw.range(0.0, 0.1),
                ),
                max_speed: DVec3::new(0.4, 0.2, 0.2) * factor,
            }
        })
        .collect()
}

/// Delivery `j`: a random box and margin, its start and target each placed by [`place`]
/// (one in ten already on its target).
fn delivery(
    draw: &mut Draw,
    j: usize,
    obstacles: &[Obstacle],
    shelf_tops: &[(DVec3, DVec3)],
) -> Delivery {
    let size = DVec3::new(
        draw.range(0.03, 0.06),
        draw.range(0.03, 0.06),
        draw.range(0.03, 0.06),
    );
    let margin = [
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, 0.02),
        DVec3::new(0.0, 0.0, 0.01),
    ][draw.weighted(&[3.0, 5.0, 2.0])];
    let start = place(draw, size, obstacles, shelf_tops);
    let target = if draw.chance(0.1) {
        start
    } else {
        place(draw, size, obstacles, shelf_tops)
    };
    Delivery {
        name: ((b'A' + j as u8) as char).to_string(),
        size,
        start,
        target,
        margin,
    }
}

/// Where a box of `size` rests: on a shelf, against an obstacle's face (exactly face to face),
/// against the workspace's side, or anywhere on the table.
fn place(
    draw: &mut Draw,
    size: DVec3,
    obstacles: &[Obstacle],
    shelf_tops: &[(DVec3, DVec3)],
) -> DVec3 {
    match draw.weighted(&[1.0, 1.5, 0.7, 3.0]) {
        0 if !shelf_tops.is_empty() => {
            let (c, s) = shelf_tops[0];
            resting(
                c.x + draw.range(-0.5, 0.5) * (s.x - size.x).max(0.0),
                c.y + draw.range(-0.5, 0.5) * (s.y - size.y).max(0.0),
                c.z + 0.5 * s.z,
                size,
            )
        }
        1 if !obstacles.is_empty() => {
            let o = &obstacles[draw.weighted(&vec![1.0; obstacles.len()])];
            let (h, oh) = (0.5 * size, 0.5 * o.size);
            let mut p = resting(o.center.x, o.center.y, 0.0, size);
            match draw.weighted(&[1.0; 4]) {
                0 => p.x = o.center.x - oh.x - h.x,
                1 => p.x = o.center.x + oh.x + h.x,
                2 => p.y = o.center.y - oh.y - h.y,
                _ => p.y = o.center.y + oh.y + h.y,
            }
            let along = if draw.chance(0.5) { 0 } else { 1 };
            p[along] += draw.range(-1.0, 1.0) * 0.5 * o.size[along];
            p
        }
        2 => {
            let side = if draw.chance(0.5) { 1.0 } else { -1.0 };
            resting(
                draw.range(0.05, 0.75),
                side * (0.3 - 0.5 * size.y),
                0.0,
                size,
            )
        }
        _ => resting(draw.range(0.05, 0.75), draw.range(-0.25, 0.25), 0.0, size),
    }
}

/// A horizon near what the moves need (some cases too short on purpose), from distances alone
/// so that it does not depend on the bounds under test.
fn horizon(draw: &mut Draw, scene: &Scene) -> u64 {
    let step = scene.end_effectors[0].max_speed * scene.planning.dt;
    let steps_for = |d: DVec3| (d.abs() / step).max_element().ceil();
    let moves: f64 = scene
        .deliveries
        .iter()
        .map(|d| {
            if d.start == d.target {
                0.0
            } else {
                steps_for(d.target - d.start) + 4.0
            }
        })
        .sum();
    let first = scene
        .deliveries
        .first()
        .map_or(0.0, |d| steps_for(d.start - scene.end_effectors[0].start));
    let estimate = moves + first;
    let cap = if scene.end_effectors.len() > 1 {
        MAX_STEPS_SEVERAL
    } else {
        MAX_STEPS_ONE
    };
    (estimate + draw.range(-4.0, 6.0)).round().clamp(3.0, cap) as u64
}

/// The longest horizon drawn with one gripper, and with several: long enough for the moves,
/// short enough for the plain model to finish within the harness's time limit.
const MAX_STEPS_ONE: f64 = 24.0;
/// See [`MAX_STEPS_ONE`].
const MAX_STEPS_SEVERAL: f64 = 18.0;

/// Every coordinate and size of the scene on the [`SNAP_M`] grid (sizes at least one cell).
fn snap_scene(scene: &mut Scene) {
    let snap = |v: DVec3| (v / SNAP_M).round() * SNAP_M;
    let size = |v: DVec3| snap(v).max(DVec3::splat(SNAP_M));
    for e in &mut scene.end_effectors {
        e.size = size(e.size);
        e.start = snap(e.start);
    }
    for d in &mut scene.deliveries {
        d.size = size(d.size);
        // Sizes of an odd number of centimetres put a resting box's centre on half a cell.
        d.start = snap(d.start - 0.5 * d.size) + 0.5 * d.size;
        d.target = snap(d.target - 0.5 * d.size) + 0.5 * d.size;
        d.margin = snap(d.margin);
    }
    for o in &mut scene.obstacles {
        o.size = size(o.size);
        o.center = snap(o.center - 0.5 * o.size) + 0.5 * o.size;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_are_valid_deterministic_and_varied() {
        let cases: Vec<Scene> = (0..200)
            .filter_map(|i| scene(7, i).map(|(s, _)| s))
            .collect();
        assert!(
            cases.len() >= 195,
            "only {} valid cases of 200",
            cases.len()
        );
        assert_eq!(scene(7, 3).map(|(s, _)| s), scene(7, 3).map(|(s, _)| s));
        assert_ne!(scene(7, 3).map(|(s, _)| s), scene(7, 4).map(|(s, _)| s));
        let count = |f: &dyn Fn(&Scene) -> bool| cases.iter().filter(|c| f(c)).count();
        // Every feature the harness promises shows up.
        assert!(count(&|c| c.end_effectors.len() == 2) > 20);
        assert!(count(&|c| c.end_effectors.len() == 3) > 5);
        assert!(count(&|c| c.deliveries.iter().any(Delivery::is_on_target)) > 5);
        assert!(count(&|c| c.obstacles.iter().any(|o| o.name.starts_with("post"))) > 20);
        assert!(count(&|c| c.obstacles.iter().any(|o| o.name.starts_with("shelf"))) > 10);
        assert!(count(&|c| c.obstacles.iter().any(|o| o.name.starts_with("ceiling"))) > 10);
        assert!(count(&|c| c.planning.alpha != 1.0) > 20);
        assert!(count(&|c| !c.buffers.is_empty()) > 20);
        assert!(count(&|c| c.has_regrasps() && c.deliveries.len() > 1) > 5);
        // Boxes face to face: a delivery touching an obstacle exactly.
        let touching = count(&|c| {
            c.deliveries.iter().any(|d| {
                c.obstacles
                    .iter()
                    .any(|o| d.start_box().penetration_depth(&o.aabb()).abs() < 1e-9)
            })
        });
        assert!(
            touching > 10,
            "{touching} cases with a delivery touching an obstacle"
        );
    }
}
