//! Buffer zones, this project's addition to the paper: a grasp may end inside a zone of
//! `Scene::buffers` instead of on the delivery's target, and the delivery may be grasped again
//! later. The paper's Eq. (16) says "a grasp that ends puts the delivery on its target"; with a
//! zone it reads "…on its target, or in a zone" (the σ term, added in `dynamics`), and three
//! groups of rows of their own give σ its meaning:
//! - `buf-zone`: σ_{j,k,t} = 1 ⇒ p^dlv_{j,t} inside zone k's footprint, on its floor (big-M
//!   pairs whose M are the distances from the zone to the ends of the delivery's range);
//! - `buf-set`: σ_{j,k,t} ≤ Σ_i θ^plc_{i,j,t}, a set-down is a place step;
//! - `buf-cap`: Σ_{i,t} θ^pck_{i,j,t} ≤ `planning.max_grasps`.
//!
//! Nothing else changes meaning: the delivery rests where it was set down (Eq. 13), is done
//! only on its target (Eqs. 14–17, 26), and its collision pairs hold at every step (in the Hard
//! models through its gripper's regions whenever it is held, which includes the set-down step,
//! so a resting delivery is an obstacle for the others as any resting delivery is). Only the
//! deliveries that fit some zone get σ columns ([`Scene::may_regrasp`]); a scene without zones
//! builds exactly the paper's model.

use super::{Affine, Builder};
use crate::geometry::AXIS_NAMES;
use crate::milp::{ColumnKind, Group, Sense};
use crate::scene::Scene;

/// σ_{j,k,t} for every delivery j that may be grasped again and every zone k it fits; σ at
/// t = 0 is fixed to 0 (nothing was grasped before, so nothing is set down, as Eq. 8).
pub(super) fn add_columns(b: &mut Builder<'_>) {
    let scene: &Scene = b.scene;
    for j in 0..scene.deliveries.len() {
        let zones = if scene.may_regrasp(j) {
            scene.buffers_for(j)
        } else {
            Vec::new()
        };
        let per_zone = zones
            .into_iter()
            .map(|k| {
                let cols = (0..=b.steps)
                    .map(|t| {
                        let upper = if t == 0 { 0.0 } else { 1.0 };
                        b.col(
                            format!("sigma_j{j}_k{k}_t{t}"),
                            0.0,
                            upper,
                            ColumnKind::Binary,
                            Group::BufferZone,
                        )
                    })
                    .collect();
                (k, cols)
            })
            .collect();
        b.vars.set_down.push(per_zone);
    }
}

/// Σ_k σ_{j,k,t}: delivery j is set down in some zone at step t (the term Eq. 16 gains).
pub(super) fn set_down_term(b: &Builder<'_>, j: usize, t: usize) -> Affine {
    b.vars.set_down[j]
        .iter()
        .fold(Affine::default(), |e, (_, cols)| e.add_col(cols[t], 1.0))
}

/// The rows of groups `buf-zone`, `buf-set` and `buf-cap`.
pub(super) fn add_rows(b: &mut Builder<'_>) {
    let v = b.vars.clone();
    for (j, zones) in v.set_down.iter().enumerate() {
        if zones.is_empty() {
            continue;
        }
        let d = &b.scene.deliveries[j];
        let (d_lo, d_hi) = b.dlv_range[j];
        for (k, cols) in zones {
            let zone = &b.scene.buffers[*k];
            let Some((lo, hi)) = zone.set_down_range(d, &b.scene.workspace) else {
                continue;
            };
            // The zone lies in the workspace, so its range lies in the delivery's static
            // range; clamping only guards the big-M against rounding.
            let (lo, hi) = (lo.clamp(d_lo, d_hi), hi.clamp(d_lo, d_hi));
            for t in 1..=b.steps {
                let sigma = Affine::col(cols[t]);
                for a in 0..3 {
                    let p = Affine::col(v.p_dlv[j][t][a]);
                    let name = format!("bz_j{j}_k{k}_t{t}_{}", AXIS_NAMES[a]);
                    // p ≥ d_lo + (lo − d_lo) σ and p ≤ d_hi − (d_hi − hi) σ.
                    let low = Affine::constant(d_lo[a]).plus(&sigma, lo[a] - d_lo[a]);
                    let high = Affine::constant(d_hi[a]).plus(&sigma, -(d_hi[a] - hi[a]));
                    b.row(
                        Group::BufferZone,
                        format!("{name}_l"),
                        p.clone(),
                        Sense::Ge,
                        low,
                    );
                    b.row(Group::BufferZone, format!("{name}_u"), p, Sense::Le, high);
                }
                let places = (0..b.scene.end_effectors.len())
                    .fold(Affine::default(), |e, i| e.add_col(v.place[i][j][t], 1.0));
                b.row(
                    Group::BufferSetDown,
                    format!("bs_j{j}_k{k}_t{t}"),
                    sigma,
                    Sense::Le,
                    places,
                );
            }
        }
        let picks = (0..b.scene.end_effectors.len()).fold(Affine::default(), |e, i| {
            (0..=b.steps).fold(e, |e, t| e.add_col(v.pick[i][j][t], 1.0))
        });
        b.row(
            Group::GraspCap,
            format!("bc_j{j}"),
            picks,
            Sense::Le,
            Affine::constant(b.scene.planning.max_grasps as f64),
        );
    }
}
