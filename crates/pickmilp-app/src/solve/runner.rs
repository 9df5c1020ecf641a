//! Runs a solve without blocking the UI: on a thread natively, in a Web Worker in the browser.
//!
//! Natively Cancel sets the backend's cancel flag and the solve returns what it has (status
//! `cancelled`, with its best verified plan if it found one). A Web Worker cannot look at a
//! flag while it computes, so in the browser Cancel terminates the worker and starts a fresh
//! one: the backend returns nothing ([`Outcome::Cancelled`]), and what the solve has is the
//! best verified plan it reported on the way ([`RunningSolve::best`], the fast mode's first
//! plan), which the app ends with.

use pickmilp::solver::Progress;
use web_time::Instant;

use super::job::{JobEvent, JobRequest};

/// How a running solve ends.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// The job finished (see [`JobEvent::Done`] and [`JobEvent::Failed`]).
    Finished(JobEvent),
    /// The user cancelled and the backend could not return anything (browser).
    Cancelled,
}

/// The most progress reports a solve keeps for its plot: past it, every second one is
/// dropped, so a long solve keeps its whole course at half the resolution.
pub const MAX_SEARCH_POINTS: usize = 2048;

/// Appends `p` to `history`, thinning it when it is full.
fn record(history: &mut Vec<Progress>, p: Progress) {
    if history.len() >= MAX_SEARCH_POINTS {
        let mut keep = false;
        history.retain(|_| {
            keep = !keep;
            keep
        });
    }
    history.push(p);
}

/// A solve in progress.
pub struct RunningSolve {
    /// When it started.
    pub started: Instant,
    /// The request (its scene is what the plan will belong to).
    pub request: JobRequest,
    /// The latest progress report.
    pub progress: Option<Progress>,
    /// Every report so far (thinned to at most [`MAX_SEARCH_POINTS`]), for the search plot.
    pub history: Vec<Progress>,
    /// Whether Cancel was pressed.
    pub cancel_requested: bool,
    /// A verified plan that arrived while solving and is not yet shown.
    pub incumbent: Option<pickmilp::Plan>,
    /// The last verified plan that arrived while solving, kept after it is shown: what the
    /// solve ends with when it is cancelled and the backend returns no plan of its own.
    pub best: Option<pickmilp::Plan>,
    backend: imp::Backend,
}

impl RunningSolve {
    /// Starts solving `request`; `ctx` is asked to repaint whenever there is news.
    pub fn start(
        ctx: &eframe::egui::Context,
        request: JobRequest,
        workers: &mut WorkerPool,
    ) -> Result<Self, String> {
        let backend = imp::Backend::start(ctx, &request, workers)?;
        Ok(Self {
            started: Instant::now(),
            request,
            progress: None,
            history: Vec::new(),
            cancel_requested: false,
            incumbent: None,
            best: None,
            backend,
        })
    }

    /// Seconds since the start.
    pub fn elapsed_secs(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Takes the news: progress is recorded, the end is returned.
    pub fn poll(&mut self, workers: &mut WorkerPool) -> Option<Outcome> {
        for event in self.backend.drain(workers) {
            match event {
                JobEvent::Progress(p) => {
                    self.progress = Some(p);
                    record(&mut self.history, p);
                }
                JobEvent::Incumbent { plan } => {
                    if plan.verified {
                        self.best = Some((*plan).clone());
                    }
                    self.incumbent = Some(*plan);
                }
                other => return Some(Outcome::Finished(other)),
            }
        }
        self.backend.lost().then_some(Outcome::Cancelled)
    }

    /// Asks the solve to stop.
    pub fn cancel(&mut self, workers: &mut WorkerPool) {
        self.cancel_requested = true;
        self.backend.cancel(workers);
    }
}

pub use imp::WorkerPool;

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{mpsc, Arc};

    use crate::solve::job::{self, JobEvent, JobRequest};

    /// Natively there are no workers to keep; threads are started per solve.
    #[derive(Default)]
    pub struct WorkerPool;

    impl WorkerPool {
        /// Nothing to prepare natively.
        pub fn warm_up(&mut self, _ctx: &eframe::egui::Context) {}
    }

    pub struct Backend {
        cancel: Arc<AtomicBool>,
        events: mpsc::Receiver<JobEvent>,
        finished: bool,
    }

    impl Backend {
        pub fn start(
            ctx: &eframe::egui::Context,
            request: &JobRequest,
            _workers: &mut WorkerPool,
        ) -> Result<Self, String> {
            let cancel = Arc::new(AtomicBool::new(false));
            let (tx, events) = mpsc::channel();
            let (ctx, request, flag) = (ctx.clone(), request.clone(), cancel.clone());
            std::thread::Builder::new()
                .name("pickmilp solve".into())
                .spawn(move || {
                    let progress_tx = tx.clone();
                    let progress_ctx = ctx.clone();
                    let incumbent_tx = tx.clone();
                    let incumbent_ctx = ctx.clone();
                    let end = job::run(
                        &request,
                        Some(flag),
                        None,
                        &mut |p| {
                            // The receiver may be gone (app closed); nothing to do then.
                            let _ = progress_tx.send(JobEvent::Progress(*p));
                            progress_ctx.request_repaint();
                        },
                        &mut |plan| {
                            let _ = incumbent_tx.send(JobEvent::Incumbent {
                                plan: Box::new(plan),
                            });
                            incumbent_ctx.request_repaint();
                        },
                    );
                    let _ = tx.send(end);
                    ctx.request_repaint();
                })
                .map_err(|e| format!("cannot start the solve thread: {e}"))?;
            Ok(Self {
                cancel,
                events,
                finished: false,
            })
        }

        pub fn drain(&mut self, _workers: &mut WorkerPool) -> Vec<JobEvent> {
            let events: Vec<JobEvent> = self.events.try_iter().collect();
            if events.iter().any(JobEvent::is_end) {
                self.finished = true;
            }
            events
        }

        pub fn lost(&self) -> bool {
            // A thread that died without reporting (it cannot panic by design, but be sure).
            !self.finished
                && matches!(
                    self.events.try_recv(),
                    Err(mpsc::TryRecvError::Disconnected)
                )
        }

        pub fn cancel(&mut self, _workers: &mut WorkerPool) {
            self.cancel.store(true, Ordering::Relaxed);
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::cell::RefCell;
    use std::collections::VecDeque;
    use std::rc::Rc;

    use wasm_bindgen::prelude::*;

    use crate::solve::job::{JobEvent, JobRequest};

    /// The script the web build writes to load the worker binary (`xtask/src/bundle.rs`).
    const WORKER_SCRIPT: &str = "./pickmilp-worker_loader.js";

    /// Messages from the worker, shared with its `onmessage` handler.
    #[derive(Default)]
    struct Inbox {
        ready: bool,
        events: VecDeque<JobEvent>,
        errors: Vec<String>,
    }

    /// One worker, started ahead of time so that its WebAssembly is loaded when Solve is
    /// pressed.
    struct WorkerHandle {
        worker: web_sys::Worker,
        inbox: Rc<RefCell<Inbox>>,
        _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
        _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
    }

    impl WorkerHandle {
        fn spawn(ctx: &eframe::egui::Context) -> Result<Self, String> {
            let worker = web_sys::Worker::new(WORKER_SCRIPT)
                .map_err(|e| format!("cannot start the solve worker: {e:?}"))?;
            let inbox = Rc::new(RefCell::new(Inbox::default()));
            let (inbox_m, ctx_m) = (inbox.clone(), ctx.clone());
            let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(
                move |event: web_sys::MessageEvent| {
                    let text = event.data().as_string().unwrap_or_default();
                    let mut inbox = inbox_m.borrow_mut();
                    if text == crate::solve::worker::READY_MESSAGE {
                        inbox.ready = true;
                    } else {
                        match serde_json::from_str::<JobEvent>(&text) {
                            Ok(e) => inbox.events.push_back(e),
                            Err(e) => inbox
                                .errors
                                .push(format!("bad message from the worker: {e}")),
                        }
                    }
                    ctx_m.request_repaint();
                },
            );
            let (inbox_e, ctx_e) = (inbox.clone(), ctx.clone());
            let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(
                move |event: web_sys::ErrorEvent| {
                    inbox_e
                        .borrow_mut()
                        .errors
                        .push(format!("the solve worker failed: {}", event.message()));
                    ctx_e.request_repaint();
                },
            );
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            Ok(Self {
                worker,
                inbox,
                _on_message: on_message,
                _on_error: on_error,
            })
        }
    }

    /// The browser's solve worker, kept warm between solves.
    #[derive(Default)]
    pub struct WorkerPool {
        idle: Option<WorkerHandle>,
    }

    impl WorkerPool {
        /// Starts a worker now, so that the first Solve does not wait for it to load.
        pub fn warm_up(&mut self, ctx: &eframe::egui::Context) {
            if self.idle.is_none() {
                match WorkerHandle::spawn(ctx) {
                    Ok(w) => self.idle = Some(w),
                    Err(e) => log::warn!("{e}"),
                }
            }
        }
    }

    pub struct Backend {
        handle: Option<WorkerHandle>,
        pending: Option<String>,
        lost: bool,
    }

    impl Backend {
        pub fn start(
            ctx: &eframe::egui::Context,
            request: &JobRequest,
            workers: &mut WorkerPool,
        ) -> Result<Self, String> {
            let handle = match workers.idle.take() {
                Some(h) => h,
                None => WorkerHandle::spawn(ctx)?,
            };
            let message = serde_json::to_string(request).map_err(|e| e.to_string())?;
            let mut backend = Self {
                handle: Some(handle),
                pending: Some(message),
                lost: false,
            };
            backend.send_pending();
            Ok(backend)
        }

        fn send_pending(&mut self) {
            let Some(handle) = &self.handle else {
                return;
            };
            if handle.inbox.borrow().ready {
                if let Some(message) = self.pending.take() {
                    if let Err(e) = handle.worker.post_message(&JsValue::from_str(&message)) {
                        handle
                            .inbox
                            .borrow_mut()
                            .errors
                            .push(format!("cannot send the scene to the worker: {e:?}"));
                    }
                }
            }
        }

        pub fn drain(&mut self, workers: &mut WorkerPool) -> Vec<JobEvent> {
            self.send_pending();
            let Some(handle) = &self.handle else {
                return Vec::new();
            };
            let mut inbox = handle.inbox.borrow_mut();
            let mut events: Vec<JobEvent> = inbox.events.drain(..).collect();
            if let Some(error) = inbox.errors.pop() {
                events.push(JobEvent::Failed { message: error });
            }
            drop(inbox);
            if events.iter().any(JobEvent::is_end) {
                // Done: the worker goes back to the pool for the next solve.
                if let Some(handle) = self.handle.take() {
                    if workers.idle.is_none() {
                        workers.idle = Some(handle);
                    } else {
                        handle.worker.terminate();
                    }
                }
            }
            events
        }

        pub fn lost(&self) -> bool {
            self.lost
        }

        pub fn cancel(&mut self, _workers: &mut WorkerPool) {
            if let Some(handle) = self.handle.take() {
                handle.worker.terminate();
            }
            self.lost = true;
        }
    }
}
