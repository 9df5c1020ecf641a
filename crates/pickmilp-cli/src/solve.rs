//! `pickmilp solve`: solve a scene and write the verified plan.

use std::path::{Path, PathBuf};

use pickmilp::formulation::ModelOptions;
use pickmilp::pipeline::{self, PlanError, SolveRequest};
use pickmilp::plan::Plan;
use pickmilp::scene::Scene;
use pickmilp::solver::{SolveOptions, SolveStatus, SolverProfile, DEFAULT_MIP_REL_GAP};

use crate::args::{check_printed, check_threads, solver_of, ModelArgs, ProfileArg, SolverArg};
use crate::io::{
    scene_or_default, write_output, Failure, EXIT_FAILURE, EXIT_INFEASIBLE, EXIT_NO_PLAN,
    EXIT_UNVERIFIED,
};

/// `solve`'s arguments.
#[derive(clap::Args)]
pub(crate) struct SolveArgs {
    /// Scene file (pickmilp-scene/1); the bundled default scene when left out.
    pub(crate) scene: Option<PathBuf>,
    /// Use a bundled scene instead of a file (see `pickmilp presets`).
    #[arg(long, conflicts_with = "scene")]
    pub(crate) preset: Option<String>,
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// The backend (default: highs where built in, else microlp).
    #[arg(long, value_enum)]
    pub(crate) solver: Option<SolverArg>,
    /// Wall-clock limit in seconds.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) time_limit: Option<f64>,
    /// Stop after this many branch-and-bound nodes (the same point on every machine).
    #[arg(long)]
    pub(crate) node_limit: Option<u64>,
    /// Threads for HiGHS.
    #[arg(long, default_value_t = 1)]
    pub(crate) threads: usize,
    /// The backend's own search techniques: its defaults, or the paper's settings (cuts,
    /// feasibility pump and primal heuristics off where the backend lets one; the solve
    /// prints what stayed on).
    #[arg(long, value_enum, default_value = "default")]
    pub(crate) settings: ProfileArg,
    /// Relative MIP gap at which a solve counts as optimal.
    #[arg(long, default_value_t = DEFAULT_MIP_REL_GAP, allow_negative_numbers = true)]
    pub(crate) mip_gap: f64,
    /// Write the plan here instead of standard output.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Also write the verified trajectory here as CSV: one row per step and gripper
    /// (time_s, step, gripper, x_m, y_m, z_m, action, delivery).
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Print each better plan to standard error as it is found: the time, its objective, the
    /// lower bound where there is one, and how far apart they are.
    #[arg(long)]
    pub(crate) progress: bool,
}

/// Solves and writes the plan when it is verified; every other outcome is a [`Failure`] with
/// its exit code.
pub(crate) fn run(args: SolveArgs) -> Result<(), Failure> {
    let SolveArgs {
        scene,
        preset,
        model,
        solver,
        time_limit,
        node_limit,
        threads,
        settings,
        mip_gap,
        out,
        csv,
        progress,
    } = args;
    let scene = scene_or_default(scene.as_deref(), preset.as_deref())?;
    check_printed(model.model, model.printed_hard)?;
    if let Some(limit) = time_limit {
        SolveOptions::check_time_limit(limit)
            .map_err(|why| Failure::invalid(format!("--time-limit {why}")))?;
    }
    SolveOptions::check_mip_gap(mip_gap)
        .map_err(|why| Failure::invalid(format!("--mip-gap {why}")))?;
    let solver = solver_of(solver)?;
    check_threads(solver, threads).map_err(Failure::invalid)?;
    let profile = settings.into();
    if profile != SolverProfile::Default {
        let backend = solver.backend().map_err(Failure::invalid)?;
        eprintln!("settings: {}", backend.profile_note(profile));
    }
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
            profile,
            ..SolveOptions::default()
        },
        constructive_start: model.is_fast(),
        lexicographic: model.lexicographic,
        checks_before: model.is_fast(),
        diagnose: true,
        known_plan: None,
    };
    let mut last_printed: Option<f64> = None;
    let mut report = |p: &pickmilp::solver::Progress| {
        if !progress || p.primal_bound.is_none() || p.primal_bound == last_printed {
            return;
        }
        last_printed = p.primal_bound;
        eprintln!("{}", progress_line(p));
    };
    let plan = pipeline::solve(&scene, &request, &mut report).map_err(|e| match e {
        PlanError::Scene(e) => Failure::invalid(e),
        PlanError::Solver(e) => Failure::invalid(e),
    })?;
    summary(&scene, &plan);
    outcome(
        &scene,
        plan,
        (out.as_deref(), csv.as_deref()),
        time_limit,
        node_limit,
    )
}

/// The exit of a solve: the plan (and the CSV trajectory, when asked) written when verified,
/// else the failure that says why.
fn outcome(
    scene: &Scene,
    plan: Plan,
    (out, csv): (Option<&Path>, Option<&Path>),
    time_limit: Option<f64>,
    node_limit: Option<u64>,
) -> Result<(), Failure> {
    match plan.status {
        SolveStatus::Optimal | SolveStatus::Feasible if plan.verified => {
            write_output(out, &plan.to_json()).map_err(|e| Failure {
                code: EXIT_FAILURE,
                message: format!("{e:#}"),
            })?;
            if let Some(path) = csv {
                std::fs::write(path, plan.trajectory_csv(scene)).map_err(|e| Failure {
                    code: EXIT_FAILURE,
                    message: format!("cannot write {}: {e}", path.display()),
                })?;
            }
            eprintln!(
                "plan verified{}{}",
                out.map_or(String::new(), |p| format!(", written to {}", p.display())),
                csv.map_or(String::new(), |p| format!(", trajectory in {}", p.display()))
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

fn fmt_opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "n/a".to_string(), |x| x.to_string())
}

fn summary(scene: &Scene, plan: &Plan) {
    let s = &plan.stats;
    let within = match (plan.status, s.mip_gap) {
        (SolveStatus::Feasible, Some(g)) if g.is_finite() => {
            format!(
                ", within {} of the best possible",
                pickmilp::solver::gap_percent(g)
            )
        }
        _ => String::new(),
    };
    eprintln!(
        "{}: model {}{}, solver {}, status {}{within}",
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
    if let Some(bound) = s.objective_bound.filter(|_| s.constraints == 0) {
        eprintln!(
            "planned window by window (no whole model); solve {:.3} s, first plan {}, lower bound {bound:.6}, gap {}",
            s.seconds,
            s.first_plan_seconds.map_or("n/a".into(), |x| format!("{x:.3} s")),
            s.mip_gap.map_or("n/a".into(), |g| format!("{g:.2e}")),
        );
    } else {
        model_line(s);
    }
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
        if let Some(message) = &plan.message {
            eprintln!("note: {message}");
        }
        if plan.status == SolveStatus::Feasible && plan.stats.objective_bound.is_none() {
            eprintln!("note: the solve stopped (at its time or node limit, or cancelled) before optimality was proven; this plan is feasible, not proven optimal");
        }
    }
}

/// One line of `--progress`: "  12.3 s  plan 0.612345  bound 0.583210  (within 4.8 %)".
fn progress_line(p: &pickmilp::solver::Progress) -> String {
    let mut line = format!("{:8.2} s  plan", p.seconds);
    if let Some(primal) = p.primal_bound {
        line.push_str(&format!(" {primal:.6}"));
        if let Some(dual) = p.dual_bound {
            let gap = pickmilp::solver::relative_gap(primal, dual);
            line.push_str(&format!(
                "  bound {dual:.6}  (within {})",
                pickmilp::solver::gap_percent(gap)
            ));
        }
    }
    line
}

/// The whole model's size and the solve's counters.
fn model_line(s: &pickmilp::solver::SolveStats) {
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
}
