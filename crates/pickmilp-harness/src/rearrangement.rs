//! Seeded rearrangement scenes for `pickmilp bench --family swap|ring|blocked`: boxes whose
//! targets are occupied by each other, on an open table with one buffer zone, the gripper and
//! workspace of the default scene. A swap (two boxes trade places) and a ring (three, each on
//! the next one's target) need the zone; a blocked target (one box stands where another must
//! go and has a free target of its own, beside an ordinary delivery) needs only the right
//! order, and sometimes (one instance in three) its blocker must go where the first box stands,
//! a swap in disguise. The draws come from SplitMix64 as the evaluation's instances do.

use glam::DVec3;

use pickmilp::geometry::Aabb;
use pickmilp::scene::instances::{SplitMix64, DELIVERY_SIZE_M};
use pickmilp::scene::presets::default_scene;
use pickmilp::scene::{Buffer, Delivery, Planning, Scene};

/// A family of rearrangement scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Two boxes trade places.
    Swap,
    /// Three boxes, each standing on the next one's target.
    Ring,
    /// A box stands on another's target; a third delivery is ordinary.
    Blocked,
}

impl Family {
    /// The family's name on the command line and in instance names.
    pub fn name(self) -> &'static str {
        match self {
            Family::Swap => "swap",
            Family::Ring => "ring",
            Family::Blocked => "blocked",
        }
    }

    /// Deliveries of every scene of the family.
    pub fn deliveries(self) -> usize {
        match self {
            Family::Swap => 2,
            Family::Ring | Family::Blocked => 3,
        }
    }
}

/// Size of the buffer zone (m): a 5 cm box with 1.5 cm to spare on each side.
pub const BUFFER_SIZE_M: DVec3 = DVec3::new(0.08, 0.08, 0.01);

/// Where box centres and the zone are drawn: the open table inside the default workspace.
const TABLE_X: (f64, f64) = (0.1, 0.7);
/// See [`TABLE_X`].
const TABLE_Y: (f64, f64) = (-0.2, 0.2);
/// Smallest gap between two drawn boxes (m).
const CLEARANCE_M: f64 = 0.02;

/// The scene of family `family` for `seed`, with `steps` steps.
pub fn generate(family: Family, seed: u64, steps: u64) -> Scene {
    let mut rng = SplitMix64::new(seed);
    let mut taken: Vec<Aabb> = Vec::new();
    let mut draw = |rng: &mut SplitMix64, size: DVec3| loop {
        let p = DVec3::new(rng.uniform(TABLE_X), rng.uniform(TABLE_Y), 0.5 * size.z);
        let room = Aabb::from_center_size(p, size + DVec3::splat(CLEARANCE_M));
        if taken.iter().all(|q| room.penetration_depth(q) <= 0.0) {
            taken.push(Aabb::from_center_size(p, size));
            return p;
        }
    };
    let size = DVec3::splat(DELIVERY_SIZE_M);
    let spots: Vec<DVec3> = (0..5).map(|_| draw(&mut rng, size)).collect();
    let zone = draw(&mut rng, BUFFER_SIZE_M);
    let moves: Vec<(DVec3, DVec3)> = match family {
        Family::Swap => vec![(spots[0], spots[1]), (spots[1], spots[0])],
        Family::Ring => vec![
            (spots[0], spots[1]),
            (spots[1], spots[2]),
            (spots[2], spots[0]),
        ],
        Family::Blocked => {
            let disguised_swap = rng.next_u64().is_multiple_of(3);
            let blocker_to = if disguised_swap { spots[0] } else { spots[2] };
            vec![
                (spots[0], spots[1]),
                (spots[1], blocker_to),
                (spots[3], spots[4]),
            ]
        }
    };
    let layout = default_scene();
    let template = layout.deliveries[0].clone();
    Scene {
        name: format!("{} {seed}", family.name()),
        description: format!(
            "A rearrangement instance ({}): targets occupied by other boxes, one buffer zone.",
            family.name()
        ),
        deliveries: moves
            .into_iter()
            .enumerate()
            .map(|(j, (start, target))| Delivery {
                name: ((b'A' + j as u8) as char).to_string(),
                size,
                start,
                target,
                ..template.clone()
            })
            .collect(),
        obstacles: Vec::new(),
        buffers: vec![Buffer {
            name: "buffer".into(),
            center: zone,
            size: BUFFER_SIZE_M,
        }],
        planning: Planning {
            steps,
            ..layout.planning
        },
        ..layout
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the cheap checks prove the scene without its zones infeasible by a cycle.
    fn needs_a_buffer(scene: &Scene) -> bool {
        let mut without = scene.clone();
        without.buffers.clear();
        pickmilp::why::explain::explain(&without)
            .iter()
            .any(|r| matches!(r.kind, pickmilp::plan::ReasonKind::TargetCycle { .. }))
    }

    #[test]
    fn scenes_are_valid_deterministic_and_need_the_zone_as_their_family_says() {
        for family in [Family::Swap, Family::Ring, Family::Blocked] {
            let mut needing = 0;
            for seed in 0..30 {
                let scene = generate(family, seed, 30);
                scene
                    .validate()
                    .unwrap_or_else(|e| panic!("{family:?} {seed}: {e}"));
                assert_eq!(scene, generate(family, seed, 30));
                assert_eq!(scene.deliveries.len(), family.deliveries());
                needing += usize::from(needs_a_buffer(&scene));
            }
            match family {
                Family::Swap | Family::Ring => assert_eq!(needing, 30, "{family:?}"),
                Family::Blocked => assert!((3..30).contains(&needing), "{needing}"),
            }
        }
    }
}
