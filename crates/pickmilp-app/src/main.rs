//! The app's entry point: a native window, or (in the web build, `cargo xtask serve`) the web
//! page's canvas.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title("PickMILP")
            .with_inner_size([1400.0, 860.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    eframe::run_native(
        "PickMILP",
        options,
        Box::new(|cc| Ok(Box::new(pickmilp_app::PickApp::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {
    pickmilp_app::web::start();
}
