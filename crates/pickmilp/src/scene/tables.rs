//! The large tables of the bench (`pickmilp bench --family table`): the paper's layout (a pick
//! area, the wall, a place area) set with as many boxes as a user puts on a real table (8 to 45)
//! and one to four grippers. The paper's own generator ([`super::instances`]) draws 5 cm boxes
//! anywhere in its areas, which jams past about fifteen boxes; here each box gets its own cell
//! of a grid over the area, jittered inside it, so that every count up to the grid's size is
//! drawn at once, and the boxes stay a clearance apart.

use glam::DVec3;

use super::instances::{SplitMix64, STEPS_PER_DELIVERY};
use super::presets::default_scene;
use super::{Delivery, EndEffector, Planning, Scene};

/// The x range of the pick area's box centres (m), left of the wall.
const PICK_X_M: (f64, f64) = (0.05, 0.32);
/// The x range of the place area's box centres (m), right of the wall.
const PLACE_X_M: (f64, f64) = (0.48, 0.75);
/// The y range of both areas (m), inside the wall's span.
const AREA_Y_M: (f64, f64) = (-0.24, 0.24);
/// The gap kept between two boxes of one area (m).
const CLEARANCE_M: f64 = 0.01;
/// The box size up to [`MAX_LARGE_BOXES`] deliveries (m), and past it.
const BOX_SIZES_M: [f64; 2] = [0.04, 0.03];
/// The most deliveries drawn with boxes of the larger size: the cells of 5 cm that fit an area.
pub const MAX_LARGE_BOXES: usize = 45;
/// The most deliveries of a table, the scene format's (the cells of 4 cm that fit an area are
/// 72).
pub const MAX_TABLE_DELIVERIES: usize = super::MAX_DELIVERIES;
/// The most grippers of a table.
pub const MAX_TABLE_GRIPPERS: usize = 4;
/// The height the grippers start at (m), that of the default scene's gripper.
const GRIPPER_START_Z_M: f64 = 0.3;

/// The table of `deliveries` boxes (1..=[`MAX_TABLE_DELIVERIES`]) and `grippers` grippers
/// (1..=[`MAX_TABLE_GRIPPERS`]) for `seed`; `None` outside those ranges. N_stp is the paper's
/// 15 steps per delivery; the grippers start above the areas, alternating sides of the wall.
pub fn generate(deliveries: usize, grippers: usize, seed: u64) -> Option<Scene> {
    if !(1..=MAX_TABLE_DELIVERIES).contains(&deliveries)
        || !(1..=MAX_TABLE_GRIPPERS).contains(&grippers)
    {
        return None;
    }
    let size = BOX_SIZES_M[usize::from(deliveries > MAX_LARGE_BOXES)];
    let mut rng = SplitMix64::new(seed);
    let starts = cells(&mut rng, deliveries, PICK_X_M, size)?;
    let targets = cells(&mut rng, deliveries, PLACE_X_M, size)?;
    let layout = default_scene();
    let template = layout.end_effectors[0].clone();
    let end_effectors = (0..grippers)
        .map(|i| EndEffector {
            name: format!("gripper {}", i + 1),
            start: gripper_start(i, grippers, template.start),
            ..template.clone()
        })
        .collect();
    let margin = layout
        .deliveries
        .first()
        .map_or(DVec3::new(0.0, 0.0, 0.02), |d| d.margin);
    Some(Scene {
        name: format!("table of {deliveries} boxes, {grippers} gripper(s), seed {seed}"),
        description: "A large table: boxes on a grid in the pick area, their targets on a grid in the place area, one wall between.".into(),
        end_effectors,
        deliveries: starts
            .into_iter()
            .zip(targets)
            .enumerate()
            .map(|(j, (start, target))| Delivery {
                name: format!("B{:02}", j + 1),
                size: DVec3::splat(size),
                start,
                target,
                margin,
            })
            .collect(),
        planning: Planning {
            steps: STEPS_PER_DELIVERY * deliveries as u64,
            ..layout.planning
        },
        ..layout
    })
}

/// Where gripper `i` of `count` starts: one gripper where the default scene's does; more
/// alternate between the two areas, spread along y.
fn gripper_start(i: usize, count: usize, single: DVec3) -> DVec3 {
    if count == 1 {
        return single;
    }
    let x = if i.is_multiple_of(2) { 0.2 } else { 0.6 };
    let y = AREA_Y_M.0 + (AREA_Y_M.1 - AREA_Y_M.0) * (i as f64 + 0.5) / count as f64;
    DVec3::new(x, y, GRIPPER_START_Z_M)
}

/// `count` box centres on the table in the area of x range `x`, each in its own cell of a grid,
/// the cells drawn at random and each centre jittered inside its cell; `None` when the grid has
/// fewer cells.
fn cells(rng: &mut SplitMix64, count: usize, x: (f64, f64), size: f64) -> Option<Vec<DVec3>> {
    let pitch = size + CLEARANCE_M;
    let cols = ((x.1 - x.0) / pitch).floor() as usize;
    let rows = ((AREA_Y_M.1 - AREA_Y_M.0) / pitch).floor() as usize;
    if cols * rows < count {
        return None;
    }
    let (cell_x, cell_y) = (
        (x.1 - x.0) / cols as f64,
        (AREA_Y_M.1 - AREA_Y_M.0) / rows as f64,
    );
    // Fisher–Yates over the cells, the first `count` taken.
    let mut order: Vec<usize> = (0..cols * rows).collect();
    for k in (1..order.len()).rev() {
        let pick = (rng.next_u64() % (k as u64 + 1)) as usize;
        order.swap(k, pick);
    }
    let jitter = |rng: &mut SplitMix64, cell: f64| {
        let slack = 0.5 * (cell - pitch);
        rng.uniform((-slack, slack))
    };
    Some(
        order[..count]
            .iter()
            .map(|&c| {
                let (col, row) = (c % cols, c / cols);
                DVec3::new(
                    x.0 + cell_x * (col as f64 + 0.5) + jitter(rng, cell_x),
                    AREA_Y_M.0 + cell_y * (row as f64 + 0.5) + jitter(rng, cell_y),
                    0.5 * size,
                )
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_valid_deterministic_and_fill_their_grid() {
        for (deliveries, grippers) in [(8, 1), (12, 1), (30, 1), (45, 2), (50, 4), (64, 3)] {
            let scene = generate(deliveries, grippers, 11).expect("in range");
            scene
                .validate()
                .unwrap_or_else(|e| panic!("{deliveries}/{grippers}: {e}"));
            assert_eq!(scene.deliveries.len(), deliveries);
            assert_eq!(scene.end_effectors.len(), grippers);
            assert_eq!(Some(&scene), generate(deliveries, grippers, 11).as_ref());
        }
        assert_ne!(generate(8, 1, 1), generate(8, 1, 2));
        assert!(generate(MAX_TABLE_DELIVERIES + 1, 1, 0).is_none());
        assert!(generate(8, MAX_TABLE_GRIPPERS + 1, 0).is_none());
    }
}
