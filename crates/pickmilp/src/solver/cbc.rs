//! CBC (COIN-OR Branch and Cut 2.10, Debian's `coinor-libcbc-dev`) through its C API
//! (`coin_cbc_sys`): the second open solver of the paper's evaluation, one whose cuts,
//! heuristics and feasibility pump really turn off ([`SolverProfile::Paper`]). Native only,
//! behind the `cbc` feature.
//!
//! What CBC's C API does not give, and what follows:
//! - **No interrupt.** A cancel is honoured before the solve only; the app does not offer CBC.
//! - **No presolved model.** `binaries_presolved` stays `None`.
//! - **Its log goes to standard output whatever its log level** (CbcMain prints part of it
//!   itself). The solve runs with file descriptor 1 pointed at `/dev/null`, so that a plan
//!   written to standard output stays clean; progress and the incumbents come through its
//!   message callback instead, timed by our clock.
//!
//! CBC's C interface is not safe to use from two threads at once (the `coin_cbc` crate holds a
//! global lock for the same reason): one lock serialises every CBC solve of the process, and
//! the standard-output swap with it.
#![allow(unsafe_code)]

use std::cell::Cell;
use std::ffi::{c_char, c_int, CString};
use std::sync::Mutex;
use std::time::Instant;

use coin_cbc_sys as ffi;

use super::{
    validate_options, Capabilities, MilpSolution, MilpSolver, Progress, SolveOptions, SolveStats,
    SolveStatus, SolverError, SolverKind, SolverProfile,
};
use crate::milp::{ColumnKind, Milp};

/// The CBC backend.
#[derive(Clone, Copy, Debug, Default)]
pub struct CbcSolver;

/// Serialises CBC solves (see the module docs).
static CBC_LOCK: Mutex<()> = Mutex::new(());

// Functions of CBC 2.10's C interface that `coin_cbc_sys` does not declare; the library it
// links (pkg-config `cbc`) has them.
extern "C" {
    fn Cbc_bestSolution(model: *mut ffi::Cbc_Model) -> *const f64;
    fn Cbc_setMIPStartI(
        model: *mut ffi::Cbc_Model,
        count: c_int,
        col_idxs: *const c_int,
        col_values: *const f64,
    );
}

/// CBC's message numbers (`CbcMessage.cpp`, 2.10) that the callback reads. An integer solution
/// found by the tree search (`CBC_SOLUTION`), by a heuristic (`CBC_ROUNDING`) or by strong
/// branching (`CBC_STRONGSOL`): the first double is its objective.
const MESSAGES_NEW_INCUMBENT: [c_int; 3] = [4, 12, 16];
/// `CBC_STATUS`, "After %d nodes, %d on tree, %g best solution, best possible %g": ints
/// (nodes, open nodes), doubles (incumbent, bound, seconds).
const MESSAGE_STATUS: c_int = 10;
/// CBC's "no incumbent" objective (1e50): a value at or above this is no solution.
const NO_SOLUTION_OBJECTIVE: f64 = 1e49;
/// How close (relative) an incumbent message's objective must be to the returned plan's for
/// its time to count as the time that plan was found. CBC prints objectives to 8 digits in
/// some messages; the callback gets the double itself.
const SAME_OBJECTIVE_REL: f64 = 1e-9;

/// One incumbent as CBC announced it.
#[derive(Clone, Copy, Debug)]
struct Incumbent {
    /// Its objective, without our constant.
    objective: f64,
    /// When (s since the solve started).
    seconds: f64,
    /// Nodes explored by then.
    nodes: Option<u64>,
}

/// What the message callback learns; lives on the solving thread's stack while `Cbc_solve`
/// runs, reached through [`STATE`].
struct CallbackState<'a> {
    started: Instant,
    /// Each incumbent in order: its objective (without our constant), when (s) and at how
    /// many nodes.
    incumbents: Vec<Incumbent>,
    progress: &'a mut dyn FnMut(&Progress),
    objective_constant: f64,
}

thread_local! {
    /// The running solve's [`CallbackState`] on this thread, null outside `Cbc_solve`. CBC's
    /// callback has no user-data argument; CBC calls it on the thread that called `Cbc_solve`
    /// (with one thread, as every solve of this project runs); calls from any other thread
    /// find null and are ignored.
    static STATE: Cell<*mut CallbackState<'static>> = const { Cell::new(std::ptr::null_mut()) };
}

unsafe extern "C" fn on_message(
    _model: *mut ffi::Cbc_Model,
    msgno: c_int,
    ndouble: c_int,
    dvec: *const f64,
    nint: c_int,
    ivec: *const c_int,
    _nchar: c_int,
    _cvec: *mut *mut c_char,
) {
    let state = STATE.with(Cell::get);
    if state.is_null() {
        return;
    }
    // SAFETY: STATE points at the CallbackState of the Cbc_solve running on this thread; it
    // is cleared before that state goes out of scope.
    let state = unsafe { &mut *state };
    let double = |i: c_int| {
        // SAFETY: CBC passes `ndouble` doubles at `dvec`.
        (i < ndouble && !dvec.is_null()).then(|| unsafe { *dvec.add(i as usize) })
    };
    let int = |i: c_int| {
        // SAFETY: CBC passes `nint` ints at `ivec`.
        (i < nint && !ivec.is_null()).then(|| unsafe { *ivec.add(i as usize) })
    };
    let seconds = state.started.elapsed().as_secs_f64();
    let real = |v: Option<f64>| v.filter(|v| v.is_finite() && *v < NO_SOLUTION_OBJECTIVE);
    if MESSAGES_NEW_INCUMBENT.contains(&msgno) {
        if let Some(objective) = real(double(0)) {
            // ints: (iterations, nodes).
            let nodes = int(1).and_then(|n| u64::try_from(n).ok());
            state.incumbents.push(Incumbent {
                objective,
                seconds,
                nodes,
            });
            (state.progress)(&Progress {
                seconds,
                primal_bound: Some(objective + state.objective_constant),
                dual_bound: None,
                nodes,
            });
        }
    } else if msgno == MESSAGE_STATUS {
        (state.progress)(&Progress {
            seconds,
            primal_bound: real(double(0)).map(|v| v + state.objective_constant),
            dual_bound: real(double(1)).map(|v| v + state.objective_constant),
            nodes: int(0).and_then(|n| u64::try_from(n).ok()),
        });
    }
}

/// Owns a `Cbc_Model` and deletes it on drop.
struct Model(*mut ffi::Cbc_Model);

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: the pointer came from Cbc_newModel and is deleted once.
        unsafe { ffi::Cbc_deleteModel(self.0) }
    }
}

impl Model {
    fn new() -> Self {
        // SAFETY: no preconditions.
        Model(unsafe { ffi::Cbc_newModel() })
    }

    /// `-name value` on CBC's command line.
    fn set(&self, name: &str, value: &str) {
        // Names and values are ASCII literals and numbers without NUL bytes.
        let (name, value) = (
            CString::new(name).unwrap_or_default(),
            CString::new(value).unwrap_or_default(),
        );
        // SAFETY: valid model and NUL-terminated strings, copied by CBC.
        unsafe { ffi::Cbc_setParameter(self.0, name.as_ptr(), value.as_ptr()) }
    }

    /// Passes the MILP column-wise; CBC has no objective constant (we add ours back).
    fn load(&self, milp: &Milp) -> Result<(), String> {
        let n = milp.columns.len();
        let too_large = || "model too large for CBC's 32-bit indices".to_owned();
        let mut counts = vec![0usize; n];
        for row in &milp.rows {
            for (c, _) in &row.terms {
                counts[*c] += 1;
            }
        }
        let mut starts: Vec<ffi::CoinBigIndex> = Vec::with_capacity(n + 1);
        let mut total = 0usize;
        starts.push(0);
        for c in &counts {
            total += c;
            starts.push(ffi::CoinBigIndex::try_from(total).map_err(|_| too_large())?);
        }
        let mut fill: Vec<usize> = starts[..n].iter().map(|&s| s as usize).collect();
        let mut index = vec![0 as c_int; total];
        let mut value = vec![0.0; total];
        for (r, row) in milp.rows.iter().enumerate() {
            let r = c_int::try_from(r).map_err(|_| too_large())?;
            for &(c, a) in &row.terms {
                index[fill[c]] = r;
                value[fill[c]] = a;
                fill[c] += 1;
            }
        }
        // CBC's infinity is COIN_DBL_MAX.
        let clamp = |x: f64| x.clamp(-f64::MAX, f64::MAX);
        let col_lower: Vec<f64> = milp.columns.iter().map(|c| clamp(c.lower)).collect();
        let col_upper: Vec<f64> = milp.columns.iter().map(|c| clamp(c.upper)).collect();
        let (row_lower, row_upper): (Vec<f64>, Vec<f64>) =
            milp.rows.iter().map(|row| row.bounds(f64::MAX)).unzip();
        let n_cols = c_int::try_from(n).map_err(|_| too_large())?;
        let n_rows = c_int::try_from(milp.rows.len()).map_err(|_| too_large())?;
        // SAFETY: every array has the length CBC expects for these counts; CBC copies them.
        unsafe {
            ffi::Cbc_loadProblem(
                self.0,
                n_cols,
                n_rows,
                starts.as_ptr(),
                index.as_ptr(),
                value.as_ptr(),
                col_lower.as_ptr(),
                col_upper.as_ptr(),
                milp.objective.as_ptr(),
                row_lower.as_ptr(),
                row_upper.as_ptr(),
            );
        }
        for (i, column) in milp.columns.iter().enumerate() {
            if column.kind == ColumnKind::Binary {
                // SAFETY: valid model and column index.
                unsafe { ffi::Cbc_setInteger(self.0, i as c_int) };
            }
        }
        Ok(())
    }

    /// Every option of `options` CBC knows, on its command line.
    fn configure(&self, options: &SolveOptions, objective_constant: f64) {
        // The callback gets the messages of log level 1; the log itself goes nowhere.
        self.set("log", "1");
        // Time limits are wall clock, as for every backend (CBC's default is CPU time).
        self.set("timeMode", "elapsed");
        self.set("ratioGap", &options.mip_rel_gap.to_string());
        if options.threads > 1 {
            self.set("threads", &options.threads.to_string());
        }
        // CBC's default seed (-1) is fixed; seed 0 would read the clock, so it is never sent.
        if options.random_seed != 0 {
            self.set("randomCbcSeed", &options.random_seed.to_string());
        }
        if let Some(limit) = options.time_limit_secs {
            self.set("seconds", &limit.to_string());
        }
        if let Some(nodes) = options.node_limit {
            self.set("maxNodes", &nodes.min(i32::MAX as u64).to_string());
        }
        if let Some(cutoff) = options.objective_cutoff {
            self.set("cutoff", &(cutoff - objective_constant).to_string());
        }
        if !options.sub_mip_heuristics {
            self.set("Rins", "off");
            self.set("Rens", "off");
        }
        if options.profile == SolverProfile::Paper {
            for (name, value) in CBC_PAPER {
                self.set(name, value);
            }
        }
    }

    /// Runs the solve with the message callback and standard output sent to `/dev/null`.
    fn run(&self, state: &mut CallbackState<'_>) {
        let _quiet = StdoutSilenced::new();
        let raw: *mut CallbackState<'static> = std::ptr::from_mut(state).cast();
        STATE.with(|s| s.set(raw));
        // SAFETY: valid model; the callback only runs inside Cbc_solve, while `state` lives.
        unsafe {
            ffi::Cbc_registerCallBack(self.0, Some(on_message));
            ffi::Cbc_solve(self.0);
        }
        STATE.with(|s| s.set(std::ptr::null_mut()));
    }
}

/// The command-line settings of [`SolverProfile::Paper`]: every cut generator, every primal
/// heuristic and the feasibility pump off.
const CBC_PAPER: &[(&str, &str)] = &[
    ("cuts", "off"),
    ("heuristics", "off"),
    ("feasibilityPump", "off"),
];

/// What stays on in CBC under [`SolverProfile::Paper`].
const CBC_PAPER_STAYS_ON: &str = "preprocessing (CglPreProcess, with its probing) and presolve (the paper left presolve on), strong branching and reduced-cost fixing (neither is a cut or a heuristic)";

/// Points file descriptor 1 at `/dev/null` until dropped (CBC prints its log there).
struct StdoutSilenced {
    saved: c_int,
}

impl StdoutSilenced {
    fn new() -> Self {
        // SAFETY: plain POSIX calls on descriptors this function owns; a failure leaves
        // standard output as it was (saved = -1).
        unsafe {
            libc::fflush(std::ptr::null_mut());
            let saved = libc::dup(1);
            let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY);
            if saved >= 0 && null >= 0 {
                libc::dup2(null, 1);
            }
            if null >= 0 {
                libc::close(null);
            }
            StdoutSilenced { saved }
        }
    }
}

impl Drop for StdoutSilenced {
    fn drop(&mut self) {
        if self.saved < 0 {
            return;
        }
        // SAFETY: `saved` is the duplicate of the original descriptor 1 made in `new`.
        unsafe {
            libc::fflush(std::ptr::null_mut());
            libc::dup2(self.saved, 1);
            libc::close(self.saved);
        }
    }
}

impl MilpSolver for CbcSolver {
    fn kind(&self) -> SolverKind {
        SolverKind::Cbc
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            // CBC has no switch for restarts and reports no presolved size.
            restarts: false,
            presolved_size: false,
            ..Capabilities::ALL
        }
    }

    fn version(&self) -> String {
        // SAFETY: CBC returns a static NUL-terminated string.
        let version = unsafe { std::ffi::CStr::from_ptr(ffi::Cbc_getVersion()) };
        format!("CBC {}", version.to_string_lossy())
    }

    fn paper_settings(&self) -> Option<String> {
        let set: Vec<String> = CBC_PAPER.iter().map(|(k, v)| format!("-{k} {v}")).collect();
        Some(format!("{}; still on: {CBC_PAPER_STAYS_ON}", set.join(" ")))
    }

    fn solve(
        &self,
        milp: &Milp,
        options: &SolveOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<MilpSolution, SolverError> {
        validate_options(options)?;
        let mut stats = SolveStats::for_model(milp);
        if options.is_cancelled() {
            return Ok(MilpSolution::without_values(SolveStatus::Cancelled, stats));
        }
        let _lock = CBC_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        let started = Instant::now();
        let model = Model::new();
        if let Err(message) = model.load(milp) {
            return Ok(MilpSolution::error(stats, message));
        }
        model.configure(options, milp.objective_constant);
        if let Some(start) = options
            .mip_start
            .as_ref()
            .filter(|s| s.len() == milp.columns.len())
        {
            let indices: Vec<c_int> = (0..start.len() as c_int).collect();
            // SAFETY: one index and one value per column; CBC copies them.
            unsafe {
                Cbc_setMIPStartI(
                    model.0,
                    start.len() as c_int,
                    indices.as_ptr(),
                    start.as_ptr(),
                )
            };
        }
        let mut state = CallbackState {
            started,
            incumbents: Vec::new(),
            progress,
            objective_constant: milp.objective_constant,
        };
        model.run(&mut state);
        stats.seconds = started.elapsed().as_secs_f64();
        Ok(answer(&model, milp, &state.incumbents, stats))
    }
}

/// The solution of a finished `Cbc_solve`: its status, values, objective and counts.
fn answer(
    model: &Model,
    milp: &Milp,
    incumbents: &[Incumbent],
    mut stats: SolveStats,
) -> MilpSolution {
    let m = model.0;
    // SAFETY: valid model after Cbc_solve; the solution array (when not null) has one value
    // per column and lives as long as the model.
    let continuous = milp.binaries() == 0;
    let (values, optimal, infeasible, time_limit, node_limit, abandoned, unbounded) = unsafe {
        // An LP (a relaxation) has no integer solution to keep: its answer is the column
        // solution, when CBC proved it optimal.
        let best = if continuous {
            if ffi::Cbc_isProvenOptimal(m) != 0 {
                ffi::Cbc_getColSolution(m)
            } else {
                std::ptr::null()
            }
        } else {
            Cbc_bestSolution(m)
        };
        let values = (!best.is_null())
            .then(|| std::slice::from_raw_parts(best, milp.columns.len()).to_vec());
        (
            values,
            ffi::Cbc_isProvenOptimal(m) != 0,
            ffi::Cbc_isProvenInfeasible(m) != 0,
            ffi::Cbc_isSecondsLimitReached(m) != 0,
            ffi::Cbc_isNodeLimitReached(m) != 0,
            ffi::Cbc_isAbandoned(m) != 0,
            ffi::Cbc_isContinuousUnbounded(m) != 0,
        )
    };
    // SAFETY: valid model.
    let (raw_objective, raw_bound, nodes, iterations) = unsafe {
        (
            ffi::Cbc_getObjValue(m),
            ffi::Cbc_getBestPossibleObjValue(m),
            ffi::Cbc_getNodeCount(m),
            ffi::Cbc_getIterationCount(m),
        )
    };
    stats.nodes = u64::try_from(nodes).ok();
    stats.lp_iterations = u64::try_from(iterations).ok();
    stats.first_plan_seconds = incumbents.first().map(|i| i.seconds);
    let has_solution = values.is_some() && raw_objective < NO_SOLUTION_OBJECTIVE;
    if has_solution {
        // The time of the last incumbent message of the returned plan's objective; none when
        // CBC found it without saying so (a MIP start, or a heuristic whose messages go to
        // its own handler).
        let found = incumbents.iter().rev().find(|i| {
            (i.objective - raw_objective).abs() <= SAME_OBJECTIVE_REL * (1.0 + raw_objective.abs())
        });
        stats.last_plan_seconds = found.map(|i| i.seconds);
        stats.last_plan_nodes = found.and_then(|i| i.nodes);
        let objective = raw_objective + milp.objective_constant;
        let bound = raw_bound + milp.objective_constant;
        stats.mip_gap = (raw_bound.is_finite() && raw_bound.abs() < NO_SOLUTION_OBJECTIVE)
            .then(|| super::relative_gap(objective, bound));
    }
    let status = if abandoned || unbounded {
        let why = if unbounded {
            "its relaxation is unbounded"
        } else {
            "it abandoned the search (numerical trouble)"
        };
        return MilpSolution::error(stats, format!("CBC stopped: {why}"));
    } else if optimal && has_solution {
        SolveStatus::Optimal
    } else if infeasible {
        SolveStatus::Infeasible
    } else if has_solution {
        SolveStatus::Feasible
    } else if time_limit {
        SolveStatus::TimeLimit
    } else if node_limit {
        SolveStatus::NodeLimit
    } else {
        return MilpSolution::error(stats, "CBC ended without a solution or a proof".into());
    };
    let objective = has_solution.then_some(raw_objective + milp.objective_constant);
    MilpSolution {
        status,
        values: if has_solution { values } else { None },
        objective,
        stats,
        message: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::{self, Model as ModelKind, ModelOptions};
    use crate::scene::presets::preset;

    fn model_of(name: &str) -> Milp {
        let scene = preset(name).expect("bundled").expect("valid");
        let options = ModelOptions {
            model: ModelKind::Hard,
            ..ModelOptions::default()
        };
        formulation::build(&scene, options).expect("builds").milp
    }

    #[test]
    fn cbc_finds_the_optimum_under_both_profiles_and_reports_when() {
        let milp = model_of("one-delivery");
        let reference = crate::solver::SolverKind::default_for_build()
            .backend()
            .expect("this build's own backend")
            .solve(&milp, &SolveOptions::default(), &mut |_| {})
            .expect("runs")
            .objective
            .expect("an optimum");
        for profile in [SolverProfile::Default, SolverProfile::Paper] {
            let options = SolveOptions {
                profile,
                ..SolveOptions::default()
            };
            let mut reports = 0;
            let solution = CbcSolver
                .solve(&milp, &options, &mut |_| reports += 1)
                .expect("runs");
            assert_eq!(solution.status, SolveStatus::Optimal, "{profile:?}");
            let values = solution.values.as_ref().expect("values");
            assert!(milp.check(values, 1e-6).is_empty(), "{profile:?}");
            // Our objective of its values, constant included, is the one it reports.
            let objective = solution.objective.expect("objective");
            assert!((objective - milp.objective_value(values)).abs() < 1e-9);
            // The optimum of this build's other backend, to its gap.
            assert!(
                (objective - reference).abs() <= 1e-4 * reference,
                "{objective} vs {reference}"
            );
            let last = solution.stats.last_plan_seconds.expect("when it was found");
            assert!(last <= solution.stats.seconds);
            assert!(reports > 0, "the incumbent reaches progress");
        }
    }

    #[test]
    fn the_paper_profile_changes_cbcs_search() {
        // The same model, node limit and seed: only the profile differs, so the search must.
        let milp = model_of("two-deliveries-wall");
        let run = |profile| {
            let options = SolveOptions {
                profile,
                node_limit: Some(5),
                ..SolveOptions::default()
            };
            CbcSolver.solve(&milp, &options, &mut |_| {}).expect("runs")
        };
        let (default, paper) = (run(SolverProfile::Default), run(SolverProfile::Paper));
        assert_ne!(
            default.stats.lp_iterations, paper.stats.lp_iterations,
            "cuts and heuristics off must change the LP work"
        );
        let note = CbcSolver.profile_note(SolverProfile::Paper);
        assert!(note.contains("-cuts off") && note.contains("-feasibilityPump off"));
    }

    #[test]
    fn an_lp_relaxation_has_the_optimum_of_the_other_backend() {
        let relaxation = model_of("one-delivery").relaxation();
        let reference = crate::solver::SolverKind::default_for_build()
            .backend()
            .expect("this build's own backend")
            .solve(&relaxation, &SolveOptions::default(), &mut |_| {})
            .expect("runs");
        let cbc = CbcSolver
            .solve(&relaxation, &SolveOptions::default(), &mut |_| {})
            .expect("runs");
        assert_eq!(cbc.status, SolveStatus::Optimal);
        let (a, b) = (
            cbc.objective.expect("an LP optimum"),
            reference.objective.expect("an LP optimum"),
        );
        assert!((a - b).abs() <= 1e-7 * (1.0 + b.abs()), "cbc {a} vs {b}");
    }

    #[test]
    fn an_infeasible_model_is_proven_so() {
        // x + y ≥ 3 with x, y binary.
        let milp = crate::test_support::two_binaries(3.0);
        let solution = CbcSolver
            .solve(&milp, &SolveOptions::default(), &mut |_| {})
            .expect("runs");
        assert_eq!(solution.status, SolveStatus::Infeasible);
        assert!(solution.values.is_none());
    }
}
