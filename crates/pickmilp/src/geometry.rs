//! Axis-aligned boxes and the exact segment tests the verifier relies on.
//!
//! Every object in a scene is an axis-aligned box (the paper's AABB simplification, Fig. 3).
//! Two boxes moving on straight segments over one time step collide exactly when the
//! *difference* of their centres, itself a straight segment, enters the open box of half
//! size `h_a + h_b` around the origin (a Minkowski sum). That turns every pair test,
//! moving or not, into one segment-versus-box test, done here by the slab method.

use glam::DVec3;

/// How far (m) every proof of impossibility errs towards "possible": a lower bound that fixes a
/// column, or a check that declares a scene infeasible, treats positions this close to a region,
/// the workspace or a step's reach as inside it. It is the verifier's tolerance
/// ([`crate::verify::COLLISION_TOLERANCE_M`]), above what a solver's rounding produces (about
/// 1e-6 m on rows whose big-M is under a metre) and the validator's 1e-9 m: so no plan that a
/// backend can return and the verifier accepts is ever ruled out.
pub const PROOF_SLACK_M: f64 = 1e-5;

/// An axis-aligned box by its two corners (metres), possibly flat or a point: the one box type,
/// for scene objects (built from centre and size) and for the reachable sets of
/// `crate::analysis::reach` (intersected, dilated, merged).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: DVec3,
    /// Largest corner.
    pub max: DVec3,
}

impl Aabb {
    /// All of space.
    pub const EVERYTHING: Aabb = Aabb {
        min: DVec3::splat(f64::NEG_INFINITY),
        max: DVec3::splat(f64::INFINITY),
    };

    /// Nothing at all (every intersection with it is empty).
    pub const NOTHING: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// A box from its centre and its *full* size, the way scene files give boxes.
    pub fn from_center_size(center: DVec3, size: DVec3) -> Self {
        Self::from_center_half(center, 0.5 * size)
    }

    /// A box from its centre and its half size.
    pub fn from_center_half(center: DVec3, half: DVec3) -> Self {
        Self {
            min: center - half,
            max: center + half,
        }
    }

    /// The box of one point.
    pub fn point(p: DVec3) -> Self {
        Self { min: p, max: p }
    }

    /// Centre.
    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    /// Half of the size along each axis.
    pub fn half_size(&self) -> DVec3 {
        0.5 * (self.max - self.min)
    }

    /// How deep the two boxes' interiors overlap: the smallest per-axis overlap, or a
    /// non-positive number when they are apart or only touch.
    pub fn penetration_depth(&self, other: &Aabb) -> f64 {
        let overlap =
            (self.half_size() + other.half_size()) - (self.center() - other.center()).abs();
        overlap.min_element()
    }

    /// Whether `self` lies inside `outer` (touching allowed) within `tolerance_m`.
    pub fn is_inside(&self, outer_min: DVec3, outer_max: DVec3, tolerance_m: f64) -> bool {
        (self.min - outer_min).min_element() >= -tolerance_m
            && (outer_max - self.max).min_element() >= -tolerance_m
    }

    /// The common part of both boxes, counting boxes that miss each other by at most
    /// `tolerance_m` as touching; `None` when they are farther apart.
    pub fn intersect(&self, other: &Aabb, tolerance_m: f64) -> Option<Aabb> {
        let min = self.min.max(other.min);
        let max = self.max.min(other.max);
        if (min - max).max_element() > tolerance_m {
            return None;
        }
        Some(Aabb {
            min,
            max: max.max(min),
        })
    }

    /// The box grown by `by` on every side.
    pub fn dilate(&self, by: DVec3) -> Aabb {
        Aabb {
            min: self.min - by,
            max: self.max + by,
        }
    }

    /// Whether `other` lies inside `self` within `tolerance_m`.
    pub fn contains(&self, other: &Aabb, tolerance_m: f64) -> bool {
        (self.min - other.min).max_element() <= tolerance_m
            && (other.max - self.max).max_element() <= tolerance_m
    }

    /// The point of the box nearest to `p`.
    pub fn clamp(&self, p: DVec3) -> DVec3 {
        p.clamp(self.min, self.max)
    }

    /// The sum of the sides (m): how large the box is, for keeping the largest.
    pub fn extent(&self) -> f64 {
        (self.max - self.min).element_sum()
    }

    /// The smallest box around both.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }
}

/// The deepest that the straight segment `from → to` enters the open box of half size
/// `half_size` centred at the origin, measured as the largest over the segment of the
/// smallest per-axis distance inside the box faces. Non-positive when the segment stays
/// outside the box or only grazes its boundary.
///
/// This is the exact test for two boxes moving linearly over one step: pass the difference
/// of their centres at both ends and the sum of their half sizes.
pub fn segment_penetration(from: DVec3, to: DVec3, half_size: DVec3) -> f64 {
    // The depth along axis a at parameter s is h_a - |d_a(s)|, a concave piecewise-linear
    // function of s; their minimum over axes is concave too, so its maximum over [0, 1] is
    // found at one of the breakpoints: the ends, the zero crossings of each d_a, and the
    // crossings of two axes' depth lines. We evaluate all of them.
    let delta = to - from;
    let depth_at = |s: f64| -> f64 {
        let d = from + delta * s;
        (half_size - d.abs()).min_element()
    };
    let mut candidates: Vec<f64> = vec![0.0, 1.0];
    for a in 0..3 {
        if delta[a] != 0.0 {
            candidates.push(-from[a] / delta[a]);
        }
    }
    // Crossings of h_a - sa*(from_a + s delta_a) with h_b - sb*(from_b + s delta_b) for the
    // four sign choices sa, sb in {-1, +1}.
    for a in 0..3 {
        for b in (a + 1)..3 {
            for sa in [-1.0, 1.0] {
                for sb in [-1.0, 1.0] {
                    let slope = sa * delta[a] - sb * delta[b];
                    if slope != 0.0 {
                        let offset = half_size[a] - sa * from[a] - half_size[b] + sb * from[b];
                        candidates.push(offset / slope);
                    }
                }
            }
        }
    }
    candidates
        .into_iter()
        .filter(|s| (0.0..=1.0).contains(s))
        .map(depth_at)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Index of an axis: 0 = x, 1 = y, 2 = z.
pub type Axis = usize;

/// Short names of the axes, for names and messages.
pub const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

#[cfg(test)]
mod tests {
    use super::*;

    const H: DVec3 = DVec3::new(0.1, 0.1, 0.1);

    #[test]
    fn segment_through_the_middle_penetrates_fully() {
        let depth = segment_penetration(DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), H);
        assert!((depth - 0.1).abs() < 1e-12);
    }

    #[test]
    fn segment_passing_beside_the_box_does_not_penetrate() {
        let depth = segment_penetration(DVec3::new(-1.0, 0.2, 0.0), DVec3::new(1.0, 0.2, 0.0), H);
        assert!(depth < 0.0);
    }

    #[test]
    fn diagonal_corner_cut_is_detected() {
        // Both ends lie outside the box (each beyond a different face), but the segment
        // cuts the corner: the discrete-time check alone would miss it.
        let from = DVec3::new(-0.15, 0.05, 0.0);
        let to = DVec3::new(0.05, -0.15, 0.0);
        assert!((from.abs() - H).max_element() > 0.0);
        assert!((to.abs() - H).max_element() > 0.0);
        let depth = segment_penetration(from, to, H);
        assert!(depth > 0.01, "depth {depth}");
    }

    #[test]
    fn diagonal_that_misses_the_corner_is_clear() {
        let depth =
            segment_penetration(DVec3::new(-0.3, 0.05, 0.0), DVec3::new(0.05, -0.3, 0.0), H);
        assert!(depth <= 0.0, "depth {depth}");
    }

    #[test]
    fn touching_is_not_penetrating() {
        let depth = segment_penetration(DVec3::new(-1.0, 0.1, 0.0), DVec3::new(1.0, 0.1, 0.0), H);
        assert!(depth.abs() < 1e-12);
        let a = Aabb::from_center_size(DVec3::ZERO, DVec3::splat(0.2));
        let b = Aabb::from_center_size(DVec3::new(0.2, 0.0, 0.0), DVec3::splat(0.2));
        assert!(a.penetration_depth(&b).abs() < 1e-12);
    }

    #[test]
    fn resting_point_inside_is_penetrating() {
        let p = DVec3::new(0.05, 0.0, 0.0);
        assert!((segment_penetration(p, p, H) - 0.05).abs() < 1e-12);
    }
}
