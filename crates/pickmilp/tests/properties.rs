//! Property tests: random small scenes, solved by both backends and both models, checked
//! against the verifier and against each other; random broken scenes, rejected with the right
//! kind of error. Seeded (proptest's default deterministic runner with a fixed seed), so a
//! failure reproduces.

// These solve with HiGHS (or compare against it): the microlp-only build (`--no-default-features`,
// what the browser ships) runs the unit tests, the validation and the verifier tests.
#![cfg(feature = "highs")]

use glam::DVec3;
use pickmilp::scene::{Delivery, EndEffector, Obstacle, Planning, Workspace, SCENE_FORMAT};
use pickmilp::{
    Model, Plan, Scene, SceneErrorKind, SolveOptions, SolveRequest, SolveStatus, SolverKind,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Solves per property: enough to meet the unexpected, few enough for the test command.
const CASES: u32 = 14;
/// Seed of the runner: the same cases on every machine.
const SEED: [u8; 32] = *b"pickmilp property tests, seed 1!";

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases: CASES,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &SEED),
    )
}

/// Steps per delivery before the random extra: about the least the moves need.
const STEPS_PER_DELIVERY: u64 = 6;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A scene like the paper's: one gripper, `deliveries` boxes from the pick area to the place
/// area, up to two posts between them, a short horizon.
fn scene_strategy(max_deliveries: usize) -> impl Strategy<Value = Scene> {
    let delivery = (0.05f64..0.33, -0.25f64..0.25, 0.47f64..0.75, -0.25f64..0.25);
    let post = (0.37f64..0.43, -0.25f64..0.25, 0.04f64..0.16);
    (
        prop::collection::vec(delivery, 1..=max_deliveries),
        prop::collection::vec(post, 0..=2),
        0.18f64..0.35,
        0u64..=3,
    )
        .prop_map(|(deliveries, posts, gripper_z, extra_steps)| Scene {
            format: SCENE_FORMAT.to_owned(),
            name: "random".to_owned(),
            description: String::new(),
            workspace: Workspace {
                min: v(0.0, -0.3, 0.0),
                max: v(0.8, 0.3, 0.4),
            },
            end_effectors: vec![EndEffector {
                name: "gripper".to_owned(),
                size: DVec3::splat(0.04),
                start: v(0.4, 0.0, gripper_z),
                max_speed: v(0.4, 0.2, 0.2),
            }],
            deliveries: deliveries
                .iter()
                .enumerate()
                .map(|(j, (sx, sy, tx, ty))| Delivery {
                    name: ((b'A' + j as u8) as char).to_string(),
                    size: DVec3::splat(0.05),
                    start: v(*sx, *sy, 0.025),
                    target: v(*tx, *ty, 0.025),
                    margin: v(0.0, 0.0, 0.02),
                })
                .collect(),
            obstacles: posts
                .iter()
                .enumerate()
                .map(|(k, (x, y, h))| Obstacle {
                    name: format!("post {k}"),
                    center: v(*x, *y, h / 2.0),
                    size: v(0.04, 0.04, *h),
                })
                .collect(),
            buffers: Vec::new(),
            planning: Planning {
                dt: 0.5,
                // About what the moves need, so that most cases are feasible and some not.
                steps: STEPS_PER_DELIVERY * deliveries.len() as u64 + extra_steps,
                alpha: 1.0,
                max_grasps: pickmilp::scene::DEFAULT_MAX_GRASPS,
            },
        })
        .prop_filter("a valid scene", |s| s.validate().is_ok())
}

fn request(model: Model, solver: SolverKind, fast: bool) -> SolveRequest {
    let mut request = if fast {
        SolveRequest::fast(model)
    } else {
        SolveRequest::plain(model)
    };
    request.solver = solver;
    request.options = SolveOptions {
        time_limit_secs: Some(60.0),
        threads: 1,
        ..SolveOptions::default()
    };
    request
}

fn solve(scene: &Scene, model: Model, solver: SolverKind, fast: bool) -> Plan {
    pickmilp::solve(scene, &request(model, solver, fast), &mut |_| {}).expect("the solve runs")
}

/// Whether two optimal plans of one model agree, each quantity at its own scale: J_time exactly
/// (the completion step), J_dist within the absolute gap both solves stopped at
/// (`SolveOptions::mip_rel_gap` of the objective; J_time equal, the whole gap is J_dist's). J_dist
/// is a few hundredths of the objective, so a relative tolerance on the objective (1e-3 here once)
/// let fast and plain differ by several percent of J_dist and pass. `Err` says how they differ.
fn agree(a: &Plan, b: &Plan) -> Result<(), String> {
    if a.completion_step != b.completion_step || a.j_time != b.j_time {
        return Err(format!(
            "J_time differs: completion {:?} vs {:?}",
            a.completion_step, b.completion_step
        ));
    }
    let (Some(oa), Some(ob), Some(da), Some(db)) = (a.objective, b.objective, a.j_dist, b.j_dist)
    else {
        return Err("an objective or J_dist is missing".into());
    };
    let gap = SolveOptions::default().mip_rel_gap * oa.abs().max(ob.abs()) + ROW_NOISE;
    if (da - db).abs() > gap {
        return Err(format!(
            "J_dist differs by {:.3e} ({da:.9} vs {db:.9}), more than the gap {gap:.3e}",
            (da - db).abs()
        ));
    }
    Ok(())
}

/// What a solver's row tolerances leave in a J_dist computed from its positions.
const ROW_NOISE: f64 = 1e-7;

/// Every plan with a solution passes the verifier; no status claims a plan it does not have.
fn assert_sound(plan: &Plan) {
    if plan.status.has_solution() {
        assert!(plan.verified, "unverified plan: {:?}", plan.violations);
        assert!(!plan.steps.is_empty());
    } else {
        assert!(plan.steps.is_empty() || !plan.verified);
    }
}

/// Fails unless at least half the cases reached a proven optimum, so that a property cannot
/// pass by only meeting infeasible scenes.
fn assert_enough_optima(optima: &std::cell::Cell<usize>) {
    let optima = optima.get();
    assert!(
        optima >= CASES as usize / 2,
        "only {optima} of {CASES} cases reached an optimum"
    );
}

/// Counts a case that reached a proven optimum.
fn count_optimum(optima: &std::cell::Cell<usize>, plan: &Plan) {
    if plan.status == SolveStatus::Optimal {
        optima.set(optima.get() + 1);
    }
}

#[test]
fn both_backends_agree_on_the_optimum_of_one_delivery() {
    let optima = std::cell::Cell::new(0usize);
    runner()
        .run(&scene_strategy(1), |scene| {
            let highs = solve(&scene, Model::Hard, SolverKind::Highs, false);
            let micro = solve(&scene, Model::Hard, SolverKind::Microlp, false);
            count_optimum(&optima, &micro);
            assert_sound(&highs);
            assert_sound(&micro);
            if highs.status == SolveStatus::Optimal && micro.status == SolveStatus::Optimal {
                let verdict = agree(&highs, &micro);
                prop_assert!(verdict.is_ok(), "HiGHS vs microlp: {:?}", verdict);
            }
            if highs.status == SolveStatus::Infeasible {
                prop_assert!(
                    micro.status != SolveStatus::Optimal,
                    "microlp found a plan HiGHS proved impossible"
                );
            }
            Ok(())
        })
        .expect("property holds");
    assert_enough_optima(&optima);
}

#[test]
fn the_fast_mode_keeps_the_hard_optimum_which_the_baseline_never_beats() {
    let optima = std::cell::Cell::new(0usize);
    runner()
        .run(&scene_strategy(2), |scene| {
            let hard = solve(&scene, Model::Hard, SolverKind::Highs, false);
            count_optimum(&optima, &hard);
            let baseline = solve(&scene, Model::Baseline, SolverKind::Highs, false);
            let fast = solve(&scene, Model::Hard, SolverKind::Highs, true);
            for p in [&hard, &baseline, &fast] {
                assert_sound(p);
            }
            if hard.status == SolveStatus::Optimal && baseline.status == SolveStatus::Optimal {
                // The Hard model restricts the Baseline (a held delivery takes its gripper's
                // regions), so it never completes earlier; it can complete later where the
                // Baseline lets delivery and gripper pass a third box on different sides
                // (found with 80 cases: 8 against 7 steps, two deliveries, no obstacle).
                prop_assert!(
                    hard.completion_step >= baseline.completion_step,
                    "Hard {:?} before Baseline {:?}",
                    hard.completion_step,
                    baseline.completion_step
                );
            }
            if hard.status == SolveStatus::Optimal && fast.status == SolveStatus::Optimal {
                let verdict = agree(&hard, &fast);
                prop_assert!(verdict.is_ok(), "plain vs fast: {:?}", verdict);
            }
            // Every plan of Hard is a plan of the Baseline: a Baseline proven infeasible leaves
            // Hard none, and a Hard plan means the Baseline has one. (Not the converse: Hard
            // can need a step more, and then be infeasible where the Baseline is not.)
            if baseline.status == SolveStatus::Infeasible {
                prop_assert_eq!(hard.status, SolveStatus::Infeasible);
            }
            if hard.status.has_solution() {
                prop_assert!(baseline.status != SolveStatus::Infeasible);
            }
            // The fastest plan in the model's regions is a plan of the model: a valid MIP start,
            // completing no earlier than the bound and the optimum.
            let full = pickmilp::formulation::build(&scene, pickmilp::ModelOptions::default())
                .expect("builds");
            if let Some((steps, completion)) = pickmilp::start::fastest::fastest_plan(&scene, &full)
            {
                prop_assert!(
                    completion >= pickmilp::analysis::bounds::step_bounds(&scene, true).completion
                );
                if let (SolveStatus::Optimal, Some(best)) = (hard.status, hard.completion_step) {
                    prop_assert!(completion >= best, "{completion} before the optimum {best}");
                }
                let short = pickmilp::formulation::build(
                    &scene,
                    pickmilp::ModelOptions {
                        horizon: Some(completion),
                        ..pickmilp::ModelOptions::default()
                    },
                )
                .expect("builds");
                prop_assert!(
                    pickmilp::formulation::assignment(&scene, &short, &steps[..=completion])
                        .is_some(),
                    "the fastest plan is not a MIP start"
                );
            }
            let back = Plan::from_json(&hard.to_json()).expect("reads back");
            prop_assert_eq!(back, hard);
            Ok(())
        })
        .expect("property holds");
    assert_enough_optima(&optima);
}

/// A way to break a valid scene, and the error kind it must produce.
fn breakage() -> impl Strategy<Value = (usize, f64)> {
    (0usize..6, -1.0f64..-0.001)
}

#[test]
fn broken_scenes_are_rejected_with_the_right_kind() {
    runner()
        .run(
            &(scene_strategy(2), breakage()),
            |(mut scene, (how, negative))| {
                let expected = match how {
                    0 => {
                        scene.deliveries[0].size.x = negative;
                        SceneErrorKind::NonPositive
                    }
                    1 => {
                        scene.end_effectors[0].max_speed.z = negative;
                        SceneErrorKind::NonPositive
                    }
                    2 => {
                        scene.planning.dt = negative;
                        SceneErrorKind::NonPositive
                    }
                    3 => {
                        scene.deliveries[0].margin.z = negative;
                        SceneErrorKind::Negative
                    }
                    4 => {
                        scene.deliveries[0].start.x = scene.workspace.max.x - negative * 10.0;
                        SceneErrorKind::OutsideWorkspace
                    }
                    _ => {
                        scene.deliveries[0].target.y = f64::NAN;
                        SceneErrorKind::NonFinite
                    }
                };
                let err = scene.validate().expect_err("a broken scene is refused");
                prop_assert_eq!(err.kind, expected, "{}", err);
                // And the same through the JSON path (NaN cannot be written as JSON).
                if how != 5 {
                    let err =
                        Scene::from_json(&scene.to_json()).expect_err("refused from JSON too");
                    prop_assert_eq!(err.kind, expected, "{}", err);
                }
                Ok(())
            },
        )
        .expect("property holds");
}
