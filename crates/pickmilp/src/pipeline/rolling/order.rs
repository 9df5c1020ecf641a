//! The order in which the large-table planner takes the deliveries: a tour through them by
//! the step bounds of their legs (the nearest next delivery first, then moves of one delivery
//! to another place in the tour while that shortens it), in polynomial time, that respects what
//! the boxes demand of each other: a delivery whose target is covered by another's start goes
//! after it.

use crate::analysis::bounds::Legs;
use crate::geometry::Aabb;
use crate::scene::Scene;

/// Rounds of moving one delivery elsewhere in the tour (each round tries every move once).
const MAX_IMPROVEMENT_ROUNDS: usize = 20;

/// `before[j]`: the deliveries that must be moved before `j` can be placed (their start boxes
/// overlap `j`'s target box).
fn precedence(scene: &Scene, to_move: &[usize]) -> Vec<Vec<usize>> {
    let boxes = |j: usize, at: glam::DVec3| Aabb::from_center_size(at, scene.deliveries[j].size);
    let mut before = vec![Vec::new(); scene.deliveries.len()];
    for &j in to_move {
        let target = boxes(j, scene.deliveries[j].target);
        for &k in to_move.iter().filter(|&&k| k != j) {
            if target.penetration_depth(&boxes(k, scene.deliveries[k].start)) > 0.0 {
                before[j].push(k);
            }
        }
    }
    before
}

/// Whether `order` puts every delivery after those it must follow.
fn respects(order: &[usize], before: &[Vec<usize>]) -> bool {
    order
        .iter()
        .enumerate()
        .all(|(n, &j)| before[j].iter().all(|k| order[..n].contains(k)))
}

/// The order of `legs.to_move` (by the first gripper's legs): `None` when the deliveries' targets
/// and starts block each other in a cycle (only a buffer zone can break one, and the
/// large-table planner uses none).
pub(super) fn tour(scene: &Scene, legs: &Legs) -> Option<Vec<usize>> {
    let before = precedence(scene, &legs.to_move);
    let mut order: Vec<usize> = Vec::with_capacity(legs.to_move.len());
    let mut left: Vec<usize> = legs.to_move.clone();
    while !left.is_empty() {
        let ready = |j: &usize| before[*j].iter().all(|k| order.contains(k));
        let cost = |j: usize| match order.last() {
            None => legs.first[j] + legs.carry[j],
            Some(&a) => legs.between[a][j] + legs.carry[j],
        };
        let next = left
            .iter()
            .copied()
            .filter(ready)
            .min_by_key(|&j| (cost(j), j))?;
        order.push(next);
        left.retain(|&j| j != next);
    }
    improve(&mut order, legs, &before);
    Some(order)
}

/// Moves one delivery at a time to the place in the tour that ends it soonest (by the leg
/// bounds), while any move shortens it.
fn improve(order: &mut Vec<usize>, legs: &Legs, before: &[Vec<usize>]) {
    let mut best = legs.sequence_end(order);
    for _ in 0..MAX_IMPROVEMENT_ROUNDS {
        let mut improved = false;
        for from in 0..order.len() {
            for to in 0..order.len() {
                if from == to {
                    continue;
                }
                let mut candidate = order.clone();
                let j = candidate.remove(from);
                candidate.insert(to, j);
                let end = legs.sequence_end(&candidate);
                if end < best && respects(&candidate, before) {
                    best = end;
                    *order = candidate;
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
}
