//! `pickmilp bench merge OUT DIR…`: the shards of one run joined into the report a single run
//! would write.
//!
//! A merge is a claim that the report covers every solve of the settings exactly once, so it
//! checks before it writes: every directory a shard of the same settings (and the same
//! program and backend), every shard index once, every row a solve of the settings that
//! belongs to the shard that wrote it, none twice, none missing. The rows are written in the
//! order a single run (`--jobs 1`) makes them; the figures and `summary.md` come from the same
//! code as a single run's.

use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};

use super::rows::{Key, ProgressRow, ResultRow, PROGRESS_COLUMNS, RESULT_COLUMNS};
use super::spec::{self, RunRecord};
use super::{read_progress, read_results, settings_of, summary, BenchError};

/// The options of `pickmilp bench merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The merged report's directory (new, or without a `results.csv`).
    out: PathBuf,
    /// The shard directories, one per shard (`--out` of each `--shard K/N` run).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
}

/// One shard directory, read.
struct ShardDir {
    dir: PathBuf,
    record: RunRecord,
    rows: Vec<ResultRow>,
    progress: Vec<ProgressRow>,
}

/// Merges the shards; bad or incomplete shards are `Invalid` (exit 2), I/O failures `Failed`.
pub fn run(args: &MergeArgs) -> Result<PathBuf, BenchError> {
    let shards = read_shards(&args.dirs).map_err(BenchError::Invalid)?;
    let (first, rows, progress) = check(&shards).map_err(BenchError::Invalid)?;
    if args.out.join("results.csv").exists() {
        return Err(BenchError::Invalid(anyhow::anyhow!(
            "{} already holds a run's results.csv; merge into a new directory",
            args.out.display()
        )));
    }
    write(&args.out, &shards, first, &rows, &progress).map_err(BenchError::Failed)
}

fn read_shards(dirs: &[PathBuf]) -> anyhow::Result<Vec<ShardDir>> {
    dirs.iter()
        .map(|dir| {
            let record = RunRecord::read(dir)?.with_context(|| {
                format!(
                    "{} has no settings.json: not a directory of `pickmilp bench`",
                    dir.display()
                )
            })?;
            Ok(ShardDir {
                dir: dir.clone(),
                rows: read_results(&dir.join("results.csv"))?,
                progress: read_progress(&dir.join("progress.csv"))?,
                record,
            })
        })
        .collect()
}

/// Checks that the shards are one run, complete; returns the first record and the rows and
/// progress rows in the single run's order.
fn check(shards: &[ShardDir]) -> anyhow::Result<(&RunRecord, Vec<ResultRow>, Vec<ProgressRow>)> {
    let Some(first) = shards.first() else {
        bail!("no shard directories given");
    };
    let (count, by_index) = check_one_run(first, shards)?;
    let slots = first.record.spec.slots()?;
    let shard_of = spec::slots_by_shard(&slots, count);
    let found = rows_by_solve(shards, &shard_of, count)?;
    let missing: Vec<&spec::Slot> = slots
        .iter()
        .filter(|s| !found.contains_key(&s.key))
        .collect();
    if let Some(example) = missing.first() {
        let owner = shard_of.get(&example.key).copied().unwrap_or(0);
        bail!(
            "{} of {} solves are missing, e.g. {} of shard {owner}/{count} ({}): run that shard again, it resumes",
            missing.len(),
            slots.len(),
            describe(&example.key),
            by_index.get(&owner).map_or_else(String::new, |d| d.display().to_string())
        );
    }
    let rows: Vec<ResultRow> = slots
        .iter()
        .filter_map(|s| found.get(&s.key).map(|(r, _)| (*r).clone()))
        .collect();
    let mut progress_of: HashMap<&Key, Vec<&ProgressRow>> = HashMap::new();
    for s in shards {
        for p in &s.progress {
            progress_of.entry(&p.key).or_default().push(p);
        }
    }
    let progress: Vec<ProgressRow> = slots
        .iter()
        .flat_map(|s| progress_of.get(&s.key).into_iter().flatten())
        .map(|p| (*p).clone())
        .collect();
    Ok((&first.record, rows, progress))
}

/// Checks that the shards are the shards of one split of one run (same settings, program and
/// backend), each index once and none missing; the number of shards, and each shard's
/// directory by its index.
fn check_one_run<'a>(
    first: &ShardDir,
    shards: &'a [ShardDir],
) -> anyhow::Result<(usize, BTreeMap<usize, &'a Path>)> {
    let Some(count) = first.record.shard.map(|s| s.count) else {
        bail!(
            "{} is not a shard (it was run without --shard)",
            first.dir.display()
        );
    };
    let mut by_index: BTreeMap<usize, &Path> = BTreeMap::new();
    for s in shards {
        let r = &s.record;
        let Some(shard) = r.shard else {
            bail!(
                "{} is not a shard (it was run without --shard)",
                s.dir.display()
            );
        };
        if shard.count != count {
            bail!(
                "{} is shard {} but {} is one of {count}: shards of different splits",
                s.dir.display(),
                shard.label(),
                first.dir.display()
            );
        }
        if let Some(why) = r.spec.difference(&first.record.spec, true) {
            bail!(
                "{} and {} were run with different settings ({why})",
                first.dir.display(),
                s.dir.display()
            );
        }
        for (what, a, b) in [
            ("pickmilp", &first.record.pickmilp, &r.pickmilp),
            (
                "the backend",
                &first.record.solver_version,
                &r.solver_version,
            ),
        ] {
            if a != b {
                bail!(
                    "{} and {} were run with different versions of {what} ({a} and {b})",
                    first.dir.display(),
                    s.dir.display()
                );
            }
        }
        if let Some(other) = by_index.insert(shard.index, &s.dir) {
            bail!(
                "shard {} is given twice: {} and {}",
                shard.label(),
                other.display(),
                s.dir.display()
            );
        }
    }
    if let Some(k) = (0..count).find(|k| !by_index.contains_key(k)) {
        bail!("shard {k}/{count} is missing: give all {count} shard directories");
    }
    Ok((count, by_index))
}

/// Every shard's rows by their solve, each checked to be a solve of the run's settings, of the
/// shard that wrote it, and given once.
fn rows_by_solve<'a>(
    shards: &'a [ShardDir],
    shard_of: &HashMap<Key, usize>,
    count: usize,
) -> anyhow::Result<HashMap<Key, (&'a ResultRow, &'a Path)>> {
    let mut found: HashMap<Key, (&ResultRow, &Path)> = HashMap::new();
    for s in shards {
        let index = s.record.shard.map_or(0, |sh| sh.index);
        for row in &s.rows {
            let Some(&owner) = shard_of.get(&row.key) else {
                bail!(
                    "{}: the solve {} is not one of the run's settings",
                    s.dir.display(),
                    describe(&row.key)
                );
            };
            if owner != index {
                bail!(
                    "{}: the solve {} belongs to shard {owner}/{count}, not {index}/{count}",
                    s.dir.display(),
                    describe(&row.key)
                );
            }
            if let Some((_, other)) = found.insert(row.key.clone(), (row, &s.dir)) {
                bail!(
                    "the solve {} is in {} twice{}",
                    describe(&row.key),
                    s.dir.display(),
                    if other == s.dir.as_path() {
                        String::new()
                    } else {
                        format!(" (and in {})", other.display())
                    }
                );
            }
        }
    }
    Ok(found)
}

fn describe(key: &Key) -> String {
    format!(
        "{} N={} {} ({}) with {}",
        key.instance, key.steps, key.model, key.variant, key.solver
    )
}

fn write(
    out: &Path,
    shards: &[ShardDir],
    first: &RunRecord,
    rows: &[ResultRow],
    progress: &[ProgressRow],
) -> anyhow::Result<PathBuf> {
    let instances = out.join("instances");
    fs::create_dir_all(&instances).with_context(|| format!("cannot create {}", out.display()))?;
    for s in shards {
        let dir = s.dir.join("instances");
        let Ok(entries) = fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries {
            let entry = entry?;
            let to = instances.join(entry.file_name());
            let text = fs::read(entry.path())?;
            if to.exists() && fs::read(&to)? != text {
                bail!(
                    "{} differs between the shards",
                    Path::new("instances").join(entry.file_name()).display()
                );
            }
            fs::write(&to, text)?;
        }
    }
    let mut results = RESULT_COLUMNS.join(",") + "\n";
    for r in rows {
        results.push_str(&r.to_csv());
        results.push('\n');
    }
    fs::write(out.join("results.csv"), results)?;
    let mut text = PROGRESS_COLUMNS.join(",") + "\n";
    for p in progress {
        text.push_str(&p.to_csv());
        text.push('\n');
    }
    fs::write(out.join("progress.csv"), text)?;
    let mut machines: Vec<&str> = shards.iter().map(|s| s.record.machine.as_str()).collect();
    machines.sort_unstable();
    machines.dedup();
    let count = shards.len();
    let command = spec::single_run_command(&first.command, out);
    let mut record = first.clone();
    record.shard = None;
    record.jobs = shards.iter().map(|s| s.record.jobs).max().unwrap_or(1);
    record.machine = machines.join("; ");
    record.command = command.clone();
    record.merged_from = Some(count);
    record.write(out)?;
    let settings = settings_of(&record, command, record.machine.clone(), Some(count))?;
    summary::write_report(out, &settings, rows, progress)?;
    Ok(out.join("summary.md"))
}
