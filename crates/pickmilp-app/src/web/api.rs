//! The JS API on `window.pickmilp`: `version`, `loadScene(scene)` (JSON text or an object),
//! `scene()` / `sceneObject()`, `solve(opts)` (a promise of the plan's JSON), `cancel()`,
//! `plan()` / `planObject()`, `on(event, listener)` / `off(event, listener)` for `progress` and
//! `plan` events, `compare(opts)` (a promise of the Compare tab's rows), `rejection()` / `inspectRejected(on)` (the rejected-plan mode: the verifier's
//! reasons only, never the refused trajectory), `frameCount()` and `settings()`; documented for course pages in `docs/js-api.md`, typed in
//! `web/pickmilp.d.ts`. Scenes and plans cross as JSON text everywhere, and as objects from the
//! `*Object` functions and in the events' payloads.
//!
//! The API's functions run outside the app's frame, so they only queue commands and read what
//! the app last published, in state shared through a thread local; the app takes the commands
//! at its next frame ([`before_frame`]) and publishes after it ([`after_frame`]).
//!
//! Nothing calls into JavaScript while that state is borrowed: a listener or a promise's
//! `then` may call the API again (`plan()`, `off(...)`, `solve()`), and a second borrow would
//! panic and stop the app. The frame's hooks collect the calls to make ([`Call`]: a listener
//! and its argument, a promise's resolve or reject and its value) while they publish, then
//! release the state and make them. After a panic (the page's hook sets the flag,
//! `super::page::stopped`) the app's state is whatever it was at the panic: every function
//! then throws, or rejects, "the app stopped after an internal error: …" instead of answering
//! from it, and the promises still waiting are rejected with the same ([`abandon`]).

use std::cell::RefCell;
use std::collections::VecDeque;

use eframe::egui;
use pickmilp::solver::{Progress, SolveOptions};
use pickmilp::{Model, Plan, Scene, SolverKind};
use wasm_bindgen::prelude::*;

use crate::app::PickApp;
use crate::document::files::MAX_SCENE_FILE_BYTES;
use crate::solve::job::{self, SolveSettings, MAX_TIME_LIMIT_SECS};

/// What the JS API asked for, done by the app at its next frame.
enum Command {
    Load(String),
    Cancel,
    Inspect(bool),
    Compare {
        settings: SolveSettings,
        printed: bool,
        resolve: js_sys::Function,
        reject: js_sys::Function,
    },
    Solve {
        settings: SolveSettings,
        resolve: js_sys::Function,
        reject: js_sys::Function,
    },
    Relax {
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
    frames: u64,
    /// The Plan panel's settings (`settings()`).
    settings: SolveSettings,
    commands: Vec<Command>,
    waiting: VecDeque<(js_sys::Function, js_sys::Function)>,
    /// Listeners of `progress` and of `plan` events, in the order they were added.
    progress_listeners: Vec<js_sys::Function>,
    plan_listeners: Vec<js_sys::Function>,
    /// The progress last told to the listeners.
    told_progress: Option<Progress>,
    /// `rejection()`: the rejected plan of the scene on screen, as JSON (its reasons, not its
    /// steps), or none.
    rejection_json: Option<String>,
    /// `status()`: what the app says and shows of the scene on screen, as JSON.
    status_json: String,
    /// The promise of a running `compare()`.
    compare_waiting: Option<(js_sys::Function, js_sys::Function)>,
    /// The promises of `relax()` calls, in the order their relaxations end.
    relax_waiting: VecDeque<(js_sys::Function, js_sys::Function)>,
}

/// The events `on(event, listener)` knows.
const EVENTS: &[&str] = &["progress", "plan"];

thread_local! {
    static SHARED: RefCell<Shared> = RefCell::new(Shared::default());
}

/// A JavaScript `Error` with `message`.
fn js_error(message: &str) -> JsValue {
    js_sys::Error::new(message).into()
}

/// The error every API function throws (or rejects with) once the app has panicked: its state
/// is what it was at the panic, so nothing it would answer could be trusted.
fn alive() -> Result<(), JsValue> {
    match super::page::stopped() {
        Some(why) => Err(js_error(&format!(
            "the app stopped after an internal error: {why}"
        ))),
        None => Ok(()),
    }
}

/// The events, one list of listeners each.
#[derive(Clone, Copy)]
enum Event {
    Progress,
    Plan,
}

/// What a call into JavaScript is given, made into a JavaScript value only when the call is
/// made (a value's making may run the page's code too: a setter on `Object.prototype`).
enum Arg {
    /// JSON text, passed as the object it parses to.
    Object(String),
    /// JSON text, passed as a string.
    Text(String),
    /// An `Error` with this message.
    Error(String),
    /// A progress report as `{seconds, primalBound, dualBound, nodes}`.
    Progress(Progress),
}

impl Arg {
    fn to_js(&self) -> JsValue {
        match self {
            Arg::Object(json) => parsed(json),
            Arg::Text(text) => JsValue::from_str(text),
            Arg::Error(message) => js_error(message),
            Arg::Progress(p) => progress_report(p),
        }
    }
}

/// A call into JavaScript, collected while the shared state is borrowed and made after it is
/// released: a listener or a promise's function may call the API again (`plan()`, `off`, …),
/// which borrows the state itself.
enum Call {
    /// Tells `listeners` of `event` `arg` (one value for all of them), each only if it is
    /// still registered when its turn comes (one may take another back with `off`).
    Tell {
        event: Event,
        listeners: Vec<js_sys::Function>,
        arg: Arg,
    },
    /// Settles a promise: `function` is its resolve or its reject.
    Settle {
        function: js_sys::Function,
        arg: Arg,
    },
}

/// Makes `calls` in order. The shared state must not be borrowed: each call may use the API.
/// A listener that throws does not keep the others from hearing.
fn make(calls: Vec<Call>) {
    for call in calls {
        match call {
            Call::Tell {
                event,
                listeners,
                arg,
            } => {
                let value = arg.to_js();
                for listener in listeners {
                    let registered = SHARED.with(|s| {
                        let s = s.borrow();
                        match event {
                            Event::Progress => &s.progress_listeners,
                            Event::Plan => &s.plan_listeners,
                        }
                        .contains(&listener)
                    });
                    if registered {
                        let _ = listener.call1(&JsValue::NULL, &value);
                    }
                }
            }
            Call::Settle { function, arg } => {
                let _ = function.call1(&JsValue::NULL, &arg.to_js());
            }
        }
    }
}

/// Before the app's frame: install the API once and do what the API asked for.
pub(super) fn before_frame(app: &mut PickApp, ctx: &egui::Context) {
    if super::page::stopped().is_some() {
        return;
    }
    let first = SHARED.with(|s| !s.borrow().installed);
    if first {
        if let Err(e) = install(ctx) {
            web_sys::console::error_1(&e);
        }
        SHARED.with(|s| s.borrow_mut().installed = true);
    }
    let commands = SHARED.with(|s| std::mem::take(&mut s.borrow_mut().commands));
    let mut calls = Vec::new();
    for command in commands {
        match command {
            Command::Load(json) => {
                let _ = app.import(&json, "the scene from JavaScript");
            }
            Command::Cancel => app.cancel_solve(),
            Command::Inspect(on) => {
                app.set_inspecting(on);
            }
            Command::Compare {
                settings,
                printed,
                resolve,
                reject,
            } => match app.start_comparison_with(ctx, settings, printed) {
                Ok(()) => SHARED.with(|s| s.borrow_mut().compare_waiting = Some((resolve, reject))),
                Err(e) => calls.push(Call::Settle {
                    function: reject,
                    arg: Arg::Error(format!("compare: {e}")),
                }),
            },
            Command::Solve {
                settings,
                resolve,
                reject,
            } => match app.start_solve(ctx, settings) {
                Ok(()) => SHARED.with(|s| s.borrow_mut().waiting.push_back((resolve, reject))),
                Err(e) => calls.push(Call::Settle {
                    function: reject,
                    arg: Arg::Error(e),
                }),
            },
            Command::Relax {
                settings,
                resolve,
                reject,
            } => match app.start_relaxation(ctx, settings) {
                Ok(()) => {
                    SHARED.with(|s| s.borrow_mut().relax_waiting.push_back((resolve, reject)))
                }
                Err(e) => calls.push(Call::Settle {
                    function: reject,
                    arg: Arg::Error(format!("relax: {e}")),
                }),
            },
        }
    }
    make(calls);
}

/// After the app's frame: publish the scene, the plan and the frame count, then (the state
/// published and released) tell the listeners and settle the promises of finished solves.
pub(super) fn after_frame(app: &mut PickApp) {
    if super::page::stopped().is_some() {
        return;
    }
    let finished: Vec<Result<Plan, String>> = std::mem::take(&mut app.rt.finished);
    let relaxed = std::mem::take(&mut app.rt.relaxation.uncollected);
    let mut calls = SHARED.with(|s| publish(&mut s.borrow_mut(), app, finished));
    calls.extend(SHARED.with(|s| settle_relaxations(&mut s.borrow_mut(), relaxed)));
    make(calls);
}

/// Publishes the frame's state into `s` and returns the calls it asks for, in order: the
/// `plan` listeners, a finished `compare()`, the `progress` listeners, the finished solves.
fn publish(s: &mut Shared, app: &PickApp, finished: Vec<Result<Plan, String>>) -> Vec<Call> {
    let mut calls = Vec::new();
    if s.scene.as_ref() != Some(&app.scene) {
        s.scene_json = app.scene.to_json();
        s.scene = Some(app.scene.clone());
    }
    // The verified plan of the scene on screen only: after an edit, none.
    let shown = app.current_plan();
    if s.plan.as_ref() != shown {
        // Serialised only when it changes, not every frame.
        s.plan_json = shown.map(Plan::to_json);
        s.plan = shown.cloned();
        if let Some(json) = &s.plan_json {
            if !s.plan_listeners.is_empty() {
                calls.push(Call::Tell {
                    event: Event::Plan,
                    listeners: s.plan_listeners.clone(),
                    arg: Arg::Object(json.clone()),
                });
            }
        }
    }
    s.frames = app.rt.frames;
    s.settings.clone_from(&app.settings);
    s.rejection_json = rejection_json(app);
    s.status_json = status_json(app);
    if let Some(c) = app.compare.comparison.as_ref().filter(|c| c.is_done()) {
        if let Some((resolve, _)) = s.compare_waiting.take() {
            calls.push(Call::Settle {
                function: resolve,
                arg: Arg::Object(comparison_json(c)),
            });
        }
    }
    calls.extend(tell_progress(s, app));
    for result in finished {
        let Some((resolve, reject)) = s.waiting.pop_front() else {
            continue;
        };
        calls.push(match result {
            Ok(plan) => Call::Settle {
                function: resolve,
                arg: Arg::Text(plan.to_json()),
            },
            Err(e) => Call::Settle {
                function: reject,
                arg: Arg::Error(e),
            },
        });
    }
    calls
}

/// The calls that settle the `relax()` promises of the relaxations that ended this frame.
fn settle_relaxations(s: &mut Shared, relaxed: Vec<crate::app::RelaxationResult>) -> Vec<Call> {
    let mut calls = Vec::new();
    for result in relaxed {
        let Some((resolve, reject)) = s.relax_waiting.pop_front() else {
            continue;
        };
        calls.push(match result {
            Ok(r) => Call::Settle {
                function: resolve,
                arg: Arg::Object(relaxation_json(&r)),
            },
            Err(e) => Call::Settle {
                function: reject,
                arg: Arg::Error(format!("relax: {e}")),
            },
        });
    }
    calls
}

/// A relaxation as `relax()` hands it out, in the API's names.
fn relaxation_json(r: &pickmilp::pipeline::relaxation::Relaxation) -> String {
    let points = |paths: &[Vec<glam::DVec3>]| -> Vec<Vec<[f64; 3]>> {
        paths
            .iter()
            .map(|p| p.iter().map(|v| v.to_array()).collect())
            .collect()
    };
    serde_json::json!({
        "model": r.model.name(),
        "printedHard": r.printed_hard,
        "objective": r.objective,
        "endEffectors": points(&r.end_effectors),
        "deliveries": points(&r.deliveries),
        "grasp": r.grasp,
        "pairs": r.pairs.iter().map(|p| serde_json::json!({
            "kind": p.kind, "a": p.a, "b": p.b, "z": p.z,
        })).collect::<Vec<_>>(),
    })
    .to_string()
}

/// After a panic: rejects every promise still waiting (a queued or running `solve()` or
/// `compare()`), so that no page waits forever for an app that has stopped. Called by the
/// panic hook; when the panic came while the shared state was borrowed, the promises cannot be
/// reached and stay pending (every later call still throws, [`alive`]).
pub(super) fn abandon(why: &str) {
    let Some(rejects) = SHARED.with(|s| {
        let mut s = s.try_borrow_mut().ok()?;
        let mut rejects: Vec<js_sys::Function> = s.waiting.drain(..).map(|(_, r)| r).collect();
        rejects.extend(s.compare_waiting.take().map(|(_, r)| r));
        rejects.extend(s.relax_waiting.drain(..).map(|(_, r)| r));
        for command in std::mem::take(&mut s.commands) {
            if let Command::Solve { reject, .. }
            | Command::Compare { reject, .. }
            | Command::Relax { reject, .. } = command
            {
                rejects.push(reject);
            }
        }
        Some(rejects)
    }) else {
        return;
    };
    let message = format!("the app stopped after an internal error: {why}");
    make(
        rejects
            .into_iter()
            .map(|function| Call::Settle {
                function,
                arg: Arg::Error(message.clone()),
            })
            .collect(),
    );
}

/// The rejected plan of the scene on screen as `rejection()` reports it: whether it is being
/// inspected and the verifier's violations (step, message, the boxes' names). Its steps are
/// left out: a refused trajectory is never handed out.
fn rejection_json(app: &PickApp) -> Option<String> {
    let rejected = app.rejected_plan()?;
    let violations: Vec<serde_json::Value> = rejected
        .violations
        .iter()
        .map(|v| {
            let objects: Vec<String> = v
                .objects
                .iter()
                .map(|&o| crate::document::Item::from_object(o).name(&rejected.scene))
                .collect();
            serde_json::json!({"t": v.t, "message": v.message, "objects": objects})
        })
        .collect();
    Some(
        serde_json::json!({
            "inspecting": app.inspected().is_some(),
            "violations": violations,
        })
        .to_string(),
    )
}

/// A comparison's rows as `compare()` resolves with them: per model its name, whether it is
/// the printed Hard model, and the outcome's status, verdict, sizes, effort, time and
/// objectives (`error` instead when the solve did not run). Never a refused plan's steps.
fn comparison_json(c: &crate::solve::compare::Comparison) -> String {
    let rows: Vec<serde_json::Value> = c
        .entries
        .iter()
        .map(|e| {
            let head = (e.settings.model.name(), e.settings.printed_hard);
            match &e.outcome {
                Some(Ok(p)) => serde_json::json!({
                    "model": head.0, "printedHard": head.1, "label": e.label(),
                    "status": p.status.name(), "verified": p.verified,
                    "binaries": p.stats.binaries, "rows": p.stats.constraints,
                    "wholeBinaries": e.whole_binaries, "stepsBuilt": p.stats.steps_built,
                    "rootLpBound": p.stats.root_lp_bound,
                    "rootGap": crate::solve::compare::root_gap(p),
                    "binariesPresolved": p.stats.binaries_presolved, "nodes": p.stats.nodes,
                    "lpIterations": p.stats.lp_iterations, "seconds": p.stats.seconds,
                    "jTime": p.j_time, "jDist": p.j_dist, "jRoute": p.j_route,
                    "objective": p.objective,
                }),
                Some(Err(why)) => serde_json::json!({
                    "model": head.0, "printedHard": head.1, "label": e.label(), "error": why,
                }),
                None => serde_json::json!({
                    "model": head.0, "printedHard": head.1, "label": e.label(),
                    "error": "not solved (cancelled)",
                }),
            }
        })
        .collect();
    serde_json::Value::Array(rows).to_string()
}

/// JSON text as a JavaScript object (`null` if it does not parse, which our own JSON always does).
fn parsed(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap_or(JsValue::NULL)
}

/// The call that tells the `progress` listeners the latest report, once per report: the
/// running solve's, or the last one of a solve that ended since the last frame (a solve whose
/// reports all arrive with its end is heard too).
fn tell_progress(s: &mut Shared, app: &PickApp) -> Option<Call> {
    let progress = app.rt.last_progress?;
    if s.told_progress == Some(progress) || s.progress_listeners.is_empty() {
        return None;
    }
    s.told_progress = Some(progress);
    Some(Call::Tell {
        event: Event::Progress,
        listeners: s.progress_listeners.clone(),
        arg: Arg::Progress(progress),
    })
}

/// A progress report as the `progress` listeners get it, `{seconds, primalBound, dualBound,
/// nodes}` (`null` where the backend cannot say).
fn progress_report(progress: &Progress) -> JsValue {
    let report = js_sys::Object::new();
    let number = |v: Option<f64>| v.map_or(JsValue::NULL, JsValue::from_f64);
    for (key, value) in [
        ("seconds", JsValue::from_f64(progress.seconds)),
        ("primalBound", number(progress.primal_bound)),
        ("dualBound", number(progress.dual_bound)),
        ("nodes", number(progress.nodes.map(|n| n as f64))),
    ] {
        let _ = js_sys::Reflect::set(&report, &JsValue::from_str(key), &value);
    }
    report.into()
}

/// The options `solve(opts)` reads; any other key is an error.
const SOLVE_OPTIONS: &[&str] = &["model", "solver", "timeLimitSecs", "printedHard", "fast"];

/// The settings `solve(opts)` asks for: `base` (the defaults) with what `opts` sets of
/// `model`, `solver`, `timeLimitSecs`, `printedHard` and `fast`; an error names a bad option.
fn settings_from(opts: &JsValue, base: &SolveSettings) -> Result<SolveSettings, String> {
    let mut settings = base.clone();
    if opts.is_undefined() || opts.is_null() {
        return Ok(settings);
    }
    if !opts.is_object() {
        return Err("solve(opts): opts must be an object".into());
    }
    // Unknown keys are errors, as in scenes: a misspelt option must not be ignored.
    for key in js_sys::Object::keys(&js_sys::Object::from(opts.clone())).iter() {
        let key = key.as_string().unwrap_or_default();
        if !SOLVE_OPTIONS.contains(&key.as_str()) {
            return Err(format!(
                "solve(opts): unknown option '{key}' (the options are {})",
                SOLVE_OPTIONS.join(", ")
            ));
        }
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
            format!("solve(opts): opts.model: unknown model '{name}' (baseline, hard, hard-soft)")
        })?;
    }
    let solver = get("solver");
    if !solver.is_undefined() {
        let name = solver
            .as_string()
            .ok_or("solve(opts): opts.solver must be a string")?;
        let kind = SolverKind::from_name(&name)
            .ok_or_else(|| format!("solve(opts): opts.solver: unknown solver '{name}'"))?;
        if !job::solver_available(kind) {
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
        SolveOptions::check_time_limit(secs)
            .map_err(|why| format!("solve(opts): opts.timeLimitSecs {why}"))?;
        if secs > MAX_TIME_LIMIT_SECS {
            return Err(format!(
                "solve(opts): opts.timeLimitSecs must be at most {MAX_TIME_LIMIT_SECS} s, got {secs}"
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

/// Sets `window.pickmilp` to the API object. Its functions live as long as the page (the
/// closures are handed to JavaScript's garbage collector).
fn install(ctx: &egui::Context) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| js_error("no window"))?;
    let api = js_sys::Object::new();
    let set =
        |name: &str, value: &JsValue| js_sys::Reflect::set(&api, &JsValue::from_str(name), value);
    set("version", &JsValue::from_str(env!("CARGO_PKG_VERSION")))?;
    set("loadScene", &load_scene_fn(ctx))?;
    set("scene", &scene_fn())?;
    set("solve", &solve_fn(ctx))?;
    set("cancel", &cancel_fn(ctx))?;
    set("plan", &plan_fn())?;
    set("sceneObject", &scene_object_fn())?;
    set("planObject", &plan_object_fn())?;
    set("on", &listener_fn(true))?;
    set("off", &listener_fn(false))?;
    set("compare", &compare_fn(ctx))?;
    set("rejection", &rejection_fn())?;
    set("inspectRejected", &inspect_rejected_fn(ctx))?;
    set("frameCount", &frame_count_fn())?;
    set("settings", &settings_fn())?;
    set("relax", &relax_fn(ctx))?;
    set("status", &status_fn())?;
    js_sys::Reflect::set(&window, &JsValue::from_str("pickmilp"), &api)?;
    #[cfg(debug_assertions)]
    js_sys::Reflect::set(
        &window,
        &JsValue::from_str("pickmilpTestPanic"),
        &test_panic_fn(),
    )?;
    Ok(())
}

/// `loadScene(scene)`: validates the scene (JSON text, or an object as `sceneObject()` gives)
/// at the call (a bad one throws) and queues it for the app's next frame.
fn load_scene_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn(JsValue) -> Result<(), JsValue>>::new(move |json: JsValue| {
        alive()?;
        let text = if json.is_object() {
            js_sys::JSON::stringify(&json)
                .ok()
                .and_then(|t| t.as_string())
                .ok_or_else(|| js_error("loadScene(scene): the object cannot be written as JSON"))?
        } else {
            json.as_string()
                .ok_or_else(|| js_error("loadScene(scene): scene must be JSON text or an object"))?
        };
        let limit = MAX_SCENE_FILE_BYTES as usize;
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
    })
    .into_js_value()
}

/// `scene()`: the app's scene as JSON.
fn scene_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<String, JsValue>>::new(|| {
        alive()?;
        Ok(SHARED.with(|s| s.borrow().scene_json.clone()))
    })
    .into_js_value()
}

/// `solve(opts)`: a promise, queued for the app's next frame, that settles when the solve
/// ends; options it cannot read reject at once.
fn solve_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn(JsValue) -> js_sys::Promise>::new(move |opts: JsValue| {
        // The documented defaults (`docs/js-api.md`), not whatever the panel shows.
        let parsed = settings_from(&opts, &SolveSettings::default());
        queued_promise(&parsed, &repaint, |settings, resolve, reject| {
            Command::Solve {
                settings,
                resolve,
                reject,
            }
        })
    })
    .into_js_value()
}

/// A promise whose command (made by `command` from `parsed`'s value and the promise's
/// functions) is queued for the app's next frame, or that rejects at once with `parsed`'s error
/// (or because the app has stopped).
fn queued_promise<T: Clone>(
    parsed: &Result<T, String>,
    repaint: &egui::Context,
    command: impl Fn(T, js_sys::Function, js_sys::Function) -> Command,
) -> js_sys::Promise {
    if let Err(stopped) = alive() {
        return js_sys::Promise::reject(&stopped);
    }
    js_sys::Promise::new(&mut |resolve, reject| match parsed {
        Ok(value) => {
            SHARED.with(|s| {
                s.borrow_mut()
                    .commands
                    .push(command(value.clone(), resolve, reject))
            });
            repaint.request_repaint();
        }
        Err(e) => {
            let _ = reject.call1(&JsValue::NULL, &js_error(e));
        }
    })
}

/// `cancel()`: stops the running solve, if any, at the app's next frame; its `solve()`
/// promise then resolves with the best verified plan found so far (status `cancelled`).
fn cancel_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn() -> Result<(), JsValue>>::new(move || {
        alive()?;
        SHARED.with(|s| s.borrow_mut().commands.push(Command::Cancel));
        repaint.request_repaint();
        Ok(())
    })
    .into_js_value()
}

/// `plan()`: the verified plan of the scene on screen as JSON, or null (none yet, or the scene
/// was edited since).
fn plan_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| s.borrow().plan_json.clone());
        Ok(json.map_or(JsValue::NULL, |p| JsValue::from_str(&p)))
    })
    .into_js_value()
}

/// `sceneObject()`: the app's scene as an object.
fn scene_object_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| s.borrow().scene_json.clone());
        Ok(parsed(&json))
    })
    .into_js_value()
}

/// `planObject()`: `plan()` as an object, or null.
fn plan_object_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| s.borrow().plan_json.clone());
        Ok(json.as_deref().map_or(JsValue::NULL, parsed))
    })
    .into_js_value()
}

/// `on(event, listener)` (`add`) or `off(event, listener)`: `progress` listeners get each
/// report of a running solve, `plan` listeners each new verified plan of the scene on screen
/// (an object, as `planObject()`). An unknown event or a listener that is not a function throws.
fn listener_fn(add: bool) -> JsValue {
    let name = if add { "on" } else { "off" };
    Closure::<dyn Fn(JsValue, JsValue) -> Result<(), JsValue>>::new(
        move |event: JsValue, listener: JsValue| {
            alive()?;
            let event = event.as_string().unwrap_or_default();
            if !EVENTS.contains(&event.as_str()) {
                return Err(js_error(&format!(
                    "{name}(event, listener): unknown event '{event}' (the events are {})",
                    EVENTS.join(", ")
                )));
            }
            let listener: js_sys::Function = listener.dyn_into().map_err(|_| {
                js_error(&format!(
                    "{name}(event, listener): listener must be a function"
                ))
            })?;
            SHARED.with(|s| {
                let mut s = s.borrow_mut();
                let list = if event == "progress" {
                    &mut s.progress_listeners
                } else {
                    &mut s.plan_listeners
                };
                list.retain(|l| l != &listener);
                if add {
                    list.push(listener);
                }
            });
            Ok(())
        },
    )
    .into_js_value()
}

/// The options `compare(opts)` reads: those of `solve()` but the model (it solves them all).
const COMPARE_OPTIONS: &[&str] = &["solver", "timeLimitSecs", "printedHard", "fast"];

/// `compare(opts)`: a promise of the Compare tab's rows for the scene on screen, the three
/// models (and with `printedHard: true` the Hard models as printed) solved one after another;
/// options it cannot read reject at once.
fn compare_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn(JsValue) -> js_sys::Promise>::new(move |opts: JsValue| {
        let parsed = compare_settings(&opts);
        queued_promise(&parsed, &repaint, |(settings, printed), resolve, reject| {
            Command::Compare {
                settings,
                printed,
                resolve,
                reject,
            }
        })
    })
    .into_js_value()
}

/// The settings of `compare(opts)` and whether to add the printed Hard models.
fn compare_settings(opts: &JsValue) -> Result<(SolveSettings, bool), String> {
    if opts.is_object() {
        for key in js_sys::Object::keys(&js_sys::Object::from(opts.clone())).iter() {
            let key = key.as_string().unwrap_or_default();
            if !COMPARE_OPTIONS.contains(&key.as_str()) {
                return Err(format!(
                    "compare(opts): unknown option '{key}' (the options are {})",
                    COMPARE_OPTIONS.join(", ")
                ));
            }
        }
    }
    let settings = settings_from(opts, &SolveSettings::default())
        .map_err(|e| e.replacen("solve(opts)", "compare(opts)", 1))?;
    let printed = settings.printed_hard;
    Ok((
        SolveSettings {
            printed_hard: false,
            ..settings
        },
        printed,
    ))
}

/// `rejection()`: the rejected plan of the scene on screen (`{inspecting, violations}`), or
/// null when the last solve of this scene gave none.
fn rejection_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| s.borrow().rejection_json.clone());
        Ok(json.as_deref().map_or(JsValue::NULL, parsed))
    })
    .into_js_value()
}

/// `inspectRejected(on)`: starts (`true`, the default) or ends the rejected-plan mode at the
/// app's next frame; returns whether there is a rejected plan of the scene on screen.
fn inspect_rejected_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn(JsValue) -> Result<bool, JsValue>>::new(move |on: JsValue| {
        alive()?;
        let on = on.as_bool().unwrap_or(true);
        let there = SHARED.with(|s| {
            let mut s = s.borrow_mut();
            s.commands.push(Command::Inspect(on));
            s.rejection_json.is_some()
        });
        repaint.request_repaint();
        Ok(there)
    })
    .into_js_value()
}

/// `frameCount()`: frames the app has painted.
fn frame_count_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<f64, JsValue>>::new(|| {
        alive()?;
        Ok(SHARED.with(|s| s.borrow().frames as f64))
    })
    .into_js_value()
}

/// `relax(opts)`: a promise of the LP relaxation of the scene's model (`opts.model`, with
/// `opts.solver`), drawn in the view in place of the plan once it is solved.
fn relax_fn(ctx: &egui::Context) -> JsValue {
    let repaint = ctx.clone();
    Closure::<dyn Fn(JsValue) -> js_sys::Promise>::new(move |opts: JsValue| {
        let parsed = settings_from(&opts, &SolveSettings::default())
            .map_err(|e| e.replacen("solve(opts)", "relax(opts)", 1));
        queued_promise(&parsed, &repaint, |settings, resolve, reject| {
            Command::Relax {
                settings,
                resolve,
                reject,
            }
        })
    })
    .into_js_value()
}

/// What `status()` says of `app`: its status line, and which result of the scene on screen it
/// shows (never one of another scene or of an earlier version of it).
fn status_json(app: &PickApp) -> String {
    let line = app.status_line();
    let shown = app.shown.as_ref();
    serde_json::json!({
        "text": line.as_ref().map(|n| n.text.clone()),
        "isError": line.as_ref().is_some_and(|n| n.is_error),
        "planShown": app.current_plan().is_some(),
        "stalePlanShown": shown.is_some_and(|s| s.scene != app.scene),
        "relaxationShown": app.drawn_relaxation().is_some(),
        "rejectedShown": app.inspected().is_some(),
    })
    .to_string()
}

/// `status()`: the app's status line and what it shows, for course pages and tests.
fn status_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| s.borrow().status_json.clone());
        Ok(parsed(&json))
    })
    .into_js_value()
}

/// `settings()`: the Plan panel's settings, in `solve()`'s option names (what a share link
/// set, or the user).
fn settings_fn() -> JsValue {
    Closure::<dyn Fn() -> Result<JsValue, JsValue>>::new(|| {
        alive()?;
        let json = SHARED.with(|s| {
            let settings = &s.borrow().settings;
            serde_json::json!({
                "model": settings.model.name(),
                "solver": settings.solver.name(),
                "timeLimitSecs": settings.time_limit_secs,
                "printedHard": settings.printed_hard,
                "fast": settings.fast,
            })
            .to_string()
        });
        Ok(parsed(&json))
    })
    .into_js_value()
}

/// `window.pickmilpTestPanic()`, in debug builds only (the browser test's): panics inside the
/// app, so that the test can see what a page gets from the API after an internal error. Not
/// part of the API, and absent from a release build.
#[cfg(debug_assertions)]
fn test_panic_fn() -> JsValue {
    Closure::<dyn Fn()>::new(|| panic!("a panic asked for by pickmilpTestPanic()")).into_js_value()
}
