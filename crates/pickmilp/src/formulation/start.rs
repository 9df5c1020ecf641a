//! A full column assignment that represents a given plan: the MIP start handed to the
//! solver, so that branch and bound begins with an incumbent (issue: speed; also the warm
//! start after an edit). Every auxiliary column (action states, region flags, path and link
//! auxiliaries, completion flags) is derived from the plan's positions and actions; the
//! result is checked against every row before use, so a plan the encoding cannot represent
//! (a segment whose ends share no region) gives `None`, never a wrong start.

use glam::DVec3;

use super::collision::PairKind;
use super::{Formulation, Model};
use crate::analysis::regions::Region;
use crate::plan::{Action, PlanStep};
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
    let x = unchecked_assignment(scene, formulation, steps)?;
    let broken = formulation.milp.check(&x, START_CHECK_TOLERANCE);
    broken.is_empty().then_some(x)
}

/// The column values [`assignment`] derives, not checked against the model's rows: for states
/// that are not a whole plan (one gripper's plan alone, the others still), checked by the caller
/// against the rows that concern it.
pub(crate) fn unchecked_assignment(
    scene: &Scene,
    formulation: &Formulation,
    steps: &[PlanStep],
) -> Option<Vec<f64>> {
    if steps.len() != formulation.steps + 1 {
        return None;
    }
    let plan = Given::new(scene, formulation, steps)?;
    let mut x = vec![0.0; formulation.milp.columns.len()];
    plan.motion_and_actions(&mut x);
    plan.targets_and_completion(&mut x);
    plan.gripper_region_flags(&mut x);
    plan.linked_region_flags(&mut x);
    // Auxiliaries: path (w ≤ z_t, w ≤ z_{t+1}) and link (w = z ∧ θ) columns, by their rows.
    fill_auxiliaries(&formulation.milp, &mut x);
    Some(x)
}

/// The plan being turned into column values, with what every part needs to know of it.
struct Given<'a> {
    scene: &'a Scene,
    formulation: &'a Formulation,
    steps: &'a [PlanStep],
    /// `grasp[i][j][t]`: gripper i holds delivery j at step t (pick or carry).
    grasp: Vec<Vec<Vec<bool>>>,
}

impl<'a> Given<'a> {
    /// `None` when a state names a delivery the scene does not have.
    fn new(scene: &'a Scene, formulation: &'a Formulation, steps: &'a [PlanStep]) -> Option<Self> {
        let (n, n_ee, n_dlv) = (
            formulation.steps,
            scene.end_effectors.len(),
            scene.deliveries.len(),
        );
        let mut grasp = vec![vec![vec![false; n + 1]; n_dlv]; n_ee];
        let given = Self {
            scene,
            formulation,
            steps,
            grasp: Vec::new(),
        };
        for (t, s) in steps.iter().enumerate() {
            for (i, e) in s.end_effectors.iter().enumerate() {
                if e.action.is_grasping() {
                    grasp[i][given.index_of(&e.delivery)?][t] = true;
                }
            }
        }
        Some(Self { grasp, ..given })
    }

    fn index_of(&self, name: &Option<String>) -> Option<usize> {
        name.as_deref()
            .and_then(|nm| self.scene.deliveries.iter().position(|d| d.name == nm))
    }

    fn pos_ee(&self, i: usize, t: usize) -> DVec3 {
        self.steps[t].end_effectors[i].position
    }

    fn pos_dlv(&self, j: usize, t: usize) -> DVec3 {
        self.steps[t].deliveries[j]
    }

    /// The delivery gripper i holds at step t (pick, carry or place), if any.
    fn held_by(&self, i: usize, t: usize) -> Option<usize> {
        let state = &self.steps[t].end_effectors[i];
        (state.action.is_grasping() || state.action.is_release())
            .then(|| self.index_of(&state.delivery))
            .flatten()
    }

    /// θ of the Hard model's links for gripper i at step t: carried only (printed), or held.
    fn linked_now(&self, i: usize, t: usize) -> bool {
        if self.formulation.options.printed_hard {
            self.steps[t].end_effectors[i].action == Action::Carry
        } else {
            self.held_by(i, t).is_some()
        }
    }

    fn difference(&self, kind: PairKind, a: usize, b: usize, t: usize) -> DVec3 {
        match kind {
            PairKind::EeObs => self.pos_ee(a, t) - self.scene.obstacles[b].center,
            PairKind::EeDlv => self.pos_ee(a, t) - self.pos_dlv(b, t),
            PairKind::DlvObs => self.pos_dlv(a, t) - self.scene.obstacles[b].center,
            PairKind::DlvDlv => self.pos_dlv(a, t) - self.pos_dlv(b, t),
            PairKind::EeEe => self.pos_ee(a, t) - self.pos_ee(b, t),
        }
    }

    /// Positions, velocities, speed slacks (Eqs. 4, 27) and the action states (Eqs. 6–9).
    fn motion_and_actions(&self, x: &mut [f64]) {
        let (v, n, dt) = (
            &self.formulation.vars,
            self.formulation.steps,
            self.scene.planning.dt,
        );
        let on = |b: bool| f64::from(u8::from(b));
        for i in 0..self.scene.end_effectors.len() {
            for t in 0..=n {
                for a in 0..3 {
                    x[v.p_ee[i][t][a]] = self.pos_ee(i, t)[a];
                }
                if t < n {
                    let vel = (self.pos_ee(i, t + 1) - self.pos_ee(i, t)) / dt;
                    for a in 0..3 {
                        x[v.v_ee[i][t][a]] = vel[a];
                        x[v.speed_slack[i][t][a]] = vel[a].abs();
                    }
                }
                for j in 0..self.scene.deliveries.len() {
                    let g = self.grasp[i][j][t];
                    let g_prev = t > 0 && self.grasp[i][j][t - 1];
                    let pick = g && !g_prev;
                    x[v.grasp[i][j][t]] = on(g);
                    x[v.pick[i][j][t]] = on(pick);
                    x[v.place[i][j][t]] = on(!g && g_prev);
                    x[v.carry[i][j][t]] = on(g && !pick);
                }
            }
        }
    }

    /// ψ: on the target, not held, from then on (it only rises, Eq. 17); and C (Eq. 26).
    fn targets_and_completion(&self, x: &mut [f64]) {
        let (v, n) = (&self.formulation.vars, self.formulation.steps);
        let n_dlv = self.scene.deliveries.len();
        for j in 0..n_dlv {
            let target = self.scene.deliveries[j].target;
            let mut done_from = n + 1;
            for t in (0..=n).rev() {
                let held = (0..self.scene.end_effectors.len()).any(|i| self.grasp[i][j][t]);
                if held || (self.pos_dlv(j, t) - target).abs().max_element() > REGION_TOLERANCE_M {
                    break;
                }
                done_from = t;
            }
            for t in 0..=n {
                for a in 0..3 {
                    x[v.p_dlv[j][t][a]] = self.pos_dlv(j, t)[a];
                }
                x[v.at_target[j][t]] = f64::from(u8::from(t >= done_from));
            }
        }
        for t in 0..=n {
            x[v.complete[t]] = f64::from(u8::from((0..n_dlv).all(|j| x[v.at_target[j][t]] > 0.5)));
        }
        self.set_downs(x);
    }

    /// σ (buffer zones, ours): at each `set_down` step, the first zone whose floor holds the
    /// delivery. A set-down in no zone of the model leaves σ at 0, and the row check refuses
    /// the assignment.
    fn set_downs(&self, x: &mut [f64]) {
        let v = &self.formulation.vars;
        for (t, step) in self.steps.iter().enumerate() {
            for state in step.end_effectors.iter() {
                let Some(j) = self.index_of(&state.delivery) else {
                    continue;
                };
                if state.action != Action::SetDown {
                    continue;
                }
                let holding = self
                    .scene
                    .zone_holding(j, self.pos_dlv(j, t), REGION_TOLERANCE_M);
                let zone = v.set_down[j].iter().find(|(k, _)| Some(*k) == holding);
                if let Some((_, cols)) = zone {
                    x[cols[t]] = 1.0;
                }
            }
        }
    }

    /// The linked delivery pair a gripper pair feeds: (delivery-pair kind, other object).
    fn linked_pair(&self, kind: PairKind, j: usize, b: usize) -> Option<&'a super::PairVars> {
        let want = match kind {
            PairKind::EeObs => PairKind::DlvObs,
            PairKind::EeDlv => PairKind::DlvDlv,
            _ => return None,
        };
        self.formulation
            .vars
            .pairs
            .iter()
            .find(|p| p.kind == want && p.a == j && p.b == b && !p.binary)
    }

    /// Region flags of the pairs with their own binaries. A gripper's flag for a face is set
    /// only where the delivery it holds is in the same face's region too (the Hard model's
    /// links, Eqs. 31–32, demand it).
    fn gripper_region_flags(&self, x: &mut [f64]) {
        let hard = self.formulation.options.model != Model::Baseline;
        for pair in self.formulation.vars.pairs.iter().filter(|p| p.binary) {
            for t in 0..=self.formulation.steps {
                let d = self.difference(pair.kind, pair.a, pair.b, t);
                for (r, region) in pair.regions.regions.iter().enumerate() {
                    let mut on = in_region(region, d);
                    let feeds_a_link =
                        hard && matches!(pair.kind, PairKind::EeObs | PairKind::EeDlv);
                    // `pair.a` is a gripper only for the pairs that feed a link.
                    let held = (feeds_a_link && self.linked_now(pair.a, t))
                        .then(|| self.held_by(pair.a, t))
                        .flatten();
                    if let Some(j) = held {
                        if let Some(dp) = self.linked_pair(pair.kind, j, pair.b) {
                            let dd = self.difference(dp.kind, dp.a, dp.b, t);
                            on &= dp
                                .regions
                                .region(region.face)
                                .is_some_and(|rr| in_region(rr, dd));
                        }
                    }
                    x[pair.z[r][t]] = f64::from(u8::from(on));
                }
            }
        }
    }

    /// Linked (continuous) delivery flags follow from the gripper flags: y = ∨_i (z_i ∧ θ_i).
    fn linked_region_flags(&self, x: &mut [f64]) {
        let pairs = &self.formulation.vars.pairs;
        for pair in pairs.iter().filter(|p| !p.binary) {
            let gripper_kind = if pair.kind == PairKind::DlvObs {
                PairKind::EeObs
            } else {
                PairKind::EeDlv
            };
            for t in 0..=self.formulation.steps {
                for (r, region) in pair.regions.regions.iter().enumerate() {
                    let mut y = false;
                    for i in 0..self.scene.end_effectors.len() {
                        let state = &self.steps[t].end_effectors[i];
                        let theta =
                            self.index_of(&state.delivery) == Some(pair.a) && self.linked_now(i, t);
                        let gp = pairs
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
    }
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
