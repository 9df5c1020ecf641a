//! Helpers of the unit tests: optima found by solving, never copied from earlier output.

use crate::scene::presets::preset;
use crate::Scene;
#[cfg(feature = "highs")]
use crate::{Model, SolveRequest, SolveStatus};

/// The bundled scene `name`.
pub(crate) fn scene(name: &str) -> Scene {
    preset(name)
        .and_then(Result::ok)
        .unwrap_or_else(|| panic!("no valid preset {name}"))
}

#[cfg(feature = "highs")]
/// The bench's instance `index` of `deliveries` deliveries with `grippers` grippers, drawn with
/// its seed 1 at a horizon of `steps` (as `pickmilp bench --seed 1` writes `g2-d3-i000-n30`).
pub(crate) fn bench_instance(
    deliveries: usize,
    index: usize,
    steps: u64,
    grippers: usize,
) -> Scene {
    use crate::scene::instances::{generate, instance_seed, with_grippers, PAPER_RANGES};
    let seed = instance_seed(1, deliveries, index);
    with_grippers(
        generate(deliveries, seed, Some(steps), &PAPER_RANGES),
        grippers,
    )
}

#[cfg(feature = "highs")]
/// The fast mode's Hard model of `scene` (bounds applied as column bounds) cut at `horizon`.
pub(crate) fn tightened_cut(scene: &Scene, horizon: usize) -> crate::formulation::Formulation {
    crate::formulation::build(
        scene,
        crate::formulation::ModelOptions {
            tightened: true,
            horizon: Some(horizon),
            ..crate::formulation::ModelOptions::default()
        },
    )
    .expect("builds")
}

#[cfg(feature = "highs")]
/// The optimal completion step of the Hard model of `scene`, solved as built with HiGHS.
pub(crate) fn plain_optimum(scene: &Scene) -> usize {
    let plan = crate::solve(scene, &SolveRequest::plain(Model::Hard), &mut |_| {})
        .expect("the solve runs");
    assert_eq!(plan.status, SolveStatus::Optimal, "{}", scene.name);
    assert!(plan.verified, "{}: {:?}", scene.name, plan.violations);
    plan.completion_step.expect("completes")
}

/// A test scene of `tests/scenes/`.
pub(crate) fn test_scene(name: &str) -> Scene {
    let path = format!(
        "{}/../../tests/scenes/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Scene::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `steps` (N + 1 states) as a plan of `scene`, checked by the verifier.
pub(crate) fn verified_plan(scene: &Scene, steps: Vec<crate::plan::PlanStep>) -> crate::Plan {
    let mut plan = crate::plan::plan_of_steps(scene, steps);
    let verdict = crate::verify(scene, &plan);
    assert!(
        verdict.is_valid(),
        "{}: {:?}",
        scene.name,
        verdict.violations
    );
    plan.verified = true;
    plan
}

/// min x + y subject to x + y ≥ `at_least`, x and y binary: the smallest MILP the backends'
/// tests need (optimal at 1 for `at_least` 1, infeasible past 2).
pub(crate) fn two_binaries(at_least: f64) -> crate::milp::Milp {
    use crate::milp::{ColumnKind, Group, Milp, Sense};
    let mut milp = Milp::default();
    let columns: Vec<usize> = ["x", "y"]
        .into_iter()
        .map(|name| {
            milp.add_column(
                name.into(),
                0.0,
                1.0,
                ColumnKind::Binary,
                Group::Completion26,
            )
        })
        .collect();
    for &c in &columns {
        milp.objective[c] = 1.0;
    }
    milp.add_row(
        "r".into(),
        Group::Completion26,
        columns.iter().map(|&c| (c, 1.0)).collect(),
        Sense::Ge,
        at_least,
    );
    milp
}
