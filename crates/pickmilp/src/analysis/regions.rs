//! Collision-free regions (Arantes et al., the paper's Fig. 5 and Eqs. 18–25).
//!
//! Around a box B, a moving box of half size `h` is safe exactly when its centre lies in one
//! of six half-spaces beyond B's faces, each pushed out by `h` (a Minkowski sum). Requiring
//! the centre to share one such region at two consecutive steps makes the straight segment
//! between them safe, because each region is convex; neighbouring regions overlap at the
//! corners, which is what lets a path turn around B.
//!
//! We express every pair in *difference* coordinates `d = p_moving − p_other`, so the same
//! code serves fixed obstacles (`p_other` constant) and moving deliveries or grippers (the
//! paper's `p^ee − p^dlv'` of Eq. 19). Each region is clipped to the range `d` can take; a
//! region outside that range is dropped (its binary would always be 0), and a region that
//! covers the whole range means the pair can never collide, so it needs no binaries at all.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::geometry::{Axis, AXIS_NAMES};

/// One of the six faces of a box; the region beyond it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Face {
    /// Beyond the face of smallest x.
    XMinus,
    /// Beyond the face of largest x.
    XPlus,
    /// Beyond the face of smallest y.
    YMinus,
    /// Beyond the face of largest y.
    YPlus,
    /// Below the box.
    ZMinus,
    /// Above the box.
    ZPlus,
}

impl Face {
    /// All six, in a fixed order.
    pub const ALL: [Face; 6] = [
        Face::XMinus,
        Face::XPlus,
        Face::YMinus,
        Face::YPlus,
        Face::ZMinus,
        Face::ZPlus,
    ];

    /// The axis this face is normal to.
    pub fn axis(self) -> Axis {
        match self {
            Face::XMinus | Face::XPlus => 0,
            Face::YMinus | Face::YPlus => 1,
            Face::ZMinus | Face::ZPlus => 2,
        }
    }

    /// Whether the region lies on the negative side of the box along [`Face::axis`].
    pub fn is_minus(self) -> bool {
        matches!(self, Face::XMinus | Face::YMinus | Face::ZMinus)
    }

    /// Short name such as `x-` or `z+`, used in column names and messages.
    pub fn short_name(self) -> String {
        format!(
            "{}{}",
            AXIS_NAMES[self.axis()],
            if self.is_minus() { "-" } else { "+" }
        )
    }

    /// Name safe inside LP/MPS identifiers, such as `xm` or `zp`.
    pub fn ident(self) -> String {
        format!(
            "{}{}",
            AXIS_NAMES[self.axis()],
            if self.is_minus() { "m" } else { "p" }
        )
    }
}

/// A collision-free region in difference coordinates: `d[axis] ≤ bound` for a minus face,
/// `d[axis] ≥ bound` for a plus face, the other two axes free within the reachable range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Which face of the other box the region lies beyond.
    pub face: Face,
    /// The face's coordinate, widened by the moving box's half size (m).
    pub bound: f64,
}

impl Region {
    /// Whether the difference `d` lies in the region, within `tolerance_m`.
    pub fn contains(&self, d: DVec3, tolerance_m: f64) -> bool {
        let a = self.face.axis();
        if self.face.is_minus() {
            d[a] <= self.bound + tolerance_m
        } else {
            d[a] >= self.bound - tolerance_m
        }
    }

    /// The region as a box in world coordinates: the other box's centre `other_center` plus
    /// the region, clipped to the range `[d_min, d_max]` of differences. This is what the app
    /// draws: exactly the set the formulation constrains.
    pub fn world_box(&self, other_center: DVec3, d_min: DVec3, d_max: DVec3) -> (DVec3, DVec3) {
        let (mut lo, mut hi) = (d_min, d_max);
        let a = self.face.axis();
        if self.face.is_minus() {
            hi[a] = hi[a].min(self.bound);
        } else {
            lo[a] = lo[a].max(self.bound);
        }
        (other_center + lo, other_center + hi)
    }
}

/// The regions of one pair of boxes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairRegions {
    /// The non-empty regions, in [`Face::ALL`] order. Empty when `always_clear` is set.
    pub regions: Vec<Region>,
    /// A face whose region covers every difference the pair can have: the pair can never
    /// collide and needs no constraints.
    pub always_clear: Option<Face>,
}

impl PairRegions {
    /// The region beyond `face`, if it is part of the encoding.
    pub fn region(&self, face: Face) -> Option<&Region> {
        self.regions.iter().find(|r| r.face == face)
    }
}

/// The six regions of a pair whose centre difference `d` ranges over `[d_min, d_max]` and
/// whose half sizes add up to `half_sum`: Arantes' encoding clipped to the reachable range.
pub fn pair_regions(half_sum: DVec3, d_min: DVec3, d_max: DVec3) -> PairRegions {
    let mut regions = Vec::new();
    for face in Face::ALL {
        let a = face.axis();
        if face.is_minus() {
            let bound = -half_sum[a];
            if bound >= d_max[a] {
                return PairRegions {
                    regions: Vec::new(),
                    always_clear: Some(face),
                };
            }
            if bound >= d_min[a] {
                regions.push(Region { face, bound });
            }
        } else {
            let bound = half_sum[a];
            if bound <= d_min[a] {
                return PairRegions {
                    regions: Vec::new(),
                    always_clear: Some(face),
                };
            }
            if bound <= d_max[a] {
                regions.push(Region { face, bound });
            }
        }
    }
    PairRegions {
        regions,
        always_clear: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_on_the_table_has_no_region_below_it() {
        // A gripper of half size 0.02 whose centre ranges over the workspace shrunk by it,
        // against a wall of half size (0.025, 0.25, 0.075) standing on the table at x = 0.4.
        let h = DVec3::splat(0.02) + DVec3::new(0.025, 0.25, 0.075);
        let centre = DVec3::new(0.4, 0.0, 0.075);
        let lo = DVec3::new(0.02, -0.28, 0.02) - centre;
        let hi = DVec3::new(0.78, 0.28, 0.38) - centre;
        let pair = pair_regions(h, lo, hi);
        assert_eq!(pair.always_clear, None);
        let faces: Vec<Face> = pair.regions.iter().map(|r| r.face).collect();
        assert_eq!(
            faces,
            vec![
                Face::XMinus,
                Face::XPlus,
                Face::YMinus,
                Face::YPlus,
                Face::ZPlus
            ]
        );
        let top = pair.region(Face::ZPlus).copied().unwrap_or(Region {
            face: Face::ZPlus,
            bound: 0.0,
        });
        assert!((top.bound - 0.095).abs() < 1e-12);
        // The top region, drawn in world coordinates, starts 2 cm above the wall's top.
        let (min, max) = top.world_box(centre, lo, hi);
        assert!((min.z - 0.17).abs() < 1e-12 && (max.z - 0.38).abs() < 1e-12);
    }

    #[test]
    fn far_away_box_is_always_clear() {
        let pair = pair_regions(DVec3::splat(0.05), DVec3::splat(0.1), DVec3::splat(0.5));
        assert!(pair.always_clear.is_some());
        assert!(pair.regions.is_empty());
    }

    #[test]
    fn containment_respects_tolerance() {
        let r = Region {
            face: Face::XPlus,
            bound: 0.1,
        };
        assert!(r.contains(DVec3::new(0.1 - 1e-9, 0.0, 0.0), 1e-8));
        assert!(!r.contains(DVec3::new(0.09, 0.0, 0.0), 1e-8));
    }
}
