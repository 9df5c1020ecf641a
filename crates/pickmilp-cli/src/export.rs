//! `pickmilp export`: the model as an LP or MPS file for any MILP solver.

use std::path::PathBuf;

use clap::ValueEnum;
use pickmilp::formulation::{self, ModelOptions};

use crate::args::{check_printed, ModelArg};
use crate::io::{load_scene, write_output, Failure, EXIT_FAILURE};

#[derive(Clone, Copy, ValueEnum)]
/// `--format`.
enum FormatArg {
    Lp,
    Mps,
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

/// `export`'s arguments.
#[derive(clap::Args)]
pub(crate) struct ExportArgs {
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
}

/// Builds the model and writes it.
pub(crate) fn run(args: ExportArgs) -> Result<(), Failure> {
    let ExportArgs {
        scene,
        model,
        format,
        out,
    } = args;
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
        FormatArg::Lp => pickmilp::milp::export::to_lp(&f.milp, &title),
        FormatArg::Mps => pickmilp::milp::export::to_mps(&f.milp, &title),
    };
    write_output(out.as_deref(), &text).map_err(|e| Failure {
        code: EXIT_FAILURE,
        message: format!("{e:#}"),
    })
}
