//! The browser side: start-up, the panic hook, links that carry a scene, and the JS API on
//! `window.pickmilp` for course pages and tests.
//!
//! The JS API goes through the same code as the buttons: `loadScene` imports like "Open…"
//! (validated, never replacing the scene with a broken one), `solve` starts a solve like the
//! Solve button and resolves when it ends.

use pickmilp::explain::ObjectRef;

use crate::document::Item;
use crate::share;

/// Where the native app's share links point: the address `cargo xtask serve` serves.
pub const LOCAL_SERVE_URL: &str = "http://127.0.0.1:8080/";

/// The box a "why no plan" reason names.
pub fn item_of(object: ObjectRef) -> Item {
    match object {
        ObjectRef::EndEffector(i) => Item::Gripper(i),
        ObjectRef::Delivery(j) => Item::Delivery(j),
        ObjectRef::Obstacle(k) => Item::Obstacle(k),
    }
}

/// A link that opens `scene_json` in the web app.
pub fn share_link(scene_json: &str) -> String {
    format!("{}#{}", page_url(), share::fragment(scene_json))
}

#[cfg(not(target_arch = "wasm32"))]
fn page_url() -> String {
    LOCAL_SERVE_URL.to_owned()
}

#[cfg(target_arch = "wasm32")]
fn page_url() -> String {
    web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?))
        })
        .unwrap_or_else(|| LOCAL_SERVE_URL.to_owned())
}

#[cfg(target_arch = "wasm32")]
pub use wasm::{after_frame, before_frame, start};

#[cfg(target_arch = "wasm32")]
mod wasm {
    use std::cell::RefCell;
    use std::collections::VecDeque;

    use eframe::egui;
    use pickmilp::{Model, Plan, Scene, SolverKind};
    use wasm_bindgen::prelude::*;

    use crate::app::PickApp;
    use crate::job::{SolveSettings, MAX_TIME_LIMIT_SECS};

    /// What the JS API asked for, done by the app at its next frame.
    enum Command {
        Load(String),
        Solve {
            settings: SolveSettings,
            resolve: js_sys::Function,
            reject: js_sys::Function,
        },
    }

    /// State shared between the app and the JS API's functions.
    #[derive(Default)]
    struct Shared {
        installed: bool,
        scene: Option<Scene>,
        scene_json: String,
        plan: Option<Plan>,
        plan_json: Option<String>,
        settings: SolveSettings,
        frames: u64,
        commands: Vec<Command>,
        waiting: VecDeque<(js_sys::Function, js_sys::Function)>,
    }

    thread_local! {
        static SHARED: RefCell<Shared> = RefCell::new(Shared::default());
    }

    fn js_error(message: &str) -> JsValue {
        js_sys::Error::new(message).into()
    }

    /// Starts the app on the page's canvas; shows a readable error instead of a dead canvas
    /// if anything goes wrong, now or later.
    pub fn start() {
        std::panic::set_hook(Box::new(|info| {
            let message = format!("PickMILP stopped: {info}");
            web_sys::console::error_1(&JsValue::from_str(&message));
            show_error(&format!(
                "{message}\n\nYour scene was saved a moment ago: reload the page to go on."
            ));
        }));
        let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
        wasm_bindgen_futures::spawn_local(async {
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
                    Box::new(|cc| Ok(Box::new(PickApp::new(cc)))),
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

    /// Before the app's frame: install the API once, open a scene from the link, and do what
    /// the API asked for.
    pub fn before_frame(app: &mut PickApp, ctx: &egui::Context) {
        // Every frame, not only at start: a link pasted into the same tab only changes the hash.
        open_link_scene(app);
        let first = SHARED.with(|s| !s.borrow().installed);
        if first {
            if let Err(e) = install(ctx) {
                web_sys::console::error_1(&e);
            }
            SHARED.with(|s| s.borrow_mut().installed = true);
        }
        let commands = SHARED.with(|s| std::mem::take(&mut s.borrow_mut().commands));
        for command in commands {
            match command {
                Command::Load(json) => {
                    let _ = app.import(&json, "the scene from JavaScript");
                }
                Command::Solve {
                    settings,
                    resolve,
                    reject,
                } => match app.start_solve(ctx, settings) {
                    Ok(()) => SHARED.with(|s| s.borrow_mut().waiting.push_back((resolve, reject))),
                    Err(e) => {
                        let _ = reject.call1(&JsValue::NULL, &js_error(&e));
                    }
                },
            }
        }
    }

    /// After the app's frame: publish the scene, the plan and the frame count, and settle the
    /// promises of finished solves.
    pub fn after_frame(app: &mut PickApp) {
        let finished: Vec<Result<Plan, String>> = std::mem::take(&mut app.rt.finished);
        SHARED.with(|s| {
            let mut s = s.borrow_mut();
            if s.scene.as_ref() != Some(&app.scene) {
                s.scene_json = app.scene.to_json();
                s.scene = Some(app.scene.clone());
            }
            let shown = app.shown.as_ref().map(|p| &p.plan).filter(|p| p.verified);
            if s.plan.as_ref() != shown {
                // Serialised only when it changes, not every frame.
                s.plan_json = shown.map(Plan::to_json);
                s.plan = shown.cloned();
            }
            s.settings = app.settings.clone();
            s.frames = app.rt.frames;
            for result in finished {
                let Some((resolve, reject)) = s.waiting.pop_front() else {
                    continue;
                };
                let _ = match result {
                    Ok(plan) => resolve.call1(&JsValue::NULL, &JsValue::from_str(&plan.to_json())),
                    Err(e) => reject.call1(&JsValue::NULL, &js_error(&e)),
                };
            }
        });
    }

    fn open_link_scene(app: &mut PickApp) {
        let Some(window) = web_sys::window() else {
            return;
        };
        let hash = window.location().hash().unwrap_or_default();
        if hash.len() <= 1 {
            return;
        }
        match crate::share::scene_from_fragment(&hash) {
            Ok(Some(json)) => {
                let _ = app.import(&json, "the scene from the link");
            }
            Ok(None) => return,
            Err(e) => {
                app.rt.notice = Some(crate::app::Notice {
                    text: format!("the link's scene was not opened: {e}"),
                    is_error: true,
                });
            }
        }
        // The link has been read; a reload must not undo the edits made since.
        if let (Ok(history), Ok(path)) = (window.history(), window.location().pathname()) {
            let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&path));
        }
    }

    fn settings_from(opts: &JsValue, base: &SolveSettings) -> Result<SolveSettings, String> {
        let mut settings = base.clone();
        if opts.is_undefined() || opts.is_null() {
            return Ok(settings);
        }
        if !opts.is_object() {
            return Err("solve(opts): opts must be an object".into());
        }
        let get = |key: &str| {
            js_sys::Reflect::get(opts, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
        };
        let model = get("model");
        if !model.is_undefined() {
            let name = model
                .as_string()
                .ok_or("solve(opts): opts.model must be a string")?;
            settings.model = Model::from_name(&name).ok_or_else(|| {
                format!(
                    "solve(opts): opts.model: unknown model '{name}' (baseline, hard, hard-soft)"
                )
            })?;
        }
        let solver = get("solver");
        if !solver.is_undefined() {
            let name = solver
                .as_string()
                .ok_or("solve(opts): opts.solver must be a string")?;
            let kind = SolverKind::from_name(&name)
                .ok_or_else(|| format!("solve(opts): opts.solver: unknown solver '{name}'"))?;
            if !crate::job::solver_available(kind) {
                return Err(format!(
                    "solve(opts): opts.solver: {name} is not available in the browser"
                ));
            }
            settings.solver = kind;
        }
        let limit = get("timeLimitSecs");
        if !limit.is_undefined() {
            let secs = limit
                .as_f64()
                .ok_or("solve(opts): opts.timeLimitSecs must be a number")?;
            if !(secs.is_finite() && secs > 0.0 && secs <= MAX_TIME_LIMIT_SECS) {
                return Err(format!(
                    "solve(opts): opts.timeLimitSecs must be in (0, {MAX_TIME_LIMIT_SECS}], got {secs}"
                ));
            }
            settings.time_limit_secs = secs;
        }
        for (key, field) in [
            ("printedHard", &mut settings.printed_hard),
            ("fast", &mut settings.fast),
        ] {
            let v = get(key);
            if !v.is_undefined() {
                *field = v
                    .as_bool()
                    .ok_or_else(|| format!("solve(opts): opts.{key} must be a boolean"))?;
            }
        }
        Ok(settings)
    }

    fn install(ctx: &egui::Context) -> Result<(), JsValue> {
        let window = web_sys::window().ok_or_else(|| js_error("no window"))?;
        let api = js_sys::Object::new();
        let set = |name: &str, value: &JsValue| {
            js_sys::Reflect::set(&api, &JsValue::from_str(name), value)
        };
        set("version", &JsValue::from_str(env!("CARGO_PKG_VERSION")))?;

        let repaint = ctx.clone();
        let load = Closure::<dyn Fn(JsValue) -> Result<(), JsValue>>::new(move |json: JsValue| {
            let text = json
                .as_string()
                .ok_or_else(|| js_error("loadScene(json): json must be a string"))?;
            let limit = crate::files::MAX_SCENE_FILE_BYTES as usize;
            if text.len() > limit {
                return Err(js_error(&format!(
                    "loadScene: the scene is {} bytes; scenes are at most {limit}",
                    text.len()
                )));
            }
            // Validated here, so that a bad scene throws at the call; the app takes it at its
            // next frame, and only then does scene() return it (it returns the app's scene).
            Scene::from_json(&text).map_err(|e| js_error(&format!("loadScene: {e}")))?;
            SHARED.with(|s| {
                let mut s = s.borrow_mut();
                // Only the last scene loaded before the next frame counts: a loop of calls
                // cannot queue without bound.
                s.commands.retain(|c| !matches!(c, Command::Load(_)));
                s.commands.push(Command::Load(text));
            });
            repaint.request_repaint();
            Ok(())
        });
        set("loadScene", load.as_ref())?;
        load.forget();

        let scene =
            Closure::<dyn Fn() -> String>::new(|| SHARED.with(|s| s.borrow().scene_json.clone()));
        set("scene", scene.as_ref())?;
        scene.forget();

        let repaint = ctx.clone();
        let solve = Closure::<dyn Fn(JsValue) -> js_sys::Promise>::new(move |opts: JsValue| {
            let base = SHARED.with(|s| s.borrow().settings.clone());
            let parsed = settings_from(&opts, &base);
            let repaint = repaint.clone();
            js_sys::Promise::new(&mut move |resolve, reject| match &parsed {
                Ok(settings) => {
                    SHARED.with(|s| {
                        s.borrow_mut().commands.push(Command::Solve {
                            settings: settings.clone(),
                            resolve,
                            reject,
                        })
                    });
                    repaint.request_repaint();
                }
                Err(e) => {
                    let _ = reject.call1(&JsValue::NULL, &js_error(e));
                }
            })
        });
        set("solve", solve.as_ref())?;
        solve.forget();

        let plan = Closure::<dyn Fn() -> JsValue>::new(|| {
            SHARED.with(|s| {
                s.borrow()
                    .plan_json
                    .clone()
                    .map_or(JsValue::NULL, |p| JsValue::from_str(&p))
            })
        });
        set("plan", plan.as_ref())?;
        plan.forget();

        let frames = Closure::<dyn Fn() -> f64>::new(|| SHARED.with(|s| s.borrow().frames as f64));
        set("frameCount", frames.as_ref())?;
        frames.forget();

        js_sys::Reflect::set(&window, &JsValue::from_str("pickmilp"), &api)?;
        Ok(())
    }
}
