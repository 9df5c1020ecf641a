//! `pickmilp differential`: the default mode against the model as built, on generated
//! adversarial scenes ([`pickmilp_harness::differential`]). Writes one CSV row per case and, for every
//! disagreement, the shrunk scene with its story in its `description`; resumable.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use pickmilp::solver::SolveOptions;
use pickmilp_harness::differential::{
    compare, family_case, shrink, Case, HarnessOptions, Report, Verdict, SHRINK_BUDGET,
};
use pickmilp_harness::families::Family;

/// Arguments of `pickmilp differential`.
#[derive(clap::Args)]
pub struct DifferentialArgs {
    /// Number of cases.
    #[arg(long, default_value_t = 200)]
    cases: u64,
    /// Base seed: the same seed and index give the same case on every machine.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The family of generated scenes: `mixed` (the adversarial mix), `grasp` (margins, wide and
    /// tall grippers, walls and shelves around the boxes), `handover` (grippers of different
    /// shapes and a buffer zone), or `all` (CASES of each).
    #[arg(long, default_value = "mixed", value_parser = ["mixed", "grasp", "handover", "all"])]
    family: String,
    /// Index of the first case (to continue or split a run).
    #[arg(long, default_value_t = 0)]
    first: u64,
    /// Wall-clock limit of each solve (s); a side that hits it makes its case unknown.
    #[arg(long, default_value_t = 30.0)]
    time_limit: f64,
    /// Relative MIP gap of both sides.
    #[arg(long, default_value_t = 1e-5)]
    mip_gap: f64,
    /// Keep disagreements as they were drawn instead of shrinking them.
    #[arg(long)]
    no_shrink: bool,
    /// Compare these scene files instead of generated cases (a kept disagreement, say), each
    /// with --model and --lexicographic.
    #[arg(long, num_args = 1..)]
    replay: Vec<PathBuf>,
    /// The model of replayed scenes.
    #[arg(long, value_enum, default_value = "hard")]
    model: crate::args::ModelArg,
    /// Solve replayed scenes lexicographically on the default side.
    #[arg(long)]
    lexicographic: bool,
    /// Also write every case's scene to OUT/cases/ (to replay one with `pickmilp solve`).
    #[arg(long)]
    keep_all: bool,
    /// Output directory: results.csv and disagreements/*.json.
    #[arg(long)]
    out: PathBuf,
}

/// Why the command failed: bad arguments (exit 2) or something else (exit 1).
pub enum DifferentialError {
    /// An argument is out of range.
    Invalid(anyhow::Error),
    /// Disagreements were found, or a file could not be written.
    Failed(anyhow::Error),
}

const HEADER: &str = "case,model,lexicographic,grippers,deliveries,obstacles,steps,default_status,plain_status,default_completion,plain_completion,default_objective,plain_objective,default_seconds,plain_seconds,verdict,detail";

/// Runs the cases; `Ok` with the counts when no case disagreed.
pub fn run(args: DifferentialArgs) -> Result<String, DifferentialError> {
    SolveOptions::check_time_limit(args.time_limit)
        .map_err(|why| DifferentialError::Invalid(anyhow::anyhow!("--time-limit {why}")))?;
    SolveOptions::check_mip_gap(args.mip_gap)
        .map_err(|why| DifferentialError::Invalid(anyhow::anyhow!("--mip-gap {why}")))?;
    execute(&args).map_err(DifferentialError::Failed)
}

fn execute(args: &DifferentialArgs) -> anyhow::Result<String> {
    let failures_dir = args.out.join("disagreements");
    std::fs::create_dir_all(&failures_dir)
        .with_context(|| format!("cannot create {}", failures_dir.display()))?;
    let csv_path = args.out.join("results.csv");
    let done = done_cases(&csv_path)?;
    let mut csv = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&csv_path)
        .with_context(|| format!("cannot open {}", csv_path.display()))?;
    if done.is_empty() {
        writeln!(csv, "{HEADER}")?;
    }
    let options = HarnessOptions {
        time_limit_secs: args.time_limit,
        mip_rel_gap: args.mip_gap,
        ..HarnessOptions::default()
    };
    let (mut agree, mut unknown, mut disagree) = (0usize, 0usize, 0usize);
    for (key, file_stem) in case_keys(args) {
        if done.contains(&key) {
            continue;
        }
        let Some(case) = load_case(args, &key)? else {
            eprintln!("case {key}: no valid scene drawn, skipped");
            continue;
        };
        if args.keep_all {
            write_case(args, &key, &file_stem, &case)?;
        }
        let report = compare(&case, &options)?;
        let (verdict, detail) = match &report.verdict {
            Verdict::Agree => {
                agree += 1;
                ("agree", String::new())
            }
            Verdict::Unknown(why) => {
                unknown += 1;
                ("unknown", why.clone())
            }
            Verdict::Disagree(why) => {
                disagree += 1;
                let kept = if args.no_shrink {
                    case.clone()
                } else {
                    shrink(&case, &options, SHRINK_BUDGET)
                };
                let path = failures_dir.join(format!("{file_stem}.json"));
                keep(&path, &kept, &key, why, &options)?;
                ("disagree", why.clone())
            }
        };
        writeln!(csv, "{}", csv_row(&key, &case, &report, verdict, &detail))?;
        csv.flush()?;
        eprintln!("case {key} ({}): {verdict} {detail}", describe(&case));
    }
    let counts = format!(
        "{agree} agree, {unknown} unknown, {disagree} disagree (this run; {} earlier rows skipped)",
        done.len()
    );
    if disagree > 0 {
        bail!(
            "{counts}; the disagreeing scenes are in {}",
            failures_dir.display()
        );
    }
    Ok(counts)
}

/// Writes the case's scene to OUT/cases/ (`--keep-all`).
fn write_case(
    args: &DifferentialArgs,
    key: &str,
    file_stem: &str,
    case: &Case,
) -> anyhow::Result<()> {
    let dir = args.out.join("cases");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut scene = case.scene.clone();
    scene.description = format!(
        "Differential case {key}, model {}{}.",
        case.model.name(),
        if case.lexicographic {
            ", lexicographic"
        } else {
            ""
        }
    );
    let path = dir.join(format!("{file_stem}.json"));
    std::fs::write(&path, scene.to_json())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The case's row of `results.csv`.
fn csv_row(key: &str, case: &Case, report: &Report, verdict: &str, detail: &str) -> String {
    let (d, p) = (&report.default, &report.plain);
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.9}"));
    let step = |v: Option<usize>| v.map_or(String::new(), |x| x.to_string());
    format!(
        "{key},{},{},{},{},{},{},{},{},{},{},{},{},{:.3},{:.3},{verdict},\"{}\"",
        case.model.name(),
        case.lexicographic,
        case.scene.end_effectors.len(),
        case.scene.deliveries.len(),
        case.scene.obstacles.len(),
        case.scene.steps(),
        d.status.name(),
        p.status.name(),
        step(d.completion_step),
        step(p.completion_step),
        opt(d.objective),
        opt(p.objective),
        d.stats.seconds,
        p.stats.seconds,
        detail.replace('"', "'")
    )
}

/// The case in words, for the progress lines.
fn describe(case: &Case) -> String {
    format!(
        "{}{}, {} grippers, {} deliveries, {} steps",
        case.model.name(),
        if case.lexicographic {
            ", lexicographic"
        } else {
            ""
        },
        case.scene.end_effectors.len(),
        case.scene.deliveries.len(),
        case.scene.steps()
    )
}

/// The families `--family` names.
fn families(args: &DifferentialArgs) -> Vec<Family> {
    Family::from_name(&args.family).map_or_else(|| Family::ALL.to_vec(), |f| vec![f])
}

/// Every case of the run: its key in `results.csv` (`SEED/INDEX` for the mixed family, as
/// earlier runs wrote it, `FAMILY/SEED/INDEX` for the others) and the stem of its files.
fn case_keys(args: &DifferentialArgs) -> Vec<(String, String)> {
    if args.replay.is_empty() {
        let mut keys = Vec::new();
        for family in families(args) {
            let prefix = match family {
                Family::Mixed => String::new(),
                other => format!("{}/", other.name()),
            };
            for index in args.first..args.first + args.cases {
                keys.push((
                    format!("{prefix}{}/{index}", args.seed),
                    format!("{}{}-{index}", prefix.replace('/', "-"), args.seed),
                ));
            }
        }
        keys
    } else {
        args.replay
            .iter()
            .map(|p| {
                let stem = p
                    .file_stem()
                    .map_or_else(|| "scene".to_owned(), |s| s.to_string_lossy().into_owned());
                (p.display().to_string().replace(',', "_"), stem)
            })
            .collect()
    }
}

/// The case of `key`: a generated one, or a replayed scene file.
fn load_case(
    args: &DifferentialArgs,
    key: &str,
) -> anyhow::Result<Option<pickmilp_harness::differential::Case>> {
    if args.replay.is_empty() {
        let parts: Vec<&str> = key.split('/').collect();
        let (family, index) = match parts.as_slice() {
            [name, _, index] => (Family::from_name(name), index.parse().ok()),
            [_, index] => (Some(Family::Mixed), index.parse().ok()),
            _ => (None, None),
        };
        let (Some(family), Some(index)) = (family, index) else {
            bail!("case key {key} names no family and index");
        };
        return Ok(family_case(family, args.seed, index));
    }
    let text = std::fs::read_to_string(key).with_context(|| format!("cannot read {key}"))?;
    let scene = pickmilp::Scene::from_json(&text).with_context(|| key.to_string())?;
    Ok(Some(pickmilp_harness::differential::Case {
        scene,
        model: args.model.into(),
        lexicographic: args.lexicographic,
    }))
}

/// The `seed/index` keys already in `results.csv`.
fn done_cases(path: &Path) -> anyhow::Result<Vec<String>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').next())
        .map(str::to_owned)
        .collect())
}

/// Writes the disagreeing scene with the story of the disagreement in its description, and
/// how to replay it.
fn keep(
    path: &Path,
    case: &pickmilp_harness::differential::Case,
    key: &str,
    why: &str,
    options: &HarnessOptions,
) -> anyhow::Result<()> {
    let mut scene = case.scene.clone();
    // The shrunk scene's own verdict, which may say it differently from the original's.
    let verdict = compare(case, options)
        .map(|r| r.verdict)
        .unwrap_or(Verdict::Disagree(why.to_owned()));
    let story = match verdict {
        Verdict::Disagree(w) => w,
        _ => why.to_owned(),
    };
    scene.description = format!(
        "Differential case {key}, model {}{}: {story}",
        case.model.name(),
        if case.lexicographic {
            ", lexicographic"
        } else {
            ""
        }
    );
    std::fs::write(path, scene.to_json())
        .with_context(|| format!("cannot write {}", path.display()))
}
