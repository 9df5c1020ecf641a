//! What a bench run solves, written down: the settings that define its solves (`RunSpec`),
//! the one enumeration of those solves (`RunSpec::slots`), the split into shards, and the
//! record every run leaves in `settings.json`.
//!
//! A run at the paper's size does not fit one machine, so it is cut into shards that
//! run anywhere (a Slurm array, GNU parallel over hosts) and are merged afterwards. For the
//! merge to be a proof that nothing is missing, the set of solves must be a function of the
//! settings alone, and the shard of a solve a function of the solve alone: both are computed
//! here from `settings.json`, never from the machine that ran it.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{bail, Context};
use pickmilp::formulation::{Model, ModelOptions};
use pickmilp::scene::instances::{generate, instance_seed, with_grippers, PAPER_RANGES};
use pickmilp::scene::tables::{self, MAX_TABLE_DELIVERIES, MAX_TABLE_GRIPPERS};
use pickmilp_harness::rearrangement::{self, Family};
use serde::{Deserialize, Serialize};

use super::rows::Key;
use super::Variant;

/// The `format` of `settings.json`.
pub const RUN_FORMAT: &str = "pickmilp-bench-run/1";

/// The settings that decide which solves a run makes and how: two runs with equal specs
/// solve the same instances with the same models, limits and backend.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// `paper`, `table`, or a rearrangement family's name.
    pub family: String,
    /// Numbers of deliveries (a family's own for a family).
    pub deliveries: Vec<usize>,
    /// Instances per number of deliveries.
    pub instances: usize,
    /// Grippers of every paper instance.
    pub grippers: usize,
    /// Model names, in the order given.
    pub models: Vec<String>,
    /// Variant names, in the order given.
    pub variants: Vec<String>,
    /// Backend name.
    pub solver: String,
    /// The backend's own techniques: its defaults or the paper's settings (`--settings`).
    #[serde(default)]
    pub settings: pickmilp::solver::SolverProfile,
    /// Threads per solve.
    pub threads: usize,
    /// Time limit per solve (s).
    pub time_limit: f64,
    /// Relative MIP gap.
    pub mip_gap: f64,
    /// N_stp per delivery, when no sweep is run.
    pub steps_per_delivery: Option<u64>,
    /// The horizons of a sweep.
    pub sweep_steps: Option<Vec<u64>>,
    /// Base seed of the instance generator.
    pub seed: u64,
}

/// The fields of a spec a resumed run may change without a new directory: it may solve more
/// (models, variants, instances, numbers of deliveries), never differently.
const GROWABLE_FIELDS: &[&str] = &["models", "variants", "instances", "deliveries"];

/// One solve of a run, before its scene is drawn.
#[derive(Clone, Debug)]
pub struct Slot {
    /// Which solve.
    pub key: Key,
    /// Number of deliveries.
    pub deliveries: usize,
    /// The instance's own seed.
    pub instance_seed: u64,
    /// The model.
    pub model: Model,
    /// The variant.
    pub variant: Variant,
}

impl Slot {
    /// The file of its instance under `instances/`.
    pub fn instance_file(&self) -> String {
        format!("{}-n{}.json", self.key.instance, self.key.steps)
    }

    /// Its instance's scene, drawn again from the seed.
    pub fn scene(&self, spec: &RunSpec) -> anyhow::Result<pickmilp::Scene> {
        if spec.family == TABLE_FAMILY {
            let mut scene = tables::generate(self.deliveries, spec.grippers, self.instance_seed)
                .with_context(|| {
                    format!(
                        "a table has 1 to {MAX_TABLE_DELIVERIES} deliveries and 1 to {MAX_TABLE_GRIPPERS} grippers"
                    )
                })?;
            scene.planning.steps = self.key.steps;
            return Ok(scene);
        }
        Ok(match family_of(&spec.family)? {
            Some(f) => rearrangement::generate(f, self.instance_seed, self.key.steps),
            None => with_grippers(
                generate(
                    self.deliveries,
                    self.instance_seed,
                    Some(self.key.steps),
                    &PAPER_RANGES,
                ),
                spec.grippers,
            ),
        })
    }

    /// How its model is built.
    pub fn model_options(&self) -> ModelOptions {
        ModelOptions {
            model: self.model,
            printed_hard: self.variant == Variant::Printed,
            tightened: matches!(self.variant, Variant::Tight | Variant::Lex),
            horizon: None,
        }
    }
}

/// The name of the large tables' family ([`tables`]): the paper's layout set with many boxes.
pub const TABLE_FAMILY: &str = "table";

/// The rearrangement family named `name` (`None` for `paper` and [`TABLE_FAMILY`]).
pub fn family_of(name: &str) -> anyhow::Result<Option<Family>> {
    match name {
        "paper" | TABLE_FAMILY => Ok(None),
        other => [Family::Swap, Family::Ring, Family::Blocked]
            .into_iter()
            .find(|f| f.name() == other)
            .map(Some)
            .with_context(|| format!("family: unknown family {other:?}")),
    }
}

impl RunSpec {
    /// Every solve of the run, in the order a single run makes them: per number of
    /// deliveries, instance, horizon, model, variant. The Baseline has no equation of its own
    /// that is read differently: `printed` runs it as `fixed`, once.
    pub fn slots(&self) -> anyhow::Result<Vec<Slot>> {
        let family = family_of(&self.family)?;
        let models: Vec<Model> = self
            .models
            .iter()
            .map(|m| Model::from_name(m).with_context(|| format!("models: unknown model {m:?}")))
            .collect::<anyhow::Result<_>>()?;
        let variants: Vec<Variant> = self
            .variants
            .iter()
            .map(|v| {
                Variant::from_name(v).with_context(|| format!("variants: unknown variant {v:?}"))
            })
            .collect::<anyhow::Result<_>>()?;
        let mut slots = Vec::new();
        for &d in &self.deliveries {
            let steps_list: Vec<u64> = match (&self.sweep_steps, self.steps_per_delivery) {
                (Some(sweep), _) => sweep.clone(),
                (None, Some(per)) => vec![per * d as u64],
                (None, None) => bail!("settings: neither steps_per_delivery nor sweep_steps"),
            };
            for i in 0..self.instances {
                let seed = instance_seed(self.seed, d, i);
                let instance = match family {
                    None if self.family == TABLE_FAMILY => {
                        format!("table-g{}-d{d}-i{i:03}", self.grippers)
                    }
                    Some(f) => format!("{}-i{i:03}", f.name()),
                    None if self.grippers == 1 => format!("d{d}-i{i:03}"),
                    None => format!("g{}-d{d}-i{i:03}", self.grippers),
                };
                for &steps in &steps_list {
                    for &model in &models {
                        for &variant in &variants {
                            let variant = match variant {
                                Variant::Printed if model == Model::Baseline => {
                                    if variants.contains(&Variant::Fixed) {
                                        continue;
                                    }
                                    Variant::Fixed
                                }
                                v => v,
                            };
                            slots.push(Slot {
                                key: Key {
                                    instance: instance.clone(),
                                    steps,
                                    model: model.name().into(),
                                    variant: variant.name().into(),
                                    solver: self.solver.clone(),
                                },
                                deliveries: d,
                                instance_seed: seed,
                                model,
                                variant,
                            });
                        }
                    }
                }
            }
        }
        Ok(slots)
    }

    /// The first field in which `self` (this run) differs from `earlier` (the run that wrote
    /// the directory), as "field: earlier → now"; the growable fields count only when
    /// `strict`.
    pub fn difference(&self, earlier: &RunSpec, strict: bool) -> Option<String> {
        let now = serde_json::to_value(self).ok()?;
        let before = serde_json::to_value(earlier).ok()?;
        let (serde_json::Value::Object(now), serde_json::Value::Object(before)) = (now, before)
        else {
            return None;
        };
        now.iter().find_map(|(field, value)| {
            let old = before.get(field).unwrap_or(&serde_json::Value::Null);
            (old != value && (strict || !GROWABLE_FIELDS.contains(&field.as_str())))
                .then(|| format!("{field}: {old} → {value}"))
        })
    }
}

/// Shard `index` of `count`: `--shard K/N`, K counted from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, in 0..count.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("must be K/N (shard K of N, K from 0), got {text:?}"))?;
        let (index, count): (usize, usize) = match (k.trim().parse(), n.trim().parse()) {
            (Ok(k), Ok(n)) => (k, n),
            _ => return Err(format!("K and N must be whole numbers, got {text:?}")),
        };
        if count == 0 || index >= count {
            return Err(format!("needs N ≥ 1 and 0 ≤ K < N, got {text:?}"));
        }
        Ok(Shard { index, count })
    }

    /// `K/N`.
    pub fn label(self) -> String {
        format!("{}/{}", self.index, self.count)
    }
}

/// FNV-1a, 64 bits, written out: a hash that is the same on every machine and every build
/// (std's hashers are seeded or may change between releases).
fn fnv1a(text: &str) -> u64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    text.bytes()
        .fold(OFFSET_BASIS, |h, b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// The shard of every slot, for `count` shards: the slots ordered by the hash of their key
/// (instance, horizon, model, variant) are dealt out in turn, so each shard gets ⌊n/N⌋ or
/// ⌈n/N⌉ solves with the models mixed (one model's slow solves do not pile up in one shard),
/// and the split depends on the settings alone.
pub fn shard_of_slots(slots: &[Slot], count: usize) -> Vec<usize> {
    let mut order: Vec<(u64, usize)> = slots
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let k = &s.key;
            (
                fnv1a(&format!(
                    "{}|{}|{}|{}",
                    k.instance, k.steps, k.model, k.variant
                )),
                i,
            )
        })
        .collect();
    order.sort_unstable();
    let mut shard = vec![0; slots.len()];
    for (position, &(_, i)) in order.iter().enumerate() {
        shard[i] = position % count.max(1);
    }
    shard
}

/// What every run writes to `settings.json`: its spec, its shard, and where and how it ran.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunRecord {
    /// [`RUN_FORMAT`].
    pub format: String,
    /// This program's version.
    pub pickmilp: String,
    /// The backend's name and version.
    pub solver_version: String,
    /// What the run solves.
    pub spec: RunSpec,
    /// The shard, if the run is one.
    pub shard: Option<Shard>,
    /// Solves run at once.
    pub jobs: usize,
    /// The machine.
    pub machine: String,
    /// The command line.
    pub command: String,
    /// For a run joined by `pickmilp bench merge`: how many shards it was joined from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_from: Option<usize>,
}

impl RunRecord {
    /// Reads `DIR/settings.json`, if there is one.
    pub fn read(dir: &Path) -> anyhow::Result<Option<RunRecord>> {
        let path = dir.join("settings.json");
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let record: RunRecord = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a bench run's settings", path.display()))?;
        if record.format != RUN_FORMAT {
            bail!(
                "{}: format {:?}, this version reads {RUN_FORMAT:?}",
                path.display(),
                record.format
            );
        }
        Ok(Some(record))
    }

    /// Writes `DIR/settings.json`.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        let path = dir.join("settings.json");
        let text = serde_json::to_string_pretty(self)?;
        std::fs::write(&path, text + "\n")
            .with_context(|| format!("cannot write {}", path.display()))
    }
}

/// The command line as a report records it: the program named by its path in the repository
/// (`target/release/pickmilp` for a cargo build of either profile, wherever its target
/// directory is), not by where it sits on one machine; the arguments as given.
pub fn recorded_command(args: &[String]) -> String {
    let program = args.first().map(Path::new);
    let name = program
        .and_then(|p| p.file_name())
        .map_or("pickmilp".into(), |n| n.to_string_lossy().into_owned());
    let profile = program
        .and_then(|p| p.parent())
        .and_then(|p| p.file_name())
        .map(|p| p.to_string_lossy().into_owned())
        .filter(|p| p == "release" || p == "debug");
    let program = match profile {
        Some(profile) => format!("target/{profile}/{name}"),
        None => name,
    };
    std::iter::once(program)
        .chain(args.iter().skip(1).cloned())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The command line of one shard with `--shard` taken out and `--out` made `out`: the single
/// run the shard is part of.
pub fn single_run_command(command: &str, out: &Path) -> String {
    let mut words = command.split_whitespace();
    let mut kept = Vec::new();
    let out = out.display().to_string();
    while let Some(w) = words.next() {
        if w == "--shard" {
            words.next();
        } else if w == "--out" {
            words.next();
            kept.push("--out".to_string());
            kept.push(out.clone());
        } else if w.starts_with("--out=") {
            kept.push(format!("--out={out}"));
        } else if !w.starts_with("--shard=") {
            kept.push(w.to_string());
        }
    }
    kept.join(" ")
}

/// The slots of each shard, by index.
pub fn slots_by_shard(slots: &[Slot], count: usize) -> HashMap<Key, usize> {
    slots
        .iter()
        .zip(shard_of_slots(slots, count))
        .map(|(s, k)| (s.key.clone(), k))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recorded_command_names_the_program_by_its_path_in_the_repository() {
        let words = |s: &str| s.split(' ').map(String::from).collect::<Vec<_>>();
        assert_eq!(
            recorded_command(&words("/home/me/build/release/pickmilp bench --out X")),
            "target/release/pickmilp bench --out X"
        );
        assert_eq!(
            recorded_command(&words("./target/debug/pickmilp bench")),
            "target/debug/pickmilp bench"
        );
        assert_eq!(
            recorded_command(&words("/usr/local/bin/pickmilp bench")),
            "pickmilp bench"
        );
    }

    fn spec() -> RunSpec {
        RunSpec {
            family: "paper".into(),
            deliveries: vec![2, 3],
            instances: 5,
            grippers: 1,
            models: vec!["baseline".into(), "hard".into(), "hard-soft".into()],
            variants: vec!["fixed".into(), "printed".into()],
            solver: "highs".into(),
            settings: pickmilp::solver::SolverProfile::Default,
            threads: 1,
            time_limit: 300.0,
            mip_gap: 1e-4,
            steps_per_delivery: Some(15),
            sweep_steps: None,
            seed: 1,
        }
    }

    #[test]
    fn slots_follow_the_single_runs_order_and_run_the_baseline_once() {
        let slots = spec().slots().expect("slots");
        // 2 sizes x 5 instances x (baseline + 2 x 2).
        assert_eq!(slots.len(), 2 * 5 * 5);
        assert_eq!(slots[0].key.instance, "d2-i000");
        assert_eq!(slots[0].key.steps, 30);
        assert_eq!(slots[0].key.model, "baseline");
        assert_eq!(slots[1].key.variant, "fixed");
        assert_eq!(slots[2].key.variant, "printed");
        assert_eq!(slots[49].key.instance, "d3-i004");
    }

    #[test]
    fn shards_are_balanced_disjoint_and_stable() {
        let slots = spec().slots().expect("slots");
        for count in [1, 2, 3, 7] {
            let shard = shard_of_slots(&slots, count);
            for k in 0..count {
                let n = shard.iter().filter(|&&s| s == k).count();
                assert!(
                    n == slots.len() / count || n == slots.len().div_ceil(count),
                    "shard {k}/{count} has {n} of {}",
                    slots.len()
                );
            }
        }
        // The split is a function of the keys, by a hash that is the same on every machine:
        // these are FNV-1a's published 64-bit test vectors.
        assert_eq!(fnv1a(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a("a"), 0xaf63_dc4c_8601_ec8c);
        // Every model turns up in both halves of a two-way split.
        let shard = shard_of_slots(&slots, 2);
        for model in ["baseline", "hard", "hard-soft"] {
            for k in 0..2 {
                assert!(slots
                    .iter()
                    .zip(&shard)
                    .any(|(s, &sk)| sk == k && s.key.model == model));
            }
        }
    }

    #[test]
    fn shard_arguments_are_checked() {
        assert_eq!(Shard::parse("1/3"), Ok(Shard { index: 1, count: 3 }));
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert!(Shard::parse("1").is_err());
        assert!(Shard::parse("a/2").is_err());
    }

    #[test]
    fn a_resume_may_grow_the_run_but_not_change_it() {
        let before = spec();
        let mut more = spec();
        more.instances = 10;
        assert_eq!(more.difference(&before, false), None);
        assert!(more.difference(&before, true).is_some());
        let mut other = spec();
        other.time_limit = 60.0;
        let why = other.difference(&before, false).expect("differs");
        assert!(why.starts_with("time_limit"), "{why}");
    }

    #[test]
    fn the_shard_is_taken_out_of_the_command() {
        assert_eq!(
            single_run_command(
                "pickmilp bench --shard 1/4 --out x/s1 --shard=2/4",
                Path::new("x/all")
            ),
            "pickmilp bench --out x/all"
        );
    }
}
