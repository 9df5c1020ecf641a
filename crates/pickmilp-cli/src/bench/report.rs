//! `pickmilp bench report DIR`: a run's report written again from the rows it recorded.
//!
//! The tables, the statistics and the figures are code of this program, the rows are data:
//! when the report's code changes (a new test, a new figure), a run of hours need not be
//! repeated to read it the new way. The rows, `settings.json` and the instances are left as
//! they are; `summary.md` and `figures/` are written again, as the run would write them now.

use std::path::PathBuf;

use anyhow::anyhow;

use super::spec::RunRecord;
use super::{read_progress, read_rows, settings_of, summary, BenchError};

/// The options of `pickmilp bench report`.
#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// A run's directory (the `--out` of a run, or of `pickmilp bench merge`).
    dir: PathBuf,
}

/// Writes `DIR/summary.md` and `DIR/figures/` again; a directory that is no finished run is
/// `Invalid` (exit 2), I/O failures `Failed`.
pub fn run(args: &ReportArgs) -> Result<PathBuf, BenchError> {
    let dir = &args.dir;
    let record = RunRecord::read(dir)
        .map_err(BenchError::Invalid)?
        .ok_or_else(|| {
            BenchError::Invalid(anyhow!(
                "{} has no settings.json: not a directory of `pickmilp bench`",
                dir.display()
            ))
        })?;
    if let Some(shard) = record.shard {
        return Err(BenchError::Invalid(anyhow!(
            "{} is shard {} of a run: merge the shards (`pickmilp bench merge`) and report the merged directory",
            dir.display(),
            shard.label()
        )));
    }
    let rows = read_rows(&dir.join("results.csv"), false).map_err(BenchError::Invalid)?;
    if rows.is_empty() {
        return Err(BenchError::Invalid(anyhow!(
            "{} has no results.csv rows: nothing to report",
            dir.display()
        )));
    }
    let progress = read_progress(&dir.join("progress.csv")).map_err(BenchError::Invalid)?;
    let settings = settings_of(
        &record,
        record.command.clone(),
        record.machine.clone(),
        record.merged_from,
    )
    .map_err(BenchError::Invalid)?;
    summary::write_report(dir, &settings, &rows, &progress).map_err(BenchError::Failed)?;
    Ok(dir.join("summary.md"))
}
