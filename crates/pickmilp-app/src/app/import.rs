//! Scenes coming in: the bundled default at the first start, and the import of a scene's
//! JSON from a file, a preset, a link or JavaScript.
//!
//! An import is validated first and never replaces the current scene with a broken one; the
//! replacement is one undo step, so a wrong file is undone like an edit.

use eframe::egui;
use pickmilp::plan::PLAN_FORMAT;
use pickmilp::{Plan, Scene};

use super::{PickApp, ShownPlan};
use crate::document::files::{self, FileEvent};
use crate::view3d::camera::ViewPreset;

/// The bundled default scene. The presets are checked by the core's tests; should one ever be
/// broken, the app still starts, with the first preset that parses, or a minimal scene.
pub fn default_scene() -> Scene {
    pickmilp::scene::presets::PRESETS
        .iter()
        .find_map(|(_, json)| Scene::from_json(json).ok())
        .unwrap_or_else(minimal_scene)
}

/// One gripper and one box on an empty table.
fn minimal_scene() -> Scene {
    use glam::DVec3;
    use pickmilp::scene::{Delivery, EndEffector, Planning, Workspace};
    Scene {
        format: pickmilp::scene::SCENE_FORMAT.to_owned(),
        name: "one box".to_owned(),
        description: String::new(),
        workspace: Workspace {
            min: DVec3::new(0.0, -0.3, 0.0),
            max: DVec3::new(0.8, 0.3, 0.4),
        },
        end_effectors: vec![EndEffector {
            name: "gripper".to_owned(),
            size: DVec3::splat(0.04),
            start: DVec3::new(0.4, 0.0, 0.3),
            max_speed: DVec3::new(0.4, 0.2, 0.2),
        }],
        deliveries: vec![Delivery {
            name: "A".to_owned(),
            size: DVec3::splat(0.05),
            start: DVec3::new(0.2, 0.1, 0.025),
            target: DVec3::new(0.6, -0.1, 0.025),
            margin: DVec3::new(0.0, 0.0, 0.02),
        }],
        obstacles: Vec::new(),
        buffers: Vec::new(),
        planning: Planning {
            dt: 0.5,
            steps: 10,
            alpha: 1.0,
            max_grasps: pickmilp::scene::DEFAULT_MAX_GRASPS,
        },
    }
}

/// What Scene → New gives: the default scene's workspace and planning with one gripper and
/// one box, no obstacle and no buffer zone.
pub fn new_scene() -> Scene {
    let mut scene = default_scene();
    scene.name = "new scene".to_owned();
    scene.description = String::new();
    scene.obstacles.clear();
    scene.buffers.clear();
    scene.end_effectors.truncate(1);
    scene.deliveries.truncate(1);
    scene
}

/// Whether `text` is a plan file (its `format` says so), whatever else it holds.
fn is_plan_file(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| {
        v.get("format")
            .and_then(serde_json::Value::as_str)
            .is_some_and(|f| f.starts_with("pickmilp-plan/"))
    })
}

impl PickApp {
    /// Replaces the scene with the one in `text` if it is valid; otherwise says why and keeps
    /// the current scene. The replacement is one undo step. A plan file opened by mistake is
    /// shown as the plan of the scene on screen when the verifier accepts it there
    /// ([`PickApp::open_plan`]), and otherwise named as a plan, not a scene.
    pub fn import(&mut self, text: &str, source: &str) -> Result<(), String> {
        match Scene::from_json(text) {
            Ok(scene) => {
                self.replace_scene(scene);
                self.notify(format!("opened {source}"), false);
                Ok(())
            }
            Err(_) if is_plan_file(text) => self.open_plan(text, source),
            Err(e) => {
                let text = format!("{source} was not opened: {e}");
                self.notify(text.clone(), true);
                Err(text)
            }
        }
    }

    /// Scene → New: a table with one gripper and one box, the default scene's workspace and
    /// planning, nothing else of the scene before (one undo step, like an import).
    pub fn new_scene(&mut self) {
        self.replace_scene(new_scene());
        self.notify(
            "new scene: one gripper, one box — add boxes on the left".into(),
            false,
        );
    }

    /// Puts `scene` on screen as one undo step, forgetting every result of the one before and
    /// fitting the camera to it.
    fn replace_scene(&mut self, scene: Scene) {
        self.rt.history.observe(&self.scene, true);
        self.scene = scene;
        self.selection = None;
        self.forget_results();
        self.view.camera.fit(
            ViewPreset::Isometric,
            self.scene.workspace.min.as_vec3(),
            self.scene.workspace.max.as_vec3(),
        );
    }

    /// A plan file (`pickmilp-plan/1`, as `pickmilp solve --out` and Export write it) opened
    /// where a scene was expected: a plan carries no scene, so it is shown as the plan of the
    /// scene on screen if the verifier accepts it against that scene, and refused by name
    /// otherwise. Its `verified` flag is the file's claim and is never trusted.
    fn open_plan(&mut self, text: &str, source: &str) -> Result<(), String> {
        let refused = |why: String| {
            format!("{source} is a plan ({PLAN_FORMAT}), not a scene, and {why}: open the scene it was made for first, then the plan")
        };
        let outcome = match Plan::from_json(text) {
            Err(e) => Err(refused(format!("it does not read ({e})"))),
            Ok(_) if self.rt.error.is_some() => {
                Err(refused("the scene on screen is invalid".into()))
            }
            Ok(mut plan) => {
                let verification = pickmilp::verify::verify(&self.scene, &plan);
                match verification.violations.first() {
                    Some(v) => Err(refused(format!(
                        "the verifier refuses it for the scene on screen ({v})"
                    ))),
                    None => {
                        plan.verified = true;
                        plan.violations.clear();
                        Ok(plan)
                    }
                }
            }
        };
        match outcome {
            Ok(plan) => {
                self.forget_results();
                self.shown = Some(ShownPlan {
                    plan,
                    scene: self.scene.clone(),
                    search: Vec::new(),
                });
                self.playback.playing = true;
                self.notify_plan(
                    format!("opened the plan {source}: verified against the scene on screen"),
                    false,
                );
                Ok(())
            }
            Err(text) => {
                self.notify(text.clone(), true);
                Err(text)
            }
        }
    }

    /// Scene → Save… and Ctrl+S: the scene's JSON through the file dialog.
    pub(super) fn save_scene_dialog(&mut self) {
        let name = format!("{}.json", files::file_stem(&self.scene.name));
        self.rt
            .files
            .save("Save scene", &name, self.scene.to_json());
    }

    /// Forgets every result of the scene before a replacement: the plan on screen and its
    /// search, the rejected plan, the last progress; a running solve or comparison is cancelled
    /// (its result goes to its requester, never to the screen: `Runtime::loads`).
    fn forget_results(&mut self) {
        self.rt.loads += 1;
        self.cancel_solve();
        if let Some(c) = &mut self.compare.comparison {
            c.cancelled = true;
        }
        self.shown = None;
        self.rt.relaxation.shown = None;
        if self.rt.relaxation.running.take().is_some() {
            self.rt
                .relaxation
                .uncollected
                .push(Err(super::solve_flow::REPLACED.into()));
        }
        self.rt.rejected.plan = None;
        self.rt.rejected.inspecting = false;
        self.rt.last_progress = None;
        self.playback.t_secs = 0.0;
        self.playback.playing = false;
    }

    /// Imports what the file dialog opened this frame and reports what it saved or why it
    /// failed.
    pub(super) fn file_events(&mut self, ctx: &egui::Context) {
        for event in self.rt.files.ui(ctx) {
            match event {
                FileEvent::Opened { name, text } => {
                    let _ = self.import(&text, &name);
                }
                FileEvent::Saved(name) => self.notify(format!("saved {name}"), false),
                FileEvent::Failed(e) => self.notify(e, true),
            }
        }
    }
}
