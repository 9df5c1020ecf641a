//! The page around the canvas: start-up, the panic hook, and the loading and error messages of
//! `web/index.html` (`pickmilp_loading`, `pickmilp_error`).
//!
//! A panic in WebAssembly does not unwind: the app stops where it was, its state half-updated
//! (a `RefCell` may stay borrowed for ever). The hook records that it happened ([`stopped`]),
//! so that the JS API can refuse to answer from that state rather than hand out stale answers
//! or panic again.

use std::sync::OnceLock;

use wasm_bindgen::prelude::*;

/// Makes the app eframe runs.
type MakeApp = fn(&eframe::CreationContext<'_>) -> Box<dyn eframe::App>;

/// The panic that stopped the app, once there has been one (set by the panic hook).
static STOPPED: OnceLock<String> = OnceLock::new();

/// What stopped the app, if it has panicked: its state is then whatever it was at the panic,
/// so nothing may be answered from it (the JS API checks this before every call).
pub(super) fn stopped() -> Option<&'static str> {
    STOPPED.get().map(String::as_str)
}

/// Installs the panic hook and the logger, then starts `make_app` on the canvas
/// `pickmilp_canvas`. The hook marks the app stopped ([`stopped`]), then calls `on_panic` with
/// the panic's message (the JS API rejects its waiting promises), then shows the message.
pub(super) fn start(make_app: MakeApp, on_panic: fn(&str)) {
    std::panic::set_hook(Box::new(move |info| {
        let why = info.to_string();
        let _ = STOPPED.set(why.clone());
        let message = format!("PickMILP stopped: {why}");
        web_sys::console::error_1(&JsValue::from_str(&message));
        on_panic(&why);
        show_error(&format!(
            "{message}\n\nYour scene was saved a moment ago: reload the page to go on."
        ));
    }));
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    wasm_bindgen_futures::spawn_local(async move {
        let Some(canvas) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("pickmilp_canvas"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_error("The page has no canvas with id pickmilp_canvas.");
            return;
        };
        let result = eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| Ok(make_app(cc))),
            )
            .await;
        set_display("pickmilp_loading", "none");
        if let Err(e) = result {
            show_error(&format!("PickMILP could not start: {e:?}"));
        }
    });
}

fn set_display(id: &str, display: &str) {
    if let Some(e) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = e.style().set_property("display", display);
    }
}

fn show_error(message: &str) {
    set_display("pickmilp_loading", "none");
    if let Some(e) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("pickmilp_error"))
    {
        e.set_text_content(Some(message));
    }
    set_display("pickmilp_error", "block");
}

/// The key the app's session is stored under on this page. The app on its own page uses
/// eframe's; a page that embeds it (an iframe of a course page, whose `loadScene` calls would
/// otherwise overwrite the user's saved scene) or names a session (`?storage=NAME`, letters,
/// digits and `-`, at most 32) gets a key of its own.
pub(super) fn storage_key() -> String {
    let Some(window) = web_sys::window() else {
        return eframe::APP_KEY.into();
    };
    let named = window
        .location()
        .search()
        .ok()
        .and_then(|q| session_name(&q).map(str::to_owned));
    let embedded = window
        .parent()
        .ok()
        .flatten()
        .is_some_and(|parent| parent != window);
    storage_key_of(named.as_deref(), embedded)
}

/// The session named by `?storage=NAME` in the query `search`, if it is a valid name.
fn session_name(search: &str) -> Option<&str> {
    search
        .trim_start_matches('?')
        .split('&')
        .find_map(|pair| pair.strip_prefix("storage="))
        .filter(|name| {
            !name.is_empty()
                && name.len() <= 32
                && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
        })
}

/// [`storage_key`] from what the page says: a named session, an embedded app, or the app's own.
fn storage_key_of(named: Option<&str>, embedded: bool) -> String {
    match (named, embedded) {
        (Some(name), _) => format!("{}:{name}", eframe::APP_KEY),
        (None, true) => format!("{}:embedded", eframe::APP_KEY),
        (None, false) => eframe::APP_KEY.into(),
    }
}
