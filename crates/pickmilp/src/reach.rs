//! The fastest plan in the model's own regions: the first gripper takes the deliveries one by
//! one, and each leg (to a pick, or carrying to a place) takes the fewest steps the model
//! allows.
//!
//! Why: the solve time of the fast mode is dominated by the horizon (its binaries grow with
//! it), and the horizon is cut to the completion step of the constructive plan. A plan that
//! lifts, travels and descends one axis at a time ([`crate::heuristic`]) completes far later
//! than the optimum; this one completes at the optimum of a single gripper in most scenes.
//!
//! How: the set of gripper positions reachable in k steps is kept as a union of boxes. One step
//! moves at most `v̄ Δt` along each axis, and the model lets consecutive positions be joined only
//! when, for every collision pair, both lie in one common region (Eqs. 22–25, and the Hard
//! model's links (31)–(32), which put a held delivery in its gripper's region). For a fixed
//! choice of one region per pair, the positions one step on are the box dilated by the step and
//! cut by those regions: boxes stay boxes. The leg ends at the first k whose set reaches the
//! goal; the path is read backwards, each step to the nearest point of the set before it.
//! The regions are taken from the formulation's pairs, so the plan is one the model can
//! represent; it is still checked row by row ([`crate::formulation::assignment`]) and by the
//! verifier before it is used.
//!
//! The sets are cut at [`MAX_BOXES_PER_STEP`] boxes (the largest kept), so a leg is exact in the
//! common scenes and still a valid, maybe slower, leg in crowded ones.

use glam::DVec3;

use crate::formulation::{Formulation, PairKind};
use crate::geometry::PROOF_SLACK_M;
use crate::plan::{Action, EndEffectorState, PlanStep};
use crate::regions::{pair_regions, Face, PairRegions};
use crate::scene::{grasp_offset_off, grasp_offset_on, Scene};

/// The most boxes kept in one step's reachable set.
pub const MAX_BOXES_PER_STEP: usize = 192;

/// Orders tried for one gripper when there are too many deliveries to try them all.
const MAX_RANKED_ORDERS: usize = 24;

/// The most region combinations tried for one box in one step.
const MAX_COMBINATIONS: usize = 512;

/// Slack for "inside" and "non-empty" (m): far below the row check's tolerance, far above
/// floating-point noise on coordinates of a metre.
const INSIDE_TOLERANCE_M: f64 = 1e-10;

/// An axis-aligned box of positions, possibly flat or a point.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    const EVERYTHING: Aabb = Aabb {
        min: DVec3::splat(f64::NEG_INFINITY),
        max: DVec3::splat(f64::INFINITY),
    };

    fn point(p: DVec3) -> Aabb {
        Aabb { min: p, max: p }
    }

    fn intersect(&self, other: &Aabb) -> Option<Aabb> {
        let min = self.min.max(other.min);
        let max = self.max.min(other.max);
        if (min - max).max_element() > INSIDE_TOLERANCE_M {
            return None;
        }
        Some(Aabb {
            min,
            max: max.max(min),
        })
    }

    fn dilate(&self, by: DVec3) -> Aabb {
        Aabb {
            min: self.min - by,
            max: self.max + by,
        }
    }

    fn contains(&self, other: &Aabb) -> bool {
        (self.min - other.min).max_element() <= INSIDE_TOLERANCE_M
            && (other.max - self.max).max_element() <= INSIDE_TOLERANCE_M
    }

    fn clamp(&self, p: DVec3) -> DVec3 {
        p.clamp(self.min, self.max)
    }

    fn extent(&self) -> f64 {
        (self.max - self.min).element_sum()
    }
}

/// What gripper 0 holds at a step: a delivery and its centre's offset below the gripper's.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Hold {
    delivery: usize,
    offset: DVec3,
}

/// One collision pair seen from gripper 0's centre `p`.
#[derive(Clone, Debug)]
struct Part {
    /// The pair's regions, in difference coordinates.
    regions: PairRegions,
    /// `Some(j)`: the pair's moving side is delivery j, and the part applies only while j is
    /// held (elsewhere j rests and the pair does not change); `None`: the gripper itself.
    delivery: Option<usize>,
    /// Whether the moving side is the pair's `a` (difference `moving − other`) or its `b`.
    moving_is_a: bool,
    /// Centre of the other, resting object (m).
    other: DVec3,
}

/// Pairs that must share one face between consecutive steps: a gripper pair with the
/// delivery pairs linked to it, or one delivery pair with its own binaries.
#[derive(Clone, Debug)]
struct Object {
    faces: Vec<Face>,
    parts: Vec<Part>,
}

/// Everything one leg needs: its objects, the step box and the ranges.
struct Leg {
    objects: Vec<Object>,
    /// The most a step moves along each axis (m).
    step: DVec3,
    /// Range of the moving centre (gripper 0's, or a delivery's for the bound).
    range: Aabb,
    /// Range of each delivery's centre.
    dlv_range: Vec<Aabb>,
    /// Over-approximate instead of dropping (boxes past the cap merged, combinations past the
    /// cap replaced by the whole step): the arrival is then a lower bound, not a path.
    sound: bool,
    /// How far (m) every region, the range and the step are widened: 0 for plans; for bounds
    /// [`PROOF_SLACK_M`], so that a position a solver's rounding or the verifier's tolerance
    /// accepts is never counted unreachable.
    slack: f64,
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
                range.intersect(&Aabb {
                    min: d.min + h.offset,
                    max: d.max + h.offset,
                })
            }
        }
        .unwrap_or(Aabb {
            min: DVec3::INFINITY,
            max: DVec3::NEG_INFINITY,
        })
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
            cell = cell.intersect(&half)?;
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
                if before.contains(from) && after.contains(to) {
                    continue 'objects;
                }
                if before.intersect(from).is_some() && after.intersect(to).is_some() {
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
                match (before.intersect(&c[i].0), after.intersect(&c[i].1)) {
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
            let Some(to) = b.dilate(self.step).intersect(&range) else {
                continue;
            };
            let Some(choices) = self.choices(b, hold_from, &to, hold_to) else {
                continue;
            };
            let complete = Self::combinations(&choices, &mut |before, after| {
                let Some(source) = b.intersect(&before) else {
                    return;
                };
                if let Some(reached) = source
                    .dilate(self.step)
                    .intersect(&range)
                    .and_then(|r| r.intersect(&after))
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
            let Some(near) = b.intersect(&target.dilate(self.step)) else {
                continue;
            };
            let Some(choices) = self.choices(&near, hold_from, &target, hold_to) else {
                continue;
            };
            let complete = Self::combinations(&choices, &mut |before, _| {
                if let Some(p) = near.intersect(&before).map(|c| c.clamp(q)) {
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
    fn fastest(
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
        if kept.iter().any(|k| k.contains(&b)) {
            continue;
        }
        if kept.len() + 1 < MAX_BOXES_PER_STEP {
            kept.push(b);
        } else if sound {
            rest = Some(rest.map_or(b, |r| Aabb {
                min: r.min.min(b.min),
                max: r.max.max(b.max),
            }));
        } else if kept.len() < MAX_BOXES_PER_STEP {
            kept.push(b);
        }
    }
    kept.extend(rest);
    kept
}

/// The objects constraining gripper `g` in a leg where `carried` (if any) moves with it and
/// every other delivery rests at `resting`; the other grippers stand at `grippers`.
fn objects(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    (resting, grippers): (&[DVec3], &[DVec3]),
    carried: Option<usize>,
) -> Vec<Object> {
    let pairs = &formulation.vars.pairs;
    let obstacle = |k: usize| scene.obstacles[k].center;
    // Gripper g's pairs first: each is an object keyed by the other thing.
    let mut objects: Vec<Object> = Vec::new();
    let mut key_of: Vec<(PairKind, usize)> = Vec::new();
    for p in pairs {
        let (other, moving_is_a, key) = match p.kind {
            PairKind::EeObs if p.a == g => (obstacle(p.b), true, p.b),
            PairKind::EeDlv if p.a == g && Some(p.b) != carried => (resting[p.b], true, p.b),
            PairKind::EeEe if p.a == g => (grippers[p.b], true, p.b),
            PairKind::EeEe if p.b == g => (grippers[p.a], false, p.a),
            _ => continue,
        };
        key_of.push((p.kind, key));
        objects.push(Object {
            faces: p.regions.regions.iter().map(|r| r.face).collect(),
            parts: vec![Part {
                regions: p.regions.clone(),
                delivery: None,
                moving_is_a,
                other,
            }],
        });
    }
    // Delivery pairs: linked to gripper 0's pair with the same other thing, or their own.
    for p in pairs {
        let (delivery, moving_is_a, other, linked_to) = match p.kind {
            PairKind::DlvObs => (p.a, true, obstacle(p.b), Some((PairKind::EeObs, p.b))),
            PairKind::DlvDlv if Some(p.b) != carried => {
                (p.a, true, resting[p.b], Some((PairKind::EeDlv, p.b)))
            }
            // The resting side is `a`: only its own binaries constrain the moving `b`.
            PairKind::DlvDlv if p.binary && Some(p.a) != carried => {
                (p.b, false, resting[p.a], None)
            }
            PairKind::EeDlv if p.a != g => (p.b, false, grippers[p.a], None),
            _ => continue,
        };
        if carried.is_some_and(|c| c != delivery) {
            continue; // that delivery rests for the whole leg
        }
        let part = Part {
            regions: p.regions.clone(),
            delivery: Some(delivery),
            moving_is_a,
            other,
        };
        if p.binary {
            objects.push(Object {
                faces: p.regions.regions.iter().map(|r| r.face).collect(),
                parts: vec![part],
            });
        } else if let Some(k) = linked_to.and_then(|key| key_of.iter().position(|&x| x == key)) {
            objects[k].parts.push(part);
        }
    }
    objects
}

/// States of a leg appended to `steps`: gripper `g` along `path`, with `action` on the way and
/// `last_action` at the end; a carried delivery follows at `on` on the way and `off` at the end.
fn append(
    scene: &Scene,
    steps: &mut Vec<PlanStep>,
    g: usize,
    path: &[DVec3],
    (action, last_action): (Action, Action),
    delivery: usize,
    carried: Option<(DVec3, DVec3)>,
) {
    for (n, &p) in path.iter().enumerate() {
        let last = n + 1 == path.len();
        let mut next = steps[steps.len() - 1].clone();
        next.t += 1;
        let act = if last { last_action } else { action };
        next.end_effectors[g] = EndEffectorState {
            position: p,
            action: act,
            delivery: (act != Action::Move).then(|| scene.deliveries[delivery].name.clone()),
        };
        if let Some((on, off)) = carried {
            next.deliveries[delivery] = if last { p - off } else { p - on };
        }
        steps.push(next);
    }
}

/// The plan of gripper `g` alone for one order of deliveries (every other gripper waits at
/// its start), or `None` when a leg finds no way within `steps`.
pub(crate) fn plan_in_order(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    order: &[usize],
    steps: usize,
) -> Option<Vec<PlanStep>> {
    let ee = &scene.end_effectors[g];
    let step = ee.max_speed * scene.planning.dt;
    let mut plan = vec![PlanStep::start(scene)];
    let grippers: Vec<DVec3> = scene.end_effectors.iter().map(|e| e.start).collect();
    let aabb = |(min, max): (DVec3, DVec3)| Aabb { min, max };
    let leg = |objects| Leg {
        objects,
        step,
        range: aabb(formulation.ee_range[g]),
        dlv_range: formulation.dlv_range.iter().copied().map(aabb).collect(),
        sound: false,
        slack: 0.0,
    };
    let mut held_last: Option<Hold> = None;
    for &j in order {
        let d = &scene.deliveries[j];
        let (on, off) = (grasp_offset_on(ee, d), grasp_offset_off(ee, d));
        let here = plan[plan.len() - 1].end_effectors[g].position;
        let budget = steps.checked_sub(plan.len() - 1)?;
        // Held at the pick and at the place step: the delivery rests, `off` below.
        let resting = Hold {
            delivery: j,
            offset: off,
        };
        let empty = leg(objects(
            scene,
            formulation,
            g,
            (&plan[plan.len() - 1].deliveries, &grippers),
            None,
        ));
        let to_pick = empty.fastest(
            here,
            d.start + off,
            [held_last, None, Some(resting)],
            budget,
        )?;
        append(
            scene,
            &mut plan,
            g,
            &to_pick,
            (Action::Move, Action::Pick),
            j,
            None,
        );
        let carry = leg(objects(
            scene,
            formulation,
            g,
            (&plan[plan.len() - 1].deliveries, &grippers),
            Some(j),
        ));
        let carrying = Some(Hold {
            delivery: j,
            offset: on,
        });
        let budget = steps.checked_sub(plan.len() - 1)?;
        let to_place = carry.fastest(
            d.start + off,
            d.target + off,
            [Some(resting), carrying, Some(resting)],
            budget,
        )?;
        append(
            scene,
            &mut plan,
            g,
            &to_place,
            (Action::Carry, Action::Place),
            j,
            Some((on, off)),
        );
        held_last = Some(resting);
    }
    Some(plan)
}

/// The L1 length of every gripper's path in `plan`.
pub(crate) fn path_length(plan: &[PlanStep]) -> f64 {
    plan.windows(2)
        .map(|w| {
            w[1].end_effectors
                .iter()
                .zip(&w[0].end_effectors)
                .map(|(b, a)| (b.position - a.position).abs().element_sum())
                .sum::<f64>()
        })
        .sum()
}

/// The fastest plan of gripper `g` alone for `deliveries` over the orders `orders` (the
/// shorter path among equally fast ones), unpadded; `None` when no order fits in `steps`.
pub(crate) fn fastest_for(
    scene: &Scene,
    formulation: &Formulation,
    g: usize,
    orders: &[Vec<usize>],
    steps: usize,
) -> Option<Vec<PlanStep>> {
    let mut best: Option<Vec<PlanStep>> = None;
    for order in orders {
        let limit = best.as_ref().map_or(steps, |b| b.len() - 1);
        if let Some(p) = plan_in_order(scene, formulation, g, order, limit) {
            let better = best.as_ref().is_none_or(|b| {
                p.len() < b.len() || (p.len() == b.len() && path_length(&p) < path_length(b))
            });
            if better {
                best = Some(p);
            }
        }
    }
    best
}

/// The fastest plan of the first gripper alone over every order (the shorter path among
/// equally fast ones), with its completion step, padded (the gripper waits) to
/// `formulation.steps + 1` states; `None` when no order fits in the horizon. `formulation`
/// gives the regions.
pub fn fastest_plan(scene: &Scene, formulation: &Formulation) -> Option<(Vec<PlanStep>, usize)> {
    let to_move = scene.deliveries_to_move();
    let mut orders = crate::heuristic::orders(&to_move);
    if orders.len() == 1 && to_move.len() > 1 {
        // Too many deliveries for every order: the best few by the step bounds.
        let bounds = crate::bounds::step_bounds(scene, formulation.options.ties_held_deliveries());
        if let Some(legs) = &bounds.legs {
            orders = crate::bounds::ranked_orders(&legs[0], &to_move, MAX_RANKED_ORDERS);
        }
    }
    let mut plan = fastest_for(scene, formulation, 0, &orders, formulation.steps)?;
    let completion = plan.len() - 1;
    crate::plan::pad_to(&mut plan, formulation.steps);
    Some((plan, completion))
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
                parts: vec![Part {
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
    use crate::formulation::{self, ModelOptions};
    use crate::presets::preset;

    #[cfg(feature = "highs")]
    #[test]
    fn the_fastest_plan_completes_at_the_optimum_and_is_a_mip_start() {
        // Three deliveries are left out of the optimum check: the model as built does not
        // prove them in a test's time (the differential harness covers the fast mode there).
        for name in [
            "two-deliveries-wall",
            "three-deliveries",
            "one-delivery",
            "low-shelf",
            "tall-wall",
        ] {
            let scene = crate::test_support::scene(name);
            let full = formulation::build(&scene, ModelOptions::default()).expect("builds");
            let (steps, completion) = fastest_plan(&scene, &full).expect("a plan");
            if name != "three-deliveries" {
                let optimum = crate::test_support::plain_optimum(&scene);
                assert_eq!(completion, optimum, "{name}");
            }
            assert!(completion >= crate::bounds::step_bounds(&scene, true).completion);
            assert_eq!(steps.len(), scene.steps() + 1, "{name}: padded");
            let short = formulation::build(
                &scene,
                ModelOptions {
                    horizon: Some(completion),
                    ..ModelOptions::default()
                },
            )
            .expect("builds");
            assert!(
                formulation::assignment(&scene, &short, &steps[..=completion]).is_some(),
                "{name}: not a MIP start"
            );
        }
    }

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
        let straight = crate::bounds::chebyshev_steps(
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
    fn bounds_among_a_cluster_of_posts_hold_for_a_real_plan() {
        // Five posts within one step of each other: the sets that bound a carry get widened
        // (past MAX_COMBINATIONS) and merged. Reading a path back through them found no
        // predecessor and called that "no path", 35 steps where the plan below takes 19 or so.
        let scene = crate::test_support::test_scene("differential-post-cluster");
        let full = formulation::build(&scene, ModelOptions::default()).expect("builds");
        let (steps, _) = fastest_plan(&scene, &full).expect("a plan");
        let plan = crate::test_support::verified_plan(&scene, steps);
        let broken = crate::differential::bound_violations(&scene, &plan, true);
        assert!(broken.is_empty(), "{broken:?}");
        assert!(crate::explain::explain(&scene).is_empty());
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
        assert!(boxes.iter().all(|x| sound.iter().any(|k| k.contains(x))));
        let dropped = prune(boxes, false);
        assert_eq!(dropped.len(), MAX_BOXES_PER_STEP);
        assert!(prune(vec![a, b, a], true).len() == 2);
    }
}
