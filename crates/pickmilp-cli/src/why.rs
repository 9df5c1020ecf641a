//! `pickmilp why`: the checks that run before a solve in the default mode, alone. Each one
//! that fires is a proof that no plan exists (`pickmilp::why::explain`); none firing proves
//! nothing, and says so. `pickmilp solve --plain` skips them: it solves the model as built.

use std::path::PathBuf;

use crate::io::{scene_or_default, Failure, EXIT_INFEASIBLE};

/// `why`'s arguments.
#[derive(clap::Args)]
pub(crate) struct WhyArgs {
    /// Scene file (pickmilp-scene/1); the bundled default scene when left out.
    scene: Option<PathBuf>,
    /// Use a bundled scene instead of a file (see `pickmilp presets`).
    #[arg(long, conflicts_with = "scene")]
    preset: Option<String>,
}

/// Exit 3 with every reason when a check proves the scene infeasible; 0 when none does.
pub(crate) fn run(args: WhyArgs) -> Result<(), Failure> {
    let scene = scene_or_default(args.scene.as_deref(), args.preset.as_deref())?;
    let reasons = pickmilp::why::explain::explain(&scene);
    if reasons.is_empty() {
        eprintln!(
            "{}: no check before the solve proves it infeasible (that is no proof that a plan exists: `pickmilp solve` decides)",
            scene.name
        );
        return Ok(());
    }
    Err(Failure {
        code: EXIT_INFEASIBLE,
        message: format!(
            "no plan exists:\n  {}",
            reasons
                .iter()
                .map(|r| r.message.as_str())
                .collect::<Vec<_>>()
                .join("\n  ")
        ),
    })
}
