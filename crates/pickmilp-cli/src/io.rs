//! What every subcommand shares: the exit codes, [`Failure`] (an error with its exit code),
//! reading scenes and writing outputs.

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use pickmilp::scene::presets::{preset, DEFAULT_PRESET, PRESETS};
use pickmilp::scene::Scene;

/// Exit code: invalid input.
pub(crate) const EXIT_INVALID: u8 = 2;
/// Exit code: proven infeasible.
pub(crate) const EXIT_INFEASIBLE: u8 = 3;
/// Exit code: no plan within the time limit.
pub(crate) const EXIT_NO_PLAN: u8 = 4;
/// Exit code: the plan failed verification.
pub(crate) const EXIT_UNVERIFIED: u8 = 5;
/// Exit code: the backend failed.
pub(crate) const EXIT_FAILURE: u8 = 1;

/// An error with the exit code it maps to.
pub(crate) struct Failure {
    /// The process's exit code.
    pub(crate) code: u8,
    /// What to print after `error: `.
    pub(crate) message: String,
}

impl Failure {
    /// A failure of the backend or the file system (exit 1).
    pub(crate) fn failed(message: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_FAILURE,
            message: message.to_string(),
        }
    }

    /// Invalid input (exit 2).
    pub(crate) fn invalid(message: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_INVALID,
            message: message.to_string(),
        }
    }
}

/// The text of `path`; an unreadable file is invalid input.
pub(crate) fn read_text(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path)
        .map_err(|e| Failure::invalid(format!("cannot read {}: {e}", path.display())))
}

/// The scene in `path`, validated.
pub(crate) fn load_scene(path: &Path) -> Result<Scene, Failure> {
    let text = read_text(path)?;
    Scene::from_json(&text).map_err(|e| Failure::invalid(format!("{}: {e}", path.display())))
}

/// The scene in `path`, else the bundled scene `preset_name`, else the default scene.
pub(crate) fn scene_or_default(
    path: Option<&Path>,
    preset_name: Option<&str>,
) -> Result<Scene, Failure> {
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

/// Writes `text` to `out`, or to standard output with a final newline.
pub(crate) fn write_output(out: Option<&Path>, text: &str) -> anyhow::Result<()> {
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
