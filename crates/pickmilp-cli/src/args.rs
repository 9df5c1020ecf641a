//! The arguments several subcommands share: the model and the solver.

use clap::ValueEnum;
use pickmilp::milp::Model;
use pickmilp::solver::{SolverKind, SolverProfile};

use crate::io::Failure;

#[derive(Clone, Copy, Debug, ValueEnum)]
/// `--model`.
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
/// `--solver`.
pub(crate) enum SolverArg {
    Highs,
    Microlp,
    /// CBC (builds with the `cbc` feature, the CLI's default).
    Cbc,
}

impl From<SolverArg> for SolverKind {
    fn from(s: SolverArg) -> SolverKind {
        match s {
            SolverArg::Highs => SolverKind::Highs,
            SolverArg::Microlp => SolverKind::Microlp,
            SolverArg::Cbc => SolverKind::Cbc,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
/// `--settings`.
pub(crate) enum ProfileArg {
    /// The backend's defaults.
    Default,
    /// The paper's: cuts, feasibility pump and primal heuristics off, as far as the backend
    /// lets one turn them off (the solve says what stayed on).
    Paper,
}

impl From<ProfileArg> for SolverProfile {
    fn from(p: ProfileArg) -> SolverProfile {
        match p {
            ProfileArg::Default => SolverProfile::Default,
            ProfileArg::Paper => SolverProfile::Paper,
        }
    }
}

/// The backend of `--solver`, refused with the option's name when this build lacks it.
pub(crate) fn solver_of(arg: Option<SolverArg>) -> Result<SolverKind, Failure> {
    let kind = arg.map_or_else(SolverKind::default_for_build, SolverKind::from);
    if kind.is_available() {
        Ok(kind)
    } else {
        Err(Failure::invalid(format!(
            "--solver: {} is not part of this build (build the CLI with its `{}` feature)",
            kind.name(),
            kind.name()
        )))
    }
}

/// Refuses `--threads N` (N > 1) for a backend that solves on one thread (its capabilities say
/// so), rather than running it on one thread while the report says N; `Err` says why.
pub(crate) fn check_threads(kind: SolverKind, threads: usize) -> Result<(), String> {
    kind.check_threads(threads).map_err(|why| {
        format!("--threads {threads}: {why}; leave --threads out or use --solver highs")
    })
}

/// How `solve` builds and solves the model.
#[derive(clap::Args)]
pub(crate) struct ModelArgs {
    /// The model (default: hard, the paper's Hard model with the pick/place fix).
    #[arg(long, value_enum, default_value = "hard")]
    pub(crate) model: ModelArg,
    /// Build the Hard models' own equations (31)–(33) exactly as printed (links at carry steps
    /// only, which leaves the pick/place gap open; J_route weight 1) and solve the model as
    /// built, without the checks before the solve (implies --plain). Not for the Baseline,
    /// which has none of its own; Eq. (7) keeps this project's reading in every model, since
    /// as printed it admits no grasp.
    #[arg(long)]
    pub(crate) printed_hard: bool,
    /// Solve the model as built, without the fast exact mode (the checks before the solve,
    /// bounds from distances and speeds, a constructive plan as the MIP start, the horizon cut
    /// to its completion step). Both give the same optimum; the fast mode is the default
    /// because it is faster. `pickmilp why` runs the checks alone.
    #[arg(long)]
    pub(crate) plain: bool,
    /// Find the earliest completion step first (bisection on feasibility), then the shortest
    /// motion at that step (exact).
    #[arg(long, conflicts_with_all = ["plain", "printed_hard"])]
    pub(crate) lexicographic: bool,
}

/// Refuses `--printed-hard` with the Baseline, which has no printed variant of its own.
pub(crate) fn check_printed(model: ModelArg, printed_hard: bool) -> Result<(), Failure> {
    if printed_hard && matches!(model, ModelArg::Baseline) {
        return Err(Failure::invalid(
            "--printed-hard: the Baseline has no equation of its own that this project reads differently (Eq. 7 is read the same way in every model); use it with --model hard or hard-soft",
        ));
    }
    Ok(())
}

impl ModelArgs {
    /// Whether the fast exact mode applies: not asked away, and not the printed model.
    pub(crate) fn is_fast(&self) -> bool {
        !self.plain && !self.printed_hard
    }
}
