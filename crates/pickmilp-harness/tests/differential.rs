//! The differential harness inside the test command: the scenes it once found disagreeing,
//! replayed, and a bounded run of fresh generated cases. The long runs are
//! `cargo xtask differential CASES` (see docs/speed.md and the closing notes for counts).

// These solve with HiGHS (or compare against it): the microlp-only build (`--no-default-features`,
// what the browser ships) runs the unit tests, the validation and the verifier tests.
#![cfg(feature = "highs")]

use pickmilp::{Model, Scene};
use pickmilp_harness::differential::{adversarial_case, compare, Case, HarnessOptions, Verdict};

/// Every disagreement the harness found, kept: (file under `tests/scenes/`, model,
/// lexicographic). Each file's description tells its story.
const KEPT: &[(&str, Model, bool)] = &[
    ("differential-route-weight", Model::HardSoft, false),
    ("differential-route-weight", Model::HardSoft, true),
    ("differential-route-tail", Model::HardSoft, false),
    ("differential-route-tail", Model::HardSoft, true),
    ("differential-misvalued-start", Model::Hard, false),
    ("differential-post-cluster", Model::Hard, false),
    ("differential-post-cluster", Model::Baseline, true),
];

/// Generated cases per test run: enough to meet the unexpected, few enough for the test
/// command (about a minute; 24 took 108 s, which CI's 45 minutes could not spare).
const CASES: u64 = 16;

/// The seed of the test run's cases (the long runs use others).
const SEED: u64 = 11;

fn load(name: &str) -> Scene {
    let path = format!(
        "{}/../../tests/scenes/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    Scene::from_json(&std::fs::read_to_string(&path).expect("test scene")).expect("valid")
}

fn options() -> HarnessOptions {
    HarnessOptions {
        time_limit_secs: 20.0,
        ..HarnessOptions::default()
    }
}

#[test]
fn every_kept_disagreement_now_agrees() {
    for &(name, model, lexicographic) in KEPT {
        let case = Case {
            scene: load(name),
            model,
            lexicographic,
        };
        let report = compare(&case, &options()).expect("runs");
        assert_eq!(
            report.verdict,
            Verdict::Agree,
            "{name} ({model:?}, lexicographic {lexicographic}): default {:?} at {:?} ({:?}), plain {:?} at {:?} ({:?})",
            report.default.status,
            report.default.completion_step,
            report.default.objective,
            report.plain.status,
            report.plain.completion_step,
            report.plain.objective
        );
    }
}

#[test]
fn a_bounded_run_of_generated_cases_has_no_disagreement() {
    let mut agreed = 0;
    for index in 0..CASES {
        let Some(case) = adversarial_case(SEED, index) else {
            continue;
        };
        let report = compare(&case, &options()).expect("runs");
        match report.verdict {
            Verdict::Agree => agreed += 1,
            Verdict::Unknown(_) => {}
            Verdict::Disagree(why) => panic!(
                "case {SEED}/{index} ({:?}): {why}\nreplay: pickmilp differential --seed {SEED} --first {index} --cases 1 --out DIR",
                case.model
            ),
        }
    }
    // Most cases must reach a conclusion on both sides, or the run proves little.
    assert!(
        agreed * 4 >= CASES as usize * 3,
        "only {agreed} of {CASES} cases concluded"
    );
}
