//! HiGHS through its C API (`highs-sys`).
//!
//! We call the C API directly rather than through the `highs` crate because we need what it
//! does not wrap: the callbacks (progress, the time of the first feasible solution, and
//! cancellation through the MIP interrupt), the 64-bit node count
//! (`Highs_getInt64InfoValue("mip_node_count")`) and the presolved model's size.
#![allow(unsafe_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::time::Instant;

use highs_sys as ffi;

use super::{
    from_highs_status, highs_paper_settings, validate_options, Capabilities, MilpSolution,
    MilpSolver, Progress, SolveOptions, SolveStats, SolveStatus, SolverError, SolverKind,
    SolverProfile, HIGHS_PAPER_HEURISTIC_EFFORT, HIGHS_PAPER_OFF,
};
use crate::milp::{ColumnKind, Milp};

/// The HiGHS backend.
#[derive(Clone, Copy, Debug, Default)]
pub struct HighsSolver;

/// Owns a `Highs` instance and destroys it on drop, also on early returns.
struct Instance(*mut c_void);

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the pointer came from Highs_create and is destroyed once.
        unsafe { ffi::Highs_destroy(self.0) }
    }
}

fn cstr(s: &str) -> CString {
    // Option names are ASCII literals without NUL bytes.
    CString::new(s).unwrap_or_default()
}

impl Instance {
    fn new() -> Self {
        // SAFETY: Highs_create has no preconditions.
        Instance(unsafe { ffi::Highs_create() })
    }
    fn set_bool(&self, name: &str, value: bool) {
        // SAFETY: valid instance and NUL-terminated option name.
        unsafe { ffi::Highs_setBoolOptionValue(self.0, cstr(name).as_ptr(), c_int::from(value)) };
    }
    fn set_int(&self, name: &str, value: i32) {
        // SAFETY: as above.
        unsafe { ffi::Highs_setIntOptionValue(self.0, cstr(name).as_ptr(), value) };
    }
    fn set_double(&self, name: &str, value: f64) {
        // SAFETY: as above.
        unsafe { ffi::Highs_setDoubleOptionValue(self.0, cstr(name).as_ptr(), value) };
    }
    fn int_info(&self, name: &str) -> Option<i64> {
        let mut v: ffi::HighsInt = 0;
        // SAFETY: valid instance, name and out pointer.
        let status = unsafe { ffi::Highs_getIntInfoValue(self.0, cstr(name).as_ptr(), &mut v) };
        (status == ffi::STATUS_OK).then_some(i64::from(v))
    }
    fn int64_info(&self, name: &str) -> Option<i64> {
        let mut v: i64 = 0;
        // SAFETY: valid instance, name and out pointer.
        let status = unsafe { ffi::Highs_getInt64InfoValue(self.0, cstr(name).as_ptr(), &mut v) };
        (status == ffi::STATUS_OK).then_some(v)
    }
    fn double_info(&self, name: &str) -> Option<f64> {
        let mut v = 0.0;
        // SAFETY: valid instance, name and out pointer.
        let status = unsafe { ffi::Highs_getDoubleInfoValue(self.0, cstr(name).as_ptr(), &mut v) };
        (status == ffi::STATUS_OK).then_some(v)
    }

    /// Passes the MILP, row-wise.
    fn pass(&self, milp: &Milp) -> Result<(), String> {
        // SAFETY: valid instance.
        let inf = unsafe { ffi::Highs_getInfinity(self.0) };
        let clamp = |x: f64| x.clamp(-inf, inf);
        let cost: Vec<f64> = milp.objective.clone();
        let col_lower: Vec<f64> = milp.columns.iter().map(|c| clamp(c.lower)).collect();
        let col_upper: Vec<f64> = milp.columns.iter().map(|c| clamp(c.upper)).collect();
        let integrality: Vec<ffi::HighsInt> = milp
            .columns
            .iter()
            .map(|c| {
                if c.kind == ColumnKind::Binary {
                    ffi::VAR_TYPE_INTEGER
                } else {
                    ffi::VAR_TYPE_CONTINUOUS
                }
            })
            .collect();
        let mut row_lower = Vec::with_capacity(milp.rows.len());
        let mut row_upper = Vec::with_capacity(milp.rows.len());
        let mut start: Vec<ffi::HighsInt> = Vec::with_capacity(milp.rows.len() + 1);
        let mut index: Vec<ffi::HighsInt> = Vec::new();
        let mut value: Vec<f64> = Vec::new();
        for row in &milp.rows {
            let (lo, hi) = row.bounds(inf);
            row_lower.push(lo);
            row_upper.push(hi);
            start.push(index.len() as ffi::HighsInt);
            for &(c, a) in &row.terms {
                index.push(c as ffi::HighsInt);
                value.push(a);
            }
        }
        start.push(index.len() as ffi::HighsInt);
        // SAFETY: every array has the length HiGHS expects for these counts.
        let status = unsafe {
            ffi::Highs_passMip(
                self.0,
                milp.columns.len() as ffi::HighsInt,
                milp.rows.len() as ffi::HighsInt,
                index.len() as ffi::HighsInt,
                ffi::MATRIX_FORMAT_ROW_WISE,
                ffi::OBJECTIVE_SENSE_MINIMIZE,
                milp.objective_constant,
                cost.as_ptr(),
                col_lower.as_ptr(),
                col_upper.as_ptr(),
                row_lower.as_ptr(),
                row_upper.as_ptr(),
                start.as_ptr(),
                index.as_ptr(),
                value.as_ptr(),
                integrality.as_ptr(),
            )
        };
        if status == ffi::STATUS_ERROR {
            Err("HiGHS refused the model".into())
        } else {
            Ok(())
        }
    }
}

/// What the C callback reads and writes; lives on the solving thread's stack.
struct CallbackState<'a> {
    started: Instant,
    first_plan_seconds: Option<f64>,
    last_plan_seconds: Option<f64>,
    last_plan_nodes: Option<u64>,
    options: &'a SolveOptions,
    progress: &'a mut dyn FnMut(&Progress),
    last_report: f64,
    cancelled: bool,
}

/// Seconds between two progress reports from the MIP interrupt callback.
const PROGRESS_INTERVAL_SECS: f64 = 0.2;

unsafe extern "C" fn callback(
    callback_type: c_int,
    _message: *const c_char,
    data_out: *const ffi::HighsCallbackDataOut,
    data_in: *mut ffi::HighsCallbackDataIn,
    user_data: *mut c_void,
) {
    if user_data.is_null() || data_out.is_null() {
        return;
    }
    // SAFETY: user_data is the CallbackState passed to Highs_setCallback, alive for the
    // whole Highs_run call, and only this thread touches it.
    let state = unsafe { &mut *(user_data as *mut CallbackState<'_>) };
    // SAFETY: HiGHS passes a valid data_out for MIP callbacks.
    let out = unsafe { &*data_out };
    let seconds = state.started.elapsed().as_secs_f64();
    let finite = |x: f64| (x.is_finite() && x.abs() < 1e30).then_some(x);
    let report = Progress {
        seconds,
        primal_bound: finite(out.mip_primal_bound),
        dual_bound: finite(out.mip_dual_bound),
        nodes: u64::try_from(out.mip_node_count).ok(),
    };
    if callback_type == ffi::kHighsCallbackMipImprovingSolution as c_int {
        state.first_plan_seconds.get_or_insert(seconds);
        state.last_plan_seconds = Some(seconds);
        state.last_plan_nodes = report.nodes;
        (state.progress)(&report);
        state.last_report = seconds;
    } else if callback_type == ffi::kHighsCallbackMipInterrupt as c_int {
        if seconds - state.last_report >= PROGRESS_INTERVAL_SECS {
            (state.progress)(&report);
            state.last_report = seconds;
        }
        if state.options.is_cancelled() && !data_in.is_null() {
            state.cancelled = true;
            // SAFETY: data_in is valid for interrupt callbacks.
            unsafe { (*data_in).user_interrupt = 1 };
        }
    }
}

impl MilpSolver for HighsSolver {
    fn kind(&self) -> SolverKind {
        SolverKind::Highs
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::ALL
    }

    fn version(&self) -> String {
        // SAFETY: returns a static NUL-terminated string.
        let v = unsafe { CStr::from_ptr(ffi::Highs_version()) };
        format!("HiGHS {}", v.to_string_lossy())
    }

    fn paper_settings(&self) -> Option<String> {
        Some(highs_paper_settings())
    }

    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError> {
        validate_options(options)?;
        let mut stats = SolveStats::for_model(milp);
        let started = Instant::now();
        let highs = Instance::new();
        highs.configure(options);
        if let Err(message) = highs.pass(milp) {
            return Ok(MilpSolution::error(stats, message));
        }
        if let Some(start) = options
            .mip_start
            .as_ref()
            .filter(|s| s.len() == milp.columns.len())
        {
            highs.set_start(start);
        }
        let mut state = CallbackState {
            started,
            first_plan_seconds: None,
            last_plan_seconds: None,
            last_plan_nodes: None,
            options,
            progress,
            last_report: 0.0,
            cancelled: false,
        };
        let run_status = highs.run(&mut state);
        stats.seconds = started.elapsed().as_secs_f64();
        stats.first_plan_seconds = state.first_plan_seconds;
        stats.last_plan_seconds = state.last_plan_seconds;
        stats.last_plan_nodes = state.last_plan_nodes;
        if options.report_presolved_size {
            // On a copy, after the timed solve, so that it costs the solve nothing.
            presolved_size(milp, &mut stats);
        }
        highs.read_counts(&mut stats);
        // SAFETY: valid instance.
        let model_status = unsafe { ffi::Highs_getModelStatus(highs.0) };
        let has_solution = highs.int_info("primal_solution_status")
            == Some(i64::from(ffi::SOLUTION_STATUS_FEASIBLE));
        let status = match from_highs_status(model_status, has_solution, state.cancelled) {
            Ok(status) => status,
            Err(other) => {
                let message =
                    format!("HiGHS ended with model status {other} (run status {run_status})");
                return Ok(MilpSolution::error(stats, message));
            }
        };
        let (values, objective) = if status.has_solution() {
            let (values, objective) = highs.solution(milp);
            (Some(values), Some(objective))
        } else {
            (None, None)
        };
        Ok(MilpSolution {
            status,
            values,
            objective,
            stats,
            message: None,
        })
    }
}

impl Instance {
    /// Every option of `options` HiGHS knows.
    fn configure(&self, options: &SolveOptions) {
        self.set_bool("output_flag", false);
        self.set_int(
            "threads",
            i32::try_from(options.threads).unwrap_or(i32::MAX),
        );
        self.set_int(
            "random_seed",
            i32::try_from(options.random_seed).unwrap_or(0),
        );
        self.set_double("mip_rel_gap", options.mip_rel_gap);
        self.set_bool("mip_allow_restart", options.restarts);
        if let Some(cutoff) = options.objective_cutoff {
            self.set_double("objective_bound", cutoff);
        }
        self.set_bool("mip_heuristic_run_rens", options.sub_mip_heuristics);
        self.set_bool("mip_heuristic_run_rins", options.sub_mip_heuristics);
        if let Some(limit) = options.time_limit_secs {
            self.set_double("time_limit", limit);
        }
        if let Some(nodes) = options.node_limit {
            self.set_int("mip_max_nodes", i32::try_from(nodes).unwrap_or(i32::MAX));
        }
        if options.profile == SolverProfile::Paper {
            for name in HIGHS_PAPER_OFF {
                self.set_bool(name, false);
            }
            self.set_double("mip_heuristic_effort", HIGHS_PAPER_HEURISTIC_EFFORT);
        }
    }

    /// Hands HiGHS a MIP start (one value per column).
    fn set_start(&self, start: &[f64]) {
        // SAFETY: one value per column; the row and dual arrays may be null.
        unsafe {
            ffi::Highs_setSolution(
                self.0,
                start.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                std::ptr::null(),
            )
        };
    }

    /// Runs the solve with the progress and cancel callbacks; returns HiGHS's run status.
    fn run(&self, state: &mut CallbackState<'_>) -> c_int {
        // SAFETY: `state` outlives Highs_run; the callback only runs inside it.
        unsafe {
            ffi::Highs_setCallback(
                self.0,
                Some(callback),
                state as *mut CallbackState<'_> as *mut c_void,
            );
            ffi::Highs_startCallback(self.0, ffi::kHighsCallbackMipImprovingSolution);
            ffi::Highs_startCallback(self.0, ffi::kHighsCallbackMipInterrupt);
            ffi::Highs_run(self.0)
        }
    }

    /// Nodes, simplex iterations and the final gap, where HiGHS reports them.
    fn read_counts(&self, stats: &mut SolveStats) {
        stats.nodes = self
            .int64_info("mip_node_count")
            .and_then(|n| u64::try_from(n).ok());
        stats.lp_iterations = self
            .int_info("simplex_iteration_count")
            .and_then(|n| u64::try_from(n).ok());
        stats.mip_gap = self
            .double_info("mip_gap")
            .filter(|g| g.is_finite() && *g < 1e30);
    }

    /// The column values and HiGHS's own objective of its solution.
    fn solution(&self, milp: &Milp) -> (Vec<f64>, f64) {
        let n_col = milp.columns.len();
        let mut col_value = vec![0.0; n_col];
        let mut col_dual = vec![0.0; n_col];
        let mut row_value = vec![0.0; milp.rows.len()];
        let mut row_dual = vec![0.0; milp.rows.len()];
        // SAFETY: buffers sized to the model's columns and rows.
        unsafe {
            ffi::Highs_getSolution(
                self.0,
                col_value.as_mut_ptr(),
                col_dual.as_mut_ptr(),
                row_value.as_mut_ptr(),
                row_dual.as_mut_ptr(),
            )
        };
        // SAFETY: valid instance.
        let objective = unsafe { ffi::Highs_getObjectiveValue(self.0) };
        (col_value, objective)
    }
}

/// Presolves a copy of the model to count what remains of it.
fn presolved_size(milp: &Milp, stats: &mut SolveStats) {
    let highs = Instance::new();
    highs.set_bool("output_flag", false);
    highs.set_int("threads", 1);
    if highs.pass(milp).is_err() {
        return;
    }
    // SAFETY: valid instance.
    unsafe { ffi::Highs_presolve(highs.0) };
    // SAFETY: valid instance.
    let (n_col, n_row, n_nz) = unsafe {
        (
            ffi::Highs_getPresolvedNumCol(highs.0),
            ffi::Highs_getPresolvedNumRow(highs.0),
            ffi::Highs_getPresolvedNumNz(highs.0),
        )
    };
    let (Ok(cols), Ok(rows), Ok(nz)) = (
        usize::try_from(n_col),
        usize::try_from(n_row),
        usize::try_from(n_nz),
    ) else {
        return;
    };
    let mut integrality = vec![0 as ffi::HighsInt; cols];
    let mut f_cols = vec![0.0; cols];
    let mut f_cols2 = vec![0.0; cols];
    let mut f_cols3 = vec![0.0; cols];
    let mut f_rows = vec![0.0; rows];
    let mut f_rows2 = vec![0.0; rows];
    let mut a_start = vec![0 as ffi::HighsInt; cols + 1];
    let mut a_index = vec![0 as ffi::HighsInt; nz.max(1)];
    let mut a_value = vec![0.0; nz.max(1)];
    let (mut out_cols, mut out_rows, mut out_nz, mut sense, mut offset) = (0, 0, 0, 0, 0.0);
    // SAFETY: buffers sized by the presolved counts queried above.
    let status = unsafe {
        ffi::Highs_getPresolvedLp(
            highs.0,
            ffi::MATRIX_FORMAT_COLUMN_WISE,
            &mut out_cols,
            &mut out_rows,
            &mut out_nz,
            &mut sense,
            &mut offset,
            f_cols.as_mut_ptr(),
            f_cols2.as_mut_ptr(),
            f_cols3.as_mut_ptr(),
            f_rows.as_mut_ptr(),
            f_rows2.as_mut_ptr(),
            a_start.as_mut_ptr(),
            a_index.as_mut_ptr(),
            a_value.as_mut_ptr(),
            integrality.as_mut_ptr(),
        )
    };
    if status != ffi::STATUS_ERROR {
        stats.binaries_presolved = Some(
            integrality
                .iter()
                .filter(|&&k| k == ffi::VAR_TYPE_INTEGER)
                .count(),
        );
        stats.constraints_presolved = Some(rows);
    }
}

/// Reads an LP or MPS file with HiGHS's own reader and solves it: the check that an exported
/// model means what ours means. Returns the status and the objective value.
pub fn solve_model_file(
    path: &std::path::Path,
    options: &SolveOptions,
) -> Result<(SolveStatus, Option<f64>), String> {
    let highs = Instance::new();
    highs.set_bool("output_flag", false);
    highs.set_int("threads", i32::try_from(options.threads).unwrap_or(1));
    highs.set_double("mip_rel_gap", options.mip_rel_gap);
    if let Some(limit) = options.time_limit_secs {
        highs.set_double("time_limit", limit);
    }
    let path_c = CString::new(path.to_string_lossy().as_bytes()).map_err(|e| e.to_string())?;
    // SAFETY: valid instance and NUL-terminated path.
    let read = unsafe { ffi::Highs_readModel(highs.0, path_c.as_ptr()) };
    if read == ffi::STATUS_ERROR {
        return Err(format!("HiGHS could not read {}", path.display()));
    }
    // SAFETY: valid instance.
    unsafe { ffi::Highs_run(highs.0) };
    // SAFETY: valid instance.
    let has_solution =
        highs.int_info("primal_solution_status") == Some(i64::from(ffi::SOLUTION_STATUS_FEASIBLE));
    let status = from_highs_status(
        unsafe { ffi::Highs_getModelStatus(highs.0) },
        has_solution,
        false,
    )
    .unwrap_or(SolveStatus::Error);
    // SAFETY: valid instance.
    let objective = status
        .has_solution()
        .then(|| unsafe { ffi::Highs_getObjectiveValue(highs.0) });
    Ok((status, objective))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::{self, Model, ModelOptions};
    use crate::scene::presets::preset;

    #[test]
    fn the_paper_profile_changes_highss_search_and_says_what_stayed_on() {
        let scene = preset("two-deliveries-wall")
            .expect("bundled")
            .expect("valid");
        let milp = formulation::build(
            &scene,
            ModelOptions {
                model: Model::Hard,
                ..ModelOptions::default()
            },
        )
        .expect("builds")
        .milp;
        // The same model, node limit and seed: only the profile differs, so the search must.
        let run = |profile| {
            let options = SolveOptions {
                profile,
                node_limit: Some(5),
                ..SolveOptions::default()
            };
            HighsSolver
                .solve(&milp, &options, &mut |_| {})
                .expect("runs")
        };
        let (default, paper) = (run(SolverProfile::Default), run(SolverProfile::Paper));
        assert_ne!(
            default.stats.lp_iterations, paper.stats.lp_iterations,
            "cuts at the nodes and the heuristics off must change the LP work"
        );
        let note = HighsSolver.profile_note(SolverProfile::Paper);
        assert!(note.contains("mip_allow_cut_separation_at_nodes"));
        assert!(note.contains("separation rounds at the root"));
    }
}
