//! The browser platform, as a wrapper around the app: start-up on the page's canvas, the panic
//! hook, scenes from links, and the JS API on `window.pickmilp` for course pages and tests.
//!
//! [`WebApp`] owns the [`PickApp`] and is what eframe runs in the browser: each frame it opens
//! a scene from the link and does what the JS API asked for, lets the app draw its frame, then
//! publishes the scene and the plan to the API. The app itself knows nothing of the page, so
//! the same app runs natively, in tests and here, and nothing but `lib.rs` and the main refer
//! to this module.
//!
//! The JS API goes through the same code as the buttons: `loadScene` imports like "Open…"
//! (validated, never replacing the scene with a broken one), `solve` starts a solve like the
//! Solve button and resolves when it ends.

use eframe::egui;

use crate::app::PickApp;

mod api;
mod link;
mod page;

/// The app in the browser: the [`PickApp`] with the page's hooks around each frame.
pub struct WebApp {
    /// The app.
    pub app: PickApp,
    /// Where its session is stored ([`page::storage_key`]).
    storage_key: String,
}

impl WebApp {
    /// Creates the app as [`PickApp::new`] does, with the session of this page's
    /// [`page::storage_key`].
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let storage_key = page::storage_key();
        Self {
            app: PickApp::new_stored_under(cc, &storage_key),
            storage_key,
        }
    }
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        // Every frame, not only at start: a link pasted into the same tab only changes the hash.
        link::open_link_scene(&mut self.app);
        api::before_frame(&mut self.app, ui.ctx());
        self.app.frame_ui(ui);
        api::after_frame(&mut self.app);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.app.save_under(storage, &self.storage_key);
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        eframe::App::auto_save_interval(&self.app)
    }
}

/// Starts the app on the page's canvas; shows a readable error instead of a dead canvas
/// if anything goes wrong, now or later.
pub fn start() {
    page::start(|cc| Box::new(WebApp::new(cc)), api::abandon);
}
