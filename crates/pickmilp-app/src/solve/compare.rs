//! A comparison of the models as data: which models, with which settings, and what each
//! solve gave. The app runs it (`app::compare`); the Compare tab draws it.

use pickmilp::{Model, Plan, Scene};

use super::job::SolveSettings;

/// One model of a comparison and, once its solve ended, what it gave.
#[derive(Clone, Debug)]
pub struct CompareEntry {
    /// How it is solved.
    pub settings: SolveSettings,
    /// The outcome as the core returned it (a refused plan keeps its steps here, for the
    /// rejected-plan mode only), or why the solve did not end with one.
    pub outcome: Option<Result<Plan, String>>,
}

impl CompareEntry {
    /// The model's name in the table, e.g. `Hard (as printed)`.
    pub fn label(&self) -> String {
        model_label(self.settings.model, self.settings.printed_hard)
    }

    /// The outcome's plan if the verifier accepted it.
    pub fn verified_plan(&self) -> Option<&Plan> {
        match &self.outcome {
            Some(Ok(plan)) if plan.verified => Some(plan),
            _ => None,
        }
    }
}

/// The table's name of a model.
pub fn model_label(model: Model, printed: bool) -> String {
    let name = match model {
        Model::Baseline => "Baseline",
        Model::Hard => "Hard",
        Model::HardSoft => "Hard+Soft",
    };
    if printed && model != Model::Baseline {
        format!("{name} (as printed)")
    } else {
        name.to_string()
    }
}

/// A comparison of the models on one scene.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The scene compared (an edit makes the comparison stale, as it does a plan).
    pub scene: Scene,
    /// The models, in the order they are solved.
    pub entries: Vec<CompareEntry>,
    /// The entry being solved.
    pub running: Option<usize>,
    /// Whether the user cancelled it (the entries not solved stay empty).
    pub cancelled: bool,
}

impl Comparison {
    /// The models to compare with `base`'s solver, fast mode and time limit: the three
    /// models as this project builds them, then, if `printed`, the Hard models as printed.
    pub fn new(scene: Scene, base: &SolveSettings, printed: bool) -> Comparison {
        let mut kinds = vec![
            (Model::Baseline, false),
            (Model::Hard, false),
            (Model::HardSoft, false),
        ];
        if printed {
            kinds.extend([(Model::Hard, true), (Model::HardSoft, true)]);
        }
        let entries = kinds
            .into_iter()
            .map(|(model, printed_hard)| CompareEntry {
                settings: SolveSettings {
                    model,
                    printed_hard,
                    report_presolved_size: true,
                    ..base.clone()
                },
                outcome: None,
            })
            .collect();
        Comparison {
            scene,
            entries,
            running: None,
            cancelled: false,
        }
    }

    /// Whether every entry has its outcome, or the comparison was cancelled.
    pub fn is_done(&self) -> bool {
        self.running.is_none()
            && (self.cancelled || self.entries.iter().all(|e| e.outcome.is_some()))
    }
}
