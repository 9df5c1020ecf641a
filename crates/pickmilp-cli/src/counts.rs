//! `pickmilp counts`: the rows and columns of each equation group, for every model.

use std::path::PathBuf;

use pickmilp::formulation::{self, ModelOptions};
use pickmilp::milp::Model;
use pickmilp::scene::Scene;

use crate::io::{scene_or_default, Failure};

/// `counts`' arguments.
#[derive(clap::Args)]
pub(crate) struct CountsArgs {
    /// Scene file; the bundled default scene when left out.
    scene: Option<PathBuf>,
}

/// Prints the table.
pub(crate) fn run(args: CountsArgs) -> Result<(), Failure> {
    let scene = scene_or_default(args.scene.as_deref(), None)?;
    print_counts(&scene).map_err(Failure::invalid)
}

fn print_counts(scene: &Scene) -> Result<(), pickmilp::scene::SceneError> {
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
