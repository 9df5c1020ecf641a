//! One solve, described as plain data so that it can cross a thread or a Web Worker boundary.
//!
//! The native app runs [`run`] on a thread; the browser posts the same [`JobRequest`] as JSON
//! to the worker (`src/bin/worker.rs`), which runs the same [`run`]. Both report
//! [`JobEvent`]s. Every plan that comes back has been through the core's verifier: a plan whose
//! `verified` is false carries its violations and is shown as rejected, never as a plan.

use pickmilp::{
    solver::Progress, Model, ModelOptions, Plan, Scene, SolveOptions, SolveRequest, SolverKind,
};
use serde::{Deserialize, Serialize};

/// What to solve, as the solve panel (or `window.pickmilp.solve`) set it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolveSettings {
    /// The paper's model.
    pub model: Model,
    /// Build the Hard models' own equations (31)–(33) as printed, flaws included, instead of
    /// this project's readings ([`ModelOptions::printed_hard`]; no effect on the Baseline).
    #[serde(alias = "paper_exact")]
    pub printed_hard: bool,
    /// The backend.
    pub solver: SolverKind,
    /// Fast exact mode: tightened bounds, a constructive MIP start and the horizon cut to its
    /// completion (the optimum is that of the full horizon). Off: the model as built.
    pub fast: bool,
    /// Wall-clock limit of the solve (s).
    pub time_limit_secs: f64,
    /// Also report the size of the presolved model (HiGHS natively; a second presolve after
    /// the timed solve, so the time is unchanged). The Compare view asks for it.
    pub report_presolved_size: bool,
    /// Also solve the LP relaxation of the model as built over the whole horizon after the
    /// timed solve, for `stats.root_lp_bound` ([`pickmilp::pipeline::root_lp_bound`]; the
    /// Compare view's tightness columns). Only for models up to [`COUNTED_MAX_COLUMNS`].
    pub report_root_bound: bool,
}

impl Default for SolveSettings {
    fn default() -> Self {
        Self {
            model: Model::default(),
            printed_hard: false,
            solver: default_solver(),
            fast: true,
            time_limit_secs: DEFAULT_TIME_LIMIT_SECS,
            report_presolved_size: false,
            report_root_bound: false,
        }
    }
}

/// The solver a new user gets: HiGHS, natively or compiled to WebAssembly in the browser.
pub fn default_solver() -> SolverKind {
    if cfg!(target_arch = "wasm32") {
        SolverKind::HighsWasm
    } else {
        SolverKind::default_for_build()
    }
}

/// Whether this build of the app can solve with `solver` (in the browser the worker provides
/// HiGHS in WebAssembly besides microlp).
pub fn solver_available(solver: SolverKind) -> bool {
    if cfg!(target_arch = "wasm32") {
        matches!(solver, SolverKind::Microlp | SolverKind::HighsWasm)
    } else {
        solver.is_available()
    }
}

/// The largest model (estimated columns) a comparison builds just to count it (on the UI
/// thread when it starts: a few milliseconds for the scenes a comparison is for) and whose LP
/// relaxation a solve with `report_root_bound` solves after the timed solve.
pub const COUNTED_MAX_COLUMNS: usize = 100_000;

/// Time limit a new user gets: long enough for the bundled two-delivery scenes natively.
pub const DEFAULT_TIME_LIMIT_SECS: f64 = 30.0;

/// Longest time limit the panel and the JS API accept (s): a solve must end.
pub const MAX_TIME_LIMIT_SECS: f64 = 3600.0;

impl SolveSettings {
    /// The core's request for these settings. A printed Hard model is always solved plain.
    pub fn request(&self) -> SolveRequest {
        let printed = self.printed_hard && self.model != Model::Baseline;
        let fast = self.fast && !printed;
        SolveRequest {
            model: ModelOptions {
                model: self.model,
                printed_hard: printed,
                tightened: fast,
                horizon: None,
            },
            solver: self.solver,
            options: SolveOptions {
                time_limit_secs: Some(self.time_limit_secs.clamp(0.1, MAX_TIME_LIMIT_SECS)),
                threads: 1,
                report_presolved_size: self.report_presolved_size,
                ..SolveOptions::default()
            },
            constructive_start: fast,
            lexicographic: false,
            checks_before: fast,
            diagnose: true,
            known_plan: None,
        }
    }

    /// The model options the formulation panel counts: those of the model the solve builds
    /// over the scene's full horizon.
    pub fn model_options(&self) -> ModelOptions {
        self.request().model
    }
}

/// A solve to run: the scene (already validated by the app) and the settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobRequest {
    /// The scene as `pickmilp-scene/1` JSON; it is parsed and validated again where it runs.
    pub scene_json: String,
    /// How to solve it.
    pub settings: SolveSettings,
    /// What to do with it: plan it, or solve its model's LP relaxation.
    #[serde(default)]
    pub task: JobTask,
}

/// What a job does with its scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobTask {
    /// Plan it: the solve the settings describe.
    #[default]
    Solve,
    /// Solve the LP relaxation of the settings' model as built, for the teaching view
    /// ([`pickmilp::pipeline::relaxation::relax`]); never a plan.
    Relaxation,
}

/// What a running solve reports.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum JobEvent {
    /// The backend's progress.
    Progress(Progress),
    /// A verified plan to show while the solve goes on (the fast mode's constructive plan).
    Incumbent {
        /// The plan, verified.
        plan: Box<Plan>,
    },
    /// The solve ended (any status) with this plan.
    Done {
        /// The plan, verified or carrying its violations.
        plan: Box<Plan>,
    },
    /// A relaxation job ended: the relaxation, or none when it did not solve to optimality.
    Relaxed {
        /// The relaxation.
        relaxation: Option<Box<pickmilp::pipeline::relaxation::Relaxation>>,
    },
    /// The solve could not run (invalid scene, missing backend).
    Failed {
        /// Why, in words.
        message: String,
    },
}

impl JobEvent {
    /// Whether the event ends the solve.
    pub fn is_end(&self) -> bool {
        matches!(
            self,
            JobEvent::Done { .. } | JobEvent::Relaxed { .. } | JobEvent::Failed { .. }
        )
    }
}

/// Runs a solve to its end, reporting progress; with `cancel` set the backend stops at its
/// next check and the plan comes back `cancelled`. `backend` overrides the core's backend for
/// the settings' solver (the worker's HiGHS in WebAssembly). In the fast mode the
/// constructive plan goes to `incumbent` first, verified, so that a plan shows at once
/// ([`pickmilp::solve_observed`]).
pub fn run(
    request: &JobRequest,
    cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    backend: Option<&dyn pickmilp::solver::MilpSolver>,
    progress: &mut dyn FnMut(&Progress),
    incumbent: &mut dyn FnMut(Plan),
) -> JobEvent {
    let scene = match Scene::from_json(&request.scene_json) {
        Ok(scene) => scene,
        Err(e) => {
            return JobEvent::Failed {
                message: e.to_string(),
            }
        }
    };
    let mut solve_request = request.settings.request();
    solve_request.options.cancel = cancel;
    let core_backend;
    let backend = match backend {
        Some(b) => b,
        None => match solve_request.solver.backend() {
            Ok(b) => {
                core_backend = b;
                core_backend.as_ref()
            }
            Err(e) => {
                return JobEvent::Failed {
                    message: e.to_string(),
                }
            }
        },
    };
    if request.task == JobTask::Relaxation {
        let relaxed = pickmilp::pipeline::relaxation::relax(
            &scene,
            solve_request.model,
            backend,
            &solve_request.options,
        );
        return match relaxed {
            Ok(relaxation) => JobEvent::Relaxed {
                relaxation: relaxation.map(Box::new),
            },
            Err(e) => JobEvent::Failed {
                message: e.to_string(),
            },
        };
    }
    let result = pickmilp::solve_observed(&scene, &solve_request, backend, progress, incumbent);
    match result {
        Ok(mut plan) => {
            // After the timed solve, so its time is the solve's alone; a plan made window by
            // window (no whole model) and a model too large to count get none.
            let counted = pickmilp::formulation::estimated_columns(&scene) <= COUNTED_MAX_COLUMNS;
            if request.settings.report_root_bound && counted && plan.stats.steps_built.is_some() {
                plan.stats.root_lp_bound =
                    pickmilp::pipeline::root_lp_bound(&scene, solve_request.model, backend)
                        .ok()
                        .flatten();
            }
            JobEvent::Done {
                plan: Box::new(plan),
            }
        }
        Err(e) => JobEvent::Failed {
            message: e.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_hard_is_always_plain() {
        let settings = SolveSettings {
            printed_hard: true,
            fast: true,
            ..SolveSettings::default()
        };
        let request = settings.request();
        assert!(!request.model.tightened);
        assert!(!request.constructive_start);
    }

    #[test]
    fn printed_hard_on_the_baseline_is_the_baseline() {
        let settings = SolveSettings {
            model: Model::Baseline,
            printed_hard: true,
            ..SolveSettings::default()
        };
        let request = settings.request();
        assert!(!request.model.printed_hard && request.model.tightened);
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_fast_mode_offers_a_verified_plan_before_the_solve_ends() {
        let request = JobRequest {
            scene_json: pickmilp::scene::presets::PRESETS[0].1.to_owned(),
            settings: SolveSettings {
                solver: SolverKind::default_for_build(),
                ..SolveSettings::default()
            },
            task: JobTask::Solve,
        };
        let mut offered: Vec<Plan> = Vec::new();
        let mut done_after = None;
        let end = run(&request, None, None, &mut |_| {}, &mut |p| {
            offered.push(p);
        });
        if let JobEvent::Done { plan } = &end {
            done_after = Some(offered.len());
            assert!(plan.verified && plan.status == pickmilp::SolveStatus::Optimal);
        }
        assert_eq!(
            done_after,
            Some(1),
            "one plan offered before the end: {end:?}"
        );
        assert!(offered[0].verified);
        assert_eq!(offered[0].status, pickmilp::SolveStatus::Feasible);
        // Without the fast mode nothing is offered early.
        let plain = JobRequest {
            settings: SolveSettings {
                fast: false,
                ..request.settings.clone()
            },
            ..request
        };
        let mut early = 0;
        let _ = run(&plain, None, None, &mut |_| {}, &mut |_| early += 1);
        assert_eq!(early, 0);
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn a_relaxation_job_ends_with_the_relaxation_and_no_plan() {
        let request = JobRequest {
            scene_json: pickmilp::scene::presets::PRESETS[0].1.to_owned(),
            settings: SolveSettings {
                solver: SolverKind::default_for_build(),
                ..SolveSettings::default()
            },
            task: JobTask::Relaxation,
        };
        // Over JSON, as the worker gets it.
        let request: JobRequest =
            serde_json::from_str(&serde_json::to_string(&request).expect("writes")).expect("reads");
        let mut offered = 0;
        let end = run(&request, None, None, &mut |_| {}, &mut |_| offered += 1);
        assert!(end.is_end());
        let JobEvent::Relaxed {
            relaxation: Some(r),
        } = end
        else {
            panic!("a relaxation: {end:?}");
        };
        assert_eq!(offered, 0, "no plan");
        assert_eq!(r.model, request.settings.model);
        assert!(r.objective > 0.0);
    }

    #[test]
    fn events_round_trip_through_json() {
        let event = JobEvent::Failed {
            message: "x".into(),
        };
        let text = serde_json::to_string(&event).expect("serialises");
        assert!(text.contains("\"type\":\"failed\""));
        let back: JobEvent = serde_json::from_str(&text).expect("parses");
        assert!(matches!(back, JobEvent::Failed { message } if message == "x"));
    }
}
