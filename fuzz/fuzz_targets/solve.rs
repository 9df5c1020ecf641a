//! The whole solve path on tiny scenes (microlp, short time limit): never a panic, and every
//! plan that comes back verified passes the verifier again when checked from its JSON.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pickmilp::{ModelOptions, Plan, Scene, SolveOptions, SolveRequest, SolverKind};

/// Scenes larger than this are skipped: the target is about the path, not about speed.
const MAX_STEPS: u64 = 10;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = Scene::from_json(text) else {
        return;
    };
    if scene.planning.steps > MAX_STEPS || scene.deliveries.len() > 2 || scene.obstacles.len() > 2 {
        return;
    }
    for fast in [false, true] {
        let request = SolveRequest {
            model: ModelOptions {
                tightened: fast,
                ..ModelOptions::default()
            },
            solver: SolverKind::Microlp,
            options: SolveOptions {
                time_limit_secs: Some(0.5),
                ..SolveOptions::default()
            },
            constructive_start: fast,
            lexicographic: false,
            checks_before: fast,
            diagnose: true,
            known_plan: None,
        };
        let Ok(plan) = pickmilp::solve(&scene, &request, &mut |_| {}) else {
            continue;
        };
        if plan.verified {
            let back = Plan::from_json(&plan.to_json()).expect("a plan reads back");
            assert_eq!(back, plan, "plan JSON round trip");
            let verdict = pickmilp::verify(&scene, &back);
            assert!(verdict.violations.is_empty(), "{:?}", verdict.violations);
        }
    }
});
