//! The keyboard: undo (Ctrl+Z), redo (Ctrl+Shift+Z or Ctrl+Y) and Delete for the selected box.
//!
//! Only when no text field has the keyboard, so that typing a name never deletes a box.

use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

use super::PickApp;
use crate::document;

impl PickApp {
    /// Undo, redo and Delete, from this frame's keys.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let redo = ctx.input_mut(|i| {
            i.consume_shortcut(&KeyboardShortcut::new(
                Modifiers::COMMAND | Modifiers::SHIFT,
                Key::Z,
            )) || i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::Y))
        });
        let undo = ctx
            .input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::Z)));
        if redo {
            self.rt.history.redo(&mut self.scene);
        } else if undo {
            self.rt.history.undo(&mut self.scene);
        }
        if ctx.input(|i| i.key_pressed(Key::Delete)) {
            if let Some(s) = self.selection.take() {
                document::delete(&mut self.scene, s);
            }
        }
    }
}
