//! `pickmilp check`: verify a plan file against a scene with the independent verifier.

use std::path::PathBuf;

use pickmilp::plan::Plan;

use crate::io::{load_scene, read_text, Failure, EXIT_UNVERIFIED};

/// `check`'s arguments.
#[derive(clap::Args)]
pub(crate) struct CheckArgs {
    /// Scene file.
    scene: PathBuf,
    /// Plan file (pickmilp-plan/1).
    plan: PathBuf,
}

/// Exit 0 when the plan is valid, 5 with every violation when not.
pub(crate) fn run(args: CheckArgs) -> Result<(), Failure> {
    let CheckArgs { scene, plan } = args;
    let scene = load_scene(&scene)?;
    let text = read_text(&plan)?;
    let plan = Plan::from_json(&text).map_err(|e| Failure::invalid(format!("plan file: {e}")))?;
    let verdict = pickmilp::verify(&scene, &plan);
    if verdict.is_valid() {
        eprintln!("plan is valid: collision-free, within limits, every delivery on its target");
        Ok(())
    } else {
        let lines: Vec<String> = verdict.violations.iter().map(ToString::to_string).collect();
        Err(Failure {
            code: EXIT_UNVERIFIED,
            message: format!("plan is not valid:\n  {}", lines.join("\n  ")),
        })
    }
}
