//! The solve settings a share link carries after its scene (`document::share`): the model,
//! whether the Hard models are built as printed, the solver, the fast mode and the time
//! limit, so that a class opens the scene solved the way its teacher solved it.
//!
//! Reading is strict, as for scenes: an unknown key or a bad value is an error that names
//! it, and nothing of the link's settings is taken then. A solver this build lacks (HiGHS
//! natively named in a browser, or the browser's HiGHS natively) is replaced by the
//! corresponding one, and the caller is told so.

use pickmilp::{Model, SolveOptions, SolverKind};

use super::job::{solver_available, SolveSettings, MAX_TIME_LIMIT_SECS};

/// The keys, in the order a link writes them.
pub const LINK_KEYS: &[&str] = &["model", "printed-hard", "solver", "fast", "time-limit"];

/// What reading a link's settings gave.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSettings {
    /// The settings to use.
    pub settings: SolveSettings,
    /// What the link asked for that this build cannot give, and what it gets instead.
    pub note: Option<String>,
}

impl SolveSettings {
    /// The `(key, value)` pairs a share link carries for these settings.
    pub fn link_params(&self) -> Vec<(&'static str, String)> {
        let flag = |b: bool| if b { "1" } else { "0" }.to_owned();
        vec![
            ("model", self.model.name().to_owned()),
            ("printed-hard", flag(self.printed_hard)),
            ("solver", self.solver.name().to_owned()),
            ("fast", flag(self.fast)),
            ("time-limit", format!("{}", self.time_limit_secs)),
        ]
    }

    /// These settings with what `params` (a link's pairs) sets; an error names the first
    /// unknown key or bad value.
    pub fn with_link_params(&self, params: &[(String, String)]) -> Result<LinkSettings, String> {
        let mut settings = self.clone();
        let mut note = None;
        for (key, value) in params {
            let bad = |what: &str| format!("the link's {key}: {what}, got '{value}'");
            match key.as_str() {
                "model" => {
                    settings.model = Model::from_name(value)
                        .ok_or_else(|| bad("one of baseline, hard, hard-soft"))?;
                }
                "printed-hard" => {
                    settings.printed_hard = flag(value).ok_or_else(|| bad("0 or 1"))?
                }
                "fast" => settings.fast = flag(value).ok_or_else(|| bad("0 or 1"))?,
                "solver" => {
                    let asked = SolverKind::from_name(value)
                        .ok_or_else(|| bad("one of highs, highs-wasm, microlp, cbc"))?;
                    let (solver, replaced) = available_as(asked);
                    settings.solver = solver;
                    if replaced {
                        note = Some(format!(
                            "the link's solver {} is not in this build: {} instead",
                            asked.name(),
                            solver.name()
                        ));
                    }
                }
                "time-limit" => {
                    let secs: f64 = value.parse().map_err(|_| bad("a number of seconds"))?;
                    SolveOptions::check_time_limit(secs)
                        .map_err(|why| format!("the link's {key} {why}"))?;
                    if secs > MAX_TIME_LIMIT_SECS {
                        return Err(bad(&format!("at most {MAX_TIME_LIMIT_SECS} s")));
                    }
                    settings.time_limit_secs = secs;
                }
                _ => {
                    return Err(format!(
                        "the link's setting '{key}' is unknown (the settings are {})",
                        LINK_KEYS.join(", ")
                    ))
                }
            }
        }
        Ok(LinkSettings { settings, note })
    }
}

/// `0` or `1`.
fn flag(value: &str) -> Option<bool> {
    match value {
        "0" => Some(false),
        "1" => Some(true),
        _ => None,
    }
}

/// `asked` if this build has it; otherwise the same solver as this build has it (HiGHS
/// natively for the browser's, and back) or the build's default, and `true`.
fn available_as(asked: SolverKind) -> (SolverKind, bool) {
    if solver_available(asked) {
        return (asked, false);
    }
    let twin = match asked {
        SolverKind::Highs => SolverKind::HighsWasm,
        SolverKind::HighsWasm => SolverKind::Highs,
        other => other,
    };
    if solver_available(twin) {
        (twin, true)
    } else {
        (super::job::default_solver(), true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(list: &[(&str, &str)]) -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect()
    }

    #[test]
    fn settings_round_trip_through_a_link() {
        let settings = SolveSettings {
            model: Model::Baseline,
            printed_hard: true,
            solver: SolverKind::Microlp,
            fast: false,
            time_limit_secs: 12.5,
            ..SolveSettings::default()
        };
        let params: Vec<(String, String)> = settings
            .link_params()
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect();
        assert_eq!(
            params.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>(),
            LINK_KEYS
        );
        let read = SolveSettings::default()
            .with_link_params(&params)
            .expect("reads back");
        assert_eq!(read.settings, settings);
        assert_eq!(read.note, None);
    }

    #[test]
    fn a_bad_setting_is_named_and_an_absent_one_kept() {
        let base = SolveSettings::default();
        for (list, expected) in [
            (
                vec![("model", "hardest")],
                "the link's model: one of baseline",
            ),
            (vec![("fast", "yes")], "the link's fast: 0 or 1, got 'yes'"),
            (vec![("time-limit", "-3")], "the link's time-limit"),
            (vec![("time-limit", "1e9")], "at most 3600 s"),
            (
                vec![("colour", "red")],
                "the link's setting 'colour' is unknown",
            ),
        ] {
            let err = base.with_link_params(&pairs(&list)).expect_err("refused");
            assert!(err.contains(expected), "{list:?}: {err}");
        }
        let read = base
            .with_link_params(&pairs(&[("model", "hard-soft")]))
            .expect("valid");
        assert_eq!(read.settings.model, Model::HardSoft);
        assert_eq!(read.settings.fast, base.fast);
    }

    #[test]
    fn a_solver_this_build_lacks_is_replaced_and_said() {
        // Natively the browser's HiGHS is never available.
        let read = SolveSettings::default()
            .with_link_params(&pairs(&[("solver", "highs-wasm")]))
            .expect("valid");
        assert!(solver_available(read.settings.solver));
        assert!(read
            .note
            .expect("said")
            .contains("highs-wasm is not in this build"));
    }
}
