//! Collision-free encoding: region rows (18)–(21), path rows (22)–(25), the Hard model's
//! links (31)–(32), and our gripper–gripper pairs.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::{Affine, Builder, Model};
use crate::analysis::regions::{pair_regions, Face, PairRegions};
use crate::milp::{ColumnKind, Group, Sense};

/// Which two kinds of object a collision pair relates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PairKind {
    /// Gripper `a` and obstacle `b` (Eqs. 18, 22).
    EeObs,
    /// Gripper `a` and delivery `b` (Eqs. 19, 23).
    EeDlv,
    /// Delivery `a` and obstacle `b` (Eqs. 20, 24 or 31).
    DlvObs,
    /// Delivery `a` and delivery `b` (Eqs. 21, 25 or 32), an ordered pair.
    DlvDlv,
    /// Gripper `a` and gripper `b`, `a < b` (ours).
    EeEe,
}

impl PairKind {
    fn groups(self) -> (Group, Group) {
        match self {
            PairKind::EeObs => (Group::EeObsRegion18, Group::EeObsPath22),
            PairKind::EeDlv => (Group::EeDlvRegion19, Group::EeDlvPath23),
            PairKind::DlvObs => (Group::DlvObsRegion20, Group::DlvObsPath24),
            PairKind::DlvDlv => (Group::DlvDlvRegion21, Group::DlvDlvPath25),
            PairKind::EeEe => (Group::EeEeRegion, Group::EeEePath),
        }
    }

    fn ident(self) -> &'static str {
        match self {
            PairKind::EeObs => "zeo",
            PairKind::EeDlv => "zed",
            PairKind::DlvObs => "zdo",
            PairKind::DlvDlv => "zdd",
            PairKind::EeEe => "zee",
        }
    }
}

/// One collision pair of the model and its region columns.
#[derive(Clone, Debug)]
pub struct PairVars {
    /// The kinds of the two objects.
    pub kind: PairKind,
    /// Index of the moving object (gripper or delivery).
    pub a: usize,
    /// Index of the other object.
    pub b: usize,
    /// The regions, in difference coordinates `p_a − p_b`.
    pub regions: PairRegions,
    /// Range of the difference (min, max) the regions are clipped to.
    pub d_range: (DVec3, DVec3),
    /// Region columns `z[r][t]`, one per region of `regions.regions` and step.
    pub z: Vec<Vec<usize>>,
    /// Whether `z` are binaries (own choice) or continuous links to a gripper's choice (Hard).
    pub binary: bool,
}

/// The difference p_a − p_b at step t, per axis, as affine expressions.
fn difference(b: &Builder<'_>, kind: PairKind, ia: usize, ib: usize, t: usize) -> [Affine; 3] {
    let v = &b.vars;
    [0, 1, 2].map(|a| match kind {
        PairKind::EeObs => Affine {
            terms: vec![(v.p_ee[ia][t][a], 1.0)],
            constant: -b.scene.obstacles[ib].center[a],
        },
        PairKind::DlvObs => Affine {
            terms: vec![(v.p_dlv[ia][t][a], 1.0)],
            constant: -b.scene.obstacles[ib].center[a],
        },
        PairKind::EeDlv => Affine::col(v.p_ee[ia][t][a]).add_col(v.p_dlv[ib][t][a], -1.0),
        PairKind::DlvDlv => Affine::col(v.p_dlv[ia][t][a]).add_col(v.p_dlv[ib][t][a], -1.0),
        PairKind::EeEe => Affine::col(v.p_ee[ia][t][a]).add_col(v.p_ee[ib][t][a], -1.0),
    })
}

/// Half sizes and centre ranges of both objects of a pair.
fn pair_geometry(b: &Builder<'_>, kind: PairKind, ia: usize, ib: usize) -> (DVec3, DVec3, DVec3) {
    let s = b.scene;
    let (ha, (lo_a, hi_a)) = match kind {
        PairKind::EeObs | PairKind::EeDlv | PairKind::EeEe => {
            (s.end_effectors[ia].half_size(), b.ee_range[ia])
        }
        PairKind::DlvObs | PairKind::DlvDlv => (s.deliveries[ia].half_size(), b.dlv_range[ia]),
    };
    let (hb, (lo_b, hi_b)) = match kind {
        PairKind::EeObs | PairKind::DlvObs => {
            let o = &s.obstacles[ib];
            (0.5 * o.size, (o.center, o.center))
        }
        PairKind::EeDlv | PairKind::DlvDlv => (s.deliveries[ib].half_size(), b.dlv_range[ib]),
        PairKind::EeEe => (s.end_effectors[ib].half_size(), b.ee_range[ib]),
    };
    (ha + hb, lo_a - hi_b, hi_a - lo_b)
}

/// Adds the region columns and rows (18)–(21) of a pair, and its path rows (22)–(25) when the
/// pair makes its own region choice. Returns `None` when the pair can never collide.
fn add_pair(
    b: &mut Builder<'_>,
    kind: PairKind,
    ia: usize,
    ib: usize,
    binary: bool,
) -> Option<usize> {
    let (half_sum, d_min, d_max) = pair_geometry(b, kind, ia, ib);
    let regions = pair_regions(half_sum, d_min, d_max);
    if regions.always_clear.is_some() {
        return None;
    }
    let prefix = format!("{}_{ia}_{ib}", kind.ident());
    let col_kind = if binary {
        ColumnKind::Binary
    } else {
        ColumnKind::Continuous
    };
    let (region_group, _) = kind.groups();
    let z: Vec<Vec<usize>> = regions
        .regions
        .iter()
        .map(|region| {
            let face = region.face.ident();
            (0..=b.steps)
                .map(|t| {
                    b.col(
                        format!("{prefix}_{face}_t{t}"),
                        0.0,
                        1.0,
                        col_kind,
                        region_group,
                    )
                })
                .collect()
        })
        .collect();
    let pair = PairVars {
        kind,
        a: ia,
        b: ib,
        regions,
        d_range: (d_min, d_max),
        z,
        binary,
    };
    region_rows(b, &pair, &prefix);
    if binary {
        path_rows(b, &pair, &prefix);
    }
    b.vars.pairs.push(pair);
    Some(b.vars.pairs.len() - 1)
}

/// (18)–(21): z = 1 ⇒ the pair's difference is in the region; z = 0 leaves it anywhere in its
/// range. The big-M is the distance from the region's bound to the far end of the range.
fn region_rows(b: &mut Builder<'_>, pair: &PairVars, prefix: &str) {
    let (region_group, _) = pair.kind.groups();
    let (d_min, d_max) = pair.d_range;
    for t in 0..=b.steps {
        let d = difference(b, pair.kind, pair.a, pair.b, t);
        for (r, region) in pair.regions.regions.iter().enumerate() {
            let a = region.face.axis();
            let zc = pair.z[r][t];
            let name = format!(
                "{}_{prefix}_{}_t{t}",
                region_group.ident(),
                region.face.ident()
            );
            if region.face.is_minus() {
                let lhs = d[a].clone().add_col(zc, d_max[a] - region.bound);
                b.row(
                    region_group,
                    name,
                    lhs,
                    Sense::Le,
                    Affine::constant(d_max[a]),
                );
            } else {
                let lhs = d[a].clone().add_col(zc, -(region.bound - d_min[a]));
                b.row(
                    region_group,
                    name,
                    lhs,
                    Sense::Ge,
                    Affine::constant(d_min[a]),
                );
            }
        }
    }
}

/// (22)–(25): ∨_r (z_{r,t} ∧ z_{r,t+1}) = 1, by Eqs. (2)–(3): an auxiliary w_{r,t} ≤ z_{r,t},
/// w_{r,t} ≤ z_{r,t+1} per region and Σ_r w_{r,t} ≥ 1 (w ≥ z + z' − 1 is not needed: a larger
/// w only helps the sum, and Σ w ≥ 1 with w below both z forces one shared region).
fn path_rows(b: &mut Builder<'_>, pair: &PairVars, prefix: &str) {
    let (_, path_group) = pair.kind.groups();
    for t in 0..b.steps {
        let mut any = Affine::default();
        for (r, region) in pair.regions.regions.iter().enumerate() {
            let face = region.face.ident();
            let w = b.col(
                format!("w{prefix}_{face}_t{t}"),
                0.0,
                1.0,
                ColumnKind::Continuous,
                path_group,
            );
            let name = format!("{}_{prefix}_{face}_t{t}", path_group.ident());
            let (wa, now, next) = (
                Affine::col(w),
                Affine::col(pair.z[r][t]),
                Affine::col(pair.z[r][t + 1]),
            );
            b.row(path_group, format!("{name}_a"), wa.clone(), Sense::Le, now);
            b.row(path_group, format!("{name}_b"), wa, Sense::Le, next);
            any = any.add_col(w, 1.0);
        }
        let name = format!("{}_{prefix}_t{t}", path_group.ident());
        b.row(path_group, name, any, Sense::Ge, Affine::constant(1.0));
    }
}

/// The column of `face` of pair `index`, at step t, if the pair has that region.
fn face_col(b: &Builder<'_>, index: usize, face: Face, t: usize) -> Option<usize> {
    let pair = &b.vars.pairs[index];
    pair.regions
        .regions
        .iter()
        .position(|r| r.face == face)
        .map(|r| pair.z[r][t])
}

/// θ_{i,j,t} of Eqs. (31)–(32): θ^cry as printed, or θ^gsp + θ^plc ("held": pick, carry and
/// place steps) by default; see the module docs of `formulation`.
fn held(b: &Builder<'_>, i: usize, j: usize, t: usize) -> Affine {
    if b.options.printed_hard {
        Affine::col(b.vars.carry[i][j][t])
    } else {
        Affine::col(b.vars.grasp[i][j][t]).add_col(b.vars.place[i][j][t], 1.0)
    }
}

/// Eqs. (31)/(32): y_{r,t} = ∨_i (z^{ee}_{i,r,t} ∧ θ_{i,j,t}) for every region r of the
/// delivery pair `dlv_pair`, where `ee_pairs[i]` is gripper i's pair with the same other object.
fn link(b: &mut Builder<'_>, group: Group, dlv_pair: usize, j: usize, ee_pairs: &[usize]) {
    let pair = b.vars.pairs[dlv_pair].clone();
    let prefix = format!("{}_{}_{}", group.ident(), pair.a, pair.b);
    let link = Link {
        group,
        prefix: &prefix,
        j,
        ee_pairs,
    };
    for t in 0..=b.steps {
        for (r, region) in pair.regions.regions.iter().enumerate() {
            let y = Affine::col(pair.z[r][t]);
            if b.options.printed_hard {
                printed_link_rows(b, &link, &y, region.face, t);
            } else {
                forcing_link_rows(b, &link, &y, region.face, t);
            }
        }
        forbidden_faces(b, &link, &pair, t);
    }
}

/// One delivery pair's links to the grippers' pairs with the same other object.
struct Link<'a> {
    group: Group,
    prefix: &'a str,
    j: usize,
    ee_pairs: &'a [usize],
}

/// Our (31)/(32): only the forcing half matters. y = 1 confines the delivery and costs nothing,
/// so any solution with a larger y stays a solution, at the same cost, when y is lowered to what
/// the grippers force. The printed equality's y ≤ z, y ≤ θ, y ≤ Σ w (and the auxiliaries w)
/// therefore leave the optimum unchanged; we keep y ≥ z_i + θ_i − 1 for each gripper i.
fn forcing_link_rows(b: &mut Builder<'_>, link: &Link<'_>, y: &Affine, face: Face, t: usize) {
    for (i, &ee_pair) in link.ee_pairs.iter().enumerate() {
        let Some(gz) = face_col(b, ee_pair, face, t) else {
            continue;
        };
        let theta = held(b, i, link.j, t);
        let name = format!("{}_{}_i{i}_t{t}", link.prefix, face.ident());
        let forced = Affine::col(gz)
            .plus(&theta, 1.0)
            .plus(&Affine::constant(-1.0), 1.0);
        b.row(link.group, name, y.clone(), Sense::Ge, forced);
    }
}

/// (31)/(32) as printed: y = ∨_i (z_i ∧ θ_i), by Eqs. (2)–(3); with one gripper, y = z ∧ θ.
fn printed_link_rows(b: &mut Builder<'_>, link: &Link<'_>, y: &Affine, face: Face, t: usize) {
    let (group, prefix) = (link.group, link.prefix);
    let f = face.ident();
    let mut ands = Vec::new();
    for (i, &ee_pair) in link.ee_pairs.iter().enumerate() {
        let theta = held(b, i, link.j, t);
        let Some(gz) = face_col(b, ee_pair, face, t) else {
            continue;
        };
        let gz = Affine::col(gz);
        if link.ee_pairs.len() == 1 {
            ands.push(None);
            b.and(group, &format!("{prefix}_{f}_t{t}"), y, (&gz, &theta), true);
        } else {
            let w = b.col(
                format!("l{prefix}_{f}_i{i}_t{t}"),
                0.0,
                1.0,
                ColumnKind::Continuous,
                group,
            );
            let (wa, name) = (Affine::col(w), format!("{prefix}_{f}_i{i}_t{t}"));
            b.and(group, &name, &wa, (&gz, &theta), true);
            b.row(group, format!("{name}_or"), y.clone(), Sense::Ge, wa);
            ands.push(Some(w));
        }
    }
    if link.ee_pairs.len() > 1 || ands.is_empty() {
        // y ≤ Σ_i w_i (an empty sum: no gripper can use this face, so y = 0).
        let sum = ands
            .into_iter()
            .flatten()
            .fold(Affine::default(), |s, w| s.add_col(w, 1.0));
        b.row(
            group,
            format!("{prefix}_{f}_t{t}_sum"),
            y.clone(),
            Sense::Le,
            sum,
        );
    }
}

/// A gripper may not use, while holding the delivery, a face whose region the held delivery
/// cannot be in at all.
fn forbidden_faces(b: &mut Builder<'_>, link: &Link<'_>, pair: &PairVars, t: usize) {
    for (i, &ee_pair) in link.ee_pairs.iter().enumerate() {
        let ee_regions = b.vars.pairs[ee_pair].regions.regions.clone();
        for region in ee_regions
            .iter()
            .filter(|r| pair.regions.region(r.face).is_none())
        {
            if let Some(gz) = face_col(b, ee_pair, region.face, t) {
                let theta = held(b, i, link.j, t);
                let name = format!("{}_{}_i{i}_t{t}_no", link.prefix, region.face.ident());
                let lhs = Affine::col(gz).plus(&theta, 1.0);
                b.row(link.group, name, lhs, Sense::Le, Affine::constant(1.0));
            }
        }
    }
}

pub(super) fn add(b: &mut Builder<'_>) {
    let n_ee = b.scene.end_effectors.len();
    let n_dlv = b.scene.deliveries.len();
    let n_obs = b.scene.obstacles.len();
    // Gripper pairs: always their own binaries, in every model.
    let mut ee_obs = vec![vec![None; n_obs]; n_ee];
    let mut ee_dlv = vec![vec![None; n_dlv]; n_ee];
    for i in 0..n_ee {
        for k in 0..n_obs {
            ee_obs[i][k] = add_pair(b, PairKind::EeObs, i, k, true);
        }
        for j in 0..n_dlv {
            ee_dlv[i][j] = add_pair(b, PairKind::EeDlv, i, j, true);
        }
    }
    for i1 in 0..n_ee {
        for i2 in (i1 + 1)..n_ee {
            add_pair(b, PairKind::EeEe, i1, i2, true);
        }
    }
    // J_route (Eq. 33): the gripper's regions below a delivery and beside it along y.
    for pair in &b.vars.pairs {
        if pair.kind == PairKind::EeDlv {
            for (r, region) in pair.regions.regions.iter().enumerate() {
                if matches!(region.face, Face::ZMinus | Face::YMinus | Face::YPlus) {
                    b.vars.route.extend(pair.z[r].iter().copied());
                }
            }
        }
    }
    // Delivery pairs: own binaries in Baseline; in Hard, links to the holding gripper's
    // choice, unless some gripper can never meet the other object (nothing to link to).
    let hard = b.options.model != Model::Baseline;
    for j in 0..n_dlv {
        for k in 0..n_obs {
            let partners: Option<Vec<usize>> = (0..n_ee).map(|i| ee_obs[i][k]).collect();
            let linked = hard && partners.is_some();
            if let Some(p) = add_pair(b, PairKind::DlvObs, j, k, !linked) {
                if let (true, Some(partners)) = (linked, partners) {
                    link(b, Group::DlvObsLink31, p, j, &partners);
                }
            }
        }
        for j2 in 0..n_dlv {
            if j2 == j {
                continue;
            }
            let partners: Option<Vec<usize>> = (0..n_ee).map(|i| ee_dlv[i][j2]).collect();
            let linked = hard && partners.is_some();
            if let Some(p) = add_pair(b, PairKind::DlvDlv, j, j2, !linked) {
                if let (true, Some(partners)) = (linked, partners) {
                    link(b, Group::DlvDlvLink32, p, j, &partners);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::milp::Group;

    #[test]
    fn the_region_rows_as_built_hold_ms_never_below_what_the_bounds_need() {
        let scene = crate::scene::presets::default_scene();
        let options = crate::formulation::ModelOptions {
            model: crate::milp::Model::Baseline,
            ..crate::formulation::ModelOptions::default()
        };
        let f = super::super::build(&scene, options).expect("builds");
        let groups = f.milp.big_m_groups();
        let region = groups
            .iter()
            .find(|g| g.group == Group::EeObsRegion18)
            .expect("gripper–obstacle regions are big-M rows");
        assert!(region.rows > 0 && region.m_min > 0.0);
        assert!(region.m_max >= region.needed_max - 1e-9, "{region:?}");
        // Looser than needed somewhere: at t = 0 the gripper's position is fixed by its
        // bounds, so its rows would hold with a smaller M than the workspace's.
        assert!(region.excess_max > 0.1, "{region:?}");
        let regions = [
            Group::EeObsRegion18,
            Group::EeDlvRegion19,
            Group::DlvObsRegion20,
            Group::DlvDlvRegion21,
        ];
        for g in groups.iter().filter(|g| regions.contains(&g.group)) {
            assert_eq!(g.below_needed, 0, "{g:?}");
        }
        // Logic rows (the path rows' auxiliaries in [0, 1]) are not big-M rows.
        assert!(
            groups.iter().all(|g| g.group != Group::EeObsPath22),
            "{groups:?}"
        );
    }
}
