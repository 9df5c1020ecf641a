//! `pickmilp`: solve, check and export pick-and-place plans from the command line.
//!
//! Exit codes are part of the contract: 0 plan found and verified; 2 invalid input (the
//! message names the field and why); 3 proven infeasible; 4 no plan within the time limit;
//! 5 plan failed verification; 1 anything else (a backend failure).
//!
//! One file per subcommand; `io` and `args` hold what they share, and no subcommand uses
//! another (`cargo xtask layering` checks it).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod args;
mod bench;
mod check;
mod counts;
mod differential;
mod export;
mod io;
mod presets;
mod schema;
mod solve;
mod why;

use io::Failure;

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

#[derive(Subcommand)]
enum Command {
    /// Solve a scene and write the verified plan as JSON.
    Solve(solve::SolveArgs),
    /// Run the checks before a solve alone: exit 3 with the reasons when one proves that no
    /// plan exists.
    Why(why::WhyArgs),
    /// Verify a plan against a scene with the independent verifier.
    Check(check::CheckArgs),
    /// Write the model as an LP or MPS file for any MILP solver.
    Export(export::ExportArgs),
    /// Print the rows and columns of each equation group, for every model.
    Counts(counts::CountsArgs),
    /// List the bundled scenes.
    Presets,
    /// Print the JSON Schema of the scene or the plan format.
    Schema(schema::SchemaArgs),
    /// Reproduce the paper's evaluation: random instances, every model, figures and a summary.
    Bench(bench::BenchCli),
    /// Compare the default mode with the model as built on generated adversarial scenes; exit 1
    /// when any case disagrees (the shrunk scenes are written to OUT/disagreements/).
    Differential(differential::DifferentialArgs),
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Solve(args) => solve::run(args),
        Command::Why(args) => why::run(args),
        Command::Check(args) => check::run(args),
        Command::Export(args) => export::run(args),
        Command::Counts(args) => counts::run(args),
        Command::Presets => {
            presets::run();
            Ok(())
        }
        Command::Schema(args) => {
            schema::run(args);
            Ok(())
        }
        Command::Bench(args) => {
            let command = bench::recorded_command(&std::env::args().collect::<Vec<_>>());
            let summary = bench::run(args, command).map_err(|e| match e {
                bench::BenchError::Invalid(e) => Failure::invalid(format!("{e:#}")),
                bench::BenchError::Failed(e) => Failure::failed(format!("{e:#}")),
            })?;
            eprintln!("report written: {}", summary.display());
            Ok(())
        }
        Command::Differential(args) => {
            let counts = differential::run(args).map_err(|e| match e {
                differential::DifferentialError::Invalid(e) => Failure::invalid(format!("{e:#}")),
                differential::DifferentialError::Failed(e) => Failure::failed(format!("{e:#}")),
            })?;
            eprintln!("differential: {counts}");
            Ok(())
        }
    }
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
