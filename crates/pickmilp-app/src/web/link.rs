//! Scenes from links: a page opened with `#scene=…` (see `document::share`) imports that scene
//! and takes the solve settings after it (`solve::link`), then drops the fragment so that a
//! reload keeps the edits made since.

use wasm_bindgen::prelude::*;

use crate::app::PickApp;
use crate::document::share;

/// Imports the scene the page's URL fragment carries, if any, and removes the fragment.
pub(super) fn open_link_scene(app: &mut PickApp) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let hash = window.location().hash().unwrap_or_default();
    if hash.len() <= 1 {
        return;
    }
    match share::read_fragment(&hash) {
        Ok(Some(link)) => {
            if app
                .import(&link.scene_json, "the scene from the link")
                .is_ok()
            {
                // The settings only with their scene: a broken scene keeps the user's.
                match app.settings.with_link_params(&link.params) {
                    Ok(read) => {
                        app.settings = read.settings;
                        if let Some(note) = read.note {
                            app.notify(format!("opened the scene from the link; {note}"), false);
                        }
                    }
                    Err(e) => app.notify(
                        format!("opened the scene from the link, not its settings: {e}"),
                        true,
                    ),
                }
            }
        }
        Ok(None) => return,
        Err(e) => app.notify(format!("the link's scene was not opened: {e}"), true),
    }
    // The link has been read; a reload must not undo the edits made since.
    if let (Ok(history), Ok(path)) = (window.history(), window.location().pathname()) {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&path));
    }
}
