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
    let output = pickmilp(&args);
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
        "binaries",
        "binaries_presolved",
        "constraints",
        "nodes",
        "lp_iterations",
        "mip_gap",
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
