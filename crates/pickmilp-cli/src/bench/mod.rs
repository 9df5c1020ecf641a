//! `pickmilp bench`: the paper's evaluation (Sec. V), rerun on this machine.
//!
//! It generates seeded random instances (written to `DIR/instances/` so that anyone can rerun
//! them or give them to another solver), solves each with every requested model, verifies
//! every plan, and writes `results.csv` (one row per solve), `progress.csv` (the bounds over
//! time), the figures as SVG and `summary.md`. It is resumable: rows already in `results.csv`
//! are not solved again. With `--shard K/N` it makes only its share of the solves (`spec`);
//! `pickmilp bench merge` joins the shards into the report a single run would write (`merge`);
//! `pickmilp bench report` writes a run's report again from its rows (`report`).

mod figures;
mod inference;
mod merge;
mod paired;
mod report;
mod rows;
mod spec;
mod stats;
mod summary;

use std::collections::{HashSet, VecDeque};
use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Mutex};

use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use pickmilp::formulation::{Model, ModelOptions};
use pickmilp::scene::instances::{MAX_INSTANCE_GRIPPERS, STEPS_PER_DELIVERY};
use pickmilp::scene::tables::{MAX_TABLE_DELIVERIES, MAX_TABLE_GRIPPERS};
use pickmilp::solver::{SolveOptions, SolverKind, DEFAULT_MIP_REL_GAP};
use pickmilp::SolveRequest;
use pickmilp_harness::rearrangement::Family;

use rows::{Key, ProgressRow, ResultRow, PROGRESS_COLUMNS, RESULT_COLUMNS};
pub use spec::recorded_command;
use spec::{RunRecord, RunSpec, Shard, RUN_FORMAT};

/// `pickmilp bench`: a run (the options), or `pickmilp bench merge`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchCli {
    /// `merge`, or none for a run.
    #[command(subcommand)]
    pub action: Option<BenchAction>,
    /// The run's options.
    #[command(flatten)]
    pub run: BenchArgs,
}

/// The subcommands of `pickmilp bench`.
#[derive(clap::Subcommand, Debug)]
pub enum BenchAction {
    /// Join the shard directories of one run (`--shard K/N`, every K once) into OUT: the
    /// rows, the instances, the figures and `summary.md` a single run would write. Refuses
    /// shards of other settings, and missing or duplicated solves.
    Merge(merge::MergeArgs),
    /// Write DIR's `summary.md` and figures again from its `results.csv` (and `progress.csv`,
    /// where kept), as this version of the program reports: a run need not be repeated to read
    /// its rows with new statistics or figures.
    Report(report::ReportArgs),
}

/// The options of `pickmilp bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Numbers of deliveries, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "2,3")]
    deliveries: Vec<usize>,
    /// Instances per number of deliveries.
    #[arg(long, default_value_t = 200)]
    instances: usize,
    /// Grippers of every instance: 1 (the paper's layout) or 2 (one on each side of the wall,
    /// at (0.2, 0.15, 0.3) and (0.6, −0.15, 0.3)); instances of two grippers are named `g2-…`.
    /// Tables (`--family table`) take 1 to 4, alternating sides of the wall.
    #[arg(long, default_value_t = 1)]
    grippers: usize,
    /// The instances: the paper's evaluation (`paper`), or a rearrangement family on an open
    /// table with one buffer zone: `swap` (two boxes trade places), `ring` (three, each on the
    /// next one's target), `blocked` (a box on another's target beside an ordinary delivery).
    /// A family fixes the number of deliveries (2, 3, 3) and ignores `--deliveries` and
    /// `--grippers`; its instances are named `swap-i000`, …. `table`: the paper's layout set
    /// with many boxes (`--deliveries` up to 64, `--grippers` up to 4), on a grid in each area;
    /// named `table-g1-d30-i000`, ….
    #[arg(long, value_enum, default_value = "paper")]
    family: FamilyArg,
    /// Models, comma-separated.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "baseline,hard,hard-soft"
    )]
    models: Vec<crate::args::ModelArg>,
    /// Solve the Hard models with their own equations (31)–(33) as printed instead of this
    /// project's readings (the variant `printed`; the Baseline runs as `fixed`).
    #[arg(long, conflicts_with = "variants")]
    printed_hard: bool,
    /// Variants, comma-separated: fixed (this project's default model, solved as built),
    /// printed (the Hard models' Eqs. 31–33 as printed; the Baseline runs as fixed), tight
    /// (the fast exact mode: bounds, constructive start, horizon cut), lex (tight, solved
    /// lexicographically).
    #[arg(long, value_enum, value_delimiter = ',')]
    variants: Option<Vec<Variant>>,
    /// Backend.
    #[arg(long, value_enum, default_value = "highs")]
    solver: crate::args::SolverArg,
    /// The backend's own search techniques: its defaults, or the paper's settings (cuts,
    /// feasibility pump and primal heuristics off where the backend lets one; the summary
    /// says what stayed on).
    #[arg(long, value_enum, default_value = "default")]
    settings: crate::args::ProfileArg,
    /// Threads per solve.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Time limit per solve (s); the paper used 300.
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    time_limit: f64,
    /// Relative MIP gap at which a solve counts as optimal.
    #[arg(long, default_value_t = DEFAULT_MIP_REL_GAP, allow_negative_numbers = true)]
    mip_gap: f64,
    /// N_stp per delivery (the paper: 15).
    #[arg(long, default_value_t = STEPS_PER_DELIVERY, conflicts_with = "sweep_steps")]
    steps_per_delivery: u64,
    /// Sweep N_stp over LO:HI:STEP (for every number of deliveries), as in Figs. 8–9.
    #[arg(long)]
    sweep_steps: Option<String>,
    /// Base seed of the instance generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Solves run at once. Above 1 the timings contend for the cores and the summary says so.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Run only shard K of N (K from 0): the solves whose instance, horizon, model and variant
    /// fall in it, a split that depends on these settings alone. Each shard writes a complete,
    /// resumable directory; `pickmilp bench merge` joins them.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// Report directory.
    #[arg(long, required = true)]
    out: Option<PathBuf>,
}

/// `--family`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum FamilyArg {
    /// The paper's evaluation instances.
    Paper,
    /// Two boxes trade places.
    Swap,
    /// Three boxes in a ring of targets.
    Ring,
    /// A blocked target beside an ordinary delivery.
    Blocked,
    /// Large tables: many boxes on a grid in the paper's areas, up to four grippers.
    Table,
}

impl FamilyArg {
    fn family(self) -> Option<Family> {
        match self {
            FamilyArg::Paper => None,
            FamilyArg::Swap => Some(Family::Swap),
            FamilyArg::Ring => Some(Family::Ring),
            FamilyArg::Blocked => Some(Family::Blocked),
            FamilyArg::Table => None,
        }
    }
}

/// How a model is built: this project's default, as printed, or with the implied bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Variant {
    /// The project's default model (pick/place gap closed, J_route scaled).
    Fixed,
    /// The Hard models' own equations (31)–(33) as printed (`ModelOptions::printed_hard`).
    Printed,
    /// `Fixed` plus the bounds distances and speeds imply, the constructive MIP start and the
    /// horizon cut: the fast exact mode, the default of `pickmilp solve`.
    Tight,
    /// `Tight`, solved lexicographically (`solve --lexicographic`).
    Lex,
}

impl Variant {
    /// The name in `results.csv` and on the command line.
    fn name(self) -> &'static str {
        match self {
            Variant::Fixed => "fixed",
            Variant::Printed => "printed",
            Variant::Tight => "tight",
            Variant::Lex => "lex",
        }
    }

    /// Parses [`Variant::name`].
    fn from_name(name: &str) -> Option<Variant> {
        [
            Variant::Fixed,
            Variant::Printed,
            Variant::Tight,
            Variant::Lex,
        ]
        .into_iter()
        .find(|v| v.name() == name)
    }
}

/// One solve to do.
#[derive(Clone, Debug)]
struct Job {
    key: Key,
    deliveries: usize,
    scene: pickmilp::Scene,
    model: ModelOptions,
    constructive_start: bool,
    lexicographic: bool,
}

/// The settings of a run, as the summary reports them.
pub struct Settings {
    /// The command line (of the single run, for merged shards).
    pub command: String,
    /// The machine (or machines, for merged shards).
    pub machine: String,
    /// How many shards were merged, for a merged run.
    pub shards: Option<usize>,
    /// Backend name and version.
    pub solver: String,
    /// What the backend's settings were (`MilpSolver::profile_note`).
    pub settings_note: String,
    /// Threads per solve.
    pub threads: usize,
    /// Time limit per solve (s).
    pub time_limit: f64,
    /// Relative MIP gap.
    pub mip_gap: f64,
    /// Parallel solves.
    pub jobs: usize,
    /// Base seed.
    pub seed: u64,
    /// Whether a sweep was run.
    pub sweep: bool,
    /// Grippers of every instance.
    pub grippers: usize,
    /// The rearrangement family, or `None` for the paper's instances.
    pub family: Option<Family>,
    /// Whether the instances are the large tables (`--family table`).
    pub table: bool,
}

fn parse_sweep(text: &str) -> anyhow::Result<Vec<u64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, step] = parts.as_slice() else {
        bail!("--sweep-steps must be LO:HI:STEP, got {text:?}")
    };
    let (lo, hi, step): (u64, u64, u64) = (lo.parse()?, hi.parse()?, step.parse()?);
    if step == 0 || lo == 0 || lo > hi {
        bail!("--sweep-steps needs 0 < LO <= HI and STEP > 0, got {text:?}");
    }
    Ok((lo..=hi).step_by(step as usize).collect())
}

fn read_results(path: &Path) -> anyhow::Result<Vec<ResultRow>> {
    read_rows(path, true)
}

/// The rows of `path`; with `exact_columns`, only if they have exactly this version's columns
/// (a run resuming, a merge), otherwise also an older run's, missing only the
/// [`rows::LATER_COLUMNS`] (a report written again).
fn read_rows(path: &Path, exact_columns: bool) -> anyhow::Result<Vec<ResultRow>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = fs::read_to_string(path)?;
    let mut lines = text.lines();
    let Some(header) = lines.next() else {
        return Ok(Vec::new());
    };
    let header: Vec<&str> = header.split(',').collect();
    let older = RESULT_COLUMNS
        .iter()
        .filter(|c| !rows::LATER_COLUMNS.contains(c))
        .copied()
        .collect::<Vec<_>>();
    if header != RESULT_COLUMNS && (exact_columns || header != older) {
        bail!(
            "{} has other columns than this version writes; use another --out",
            path.display()
        );
    }
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| {
            ResultRow::from_csv(&header, l)
                .map_err(|e| anyhow::anyhow!("{} line {}: {e}", path.display(), n + 2))
        })
        .collect()
}

fn read_progress(path: &Path) -> anyhow::Result<Vec<ProgressRow>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    fs::read_to_string(path)?
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| ProgressRow::from_csv(l).map_err(|e| anyhow::anyhow!("{}: {e}", path.display())))
        .collect()
}

fn append_line(path: &Path, header: &[&str], line: &str) -> anyhow::Result<()> {
    let new = !path.exists();
    let mut f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    if new {
        writeln!(f, "{}", header.join(","))?;
    }
    writeln!(f, "{line}")?;
    Ok(())
}

fn solve_job(
    job: &Job,
    solver: SolverKind,
    options: &SolveOptions,
) -> anyhow::Result<(ResultRow, Vec<ProgressRow>)> {
    let request = SolveRequest {
        model: job.model,
        solver,
        options: options.clone(),
        constructive_start: job.constructive_start,
        lexicographic: job.lexicographic,
        checks_before: job.constructive_start,
        diagnose: true,
        known_plan: None,
    };
    let mut progress = Vec::new();
    let plan = pickmilp::solve(&job.scene, &request, &mut |p| {
        progress.push(ProgressRow {
            key: job.key.clone(),
            seconds: p.seconds,
            primal_bound: p.primal_bound,
            dual_bound: p.dual_bound,
        });
    })?;
    let s = &plan.stats;
    // The tightness of the model as built: its LP relaxation's optimum (not of the fast
    // mode's cut model, whose bounds are the fast mode's own).
    let root_lp_bound = if job.constructive_start {
        None
    } else {
        pickmilp::pipeline::root_lp_bound(&job.scene, job.model, solver.backend()?.as_ref())?
    };
    let row = ResultRow {
        key: job.key.clone(),
        deliveries: job.deliveries,
        status: plan.status.name().to_string(),
        seconds: s.seconds,
        first_plan_seconds: s.first_plan_seconds,
        last_plan_seconds: s.last_plan_seconds,
        last_plan_nodes: s.last_plan_nodes,
        binaries: s.binaries,
        binaries_presolved: s.binaries_presolved,
        constraints: s.constraints,
        constraints_presolved: s.constraints_presolved,
        nodes: s.nodes,
        lp_iterations: s.lp_iterations,
        mip_gap: s.mip_gap,
        root_lp_bound,
        objective: plan.objective,
        j_time: plan.j_time,
        j_dist: plan.j_dist,
        j_route: plan.j_route,
        completion_step: plan.completion_step,
        verified: plan.verified,
        threads: options.threads,
        time_limit: options.time_limit_secs.unwrap_or(f64::INFINITY),
    };
    Ok((row, progress))
}

/// Why a bench run stopped.
pub enum BenchError {
    /// The arguments are wrong (exit 2).
    Invalid(anyhow::Error),
    /// Something failed while running or writing (exit 1).
    Failed(anyhow::Error),
}

/// The checked plan of a run.
struct Prepared {
    solver: SolverKind,
    spec: RunSpec,
    out: PathBuf,
}

fn prepare(args: &BenchArgs) -> anyhow::Result<Prepared> {
    let solver =
        crate::args::solver_of(Some(args.solver)).map_err(|f| anyhow::anyhow!(f.message))?;
    let Some(out) = args.out.clone() else {
        bail!("--out: the report directory is required");
    };
    let models: Vec<Model> = args.models.iter().map(|&m| m.into()).collect();
    let variants: Vec<Variant> = match (&args.variants, args.printed_hard) {
        (Some(v), _) => v.clone(),
        (None, true) => vec![Variant::Printed],
        (None, false) => vec![Variant::Fixed],
    };
    if !(args.mip_gap.is_finite() && (0.0..1.0).contains(&args.mip_gap)) {
        bail!(
            "--mip-gap must be a relative gap in [0, 1), got {}",
            args.mip_gap
        );
    }
    let table = args.family == FamilyArg::Table;
    let (most_deliveries, most_grippers) = if table {
        (MAX_TABLE_DELIVERIES, MAX_TABLE_GRIPPERS)
    } else {
        (8, MAX_INSTANCE_GRIPPERS)
    };
    if args.deliveries.is_empty()
        || args
            .deliveries
            .iter()
            .any(|&d| d == 0 || d > most_deliveries)
    {
        bail!("--deliveries: each must be between 1 and {most_deliveries}");
    }
    if table && !(1..=most_grippers).contains(&args.grippers) {
        bail!(
            "--grippers must be between 1 and {most_grippers} for tables, got {}",
            args.grippers
        );
    }
    if !table && !(1..=MAX_INSTANCE_GRIPPERS).contains(&args.grippers) {
        bail!(
            "--grippers must be 1 or {MAX_INSTANCE_GRIPPERS}, got {}",
            args.grippers
        );
    }
    if args.instances == 0 || args.jobs == 0 || args.threads == 0 {
        bail!("--instances, --jobs and --threads must be at least 1");
    }
    if let Err(why) = SolveOptions::check_time_limit(args.time_limit) {
        bail!("--time-limit {why}");
    }
    if let Err(why) = crate::args::check_threads(solver, args.threads) {
        bail!("{why}");
    }
    let sweep = args.sweep_steps.as_deref().map(parse_sweep).transpose()?;
    let family = args.family.family();
    let spec = RunSpec {
        family: if table {
            spec::TABLE_FAMILY.into()
        } else {
            family.map_or("paper", Family::name).into()
        },
        deliveries: family.map_or_else(|| args.deliveries.clone(), |f| vec![f.deliveries()]),
        instances: args.instances,
        grippers: if family.is_some() { 1 } else { args.grippers },
        models: models.iter().map(|m| m.name().to_string()).collect(),
        variants: variants.iter().map(|v| v.name().to_string()).collect(),
        solver: solver.name().into(),
        settings: args.settings.into(),
        threads: args.threads,
        time_limit: args.time_limit,
        mip_gap: args.mip_gap,
        steps_per_delivery: sweep.is_none().then_some(args.steps_per_delivery),
        sweep_steps: sweep,
        seed: args.seed,
    };
    Ok(Prepared { solver, spec, out })
}

/// Runs `pickmilp bench` or `pickmilp bench merge`.
pub fn run(cli: BenchCli, command: String) -> Result<PathBuf, BenchError> {
    match cli.action {
        Some(BenchAction::Merge(args)) => merge::run(&args),
        Some(BenchAction::Report(args)) => report::run(&args),
        None => run_bench(&cli.run, command),
    }
}

/// Runs the evaluation (or one shard of it) and writes the report.
fn run_bench(args: &BenchArgs, command: String) -> Result<PathBuf, BenchError> {
    let Prepared { solver, spec, out } = prepare(args).map_err(BenchError::Invalid)?;
    let backend = solver.backend().map_err(|e| BenchError::Failed(e.into()))?;
    let record = RunRecord {
        format: RUN_FORMAT.into(),
        pickmilp: env!("CARGO_PKG_VERSION").into(),
        solver_version: backend.version(),
        spec,
        shard: args.shard,
        jobs: args.jobs,
        machine: summary::machine(),
        command,
        merged_from: None,
    };
    check_resume(&out, &record).map_err(BenchError::Invalid)?;
    execute(&out, &record, solver).map_err(BenchError::Failed)
}

/// A directory is resumed only by a run that solves the same way: the same backend, limits,
/// instances and shard; an unsharded run may add models, variants, instances and sizes.
fn check_resume(out: &Path, record: &RunRecord) -> anyhow::Result<()> {
    let Some(earlier) = RunRecord::read(out)? else {
        if out.join("results.csv").exists() {
            bail!(
                "{} holds results but no settings.json (an older version's run); use another --out",
                out.display()
            );
        }
        return Ok(());
    };
    if earlier.shard != record.shard {
        let name = |s: Option<Shard>| s.map_or_else(|| "none".to_string(), Shard::label);
        bail!(
            "{} was run with --shard {}, this run has {}; use another --out",
            out.display(),
            name(earlier.shard),
            name(record.shard)
        );
    }
    if let Some(why) = record
        .spec
        .difference(&earlier.spec, record.shard.is_some())
    {
        bail!(
            "{} was run with other settings ({why}); use another --out",
            out.display()
        );
    }
    if earlier.solver_version != record.solver_version {
        bail!(
            "{} was solved with {}, this build has {}; use another --out",
            out.display(),
            earlier.solver_version,
            record.solver_version
        );
    }
    Ok(())
}

fn execute(out: &Path, record: &RunRecord, solver: SolverKind) -> anyhow::Result<PathBuf> {
    fs::create_dir_all(out.join("instances"))
        .with_context(|| format!("cannot create {}", out.display()))?;
    record.write(out)?;
    let spec = &record.spec;
    let results_path = out.join("results.csv");
    let progress_path = out.join("progress.csv");
    let done = resume(&results_path, &progress_path)?;
    let (jobs, skipped) = plan_jobs(out, record, &done)?;
    let options = SolveOptions {
        time_limit_secs: Some(spec.time_limit),
        threads: spec.threads,
        mip_rel_gap: spec.mip_gap,
        report_presolved_size: solver == SolverKind::Highs,
        profile: spec.settings,
        ..SolveOptions::default()
    };
    if skipped > 0 {
        eprintln!(
            "resuming: {skipped} solves already in {}",
            results_path.display()
        );
    }
    run_jobs(
        record.jobs,
        jobs,
        solver,
        &options,
        &results_path,
        &progress_path,
    )?;
    let settings = settings_of(record, record.command.clone(), record.machine.clone(), None)?;
    let all_rows = read_results(&results_path)?;
    let progress = read_progress(&progress_path)?;
    summary::write_report(out, &settings, &all_rows, &progress)?;
    Ok(out.join("summary.md"))
}

/// The summary's settings of a run recorded in `record`.
fn settings_of(
    record: &RunRecord,
    command: String,
    machine: String,
    shards: Option<usize>,
) -> anyhow::Result<Settings> {
    let spec = &record.spec;
    let settings_note = SolverKind::from_name(&spec.solver)
        .and_then(|kind| kind.backend().ok())
        .map_or_else(
            || format!("{}: settings {}", spec.solver, spec.settings.name()),
            |backend| backend.profile_note(spec.settings),
        );
    Ok(Settings {
        command,
        machine,
        shards,
        solver: record.solver_version.clone(),
        settings_note,
        threads: spec.threads,
        time_limit: spec.time_limit,
        mip_gap: spec.mip_gap,
        grippers: spec.grippers,
        family: spec::family_of(&spec.family)?,
        table: spec.family == spec::TABLE_FAMILY,
        jobs: record.jobs,
        seed: spec.seed,
        sweep: spec.sweep_steps.is_some(),
    })
}

/// Resume: the solves already done, keeping only their progress rows (those of solves that
/// did not finish are dropped, to be written again).
fn resume(results_path: &Path, progress_path: &Path) -> anyhow::Result<HashSet<Key>> {
    let done_rows = read_results(results_path)?;
    let done: HashSet<Key> = done_rows.iter().map(|r| r.key.clone()).collect();
    let kept: Vec<ProgressRow> = read_progress(progress_path)?
        .into_iter()
        .filter(|p| done.contains(&p.key))
        .collect();
    let mut text = PROGRESS_COLUMNS.join(",") + "\n";
    for p in &kept {
        text.push_str(&p.to_csv());
        text.push('\n');
    }
    fs::write(progress_path, text)?;
    Ok(done)
}

/// The solves still to do (of this shard), in order, writing each instance's scene once;
/// and how many were done already.
fn plan_jobs(
    out: &Path,
    record: &RunRecord,
    done: &HashSet<Key>,
) -> anyhow::Result<(VecDeque<Job>, usize)> {
    let spec = &record.spec;
    let slots = spec.slots()?;
    let shard_of = record.shard.map(|s| spec::shard_of_slots(&slots, s.count));
    let mut jobs = VecDeque::new();
    let mut skipped = 0usize;
    let mut scene: Option<(String, pickmilp::Scene)> = None;
    for (i, slot) in slots.iter().enumerate() {
        if let (Some(shard), Some(of)) = (record.shard, &shard_of) {
            if of[i] != shard.index {
                continue;
            }
        }
        let file_name = slot.instance_file();
        let file = out.join("instances").join(&file_name);
        if !file.exists() || !done.contains(&slot.key) {
            // Slots of one instance and horizon are consecutive: draw its scene once.
            let drawn = match scene.take() {
                Some((name, s)) if name == file_name => s,
                _ => slot.scene(spec)?,
            };
            if !file.exists() {
                fs::write(&file, drawn.to_json())?;
            }
            scene = Some((file_name, drawn));
        }
        if done.contains(&slot.key) {
            skipped += 1;
            continue;
        }
        let Some((_, drawn)) = &scene else {
            continue;
        };
        jobs.push_back(Job {
            key: slot.key.clone(),
            deliveries: slot.deliveries,
            scene: drawn.clone(),
            model: slot.model_options(),
            constructive_start: matches!(slot.variant, Variant::Tight | Variant::Lex),
            lexicographic: slot.variant == Variant::Lex,
        });
    }
    Ok((jobs, skipped))
}

/// Runs the jobs on `threads` workers, appending each row as it finishes (so that a stopped
/// run resumes); the first error stops handing out work.
fn run_jobs(
    threads: usize,
    jobs: VecDeque<Job>,
    solver: SolverKind,
    options: &SolveOptions,
    results_path: &Path,
    progress_path: &Path,
) -> anyhow::Result<()> {
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} solves, {elapsed} elapsed, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let queue = Mutex::new(jobs);
    let (sender, receiver) = mpsc::channel::<anyhow::Result<(ResultRow, Vec<ProgressRow>)>>();
    let mut failure: Option<anyhow::Error> = None;
    std::thread::scope(|scope| {
        for _ in 0..threads {
            let sender = sender.clone();
            let queue = &queue;
            scope.spawn(move || loop {
                let job = match queue.lock() {
                    Ok(mut q) => q.pop_front(),
                    Err(_) => None,
                };
                let Some(job) = job else { break };
                if sender.send(solve_job(&job, solver, options)).is_err() {
                    break;
                }
            });
        }
        drop(sender);
        for result in receiver {
            match result.and_then(|(row, progress)| {
                bar.set_message(format!(
                    "last: {} {} {} {:.1} s",
                    row.key.instance,
                    row.label(),
                    row.status,
                    row.seconds
                ));
                for p in &progress {
                    append_line(progress_path, PROGRESS_COLUMNS, &p.to_csv())?;
                }
                append_line(results_path, RESULT_COLUMNS, &row.to_csv())
            }) {
                Ok(()) => bar.inc(1),
                Err(e) => {
                    // Stop handing out work; finished rows stay on disk for a resume.
                    if let Ok(mut q) = queue.lock() {
                        q.clear();
                    }
                    failure.get_or_insert(e);
                }
            }
        }
    });
    bar.finish_and_clear();
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(())
}
