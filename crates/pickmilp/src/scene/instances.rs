//! The seeded instance generator of the paper's evaluation (Sec. V-A): random start and
//! target positions of the deliveries in the pick and place areas of the default scene's
//! layout (its gripper, wall and workspace), dt = 0.5 s, N_stp = 15 N_dlv, speed bound
//! (0.40, 0.20, 0.20) m/s, α = 1.
//!
//! The random numbers come from SplitMix64, written out here, so that a seed names the same
//! instances on every machine and with every version of every dependency.

use glam::DVec3;

use crate::geometry::Aabb;
use crate::scene::presets::default_scene;
use crate::scene::{Delivery, EndEffector, Planning, Scene};

/// Where delivery centres are drawn from, and the layout around them (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InstanceRanges {
    /// Pick area: x range of start centres.
    pub start_x: (f64, f64),
    /// Place area: x range of target centres.
    pub target_x: (f64, f64),
    /// y range of start and target centres.
    pub y: (f64, f64),
    /// Smallest gap between two deliveries' boxes in the same area.
    pub clearance_m: f64,
}

/// The ranges of the evaluation, as the paper's Fig. 3 lays them out around the wall.
pub const PAPER_RANGES: InstanceRanges = InstanceRanges {
    start_x: (0.05, 0.30),
    target_x: (0.50, 0.75),
    y: (-0.20, 0.20),
    clearance_m: 0.01,
};

/// Steps per delivery of the paper's evaluation, N_stp = 15 N_dlv.
pub const STEPS_PER_DELIVERY: u64 = 15;

/// Delivery size of the evaluation (m).
pub const DELIVERY_SIZE_M: f64 = 0.05;

/// SplitMix64: a tiny, well-mixed, fully specified generator.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, (lo, hi): (f64, f64)) -> f64 {
        // 53 random bits make every double in [0, 1) equally likely on the grid of 2^-53.
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// The seed of instance `index` of a run with base seed `seed` and `deliveries` deliveries,
/// so that instances do not depend on which others were generated.
pub fn instance_seed(seed: u64, deliveries: usize, index: usize) -> u64 {
    let mut mix = SplitMix64::new(seed ^ ((deliveries as u64) << 32) ^ index as u64);
    mix.next_u64()
}

/// Draws `count` non-overlapping box centres on the table in an area.
fn draw_positions(
    rng: &mut SplitMix64,
    count: usize,
    x: (f64, f64),
    ranges: &InstanceRanges,
) -> Vec<DVec3> {
    let size = DVec3::splat(DELIVERY_SIZE_M);
    let mut placed: Vec<DVec3> = Vec::with_capacity(count);
    while placed.len() < count {
        let p = DVec3::new(rng.uniform(x), rng.uniform(ranges.y), 0.5 * DELIVERY_SIZE_M);
        let candidate = Aabb::from_center_size(p, size + DVec3::splat(ranges.clearance_m));
        if placed
            .iter()
            .all(|q| candidate.penetration_depth(&Aabb::from_center_size(*q, size)) <= 0.0)
        {
            placed.push(p);
        }
    }
    placed
}

/// The scene of one evaluation instance. `steps` defaults to 15 per delivery.
pub fn generate(
    deliveries: usize,
    seed: u64,
    steps: Option<u64>,
    ranges: &InstanceRanges,
) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let starts = draw_positions(&mut rng, deliveries, ranges.start_x, ranges);
    let targets = draw_positions(&mut rng, deliveries, ranges.target_x, ranges);
    let layout = default_scene();
    // The default scene's boxes carry the margin every instance's deliveries get.
    let margin = layout
        .deliveries
        .first()
        .map_or(DVec3::new(0.0, 0.0, 0.02), |d| d.margin);
    Scene {
        name: format!("random {deliveries} deliveries, seed {seed}"),
        description: "An instance of the paper's evaluation: random starts in the pick area, targets in the place area, one wall between.".into(),
        deliveries: starts
            .into_iter()
            .zip(targets)
            .enumerate()
            .map(|(j, (start, target))| Delivery {
                name: ((b'A' + (j % 26) as u8) as char).to_string(),
                size: DVec3::splat(DELIVERY_SIZE_M),
                start,
                target,
                margin,
            })
            .collect(),
        planning: Planning {
            steps: steps.unwrap_or(STEPS_PER_DELIVERY * deliveries as u64),
            ..layout.planning
        },
        ..layout
    }
}

/// Where the two grippers of the two-gripper family start: one on each side of the wall, at
/// the height of the default scene's gripper.
pub const TWO_GRIPPER_STARTS: [DVec3; 2] =
    [DVec3::new(0.2, 0.15, 0.3), DVec3::new(0.6, -0.15, 0.3)];

/// The most grippers an instance family has.
pub const MAX_INSTANCE_GRIPPERS: usize = 2;

/// `scene` with `grippers` grippers (1 or 2): one keeps the default scene's; two are placed at
/// [`TWO_GRIPPER_STARTS`], both like the default one. The scene's name says how many.
pub fn with_grippers(mut scene: Scene, grippers: usize) -> Scene {
    if grippers == 2 {
        let template = scene.end_effectors[0].clone();
        scene.end_effectors = TWO_GRIPPER_STARTS
            .iter()
            .enumerate()
            .map(|(i, &start)| EndEffector {
                name: format!("gripper {}", i + 1),
                start,
                ..template.clone()
            })
            .collect();
        scene.name = format!("{}, two grippers", scene.name);
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_are_valid_deterministic_and_distinct() {
        for deliveries in 1..=4 {
            for index in 0..20 {
                let seed = instance_seed(7, deliveries, index);
                let scene = generate(deliveries, seed, None, &PAPER_RANGES);
                scene
                    .validate()
                    .unwrap_or_else(|e| panic!("{deliveries}/{index}: {e}"));
                assert_eq!(scene, generate(deliveries, seed, None, &PAPER_RANGES));
                assert_eq!(scene.steps(), 15 * deliveries);
            }
        }
        assert_ne!(
            generate(2, instance_seed(7, 2, 0), None, &PAPER_RANGES),
            generate(2, instance_seed(7, 2, 1), None, &PAPER_RANGES)
        );
    }

    #[test]
    fn two_gripper_instances_are_valid_and_keep_their_deliveries() {
        for index in 0..20 {
            let one = generate(3, instance_seed(5, 3, index), Some(30), &PAPER_RANGES);
            let two = with_grippers(one.clone(), 2);
            two.validate().unwrap_or_else(|e| panic!("{index}: {e}"));
            assert_eq!(two.end_effectors.len(), 2);
            assert_eq!(two.deliveries, one.deliveries);
            assert_eq!(with_grippers(one.clone(), 1), one);
        }
    }

    #[test]
    fn splitmix_matches_its_reference_values() {
        // First outputs of SplitMix64 seeded with 1234567 (from the reference implementation).
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
    }
}
