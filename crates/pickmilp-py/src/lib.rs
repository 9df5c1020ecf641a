//! `pickmilp._native`: the core's entry points for Python, behind the typed front of
//! `python/pickmilp/__init__.py`.
//!
//! Why JSON text at this boundary and not Python objects: the scene and plan formats
//! (`pickmilp-scene/1`, `pickmilp-plan/1`) are already the project's one public data model,
//! with the field paths its errors name; the front turns dicts into that text and back, so a
//! Python user's scene is parsed and validated by exactly the code that reads a scene file.
//!
//! Errors: a bad scene raises `pickmilp.SceneError` (a `ValueError` with `field`, `kind` and
//! `reason`), a bad argument `ValueError` naming the argument, a backend that cannot run
//! `pickmilp.SolverError`. A solve that ran and found no plan is not an error: its plan says
//! so in `status` (and `reasons`). Solves release the GIL.

use pickmilp::formulation::{self, ModelOptions};
use pickmilp::milp::export;
use pickmilp::pipeline::{PlanError, SolveRequest};
use pickmilp::scene::presets::PRESETS;
use pickmilp::solver::{Progress, SolveOptions};
use pickmilp::{Model, Plan, Scene, SceneError, SolverKind};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The Python module the errors are defined in (plain Python classes, so that they carry
/// their fields as attributes and pickle like any exception).
const ERRORS_MODULE: &str = "pickmilp._errors";

/// `pickmilp.SceneError(reason, field, kind)` for `err`.
fn scene_error(py: Python<'_>, err: &SceneError) -> PyErr {
    error_of(
        py,
        "SceneError",
        (
            err.to_string(),
            err.field.clone(),
            format!("{:?}", err.kind),
        ),
    )
}

/// An instance of the error class `name` of [`ERRORS_MODULE`], built from `args`; a
/// `RuntimeError` naming what went wrong when the module cannot be imported.
fn error_of<'py>(py: Python<'py>, name: &str, args: impl pyo3::call::PyCallArgs<'py>) -> PyErr {
    match py
        .import(ERRORS_MODULE)
        .and_then(|m| m.getattr(name))
        .and_then(|class| class.call1(args))
    {
        Ok(value) => PyErr::from_value(value),
        Err(err) => err,
    }
}

/// The scene in `scene_json`, parsed and validated.
fn read_scene(py: Python<'_>, scene_json: &str) -> PyResult<Scene> {
    Scene::from_json(scene_json).map_err(|e| scene_error(py, &e))
}

/// The model called `name` (`baseline`, `hard`, `hard-soft`).
fn model_of(name: &str) -> PyResult<Model> {
    Model::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "model: {name:?} is not a model; use \"baseline\", \"hard\" or \"hard-soft\""
        ))
    })
}

/// The backend called `name`, refused when this build cannot run it.
fn solver_of(name: &str) -> PyResult<SolverKind> {
    let kind = SolverKind::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "solver: {name:?} is not a solver; use \"highs\" or \"microlp\""
        ))
    })?;
    if !kind.is_available() {
        return Err(PyValueError::new_err(format!(
            "solver: {name:?} is not in this build of the package; use \"highs\" or \"microlp\""
        )));
    }
    Ok(kind)
}

/// The progress of a solve as the dict handed to `on_progress`.
fn progress_json(p: &Progress) -> String {
    serde_json::json!({
        "seconds": p.seconds,
        "objective": p.primal_bound,
        "bound": p.dual_bound,
        "nodes": p.nodes,
    })
    .to_string()
}

/// What `pickmilp.solve` passes besides the scene, as JSON text: named fields, each checked.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SolveArgs {
    /// `baseline`, `hard` or `hard-soft`.
    model: String,
    /// `highs` or `microlp`.
    solver: String,
    /// Wall-clock limit of the whole call (s).
    time_limit: Option<f64>,
    /// The CLI's default exact mode (bounds, constructive start, horizon cut); without it the
    /// model is solved as built over the scene's whole horizon.
    fast: bool,
    /// Threads the backend may use.
    threads: usize,
}

impl SolveArgs {
    /// The request these arguments ask for; a `ValueError` naming the first bad one.
    fn request(&self) -> PyResult<SolveRequest> {
        let model = model_of(&self.model)?;
        if let Some(limit) = self.time_limit {
            SolveOptions::check_time_limit(limit)
                .map_err(|why| PyValueError::new_err(format!("time_limit {why}")))?;
        }
        if self.threads == 0 {
            return Err(PyValueError::new_err("threads: must be at least 1"));
        }
        let mut request = if self.fast {
            SolveRequest::fast(model)
        } else {
            SolveRequest::plain(model)
        };
        request.solver = solver_of(&self.solver)?;
        request.solver.check_threads(self.threads).map_err(|why| {
            PyValueError::new_err(format!(
                "threads: {why}; leave threads at 1 or use solver=\"highs\""
            ))
        })?;
        request.options.time_limit_secs = self.time_limit;
        request.options.threads = self.threads;
        Ok(request)
    }
}

/// Solves `scene_json` with the [`SolveArgs`] in `args_json` and returns the plan as
/// `pickmilp-plan/1` JSON text. `on_progress` is called with the progress as JSON text
/// whenever the backend reports an incumbent or a bound.
#[pyfunction]
#[pyo3(signature = (scene_json, args_json, on_progress=None))]
fn solve(
    py: Python<'_>,
    scene_json: &str,
    args_json: &str,
    on_progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let scene = read_scene(py, scene_json)?;
    let args: SolveArgs = serde_json::from_str(args_json)
        .map_err(|e| PyValueError::new_err(format!("solve's arguments: {e}")))?;
    let request = args.request()?;
    let mut callback_error: Option<PyErr> = None;
    let outcome = py.detach(|| {
        let mut report = |p: &Progress| {
            let (Some(callback), None) = (&on_progress, &callback_error) else {
                return;
            };
            let text = progress_json(p);
            if let Err(err) = Python::attach(|py| callback.call1(py, (text,)).map(drop)) {
                // The solve cannot be stopped from here; the error is raised when it ends.
                callback_error = Some(err);
            }
        };
        pickmilp::solve(&scene, &request, &mut report)
    });
    if let Some(err) = callback_error {
        return Err(err);
    }
    match outcome {
        Ok(plan) => Ok(plan.to_json()),
        Err(PlanError::Scene(e)) => Err(scene_error(py, &e)),
        Err(PlanError::Solver(e)) => Err(error_of(py, "SolverError", (e.to_string(),))),
    }
}

/// Verifies the plan in `plan_json` against `scene_json`; the violations as JSON text, a list
/// of `{"t": step or null, "message": …}` (empty when the plan is valid).
#[pyfunction]
fn verify(py: Python<'_>, scene_json: &str, plan_json: &str) -> PyResult<String> {
    let scene = read_scene(py, scene_json)?;
    let plan = Plan::from_json(plan_json)
        .map_err(|e| PyValueError::new_err(format!("plan: not a pickmilp-plan/1 document: {e}")))?;
    let verdict = py.detach(|| pickmilp::verify(&scene, &plan));
    let violations: Vec<_> = verdict
        .violations
        .iter()
        .map(|v| serde_json::json!({"t": v.t, "message": v.message}))
        .collect();
    Ok(serde_json::Value::Array(violations).to_string())
}

/// The model of `scene_json` as built, with `tightened` the fast mode's bounds applied.
fn build_model(
    py: Python<'_>,
    scene_json: &str,
    model: &str,
    tightened: bool,
) -> PyResult<(Scene, formulation::Formulation)> {
    let scene = read_scene(py, scene_json)?;
    let options = ModelOptions {
        model: model_of(model)?,
        tightened,
        ..ModelOptions::default()
    };
    let built = formulation::build(&scene, options).map_err(|e| scene_error(py, &e))?;
    Ok((scene, built))
}

/// The model as CPLEX LP (`format` "lp") or free MPS ("mps") text.
#[pyfunction]
fn export_model(
    py: Python<'_>,
    scene_json: &str,
    model: &str,
    tightened: bool,
    format: &str,
) -> PyResult<String> {
    let write = match format {
        "lp" => export::to_lp,
        "mps" => export::to_mps,
        other => {
            return Err(PyValueError::new_err(format!(
                "format: {other:?} is not a format; use \"lp\" or \"mps\""
            )))
        }
    };
    let (scene, built) = build_model(py, scene_json, model, tightened)?;
    Ok(write(&built.milp, &scene.name))
}

/// The model's size as JSON text: its totals and, per equation group (the paper's equation
/// numbers), rows, binary and continuous columns.
#[pyfunction]
fn counts(py: Python<'_>, scene_json: &str, model: &str) -> PyResult<String> {
    let (_, built) = build_model(py, scene_json, model, false)?;
    let groups: serde_json::Map<String, serde_json::Value> = built
        .milp
        .group_counts()
        .into_iter()
        .map(|(group, c)| {
            (
                group.label().to_string(),
                serde_json::json!({"rows": c.rows, "binaries": c.binaries, "continuous": c.continuous}),
            )
        })
        .collect();
    Ok(serde_json::json!({
        "rows": built.milp.rows.len(),
        "binaries": built.milp.binaries(),
        "continuous": built.milp.continuous(),
        "steps": built.steps,
        "groups": groups,
    })
    .to_string())
}

/// The scene in `scene_json`, validated, as the normalised JSON text a scene file holds
/// (defaults filled in).
#[pyfunction]
fn validate(py: Python<'_>, scene_json: &str) -> PyResult<String> {
    Ok(read_scene(py, scene_json)?.to_json())
}

/// The bundled scenes: (name, JSON text) pairs, the default first.
#[pyfunction]
fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.to_vec()
}

/// The JSON Schema of the `"scene"` or `"plan"` format, as JSON text.
#[pyfunction]
fn schema(format: &str) -> PyResult<String> {
    match format {
        "scene" => Ok(pickmilp::plan::schema::scene_schema()),
        "plan" => Ok(pickmilp::plan::schema::plan_schema()),
        other => Err(PyValueError::new_err(format!(
            "format: {other:?} is not a format; use \"scene\" or \"plan\""
        ))),
    }
}

/// The core's version, which is the package's.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The module `pickmilp._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(export_model, m)?)?;
    m.add_function(wrap_pyfunction!(counts, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
