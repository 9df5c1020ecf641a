//! Scenes coming in: the bundled default at the first start, and the import of a scene's
//! JSON from a file, a preset, a link or JavaScript.
//!
//! An import is validated first and never replaces the current scene with a broken one; the
//! replacement is one undo step, so a wrong file is undone like an edit.

use eframe::egui;
use pickmilp::Scene;

use super::PickApp;
use crate::document::files::FileEvent;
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

impl PickApp {
    /// Replaces the scene with the one in `text` if it is valid; otherwise says why and keeps
    /// the current scene. The replacement is one undo step.
    pub fn import(&mut self, text: &str, source: &str) -> Result<(), String> {
        match Scene::from_json(text) {
            Ok(scene) => {
                self.rt.history.observe(&self.scene, true);
                self.scene = scene;
                self.selection = None;
                self.forget_results();
                self.view.camera.fit(
                    ViewPreset::Isometric,
                    self.scene.workspace.min.as_vec3(),
                    self.scene.workspace.max.as_vec3(),
                );
                self.notify(format!("opened {source}"), false);
                Ok(())
            }
            Err(e) => {
                let text = format!("{source} was not opened: {e}");
                self.notify(text.clone(), true);
                Err(text)
            }
        }
    }

    /// Forgets every result of the scene before a replacement: the plan on screen and its
    /// search, the rejected plan, the last progress; a running solve or comparison is cancelled
    /// (its result goes to its requester, never to the screen: `Runtime::loads`).
    fn forget_results(&mut self) {
        self.rt.loads += 1;
        self.cancel_solve();
        if let Some(c) = &mut self.rt.comparison {
            c.cancelled = true;
        }
        self.shown = None;
        self.rt.rejected = None;
        self.rt.inspecting = false;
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
