//! The app: its state, what is saved between sessions, and how one frame goes.
//!
//! State that describes the user's work (the scene, the view, the solve settings, the plan and
//! the playhead) derives serde and is saved by eframe every second and on exit, so a reload or
//! a restart restores it. Everything that only lives while the app runs (the undo history,
//! the running solve, the cached model) sits in [`Runtime`]. What is restored is not trusted
//! for more than the user's work: a stored plan's `verified` flag is a claim of the storage, so
//! the plan is verified again against its scene before it is shown ([`PickApp::restored`]).
//!
//! [`PickApp`] is the one place that owns state; the layers below it (the document, the
//! solve, the 3D view, the panels) get what they need as arguments. Its parts, each an
//! `impl PickApp`: `layout` (where the panels go and what they are given), `solve_flow` (a
//! solve from Solve to its plan), `import` (scenes coming in, and the default one), `derived`
//! (validation and the cached model), `shortcuts` (the keyboard), `rejected` (a plan the
//! verifier refused, inspected for teaching, never a plan), `relaxation` (the model's LP
//! relaxation, drawn for teaching, never a plan), `compare` (the models solved one after
//! another, side by side).

use eframe::egui;
use pickmilp::formulation::Formulation;
use pickmilp::milp::Group;
use pickmilp::{ModelOptions, Plan, Scene, SceneError};
use serde::{Deserialize, Serialize};

mod compare;
mod derived;
mod import;
mod layout;
mod rejected;
mod relaxation;
mod shortcuts;
mod solve_flow;

pub use compare::CompareState;
pub use import::{default_scene, new_scene};
pub use rejected::{RejectedPlan, RejectedState};
pub use relaxation::{relaxation_frame, RelaxationResult, RelaxationState, ShownRelaxation};
pub use shortcuts::KEYS;

use crate::document::files::Files;
use crate::document::{History, Item};
use crate::solve::job::{self, SolveSettings};
use crate::solve::runner::{RunningSolve, WorkerPool};
use crate::ui::timeline::{self, Playback};
use crate::view3d::camera::ViewPreset;
use crate::view3d::render::SceneRenderer;
use crate::view3d::{ViewOptions, ViewRuntime};

/// How often the work is saved (s): a crash loses at most this much.
const AUTOSAVE_INTERVAL_SECS: u64 = 1;
/// Longest frame time the playhead advances by (s), so that a stall does not jump the plan.
const MAX_FRAME_DT_SECS: f64 = 0.1;
/// Repaint interval while a solve runs (s), for the elapsed time.
const SOLVE_REPAINT_SECS: f64 = 0.1;

/// The tabs of the right panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RightTab {
    /// Solve settings and results.
    Solve,
    /// The teaching panel.
    Formulation,
    /// The models side by side.
    Compare,
}

/// A plan and the scene it was solved for (to tell when it is stale).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShownPlan {
    /// The plan, as the core returned it.
    pub plan: Plan,
    /// The scene it belongs to.
    pub scene: Scene,
    /// The solve's progress reports (incumbent and bound over time), for the search plot.
    #[serde(default)]
    pub search: Vec<pickmilp::solver::Progress>,
}

/// A message in the status line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Notice {
    /// The text.
    pub text: String,
    /// Whether it reports a problem.
    pub is_error: bool,
    /// Whether it tells the outcome of the plan on screen ("solved: optimal plan,
    /// verified"): the status line gives way to "stale" once the scene is edited.
    pub about_plan: bool,
}

/// What a finished solve reports to whoever asked for it (the button or the JS API).
pub type SolveResult = Result<Plan, String>;

/// A formulation built for the counts and the regions, with the scene and options it was built
/// for (it is rebuilt only when they change).
pub(crate) type CachedFormulation = (Scene, ModelOptions, Result<Formulation, SceneError>);

/// The state that lives only while the app runs.
#[derive(Default)]
pub struct Runtime {
    /// Undo / redo.
    pub history: History,
    /// The last valid version of the working scene.
    pub valid: Option<Scene>,
    /// Why the working scene is invalid, if it is.
    pub error: Option<SceneError>,
    /// The working scene as last validated.
    validated: Option<Scene>,
    /// The model of `valid` for the current settings.
    formulation: Option<CachedFormulation>,
    /// The solve in progress and the scene it solves.
    pub solve: Option<(RunningSolve, Scene)>,
    /// The latest progress report of the running solve, or of the last one after it ended.
    pub last_progress: Option<pickmilp::solver::Progress>,
    workers: WorkerPool,
    files: Files,
    view: ViewRuntime,
    /// The status line.
    pub notice: Option<Notice>,
    highlight: Option<Group>,
    /// Whether the 3D view can draw with wgpu.
    pub wgpu: bool,
    /// Frames painted so far.
    pub frames: u64,
    /// Results of finished solves not yet collected by their requester (natively at most the
    /// last `MAX_UNCOLLECTED_RESULTS`).
    pub finished: Vec<SolveResult>,
    /// Where the 3D view was drawn last frame (points).
    pub view_rect: Option<egui::Rect>,
    /// The rejected-plan mode: the last solve's plan if the verifier refused it, and whether it
    /// is being inspected (`rejected`); never a plan on screen.
    pub rejected: RejectedState,
    /// How many times the scene was replaced (a preset, Open, a link, the JS API's
    /// `loadScene`): a solve started before the latest replacement belongs to another scene,
    /// and its result is handed to its requester but never shown.
    pub loads: u64,
    /// `loads` when the running solve started.
    pub solve_loads: u64,
    /// Whether the list of keys is open (F1, or Help → Keys).
    pub show_keys: bool,
    /// The LP relaxation: the one being solved, the last one solved, and the ends not yet
    /// collected (`relaxation`).
    pub relaxation: RelaxationState,
}

/// The PickMILP app.
#[derive(Serialize, Deserialize)]
#[serde(default)]
pub struct PickApp {
    /// The working scene (possibly invalid while being edited).
    pub scene: Scene,
    /// What the 3D view shows.
    pub view: ViewOptions,
    /// The solve panel's settings.
    pub settings: SolveSettings,
    /// The selected box.
    pub selection: Option<Item>,
    /// The playhead.
    pub playback: Playback,
    /// The right panel's tab.
    pub right_tab: RightTab,
    /// The Compare tab: its choice (saved) and its last comparison (runtime only).
    pub compare: CompareState,
    /// The plan on screen.
    pub shown: Option<ShownPlan>,
    /// Runtime-only state.
    #[serde(skip)]
    pub rt: Runtime,
}

impl Default for PickApp {
    fn default() -> Self {
        let scene = default_scene();
        let mut view = ViewOptions::default();
        view.camera.fit(
            ViewPreset::Isometric,
            scene.workspace.min.as_vec3(),
            scene.workspace.max.as_vec3(),
        );
        Self {
            scene,
            view,
            settings: SolveSettings::default(),
            selection: None,
            playback: Playback::default(),
            right_tab: RightTab::Solve,
            compare: CompareState::default(),
            shown: None,
            rt: Runtime::default(),
        }
    }
}

impl PickApp {
    /// Creates the app, restoring the last session when there is one ([`PickApp::restored`]).
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::new_stored_under(cc, eframe::APP_KEY)
    }

    /// [`PickApp::new`] with the session stored under `key` (a page that embeds the app keeps
    /// its own, so that it never overwrites the user's saved work: `web::storage_key`).
    pub fn new_stored_under(cc: &eframe::CreationContext<'_>, key: &str) -> Self {
        let mut app = PickApp::restored_under(cc.storage, key);
        if let Some(render_state) = &cc.wgpu_render_state {
            SceneRenderer::install(render_state);
            app.rt.wgpu = true;
        }
        if !job::solver_available(app.settings.solver) {
            app.settings.solver = job::default_solver();
        }
        app.rt.workers.warm_up(&cc.egui_ctx);
        cc.egui_ctx.set_theme(egui::Theme::Light);
        app
    }

    /// The app saved in `storage` by the last session, or a fresh one when there is none (or
    /// it does not read). Its plan is verified again against the scene stored with it
    /// ([`PickApp::reverify_stored_plan`]).
    pub fn restored(storage: Option<&dyn eframe::Storage>) -> Self {
        Self::restored_under(storage, eframe::APP_KEY)
    }

    /// [`PickApp::restored`] from the session stored under `key`.
    pub fn restored_under(storage: Option<&dyn eframe::Storage>, key: &str) -> Self {
        let mut app: PickApp = storage
            .and_then(|s| eframe::get_value(s, key))
            .unwrap_or_default();
        app.reverify_stored_plan();
        app
    }

    /// Saves the session under `key` ([`PickApp::restored_under`] reads it back).
    pub fn save_under(&mut self, storage: &mut dyn eframe::Storage, key: &str) {
        eframe::set_value(storage, key, self);
    }

    /// Verifies the plan on screen again against the scene it belongs to, and drops it when
    /// the verifier refuses it. A restored plan's `verified` flag is only what the storage says
    /// (an older version's, an edited or damaged file, another page of the same origin): the
    /// app shows, plays and hands out verified plans only, so it checks for itself.
    pub fn reverify_stored_plan(&mut self) {
        let Some(shown) = &self.shown else {
            return;
        };
        if !shown.plan.verified {
            // Never played or handed out; its steps are not kept either.
            if let Some(shown) = &mut self.shown {
                shown.plan.steps.clear();
            }
            return;
        }
        let holds = shown.scene.validate().is_ok()
            && pickmilp::verify::verify(&shown.scene, &shown.plan).is_valid();
        if !holds {
            self.shown = None;
            self.notify(
                "the stored plan failed verification against its scene and was dropped".into(),
                true,
            );
        }
    }

    /// A fresh app on the default scene (tests, and the first start).
    pub fn fresh(wgpu: bool) -> Self {
        let mut app = PickApp::default();
        app.rt.wgpu = wgpu;
        app
    }

    /// Puts `text` in the status line, red if `is_error`.
    pub fn notify(&mut self, text: String, is_error: bool) {
        self.rt.notice = Some(Notice {
            text,
            is_error,
            about_plan: false,
        });
    }

    /// Puts the outcome of the plan now on screen in the status line (`Notice::about_plan`).
    pub(super) fn notify_plan(&mut self, text: String, is_error: bool) {
        self.rt.notice = Some(Notice {
            text,
            is_error,
            about_plan: true,
        });
    }

    /// What the status line says now: why the scene is invalid, that the plan on screen is
    /// stale, or the last notice. The first two are facts about the scene on screen and win
    /// over a notice that is about another version of it.
    pub fn status_line(&self) -> Option<Notice> {
        if let Some(e) = &self.rt.error {
            return Some(Notice {
                text: format!("scene invalid — {}: {}", e.field, e.message),
                is_error: true,
                about_plan: false,
            });
        }
        let notice = self.rt.notice.as_ref()?;
        let stale = self.shown.as_ref().is_some_and(|s| s.scene != self.scene);
        if notice.about_plan && stale {
            return Some(Notice {
                text: "scene edited: the plan on screen is stale — press Solve again".into(),
                is_error: false,
                about_plan: true,
            });
        }
        Some(notice.clone())
    }

    /// One frame of the whole app, outside eframe (tests call this through the harness):
    /// news from the solve and the files, the keyboard, the panels, then what follows from
    /// the edits (validation, undo history, the model) and the playhead.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        self.rt.frames += 1;
        let ctx = ui.ctx().clone();
        self.poll_solve(&ctx);
        self.poll_relaxation();
        self.file_events(&ctx);
        self.shortcuts(&ctx);
        if let Some(s) = self.selection {
            if !s.exists(&self.scene) {
                self.selection = None;
            }
        }
        let dragging = self.panels_ui(ui);
        self.keys_ui(&ctx);
        self.revalidate();
        let pointer_down = ctx.input(|i| i.pointer.any_down());
        self.rt
            .history
            .observe(&self.scene, !dragging && !pointer_down);
        self.refresh_formulation(dragging);

        let dt = f64::from(ctx.input(|i| i.stable_dt)).min(MAX_FRAME_DT_SECS);
        let playing = self.inspected().map(|r| &r.plan).or(self.current_plan());
        let duration = match (playing, self.drawn_relaxation()) {
            (Some(plan), _) => Some(timeline::duration_secs(plan)),
            (None, Some(r)) => Some(self.relaxation_duration_secs(r)),
            (None, None) => None,
        };
        if let Some(duration) = duration {
            self.playback.advance(dt, duration);
            if self.playback.playing {
                ctx.request_repaint();
            }
        }
        self.forget_uncollected_results();
        if self.rt.solve.is_some() || self.rt.relaxation.running.is_some() {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(SOLVE_REPAINT_SECS));
        }
    }
}

/// The most ends of solves and relaxations kept for a requester that has not collected them.
/// In the browser the JS API collects every one each frame (its promises are settled in
/// order, so none may be dropped there); natively nothing does but the tests, and without a
/// bound the list would grow with every solve.
#[cfg(not(target_arch = "wasm32"))]
const MAX_UNCOLLECTED_RESULTS: usize = 16;

impl PickApp {
    /// Natively, drops the oldest uncollected results past [`MAX_UNCOLLECTED_RESULTS`].
    fn forget_uncollected_results(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let over = |n: usize| n.saturating_sub(MAX_UNCOLLECTED_RESULTS);
            let finished = over(self.rt.finished.len());
            self.rt.finished.drain(..finished);
            let relaxed = over(self.rt.relaxation.uncollected.len());
            self.rt.relaxation.uncollected.drain(..relaxed);
        }
    }
}

impl eframe::App for PickApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.save_under(storage, eframe::APP_KEY);
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(AUTOSAVE_INTERVAL_SECS)
    }
}
