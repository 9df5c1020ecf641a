//! The page around the canvas: start-up, the panic hook, and the loading and error messages of
//! `web/index.html` (`pickmilp_loading`, `pickmilp_error`).

use wasm_bindgen::prelude::*;

/// Makes the app eframe runs.
type MakeApp = fn(&eframe::CreationContext<'_>) -> Box<dyn eframe::App>;

/// Installs the panic hook and the logger, then starts `make_app` on the canvas
/// `pickmilp_canvas`.
pub(super) fn start(make_app: MakeApp) {
    std::panic::set_hook(Box::new(|info| {
        let message = format!("PickMILP stopped: {info}");
        web_sys::console::error_1(&JsValue::from_str(&message));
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
