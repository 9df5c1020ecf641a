//! The browser's solve worker: receives a [`super::job::JobRequest`] as JSON, runs it with
//! [`super::job::run`] and posts [`super::job::JobEvent`]s back as JSON, progress included.
//! Built from `src/bin/worker.rs` as a Web Worker (`xtask/src/bundle.rs`), so that the page
//! keeps painting while the solver works. At start it loads HiGHS compiled to WebAssembly
//! (`highs.js`, copied next to the page from npm's `highs`) for the `highs-wasm` solver;
//! microlp needs nothing.

/// The first message a worker posts: it is listening.
pub const READY_MESSAGE: &str = "pickmilp-worker-ready";

/// Minimum time between two progress messages (s): enough for a live display, few enough
/// messages not to slow the solve.
#[cfg(target_arch = "wasm32")]
const PROGRESS_INTERVAL_SECS: f64 = 0.1;

/// The script and binary of HiGHS in WebAssembly, next to the page.
#[cfg(target_arch = "wasm32")]
const HIGHS_SCRIPT: &str = "./highs.js";
#[cfg(target_arch = "wasm32")]
const HIGHS_WASM: &str = "./highs.wasm";

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::cell::RefCell;
    use std::rc::Rc;

    use js_sys::{Function, Object, Reflect};
    use wasm_bindgen::prelude::*;

    use super::{HIGHS_SCRIPT, HIGHS_WASM, PROGRESS_INTERVAL_SECS, READY_MESSAGE};
    use crate::solve::highs_js::HighsJs;
    use crate::solve::job::{self, JobEvent, JobRequest};

    thread_local! {
        /// The loaded `highs` module, or why it could not be loaded.
        static HIGHS: RefCell<Option<Result<JsValue, String>>> = const { RefCell::new(None) };
    }

    fn scope() -> web_sys::DedicatedWorkerGlobalScope {
        js_sys::global().unchecked_into()
    }

    fn post(event: &JobEvent) {
        if let Ok(text) = serde_json::to_string(event) {
            let _ = scope().post_message(&JsValue::from_str(&text));
        }
    }

    async fn load_highs() -> Result<JsValue, String> {
        let describe = |e: JsValue| format!("{e:?}");
        scope()
            .import_scripts_1(HIGHS_SCRIPT)
            .map_err(|e| format!("cannot load {HIGHS_SCRIPT}: {}", describe(e)))?;
        let factory: Function = Reflect::get(&js_sys::global(), &JsValue::from_str("Module"))
            .map_err(describe)?
            .dyn_into()
            .map_err(|_| format!("{HIGHS_SCRIPT} defines no Module factory"))?;
        let options = Object::new();
        let locate = Closure::<dyn Fn(JsValue) -> JsValue>::new(|_file: JsValue| {
            JsValue::from_str(HIGHS_WASM)
        });
        Reflect::set(&options, &JsValue::from_str("locateFile"), locate.as_ref())
            .map_err(describe)?;
        locate.forget();
        let promise: js_sys::Promise = factory
            .call1(&JsValue::NULL, &options)
            .map_err(describe)?
            .dyn_into()
            .map_err(|_| "the highs factory returned no promise".to_owned())?;
        wasm_bindgen_futures::JsFuture::from(promise)
            .await
            .map_err(|e| format!("HiGHS (WebAssembly) failed to start: {}", describe(e)))
    }

    fn handle(text: &str) -> JobEvent {
        let request = match serde_json::from_str::<JobRequest>(text) {
            Ok(r) => r,
            Err(e) => {
                return JobEvent::Failed {
                    message: format!("bad request: {e}"),
                }
            }
        };
        let last = Rc::new(std::cell::Cell::new(f64::NEG_INFINITY));
        let report: Rc<dyn Fn(&pickmilp::solver::Progress)> = Rc::new(move |p| {
            if p.seconds - last.get() >= PROGRESS_INTERVAL_SECS {
                last.set(p.seconds);
                post(&JobEvent::Progress(*p));
            }
        });
        let mut offer = |plan: pickmilp::Plan| {
            post(&JobEvent::Incumbent {
                plan: Box::new(plan),
            })
        };
        if request.settings.solver == pickmilp::SolverKind::HighsWasm {
            let highs = HIGHS.with(|h| h.borrow().clone());
            return match highs {
                Some(Ok(module)) => {
                    let backend = HighsJs::new(module, report.clone());
                    job::run(
                        &request,
                        None,
                        Some(&backend),
                        &mut |p| report(p),
                        &mut offer,
                    )
                }
                Some(Err(e)) => JobEvent::Failed { message: e },
                None => JobEvent::Failed {
                    message: "HiGHS (WebAssembly) is still loading".into(),
                },
            };
        }
        job::run(&request, None, None, &mut |p| report(p), &mut offer)
    }

    pub fn start() {
        std::panic::set_hook(Box::new(|info| {
            post(&JobEvent::Failed {
                message: format!("the solver crashed: {info}"),
            });
        }));
        wasm_bindgen_futures::spawn_local(async {
            let highs = load_highs().await;
            if let Err(e) = &highs {
                web_sys::console::warn_1(&JsValue::from_str(e));
            }
            HIGHS.with(|h| *h.borrow_mut() = Some(highs));
            let on_message =
                Closure::<dyn FnMut(web_sys::MessageEvent)>::new(|event: web_sys::MessageEvent| {
                    let text = event.data().as_string().unwrap_or_default();
                    post(&handle(&text));
                });
            scope().set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            on_message.forget();
            let _ = scope().post_message(&JsValue::from_str(READY_MESSAGE));
        });
    }
}

/// Loads HiGHS, installs the message handler and says it is ready. Call once, from the
/// worker's `main`.
#[cfg(target_arch = "wasm32")]
pub fn start() {
    imp::start();
}
