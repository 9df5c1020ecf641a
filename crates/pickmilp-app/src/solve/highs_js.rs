//! HiGHS compiled to WebAssembly (the npm package `highs`, loaded by the solve worker) as a
//! [`MilpSolver`], so that the browser gets the same solver as the native app.
//!
//! The model goes over as column-compressed arrays in our own column order (an LP text would
//! be re-ordered by the reader, which changes the search path); the MIP start with
//! `setSolution`; progress comes back through HiGHS's MIP callbacks, which this worker posts
//! straight to the page (the callbacks run inside HiGHS's blocking `run()`). The answer is
//! checked against our rows and by the verifier like any other backend's: nothing here is
//! trusted.

use std::cell::Cell;
use std::rc::Rc;

use js_sys::{Float64Array, Function, Int32Array, Object, Reflect};
use pickmilp::milp::{ColumnKind, Milp};
use pickmilp::solver::{
    from_highs_status, highs_paper_settings, validate_options, Capabilities, MilpSolution,
    MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus, SolverError, SolverKind,
    SolverProfile, HIGHS_PAPER_HEURISTIC_EFFORT, HIGHS_PAPER_OFF,
};
use wasm_bindgen::prelude::*;
use web_time::Instant;

/// highs-js's callback channels (`highs.constants.callbackType`).
const CALLBACK_MIP_IMPROVING_SOLUTION: f64 = 4.0;
const CALLBACK_MIP_INTERRUPT: f64 = 6.0;

/// HiGHS in WebAssembly.
pub struct HighsJs {
    /// The loaded `highs` module.
    highs: JsValue,
    /// Where progress goes (the worker posts it to the page, at most every 0.1 s).
    report: Rc<dyn Fn(&Progress)>,
}

fn js_err(context: &str, e: JsValue) -> String {
    let text = e
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| e.as_string())
        .unwrap_or_else(|| format!("{e:?}"));
    format!("HiGHS (WebAssembly) {context}: {text}")
}

fn get(target: &JsValue, key: &str) -> Result<JsValue, String> {
    Reflect::get(target, &JsValue::from_str(key)).map_err(|e| js_err(key, e))
}

fn set(target: &Object, key: &str, value: &JsValue) -> Result<(), String> {
    Reflect::set(target, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|e| js_err(key, e))
}

/// Calls the method `name` of `target` with `args`.
fn call(target: &JsValue, name: &str, args: &[JsValue]) -> Result<JsValue, String> {
    let f: Function = get(target, name)?
        .dyn_into()
        .map_err(|_| format!("HiGHS (WebAssembly) has no method {name}"))?;
    let array = js_sys::Array::new();
    for a in args {
        array.push(a);
    }
    f.apply(target, &array).map_err(|e| js_err(name, e))
}

/// A number that may come back as a BigInt (node counts).
fn as_u64(v: &JsValue) -> Option<u64> {
    if let Some(f) = v.as_f64() {
        return (f >= 0.0).then_some(f as u64);
    }
    v.dyn_ref::<js_sys::BigInt>()
        .and_then(|b| b.to_string(10).ok())
        .and_then(|s| String::from(s).parse().ok())
}

impl HighsJs {
    /// Wraps a loaded `highs` module; progress reports go to `report`.
    pub fn new(highs: JsValue, report: Rc<dyn Fn(&Progress)>) -> Self {
        Self { highs, report }
    }

    /// The model as highs-js's `ModelData`: CSC in our column order.
    fn model_data(&self, milp: &Milp) -> Result<Object, String> {
        let infinity = get(&self.highs, "infinity")?
            .as_f64()
            .unwrap_or(f64::INFINITY);
        let finite = |v: f64| {
            if v == f64::INFINITY {
                infinity
            } else if v == f64::NEG_INFINITY {
                -infinity
            } else {
                v
            }
        };
        let n = milp.columns.len();
        let (row_lower, row_upper): (Vec<f64>, Vec<f64>) =
            milp.rows.iter().map(|row| row.bounds(infinity)).unzip();
        let col_lower: Vec<f64> = milp.columns.iter().map(|c| finite(c.lower)).collect();
        let col_upper: Vec<f64> = milp.columns.iter().map(|c| finite(c.upper)).collect();
        let integrality: Vec<i32> = milp
            .columns
            .iter()
            .map(|c| i32::from(c.kind == ColumnKind::Binary))
            .collect();
        let data = Object::new();
        set(&data, "numCols", &JsValue::from_f64(n as f64))?;
        set(&data, "numRows", &JsValue::from_f64(milp.rows.len() as f64))?;
        set(&data, "sense", &JsValue::from_f64(1.0))?;
        set(&data, "offset", &JsValue::from_f64(milp.objective_constant))?;
        set(&data, "colCost", &Float64Array::from(&milp.objective[..]))?;
        set(&data, "colLower", &Float64Array::from(&col_lower[..]))?;
        set(&data, "colUpper", &Float64Array::from(&col_upper[..]))?;
        set(&data, "rowLower", &Float64Array::from(&row_lower[..]))?;
        set(&data, "rowUpper", &Float64Array::from(&row_upper[..]))?;
        let matrix = matrix(milp)?;
        set(&data, "matrix", &matrix)?;
        set(&data, "integrality", &Int32Array::from(&integrality[..]))?;
        Ok(data)
    }

    fn run(&self, milp: &Milp, options: &SolveOptions) -> Result<MilpSolution, String> {
        let mut stats = SolveStats::for_model(milp);
        let started = Instant::now();
        let data = self.model_data(milp)?;
        let model = call(&self.highs, "createModel", &[data.into()])?;
        let result = self.run_model(&model, milp, options, &mut stats, started);
        // Native memory: always free it, whatever happened.
        let _ = call(&model, "dispose", &[]);
        result
    }

    /// Sets the options and the MIP start on `model`, runs it with the progress callbacks and
    /// reads the answer.
    fn run_model(
        &self,
        model: &JsValue,
        milp: &Milp,
        options: &SolveOptions,
        stats: &mut SolveStats,
        started: Instant,
    ) -> Result<MilpSolution, String> {
        call(
            &get(model, "options")?,
            "set",
            &[highs_settings(options)?.into()],
        )?;
        if let Some(start) = options
            .mip_start
            .as_ref()
            .filter(|s| s.len() == milp.columns.len())
        {
            let solution = Object::new();
            set(&solution, "colValue", &Float64Array::from(&start[..]))?;
            call(model, "setSolution", &[solution.into()])?;
        }
        let watch = Rc::new(Watch {
            started,
            report: self.report.clone(),
            first_plan: Cell::new(None),
            last_plan: Cell::new(None),
            last_plan_nodes: Cell::new(None),
            first_report: Cell::new(None),
            incumbent: Cell::new(None),
        });
        let run = run_watched(model, &watch)?;
        stats.seconds = started.elapsed().as_secs_f64();
        stats.first_plan_seconds = watch.first_plan.get();
        stats.last_plan_seconds = watch.last_plan.get();
        stats.last_plan_nodes = watch.last_plan_nodes.get();
        // Progress went to `report`, not to the caller's `progress`: the core learns how long
        // the presolve took from here (`solver::solve_checked`'s re-solve guard).
        stats.first_report_seconds = watch.first_report.get();
        read_answer(model, &run, milp, options, stats)
    }
}

/// The constraint matrix as highs-js's CSC `matrix`: for each column in our order, its rows
/// and coefficients.
fn matrix(milp: &Milp) -> Result<Object, String> {
    let n = milp.columns.len();
    let mut counts = vec![0usize; n];
    for row in &milp.rows {
        for (c, _) in &row.terms {
            counts[*c] += 1;
        }
    }
    let mut starts = Vec::with_capacity(n + 1);
    let mut total = 0usize;
    starts.push(0i32);
    for c in &counts {
        total += c;
        starts.push(i32::try_from(total).map_err(|_| "model too large for HiGHS (WebAssembly)")?);
    }
    let mut fill: Vec<usize> = starts[..n].iter().map(|s| *s as usize).collect();
    let mut indices = vec![0i32; total];
    let mut values = vec![0f64; total];
    for (r, row) in milp.rows.iter().enumerate() {
        for (c, a) in &row.terms {
            indices[fill[*c]] = r as i32;
            values[fill[*c]] = *a;
            fill[*c] += 1;
        }
    }
    let matrix = Object::new();
    set(&matrix, "format", &JsValue::from_str("csc"))?;
    set(
        &matrix,
        "numRows",
        &JsValue::from_f64(milp.rows.len() as f64),
    )?;
    set(&matrix, "numCols", &JsValue::from_f64(n as f64))?;
    set(&matrix, "starts", &Int32Array::from(&starts[..]))?;
    set(&matrix, "indices", &Int32Array::from(&indices[..]))?;
    set(&matrix, "values", &Float64Array::from(&values[..]))?;
    Ok(matrix)
}

/// HiGHS's options for our [`SolveOptions`]: quiet, the gap, the seed, the heuristics and
/// restarts, and the limits that are set.
fn highs_settings(options: &SolveOptions) -> Result<Object, String> {
    let settings = Object::new();
    set(&settings, "output_flag", &JsValue::FALSE)?;
    set(
        &settings,
        "mip_rel_gap",
        &JsValue::from_f64(options.mip_rel_gap),
    )?;
    set(
        &settings,
        "random_seed",
        &JsValue::from_f64(f64::from(options.random_seed)),
    )?;
    let sub_mip = JsValue::from_bool(options.sub_mip_heuristics);
    set(&settings, "mip_heuristic_run_rens", &sub_mip)?;
    set(
        &settings,
        "mip_allow_restart",
        &JsValue::from_bool(options.restarts),
    )?;
    set(&settings, "mip_heuristic_run_rins", &sub_mip)?;
    if let Some(limit) = options.time_limit_secs {
        set(&settings, "time_limit", &JsValue::from_f64(limit))?;
    }
    if let Some(cutoff) = options.objective_cutoff {
        set(&settings, "objective_bound", &JsValue::from_f64(cutoff))?;
    }
    if let Some(nodes) = options.node_limit {
        set(&settings, "mip_max_nodes", &JsValue::from_f64(nodes as f64))?;
    }
    if options.profile == SolverProfile::Paper {
        for name in HIGHS_PAPER_OFF {
            set(&settings, name, &JsValue::FALSE)?;
        }
        set(
            &settings,
            "mip_heuristic_effort",
            &JsValue::from_f64(HIGHS_PAPER_HEURISTIC_EFFORT),
        )?;
    }
    Ok(settings)
}

/// What HiGHS's MIP callbacks learn during a run, and where they report progress.
struct Watch {
    /// When the solve started.
    started: Instant,
    /// Where progress goes (the worker thins it out).
    report: Rc<dyn Fn(&Progress)>,
    /// When the first plan was found (s since `started`).
    first_plan: Cell<Option<f64>>,
    /// When the last better plan was found (s since `started`).
    last_plan: Cell<Option<f64>>,
    /// The node count when it was found.
    last_plan_nodes: Cell<Option<u64>>,
    /// When HiGHS first called back (s since `started`): the end of its presolve.
    first_report: Cell<Option<f64>>,
    /// The objective of the best plan found so far.
    incumbent: Cell<Option<f64>>,
}

impl Watch {
    /// One callback from HiGHS: `improving` for a new incumbent, otherwise the periodic
    /// interrupt check. Either way the progress is reported.
    fn on_event(&self, event: JsValue, improving: bool) {
        let data = Reflect::get(&event, &JsValue::from_str("data")).unwrap_or(JsValue::UNDEFINED);
        let field = |k: &str| {
            Reflect::get(&data, &JsValue::from_str(k))
                .ok()
                .and_then(|v| v.as_f64())
        };
        let seconds = self.started.elapsed().as_secs_f64();
        if self.first_report.get().is_none() {
            self.first_report.set(Some(seconds));
        }
        let nodes = Reflect::get(&data, &JsValue::from_str("mip_node_count"))
            .ok()
            .and_then(|v| as_u64(&v));
        if improving {
            if self.first_plan.get().is_none() {
                self.first_plan.set(Some(seconds));
            }
            self.last_plan.set(Some(seconds));
            self.last_plan_nodes.set(nodes);
            if let Some(v) = field("objective_function_value").or_else(|| field("mip_primal_bound"))
            {
                self.incumbent.set(Some(v));
            }
        }
        // `report` thins the reports out (the worker's interval).
        let primal = field("mip_primal_bound")
            .filter(|v| v.abs() < 1e30)
            .or(self.incumbent.get());
        (self.report)(&Progress {
            seconds,
            primal_bound: primal,
            dual_bound: field("mip_dual_bound").filter(|v| v.abs() < 1e30),
            nodes,
        });
    }
}

/// Runs `model` with `watch` on HiGHS's improving-solution and interrupt callbacks; returns
/// what `run()` returned.
fn run_watched(model: &JsValue, watch: &Rc<Watch>) -> Result<JsValue, String> {
    let on_improving = {
        let w = watch.clone();
        Closure::<dyn Fn(JsValue)>::new(move |e: JsValue| w.on_event(e, true))
    };
    let on_interrupt = {
        let w = watch.clone();
        Closure::<dyn Fn(JsValue)>::new(move |e: JsValue| w.on_event(e, false))
    };
    let callbacks = Object::new();
    Reflect::set(
        &callbacks,
        &JsValue::from_f64(CALLBACK_MIP_IMPROVING_SOLUTION),
        on_improving.as_ref(),
    )
    .map_err(|e| js_err("callbacks", e))?;
    Reflect::set(
        &callbacks,
        &JsValue::from_f64(CALLBACK_MIP_INTERRUPT),
        on_interrupt.as_ref(),
    )
    .map_err(|e| js_err("callbacks", e))?;
    let run = call(model, "run", &[callbacks.into()]);
    drop((on_improving, on_interrupt));
    run
}

/// The answer of a finished run: HiGHS's status, statistics, values and objective.
fn read_answer(
    model: &JsValue,
    run: &JsValue,
    milp: &Milp,
    options: &SolveOptions,
    stats: &mut SolveStats,
) -> Result<MilpSolution, String> {
    let model_status = get(run, "modelStatus")?.as_f64().unwrap_or(-1.0) as i32;
    let info = get(model, "info")?;
    let info_value = |name: &str| call(&info, "get", &[JsValue::from_str(name)]).ok();
    stats.nodes = info_value("mip_node_count").and_then(|v| as_u64(&v));
    stats.lp_iterations = info_value("simplex_iteration_count").and_then(|v| as_u64(&v));
    stats.mip_gap = info_value("mip_gap")
        .and_then(|v| v.as_f64())
        .filter(|g| g.is_finite() && *g < 1e30);
    // highs-js reports "primal_solution_status" 2 for a feasible solution.
    let has_solution = info_value("primal_solution_status").and_then(|v| v.as_f64()) == Some(2.0);
    let status = from_highs_status(model_status, has_solution, options.is_cancelled())
        .unwrap_or(SolveStatus::Error);
    let values = if status.has_solution() {
        let solution = call(model, "getSolution", &[])?;
        let col_value: Float64Array = get(&solution, "colValue")?
            .dyn_into()
            .map_err(|_| "HiGHS (WebAssembly) returned no column values".to_owned())?;
        Some(col_value.to_vec())
    } else {
        None
    };
    // HiGHS's own objective, not ours of its values: the core compares the two
    // (`solver::solve_checked`), which is how a misvalued MIP start shows.
    let objective = values.as_ref().map(|v| {
        info_value("objective_function_value")
            .and_then(|o| o.as_f64())
            .unwrap_or_else(|| milp.objective_value(v))
    });
    Ok(MilpSolution {
        status,
        values,
        objective,
        stats: stats.clone(),
        message: (status == SolveStatus::Error)
            .then(|| format!("HiGHS model status {model_status}")),
    })
}

impl MilpSolver for HighsJs {
    fn kind(&self) -> SolverKind {
        SolverKind::HighsWasm
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            // HiGHS in WebAssembly runs on the worker's one thread and reports no presolved size.
            threads: false,
            presolved_size: false,
            ..Capabilities::ALL
        }
    }

    fn version(&self) -> String {
        "HiGHS (WebAssembly, npm highs)".to_owned()
    }

    fn paper_settings(&self) -> Option<String> {
        Some(highs_paper_settings())
    }

    /// Progress goes to the `report` given at construction: HiGHS calls back from inside its
    /// blocking run, where `progress` cannot be reached.
    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        _progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError> {
        validate_options(options)?;
        Ok(self
            .run(milp, options)
            .unwrap_or_else(|message| MilpSolution::error(SolveStats::for_model(milp), message)))
    }
}
