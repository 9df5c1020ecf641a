//! A tiny `pickmilp bench` run: the CSV has every column and one row per instance and model,
//! the figures are valid SVG with the expected series, the summary names every model, and a
//! rerun resumes instead of solving again.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pickmilp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pickmilp"))
        .args(args)
        .output()
        .expect("runs pickmilp")
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pickmilp-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn bench(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "bench",
        "--deliveries",
        "1",
        "--instances",
        "2",
        "--time-limit",
        "30",
        "--out",
        out.to_str().unwrap_or_default(),
    ];
    args.extend_from_slice(extra);
    succeeds(&args)
}

/// `pickmilp ARGS`, which must exit 0.
fn succeeds(args: &[&str]) -> Output {
    let output = pickmilp(args);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("csv written");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect(),
    )
}

fn svg_texts(path: &Path) -> Vec<String> {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|_| panic!("{} written", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not valid XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect()
}

#[test]
fn tiny_run_writes_the_whole_report_and_resumes() {
    let out = out_dir("tiny");
    bench(
        &out,
        &["--steps-per-delivery", "8", "--variants", "fixed,printed"],
    );
    results_have_every_column_and_metric(&out);
    let summary = summary_and_figures_are_whole(&out);
    bench_report_writes_it_again(&out, &summary);

    // Rerunning the same command solves nothing again.
    let again = bench(
        &out,
        &["--steps-per-delivery", "8", "--variants", "fixed,printed"],
    );
    assert!(String::from_utf8_lossy(&again.stderr).contains("resuming: 10 solves"));
    assert_eq!(csv(&out.join("results.csv")).1.len(), 10);
    // Drop the last row, as if interrupted: only that solve runs again.
    let text = std::fs::read_to_string(out.join("results.csv")).expect("read");
    let kept: Vec<&str> = text.lines().collect();
    std::fs::write(
        out.join("results.csv"),
        kept[..kept.len() - 1].join("\n") + "\n",
    )
    .expect("write");
    let again = bench(
        &out,
        &["--steps-per-delivery", "8", "--variants", "fixed,printed"],
    );
    assert!(String::from_utf8_lossy(&again.stderr).contains("resuming: 9 solves"));
    let (_, rows_after) = csv(&out.join("results.csv"));
    assert_eq!(rows_after.len(), 10);
    std::fs::remove_dir_all(&out).ok();
}

/// The tiny run's `results.csv` and `progress.csv`: every column, a row per instance and model,
/// the paper's metrics consistent with each other.
fn results_have_every_column_and_metric(out: &Path) {
    let (header, rows) = csv(&out.join("results.csv"));
    for column in [
        "instance",
        "deliveries",
        "steps",
        "model",
        "solver",
        "status",
        "seconds",
        "first_plan_seconds",
        "last_plan_seconds",
        "last_plan_nodes",
        "binaries",
        "binaries_presolved",
        "constraints",
        "nodes",
        "lp_iterations",
        "mip_gap",
        "root_lp_bound",
        "objective",
        "j_time",
        "j_dist",
        "j_route",
        "verified",
    ] {
        assert!(
            header.iter().any(|h| h == column),
            "results.csv lacks {column}"
        );
    }
    // 2 instances x (baseline + hard + hard-soft, the last two in both variants).
    assert_eq!(rows.len(), 2 * 5);
    let col = |name: &str| header.iter().position(|h| h == name).expect("column");
    let mut labels: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| {
            (
                r[col("instance")].clone(),
                r[col("model")].clone(),
                r[col("variant")].clone(),
            )
        })
        .collect();
    labels.sort();
    labels.dedup();
    assert_eq!(labels.len(), 10, "one row per instance and model");
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert!(
        std::fs::read_dir(out.join("instances"))
            .expect("instances")
            .count()
            == 2
    );
    let (p_header, progress) = csv(&out.join("progress.csv"));
    assert_eq!(p_header[5], "seconds");
    assert!(!progress.is_empty());
    // The paper's metrics: every model as built has its LP relaxation's bound, at or below
    // its proven optimum; the time of the final plan is within the solve.
    let num = |r: &Vec<String>, name: &str| r[col(name)].parse::<f64>().ok();
    for r in &rows {
        let bound = num(r, "root_lp_bound").expect("a root bound for every model as built");
        if r[col("status")] == "optimal" {
            let optimum = num(r, "objective").expect("objective");
            assert!(
                bound <= optimum + 1e-6,
                "LP bound {bound} above optimum {optimum}"
            );
        }
        if let Some(last) = num(r, "last_plan_seconds") {
            assert!(last <= num(r, "seconds").expect("seconds") + 1e-9);
        }
    }
}

/// The tiny run's `summary.md` and figures: every model, whole tables, titled figures with
/// every series, the paired statistics; the summary's text.
fn summary_and_figures_are_whole(out: &Path) -> String {
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary");
    for model in [
        "baseline",
        "hard",
        "hard (printed)",
        "hard-soft",
        "hard-soft (printed)",
    ] {
        assert!(
            summary.contains(&format!("| {model} |")),
            "summary lacks {model}"
        );
    }
    assert!(summary.contains("Machine:") && summary.contains("HiGHS"));
    assert!(summary.contains("- Settings: HiGHS") && summary.contains("its defaults"));
    assert!(summary.contains("Paired against the Baseline"), "{summary}");
    // Every table's rows have as many cells as its header.
    let mut cells_of_header = None;
    for line in summary.lines() {
        if !line.starts_with('|') {
            cells_of_header = None;
            continue;
        }
        let cells = line.matches('|').count();
        match cells_of_header {
            None => cells_of_header = Some(cells),
            Some(n) => assert_eq!(cells, n, "a row with another number of cells: {line}"),
        }
    }
    assert!(
        summary.contains("Tightness of each model as built"),
        "{summary}"
    );
    for figure in [
        "time-boxplot-d1",
        "time-histogram-d1",
        "gap-d1",
        "binaries-d1",
        "iterations-d1",
    ] {
        let texts = svg_texts(&out.join("figures").join(format!("{figure}.svg")));
        assert!(
            texts.iter().any(|t| t.contains("1 delivery")),
            "{figure} has no title: {texts:?}"
        );
        assert!(
            texts.iter().any(|t| t == "hard-soft (printed)"),
            "{figure} lacks a series: {texts:?}"
        );
    }

    // The main figure: each model's median time against the Baseline (the paper claims
    // nothing for one delivery, so only this run's bars).
    let texts = svg_texts(&out.join("figures/time-vs-paper.svg"));
    for wanted in ["this run (HiGHS", "1: hard", "1: hard-soft (printed)"] {
        assert!(
            texts.iter().any(|t| t.starts_with(wanted)),
            "{wanted}: {texts:?}"
        );
    }
    assert!(summary.contains("figures/time-vs-paper.svg"));
    // The paired statistics and the tightness figure.
    assert!(summary.contains(
        "| model | quantity | median change [99 % CI] | Wilcoxon p | pairs proven | censored |"
    ));
    let texts = svg_texts(&out.join("figures/root-gap-d1.svg"));
    assert!(texts.iter().any(|t| t.contains("root gap")), "{texts:?}");
    // The command names the program by its path in the repository.
    assert!(summary.contains("Command: `target/"), "{summary}");

    summary
}

/// `bench report` writes the tiny run's report again, an older run's without the quantities it
/// did not measure, and refuses a directory that is no run.
fn bench_report_writes_it_again(out: &Path, summary: &str) {
    // `bench report` writes the same report again from the rows.
    let figures_before = files_in(&out.join("figures"));
    std::fs::remove_file(out.join("summary.md")).expect("remove");
    std::fs::remove_dir_all(out.join("figures")).expect("remove");
    succeeds(&["bench", "report", out.to_str().expect("utf-8")]);
    assert_eq!(
        std::fs::read_to_string(out.join("summary.md")).expect("summary"),
        summary
    );
    assert_eq!(files_in(&out.join("figures")), figures_before);
    // An older run's rows, without the columns added since, are reported too, without the
    // quantities it did not measure.
    let older = out_dir("tiny-older");
    copy_dir(out, &older);
    let (header, rows) = csv(&older.join("results.csv"));
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| {
            !["last_plan_seconds", "last_plan_nodes", "root_lp_bound"].contains(&header[i].as_str())
        })
        .collect();
    let line = |cells: &[String]| {
        keep.iter()
            .map(|&i| cells[i].as_str())
            .collect::<Vec<_>>()
            .join(",")
    };
    let text: String = std::iter::once(line(&header))
        .chain(rows.iter().map(|r| line(r)))
        .map(|l| l + "\n")
        .collect();
    std::fs::write(older.join("results.csv"), text).expect("write");
    succeeds(&["bench", "report", older.to_str().expect("utf-8")]);
    let older_summary = std::fs::read_to_string(older.join("summary.md")).expect("summary");
    assert!(
        older_summary.contains("| time to proof |"),
        "{older_summary}"
    );
    assert!(
        !older_summary.contains("time to its final plan"),
        "{older_summary}"
    );
    assert!(!older_summary.contains("root-gap-d1"), "{older_summary}");
    std::fs::remove_dir_all(&older).ok();
    // A directory that is no run is refused, with its reason.
    let empty = out_dir("tiny-empty");
    std::fs::create_dir_all(&empty).expect("mkdir");
    let refused = pickmilp(&["bench", "report", empty.to_str().expect("utf-8")]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("no settings.json"));
}

#[cfg(feature = "cbc")]
#[test]
fn cbc_under_the_papers_settings_runs_the_bench_and_says_what_it_set() {
    let out = out_dir("cbc-paper");
    bench(
        &out,
        &[
            "--steps-per-delivery",
            "8",
            "--models",
            "baseline,hard",
            "--solver",
            "cbc",
            "--settings",
            "paper",
        ],
    );
    let (header, rows) = csv(&out.join("results.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).expect("column");
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r[col("solver")] == "cbc"));
    assert!(rows.iter().all(|r| r[col("verified")] == "true"));
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary");
    assert!(
        summary.contains("- Settings: CBC") && summary.contains("-cuts off"),
        "{summary}"
    );
    let settings = std::fs::read_to_string(out.join("settings.json")).expect("settings");
    assert!(settings.contains("\"settings\": \"paper\""), "{settings}");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_large_table_gets_its_plan_and_the_anytime_table_and_figure() {
    // Thirteen deliveries are past the whole model: the window-by-window planner's first plan
    // comes whatever the limit, its progress carries the bound, and the report reads it.
    let out = out_dir("table");
    let args = [
        "bench",
        "--family",
        "table",
        "--deliveries",
        "13",
        "--instances",
        "1",
        "--models",
        "hard",
        "--variants",
        "tight",
        "--time-limit",
        "1",
        "--out",
        out.to_str().unwrap_or_default(),
    ];
    succeeds(&args);
    let (header, rows) = csv(&out.join("results.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][col("instance")], "table-g1-d13-i000");
    assert_eq!(rows[0][col("verified")], "true");
    let gap: f64 = rows[0][col("mip_gap")]
        .parse()
        .expect("a gap against the bound");
    assert!((0.0..1.0).contains(&gap), "{gap}");
    let (_, progress) = csv(&out.join("progress.csv"));
    assert!(
        progress
            .iter()
            .all(|p| p.last().is_some_and(|b| !b.is_empty())),
        "every report has the bound"
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary");
    assert!(
        summary.contains("large tables")
            && summary.contains("| table-g1-d13-i000 hard | feasible |"),
        "{summary}"
    );
    let texts = svg_texts(&out.join("figures/anytime-13.svg"));
    assert!(
        texts
            .iter()
            .any(|t| t.contains("incumbent and lower bound")),
        "{texts:?}"
    );
    // Too many for a table, and too many grippers, are refused by name.
    for (flag, value, says) in [
        ("--deliveries", "65", "--deliveries"),
        ("--grippers", "5", "--grippers"),
    ] {
        let mut bad = args.to_vec();
        let at = bad
            .iter()
            .position(|a| *a == flag)
            .map_or(bad.len(), |k| k + 1);
        if at < bad.len() {
            bad[at] = value;
        } else {
            bad.extend([flag, value]);
        }
        let output = pickmilp(&bad);
        assert_eq!(output.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&output.stderr).contains(says));
    }
}

#[test]
fn a_sweep_draws_the_sensitivity_figures() {
    let out = out_dir("sweep");
    bench(
        &out,
        &["--sweep-steps", "6:10:4", "--models", "baseline,hard"],
    );
    let (_, rows) = csv(&out.join("results.csv"));
    assert_eq!(rows.len(), 2 * 2 * 2, "instances x steps x models");
    for figure in ["sweep-time-d1", "sweep-jtime-d1"] {
        let texts = svg_texts(&out.join("figures").join(format!("{figure}.svg")));
        assert!(
            texts.iter().any(|t| t == "baseline") && texts.iter().any(|t| t == "hard"),
            "{figure}: {texts:?}"
        );
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn bad_bench_arguments_are_refused() {
    let out = out_dir("bad");
    let o = pickmilp(&[
        "bench",
        "--models",
        "fastest",
        "--out",
        out.to_str().unwrap_or_default(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fastest"));
    let o = pickmilp(&[
        "bench",
        "--sweep-steps",
        "9:3:1",
        "--out",
        out.to_str().unwrap_or_default(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists(), "nothing is written for bad arguments");
}

/// The bench options of the shard tests: 3 instances × 2 models × 2 variants, a second each.
const SHARD_RUN: &[&str] = &[
    "--deliveries",
    "1",
    "--instances",
    "3",
    "--models",
    "baseline,hard",
    "--variants",
    "fixed,tight",
    "--steps-per-delivery",
    "8",
    "--time-limit",
    "30",
];

/// Asserts that a command exited 0, showing its errors otherwise.
fn succeeded(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn scripts() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts")
}

/// The rows of a `results.csv` without the columns that measure time.
fn rows_without_timing(path: &Path) -> Vec<Vec<String>> {
    let (header, rows) = csv(path);
    let timing: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| {
            ["seconds", "first_plan_seconds", "last_plan_seconds"].contains(&h.as_str())
        })
        .map(|(i, _)| i)
        .collect();
    assert_eq!(timing.len(), 3, "{header:?}");
    rows.into_iter()
        .map(|r| {
            r.into_iter()
                .enumerate()
                .filter(|(i, _)| !timing.contains(i))
                .map(|(_, c)| c)
                .collect()
        })
        .collect()
}

fn files_in(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let e = e.expect("entry");
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read_to_string(e.path()).expect("read"),
            )
        })
        .collect();
    files.sort();
    files
}

fn script(name: &str, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new("bash");
    command
        .arg(scripts().join(name))
        .args(args)
        .env("PICKMILP", env!("CARGO_BIN_EXE_pickmilp"));
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("runs bash")
}

#[test]
fn the_gnu_parallel_recipe_merged_equals_a_single_run_and_the_slurm_script_runs_one_shard() {
    assert!(
        Command::new("parallel")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success()),
        "GNU parallel is missing: `cargo xtask setup` installs it (apt-get install parallel)"
    );
    for name in ["parallel-bench.sh", "slurm-bench.sh"] {
        let o = Command::new("bash")
            .arg("-n")
            .arg(scripts().join(name))
            .output()
            .expect("bash");
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let out = out_dir("shards");
    let out_s = out.to_str().unwrap_or_default();
    let mut args = vec!["2", out_s];
    args.extend_from_slice(SHARD_RUN);
    let o = script("parallel-bench.sh", &args, &[("PARALLEL_ARGS", "--jobs 2")]);
    succeeded(&o);
    let single = out.join("single");
    let mut args = SHARD_RUN.to_vec();
    args.extend(["--out", single.to_str().unwrap_or_default()]);
    let o = pickmilp(&[&["bench"], args.as_slice()].concat());
    succeeded(&o);

    let merged = out.join("merged");
    let expected = rows_without_timing(&single.join("results.csv"));
    assert_eq!(expected.len(), 3 * 2 * 2);
    for k in 0..2 {
        let n = csv(&out.join(format!("shard-{k}/results.csv"))).1.len();
        assert!(n > 0 && n < expected.len(), "shard {k} has {n} solves");
    }
    assert_eq!(
        rows_without_timing(&merged.join("results.csv")),
        expected,
        "the merged rows, in the single run's order, equal the single run's but for the times"
    );
    assert_eq!(
        files_in(&merged.join("instances")),
        files_in(&single.join("instances"))
    );
    let names = |dir: &Path| -> Vec<String> { files_in(dir).into_iter().map(|(n, _)| n).collect() };
    assert_eq!(
        names(&merged.join("figures")),
        names(&single.join("figures"))
    );
    let summary = std::fs::read_to_string(merged.join("summary.md")).expect("summary");
    assert!(summary.contains("Run as 2 shards"), "{summary}");
    assert!(summary.contains("| hard (tight) |"), "{summary}");

    // The Slurm script, as array task 1 of 2: the same solves as the recipe's shard 1.
    let slurm = out.join("slurm");
    let mut args = vec![slurm.to_str().unwrap_or_default()];
    args.extend_from_slice(SHARD_RUN);
    let o = script(
        "slurm-bench.sh",
        &args,
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ],
    );
    succeeded(&o);
    assert_eq!(
        rows_without_timing(&slurm.join("shard-1/results.csv")),
        rows_without_timing(&out.join("shard-1/results.csv"))
    );
    let o = script(
        "slurm-bench.sh",
        &args,
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside an array of 2"));

    merge_refuses_what_is_not_one_whole_run(&out, &single);
    std::fs::remove_dir_all(&out).ok();
}

/// What `bench merge` refuses of the recipe's shards in `out`, each with its reason: a shard
/// missing or given twice, a single run's directory, a solve lost or copied into the wrong
/// shard, shards of other settings; and a shard directory is not resumed as another shard.
fn merge_refuses_what_is_not_one_whole_run(out: &Path, single: &Path) {
    // What the merge refuses, each with its reason.
    let shard = |k: usize| out.join(format!("shard-{k}"));
    let merge = |to: &str, dirs: &[PathBuf]| -> String {
        let to = out.join(to);
        let mut a = vec![
            "bench".to_string(),
            "merge".into(),
            to.display().to_string(),
        ];
        a.extend(dirs.iter().map(|d| d.display().to_string()));
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = pickmilp(&refs);
        assert_eq!(o.status.code(), Some(2), "{a:?} should be refused");
        assert!(!to.join("results.csv").exists());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    assert!(merge("m1", &[shard(0)]).contains("shard 1/2 is missing"));
    assert!(merge("m2", &[shard(0), shard(0)]).contains("given twice"));
    assert!(merge("m3", &[shard(0), single.to_path_buf()]).contains("not a shard"));
    // A shard with one solve lost, and one with a solve copied from the other shard.
    let lost = out.join("lost");
    copy_dir(&shard(1), &lost);
    let text = std::fs::read_to_string(lost.join("results.csv")).expect("read");
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(
        lost.join("results.csv"),
        lines[..lines.len() - 1].join("\n") + "\n",
    )
    .expect("write");
    assert!(merge("m4", &[shard(0), lost.clone()]).contains("1 of 12 solves are missing"));
    let text0 = std::fs::read_to_string(shard(0).join("results.csv")).expect("read");
    std::fs::write(
        lost.join("results.csv"),
        text + text0.lines().nth(1).expect("a row") + "\n",
    )
    .expect("write");
    assert!(merge("m5", &[shard(0), lost]).contains("belongs to shard 0/2"));
    // Shards of other settings.
    let other = out.join("other");
    let mut args = SHARD_RUN.to_vec();
    args.extend([
        "--seed",
        "2",
        "--shard",
        "1/2",
        "--out",
        other.to_str().unwrap_or_default(),
    ]);
    let o = pickmilp(&[&["bench"], args.as_slice()].concat());
    succeeded(&o);
    assert!(merge("m6", &[shard(0), other]).contains("different settings (seed: 1 → 2)"));
    // A shard directory is not resumed with another shard or other settings.
    let shard_1 = shard(1);
    let mut args = SHARD_RUN.to_vec();
    args.extend([
        "--shard",
        "0/2",
        "--out",
        shard_1.to_str().unwrap_or_default(),
    ]);
    let o = pickmilp(&[&["bench"], args.as_slice()].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("was run with --shard 1/2"));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for entry in std::fs::read_dir(from).expect("list") {
        let entry = entry.expect("entry");
        let target = to.join(entry.file_name());
        if entry.file_type().expect("type").is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).expect("copy");
        }
    }
}
