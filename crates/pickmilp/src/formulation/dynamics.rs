//! Columns and rows of the motion and action logic: Eqs. (4)–(17), (26), (27); with buffer
//! zones, Eq. (16) gains the set-down term of `buffers`.

use glam::DVec3;

use super::{Affine, Builder, Vars, Vec3Cols};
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
    gripper_columns(b);
    delivery_columns(b);
    action_columns(b);
    target_columns(b);
    super::buffers::add_columns(b);
}

/// p^ee (the start fixed by its bounds), v^ee within the speed bound, and u ≥ |v| (Eq. 27).
fn gripper_columns(b: &mut Builder<'_>) {
    let n = b.steps;
    for (i, ee) in b.scene.end_effectors.iter().enumerate() {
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
                let (lo, hi) = (-ee.max_speed, ee.max_speed);
                vec3_cols(b, &format!("vee_i{i}_t{t}"), lo, hi, Group::Dynamics4)
            })
            .collect();
        let u = (0..n)
            .map(|t| {
                let (lo, hi) = (DVec3::ZERO, ee.max_speed);
                vec3_cols(b, &format!("u_i{i}_t{t}"), lo, hi, Group::Speed27)
            })
            .collect();
        b.vars.p_ee.push(p);
        b.vars.v_ee.push(v);
        b.vars.speed_slack.push(u);
    }
}

/// p^dlv, the start fixed by its bounds.
fn delivery_columns(b: &mut Builder<'_>) {
    let n = b.steps;
    for (j, d) in b.scene.deliveries.iter().enumerate() {
        let (lo, hi) = b.dlv_range[j];
        let p = (0..=n)
            .map(|t| {
                let (l, h) = if t == 0 { (d.start, d.start) } else { (lo, hi) };
                vec3_cols(b, &format!("pdlv_j{j}_t{t}"), l, h, Group::CarryOffset10)
            })
            .collect();
        b.vars.p_dlv.push(p);
    }
}

/// A family of columns: the prefix of their names, their kind and their group.
#[derive(Clone, Copy)]
struct Family {
    prefix: &'static str,
    kind: ColumnKind,
    group: Group,
}

impl Family {
    fn new(prefix: &'static str, kind: ColumnKind, group: Group) -> Self {
        Self {
            prefix,
            kind,
            group,
        }
    }
}

/// One column of `family` per gripper, delivery and step, named `{prefix}_i{i}_j{j}_t{t}`, with
/// `upper(t)`.
fn per_grasp(
    b: &mut Builder<'_>,
    (i, j): (usize, usize),
    family: Family,
    upper: impl Fn(usize) -> f64,
) -> Vec<usize> {
    let Family {
        prefix,
        kind,
        group,
    } = family;
    (0..=b.steps)
        .map(|t| {
            b.col(
                format!("{prefix}_i{i}_j{j}_t{t}"),
                0.0,
                upper(t),
                kind,
                group,
            )
        })
        .collect()
}

/// θ^gsp (binary) and the action states θ^pck, θ^plc, θ^cry (continuous, Eqs. 7–9).
fn action_columns(b: &mut Builder<'_>) {
    let n_dlv = b.scene.deliveries.len();
    for i in 0..b.scene.end_effectors.len() {
        let (mut gsp, mut pck, mut plc, mut cry) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for j in 0..n_dlv {
            gsp.push(per_grasp(
                b,
                (i, j),
                Family::new("gsp", BINARY, Group::OneDeliveryPerGripper6),
                |_| 1.0,
            ));
            pck.push(per_grasp(
                b,
                (i, j),
                Family::new("pck", REAL, Group::Pick7),
                |_| 1.0,
            ));
            // Nothing was grasped before t = 0, so nothing is placed at t = 0 (Eq. 8).
            let place_upper = |t: usize| if t == 0 { 0.0 } else { 1.0 };
            plc.push(per_grasp(
                b,
                (i, j),
                Family::new("plc", REAL, Group::Place8),
                place_upper,
            ));
            cry.push(per_grasp(
                b,
                (i, j),
                Family::new("cry", REAL, Group::Carry9),
                |_| 1.0,
            ));
        }
        b.vars.grasp.push(gsp);
        b.vars.pick.push(pck);
        b.vars.place.push(plc);
        b.vars.carry.push(cry);
    }
}

/// ψ (binary; ψ_{j,N} = 1 by its bound, Eq. 17) and C_t (Eq. 26).
fn target_columns(b: &mut Builder<'_>) {
    let n = b.steps;
    for j in 0..b.scene.deliveries.len() {
        let psi = (0..=n)
            .map(|t| {
                let lower = if t == n { 1.0 } else { 0.0 };
                b.col(
                    format!("psi_j{j}_t{t}"),
                    lower,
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

/// Every row of Eqs. (4)–(17), (26), (27).
pub(super) fn add_rows(b: &mut Builder<'_>) {
    let v = b.vars.clone();
    motion_rows(b, &v);
    exclusive_rows(b, &v);
    for i in 0..b.scene.end_effectors.len() {
        for j in 0..b.scene.deliveries.len() {
            for t in 0..=b.steps {
                action_state_rows(b, &v, (i, j, t));
                offset_rows(b, &v, (i, j, t));
            }
        }
    }
    for j in 0..b.scene.deliveries.len() {
        rest_and_target_rows(b, &v, j);
    }
    completion_rows(b, &v);
    super::buffers::add_rows(b);
}

/// (4) p_{t+1} = p_t + v_t Δt, and (27) −u ≤ v ≤ u.
fn motion_rows(b: &mut Builder<'_>, v: &Vars) {
    let dt = b.scene.planning.dt;
    for i in 0..b.scene.end_effectors.len() {
        for t in 0..b.steps {
            for a in 0..3 {
                let ax = AXIS_NAMES[a];
                let lhs = Affine::col(v.p_ee[i][t + 1][a])
                    .add_col(v.p_ee[i][t][a], -1.0)
                    .add_col(v.v_ee[i][t][a], -dt);
                let zero = Affine::constant(0.0);
                b.row(
                    Group::Dynamics4,
                    format!("e4_i{i}_t{t}_{ax}"),
                    lhs,
                    Sense::Eq,
                    zero,
                );
                let vel = Affine::col(v.v_ee[i][t][a]);
                let slack = Affine::col(v.speed_slack[i][t][a]);
                let minus = Affine::default().plus(&slack, -1.0);
                b.row(
                    Group::Speed27,
                    format!("e27_i{i}_t{t}_{ax}_u"),
                    vel.clone(),
                    Sense::Le,
                    slack,
                );
                b.row(
                    Group::Speed27,
                    format!("e27_i{i}_t{t}_{ax}_l"),
                    vel,
                    Sense::Ge,
                    minus,
                );
            }
        }
    }
}

/// (5), (6): one gripper per delivery, one delivery per gripper. With a single gripper
/// (delivery) the sum has one term and the row is just the binary's bound.
fn exclusive_rows(b: &mut Builder<'_>, v: &Vars) {
    let (n_ee, n_dlv) = (b.scene.end_effectors.len(), b.scene.deliveries.len());
    for t in 0..=b.steps {
        if n_ee > 1 {
            for j in 0..n_dlv {
                let sum = grasped(b, j, t);
                let one = Affine::constant(1.0);
                b.row(
                    Group::OneGripperPerDelivery5,
                    format!("e5_j{j}_t{t}"),
                    sum,
                    Sense::Le,
                    one,
                );
            }
        }
        if n_dlv > 1 {
            for i in 0..n_ee {
                let sum =
                    (0..n_dlv).fold(Affine::default(), |s, j| s.add_col(v.grasp[i][j][t], 1.0));
                let one = Affine::constant(1.0);
                b.row(
                    Group::OneDeliveryPerGripper6,
                    format!("e6_i{i}_t{t}"),
                    sum,
                    Sense::Le,
                    one,
                );
            }
        }
    }
}

/// (7)–(9): the action states of gripper i and delivery j at step t, each a conjunction
/// linearised by Eq. (2).
fn action_state_rows(b: &mut Builder<'_>, v: &Vars, (i, j, t): (usize, usize, usize)) {
    let g = Affine::col(v.grasp[i][j][t]);
    let g_prev = if t > 0 {
        Affine::col(v.grasp[i][j][t - 1])
    } else {
        Affine::constant(0.0)
    };
    let pck = Affine::col(v.pick[i][j][t]);
    let not = |x: &Affine| Affine::constant(1.0).plus(x, -1.0);
    let id = format!("i{i}_j{j}_t{t}");
    // (7) θ^pck_t = θ^gsp_t ∧ ¬θ^gsp_{t−1} (our reading, see the module docs). At t = 0 the
    // second operand is 1 and its row only the column's bound.
    b.and(
        Group::Pick7,
        &format!("e7_{id}"),
        &pck,
        (&g, &not(&g_prev)),
        t > 0,
    );
    // (8) θ^plc_t = ¬θ^gsp_t ∧ θ^gsp_{t−1}; at t = 0 the column is fixed to 0. Written out:
    // the last row as θ^plc ≥ θ^gsp_{t−1} − θ^gsp_t, its terms in that order.
    if t > 0 {
        let plc = Affine::col(v.place[i][j][t]);
        let name = format!("e8_{id}");
        b.row(
            Group::Place8,
            format!("{name}_a"),
            plc.clone(),
            Sense::Le,
            not(&g),
        );
        b.row(
            Group::Place8,
            format!("{name}_b"),
            plc.clone(),
            Sense::Le,
            g_prev.clone(),
        );
        let rise = g_prev.clone().plus(&g, -1.0);
        b.row(Group::Place8, format!("{name}_c"), plc, Sense::Ge, rise);
    }
    // (9) θ^cry = θ^gsp − θ^pck.
    let cry = Affine::col(v.carry[i][j][t]);
    b.row(
        Group::Carry9,
        format!("e9_{id}"),
        cry,
        Sense::Eq,
        g.plus(&pck, -1.0),
    );
}

/// (10)–(12): p^dlv − p^ee + b = 0 when the carry (b^on), pick or place (b^off) state is on.
fn offset_rows(b: &mut Builder<'_>, v: &Vars, (i, j, t): (usize, usize, usize)) {
    let (ee, dlv) = (&b.scene.end_effectors[i], &b.scene.deliveries[j]);
    let (on, off) = (grasp_offset_on(ee, dlv), grasp_offset_off(ee, dlv));
    let ((ee_lo, ee_hi), (d_lo, d_hi)) = (b.ee_range[i], b.dlv_range[j]);
    let id = format!("i{i}_j{j}_t{t}");
    for a in 0..3 {
        let rel = Affine::col(v.p_dlv[j][t][a]).add_col(v.p_ee[i][t][a], -1.0);
        // Range of p^dlv − p^ee from the static bounds.
        let (r_lo, r_hi) = (d_lo[a] - ee_hi[a], d_hi[a] - ee_lo[a]);
        let ax = AXIS_NAMES[a];
        let shifted = |by: f64| Affine {
            constant: by,
            ..rel.clone()
        };
        let (with_on, with_off) = (shifted(on[a]), shifted(off[a]));
        let (cry, pck, plc) = (
            Affine::col(v.carry[i][j][t]),
            Affine::col(v.pick[i][j][t]),
            Affine::col(v.place[i][j][t]),
        );
        let on_range = (r_lo + on[a], r_hi + on[a]);
        let off_range = (r_lo + off[a], r_hi + off[a]);
        b.equal_when(
            Group::CarryOffset10,
            &format!("e10_{id}_{ax}"),
            &with_on,
            on_range.0,
            on_range.1,
            &cry,
        );
        b.equal_when(
            Group::PickOffset11,
            &format!("e11_{id}_{ax}"),
            &with_off,
            off_range.0,
            off_range.1,
            &pck,
        );
        if t > 0 {
            b.equal_when(
                Group::PlaceOffset12,
                &format!("e12_{id}_{ax}"),
                &with_off,
                off_range.0,
                off_range.1,
                &plc,
            );
        }
    }
}

/// (13)–(17): delivery j moves only while grasped, rests on its target when done, ends every
/// grasp on its target and stays there.
fn rest_and_target_rows(b: &mut Builder<'_>, v: &Vars, j: usize) {
    let (n, dt) = (b.steps, b.scene.planning.dt);
    let dlv = &b.scene.deliveries[j];
    let (d_lo, d_hi) = b.dlv_range[j];
    // The largest move of a grasped delivery in one step: its gripper's move plus the change
    // between b^off and b^on; never more than the static range allows.
    let step_bound = DVec3::from_array([0, 1, 2].map(|a| {
        let fastest = b
            .scene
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
                let name = format!("e13_{id}_{}", AXIS_NAMES[a]);
                b.equal_when(
                    Group::RestWhenFree13,
                    &name,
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
            let (lo, hi) = (d_lo[a] - dlv.target[a], d_hi[a] - dlv.target[a]);
            let psi = Affine::col(v.at_target[j][t]);
            b.equal_when(
                Group::AtTarget14,
                &format!("e14_{id}_{}", AXIS_NAMES[a]),
                &rel,
                lo,
                hi,
                &psi,
            );
        }
        // (15) ψ ≤ ¬Σθ^gsp.
        let psi = Affine::col(v.at_target[j][t]);
        let lhs = psi.clone().plus(&grasped(b, j, t), 1.0);
        b.row(
            Group::FreeAtTarget15,
            format!("e15_{id}"),
            lhs,
            Sense::Le,
            Affine::constant(1.0),
        );
        if t < n {
            let psi_next = Affine::col(v.at_target[j][t + 1]);
            // (16) ψ_{t+1} − ψ_t ≥ Σ_i (θ^gsp_t − θ^gsp_{t+1}); with buffer zones (ours)
            // ψ_{t+1} − ψ_t + Σ_k σ_{k,t+1} ≥ …: a grasp may also end in a zone.
            let ended = grasped(b, j, t).plus(&grasped(b, j, t + 1), -1.0);
            let rise = psi_next
                .clone()
                .plus(&psi, -1.0)
                .plus(&super::buffers::set_down_term(b, j, t + 1), 1.0);
            b.row(
                Group::PlacedOnTarget16,
                format!("e16_{id}"),
                rise,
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

/// (26) C_t = ∧_{τ ≥ t} ∧_j ψ_{j,τ}. Since ψ never falls (17), the conjunction over τ ≥ t
/// equals the one at τ = t, so Eq. (2) is written over j only.
fn completion_rows(b: &mut Builder<'_>, v: &Vars) {
    let n_dlv = b.scene.deliveries.len();
    for t in 0..=b.steps {
        let c = Affine::col(v.complete[t]);
        let mut sum = Affine::default();
        for j in 0..n_dlv {
            let psi = Affine::col(v.at_target[j][t]);
            b.row(
                Group::Completion26,
                format!("e26_t{t}_j{j}"),
                c.clone(),
                Sense::Le,
                psi,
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
