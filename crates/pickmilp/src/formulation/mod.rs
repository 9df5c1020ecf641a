//! The paper's three models as one [`Milp`]: Baseline (Eqs. 4–30), Hard (31–32 instead of
//! 24–25) and Hard+Soft (31–33), for any number of grippers, deliveries and obstacles.
//!
//! Where we read the paper differently, and why (see also ARCHITECTURE.md):
//! - **Eq. (7)**: as printed, θ^pck_t = ¬θ^gsp_t ∧ θ^gsp_{t+1} is the step *before* a grasp,
//!   which makes θ^cry = θ^gsp − θ^pck of Eq. (9) equal −1 there, outside its range [0, 1]:
//!   built as printed, no grasp could ever start and no scene with a delivery to move would
//!   have a plan. We read the pick state as the first step of a grasp,
//!   θ^pck_t = θ^gsp_t ∧ ¬θ^gsp_{t−1}, so θ^cry is "grasped at t and at t − 1", symmetric with
//!   the place state of Eq. (8). This reading holds in every model and is not switchable.
//! - **Hard model, pick and place steps**: Eqs. (31)–(32) tie a delivery's regions to its
//!   gripper's only while it is *carried*. At the pick and place steps the delivery moves
//!   (it is lifted, or set down) with no region constraint at all, so it can be lifted through
//!   or set down into a neighbour. By default we tie the regions whenever the delivery is
//!   *held*: θ = θ^gsp + θ^plc (pick, carry and place steps). `printed_hard` restores the
//!   printed θ^cry.
//! - **J_route (Eq. 33)** as printed has weight 1 per binary, which outweighs J_time: the
//!   route penalty then buys later completion, and with the pick/place fix the solver stalls.
//!   By default we scale it so that J_dist + J_route < 1/(N_stp + 1), the smallest change of
//!   J_time: Hard+Soft then keeps exactly the optimal completion time of Hard, and the term
//!   stays a guide for branch and bound. `printed_hard` restores weight 1.
//! - **Several grippers**: the paper never keeps two grippers apart; we add the same region
//!   encoding for every pair of grippers (groups `gg-region`, `gg-path`).
//! - Rows that the column bounds already imply (a region's bounds on the two axes it does not
//!   constrain, Eq. (5)/(6) with a single gripper or delivery) are not generated; presolve
//!   would remove them anyway, and they would only blur the per-group counts.

mod buffers;
mod collision;
mod dynamics;
mod extract;
mod objective;
mod start;
mod tighten;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::analysis::regions::PairRegions;
use crate::milp::{ColumnKind, Group, Milp, Sense};
use crate::scene::{Scene, SceneError, SceneErrorKind};

pub use crate::milp::Model;
pub use collision::{PairKind, PairVars};
pub use extract::extract;
pub(crate) use extract::states;
pub use start::assignment;
pub(crate) use start::unchecked_assignment;

/// The largest MILP we build, in columns. A scene that would exceed it is refused before
/// anything is allocated; past this no backend here solves it in useful time.
pub const MAX_MILP_COLUMNS: usize = 400_000;

/// What to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub struct ModelOptions {
    /// The model.
    pub model: Model,
    /// Build the Hard models' own equations exactly as printed instead of our readings: the
    /// links (31)–(32) at carry steps only (θ^cry, which leaves the pick/place gap open) and as
    /// the printed equalities, and J_route (33) with weight 1. For teaching and for reproducing
    /// the paper. It changes nothing in the Baseline, which has no equation of its own that we
    /// read differently; Eq. (7) keeps our reading everywhere (as printed it admits no grasp).
    #[serde(alias = "paper_exact")]
    pub printed_hard: bool,
    /// Add what distances and speed limits imply (see [`crate::analysis::bounds`]): grasp and done
    /// flags fixed to 0 before they can happen, gripper positions bounded by how far they
    /// can have moved. Exact: no feasible plan is lost, the optimum is the same.
    #[serde(default)]
    pub tightened: bool,
    /// Build only t = 0..=horizon (at most `planning.steps`), keeping the objective weights of
    /// the full horizon. Exact when the optimal completion step is at most `horizon`: after
    /// completion an optimal plan does not move, so the cut-off steps carry nothing.
    #[serde(default)]
    pub horizon: Option<usize>,
}

impl ModelOptions {
    /// Whether a held delivery's regions are tied to its gripper's at every held step (pick,
    /// carry and place), or have their own path rows: every model but the printed Hard ones,
    /// whose links (31)–(32) hold at carry steps only. The bounds around the obstacles for a
    /// carried delivery (`crate::analysis::reach::held_steps_lower_bound`) hold only then.
    pub fn ties_held_deliveries(&self) -> bool {
        !self.is_printed_hard()
    }

    /// Whether this is a Hard model with its equations as printed (`printed_hard` on the
    /// Baseline changes nothing).
    pub fn is_printed_hard(&self) -> bool {
        self.printed_hard && self.model != Model::Baseline
    }

    /// Whether cutting the horizon at any step at or after the optimal completion keeps the
    /// optimum. Without J_route an optimal plan does not move after completion (every move
    /// costs J_dist, nothing is left to do), so the cut steps carry nothing and the weights of
    /// the full horizon give every such plan the same objective. With J_route (Hard+Soft) a
    /// gripper resting beside a delivery keeps paying at every step up to N, and moving away
    /// after completion can pay: the steps after the cut carry cost, so Hard+Soft keeps its
    /// whole horizon.
    pub fn horizon_cut_is_exact(&self) -> bool {
        self.model != Model::HardSoft
    }
}

/// Column indices of one gripper or delivery position, per axis.
pub type Vec3Cols = [usize; 3];

/// The columns of the model, by meaning, so that plans can be read back out of a solution.
#[derive(Clone, Debug, Default)]
pub struct Vars {
    /// p^ee_{i,t}, t = 0..=N.
    pub p_ee: Vec<Vec<Vec3Cols>>,
    /// v^ee_{i,t}, t = 0..N−1.
    pub v_ee: Vec<Vec<Vec3Cols>>,
    /// u_{i,t} ≥ |v^ee_{i,t}|, t = 0..N−1.
    pub speed_slack: Vec<Vec<Vec3Cols>>,
    /// p^dlv_{j,t}, t = 0..=N.
    pub p_dlv: Vec<Vec<Vec3Cols>>,
    /// θ^gsp_{i,j,t}.
    pub grasp: Vec<Vec<Vec<usize>>>,
    /// θ^pck_{i,j,t}.
    pub pick: Vec<Vec<Vec<usize>>>,
    /// θ^plc_{i,j,t}.
    pub place: Vec<Vec<Vec<usize>>>,
    /// θ^cry_{i,j,t}.
    pub carry: Vec<Vec<Vec<usize>>>,
    /// ψ_{j,t}: delivery j rests on its target.
    pub at_target: Vec<Vec<usize>>,
    /// σ_{j,k,t} (ours, scenes with buffer zones): delivery j is set down in zone k at step t.
    /// Per delivery, one `(k, columns t = 0..=N)` per zone it fits; empty for a delivery that
    /// is grasped once ([`Scene::may_regrasp`]).
    pub set_down: Vec<Vec<(usize, Vec<usize>)>>,
    /// C_t: every delivery is done.
    pub complete: Vec<usize>,
    /// Every collision pair with its region columns.
    pub pairs: Vec<PairVars>,
    /// The columns J_route counts (Eq. 33).
    pub route: Vec<usize>,
}

/// A built model: the MILP, what its columns mean, and the objective's parts.
#[derive(Clone, Debug)]
pub struct Formulation {
    /// What was built.
    pub options: ModelOptions,
    /// The MILP itself.
    pub milp: Milp,
    /// Column indices by meaning.
    pub vars: Vars,
    /// Objective weight of each J_route column.
    pub route_weight: f64,
    /// Static bounds of each gripper's centre (min, max).
    pub ee_range: Vec<(DVec3, DVec3)>,
    /// Static bounds of each delivery's centre (min, max).
    pub dlv_range: Vec<(DVec3, DVec3)>,
    /// The steps built: `planning.steps`, or the shorter `horizon`.
    pub steps: usize,
}

/// An affine expression Σ a x + c over columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Affine {
    pub terms: Vec<(usize, f64)>,
    pub constant: f64,
}

impl Affine {
    pub fn col(c: usize) -> Self {
        Self {
            terms: vec![(c, 1.0)],
            constant: 0.0,
        }
    }
    pub fn constant(c: f64) -> Self {
        Self {
            terms: Vec::new(),
            constant: c,
        }
    }
    pub fn plus(mut self, other: &Affine, scale: f64) -> Self {
        self.terms
            .extend(other.terms.iter().map(|&(c, a)| (c, a * scale)));
        self.constant += other.constant * scale;
        self
    }
    pub fn add_col(mut self, c: usize, a: f64) -> Self {
        self.terms.push((c, a));
        self
    }
}

/// Holds the MILP under construction; the equation modules add to it.
pub(crate) struct Builder<'a> {
    pub scene: &'a Scene,
    pub options: ModelOptions,
    pub milp: Milp,
    pub vars: Vars,
    pub steps: usize,
    pub ee_range: Vec<(DVec3, DVec3)>,
    pub dlv_range: Vec<(DVec3, DVec3)>,
}

impl Builder<'_> {
    pub fn col(
        &mut self,
        name: String,
        lower: f64,
        upper: f64,
        kind: ColumnKind,
        group: Group,
    ) -> usize {
        self.milp.add_column(name, lower, upper, kind, group)
    }

    /// Adds `lhs sense rhs` for affine sides, moving the constants to the right.
    pub fn row(&mut self, group: Group, name: String, lhs: Affine, sense: Sense, rhs: Affine) {
        let expr = lhs.plus(&rhs, -1.0);
        self.milp
            .add_row(name, group, expr.terms, sense, -expr.constant);
    }

    /// Eq. (2) for two operands: `out = a ∧ b` as `out ≤ a` (row `{name}_a`), `out ≤ b`
    /// (`{name}_b`, left out when `b_row` is false because the bounds imply it) and
    /// `out ≥ a + b − 1` (`{name}_c`), for operands with values in [0, 1].
    pub fn and(
        &mut self,
        group: Group,
        name: &str,
        out: &Affine,
        (a, b): (&Affine, &Affine),
        b_row: bool,
    ) {
        self.row(
            group,
            format!("{name}_a"),
            out.clone(),
            Sense::Le,
            a.clone(),
        );
        if b_row {
            self.row(
                group,
                format!("{name}_b"),
                out.clone(),
                Sense::Le,
                b.clone(),
            );
        }
        let both = a.clone().plus(b, 1.0).plus(&Affine::constant(-1.0), 1.0);
        self.row(group, format!("{name}_c"), out.clone(), Sense::Ge, both);
    }

    /// Big-M pair "when `on` = 1, `expr` = 0", where `expr` ranges over `[lo, hi]` by the
    /// bounds and `on` is an affine expression with values in [0, 1]:
    /// `lo (1 − on) ≤ expr ≤ hi (1 − on)`. The M values are exactly `hi` and `−lo`, the
    /// tightest the bounds allow (Eqs. 10–14).
    pub fn equal_when(
        &mut self,
        group: Group,
        name: &str,
        expr: &Affine,
        lo: f64,
        hi: f64,
        on: &Affine,
    ) {
        let one_minus_on = Affine::constant(1.0).plus(on, -1.0);
        let upper = Affine::default().plus(&one_minus_on, hi);
        let lower = Affine::default().plus(&one_minus_on, lo);
        self.row(group, format!("{name}_u"), expr.clone(), Sense::Le, upper);
        self.row(group, format!("{name}_l"), expr.clone(), Sense::Ge, lower);
    }
}

/// Static reachable range of a box's centre: the workspace shrunk by its half size.
fn centre_range(scene: &Scene, half: DVec3) -> (DVec3, DVec3) {
    (scene.workspace.min + half, scene.workspace.max - half)
}

/// The steps a model of `scene` over `horizon` builds ([`ModelOptions::horizon`]): the scene's
/// own, or the shorter horizon (at least one).
pub fn steps_built(scene: &Scene, horizon: Option<usize>) -> usize {
    horizon.map_or(scene.steps(), |h| h.clamp(1, scene.steps()))
}

/// A rough upper bound on the column count, computed before anything is allocated.
pub fn estimated_columns(scene: &Scene) -> usize {
    estimated_columns_over(scene, scene.steps())
}

/// [`estimated_columns`] of the model built over t = 0..=`steps` only
/// ([`ModelOptions::horizon`]).
pub fn estimated_columns_over(scene: &Scene, steps: usize) -> usize {
    let n_ee = scene.end_effectors.len();
    let n_dlv = scene.deliveries.len();
    let n_obs = scene.obstacles.len();
    let steps = steps + 1;
    let pairs = n_ee * (n_obs + n_dlv)
        + n_dlv * (n_obs + n_dlv.saturating_sub(1))
        + n_ee * n_ee.saturating_sub(1) / 2;
    // Per pair and step: up to 6 region columns and 6 path auxiliaries, plus link auxiliaries.
    let per_step = 9 * n_ee
        + 3 * n_dlv
        + 4 * n_ee * n_dlv
        + n_dlv * (1 + scene.buffers.len())
        + 1
        + pairs * (12 + 6 * n_ee);
    steps.saturating_mul(per_step)
}

/// Builds the MILP of `options.model` for a validated scene.
pub fn build(scene: &Scene, options: ModelOptions) -> Result<Formulation, SceneError> {
    scene.validate()?;
    let steps = steps_built(scene, options.horizon);
    let estimate = estimated_columns_over(scene, steps);
    if estimate > MAX_MILP_COLUMNS {
        return Err(SceneError {
            kind: SceneErrorKind::TooLarge,
            field: "planning.steps".into(),
            message: format!(
                "the whole model would have about {estimate} columns, more than the {MAX_MILP_COLUMNS} it may have; the fast mode plans such a scene window by window, the model as built (--plain, export, counts) needs fewer steps or objects"
            ),
        });
    }
    let mut b = Builder {
        scene,
        options,
        milp: Milp::default(),
        vars: Vars::default(),
        steps,
        ee_range: scene
            .end_effectors
            .iter()
            .map(|e| centre_range(scene, e.half_size()))
            .collect(),
        dlv_range: scene
            .deliveries
            .iter()
            .map(|d| centre_range(scene, d.half_size()))
            .collect(),
    };
    dynamics::add_columns(&mut b);
    if options.tightened {
        tighten::tighten(&mut b);
    }
    dynamics::add_rows(&mut b);
    collision::add(&mut b);
    let route_weight = objective::add(&mut b);
    Ok(Formulation {
        options,
        milp: b.milp,
        vars: b.vars,
        route_weight,
        ee_range: b.ee_range,
        dlv_range: b.dlv_range,
        steps,
    })
}

/// The formulation's MILP restricted to the grasp `windows` (`[gripper][delivery]`): every
/// pick, grasp and place outside them fixed to 0. Same columns and rows, so a solution of it is
/// one of `formulation` (and is read and checked with it).
pub fn restricted(
    formulation: &Formulation,
    windows: &[Vec<crate::analysis::schedule::GraspWindow>],
) -> Milp {
    let mut milp = formulation.milp.clone();
    let v = &formulation.vars;
    for (i, per_gripper) in windows.iter().enumerate() {
        for (j, w) in per_gripper.iter().enumerate() {
            for t in 0..=formulation.steps {
                for (allowed, col) in [
                    (w.pick[t], v.pick[i][j][t]),
                    (w.hold[t], v.grasp[i][j][t]),
                    (w.place[t], v.place[i][j][t]),
                ] {
                    if !allowed {
                        milp.columns[col].upper = 0.0;
                    }
                }
            }
        }
    }
    milp
}

/// The regions a pair of the formulation uses, for drawing and for teaching.
pub fn regions_of(
    formulation: &Formulation,
    kind: PairKind,
    a: usize,
    b: usize,
) -> Option<&PairRegions> {
    formulation
        .vars
        .pairs
        .iter()
        .find(|p| p.kind == kind && p.a == a && p.b == b)
        .map(|p| &p.regions)
}
