//! Is there any collision-free way at all? A check that can prove a scene infeasible before
//! any solve: "the gap is too narrow for the gripper with its load".
//!
//! The moving body (a gripper, or a delivery with its gripper on top) is reduced to its
//! reference point; the point's reachable range is cut into grid cells, and a cell is *blocked*
//! only when every point of it puts a part of the body inside one obstacle. Every other cell
//! may contain a free position, so the free cells over-approximate the free space: any
//! continuous collision-free motion passes through a chain of free cells that touch (faces,
//! edges or corners: 26 neighbours). When no such chain joins the start and the goal, no
//! motion exists for that body, at any horizon. Whether a model moves the body so is the
//! caller's to show (`why::explain`: a delivery on its own always, with its gripper on top only
//! where the model holds it rigidly). The converse does not hold (a chain may exist where no
//! straight-segment plan does), so this check says "impossible" or nothing.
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
pub struct BodyPart {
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
/// entering an obstacle and without leaving the workspace. `Err` proves it cannot. The checks
/// build the grid once per body and ask it many times; this one-off question is the tests'.
#[cfg(test)]
pub fn passage(scene: &Scene, parts: &[BodyPart], from: DVec3, to: DVec3) -> Result<(), Blocked> {
    passage_between(scene, parts, (from, from), (to, to))
}

/// Whether a body made of `parts` can move from some reference point of the box `from` (min
/// and max corners) to some point of the box `to` without entering an obstacle and without
/// leaving the workspace. `Err` proves that no such motion exists. A box of one point is a
/// position known to be free (its cell counts even where rounding would call it blocked); of a
/// larger box only the cells that may hold a free position count.
pub fn passage_between(
    scene: &Scene,
    parts: &[BodyPart],
    from: (DVec3, DVec3),
    to: (DVec3, DVec3),
) -> Result<(), Blocked> {
    let Some((lo, hi)) = reference_range(scene, parts) else {
        return Err(Blocked { obstacles: vec![] });
    };
    let grid = Grid::new(lo, hi);
    let starts = grid.cells_of(scene, parts, from);
    let goals = grid.cells_of(scene, parts, to);
    grid.search(scene, parts, &starts, &goals)
}

/// The reference points that keep every part of the body inside the workspace, widened by the
/// slack (a body that fits up to a solver's rounding fits); `None` when there are none.
fn reference_range(scene: &Scene, parts: &[BodyPart]) -> Option<(DVec3, DVec3)> {
    let (mut lo, mut hi) = (DVec3::splat(f64::NEG_INFINITY), DVec3::splat(f64::INFINITY));
    for p in parts {
        lo = lo.max(scene.workspace.min + p.half - p.offset);
        hi = hi.min(scene.workspace.max - p.half - p.offset);
    }
    let (lo, hi) = (
        lo - DVec3::splat(INSIDE_MARGIN_M),
        hi + DVec3::splat(INSIDE_MARGIN_M),
    );
    (!lo.cmpgt(hi).any()).then_some((lo, hi))
}

/// The free space of each body asked about often, built once: a scene's deliveries and
/// grippers mostly share a few sizes, and each further check of one body is then a look-up of
/// its components. The first [`SEARCHES_BEFORE_BUILDING`] checks of a body are searches from
/// its start (which stop at the goal), as [`passage_between`] does: building the whole free
/// space costs more than a few of those (two boxes of one size: 75 ms more per solve).
#[derive(Default)]
pub struct Passages {
    spaces: Vec<(BodyKey, usize, BuiltSpace)>,
}

/// How many checks of one body are searched before its free space is built.
const SEARCHES_BEFORE_BUILDING: usize = 3;

/// A body's parts as bits, to know it again.
type BodyKey = Vec<[u64; 6]>;

/// A body's free space: not built yet (searched so far), or built (`None` inside when
/// the body fits nowhere in the workspace).
type BuiltSpace = Option<Option<FreeSpace>>;

impl Passages {
    /// [`passage_between`], with the free space of `parts` built once it has been searched
    /// [`SEARCHES_BEFORE_BUILDING`] times.
    pub fn between(
        &mut self,
        scene: &Scene,
        parts: &[BodyPart],
        from: (DVec3, DVec3),
        to: (DVec3, DVec3),
    ) -> Result<(), Blocked> {
        let key: BodyKey = parts
            .iter()
            .map(|p| {
                let [a, b, c] = p.offset.to_array().map(f64::to_bits);
                let [d, e, f] = p.half.to_array().map(f64::to_bits);
                [a, b, c, d, e, f]
            })
            .collect();
        let at = match self.spaces.iter().position(|(k, _, _)| *k == key) {
            Some(at) => at,
            None => {
                self.spaces.push((key, 0, None));
                self.spaces.len() - 1
            }
        };
        let (_, searched, built) = &mut self.spaces[at];
        if built.is_none() && *searched < SEARCHES_BEFORE_BUILDING {
            *searched += 1;
            return passage_between(scene, parts, from, to);
        }
        let space = built.get_or_insert_with(|| FreeSpace::new(scene, parts));
        match space {
            Some(space) => space.between(scene, parts, from, to),
            None => Err(Blocked { obstacles: vec![] }),
        }
    }

    /// [`passage`], through the same cache.
    pub fn point_to_point(
        &mut self,
        scene: &Scene,
        parts: &[BodyPart],
        from: DVec3,
        to: DVec3,
    ) -> Result<(), Blocked> {
        self.between(scene, parts, (from, from), (to, to))
    }
}

/// Marks a cell no obstacle blocks in [`FreeSpace::blocked_by`].
const FREE: u32 = u32::MAX;

/// The grid of one body with its free cells labelled by connected component (26 neighbours),
/// and for each component the obstacles of the blocked cells around it.
pub struct FreeSpace {
    grid: Grid,
    /// The obstacle that blocks each cell, or [`FREE`].
    blocked_by: Vec<u32>,
    /// The component of each free cell.
    component: Vec<u32>,
    /// The obstacles around each component, sorted.
    walls: Vec<Vec<usize>>,
}

impl FreeSpace {
    /// The free space of the body `parts`; `None` when no reference point keeps it inside the
    /// workspace.
    pub fn new(scene: &Scene, parts: &[BodyPart]) -> Option<Self> {
        let (lo, hi) = reference_range(scene, parts)?;
        let grid = Grid::new(lo, hi);
        let cells = grid.dims.iter().product::<usize>();
        let mut blocked_by = vec![FREE; cells];
        for k in 0..grid.dims[2] {
            for j in 0..grid.dims[1] {
                for i in 0..grid.dims[0] {
                    if let Some(o) = grid.blocker(scene, parts, [i, j, k]) {
                        blocked_by[grid.index([i, j, k])] = o as u32;
                    }
                }
            }
        }
        let mut component = vec![FREE; cells];
        let mut walls: Vec<Vec<usize>> = Vec::new();
        let mut queue = VecDeque::new();
        for seed in 0..cells {
            if blocked_by[seed] != FREE || component[seed] != FREE {
                continue;
            }
            let label = walls.len() as u32;
            let mut around: Vec<usize> = Vec::new();
            component[seed] = label;
            queue.push_back(grid.cell_at(seed));
            while let Some(c) = queue.pop_front() {
                for n in grid.neighbours(c) {
                    let at = grid.index(n);
                    if blocked_by[at] != FREE {
                        let o = blocked_by[at] as usize;
                        if !around.contains(&o) {
                            around.push(o);
                        }
                    } else if component[at] == FREE {
                        component[at] = label;
                        queue.push_back(n);
                    }
                }
            }
            around.sort_unstable();
            walls.push(around);
        }
        Some(Self {
            grid,
            blocked_by,
            component,
            walls,
        })
    }

    /// [`passage_between`] in this free space (`parts` the body it was built for): a motion
    /// from a start cell to a goal cell through touching free cells, where a start of one
    /// point may sit in a blocked cell (it is known free) and a goal cell may be blocked when a
    /// free cell it touches is reached.
    pub fn between(
        &self,
        scene: &Scene,
        parts: &[BodyPart],
        from: (DVec3, DVec3),
        to: (DVec3, DVec3),
    ) -> Result<(), Blocked> {
        let grid = &self.grid;
        let free = |at: usize| self.blocked_by[at] == FREE;
        let mut reached: Vec<u32> = Vec::new();
        let mut next_to_start: Vec<usize> = Vec::new();
        let mut walls: Vec<usize> = Vec::new();
        for s in grid.cells_of(scene, parts, from) {
            let at = grid.index(s);
            if free(at) {
                reached.push(self.component[at]);
                continue;
            }
            // A blocked start (a point known free): its neighbours are one move away.
            next_to_start.push(at);
            for n in grid.neighbours(s) {
                let nat = grid.index(n);
                next_to_start.push(nat);
                if free(nat) {
                    reached.push(self.component[nat]);
                } else {
                    walls.push(self.blocked_by[nat] as usize);
                }
            }
        }
        let in_reach = |at: usize| free(at) && reached.contains(&self.component[at]);
        for g in grid.cells_of(scene, parts, to) {
            let at = grid.index(g);
            if in_reach(at)
                || next_to_start.contains(&at)
                || (!free(at) && grid.neighbours(g).any(|n| in_reach(grid.index(n))))
            {
                return Ok(());
            }
        }
        for &c in &reached {
            walls.extend_from_slice(&self.walls[c as usize]);
        }
        walls.sort_unstable();
        walls.dedup();
        Err(Blocked { obstacles: walls })
    }
}

/// Cells of `cell` metres over the reference points `lo..hi`.
struct Grid {
    lo: DVec3,
    hi: DVec3,
    cell: f64,
    dims: [usize; 3],
}

impl Grid {
    /// Cells of [`CELL_M`], coarser where there would be more than [`MAX_CELLS`] (still sound).
    fn new(lo: DVec3, hi: DVec3) -> Self {
        let extent = hi - lo;
        let dims = |cell: f64| {
            let d = (extent / cell).ceil().max(DVec3::ONE);
            [d.x as usize, d.y as usize, d.z as usize]
        };
        let mut cell = CELL_M;
        while dims(cell).iter().product::<usize>() > MAX_CELLS {
            cell *= 1.5;
        }
        Self {
            lo,
            hi,
            cell,
            dims: dims(cell),
        }
    }

    fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        (k * self.dims[1] + j) * self.dims[0] + i
    }

    /// The cell of index `at` (the inverse of [`Grid::index`]).
    fn cell_at(&self, at: usize) -> [usize; 3] {
        let (i, rest) = (at % self.dims[0], at / self.dims[0]);
        [i, rest % self.dims[1], rest / self.dims[1]]
    }

    fn cell_of(&self, p: DVec3) -> [usize; 3] {
        let c = ((p - self.lo) / self.cell).floor();
        [0, 1, 2].map(|a| (c[a].max(0.0) as usize).min(self.dims[a] - 1))
    }

    /// The cells a set of reference points `(min, max)` may be in: the one cell of a point,
    /// every unblocked cell that meets a larger box.
    fn cells_of(
        &self,
        scene: &Scene,
        parts: &[BodyPart],
        (min, max): (DVec3, DVec3),
    ) -> Vec<[usize; 3]> {
        if min == max {
            return vec![self.cell_of(min)];
        }
        let (a, b) = (self.cell_of(min), self.cell_of(max));
        let mut out = Vec::new();
        for k in a[2]..=b[2] {
            for j in a[1]..=b[1] {
                for i in a[0]..=b[0] {
                    if self.blocker(scene, parts, [i, j, k]).is_none() {
                        out.push([i, j, k]);
                    }
                }
            }
        }
        out
    }

    /// The obstacle (if any) that contains the whole cell for some part.
    fn blocker(&self, scene: &Scene, parts: &[BodyPart], [i, j, k]: [usize; 3]) -> Option<usize> {
        let cmin = self.lo + DVec3::new(i as f64, j as f64, k as f64) * self.cell;
        let cmax = (cmin + DVec3::splat(self.cell)).min(self.hi);
        parts.iter().find_map(|p| {
            scene.obstacles.iter().position(|o| {
                let omin = o.center - o.size * 0.5 - p.half - p.offset + INSIDE_MARGIN_M;
                let omax = o.center + o.size * 0.5 + p.half - p.offset - INSIDE_MARGIN_M;
                cmin.cmpgt(omin).all() && cmax.cmplt(omax).all()
            })
        })
    }

    /// The (up to 26) cells that touch `c`.
    fn neighbours(&self, c: [usize; 3]) -> impl Iterator<Item = [usize; 3]> + '_ {
        (0..27).filter(|&n| n != 13).filter_map(move |n| {
            let d = [n % 3, (n / 3) % 3, n / 9];
            let mut out = [0usize; 3];
            for a in 0..3 {
                let v = (c[a] + d[a]).checked_sub(1)?;
                if v >= self.dims[a] {
                    return None;
                }
                out[a] = v;
            }
            Some(out)
        })
    }

    /// Breadth-first from the `starts` through cells no obstacle blocks; `Err` with the
    /// obstacles met when no cell of `goals` is in reach.
    fn search(
        &self,
        scene: &Scene,
        parts: &[BodyPart],
        starts: &[[usize; 3]],
        goals: &[[usize; 3]],
    ) -> Result<(), Blocked> {
        let mut seen = vec![false; self.dims.iter().product()];
        let mut goal = vec![false; seen.len()];
        for &g in goals {
            goal[self.index(g)] = true;
        }
        let mut walls: Vec<usize> = Vec::new();
        let mut queue = VecDeque::new();
        for &s in starts {
            if !seen[self.index(s)] {
                seen[self.index(s)] = true;
                queue.push_back(s);
            }
        }
        while let Some(c) = queue.pop_front() {
            if goal[self.index(c)] {
                return Ok(());
            }
            for n in self.neighbours(c) {
                let at = self.index(n);
                if seen[at] {
                    continue;
                }
                seen[at] = true;
                match self.blocker(scene, parts, n) {
                    Some(o) if !goal[at] => {
                        if !walls.contains(&o) {
                            walls.push(o);
                        }
                    }
                    _ => queue.push_back(n),
                }
            }
        }
        walls.sort_unstable();
        Err(Blocked { obstacles: walls })
    }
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

    fn carried(s: &Scene) -> [BodyPart; 2] {
        let (d, e) = (&s.deliveries[0], &s.end_effectors[0]);
        [
            BodyPart {
                offset: DVec3::ZERO,
                half: d.size * 0.5,
            },
            BodyPart {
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
        let alone = [BodyPart {
            offset: DVec3::ZERO,
            half: e.size * 0.5,
        }];
        let above_target = d.target + crate::scene::grasp_offset_off(e, d);
        assert!(passage(&s, &alone, e.start, above_target).is_ok());
    }

    #[test]
    fn every_preset_has_its_passages_and_no_reason_against_it() {
        for (name, json) in crate::scene::presets::PRESETS {
            let s = Scene::from_json(json).expect("valid preset");
            let reasons = crate::why::explain::explain(&s);
            assert!(reasons.is_empty(), "{name}: {reasons:?}");
        }
    }

    #[test]
    fn the_free_space_built_once_answers_as_the_search_does() {
        // Walls of every height (the tallest closes the way), points and boxes on either side
        // and inside the wall: the components say what the breadth-first search says, with the
        // same obstacles.
        let mut rng = crate::scene::instances::SplitMix64::new(9);
        let mut blocked = 0;
        for wall in [0.1, 0.25, 0.33, 0.4] {
            let s = scene(wall);
            let body = carried(&s);
            let space = FreeSpace::new(&s, &body).expect("fits somewhere");
            for _ in 0..40 {
                let mut point = || {
                    DVec3::new(
                        rng.uniform((0.0, 0.8)),
                        rng.uniform((-0.3, 0.3)),
                        rng.uniform((0.0, 0.4)),
                    )
                };
                let (a, b) = (point(), point());
                let spread = DVec3::splat(rng.uniform((0.0, 0.05)));
                for (from, to) in [
                    ((a, a), (b, b)),
                    ((a - spread, a + spread), (b, b + spread)),
                ] {
                    let searched = passage_between(&s, &body, from, to);
                    assert_eq!(
                        space.between(&s, &body, from, to),
                        searched,
                        "{from:?} → {to:?}"
                    );
                    blocked += usize::from(searched.is_err());
                }
            }
        }
        assert!(blocked > 0, "some of the pairs are blocked");
    }

    #[test]
    fn a_lower_wall_leaves_room_above() {
        let s = scene(0.25);
        let d = &s.deliveries[0];
        assert!(passage(&s, &carried(&s), d.start, d.target).is_ok());
    }
}
