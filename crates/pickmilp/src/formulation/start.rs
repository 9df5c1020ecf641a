//! A full column assignment that represents a given plan: the MIP start handed to the
//! solver, so that branch and bound begins with an incumbent (issue: speed; also the warm
//! start after an edit). Every auxiliary column (action states, region flags, path and link
//! auxiliaries, completion flags) is derived from the plan's positions and actions; the
//! result is checked against every row before use, so a plan the encoding cannot represent
//! (a segment whose ends share no region) gives `None`, never a wrong start.

use glam::DVec3;

use super::collision::PairKind;
use super::{Formulation, Model};
use crate::plan::PlanStep;
use crate::regions::Region;
use crate::scene::Scene;

/// Tolerance for "inside a region" when deriving flags (m): well inside solver tolerances.
const REGION_TOLERANCE_M: f64 = 1e-9;

/// Row tolerance of the final check of the assignment.
const START_CHECK_TOLERANCE: f64 = 1e-7;

fn in_region(region: &Region, d: DVec3) -> bool {
    region.contains(d, REGION_TOLERANCE_M)
}

/// Column values for `steps` (which must have `formulation.steps + 1` entries).
pub fn assignment(
    scene: &Scene,
    formulation: &Formulation,
    steps: &[PlanStep],
) -> Option<Vec<f64>> {
    let n = formulation.steps;
    if steps.len() != n + 1 {
        return None;
    }
    let v = &formulation.vars;
    let milp = &formulation.milp;
    let mut x = vec![0.0; milp.columns.len()];
    let n_ee = scene.end_effectors.len();
    let n_dlv = scene.deliveries.len();
    let dt = scene.planning.dt;
    let index_of = |name: &Option<String>| {
        name.as_deref()
            .and_then(|nm| scene.deliveries.iter().position(|d| d.name == nm))
    };
    // grasp[i][j][t]
    let mut grasp = vec![vec![vec![false; n + 1]; n_dlv]; n_ee];
    for (t, s) in steps.iter().enumerate() {
        for (i, e) in s.end_effectors.iter().enumerate() {
            if e.action.is_grasping() {
                grasp[i][index_of(&e.delivery)?][t] = true;
            }
        }
    }
    let pos_ee = |i: usize, t: usize| steps[t].end_effectors[i].position;
    let pos_dlv = |j: usize, t: usize| steps[t].deliveries[j];
    for i in 0..n_ee {
        for t in 0..=n {
            for a in 0..3 {
                x[v.p_ee[i][t][a]] = pos_ee(i, t)[a];
            }
            if t < n {
                let vel = (pos_ee(i, t + 1) - pos_ee(i, t)) / dt;
                for a in 0..3 {
                    x[v.v_ee[i][t][a]] = vel[a];
                    x[v.speed_slack[i][t][a]] = vel[a].abs();
                }
            }
            for j in 0..n_dlv {
                let g = grasp[i][j][t];
                let g_prev = t > 0 && grasp[i][j][t - 1];
                let pick = g && !g_prev;
                x[v.grasp[i][j][t]] = f64::from(u8::from(g));
                x[v.pick[i][j][t]] = f64::from(u8::from(pick));
                x[v.place[i][j][t]] = f64::from(u8::from(!g && g_prev));
                x[v.carry[i][j][t]] = f64::from(u8::from(g && !pick));
            }
        }
    }
    for j in 0..n_dlv {
        let target = scene.deliveries[j].target;
        // ψ: on the target, not held, from then on (it only rises, Eq. 17).
        let mut done_from = n + 1;
        for t in (0..=n).rev() {
            let held = (0..n_ee).any(|i| grasp[i][j][t]);
            if held || (pos_dlv(j, t) - target).abs().max_element() > REGION_TOLERANCE_M {
                break;
            }
            done_from = t;
        }
        for t in 0..=n {
            for a in 0..3 {
                x[v.p_dlv[j][t][a]] = pos_dlv(j, t)[a];
            }
            x[v.at_target[j][t]] = f64::from(u8::from(t >= done_from));
        }
    }
    for t in 0..=n {
        x[v.complete[t]] = f64::from(u8::from((0..n_dlv).all(|j| x[v.at_target[j][t]] > 0.5)));
    }
    // Region flags. A gripper's flag for a face is set only where the delivery it holds is in
    // the same face's region too (the Hard model's links, Eqs. 31–32, demand it).
    let held_by = |i: usize, t: usize| -> Option<usize> {
        let state = &steps[t].end_effectors[i];
        matches!(
            state.action,
            crate::plan::Action::Pick | crate::plan::Action::Carry | crate::plan::Action::Place
        )
        .then(|| index_of(&state.delivery))
        .flatten()
    };
    let hard = formulation.options.model != Model::Baseline;
    let paper = formulation.options.printed_hard;
    let difference = |kind: PairKind, a: usize, b: usize, t: usize| -> DVec3 {
        match kind {
            PairKind::EeObs => pos_ee(a, t) - scene.obstacles[b].center,
            PairKind::EeDlv => pos_ee(a, t) - pos_dlv(b, t),
            PairKind::DlvObs => pos_dlv(a, t) - scene.obstacles[b].center,
            PairKind::DlvDlv => pos_dlv(a, t) - pos_dlv(b, t),
            PairKind::EeEe => pos_ee(a, t) - pos_ee(b, t),
        }
    };
    // The linked delivery pair a gripper pair feeds: (delivery-pair kind, other object).
    let linked_pair = |kind: PairKind, j: usize, b: usize| -> Option<&super::PairVars> {
        let want = match kind {
            PairKind::EeObs => PairKind::DlvObs,
            PairKind::EeDlv => PairKind::DlvDlv,
            _ => return None,
        };
        v.pairs
            .iter()
            .find(|p| p.kind == want && p.a == j && p.b == b && !p.binary)
    };
    for pair in v.pairs.iter().filter(|p| p.binary) {
        for t in 0..=n {
            let d = difference(pair.kind, pair.a, pair.b, t);
            for (r, region) in pair.regions.regions.iter().enumerate() {
                let mut on = in_region(region, d);
                if hard && matches!(pair.kind, PairKind::EeObs | PairKind::EeDlv) {
                    // θ of the link: carried only (printed), or held (ours).
                    let state = &steps[t].end_effectors[pair.a];
                    let linked_now = if paper {
                        state.action == crate::plan::Action::Carry
                    } else {
                        held_by(pair.a, t).is_some()
                    };
                    if let (true, Some(j)) = (linked_now, held_by(pair.a, t)) {
                        if let Some(dp) = linked_pair(pair.kind, j, pair.b) {
                            let dd = difference(dp.kind, dp.a, dp.b, t);
                            on &= dp
                                .regions
                                .region(region.face)
                                .is_some_and(|rr| in_region(rr, dd));
                        }
                    }
                }
                x[pair.z[r][t]] = f64::from(u8::from(on));
            }
        }
    }
    // Linked (continuous) delivery flags follow from the gripper flags: y = ∨_i (z_i ∧ θ_i).
    for pair in v.pairs.iter().filter(|p| !p.binary) {
        let gripper_kind = if pair.kind == PairKind::DlvObs {
            PairKind::EeObs
        } else {
            PairKind::EeDlv
        };
        for t in 0..=n {
            for (r, region) in pair.regions.regions.iter().enumerate() {
                let mut y = false;
                for i in 0..n_ee {
                    let state = &steps[t].end_effectors[i];
                    let theta = index_of(&state.delivery) == Some(pair.a)
                        && if paper {
                            state.action == crate::plan::Action::Carry
                        } else {
                            held_by(i, t).is_some()
                        };
                    let gp = v
                        .pairs
                        .iter()
                        .find(|p| p.kind == gripper_kind && p.a == i && p.b == pair.b);
                    let gz = gp.and_then(|p| {
                        p.regions
                            .regions
                            .iter()
                            .position(|rr| rr.face == region.face)
                            .map(|rr| x[p.z[rr][t]] > 0.5)
                    });
                    y |= theta && gz == Some(true);
                }
                x[pair.z[r][t]] = f64::from(u8::from(y));
            }
        }
    }
    // Auxiliaries: path (w ≤ z_t, w ≤ z_{t+1}) and link (w = z ∧ θ) columns, by their rows.
    fill_auxiliaries(milp, &mut x);
    let broken = milp.check(&x, START_CHECK_TOLERANCE);
    broken.is_empty().then_some(x)
}

/// Sets each auxiliary column (path and link groups) to the largest value its `≤` rows allow
/// and its `≥` rows need, in one pass: every such column only appears in rows of the form
/// `w ≤ expr`, `w ≥ expr` or sums `Σ w ≥ 1`, `y ≥ w`, `y ≤ Σ w`.
fn fill_auxiliaries(milp: &crate::milp::Milp, x: &mut [f64]) {
    use crate::milp::{Group, Sense};
    let is_aux = |c: usize| {
        let col = &milp.columns[c];
        col.kind == crate::milp::ColumnKind::Continuous
            && matches!(
                col.group,
                Group::EeObsPath22
                    | Group::EeDlvPath23
                    | Group::DlvObsPath24
                    | Group::DlvDlvPath25
                    | Group::EeEePath
                    | Group::DlvObsLink31
                    | Group::DlvDlvLink32
            )
    };
    let mut upper: Vec<f64> = milp.columns.iter().map(|c| c.upper).collect();
    // Upper limits from rows `w − Σ others ≤ rhs` with w the only auxiliary, coefficient +1.
    for row in &milp.rows {
        let aux: Vec<&(usize, f64)> = row.terms.iter().filter(|(c, _)| is_aux(*c)).collect();
        if aux.len() != 1 || aux[0].1 != 1.0 || row.sense != Sense::Le {
            continue;
        }
        let w = aux[0].0;
        let rest: f64 = row
            .terms
            .iter()
            .filter(|(c, _)| *c != w)
            .map(|&(c, a)| a * x[c])
            .sum();
        upper[w] = upper[w].min(row.rhs - rest);
    }
    for (c, col) in milp.columns.iter().enumerate() {
        if is_aux(c) {
            x[c] = upper[c].clamp(col.lower, col.upper).round();
        }
    }
}
