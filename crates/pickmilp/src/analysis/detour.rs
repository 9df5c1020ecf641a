//! How far a path must travel along each axis to get around the obstacles: the distances
//! behind the J_dist bounds of a schedule ([`super::schedule`]).
//!
//! Why: a leg's straight per-axis distance misses the climb over a wall. Over the default wall
//! the straight legs gave about 80 % of the optimal J_dist of two grippers and three
//! deliveries, too little to rule out a schedule before solving it; the climb is most of the
//! rest.
//!
//! How, for one obstacle: the moving centre may not enter the open box `E`, the obstacle
//! widened by the moving box's half size (the Minkowski sum of [`super::regions`]). When a
//! leg's two ends lie on opposite sides of `E` along an axis k, the path is continuous
//! (consecutive positions share a region of the pair, so each segment is clear; Eqs. 22–25)
//! and so at some moment strictly inside `E`'s slab along k; there it is outside `E` along one
//! of the two other axes m, at or below `E`'s low face or at or above its high face, and inside
//! the centre's range. It therefore travels along m at least from its start to that face and
//! back to its end, and along every axis at least the straight distance. Each choice of (m,
//! side) is an *alternative*; every path travels at least one alternative's distances on all
//! three axes at once, and along m it travels out to the face before it travels back (a step
//! moves along a straight segment, so no step does both: the way back begins only after the
//! way out is covered). Each obstacle and separating axis gives one set of alternatives, and
//! each set bounds alone.
//!
//! When, too: let a be the last step the path is on the start's side of `E`'s slab along k
//! before the first step b it is on the end's side. The segment from a shares a region with the
//! next position, which is not on the start's side: so at step a the path is beyond some face
//! (an alternative R, along m ≠ k), and at step b beyond some face R' (the same argument
//! backwards), having covered the slab's width along k between them. A path therefore needs
//! the steps out to R's face, the steps across, and the steps from R''s face to its end
//! ([`Alternative::to_face`], [`DetourSet::crossing`], [`Alternative::from_face`]), and travels
//! at least the ways of R and of R'; a pair a leg has not the steps for is no way of its
//! plans (`super::schedule`: a leg round the end of a wall that needs a step more than the
//! climb over it). Proof slack: `E` is shrunk and the range widened by
//! [`PROOF_SLACK_M`], so a position a solver's rounding puts a hair inside is never excluded.

use glam::DVec3;

use crate::geometry::{Aabb, PROOF_SLACK_M};
use crate::scene::Scene;

/// The distances (m) a path travels along each axis, in two parts: out, then back (the way
/// back begins only once the way out is covered; 0 where an axis has one part).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Way {
    /// `[out, back]` per axis.
    pub axes: [[f64; 2]; 3],
}

impl Way {
    /// One part per axis.
    pub fn straight(d: DVec3) -> Way {
        Way {
            axes: [[d.x, 0.0], [d.y, 0.0], [d.z, 0.0]],
        }
    }

    /// The whole distance along each axis.
    pub fn total(&self) -> DVec3 {
        DVec3::from_array(self.axes.map(|[out, back]| out + back))
    }

    /// Every part shortened by `by` (m per axis), never below zero; an axis of one part by
    /// twice `by` (its two ends).
    pub fn shortened(mut self, by: DVec3) -> Way {
        for (a, [out, back]) in self.axes.iter_mut().enumerate() {
            let by = by[a].abs();
            if *back > 0.0 {
                *out = (*out - by).max(0.0);
                *back = (*back - by).max(0.0);
            } else {
                *out = (*out - 2.0 * by).max(0.0);
            }
        }
        self
    }
}

/// The ways every path of one leg travels at least.
#[derive(Clone, Debug, PartialEq)]
pub struct Detours {
    /// The straight way.
    pub straight: Way,
    /// Sets of alternatives: for every path and every set, some alternative of the set is at
    /// most the path's way on every axis and part.
    pub sets: Vec<DetourSet>,
}

impl Detours {
    /// The ways of a path whose ends lie at most `by` (m per axis) from this one's, and that
    /// stays within `by` of it in between: every part shortened by `by`
    /// ([`Way::shortened`]), every distance to or from a face by `by`, every crossing by twice
    /// `by` (its two ends).
    pub fn shortened(mut self, by: DVec3) -> Detours {
        self.straight = self.straight.shortened(by);
        for set in &mut self.sets {
            set.crossing = (set.crossing - 2.0 * by[set.axis].abs()).max(0.0);
            for alternative in &mut set.alternatives {
                let by_m = by[alternative.axis].abs();
                alternative.way = alternative.way.shortened(by);
                alternative.to_face = (alternative.to_face - by_m).max(0.0);
                alternative.from_face = (alternative.from_face - by_m).max(0.0);
            }
        }
        self
    }
}

/// One obstacle and one axis k that separates a leg's ends: the path crosses `E`'s slab along
/// k while beyond a face of `E` along another axis (see the module's doc).
#[derive(Clone, Debug, PartialEq)]
pub struct DetourSet {
    /// The separating axis k.
    pub axis: usize,
    /// The width (m) of `E` along k, which the path covers from the last step it is on the
    /// start's side to the first step it is on the end's side.
    pub crossing: f64,
    /// One per face of `E` the path may be beyond while it crosses.
    pub alternatives: Vec<Alternative>,
}

/// The way of a path that is beyond one face of `E` (along axis m ≠ k) when it begins to cross,
/// or when it ends its crossing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alternative {
    /// The distances along every axis of a path that reaches the face.
    pub way: Way,
    /// The face's axis m.
    pub axis: usize,
    /// How far (m) along m the leg's start lies short of the face (0: beyond it).
    pub to_face: f64,
    /// How far (m) along m the leg's end lies short of the face (0: beyond it).
    pub from_face: f64,
}

/// The detours of a box of half size `half` whose centre goes from `from` to `to` inside the
/// workspace, around the scene's obstacles (see the module's doc).
pub fn detours(scene: &Scene, half: DVec3, (from, to): (DVec3, DVec3)) -> Detours {
    let range = Aabb {
        min: scene.workspace.min + half - DVec3::splat(PROOF_SLACK_M),
        max: scene.workspace.max - half + DVec3::splat(PROOF_SLACK_M),
    };
    let straight = Way::straight((to - from).abs());
    let mut sets = Vec::new();
    for o in &scene.obstacles {
        let reach = half + 0.5 * o.size - DVec3::splat(PROOF_SLACK_M);
        if reach.min_element() <= 0.0 {
            continue;
        }
        let forbidden = Aabb::from_center_half(o.center, reach);
        for k in 0..3 {
            let separated =
                |a: DVec3, b: DVec3| a[k] <= forbidden.min[k] && b[k] >= forbidden.max[k];
            if !(separated(from, to) || separated(to, from)) {
                continue;
            }
            let mut alternatives = Vec::new();
            for m in (0..3).filter(|&m| m != k) {
                for above in [false, true] {
                    let (face, inside) = if above {
                        (forbidden.max[m], range.max[m] >= forbidden.max[m])
                    } else {
                        (forbidden.min[m], range.min[m] <= forbidden.min[m])
                    };
                    if !inside {
                        continue;
                    }
                    let short = |p: f64| (if above { face - p } else { p - face }).max(0.0);
                    let mut way = straight;
                    way.axes[m] = via(from[m], to[m], face, above);
                    alternatives.push(Alternative {
                        way,
                        axis: m,
                        to_face: short(from[m]),
                        from_face: short(to[m]),
                    });
                }
            }
            sets.push(DetourSet {
                axis: k,
                crossing: forbidden.max[k] - forbidden.min[k],
                alternatives,
            });
        }
    }
    Detours { straight, sets }
}

/// The least way from `a` to `b` through some `y ≥ face` (`above`) or `y ≤ face`: straight
/// when an end is already beyond the face, else out to the face and back.
fn via(a: f64, b: f64, face: f64, above: bool) -> [f64; 2] {
    let (reached, out, back) = if above {
        (a.max(b) >= face, face - a, face - b)
    } else {
        (a.min(b) <= face, a - face, b - face)
    };
    if reached {
        [(a - b).abs(), 0.0]
    } else {
        [out, back]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::presets::preset;

    fn wall_scene() -> Scene {
        preset("two-deliveries-wall")
            .and_then(Result::ok)
            .expect("preset")
    }

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4
    }

    #[test]
    fn a_leg_over_the_wall_must_climb_or_go_round_its_end() {
        // The default wall: x in [0.375, 0.425], y in [-0.25, 0.25], z up to 0.15; a box of
        // half size 0.02 from (0.2, 0.1, 0.07) to (0.6, -0.1, 0.07).
        let scene = wall_scene();
        let half = DVec3::splat(0.02);
        let (a, b) = (DVec3::new(0.2, 0.1, 0.07), DVec3::new(0.6, -0.1, 0.07));
        let d = detours(&scene, half, (a, b));
        assert!(
            (d.straight.total() - DVec3::new(0.4, 0.2, 0.0))
                .abs()
                .max_element()
                < 1e-12
        );
        assert_eq!(d.sets.len(), 1, "{d:?}");
        let set = &d.sets[0];
        // Separated along x; the crossing is the wall's width and the box's: 0.05 + 0.04.
        assert_eq!(set.axis, 0);
        assert!((set.crossing - 0.09).abs() < 1e-4, "{set:?}");
        // Round either end of the wall (y beyond ±0.27) or over it (z up to 0.17, then down);
        // not under: the wall stands on the table, below it is outside the range.
        assert_eq!(set.alternatives.len(), 3, "{set:?}");
        let over = set
            .alternatives
            .iter()
            .find(|a| close(a.way.axes[2], [0.1, 0.1]) && close(a.way.axes[1], [0.2, 0.0]))
            .expect("over the wall");
        assert_eq!(over.axis, 2);
        assert!((over.to_face - 0.1).abs() < 1e-4 && (over.from_face - 0.1).abs() < 1e-4);
        let low_end = set
            .alternatives
            .iter()
            .find(|a| close(a.way.axes[1], [0.37, 0.17]))
            .expect("round the end at y = -0.27");
        assert!((low_end.to_face - 0.37).abs() < 1e-4 && (low_end.from_face - 0.17).abs() < 1e-4);
        assert!(set
            .alternatives
            .iter()
            .any(|a| close(a.way.axes[1], [0.17, 0.37])));
        // Every alternative is longer than the straight way on some axis.
        let longer = d.straight.total() + DVec3::splat(0.1);
        assert!(set
            .alternatives
            .iter()
            .all(|a| a.way.total().cmpgt(longer).any()));
        // Shortened by a margin: a part by it, an axis of one part by twice it, never below 0;
        // a distance to or from a face by it, the crossing by twice it.
        let s = d.clone().shortened(DVec3::new(0.01, 0.05, 0.08));
        let set = &s.sets[0];
        assert!((set.crossing - 0.07).abs() < 1e-4, "{set:?}");
        assert!(set
            .alternatives
            .iter()
            .any(|a| close(a.way.axes[2], [0.02, 0.02])
                && close(a.way.axes[1], [0.1, 0.0])
                && (a.to_face - 0.02).abs() < 1e-4));
        assert!(set
            .alternatives
            .iter()
            .any(|a| close(a.way.axes[1], [0.32, 0.12]) && (a.from_face - 0.12).abs() < 1e-4));
        assert!(close(s.straight.axes[2], [0.0, 0.0]));
    }

    #[test]
    fn a_leg_on_one_side_of_the_wall_has_no_detour() {
        let scene = wall_scene();
        let half = DVec3::splat(0.02);
        let d = detours(
            &scene,
            half,
            (DVec3::new(0.1, 0.1, 0.07), DVec3::new(0.3, -0.1, 0.07)),
        );
        assert!(d.sets.is_empty());
        // Ends above the wall: the straight path is clear, so some alternative of every set
        // is no longer than it.
        let high = detours(
            &scene,
            half,
            (DVec3::new(0.2, 0.1, 0.3), DVec3::new(0.6, -0.1, 0.3)),
        );
        assert!(!high.sets.is_empty());
        assert!(high
            .sets
            .iter()
            .all(|set| set.alternatives.iter().any(|a| a.way == high.straight)));
    }

    #[test]
    fn via_goes_out_and_back_only_when_both_ends_fall_short() {
        assert_eq!(via(0.0, 1.0, 0.5, true), [1.0, 0.0]);
        assert!(close(via(0.1, 0.2, 0.5, true), [0.4, 0.3]));
        assert!(close(via(0.6, 0.7, 0.5, false), [0.1, 0.2]));
        assert!(close(via(0.4, 0.7, 0.5, false), [0.3, 0.0]));
    }
}
