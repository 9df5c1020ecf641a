//! `pickmilp`: solve, check and export pick-and-place plans from the command line.
//!
//! Exit codes are part of the contract: 0 plan found and verified; 2 invalid input (the
//! message names the field and why); 3 proven infeasible; 4 no plan within the time limit;
//! 5 plan failed verification; 1 anything else (a backend failure).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

mod bench;
mod differential;
use clap::{Parser, Subcommand, ValueEnum};
use pickmilp::formulation::{self, ModelOptions};
use pickmilp::plan::Plan;
use pickmilp::presets::{preset, DEFAULT_PRESET, PRESETS};
use pickmilp::solver::{SolveOptions, SolveStatus, SolverKind, DEFAULT_MIP_REL_GAP};
use pickmilp::{Model, Scene, SolveRequest};

/// Exit code: invalid input.
const EXIT_INVALID: u8 = 2;
/// Exit code: proven infeasible.
const EXIT_INFEASIBLE: u8 = 3;
/// Exit code: no plan within the time limit.
const EXIT_NO_PLAN: u8 = 4;
/// Exit code: the plan failed verification.
const EXIT_UNVERIFIED: u8 = 5;
/// Exit code: the backend failed.
const EXIT_FAILURE: u8 = 1;

#[derive(Parser)]
#[command(
    name = "pickmilp",
    version,
    about = "Pick-and-place task and motion planning as one MILP"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum ModelArg {
    Baseline,
    Hard,
    HardSoft,
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Model {
        match m {
            ModelArg::Baseline => Model::Baseline,
            ModelArg::Hard => Model::Hard,
            ModelArg::HardSoft => Model::HardSoft,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum SolverArg {
    Highs,
    Microlp,
}

impl From<SolverArg> for SolverKind {
    fn from(s: SolverArg) -> SolverKind {
        match s {
            SolverArg::Highs => SolverKind::Highs,
            SolverArg::Microlp => SolverKind::Microlp,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum FormatArg {
    Lp,
    Mps,
}

#[derive(clap::Args)]
struct ModelArgs {
    /// The model (default: hard, the paper's Hard model with the pick/place fix).
    #[arg(long, value_enum, default_value = "hard")]
    model: ModelArg,
    /// Build the Hard models' own equations (31)–(33) exactly as printed (links at carry steps
    /// only, which leaves the pick/place gap open; J_route weight 1) and solve the model as
    /// built, without the checks before the solve (implies --plain). Not for the Baseline,
    /// which has none of its own; Eq. (7) keeps this project's reading in every model, since
    /// as printed it admits no grasp.
    #[arg(long)]
    printed_hard: bool,
    /// Solve the model as built, without the fast exact mode (bounds from distances and
    /// speeds, a constructive plan as the MIP start, the horizon cut to its completion step).
    /// Both give the same optimum; the fast mode is the default because it is faster.
    #[arg(long)]
    plain: bool,
    /// Find the earliest completion step first (bisection on feasibility), then the shortest
    /// motion at that step (exact).
    #[arg(long, conflicts_with_all = ["plain", "printed_hard"])]
    lexicographic: bool,
}

/// The model `export` writes.
#[derive(clap::Args)]
struct ExportModelArgs {
    /// The model.
    #[arg(long, value_enum, default_value = "hard")]
    model: ModelArg,
    /// The Hard models' own equations (31)–(33) as printed (see `solve --printed-hard`).
    #[arg(long)]
    printed_hard: bool,
    /// Write the model with the fast mode's bounds applied (columns fixed or bounded by the
    /// step bounds, over the whole horizon). Without it, the model as built: the one `counts`
    /// reports.
    #[arg(long)]
    tightened: bool,
}

/// Refuses `--printed-hard` with the Baseline, which has no printed variant of its own.
fn check_printed(model: ModelArg, printed_hard: bool) -> Result<(), Failure> {
    if printed_hard && matches!(model, ModelArg::Baseline) {
        return Err(Failure::invalid(
            "--printed-hard: the Baseline has no equation of its own that this project reads differently (Eq. 7 is read the same way in every model); use it with --model hard or hard-soft",
        ));
    }
    Ok(())
}

impl ModelArgs {
    /// Whether the fast exact mode applies: not asked away, and not the printed model.
    fn is_fast(&self) -> bool {
        !self.plain && !self.printed_hard
    }
}

#[derive(Subcommand)]
enum Command {
    /// Solve a scene and write the verified plan as JSON.
    Solve {
        /// Scene file (pickmilp-scene/1); the bundled default scene when left out.
        scene: Option<PathBuf>,
        /// Use a bundled scene instead of a file (see `pickmilp presets`).
        #[arg(long, conflicts_with = "scene")]
        preset: Option<String>,
        #[command(flatten)]
        model: ModelArgs,
        /// The backend (default: highs where built in, else microlp).
        #[arg(long, value_enum)]
        solver: Option<SolverArg>,
        /// Wall-clock limit in seconds.
        #[arg(long, allow_negative_numbers = true)]
        time_limit: Option<f64>,
        /// Stop after this many branch-and-bound nodes (the same point on every machine).
        #[arg(long)]
        node_limit: Option<u64>,
        /// Threads for HiGHS.
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Relative MIP gap at which a solve counts as optimal.
        #[arg(long, default_value_t = DEFAULT_MIP_REL_GAP, allow_negative_numbers = true)]
        mip_gap: f64,
        /// Write the plan here instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Verify a plan against a scene with the independent verifier.
    Check {
        /// Scene file.
        scene: PathBuf,
        /// Plan file (pickmilp-plan/1).
        plan: PathBuf,
    },
    /// Write the model as an LP or MPS file for any MILP solver.
    Export {
        /// Scene file.
        scene: PathBuf,
        #[command(flatten)]
        model: ExportModelArgs,
        /// File format.
        #[arg(long, value_enum, default_value = "lp")]
        format: FormatArg,
        /// Write here instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print the rows and columns of each equation group, for every model.
    Counts {
        /// Scene file; the bundled default scene when left out.
        scene: Option<PathBuf>,
    },
    /// List the bundled scenes.
    Presets,
    /// Reproduce the paper's evaluation: random instances, every model, figures and a summary.
    Bench(bench::BenchArgs),
    /// Compare the default mode with the model as built on generated adversarial scenes; exit 1
    /// when any case disagrees (the shrunk scenes are written to OUT/disagreements/).
    Differential(differential::DifferentialArgs),
}

/// An error with the exit code it maps to.
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    fn invalid(message: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_INVALID,
            message: message.to_string(),
        }
    }
}

fn read_text(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path)
        .map_err(|e| Failure::invalid(format!("cannot read {}: {e}", path.display())))
}

fn load_scene(path: &Path) -> Result<Scene, Failure> {
    let text = read_text(path)?;
    Scene::from_json(&text).map_err(|e| Failure::invalid(format!("{}: {e}", path.display())))
}

fn scene_or_default(path: Option<&Path>, preset_name: Option<&str>) -> Result<Scene, Failure> {
    match (path, preset_name) {
        (Some(p), _) => load_scene(p),
        (None, name) => {
            let name = name.unwrap_or(DEFAULT_PRESET);
            match preset(name) {
                Some(Ok(scene)) => Ok(scene),
                Some(Err(e)) => Err(Failure::invalid(format!("preset {name}: {e}"))),
                None => Err(Failure::invalid(format!(
                    "no bundled scene called \"{name}\"; there are: {}",
                    PRESETS
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))),
            }
        }
    }
}

fn write_output(out: Option<&Path>, text: &str) -> anyhow::Result<()> {
    match out {
        Some(path) => {
            std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
        }
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes())?;
            stdout.write_all(b"\n")?;
            Ok(())
        }
    }
}

fn fmt_opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "n/a".to_string(), |x| x.to_string())
}

fn summary(scene: &Scene, plan: &Plan) {
    let s = &plan.stats;
    eprintln!(
        "{}: model {}{}, solver {}, status {}",
        scene.name,
        plan.model.name(),
        if plan.printed_hard {
            " (Eqs. 31–33 as printed)"
        } else {
            ""
        },
        plan.solver.name(),
        plan.status.name()
    );
    eprintln!(
        "model: {} binaries, {} continuous, {} rows; solve {:.3} s, first plan {}, {} nodes, {} LP iterations, gap {}",
        s.binaries,
        s.continuous,
        s.constraints,
        s.seconds,
        s.first_plan_seconds.map_or("n/a".into(), |x| format!("{x:.3} s")),
        fmt_opt(s.nodes),
        fmt_opt(s.lp_iterations),
        s.mip_gap.map_or("n/a".into(), |g| format!("{g:.2e}")),
    );
    if plan.status.has_solution() {
        for line in plan.action_lines(scene) {
            eprintln!("  {line}");
        }
        eprintln!(
            "completed at t={} ({} of {} steps); objective {} = J_time {} + J_dist {} + J_route {}",
            plan.completion_secs()
                .map_or("?".into(), |c| format!("{c:.1} s")),
            fmt_opt(plan.completion_step),
            scene.steps(),
            plan.objective.map_or("?".into(), |o| format!("{o:.6}")),
            plan.j_time.map_or("?".into(), |o| format!("{o:.6}")),
            plan.j_dist.map_or("?".into(), |o| format!("{o:.6}")),
            plan.j_route.map_or("?".into(), |o| format!("{o:.6}")),
        );
        if plan.status == SolveStatus::Feasible {
            eprintln!("note: the time limit passed before optimality was proven; this plan is feasible, not proven optimal");
        }
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Solve {
            scene,
            preset,
            model,
            solver,
            time_limit,
            node_limit,
            threads,
            mip_gap,
            out,
        } => {
            let scene = scene_or_default(scene.as_deref(), preset.as_deref())?;
            check_printed(model.model, model.printed_hard)?;
            if let Some(limit) = time_limit.filter(|l| !(l.is_finite() && *l > 0.0)) {
                return Err(Failure::invalid(format!(
                    "--time-limit must be a positive number of seconds, got {limit}"
                )));
            }
            if !(mip_gap.is_finite() && (0.0..1.0).contains(&mip_gap)) {
                return Err(Failure::invalid(format!(
                    "--mip-gap must be a relative gap in [0, 1), got {mip_gap}"
                )));
            }
            let solver = match solver {
                Some(SolverArg::Highs) => SolverKind::Highs,
                Some(SolverArg::Microlp) => SolverKind::Microlp,
                None => SolverKind::default_for_build(),
            };
            let request = SolveRequest {
                model: ModelOptions {
                    model: model.model.into(),
                    printed_hard: model.printed_hard,
                    tightened: model.is_fast(),
                    horizon: None,
                },
                solver,
                options: SolveOptions {
                    time_limit_secs: time_limit,
                    node_limit,
                    threads,
                    mip_rel_gap: mip_gap,
                    ..SolveOptions::default()
                },
                constructive_start: model.is_fast(),
                lexicographic: model.lexicographic,
                explain: true,
            };
            let plan = pickmilp::solve(&scene, &request, &mut |_| {}).map_err(|e| match e {
                pickmilp::PlanError::Scene(e) => Failure::invalid(e),
                pickmilp::PlanError::Solver(e) => Failure::invalid(e),
            })?;
            summary(&scene, &plan);
            match plan.status {
                SolveStatus::Optimal | SolveStatus::Feasible if plan.verified => {
                    write_output(out.as_deref(), &plan.to_json()).map_err(|e| Failure {
                        code: EXIT_FAILURE,
                        message: format!("{e:#}"),
                    })?;
                    eprintln!(
                        "plan verified{}",
                        out.map_or(String::new(), |p| format!(", written to {}", p.display()))
                    );
                    Ok(())
                }
                SolveStatus::Optimal | SolveStatus::Feasible => Err(Failure {
                    code: EXIT_UNVERIFIED,
                    message: format!(
                        "the solver's plan failed verification and was not written:\n  {}",
                        plan.violations.join("\n  ")
                    ),
                }),
                SolveStatus::Infeasible if !plan.reasons.is_empty() => Err(Failure {
                    code: EXIT_INFEASIBLE,
                    message: format!(
                        "no plan exists:\n  {}",
                        plan.reasons.iter().map(|r| r.message.as_str()).collect::<Vec<_>>().join("\n  ")
                    ),
                }),
                SolveStatus::Infeasible => Err(Failure {
                    code: EXIT_INFEASIBLE,
                    message: format!(
                        "no plan exists: the solver proved the {} model infeasible for {} steps, and no check before the solve explains why",
                        plan.model.name(),
                        scene.steps()
                    ),
                }),
                SolveStatus::TimeLimit | SolveStatus::NodeLimit | SolveStatus::Cancelled => Err(Failure {
                    code: EXIT_NO_PLAN,
                    message: match (plan.status, time_limit, node_limit) {
                        (SolveStatus::NodeLimit, _, Some(nodes)) => {
                            format!("no plan found within the node limit of {nodes}")
                        }
                        (SolveStatus::TimeLimit, Some(limit), _) => {
                            format!("no plan found within the time limit of {limit} s")
                        }
                        (status, _, _) => format!(
                            "the solver stopped ({}) before it found a plan",
                            status.name()
                        ),
                    },
                }),
                SolveStatus::Error => Err(Failure {
                    code: EXIT_FAILURE,
                    message: format!("the solver failed: {}", plan.message.unwrap_or_default()),
                }),
            }
        }
        Command::Check { scene, plan } => {
            let scene = load_scene(&scene)?;
            let text = read_text(&plan)?;
            let plan =
                Plan::from_json(&text).map_err(|e| Failure::invalid(format!("plan file: {e}")))?;
            let verdict = pickmilp::verify(&scene, &plan);
            if verdict.is_valid() {
                eprintln!(
                    "plan is valid: collision-free, within limits, every delivery on its target"
                );
                Ok(())
            } else {
                let lines: Vec<String> =
                    verdict.violations.iter().map(ToString::to_string).collect();
                Err(Failure {
                    code: EXIT_UNVERIFIED,
                    message: format!("plan is not valid:\n  {}", lines.join("\n  ")),
                })
            }
        }
        Command::Export {
            scene,
            model,
            format,
            out,
        } => {
            let scene_value = load_scene(&scene)?;
            check_printed(model.model, model.printed_hard)?;
            let options = ModelOptions {
                model: model.model.into(),
                printed_hard: model.printed_hard,
                tightened: model.tightened,
                horizon: None,
            };
            let f = formulation::build(&scene_value, options).map_err(Failure::invalid)?;
            let title = format!(
                "pickmilp {} model of {}",
                options.model.name(),
                scene_value.name
            );
            let text = match format {
                FormatArg::Lp => pickmilp::export::to_lp(&f.milp, &title),
                FormatArg::Mps => pickmilp::export::to_mps(&f.milp, &title),
            };
            write_output(out.as_deref(), &text).map_err(|e| Failure {
                code: EXIT_FAILURE,
                message: format!("{e:#}"),
            })
        }
        Command::Counts { scene } => {
            let scene = scene_or_default(scene.as_deref(), None)?;
            print_counts(&scene).map_err(Failure::invalid)
        }
        Command::Bench(args) => {
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let summary = bench::run(args, command).map_err(|e| match e {
                bench::BenchError::Invalid(e) => Failure::invalid(format!("{e:#}")),
                bench::BenchError::Failed(e) => Failure {
                    code: EXIT_FAILURE,
                    message: format!("{e:#}"),
                },
            })?;
            eprintln!("report written: {}", summary.display());
            Ok(())
        }
        Command::Differential(args) => {
            let counts = differential::run(args).map_err(|e| match e {
                differential::DifferentialError::Invalid(e) => Failure::invalid(format!("{e:#}")),
                differential::DifferentialError::Failed(e) => Failure {
                    code: EXIT_FAILURE,
                    message: format!("{e:#}"),
                },
            })?;
            eprintln!("differential: {counts}");
            Ok(())
        }
        Command::Presets => {
            for (name, json) in PRESETS {
                let description = Scene::from_json(json)
                    .map(|s| s.description)
                    .unwrap_or_default();
                println!("{name:22} {description}");
            }
            Ok(())
        }
    }
}

fn print_counts(scene: &Scene) -> Result<(), pickmilp::SceneError> {
    let models = [Model::Baseline, Model::Hard, Model::HardSoft];
    let built: Vec<_> = models
        .iter()
        .map(|&m| {
            formulation::build(
                scene,
                ModelOptions {
                    model: m,
                    printed_hard: false,
                    tightened: false,
                    horizon: None,
                },
            )
        })
        .collect::<Result<_, _>>()?;
    println!(
        "{}: rows / binaries / continuous per equation group",
        scene.name
    );
    println!(
        "{:10} {:>22} {:>22} {:>22}",
        "group", "baseline", "hard", "hard-soft"
    );
    for group in pickmilp::milp::Group::ALL {
        let cells: Vec<String> = built
            .iter()
            .map(|f| {
                let c = f
                    .milp
                    .group_counts()
                    .into_iter()
                    .find(|(g, _)| *g == group)
                    .map(|(_, c)| c)
                    .unwrap_or_default();
                format!("{} / {} / {}", c.rows, c.binaries, c.continuous)
            })
            .collect();
        if cells.iter().all(|c| c == "0 / 0 / 0") {
            continue;
        }
        println!(
            "{:10} {:>22} {:>22} {:>22}",
            group.label(),
            cells[0],
            cells[1],
            cells[2]
        );
    }
    let totals: Vec<String> = built
        .iter()
        .map(|f| {
            format!(
                "{} / {} / {}",
                f.milp.rows.len(),
                f.milp.binaries(),
                f.milp.continuous()
            )
        })
        .collect();
    println!(
        "{:10} {:>22} {:>22} {:>22}",
        "total", totals[0], totals[1], totals[2]
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
