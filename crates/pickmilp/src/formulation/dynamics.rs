//! Columns and rows of the motion and action logic: Eqs. (4)–(17), (26), (27).

use glam::DVec3;

use super::{Affine, Builder, Vec3Cols};
use crate::geometry::AXIS_NAMES;
use crate::milp::{ColumnKind, Group, Sense};
use crate::scene::{grasp_offset_off, grasp_offset_on};

const BINARY: ColumnKind = ColumnKind::Binary;
const REAL: ColumnKind = ColumnKind::Continuous;

fn vec3_cols(b: &mut Builder<'_>, prefix: &str, lo: DVec3, hi: DVec3, group: Group) -> Vec3Cols {
    [0, 1, 2].map(|a| {
        b.col(
            format!("{prefix}_{}", AXIS_NAMES[a]),
            lo[a],
            hi[a],
            REAL,
            group,
        )
    })
}

/// Every column except the collision regions'.
pub(super) fn add_columns(b: &mut Builder<'_>) {
    let n = b.steps;
    let scene = b.scene;
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        let (lo, hi) = b.ee_range[i];
        let p: Vec<Vec3Cols> = (0..=n)
            .map(|t| {
                // The start is fixed by the bounds of p_{i,0}.
                let (l, h) = if t == 0 {
                    (ee.start, ee.start)
                } else {
                    (lo, hi)
                };
                vec3_cols(b, &format!("pee_i{i}_t{t}"), l, h, Group::Dynamics4)
            })
            .collect();
        let v = (0..n)
            .map(|t| {
                vec3_cols(
                    b,
                    &format!("vee_i{i}_t{t}"),
                    -ee.max_speed,
                    ee.max_speed,
                    Group::Dynamics4,
                )
            })
            .collect();
        let u = (0..n)
            .map(|t| {
                vec3_cols(
                    b,
                    &format!("u_i{i}_t{t}"),
                    DVec3::ZERO,
                    ee.max_speed,
                    Group::Speed27,
                )
            })
            .collect();
        b.vars.p_ee.push(p);
        b.vars.v_ee.push(v);
        b.vars.speed_slack.push(u);
    }
    for (j, d) in scene.deliveries.iter().enumerate() {
        let (lo, hi) = b.dlv_range[j];
        let p = (0..=n)
            .map(|t| {
                let (l, h) = if t == 0 { (d.start, d.start) } else { (lo, hi) };
                vec3_cols(b, &format!("pdlv_j{j}_t{t}"), l, h, Group::CarryOffset10)
            })
            .collect();
        b.vars.p_dlv.push(p);
    }
    let n_dlv = scene.deliveries.len();
    for i in 0..scene.end_effectors.len() {
        let mut gsp = Vec::new();
        let mut pck = Vec::new();
        let mut plc = Vec::new();
        let mut cry = Vec::new();
        for j in 0..n_dlv {
            gsp.push(
                (0..=n)
                    .map(|t| {
                        b.col(
                            format!("gsp_i{i}_j{j}_t{t}"),
                            0.0,
                            1.0,
                            BINARY,
                            Group::OneDeliveryPerGripper6,
                        )
                    })
                    .collect(),
            );
            pck.push(
                (0..=n)
                    .map(|t| b.col(format!("pck_i{i}_j{j}_t{t}"), 0.0, 1.0, REAL, Group::Pick7))
                    .collect(),
            );
            // Nothing was grasped before t = 0, so nothing is placed at t = 0 (Eq. 8).
            plc.push(
                (0..=n)
                    .map(|t| {
                        b.col(
                            format!("plc_i{i}_j{j}_t{t}"),
                            0.0,
                            if t == 0 { 0.0 } else { 1.0 },
                            REAL,
                            Group::Place8,
                        )
                    })
                    .collect(),
            );
            cry.push(
                (0..=n)
                    .map(|t| b.col(format!("cry_i{i}_j{j}_t{t}"), 0.0, 1.0, REAL, Group::Carry9))
                    .collect(),
            );
        }
        b.vars.grasp.push(gsp);
        b.vars.pick.push(pck);
        b.vars.place.push(plc);
        b.vars.carry.push(cry);
    }
    for j in 0..n_dlv {
        // ψ_{j,N} = 1: every delivery is done at the end (Eq. 17).
        let psi = (0..=n)
            .map(|t| {
                b.col(
                    format!("psi_j{j}_t{t}"),
                    if t == n { 1.0 } else { 0.0 },
                    1.0,
                    BINARY,
                    Group::AtTarget14,
                )
            })
            .collect();
        b.vars.at_target.push(psi);
    }
    b.vars.complete = (0..=n)
        .map(|t| b.col(format!("c_t{t}"), 0.0, 1.0, REAL, Group::Completion26))
        .collect();
}

/// Σ_i θ^gsp_{i,j,t} as an affine expression.
fn grasped(b: &Builder<'_>, j: usize, t: usize) -> Affine {
    let mut e = Affine::default();
    for i in 0..b.vars.grasp.len() {
        e = e.add_col(b.vars.grasp[i][j][t], 1.0);
    }
    e
}

pub(super) fn add_rows(b: &mut Builder<'_>) {
    let n = b.steps;
    let scene = b.scene;
    let dt = scene.planning.dt;
    let n_ee = scene.end_effectors.len();
    let n_dlv = scene.deliveries.len();
    let v = b.vars.clone();

    // (4) p_{t+1} = p_t + v_t Δt, and (27) −u ≤ v ≤ u.
    for i in 0..n_ee {
        for t in 0..n {
            for a in 0..3 {
                let name = format!("e4_i{i}_t{t}_{}", AXIS_NAMES[a]);
                let lhs = Affine::col(v.p_ee[i][t + 1][a])
                    .add_col(v.p_ee[i][t][a], -1.0)
                    .add_col(v.v_ee[i][t][a], -dt);
                b.row(
                    Group::Dynamics4,
                    name,
                    lhs,
                    Sense::Eq,
                    Affine::constant(0.0),
                );
                let vel = Affine::col(v.v_ee[i][t][a]);
                let slack = Affine::col(v.speed_slack[i][t][a]);
                b.row(
                    Group::Speed27,
                    format!("e27_i{i}_t{t}_{}_u", AXIS_NAMES[a]),
                    vel.clone(),
                    Sense::Le,
                    slack.clone(),
                );
                b.row(
                    Group::Speed27,
                    format!("e27_i{i}_t{t}_{}_l", AXIS_NAMES[a]),
                    vel,
                    Sense::Ge,
                    Affine::default().plus(&slack, -1.0),
                );
            }
        }
    }

    // (5), (6): one gripper per delivery, one delivery per gripper. With a single gripper
    // (delivery) the sum has one term and the row is just the binary's bound.
    for t in 0..=n {
        if n_ee > 1 {
            for j in 0..n_dlv {
                b.row(
                    Group::OneGripperPerDelivery5,
                    format!("e5_j{j}_t{t}"),
                    grasped(b, j, t),
                    Sense::Le,
                    Affine::constant(1.0),
                );
            }
        }
        if n_dlv > 1 {
            for i in 0..n_ee {
                let mut sum = Affine::default();
                for j in 0..n_dlv {
                    sum = sum.add_col(v.grasp[i][j][t], 1.0);
                }
                b.row(
                    Group::OneDeliveryPerGripper6,
                    format!("e6_i{i}_t{t}"),
                    sum,
                    Sense::Le,
                    Affine::constant(1.0),
                );
            }
        }
    }

    // (7)–(12): action states and the delivery's offset from its gripper.
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        for (j, dlv) in scene.deliveries.iter().enumerate() {
            let on = grasp_offset_on(ee, dlv);
            let off = grasp_offset_off(ee, dlv);
            let (ee_lo, ee_hi) = b.ee_range[i];
            let (d_lo, d_hi) = b.dlv_range[j];
            for t in 0..=n {
                let g = Affine::col(v.grasp[i][j][t]);
                let g_prev = if t > 0 {
                    Affine::col(v.grasp[i][j][t - 1])
                } else {
                    Affine::constant(0.0)
                };
                let pck = Affine::col(v.pick[i][j][t]);
                let plc = Affine::col(v.place[i][j][t]);
                let id = format!("i{i}_j{j}_t{t}");
                // (7) θ^pck_t = θ^gsp_t ∧ ¬θ^gsp_{t−1} (our reading, see the module docs), by Eq. (2).
                b.row(
                    Group::Pick7,
                    format!("e7_{id}_a"),
                    pck.clone(),
                    Sense::Le,
                    g.clone(),
                );
                if t > 0 {
                    b.row(
                        Group::Pick7,
                        format!("e7_{id}_b"),
                        pck.clone(),
                        Sense::Le,
                        Affine::constant(1.0).plus(&g_prev, -1.0),
                    );
                }
                b.row(
                    Group::Pick7,
                    format!("e7_{id}_c"),
                    pck.clone(),
                    Sense::Ge,
                    g.clone().plus(&g_prev, -1.0),
                );
                // (8) θ^plc_t = ¬θ^gsp_t ∧ θ^gsp_{t−1}; at t = 0 the column is fixed to 0.
                if t > 0 {
                    b.row(
                        Group::Place8,
                        format!("e8_{id}_a"),
                        plc.clone(),
                        Sense::Le,
                        Affine::constant(1.0).plus(&g, -1.0),
                    );
                    b.row(
                        Group::Place8,
                        format!("e8_{id}_b"),
                        plc.clone(),
                        Sense::Le,
                        g_prev.clone(),
                    );
                    b.row(
                        Group::Place8,
                        format!("e8_{id}_c"),
                        plc.clone(),
                        Sense::Ge,
                        g_prev.clone().plus(&g, -1.0),
                    );
                }
                // (9) θ^cry = θ^gsp − θ^pck.
                b.row(
                    Group::Carry9,
                    format!("e9_{id}"),
                    Affine::col(v.carry[i][j][t]),
                    Sense::Eq,
                    g.clone().plus(&pck, -1.0),
                );
                // (10)–(12): p^dlv − p^ee + b = 0 when the state is on.
                for a in 0..3 {
                    let rel = Affine::col(v.p_dlv[j][t][a]).add_col(v.p_ee[i][t][a], -1.0);
                    // Range of p^dlv − p^ee from the static bounds.
                    let (r_lo, r_hi) = (d_lo[a] - ee_hi[a], d_hi[a] - ee_lo[a]);
                    let ax = AXIS_NAMES[a];
                    let with_on = Affine {
                        constant: on[a],
                        ..rel.clone()
                    };
                    let with_off = Affine {
                        constant: off[a],
                        ..rel.clone()
                    };
                    b.equal_when(
                        Group::CarryOffset10,
                        &format!("e10_{id}_{ax}"),
                        &with_on,
                        r_lo + on[a],
                        r_hi + on[a],
                        &Affine::col(v.carry[i][j][t]),
                    );
                    b.equal_when(
                        Group::PickOffset11,
                        &format!("e11_{id}_{ax}"),
                        &with_off,
                        r_lo + off[a],
                        r_hi + off[a],
                        &pck,
                    );
                    if t > 0 {
                        b.equal_when(
                            Group::PlaceOffset12,
                            &format!("e12_{id}_{ax}"),
                            &with_off,
                            r_lo + off[a],
                            r_hi + off[a],
                            &plc,
                        );
                    }
                }
            }
        }
    }

    // (13)–(17): a delivery moves only while grasped and ends its grasp on its target.
    for (j, dlv) in scene.deliveries.iter().enumerate() {
        let (d_lo, d_hi) = b.dlv_range[j];
        // The largest move of a grasped delivery in one step: its gripper's move plus the
        // change between b^off and b^on; never more than the static range allows.
        let step_bound = DVec3::from_array([0, 1, 2].map(|a| {
            let fastest = scene
                .end_effectors
                .iter()
                .map(|e| e.max_speed[a])
                .fold(0.0, f64::max);
            (fastest * dt + dlv.margin[a]).min(d_hi[a] - d_lo[a])
        }));
        for t in 0..=n {
            let id = format!("j{j}_t{t}");
            if t < n {
                // (13) −M4 Σθ^gsp ≤ p_{t+1} − p_t ≤ M4 Σθ^gsp: written as "= 0 when not grasped".
                let not_grasped = Affine::constant(1.0).plus(&grasped(b, j, t), -1.0);
                for a in 0..3 {
                    let delta = Affine::col(v.p_dlv[j][t + 1][a]).add_col(v.p_dlv[j][t][a], -1.0);
                    b.equal_when(
                        Group::RestWhenFree13,
                        &format!("e13_{id}_{}", AXIS_NAMES[a]),
                        &delta,
                        -step_bound[a],
                        step_bound[a],
                        &not_grasped,
                    );
                }
            }
            // (14) ψ = 1 ⇒ p^dlv = p^dlv_⋆.
            for a in 0..3 {
                let rel = Affine {
                    terms: vec![(v.p_dlv[j][t][a], 1.0)],
                    constant: -dlv.target[a],
                };
                b.equal_when(
                    Group::AtTarget14,
                    &format!("e14_{id}_{}", AXIS_NAMES[a]),
                    &rel,
                    d_lo[a] - dlv.target[a],
                    d_hi[a] - dlv.target[a],
                    &Affine::col(v.at_target[j][t]),
                );
            }
            // (15) ψ ≤ ¬Σθ^gsp.
            let psi = Affine::col(v.at_target[j][t]);
            b.row(
                Group::FreeAtTarget15,
                format!("e15_{id}"),
                psi.clone().plus(&grasped(b, j, t), 1.0),
                Sense::Le,
                Affine::constant(1.0),
            );
            if t < n {
                let psi_next = Affine::col(v.at_target[j][t + 1]);
                // (16) ψ_{t+1} − ψ_t ≥ Σ_i (θ^gsp_t − θ^gsp_{t+1}).
                let ended = grasped(b, j, t).plus(&grasped(b, j, t + 1), -1.0);
                b.row(
                    Group::PlacedOnTarget16,
                    format!("e16_{id}"),
                    psi_next.clone().plus(&psi, -1.0),
                    Sense::Ge,
                    ended,
                );
                // (17) ψ_t ≤ ψ_{t+1} (ψ_N = 1 is a bound).
                b.row(
                    Group::StaysOnTarget17,
                    format!("e17_{id}"),
                    psi,
                    Sense::Le,
                    psi_next,
                );
            }
        }
    }

    // (26) C_t = ∧_{τ ≥ t} ∧_j ψ_{j,τ}. Since ψ never falls (17), the conjunction over τ ≥ t
    // equals the one at τ = t, so Eq. (2) is written over j only.
    for t in 0..=n {
        let c = Affine::col(v.complete[t]);
        let mut sum = Affine::default();
        for j in 0..n_dlv {
            b.row(
                Group::Completion26,
                format!("e26_t{t}_j{j}"),
                c.clone(),
                Sense::Le,
                Affine::col(v.at_target[j][t]),
            );
            sum = sum.add_col(v.at_target[j][t], 1.0);
        }
        let rhs = sum.plus(&Affine::constant(1.0 - n_dlv as f64), 1.0);
        b.row(
            Group::Completion26,
            format!("e26_t{t}_all"),
            c,
            Sense::Ge,
            rhs,
        );
    }
}
