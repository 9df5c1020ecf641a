//! What each backend does with [`SolveOptions`] beyond the model: declared by the backend (as
//! good_lp's solver traits declare what a solver supports), so that a front end can refuse an
//! option the chosen backend would not honour instead of the option being dropped silently,
//! and the pipeline knows which of its hints (a MIP start, a cutoff) a backend uses.
//!
//! The time limit, the MIP gap, cancelling and the node limit are every backend's: they are
//! what makes a solve end, and [`super::MilpSolver::solve`] must honour them.

use super::{SolveOptions, SolverKind, SolverProfile};

/// The options a backend honours besides the time limit, the gap, cancelling and the node
/// limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// Uses more than one thread when [`SolveOptions::threads`] asks for it.
    pub threads: bool,
    /// Starts from [`SolveOptions::mip_start`].
    pub mip_start: bool,
    /// Prunes by [`SolveOptions::objective_cutoff`] (without it a backend is only slower).
    pub objective_cutoff: bool,
    /// Seeds its randomness with [`SolveOptions::random_seed`].
    pub random_seed: bool,
    /// Turns its sub-MIP heuristics off ([`SolveOptions::sub_mip_heuristics`]).
    pub sub_mip_heuristics: bool,
    /// Turns its restarts off ([`SolveOptions::restarts`]).
    pub restarts: bool,
    /// Reports the presolved model's size ([`SolveOptions::report_presolved_size`]).
    pub presolved_size: bool,
    /// Has switches for [`SolverProfile::Paper`] (without them it runs its defaults).
    pub paper_settings: bool,
    /// Reports incumbents and bounds while it runs (the progress callback).
    pub progress: bool,
    /// Finds plans of its own without a start (primal heuristics: diving, sub-MIPs, the
    /// feasibility pump): a model no known plan starts is worth its time only then.
    pub primal_heuristics: bool,
}

impl Capabilities {
    /// Every option honoured (HiGHS natively).
    pub const ALL: Capabilities = Capabilities {
        threads: true,
        mip_start: true,
        objective_cutoff: true,
        random_seed: true,
        sub_mip_heuristics: true,
        restarts: true,
        presolved_size: true,
        paper_settings: true,
        progress: true,
        primal_heuristics: true,
    };

    /// The options in `options` set away from their defaults that a backend with these
    /// capabilities would not honour, by their field names in [`SolveOptions`].
    pub fn unhonoured(&self, options: &SolveOptions) -> Vec<&'static str> {
        let default = SolveOptions::default();
        [
            (options.threads > 1 && !self.threads, "threads"),
            (options.mip_start.is_some() && !self.mip_start, "mip_start"),
            (
                options.objective_cutoff.is_some() && !self.objective_cutoff,
                "objective_cutoff",
            ),
            (
                options.random_seed != default.random_seed && !self.random_seed,
                "random_seed",
            ),
            (
                !options.sub_mip_heuristics && !self.sub_mip_heuristics,
                "sub_mip_heuristics",
            ),
            (!options.restarts && !self.restarts, "restarts"),
            (
                options.report_presolved_size && !self.presolved_size,
                "report_presolved_size",
            ),
            (
                options.profile == SolverProfile::Paper && !self.paper_settings,
                "profile",
            ),
        ]
        .into_iter()
        .filter_map(|(unhonoured, name)| unhonoured.then_some(name))
        .collect()
    }
}

impl SolverKind {
    /// Whether this backend can use `threads` threads: `Err` says why not (a one-thread
    /// backend asked for more), for a front end to prefix with its own name of the option, so
    /// that no report says N threads of a solve that ran on one.
    pub fn check_threads(self, threads: usize) -> Result<(), String> {
        let honoured = self.backend().is_ok_and(|b| b.capabilities().threads);
        if threads > 1 && !honoured {
            return Err(format!("{} solves on one thread", self.name()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{MicrolpSolver, MilpSolver, SolverKind};

    #[test]
    fn an_option_a_backend_lacks_is_named_and_the_defaults_ask_nothing() {
        let microlp = MicrolpSolver.capabilities();
        assert!(microlp.unhonoured(&SolveOptions::default()).is_empty());
        let asked = SolveOptions {
            threads: 2,
            objective_cutoff: Some(1.0),
            random_seed: 7,
            ..SolveOptions::default()
        };
        assert_eq!(
            microlp.unhonoured(&asked),
            ["threads", "objective_cutoff", "random_seed"]
        );
        assert!(Capabilities::ALL.unhonoured(&asked).is_empty());
    }

    #[test]
    fn each_backend_declares_paper_settings_where_it_has_them() {
        let kinds = [SolverKind::Microlp, SolverKind::Highs, SolverKind::Cbc];
        let backends: Vec<_> = kinds.iter().filter_map(|k| k.backend().ok()).collect();
        assert!(!backends.is_empty());
        for b in backends {
            assert_eq!(
                b.capabilities().paper_settings,
                b.paper_settings().is_some(),
                "{}",
                b.version()
            );
        }
    }
}
