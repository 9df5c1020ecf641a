//! Is there any collision-free way at all? A check that can prove a scene infeasible before
//! any solve: "the gap is too narrow for the gripper with its load".
//!
//! The moving body (a gripper, or a delivery with its gripper on top) is reduced to its
//! reference point; the point's reachable range is cut into grid cells, and a cell is *blocked*
//! only when every point of it puts a part of the body inside one obstacle. Every other cell
//! may contain a free position, so the free cells over-approximate the free space: any
//! continuous collision-free motion passes through a chain of free cells that touch (faces,
//! edges or corners: 26 neighbours). When no such chain joins the start and the goal, no
//! motion exists, for any horizon and any model. The converse does not hold (a chain may
//! exist where no straight-segment plan does), so this check says "impossible" or nothing.
//! Deliveries other than the carried one are ignored: they can move, and ignoring them only
//! adds free space.

use std::collections::VecDeque;

use glam::DVec3;

use crate::scene::Scene;

/// Grid cell edge (m): fine enough to see the gaps the presets have.
const CELL_M: f64 = 0.01;
/// Most cells one check builds; a larger range gets coarser cells (still sound).
const MAX_CELLS: usize = 1_000_000;
/// A cell counts as inside an obstacle only when it is this far inside (m): the proof slack,
/// so that a position a solver's rounding or the verifier's tolerance accepts stays free.
const INSIDE_MARGIN_M: f64 = crate::geometry::PROOF_SLACK_M;

/// One box of a moving body: its centre's offset from the body's reference point and its
/// half size (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    /// Offset of the part's centre from the reference point.
    pub offset: DVec3,
    /// Half size.
    pub half: DVec3,
}

/// Why no motion exists.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Blocked {
    /// Obstacles that bound the region the body can reach from its start.
    pub obstacles: Vec<usize>,
}

/// Whether a body made of `parts` can move from reference point `from` to `to` without
/// entering an obstacle and without leaving the workspace. `Err` proves it cannot.
pub fn passage(scene: &Scene, parts: &[Part], from: DVec3, to: DVec3) -> Result<(), Blocked> {
    // Reference points that keep every part inside the workspace.
    let (mut lo, mut hi) = (DVec3::splat(f64::NEG_INFINITY), DVec3::splat(f64::INFINITY));
    for p in parts {
        lo = lo.max(scene.workspace.min + p.half - p.offset);
        hi = hi.min(scene.workspace.max - p.half - p.offset);
    }
    // Widened by the slack: a body that fits up to a solver's rounding fits.
    let (lo, hi) = (
        lo - DVec3::splat(INSIDE_MARGIN_M),
        hi + DVec3::splat(INSIDE_MARGIN_M),
    );
    if lo.cmpgt(hi).any() {
        return Err(Blocked { obstacles: vec![] });
    }
    let extent = hi - lo;
    let mut cell = CELL_M;
    let dims = |cell: f64| {
        let d = (extent / cell).ceil().max(DVec3::ONE);
        [d.x as usize, d.y as usize, d.z as usize]
    };
    while dims(cell).iter().product::<usize>() > MAX_CELLS {
        cell *= 1.5;
    }
    let [nx, ny, nz] = dims(cell);
    let index = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let cell_of = |p: DVec3| {
        let c = ((p - lo) / cell).floor();
        [
            (c.x.max(0.0) as usize).min(nx - 1),
            (c.y.max(0.0) as usize).min(ny - 1),
            (c.z.max(0.0) as usize).min(nz - 1),
        ]
    };
    // The obstacle (if any) that contains the whole cell for some part.
    let blocker = |i: usize, j: usize, k: usize| -> Option<usize> {
        let cmin = lo + DVec3::new(i as f64, j as f64, k as f64) * cell;
        let cmax = (cmin + DVec3::splat(cell)).min(hi);
        parts.iter().find_map(|p| {
            scene.obstacles.iter().position(|o| {
                let omin = o.center - o.size * 0.5 - p.half - p.offset + INSIDE_MARGIN_M;
                let omax = o.center + o.size * 0.5 + p.half - p.offset - INSIDE_MARGIN_M;
                cmin.cmpgt(omin).all() && cmax.cmplt(omax).all()
            })
        })
    };
    let start = cell_of(from);
    let goal = cell_of(to);
    let mut seen = vec![false; nx * ny * nz];
    let mut walls: Vec<usize> = Vec::new();
    let mut queue = VecDeque::from([start]);
    seen[index(start[0], start[1], start[2])] = true;
    while let Some([i, j, k]) = queue.pop_front() {
        if [i, j, k] == goal {
            return Ok(());
        }
        for dk in -1i64..=1 {
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let (a, b, c) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                    if a < 0 || b < 0 || c < 0 || a >= nx as i64 || b >= ny as i64 || c >= nz as i64
                    {
                        continue;
                    }
                    let (a, b, c) = (a as usize, b as usize, c as usize);
                    let at = index(a, b, c);
                    if seen[at] {
                        continue;
                    }
                    seen[at] = true;
                    match blocker(a, b, c) {
                        Some(o) if [a, b, c] != goal => {
                            if !walls.contains(&o) {
                                walls.push(o);
                            }
                        }
                        _ => queue.push_back([a, b, c]),
                    }
                }
            }
        }
    }
    walls.sort_unstable();
    Err(Blocked { obstacles: walls })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(wall_height: f64) -> Scene {
        let json = format!(
            r#"{{"format": "pickmilp-scene/1", "name": "wall",
            "workspace": {{"min": [0, -0.3, 0], "max": [0.8, 0.3, 0.4]}},
            "end_effectors": [{{"name": "g", "size": [0.04, 0.04, 0.04], "start": [0.2, 0, 0.35], "max_speed": [0.4, 0.2, 0.2]}}],
            "deliveries": [{{"name": "A", "size": [0.05, 0.05, 0.05], "start": [0.2, 0, 0.025], "target": [0.6, 0, 0.025]}}],
            "obstacles": [{{"name": "wall", "center": [0.4, 0, {}], "size": [0.05, 0.6, {wall_height}]}}],
            "planning": {{"dt": 0.5, "steps": 20}}}}"#,
            wall_height / 2.0
        );
        Scene::from_json(&json).expect("valid")
    }

    fn carried(s: &Scene) -> [Part; 2] {
        let (d, e) = (&s.deliveries[0], &s.end_effectors[0]);
        [
            Part {
                offset: DVec3::ZERO,
                half: d.size * 0.5,
            },
            Part {
                offset: crate::scene::grasp_offset_on(e, d),
                half: e.size * 0.5,
            },
        ]
    }

    #[test]
    fn a_wall_across_the_table_blocks_a_load_that_cannot_pass_over_it() {
        // Over a 0.33 m wall the box with the gripper on top needs 0.42 m: the workspace has 0.4.
        let s = scene(0.33);
        let d = &s.deliveries[0];
        let blocked = passage(&s, &carried(&s), d.start, d.target).expect_err("no way over");
        assert_eq!(blocked.obstacles, vec![0]);
        // The gripper alone fits over it (0.37 m).
        let e = &s.end_effectors[0];
        let alone = [Part {
            offset: DVec3::ZERO,
            half: e.size * 0.5,
        }];
        let above_target = d.target + crate::scene::grasp_offset_off(e, d);
        assert!(passage(&s, &alone, e.start, above_target).is_ok());
    }

    #[test]
    fn every_preset_has_its_passages_and_no_reason_against_it() {
        for (name, json) in crate::presets::PRESETS {
            let s = Scene::from_json(json).expect("valid preset");
            let reasons = crate::explain::explain(&s);
            assert!(reasons.is_empty(), "{name}: {reasons:?}");
        }
    }

    #[test]
    fn a_lower_wall_leaves_room_above() {
        let s = scene(0.25);
        let d = &s.deliveries[0];
        assert!(passage(&s, &carried(&s), d.start, d.target).is_ok());
    }
}
