//! Scenes from links: a page opened with `#scene=…` (see `document::share`) imports that scene,
//! then drops the fragment so that a reload keeps the edits made since.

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
    match share::scene_from_fragment(&hash) {
        Ok(Some(json)) => {
            let _ = app.import(&json, "the scene from the link");
        }
        Ok(None) => return,
        Err(e) => app.notify(format!("the link's scene was not opened: {e}"), true),
    }
    // The link has been read; a reload must not undo the edits made since.
    if let (Ok(history), Ok(path)) = (window.history(), window.location().pathname()) {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&path));
    }
}
