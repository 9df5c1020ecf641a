//! Reachable sets as unions of boxes, in the regions of collision pairs: the fewest steps from
//! a point to another, and the path (for the constructive plans of [`crate::start::fastest`])
//! or only the arrival step (for the lower bounds of [`crate::analysis::bounds`]).
//!
//! How: the set of positions reachable in k steps is kept as a union of boxes. One step moves
//! at most `v̄ Δt` along each axis, and the model lets consecutive positions be joined only
//! when, for every collision pair, both lie in one common region (Eqs. 22–25, and the Hard
//! model's links (31)–(32), which put a held delivery in its gripper's region). For a fixed
//! choice of one region per pair, the positions one step on are the box dilated by the step and
//! cut by those regions: boxes stay boxes. A path ends at the first k whose set reaches the
//! goal and is read backwards, each step to the nearest point of the set before it.
//!
//! The sets are cut at [`MAX_BOXES_PER_STEP`] boxes (the largest kept), so a path is exact in
//! the common scenes and still a valid, maybe slower, path in crowded ones; for bounds the sets
//! are merged and widened instead ("sound"), and only the arrival is read, never a path.

use glam::DVec3;

use super::regions::{pair_regions, Face, PairRegions};
use crate::geometry::{Aabb, PROOF_SLACK_M};
use crate::scene::Scene;

/// The most boxes kept in one step's reachable set.
pub const MAX_BOXES_PER_STEP: usize = 192;

/// The most region combinations tried for one box in one step.
const MAX_COMBINATIONS: usize = 512;

/// Slack for "inside" and "non-empty" (m): far below the row check's tolerance, far above
/// floating-point noise on coordinates of a metre.
const INSIDE_TOLERANCE_M: f64 = 1e-10;

/// What the moving gripper holds at a step: a delivery and its centre's offset below the gripper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Hold {
    /// The delivery.
    pub(crate) delivery: usize,
    /// Its centre's offset below the gripper's (m).
    pub(crate) offset: DVec3,
}

/// One collision pair seen from the moving gripper's centre `p`.
#[derive(Clone, Debug)]
pub(crate) struct PairSide {
    /// The pair's regions, in difference coordinates.
    pub(crate) regions: PairRegions,
    /// `Some(j)`: the pair's moving side is delivery j, and the part applies only while j is
    /// held (elsewhere j rests and the pair does not change); `None`: the gripper itself.
    pub(crate) delivery: Option<usize>,
    /// Whether the moving side is the pair's `a` (difference `moving − other`) or its `b`.
    pub(crate) moving_is_a: bool,
    /// Centre of the other, resting object (m).
    pub(crate) other: DVec3,
}

/// Pairs that must share one face between consecutive steps: a gripper pair with the
/// delivery pairs linked to it, or one delivery pair with its own binaries.
#[derive(Clone, Debug)]
pub(crate) struct Object {
    /// The faces the pairs have.
    pub(crate) faces: Vec<Face>,
    /// The pairs.
    pub(crate) parts: Vec<PairSide>,
}

/// Everything one leg needs: its objects, the step box and the ranges.
pub(crate) struct Leg {
    /// The objects.
    pub(crate) objects: Vec<Object>,
    /// The most a step moves along each axis (m).
    pub(crate) step: DVec3,
    /// Range of the moving centre (gripper 0's, or a delivery's for the bound).
    pub(crate) range: Aabb,
    /// Range of each delivery's centre.
    pub(crate) dlv_range: Vec<Aabb>,
    /// Over-approximate instead of dropping (boxes past the cap merged, combinations past the
    /// cap replaced by the whole step): the arrival is then a lower bound, not a path.
    pub(crate) sound: bool,
    /// How far (m) every region, the range and the step are widened: 0 for plans; for bounds
    /// [`PROOF_SLACK_M`], so that a position a solver's rounding or the verifier's tolerance
    /// accepts is never counted unreachable.
    pub(crate) slack: f64,
}

impl Leg {
    /// Where gripper 0's centre may be while holding `hold`: its own range, and the held
    /// delivery's range moved up by the offset.
    fn range(&self, hold: Option<Hold>) -> Aabb {
        let range = self.range.dilate(DVec3::splat(self.slack));
        match hold {
            None => Some(range),
            Some(h) => {
                let d = self.dlv_range[h.delivery].dilate(DVec3::splat(self.slack));
                range.intersect(
                    &Aabb {
                        min: d.min + h.offset,
                        max: d.max + h.offset,
                    },
                    INSIDE_TOLERANCE_M,
                )
            }
        }
        .unwrap_or(Aabb::NOTHING)
    }

    /// The positions of gripper 0 for which every part of `object` is beyond `face`, while
    /// holding `hold`; `None` when some part has no region there.
    fn half_space(&self, object: &Object, face: Face, hold: Option<Hold>) -> Option<Aabb> {
        let mut cell = Aabb::EVERYTHING;
        for part in &object.parts {
            let offset = match part.delivery {
                None => DVec3::ZERO,
                Some(j) => match hold {
                    Some(h) if h.delivery == j => h.offset,
                    _ => continue,
                },
            };
            let region = part.regions.region(face)?;
            let a = face.axis();
            // d = ±(p − offset − other) on axis a; the region is d ≥ bound (plus) or ≤ (minus).
            let base = part.other[a] + offset[a];
            let (at_least, value) = match (part.moving_is_a, face.is_minus()) {
                (true, false) => (true, base + region.bound),
                (true, true) => (false, base + region.bound),
                (false, false) => (false, base - region.bound),
                (false, true) => (true, base - region.bound),
            };
            let mut half = Aabb::EVERYTHING;
            if at_least {
                half.min[a] = value - self.slack;
            } else {
                half.max[a] = value + self.slack;
            }
            cell = cell.intersect(&half, INSIDE_TOLERANCE_M)?;
        }
        Some(cell)
    }

    /// Per object, the pairs (cell before, cell after) of the faces a step from `from` (held
    /// as `hold_from`) into `to` (held as `hold_to`) may share; an object that one face
    /// covers entirely is left out. `None` when some object has no face at all.
    fn choices(
        &self,
        from: &Aabb,
        hold_from: Option<Hold>,
        to: &Aabb,
        hold_to: Option<Hold>,
    ) -> Option<Vec<Vec<(Aabb, Aabb)>>> {
        let mut out = Vec::new();
        'objects: for object in &self.objects {
            let mut options = Vec::new();
            for &face in &object.faces {
                let (Some(before), Some(after)) = (
                    self.half_space(object, face, hold_from),
                    self.half_space(object, face, hold_to),
                ) else {
                    continue;
                };
                if before.contains(from, INSIDE_TOLERANCE_M)
                    && after.contains(to, INSIDE_TOLERANCE_M)
                {
                    continue 'objects;
                }
                if before.intersect(from, INSIDE_TOLERANCE_M).is_some()
                    && after.intersect(to, INSIDE_TOLERANCE_M).is_some()
                {
                    options.push((before, after));
                }
            }
            if options.is_empty() {
                return None;
            }
            out.push(options);
        }
        Some(out)
    }

    /// Calls `visit` with the intersection of one choice per object; `false` when the cap
    /// stopped it before the last combination.
    fn combinations(choices: &[Vec<(Aabb, Aabb)>], visit: &mut dyn FnMut(Aabb, Aabb)) -> bool {
        let mut index = vec![0usize; choices.len()];
        for _ in 0..MAX_COMBINATIONS {
            let mut before = Aabb::EVERYTHING;
            let mut after = Aabb::EVERYTHING;
            let mut empty = false;
            for (c, &i) in choices.iter().zip(&index) {
                match (
                    before.intersect(&c[i].0, INSIDE_TOLERANCE_M),
                    after.intersect(&c[i].1, INSIDE_TOLERANCE_M),
                ) {
                    (Some(b), Some(a)) => (before, after) = (b, a),
                    _ => {
                        empty = true;
                        break;
                    }
                }
            }
            if !empty {
                visit(before, after);
            }
            // Next combination, last object fastest.
            let mut k = choices.len();
            loop {
                if k == 0 {
                    return true;
                }
                k -= 1;
                index[k] += 1;
                if index[k] < choices[k].len() {
                    break;
                }
                index[k] = 0;
            }
        }
        false
    }

    /// The positions one step after `from` (held as `hold_from`), held as `hold_to`.
    fn advance(&self, from: &[Aabb], hold_from: Option<Hold>, hold_to: Option<Hold>) -> Vec<Aabb> {
        let range = self.range(hold_to);
        let mut next = Vec::new();
        for b in from {
            let Some(to) = b.dilate(self.step).intersect(&range, INSIDE_TOLERANCE_M) else {
                continue;
            };
            let Some(choices) = self.choices(b, hold_from, &to, hold_to) else {
                continue;
            };
            let complete = Self::combinations(&choices, &mut |before, after| {
                let Some(source) = b.intersect(&before, INSIDE_TOLERANCE_M) else {
                    return;
                };
                if let Some(reached) = source
                    .dilate(self.step)
                    .intersect(&range, INSIDE_TOLERANCE_M)
                    .and_then(|r| r.intersect(&after, INSIDE_TOLERANCE_M))
                {
                    next.push(reached);
                }
            });
            if !complete && self.sound {
                next.push(to);
            }
        }
        prune(next, self.sound)
    }

    /// The point of `from` (held as `hold_from`) nearest to `q` (held as `hold_to`) from
    /// which one step reaches `q`, if any.
    fn predecessor(
        &self,
        from: &[Aabb],
        hold_from: Option<Hold>,
        q: DVec3,
        hold_to: Option<Hold>,
    ) -> Option<DVec3> {
        let target = Aabb::point(q);
        let mut best: Option<(f64, DVec3)> = None;
        for b in from {
            let Some(near) = b.intersect(&target.dilate(self.step), INSIDE_TOLERANCE_M) else {
                continue;
            };
            let Some(choices) = self.choices(&near, hold_from, &target, hold_to) else {
                continue;
            };
            let complete = Self::combinations(&choices, &mut |before, _| {
                if let Some(p) = near
                    .intersect(&before, INSIDE_TOLERANCE_M)
                    .map(|c| c.clamp(q))
                {
                    let d = (q - p).abs().element_sum();
                    if best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, p));
                    }
                }
            });
            if !complete && self.sound && best.is_none() {
                best = Some((0.0, near.clamp(q)));
            }
        }
        best.map(|(_, p)| p)
    }

    /// The fewest-step path from `start` to `goal` within `max_steps`: the positions after
    /// `start`, ending with `goal`. Held as `hold_start` at the start, `hold_mid` on the way,
    /// `hold_goal` at the goal.
    pub(crate) fn fastest(
        &self,
        start: DVec3,
        goal: DVec3,
        [hold_start, hold_mid, hold_goal]: [Option<Hold>; 3],
        max_steps: usize,
    ) -> Option<Vec<DVec3>> {
        let mut layers = vec![vec![Aabb::point(start)]];
        let hold_at = |k: usize| if k == 0 { hold_start } else { hold_mid };
        for k in 0..max_steps {
            if let Some(mut q) = self.predecessor(&layers[k], hold_at(k), goal, hold_goal) {
                // q is the position at step k (the start itself when k = 0); read the rest
                // backwards, each step to the nearest point of the set before it.
                let mut path = vec![goal];
                for back in (1..=k).rev() {
                    path.push(q);
                    if back > 1 {
                        q = self.predecessor(&layers[back - 1], hold_mid, q, hold_mid)?;
                    }
                }
                path.reverse();
                return Some(path);
            }
            let next = self.advance(&layers[k], hold_at(k), hold_mid);
            if next.is_empty() {
                return None;
            }
            layers.push(next);
        }
        None
    }

    /// The fewest steps from `start` to `goal` within `max_steps` (nothing held), without
    /// reading a path back: for bounds. Only the forward sets are used, so a sound leg (whose
    /// sets merge and widen) still gives a true lower bound; reading a path back through
    /// widened sets can fail where a real path exists, and must never be asked of a bound.
    fn arrival(&self, start: DVec3, goal: DVec3, max_steps: usize) -> Option<usize> {
        let mut layer = vec![Aabb::point(start)];
        for k in 0..max_steps {
            if self.predecessor(&layer, None, goal, None).is_some() {
                return Some(k + 1);
            }
            layer = self.advance(&layer, None, None);
            if layer.is_empty() {
                return None;
            }
        }
        None
    }
}

/// Drops boxes inside others and keeps the largest [`MAX_BOXES_PER_STEP`]; when `sound`,
/// the rest are merged into one box around them all instead of dropped.
fn prune(mut boxes: Vec<Aabb>, sound: bool) -> Vec<Aabb> {
    boxes.sort_by(|a, b| b.extent().total_cmp(&a.extent()));
    let mut kept: Vec<Aabb> = Vec::new();
    let mut rest: Option<Aabb> = None;
    for b in boxes {
        if kept.iter().any(|k| k.contains(&b, INSIDE_TOLERANCE_M)) {
            continue;
        }
        if kept.len() + 1 < MAX_BOXES_PER_STEP {
            kept.push(b);
        } else if sound {
            rest = Some(rest.map_or(b, |r| r.union(&b)));
        } else if kept.len() < MAX_BOXES_PER_STEP {
            kept.push(b);
        }
    }
    kept.extend(rest);
    kept
}

/// A lower bound on the steps delivery `j` spends held between leaving its start and resting
/// on its target, from the obstacles alone; `max_steps + 1` when no chain of `max_steps`
/// steps exists.
///
/// Why it holds for every plan of the model (not only this module's): while a delivery is
/// held, its consecutive positions share a region of every obstacle pair (its own path rows
/// (24) in the Baseline; in the Hard models the links (31) put it in each region its gripper
/// uses, and the gripper's path rows (22) make consecutive steps share one); while it is not
/// held it does not move. Each held step moves it at most a gripper's `v̄ Δt` plus its grasp
/// margin (the step into and out of a grasp). So its positions, read at its held steps, form a
/// chain from start to target through those regions, which this searches with sets that only
/// ever grow (merged, never dropped): the chain found is no longer than any real one. Not for
/// the model as printed, whose links hold at carry steps only.
pub fn held_steps_lower_bound(scene: &Scene, j: usize, max_steps: usize) -> usize {
    let d = &scene.deliveries[j];
    let fastest_step = scene
        .end_effectors
        .iter()
        .map(|e| e.max_speed * scene.planning.dt)
        .fold(DVec3::ZERO, DVec3::max);
    chain_lower_bound(
        scene,
        d.half_size(),
        fastest_step + d.margin.abs(),
        (d.start, d.target),
        max_steps,
    )
}

/// A lower bound on the steps gripper `i` needs from `from` to `to`, around the obstacles;
/// `max_steps + 1` when it cannot within `max_steps`. It holds for every plan of every model:
/// a gripper's pairs with the obstacles have their own path rows (22) at every step.
pub fn gripper_steps_lower_bound(
    scene: &Scene,
    i: usize,
    (from, to): (DVec3, DVec3),
    max_steps: usize,
) -> usize {
    let ee = &scene.end_effectors[i];
    chain_lower_bound(
        scene,
        ee.half_size(),
        ee.max_speed * scene.planning.dt,
        (from, to),
        max_steps,
    )
}

/// The fewest steps of at most `step` per axis that take a box of half size `half` from
/// `from` to `to`, consecutive positions sharing a region of every obstacle, searched with
/// sets that only grow; `max_steps + 1` when there is no such chain within `max_steps`.
fn chain_lower_bound(
    scene: &Scene,
    half: DVec3,
    step: DVec3,
    (from, to): (DVec3, DVec3),
    max_steps: usize,
) -> usize {
    if (to - from).abs().max_element() <= PROOF_SLACK_M {
        return 0;
    }
    let (lo, hi) = (scene.workspace.min + half, scene.workspace.max - half);
    let objects = scene
        .obstacles
        .iter()
        .filter_map(|o| {
            let regions = pair_regions(half + 0.5 * o.size, lo - o.center, hi - o.center);
            regions.always_clear.is_none().then(|| Object {
                faces: regions.regions.iter().map(|r| r.face).collect(),
                parts: vec![PairSide {
                    regions,
                    delivery: None,
                    moving_is_a: true,
                    other: o.center,
                }],
            })
        })
        .collect();
    let leg = Leg {
        objects,
        step: step + DVec3::splat(PROOF_SLACK_M),
        range: Aabb { min: lo, max: hi },
        dlv_range: Vec::new(),
        sound: true,
        slack: PROOF_SLACK_M,
    };
    leg.arrival(from, to, max_steps).unwrap_or(max_steps + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::presets::preset;

    #[test]
    fn a_leg_over_a_wall_climbs_crosses_and_descends() {
        // One delivery over the default wall: distance over speed says 3 steps, the wall
        // (top 0.15 m, the delivery 0.05 m) needs 2 up, 1 across and 2 down.
        let scene = preset("two-deliveries-wall")
            .and_then(Result::ok)
            .expect("preset");
        assert_eq!(held_steps_lower_bound(&scene, 0, scene.steps()), 5);
        // Without the wall the chain is the straight carry.
        let mut open = scene.clone();
        open.obstacles.clear();
        let d = &open.deliveries[0];
        let straight = crate::analysis::bounds::chebyshev_steps(
            d.start,
            d.target,
            open.end_effectors[0].max_speed,
            open.planning.dt,
        );
        assert_eq!(held_steps_lower_bound(&open, 0, open.steps()), straight);
        // A horizon too short for any chain says so.
        assert_eq!(held_steps_lower_bound(&scene, 0, 3), 4);
    }

    #[test]
    fn merged_sets_only_grow() {
        let a = Aabb::point(DVec3::ZERO);
        let b = Aabb::point(DVec3::ONE);
        let boxes: Vec<Aabb> = (0..MAX_BOXES_PER_STEP + 5)
            .map(|k| Aabb::point(DVec3::splat(k as f64)))
            .collect();
        let sound = prune(boxes.clone(), true);
        assert!(sound.len() <= MAX_BOXES_PER_STEP);
        assert!(boxes
            .iter()
            .all(|x| sound.iter().any(|k| k.contains(x, INSIDE_TOLERANCE_M))));
        let dropped = prune(boxes, false);
        assert_eq!(dropped.len(), MAX_BOXES_PER_STEP);
        assert!(prune(vec![a, b, a], true).len() == 2);
    }
}
