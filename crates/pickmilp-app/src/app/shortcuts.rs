//! The keyboard: undo (Ctrl+Z), redo (Ctrl+Shift+Z or Ctrl+Y), Delete for the selected box,
//! Space to play or pause, Ctrl+O and Ctrl+S for scene files, F1 for the list of keys.
//!
//! Only when no text field has the keyboard, so that typing a name never deletes a box (or a
//! space in it pauses the plan). [`KEYS`] is the one list: the help window shows it.

use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

use super::PickApp;
use crate::document;

/// Every key the app answers to, as the help window lists it (key, what it does).
pub const KEYS: &[(&str, &str)] = &[
    ("Space", "play or pause the plan"),
    ("Ctrl+Z", "undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
    ("Delete", "delete the selected box"),
    ("Ctrl+O", "open a scene (or a plan of the scene on screen)"),
    ("Ctrl+S", "save the scene"),
    ("F1", "show or hide this list"),
    ("drag a box", "move it on the table (Shift: up and down)"),
    (
        "drag the background",
        "orbit; right or middle drag pans; wheel zooms",
    ),
];

/// One press of `key` with Ctrl (Cmd on a Mac), taken from this frame's input.
fn command(ctx: &egui::Context, key: Key) -> bool {
    ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, key)))
}

impl PickApp {
    /// Every shortcut of [`KEYS`], from this frame's keys.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::F1)) {
            self.rt.show_keys = !self.rt.show_keys;
        }
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let redo = ctx.input_mut(|i| {
            i.consume_shortcut(&KeyboardShortcut::new(
                Modifiers::COMMAND | Modifiers::SHIFT,
                Key::Z,
            ))
        }) || command(ctx, Key::Y);
        let undo = command(ctx, Key::Z);
        if redo {
            self.rt.history.redo(&mut self.scene);
        } else if undo {
            self.rt.history.undo(&mut self.scene);
        }
        if command(ctx, Key::O) {
            self.rt.files.open();
        }
        if command(ctx, Key::S) {
            self.save_scene_dialog();
        }
        if ctx.input(|i| i.key_pressed(Key::Delete)) {
            if let Some(s) = self.selection.take() {
                document::delete(&mut self.scene, s);
            }
        }
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Space)) {
            self.toggle_playback();
        }
    }

    /// Space: plays or pauses the plan on screen (or the rejected plan being inspected); from
    /// the end of a plan that does not loop, plays it again from the start.
    fn toggle_playback(&mut self) {
        let playing = self.inspected().map(|r| &r.plan).or(self.current_plan());
        let Some(duration) = playing.map(crate::ui::timeline::duration_secs) else {
            return;
        };
        if !self.playback.playing && self.playback.t_secs >= duration {
            self.playback.t_secs = 0.0;
        }
        self.playback.playing = !self.playback.playing;
    }

    /// The list of keys (F1, or Help → Keys), in a window of its own.
    pub(super) fn keys_ui(&mut self, ctx: &egui::Context) {
        let mut open = self.rt.show_keys;
        egui::Window::new("Keys")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("keys").striped(true).show(ui, |ui| {
                    for (key, what) in KEYS {
                        ui.strong(*key);
                        ui.label(*what);
                        ui.end_row();
                    }
                });
            });
        self.rt.show_keys = open;
    }
}
