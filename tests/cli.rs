//! The `pickmilp` command as a user runs it: exit codes, messages, files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pickmilp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pickmilp"))
        .args(args)
        .output()
        .expect("runs pickmilp")
}

fn code(out: &Output) -> i32 {
    out.status.code().expect("exited, not killed")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_string_lossy()
        .into_owned()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pickmilp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn solve_writes_a_verified_plan_and_check_accepts_it() {
    let plan = temp("one.json");
    let scene = repo("crates/pickmilp/scenes/one-delivery.json");
    let out = pickmilp(&["solve", &scene, "--out", plan.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("gripper picks A") && err.contains("gripper places A"),
        "{err}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan written")).expect("JSON");
    assert_eq!(json["format"], "pickmilp-plan/1");
    assert_eq!(json["verified"], true);
    assert_eq!(json["steps"].as_array().map(Vec::len), Some(11));
    let out = pickmilp(&["check", &scene, plan.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));

    // Tamper with the plan: the checker refuses it with exit 5.
    let mut tampered = json.clone();
    tampered["steps"][10]["deliveries"][0][0] = serde_json::json!(0.1);
    let bad = temp("tampered.json");
    std::fs::write(&bad, tampered.to_string()).expect("write");
    let out = pickmilp(&["check", &scene, bad.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 5, "{}", stderr(&out));
    assert!(stderr(&out).contains("not valid"));
}

#[test]
fn solve_writes_the_trajectory_as_csv_matching_the_plan() {
    let (plan, csv) = (temp("csv-plan.json"), temp("trajectory.csv"));
    let scene = repo("crates/pickmilp/scenes/one-delivery.json");
    let out = pickmilp(&[
        "solve",
        &scene,
        "--out",
        plan.to_str().unwrap_or_default(),
        "--csv",
        csv.to_str().unwrap_or_default(),
    ]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan written")).expect("JSON");
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time_s,step,gripper,x_m,y_m,z_m,action,delivery");
    let steps = json["steps"].as_array().expect("steps");
    assert_eq!(lines.len(), 1 + steps.len(), "one gripper: a row per step");
    // Every row is the plan's own step: time, position and action.
    let dt = json["dt"].as_f64().expect("dt");
    for (line, step) in lines[1..].iter().zip(steps) {
        let cells: Vec<&str> = line.split(',').collect();
        let t = step["t"].as_u64().expect("t");
        assert_eq!(cells[1], t.to_string());
        assert!((cells[0].parse::<f64>().expect("time") - t as f64 * dt).abs() < 1e-9);
        let ee = &step["end_effectors"][0];
        for (axis, cell) in cells[3..6].iter().enumerate() {
            let want = ee["position"][axis].as_f64().expect("position");
            assert!(
                (cell.parse::<f64>().expect("number") - want).abs() < 1e-6,
                "{line}"
            );
        }
        assert_eq!(cells[6], ee["action"].as_str().expect("action"));
        assert_eq!(cells[7], ee["delivery"].as_str().unwrap_or(""));
    }
    assert!(lines.iter().any(|l| l.ends_with(",pick,A")), "{text}");
}

#[test]
fn microlp_solves_the_one_delivery_scene() {
    let out = pickmilp(&["solve", "--preset", "one-delivery", "--solver", "microlp"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("plan on stdout");
    assert_eq!(json["solver"], "microlp");
    assert_eq!(json["verified"], true);
}

#[cfg(feature = "cbc")]
#[test]
fn cbc_solves_the_one_delivery_scene_under_the_papers_settings_and_keeps_stdout_clean() {
    // The plan goes to standard output: CBC's own log (it prints one whatever its log level)
    // must not reach it.
    let out = pickmilp(&[
        "solve",
        "--preset",
        "one-delivery",
        "--plain",
        "--solver",
        "cbc",
        "--settings",
        "paper",
    ]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let plan: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("standard output is the plan alone");
    assert_eq!(plan["solver"], "cbc");
    assert_eq!(plan["status"], "optimal");
    // The settings say what they turned off and what stayed on.
    assert!(
        stderr(&out).contains("-cuts off") && stderr(&out).contains("still on"),
        "{}",
        stderr(&out)
    );
    // The same optimum as HiGHS (to the MIP gap).
    let highs = pickmilp(&["solve", "--preset", "one-delivery", "--plain"]);
    let highs: serde_json::Value = serde_json::from_slice(&highs.stdout).expect("a plan");
    let (a, b) = (
        plan["objective"].as_f64().unwrap_or(f64::NAN),
        highs["objective"].as_f64().unwrap_or(f64::NAN),
    );
    assert!((a - b).abs() <= 1e-4 * b, "cbc {a} vs highs {b}");
}

#[test]
fn invalid_input_exits_2_naming_the_field() {
    let broken = temp("broken.json");
    std::fs::write(
        &broken,
        "{\"format\": \"pickmilp-scene/1\",\n \"name\": 3 }",
    )
    .expect("write");
    let out = pickmilp(&["solve", broken.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("name"), "{}", stderr(&out));

    let text =
        std::fs::read_to_string(repo("crates/pickmilp/scenes/one-delivery.json")).expect("read");
    let negative = temp("negative.json");
    std::fs::write(
        &negative,
        text.replace(
            "\"size\": [0.05, 0.05, 0.05]",
            "\"size\": [0.05, -0.05, 0.05]",
        ),
    )
    .expect("write");
    let out = pickmilp(&["solve", negative.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("deliveries[0].size"),
        "{}",
        stderr(&out)
    );

    let syntax = temp("syntax.json");
    std::fs::write(&syntax, "{\n\n  oops").expect("write");
    let out = pickmilp(&["solve", syntax.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("line 3"), "{}", stderr(&out));

    let out = pickmilp(&["solve", "/no/such/scene.json"]);
    assert_eq!(code(&out), 2);
    let out = pickmilp(&["solve", "--preset", "nope"]);
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("two-deliveries-wall"));
    let out = pickmilp(&["solve", "--preset", "one-delivery", "--time-limit", "-1"]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    let out = pickmilp(&["solve", "--model", "fastest"]);
    assert_eq!(code(&out), 2);
}

#[test]
fn infeasible_exits_3_and_time_limit_exits_4() {
    let out = pickmilp(&["solve", &repo("tests/scenes/swap-without-buffer.json")]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the targets form a cycle (A → B)"),
        "{}",
        stderr(&out)
    );
    // A gap too low for the gripper with its load, whatever the horizon.
    let out = pickmilp(&["solve", &repo("tests/scenes/no-gap.json")]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("no collision-free way to carry \"A\"")
            && stderr(&out).contains("\"wall\""),
        "{}",
        stderr(&out)
    );
    // A horizon shorter than distance over speed allows: the bound is printed; with
    // --printed-hard the checks are skipped and the solver itself proves it.
    let text =
        std::fs::read_to_string(repo("crates/pickmilp/scenes/one-delivery.json")).expect("read");
    let short = temp("short.json");
    std::fs::write(&short, text.replace("\"steps\": 10", "\"steps\": 3")).expect("write");
    let out = pickmilp(&["solve", short.to_str().unwrap_or_default()]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the horizon is too short"),
        "{}",
        stderr(&out)
    );
    let out = pickmilp(&[
        "solve",
        short.to_str().unwrap_or_default(),
        "--printed-hard",
    ]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the solver proved"),
        "{}",
        stderr(&out)
    );
    // Without the constructive start, microlp has no plan for two boxes over a wall after one
    // node (a count: the same on every machine).
    let out = pickmilp(&[
        "solve",
        "--plain",
        "--solver",
        "microlp",
        "--node-limit",
        "1",
    ]);
    assert_eq!(code(&out), 4, "{}", stderr(&out));
    assert!(stderr(&out).contains("node limit of 1"), "{}", stderr(&out));
    // In the fast mode a node limit still ends with a verified plan (microlp's, from the
    // start): exit 0, and the note says it is not proven optimal. (Over the default wall the
    // schedules' bounds prove the start optimal before any solve; the tall wall's do not.)
    let plan = temp("start.json");
    let out = pickmilp(&[
        "solve",
        "--preset",
        "tall-wall",
        "--solver",
        "microlp",
        "--node-limit",
        "1",
        "--out",
        plan.to_str().unwrap_or_default(),
    ]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let written = std::fs::read_to_string(&plan).expect("written");
    assert!(written.contains("\"verified\": true"), "{written}");
    // It says why it is not proven optimal, and never blames a time limit it was not given.
    assert!(
        stderr(&out).contains("not proven optimal") && !stderr(&out).contains("time limit"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_options_exit_2_naming_the_option() {
    for (args, names) in [
        (&["solve", "--time-limit", "-1"][..], "--time-limit"),
        (&["solve", "--mip-gap", "2"][..], "--mip-gap"),
        (
            &["solve", "--printed-hard", "--model", "baseline"][..],
            "--printed-hard",
        ),
        (
            &["bench", "--mip-gap", "-1", "--out", "/nonexistent/x"][..],
            "--mip-gap",
        ),
        (
            &["bench", "--solver", "gurobi", "--out", "/nonexistent/x"][..],
            "gurobi",
        ),
        (
            &["bench", "--models", "fast", "--out", "/nonexistent/x"][..],
            "fast",
        ),
    ] {
        let out = pickmilp(args);
        assert_eq!(code(&out), 2, "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(names), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn an_unverified_plan_exits_5_and_is_not_written() {
    let plan = temp("never.json");
    let out = pickmilp(&[
        "solve",
        &repo("crates/pickmilp/scenes/lift-through.json"),
        "--printed-hard",
        "--out",
        plan.to_str().unwrap_or_default(),
    ]);
    assert_eq!(code(&out), 5, "{}", stderr(&out));
    assert!(stderr(&out).contains("collide"));
    assert!(!plan.exists());
}

#[test]
fn export_writes_lp_and_mps() {
    let scene = repo("crates/pickmilp/scenes/one-delivery.json");
    let out = pickmilp(&["export", &scene, "--model", "baseline", "--format", "lp"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let lp = String::from_utf8_lossy(&out.stdout);
    assert!(
        lp.contains("Minimize") && lp.contains("Binaries") && lp.contains("e24_"),
        "baseline has path rows (24)"
    );
    let out = pickmilp(&["export", &scene, "--model", "hard", "--format", "mps"]);
    assert_eq!(code(&out), 0);
    let mps = String::from_utf8_lossy(&out.stdout);
    assert!(mps.contains("ROWS") && mps.contains("ENDATA") && !mps.contains("e24_"));
}

#[test]
fn counts_and_presets_list() {
    let out = pickmilp(&["counts"]);
    assert_eq!(code(&out), 0);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("(31)") && text.contains("total"));
    let out = pickmilp(&["presets"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("low-shelf"));
}

#[test]
fn plain_is_the_model_as_built_and_why_runs_the_checks_alone() {
    // A horizon shorter than distance over speed allows: the default mode's check says so at
    // once; --plain runs no check, and the solver itself proves it.
    let text =
        std::fs::read_to_string(repo("crates/pickmilp/scenes/one-delivery.json")).expect("read");
    let short = temp("plain-short.json");
    std::fs::write(&short, text.replace("\"steps\": 10", "\"steps\": 3")).expect("write");
    let short = short.to_str().unwrap_or_default();
    let out = pickmilp(&["solve", short, "--plain"]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the solver proved")
            && !stderr(&out).contains("horizon is too short"),
        "{}",
        stderr(&out)
    );
    let out = pickmilp(&["why", short]);
    assert_eq!(code(&out), 3, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the horizon is too short"),
        "{}",
        stderr(&out)
    );
    let out = pickmilp(&["why", "--preset", "one-delivery"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(stderr(&out).contains("no check before the solve proves it infeasible"));
    // A box under a shelf taken from the side: no check calls it impossible, and the Baseline
    // plans it, in the default mode and as built.
    let shelf = repo("tests/scenes/passage-side-grasp-under-shelf.json");
    assert_eq!(code(&pickmilp(&["why", &shelf])), 0);
    for mode in [None, Some("--plain")] {
        let mut args = vec!["solve", shelf.as_str(), "--model", "baseline"];
        args.extend(mode);
        let out = pickmilp(&args);
        assert_eq!(code(&out), 0, "{mode:?}: {}", stderr(&out));
    }
}

#[test]
fn the_published_schemas_are_the_ones_the_types_generate() {
    for (format, file) in [
        ("scene", "docs/schemas/pickmilp-scene-1.schema.json"),
        ("plan", "docs/schemas/pickmilp-plan-1.schema.json"),
    ] {
        let out = pickmilp(&["schema", format]);
        assert_eq!(code(&out), 0, "{}", stderr(&out));
        let published = std::fs::read_to_string(repo(file)).expect("published schema");
        assert!(
            String::from_utf8_lossy(&out.stdout) == published,
            "{file} is stale; regenerate it with `pickmilp schema {format} > {file}`"
        );
    }
}

#[test]
fn the_readmes_rust_example_is_the_one_the_crate_tests() {
    // The crate README's example is a doctest of the core (`lib.rs`, `ReadmeExample`); the
    // repository's README must show the same lines, so that what a newcomer copies is tested.
    let block = |path: &str| -> String {
        let text = std::fs::read_to_string(repo(path)).expect("readme");
        let start = text.find("```rust\n").expect("a rust example") + "```rust\n".len();
        let end = start + text[start..].find("```").expect("its end");
        text[start..end].to_string()
    };
    assert_eq!(block("README.md"), block("crates/pickmilp/README.md"));
}

#[test]
fn an_option_the_backend_would_not_honour_is_refused() {
    // microlp solves on one thread (its capabilities say so): --threads 2 is refused, not run
    // on one thread while the plan's report says two.
    let scene = repo("crates/pickmilp/scenes/one-delivery.json");
    let out = pickmilp(&["solve", &scene, "--solver", "microlp", "--threads", "2"]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("--threads 2: microlp solves on one thread"),
        "{}",
        stderr(&out)
    );
    let dir = temp("threads-bench");
    let out = pickmilp(&[
        "bench",
        "--deliveries",
        "1",
        "--instances",
        "1",
        "--solver",
        "microlp",
        "--threads",
        "2",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    assert!(stderr(&out).contains("--threads 2"), "{}", stderr(&out));
}
