//! `summary.md` and the figures: the machine, the settings, per number of deliveries and model
//! the medians and quartiles, and the reductions against Baseline beside the paper's.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;

use super::figures::{self, Series};
use super::rows::{label, Key, ProgressRow, ResultRow};
use super::stats::{mean, median, quantile, relative_gap, GapTrace};
use super::Settings;

/// The paper's reported reductions against Baseline (Sec. V-B), in percent:
/// (deliveries, model, binaries, time, LP iterations).
const PAPER_REDUCTIONS: &[PaperReduction] = &[
    PaperReduction {
        deliveries: 2,
        model: "hard",
        binaries: Some(-50.0),
        time: Some(-23.0),
        iterations: Some(-31.0),
    },
    PaperReduction {
        deliveries: 2,
        model: "hard-soft",
        binaries: Some(-50.0),
        time: Some(-23.0),
        iterations: Some(-31.0),
    },
    PaperReduction {
        deliveries: 3,
        model: "hard",
        binaries: None,
        time: Some(-38.0),
        iterations: Some(-25.0),
    },
    PaperReduction {
        deliveries: 3,
        model: "hard-soft",
        binaries: None,
        time: Some(-46.0),
        iterations: Some(-30.0),
    },
];

/// One reduction the paper reports against its Baseline, in percent (None: not reported).
struct PaperReduction {
    deliveries: usize,
    model: &'static str,
    binaries: Option<f64>,
    time: Option<f64>,
    iterations: Option<f64>,
}

/// How far (percentage points) our reduction may be from the paper's and still agree.
const AGREEMENT_PP: f64 = 15.0;

fn deliveries_name(d: usize) -> String {
    if d == 1 {
        "1 delivery".into()
    } else {
        format!("{d} deliveries")
    }
}

fn variant_rank(variant: &str) -> usize {
    ["fixed", "tight", "lex", "printed"]
        .iter()
        .position(|v| *v == variant)
        .unwrap_or(9)
}

fn model_rank(model: &str) -> usize {
    ["baseline", "hard", "hard-soft"]
        .iter()
        .position(|m| *m == model)
        .unwrap_or(9)
}

/// The labels present, in model order then fixed before printed.
fn labels(rows: &[&ResultRow]) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = rows
        .iter()
        .map(|r| (r.key.model.clone(), r.key.variant.clone()))
        .collect();
    v.sort_by_key(|(m, var)| (model_rank(m), variant_rank(var)));
    v.dedup();
    v
}

/// This machine: its CPU, logical cores and system.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "{cpu}, {cores} logical cores, {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".into(), |x| format!("{x:.digits$}"))
}

fn pct(ours: Option<f64>, base: Option<f64>) -> Option<f64> {
    match (ours, base) {
        (Some(o), Some(b)) if b > 0.0 => Some(100.0 * (o / b - 1.0)),
        _ => None,
    }
}

fn agreement(ours: Option<f64>, paper: Option<f64>) -> &'static str {
    match (ours, paper) {
        (Some(o), Some(p)) if (o - p).abs() <= AGREEMENT_PP => "yes",
        (Some(o), Some(p)) if o.signum() == p.signum() => "same direction",
        (Some(_), Some(_)) => "no",
        _ => "–",
    }
}

fn traces(rows: &[&ResultRow], progress: &BTreeMap<Key, Vec<&ProgressRow>>) -> Vec<GapTrace> {
    rows.iter()
        .map(|r| {
            let points = progress
                .get(&r.key)
                .map(|ps| {
                    ps.iter()
                        .map(|p| (p.seconds, relative_gap(p.primal_bound, p.dual_bound)))
                        .collect()
                })
                .unwrap_or_default();
            let final_gap = if r.status == "optimal" {
                0.0
            } else {
                r.mip_gap.map_or(1.0, |g| g.min(1.0))
            };
            GapTrace {
                points,
                end_seconds: r.seconds,
                final_gap,
            }
        })
        .collect()
}

/// The rows of one number of deliveries, and of its most common horizon (the main figures').
struct Group<'a> {
    /// The number of deliveries.
    deliveries: usize,
    /// Every row of this number of deliveries (all horizons, for the sweep).
    rows: Vec<&'a ResultRow>,
    /// Rows per horizon.
    counts: BTreeMap<u64, usize>,
    /// The most common horizon.
    main_steps: u64,
    /// The (model, variant) pairs of the main horizon, in the table's order.
    labs: Vec<(String, String)>,
    /// The main horizon's rows per label.
    per_label: BTreeMap<String, Vec<&'a ResultRow>>,
    /// The main horizon's rows.
    main: Vec<&'a ResultRow>,
}

/// Writes `summary.md` and `figures/*.svg` for every row of the run: the settings, then per
/// number of deliveries the results table, the reductions against Baseline and the figures.
pub fn write_report(
    out: &Path,
    settings: &Settings,
    rows: &[ResultRow],
    progress: &[ProgressRow],
) -> anyhow::Result<()> {
    let fig_dir = out.join("figures");
    std::fs::create_dir_all(&fig_dir)?;
    let mut by_key: BTreeMap<Key, Vec<&ProgressRow>> = BTreeMap::new();
    for p in progress {
        by_key.entry(p.key.clone()).or_default().push(p);
    }
    let mut md = String::new();
    write_settings(&mut md, settings);
    if let Some(family) = settings.family {
        write_buffer_needs(&mut md, family, settings.seed, rows);
    }
    let mut deliveries: Vec<usize> = rows.iter().map(|r| r.deliveries).collect();
    deliveries.sort_unstable();
    deliveries.dedup();
    let mut versus = Vec::new();
    for &d in &deliveries {
        let group = group_of(rows, d);
        write_results_table(&mut md, &group);
        if group.per_label.contains_key("baseline") {
            versus.extend(write_reductions(&mut md, &group));
        }
        super::paired::write_paired(&mut md, &group.labs, &group.per_label);
        if settings.table {
            write_anytime_table(&mut md, &group, &by_key);
            write_anytime_figure(&mut md, &fig_dir, &group, &by_key, settings.time_limit)?;
        }
        write_figures(&mut md, &fig_dir, &group, &by_key)?;
        if settings.sweep && group.counts.len() > 1 {
            write_sweep(&mut md, &fig_dir, &group)?;
        }
        md.push('\n');
    }
    if !versus.is_empty() {
        let file = "time-vs-paper.svg";
        figures::versus_paper(
            &fig_dir.join(file),
            "median time against the Baseline: this run and the paper's claims",
            &settings.solver,
            &versus,
        )
        .map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        let _ = writeln!(md, "Main figure: [the median time of each model against the Baseline, beside the paper's claimed reductions](figures/{file}) (a bar is missing where the paper claims nothing, or where fewer than half of either side's solves were optimal).\n");
    }
    std::fs::write(out.join("summary.md"), md).context("cannot write summary.md")?;
    Ok(())
}

/// The moments of a solve at which the anytime table reads its plan (s).
const ANYTIME_SECS: [f64; 3] = [1.0, 10.0, 60.0];

/// The large tables' anytime table: per solve, when its first verified plan came, the best
/// objective at 1, 10 and 60 s (from its progress; the final one once it has ended), the lower
/// bound and the final gap between them.
fn write_anytime_table(
    md: &mut String,
    group: &Group<'_>,
    by_key: &BTreeMap<Key, Vec<&ProgressRow>>,
) {
    let _ = writeln!(md, "\nAnytime ({} deliveries): the best verified plan's objective at each moment, the lower bound, and how far apart they ended.
", group.deliveries);
    let _ = writeln!(
        md,
        "| solve | status | first plan (s) | at 1 s | at 10 s | at 60 s | bound | final gap |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for r in &group.main {
        let points = by_key.get(&r.key).map_or(&[][..], Vec::as_slice);
        let at = |t: f64| {
            if t >= r.seconds {
                return r.objective;
            }
            points
                .iter()
                .filter(|p| p.seconds <= t)
                .filter_map(|p| p.primal_bound)
                .fold(None, |best: Option<f64>, v| {
                    Some(best.map_or(v, |b| b.min(v)))
                })
        };
        let bound = points
            .iter()
            .filter_map(|p| p.dual_bound)
            .fold(None, |best: Option<f64>, v| {
                Some(best.map_or(v, |b| b.max(v)))
            });
        let [one, ten, sixty] = ANYTIME_SECS.map(|t| fmt(at(t), 6));
        let _ = writeln!(
            md,
            "| {} {} | {} | {} | {one} | {ten} | {sixty} | {} | {} |",
            r.key.instance,
            r.key.model,
            r.status,
            fmt(r.first_plan_seconds, 2),
            fmt(bound, 6),
            r.mip_gap
                .map_or("–".to_owned(), |g| format!("{:.1} %", 100.0 * g)),
        );
    }
    md.push('\n');
}

/// The large tables' anytime figure of one number of deliveries: each solve's incumbent and
/// bound against time, log axis.
fn write_anytime_figure(
    md: &mut String,
    fig_dir: &Path,
    group: &Group<'_>,
    by_key: &BTreeMap<Key, Vec<&ProgressRow>>,
    horizon_secs: f64,
) -> anyhow::Result<()> {
    let labels: Vec<String> = group
        .main
        .iter()
        .map(|r| format!("{} {}", r.key.instance, r.key.model))
        .collect();
    let curves: Vec<figures::Anytime<'_>> = group
        .main
        .iter()
        .zip(&labels)
        .map(|(r, label)| {
            let points = by_key.get(&r.key).map_or(&[][..], Vec::as_slice);
            figures::Anytime {
                label,
                incumbent: points
                    .iter()
                    .filter_map(|p| Some((p.seconds, p.primal_bound?)))
                    .collect(),
                bound: points
                    .iter()
                    .filter_map(|p| Some((p.seconds, p.dual_bound?)))
                    .collect(),
            }
        })
        .collect();
    let file = format!("anytime-{}.svg", group.deliveries);
    figures::anytime(
        &fig_dir.join(&file),
        &format!(
            "{}: incumbent and lower bound over time",
            deliveries_name(group.deliveries)
        ),
        &curves,
        horizon_secs,
    )
    .map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    let _ = writeln!(md, "Figure: [the incumbent (thick) and the lower bound (thin) of each solve over time, log axis](figures/{file}).\n");
    Ok(())
}

/// The report's head: the command, the machine and the settings.
fn write_settings(md: &mut String, settings: &Settings) {
    let _ = writeln!(md, "# PickMILP evaluation\n");
    let _ = writeln!(md, "Command: `{}`\n", settings.command);
    if let Some(shards) = settings.shards {
        let _ = writeln!(md, "Run as {shards} shards (`--shard K/{shards}`), joined by `pickmilp bench merge`; shards that ran at the same time on one machine contend for its cores as `--jobs` does.\n");
    }
    let _ = writeln!(md, "- Machine: {}", settings.machine);
    let _ = writeln!(
        md,
        "- Solver: {}, {} thread(s) per solve, time limit {} s, relative MIP gap {}",
        settings.solver, settings.threads, settings.time_limit, settings.mip_gap
    );
    let _ = writeln!(md, "- Settings: {}", settings.settings_note);
    if let Some(family) = settings.family {
        let _ = writeln!(md, "- Instances: seed {}; the rearrangement family `{}` ({} deliveries of 5 cm on the open table, x ∈ [0.1, 0.7], |y| ≤ 0.2 m, at least 2 cm apart, one buffer zone of 8 × 8 cm drawn the same way); the gripper and workspace of the default scene; dt 0.5 s, speed bound (0.40, 0.20, 0.20) m/s, α = 1, at most 2 grasps per delivery", settings.seed, family.name(), family.deliveries());
    } else if settings.table {
        let _ = writeln!(md, "- Instances: seed {}; large tables (`--family table`): {} gripper(s), boxes of 4 cm (3 cm past 45) on a jittered grid, starts x ∈ [0.05, 0.32], targets x ∈ [0.48, 0.75], |y| ≤ 0.24 m, at least 1 cm apart; the wall and workspace of the default scene; dt 0.5 s, speed bound (0.40, 0.20, 0.20) m/s, α = 1. Scenes too large for one MILP are planned window by window (the objective then is J_time + J_dist, J_route left out)", settings.seed, settings.grippers);
    } else {
        let _ = writeln!(md, "- Instances: seed {}; starts x ∈ [0.05, 0.30], targets x ∈ [0.50, 0.75], |y| ≤ 0.20 m, boxes 5 cm at least 1 cm apart; {}, wall and workspace of the default scene; dt 0.5 s, speed bound (0.40, 0.20, 0.20) m/s, α = 1", settings.seed, if settings.grippers == 2 { "two grippers, at (0.2, 0.15, 0.3) and (0.6, −0.15, 0.3), each like the default scene's" } else { "the gripper" });
    }
    let _ = writeln!(md, "- Variants: `fixed` is this project's default model (pick/place gap closed, J_route scaled below J_time); `(printed)` is the Hard models' own equations (31)–(33) as printed: links at carry steps only, as equalities, J_route weight 1 (the Baseline has none of its own, and runs as `fixed`); `(tight)` is `fixed` with the fast exact mode (bounds from distances and speeds, a constructive MIP start, the horizon cut to its completion); `(lex)` is `tight` solved lexicographically (earliest completion first). Both keep the optimum.");
    if settings.jobs > 1 {
        let _ = writeln!(md, "\n> **Warning:** {} solves ran at once on {} cores: the timings are contended and not comparable with one-at-a-time runs.", settings.jobs, std::thread::available_parallelism().map_or(0, |n| n.get()));
    }
    let _ = writeln!(md, "\nTime is the wall-clock time of the solve; a solve that hit the limit counts at its time, and a time reduction is left out (–) where fewer than half of the solves of either side were optimal. Binaries after presolve are HiGHS's count (– for other backends). Every plan was checked by the independent verifier.\n");
}

/// How many of the family's instances need their buffer zone: without it the cheap checks
/// (`why::explain`) prove a cycle of targets. The scenes are drawn again from the seed.
fn write_buffer_needs(
    md: &mut String,
    family: pickmilp_harness::rearrangement::Family,
    seed: u64,
    rows: &[ResultRow],
) {
    let mut instances: BTreeMap<(String, u64), ()> = BTreeMap::new();
    for r in rows {
        instances.insert((r.key.instance.clone(), r.key.steps), ());
    }
    let mut needing = 0;
    for (name, steps) in instances.keys() {
        let Some(index) = name
            .rsplit_once("-i")
            .and_then(|(_, i)| i.parse::<usize>().ok())
        else {
            continue;
        };
        let instance_seed =
            pickmilp::scene::instances::instance_seed(seed, family.deliveries(), index);
        let mut scene = pickmilp_harness::rearrangement::generate(family, instance_seed, *steps);
        scene.buffers.clear();
        let cycle = pickmilp::why::explain::explain(&scene).iter().any(|r| {
            matches!(
                r.kind,
                pickmilp::why::explain::ReasonKind::TargetCycle { .. }
            )
        });
        needing += usize::from(cycle);
    }
    let _ = writeln!(
        md,
        "- Buffer zone needed: {needing} of {} instances (without the zone the checks before the solve prove a cycle of targets); the others can do without it in the right order.",
        instances.len()
    );
}

/// The rows of `d` deliveries.
fn group_of(rows: &[ResultRow], d: usize) -> Group<'_> {
    let rows_d: Vec<&ResultRow> = rows.iter().filter(|r| r.deliveries == d).collect();
    // The main figures use the most common horizon of this number of deliveries.
    let mut counts: BTreeMap<u64, usize> = BTreeMap::new();
    for r in &rows_d {
        *counts.entry(r.key.steps).or_default() += 1;
    }
    let main_steps = counts
        .iter()
        .max_by_key(|(s, c)| (**c, std::cmp::Reverse(**s)))
        .map_or(0, |(s, _)| *s);
    let main: Vec<&ResultRow> = rows_d
        .iter()
        .copied()
        .filter(|r| r.key.steps == main_steps)
        .collect();
    let labs = labels(&main);
    let per_label = labs
        .iter()
        .map(|(m, v)| {
            let rs: Vec<&ResultRow> = main
                .iter()
                .copied()
                .filter(|r| &r.key.model == m && &r.key.variant == v)
                .collect();
            (label(m, v), rs)
        })
        .collect();
    Group {
        deliveries: d,
        rows: rows_d,
        counts,
        main_steps,
        labs,
        per_label,
        main,
    }
}

/// The results table: per model and variant, the outcomes, times, sizes and J_time.
fn write_results_table(md: &mut String, group: &Group<'_>) {
    let (d, main_steps) = (group.deliveries, group.main_steps);
    let _ = writeln!(md, "## {}, N_stp = {main_steps}\n", deliveries_name(d));
    let _ = writeln!(md, "| model | solves | optimal | feasible only | no plan | infeasible | failed verification | time median [q1, q3] (s) | first plan median (s) | binaries | binaries presolved | LP iterations median | nodes median | J_time mean (verified plans) |");
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for (m, v) in &group.labs {
        let rs = &group.per_label[&label(m, v)];
        let secs: Vec<f64> = rs.iter().map(|r| r.seconds).collect();
        let firsts: Vec<f64> = rs.iter().filter_map(|r| r.first_plan_seconds).collect();
        let iters: Vec<f64> = rs
            .iter()
            .filter_map(|r| r.lp_iterations.map(|x| x as f64))
            .collect();
        let nodes: Vec<f64> = rs
            .iter()
            .filter_map(|r| r.nodes.map(|x| x as f64))
            .collect();
        let bins: Vec<f64> = rs.iter().map(|r| r.binaries as f64).collect();
        let pre: Vec<f64> = rs
            .iter()
            .filter_map(|r| r.binaries_presolved.map(|x| x as f64))
            .collect();
        let jt: Vec<f64> = rs
            .iter()
            .filter(|r| r.verified)
            .filter_map(|r| r.j_time)
            .collect();
        let count = |f: &dyn Fn(&ResultRow) -> bool| rs.iter().filter(|r| f(r)).count();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} [{}, {}] | {} | {} | {} | {} | {} | {} |",
            label(m, v),
            rs.len(),
            count(&|r| r.is_optimal()),
            count(&|r| r.status == "feasible"),
            count(&|r| r.status == "time_limit" || r.status == "cancelled"),
            count(&|r| r.status == "infeasible"),
            count(&|r| (r.status == "optimal" || r.status == "feasible") && !r.verified),
            fmt(median(&secs), 2),
            fmt(quantile(&secs, 0.25), 2),
            fmt(quantile(&secs, 0.75), 2),
            fmt(median(&firsts), 2),
            fmt(mean(&bins), 0),
            fmt(mean(&pre), 0),
            fmt(median(&iters), 0),
            fmt(median(&nodes), 0),
            fmt(mean(&jt), 4),
        );
    }
}

/// Reductions against the Baseline of the same variant, beside the paper's; returns the time
/// changes of every model, for the figure beside the paper's claims.
fn write_reductions(md: &mut String, group: &Group<'_>) -> Vec<figures::VersusPaper> {
    let mut versus = Vec::new();
    let (d, labs, per_label) = (group.deliveries, &group.labs, &group.per_label);
    let fixed_base = &per_label["baseline"];
    // Each variant is compared with the Baseline of the same variant where there is one.
    let base_of = |v: &str| per_label.get(&label("baseline", v)).unwrap_or(fixed_base);
    let bin = |rs: &[&ResultRow]| {
        mean(
            &rs.iter()
                .map(|r| r.binaries_presolved.unwrap_or(r.binaries) as f64)
                .collect::<Vec<_>>(),
        )
    };
    let iters = |rs: &[&ResultRow]| {
        mean(
            &rs.iter()
                .filter_map(|r| r.lp_iterations.map(|x| x as f64))
                .collect::<Vec<_>>(),
        )
    };
    let _ = writeln!(md, "\nAgainst Baseline of the same variant (ours vs the paper's Gurobi figures; \"yes\" = within {AGREEMENT_PP} percentage points):\n");
    let _ = writeln!(md, "| model | binaries | paper | agree | time (median) | paper | agree | LP iterations (mean) | paper | agree |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (m, v) in labs.iter().filter(|(m, _)| m != "baseline") {
        let rs = &per_label[&label(m, v)];
        let base = base_of(v);
        let base_secs: Vec<f64> = base.iter().map(|r| r.seconds).collect();
        let secs: Vec<f64> = rs.iter().map(|r| r.seconds).collect();
        // Times of solves stopped by the limit compare nothing: say so instead.
        let mostly_optimal =
            |rows: &[&ResultRow]| 2 * rows.iter().filter(|r| r.is_optimal()).count() >= rows.len();
        let time_change = if mostly_optimal(rs) && mostly_optimal(base) {
            pct(median(&secs), median(&base_secs))
        } else {
            None
        };
        let ours = (
            pct(bin(rs), bin(base)),
            time_change,
            pct(iters(rs), iters(base)),
        );
        let paper = PAPER_REDUCTIONS
            .iter()
            .find(|p| p.deliveries == d && p.model == m)
            .map_or((None, None, None), |p| (p.binaries, p.time, p.iterations));
        // The paper's claims are about the models as built: the main figure sets those side by
        // side (the fast mode's times, hundreds of times shorter, are in the boxplots).
        if v == "fixed" || v == "printed" {
            versus.push(figures::VersusPaper {
                label: format!("{d}: {}", label(m, v)),
                ours: ours.1,
                paper: paper.1,
            });
        }
        let p = |x: Option<f64>| fmt(x, 0) + if x.is_some() { " %" } else { "" };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            label(m, v),
            p(ours.0),
            p(paper.0),
            agreement(ours.0, paper.0),
            p(ours.1),
            p(paper.1),
            agreement(ours.1, paper.1),
            p(ours.2),
            p(paper.2),
            agreement(ours.2, paper.2),
        );
    }
    versus
}

/// The five figures of the main horizon, linked from the report.
fn write_figures(
    md: &mut String,
    fig_dir: &Path,
    group: &Group<'_>,
    by_key: &BTreeMap<Key, Vec<&ProgressRow>>,
) -> anyhow::Result<()> {
    let (d, main_steps, labs, per_label, main) = (
        group.deliveries,
        group.main_steps,
        &group.labs,
        &group.per_label,
        &group.main,
    );
    // Figures.
    let names: Vec<String> = labs.iter().map(|(m, v)| label(m, v)).collect();
    let series = |f: &dyn Fn(&ResultRow) -> Option<f64>| -> Vec<Series<'_>> {
        names
            .iter()
            .map(|n| Series {
                label: n,
                values: per_label[n].iter().filter_map(|r| f(r)).collect(),
                censored: per_label[n]
                    .iter()
                    .filter(|r| r.stopped_by_limit())
                    .filter_map(|r| f(r))
                    .collect(),
            })
            .collect()
    };
    let horizon = main.iter().map(|r| r.seconds).fold(0.0, f64::max);
    let files = [
        (
            format!("time-boxplot-d{d}.svg"),
            "computation time per model, log axis; crosses are solves stopped by the limit (censored)",
        ),
        (
            format!("time-histogram-d{d}.svg"),
            "computation time: histogram and kernel density, log axis",
        ),
        (
            format!("gap-d{d}.svg"),
            "mean relative MIP gap over time (log axis), 99 % confidence band",
        ),
        (
            format!("binaries-d{d}.svg"),
            "binaries after presolve, mean and 99 % confidence interval",
        ),
        (
            format!("iterations-d{d}.svg"),
            "LP iterations, mean and 99 % confidence interval",
        ),
    ];
    let title = |what: &str| format!("{} (N_stp = {main_steps}): {what}", deliveries_name(d));
    figures::boxplot(
        &fig_dir.join(&files[0].0),
        &title("time"),
        "computation time (s, log)",
        &series(&|r| Some(r.seconds)),
        figures::Scale::Log,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", files[0].0))?;
    figures::histogram_kde(
        &fig_dir.join(&files[1].0),
        &title("time"),
        "computation time (s)",
        &series(&|r| Some(r.seconds)),
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", files[1].0))?;
    let gap_series: Vec<(&str, Vec<GapTrace>)> = names
        .iter()
        .map(|n| (n.as_str(), traces(&per_label[n], by_key)))
        .collect();
    // A report written again without the run's progress (`pickmilp bench report` of a folder
    // that kept only its results) keeps the gap figure the run drew, and says so.
    let gap_kept = by_key.is_empty() && fig_dir.join(&files[2].0).exists();
    if !gap_kept {
        figures::gap_over_time(
            &fig_dir.join(&files[2].0),
            &title("MIP gap"),
            &gap_series,
            horizon,
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", files[2].0))?;
    }
    figures::bars_ci(
        &fig_dir.join(&files[3].0),
        &title("binaries"),
        "binaries after presolve",
        &series(&|r| Some(r.binaries_presolved.unwrap_or(r.binaries) as f64)),
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", files[3].0))?;
    figures::bars_ci(
        &fig_dir.join(&files[4].0),
        &title("LP iterations"),
        "simplex iterations",
        &series(&|r| r.lp_iterations.map(|x| x as f64)),
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", files[4].0))?;
    let _ = writeln!(md, "\nFigures:\n");
    for (k, (file, what)) in files.iter().enumerate() {
        let kept = if k == 2 && gap_kept {
            " (drawn by the run, linear time axis: this report was written again without its progress.csv)"
        } else {
            ""
        };
        let _ = writeln!(md, "- [{what}](figures/{file}){kept}");
    }
    write_root_gap_figure(md, fig_dir, d, &names, per_label, &title)
}

/// The tightness figure: per model, the root gaps of its proven optima (the relaxation's
/// bound against the optimum), when the run measured the bound.
fn write_root_gap_figure(
    md: &mut String,
    fig_dir: &Path,
    deliveries: usize,
    names: &[String],
    per_label: &BTreeMap<String, Vec<&ResultRow>>,
    title: &dyn Fn(&str) -> String,
) -> anyhow::Result<()> {
    let series: Vec<Series<'_>> = names
        .iter()
        .map(|n| Series {
            label: n,
            values: per_label[n]
                .iter()
                .filter_map(|r| super::paired::root_gap(r).map(|g| 100.0 * g))
                .collect(),
            censored: Vec::new(),
        })
        .collect();
    if series.iter().all(|s| s.values.is_empty()) {
        return Ok(());
    }
    let file = format!("root-gap-d{deliveries}.svg");
    figures::boxplot(
        &fig_dir.join(&file),
        &title("root gap"),
        "root gap (%): (optimum − LP bound) / optimum",
        &series,
        figures::Scale::Linear,
    )
    .map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    let _ = writeln!(md, "- [the root gap of each model's proven optima: how far below the optimum its LP relaxation's bound lies](figures/{file})");
    Ok(())
}

/// Time and J_time against N_stp, over every horizon of the sweep.
fn write_sweep(md: &mut String, fig_dir: &Path, group: &Group<'_>) -> anyhow::Result<()> {
    let (d, labs, counts, rows_d) = (group.deliveries, &group.labs, &group.counts, &group.rows);
    let names: Vec<String> = labs.iter().map(|(m, v)| label(m, v)).collect();
    let sweep_series =
        |f: &dyn Fn(&ResultRow) -> Option<f64>| -> Vec<(&str, figures::SweepPoints)> {
            labs.iter()
                .zip(&names)
                .map(|((m, v), n)| {
                    let pts = counts
                        .keys()
                        .map(|&s| {
                            let vals = rows_d
                                .iter()
                                .filter(|r| {
                                    r.key.steps == s && &r.key.model == m && &r.key.variant == v
                                })
                                .filter_map(|r| f(r))
                                .collect();
                            (s, vals)
                        })
                        .collect();
                    (n.as_str(), pts)
                })
                .collect()
        };
    let t = format!("sweep-time-d{d}.svg");
    let j = format!("sweep-jtime-d{d}.svg");
    figures::sweep(
        &fig_dir.join(&t),
        &format!("{}: computation time against N_stp", deliveries_name(d)),
        "computation time (s)",
        &sweep_series(&|r| Some(r.seconds)),
    )
    .map_err(|e| anyhow::anyhow!("{t}: {e}"))?;
    figures::sweep(
        &fig_dir.join(&j),
        &format!("{}: J_time against N_stp", deliveries_name(d)),
        "J_time",
        &sweep_series(&|r| if r.is_optimal() { r.j_time } else { None }),
    )
    .map_err(|e| anyhow::anyhow!("{j}: {e}"))?;
    let _ = writeln!(md, "- [computation time against N_stp](figures/{t})\n- [J_time against N_stp (optimal solves)](figures/{j})");
    Ok(())
}
