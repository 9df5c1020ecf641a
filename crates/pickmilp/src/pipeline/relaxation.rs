//! The LP relaxation of a scene's model, solved and read back as what it says about the
//! scene: the gripper's and the deliveries' fractional paths, the grasp flags and each
//! collision pair's region values at every step.
//!
//! This is what a class on big-M formulations comes to see: the relaxation's optimum is the
//! root bound that branch and bound starts from, and its solution shows why it is weak (the
//! region values can be fractional enough to switch every big-M row off, so a box passes
//! through the wall that every integer plan carries it over). It is never a plan: nothing here
//! is verified or played as one, and the app draws it apart from the plan.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::formulation::{self, ModelOptions, PairKind};
use crate::milp::Model;
use crate::scene::Scene;
use crate::solver::{self, MilpSolver, SolveOptions, SolveStatus};

use super::PlanError;

/// The region values of one collision pair in the relaxation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelaxedPair {
    /// The kinds of the two objects.
    pub kind: PairKind,
    /// The moving object's index (gripper or delivery).
    pub a: usize,
    /// The other object's index.
    pub b: usize,
    /// `z[r][t]`: the value of region `r` (in the formulation's order) at step `t`, in [0, 1].
    pub z: Vec<Vec<f64>>,
}

/// The LP relaxation's optimum, read back per step (t = 0..=N of the scene's horizon).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Relaxation {
    /// The model relaxed.
    pub model: Model,
    /// Whether the Hard models' Eqs. (31)–(33) were built as printed.
    pub printed_hard: bool,
    /// The relaxation's optimum: the root LP bound of the model as built.
    pub objective: f64,
    /// Each gripper's centre per step (m).
    pub end_effectors: Vec<Vec<DVec3>>,
    /// Each delivery's centre per step (m).
    pub deliveries: Vec<Vec<DVec3>>,
    /// `grasp[i][j][t]`: how much gripper `i` holds delivery `j` at step `t`, in [0, 1].
    pub grasp: Vec<Vec<Vec<f64>>>,
    /// Every collision pair's region values.
    pub pairs: Vec<RelaxedPair>,
}

impl Relaxation {
    /// The number of steps (N + 1 states).
    pub fn states(&self) -> usize {
        self.end_effectors.first().map_or(0, Vec::len)
    }
}

/// Solves the LP relaxation of `scene`'s model as built with `model`'s options over the whole
/// horizon, without the fast mode's bounds (every column continuous, no cut), by `backend`
/// with its defaults. `Ok(None)` when it did not solve to optimality (a limit, or an
/// infeasible relaxation: then no plan exists either).
pub fn relax(
    scene: &Scene,
    model: ModelOptions,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
) -> Result<Option<Relaxation>, PlanError> {
    let whole = ModelOptions {
        tightened: false,
        horizon: None,
        ..model
    };
    let f = formulation::build(scene, whole)?;
    let solution = backend.solve(
        &f.milp.relaxation(),
        &SolveOptions {
            profile: solver::SolverProfile::Default,
            ..options.clone()
        },
        &mut |_| {},
    )?;
    let (Some(x), Some(objective)) = (solution.values.as_ref(), solution.objective) else {
        return Ok(None);
    };
    if solution.status != SolveStatus::Optimal {
        return Ok(None);
    }
    let v = &f.vars;
    let at = |c: usize| x[c];
    let vec3 = |cols: &[usize; 3]| DVec3::new(x[cols[0]], x[cols[1]], x[cols[2]]);
    Ok(Some(Relaxation {
        model: model.model,
        printed_hard: f.options.is_printed_hard(),
        objective,
        end_effectors: v
            .p_ee
            .iter()
            .map(|p| p.iter().map(vec3).collect())
            .collect(),
        deliveries: v
            .p_dlv
            .iter()
            .map(|p| p.iter().map(vec3).collect())
            .collect(),
        grasp: v
            .grasp
            .iter()
            .map(|per_j| {
                per_j
                    .iter()
                    .map(|per_t| per_t.iter().map(|&c| at(c)).collect())
                    .collect()
            })
            .collect(),
        pairs: v
            .pairs
            .iter()
            .map(|pair| RelaxedPair {
                kind: pair.kind,
                a: pair.a,
                b: pair.b,
                z: pair
                    .z
                    .iter()
                    .map(|per_t| per_t.iter().map(|&c| at(c)).collect())
                    .collect(),
            })
            .collect(),
    }))
}

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::scene::presets::default_scene;

    fn relaxed(model: Model) -> Relaxation {
        let scene = default_scene();
        let backend = crate::solver::SolverKind::Highs.backend().expect("HiGHS");
        let options = ModelOptions {
            model,
            ..ModelOptions::default()
        };
        relax(&scene, options, backend.as_ref(), &SolveOptions::default())
            .expect("builds")
            .expect("solves")
    }

    #[test]
    fn the_relaxation_is_the_root_bound_and_a_box_goes_through_the_wall() {
        let scene = default_scene();
        let r = relaxed(Model::Baseline);
        assert_eq!(r.states(), scene.steps() + 1);
        let backend = crate::solver::SolverKind::Highs.backend().expect("HiGHS");
        let bound = crate::pipeline::root_lp_bound(
            &scene,
            ModelOptions {
                model: Model::Baseline,
                ..ModelOptions::default()
            },
            backend.as_ref(),
        )
        .expect("builds")
        .expect("solves");
        assert!(
            (r.objective - bound).abs() < 1e-9,
            "{} {bound}",
            r.objective
        );
        // Every plan carries the boxes over the wall; in the relaxation a box passes through
        // it (its big-M rows switched off by fractional region values, and a fractional grasp
        // moves it without its gripper).
        let wall = &scene.obstacles[0];
        let inside = r
            .deliveries
            .iter()
            .flatten()
            .any(|p| ((*p - wall.center).abs() - wall.size * 0.5).max_element() < 0.0);
        assert!(inside, "no relaxed delivery enters the wall");
        let fractional = r
            .pairs
            .iter()
            .flat_map(|p| p.z.iter().flatten())
            .any(|z| *z > 1e-6 && *z < 1.0 - 1e-6);
        assert!(fractional, "some region value is fractional");
        for z in r.pairs.iter().flat_map(|p| p.z.iter().flatten()) {
            assert!((-1e-7..=1.0 + 1e-7).contains(z));
        }
    }
}
