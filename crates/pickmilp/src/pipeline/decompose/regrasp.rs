//! With buffer zones and one gripper, the model solved one group of sequences of grasps
//! through the zones at a time ([`crate::analysis::regrasp`]). Exact as the schedules are:
//! every plan that completes by the horizon has its grasps of the deliveries that must move in
//! one sequence, each inside that sequence's windows
//! ([`crate::analysis::schedule::regrasp_windows`]), so the least optimum over the groups is
//! the model's.

use super::groups::{grouped_by_head, sort_groups, Group, MAX_SUBPROBLEMS};
use super::search::Search;
use super::MAX_SCHEDULES;
use crate::analysis::regrasp::{self, Grasp};
use crate::analysis::schedule::{self, Schedule};
use crate::formulation::Formulation;
use crate::plan::{Action, PlanStep};
use crate::scene::Scene;
use crate::solver::{self, MilpSolution, MilpSolver, Progress, SolveOptions};

/// The sequences of grasps through the zones that fit the horizon of `formulation`, when
/// solving by them applies: more than one, and at most [`MAX_SCHEDULES`] (all of them
/// enumerated).
pub(crate) fn sequences_that_fit(
    scene: &Scene,
    formulation: &Formulation,
) -> Option<Vec<Vec<Grasp>>> {
    let held_chains = formulation.options.ties_held_deliveries();
    let mut sequences: Vec<Vec<Grasp>> = Vec::new();
    let finished = regrasp::for_each_sequence(scene, formulation.steps, held_chains, &mut |seq| {
        sequences.push(seq.to_vec());
        sequences.len() <= MAX_SCHEDULES
    });
    (finished == Some(true) && sequences.len() >= 2).then_some(sequences)
}

/// What a solve by sequences solves: the model cut at its horizon, the sequences that fit it
/// ([`sequences_that_fit`]), the scene's completion bound
/// ([`crate::analysis::bounds::StepBounds::completion`]) and the start (its states and column
/// values), if any.
pub(crate) struct RegraspProblem<'a> {
    /// The scene.
    pub(crate) scene: &'a Scene,
    /// The model, cut at the horizon.
    pub(crate) formulation: &'a Formulation,
    /// Every sequence of grasps that fits the horizon.
    pub(crate) sequences: Vec<Vec<Grasp>>,
    /// No plan completes before this step.
    pub(crate) completion_bound: usize,
    /// The start: its states and its column values.
    pub(crate) start: Option<(&'a [PlanStep], &'a [f64])>,
}

/// Solves the problem one group of sequences at a time, the least bound first: the best
/// solution over all of them, `Optimal` when every group was solved, cut off or pruned.
pub(crate) fn solve_regrasp(
    problem: &RegraspProblem<'_>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<MilpSolution, solver::SolverError> {
    let (scene, formulation) = (problem.scene, problem.formulation);
    let horizon = formulation.steps;
    let keys: Vec<Vec<(usize, Option<usize>)>> = problem
        .sequences
        .iter()
        .map(|s| s.iter().map(|g| (g.j, g.zone)).collect())
        .collect();
    let start_key = problem
        .start
        .map(|(steps, _)| release_sequence(scene, steps));
    // Every plan of a group completes no earlier than the completion bound.
    let lower = problem.completion_bound as f64 / (scene.steps() + 1) as f64;
    let longest = keys.iter().map(Vec::len).max().unwrap_or(0);
    let head = |i: usize, k: usize| &keys[i][..k.min(keys[i].len())];
    let mut groups: Vec<Group> = grouped_by_head(keys.len(), longest, head, MAX_SUBPROBLEMS)
        .into_iter()
        .map(|members| {
            let mut windows = schedule::closed_for_sequences(scene, horizon);
            for &m in &members {
                schedule::open_sequence(&problem.sequences[m], horizon, &mut windows);
            }
            Group {
                windows: Some(vec![windows]),
                lower,
                distance_lower: None,
                schedule: None,
                completion: Some(problem.completion_bound),
                has_start: start_key
                    .as_ref()
                    .is_some_and(|k| members.iter().any(|&m| keys[m] == *k)),
            }
        })
        .collect();
    sort_groups(&mut groups);
    let search = Search {
        scene,
        f: formulation,
        start: problem.start.map(|(_, x)| x),
        starter: &|_: &Schedule| None,
        backend,
        options,
    };
    search.solve_groups(groups, progress)
}

/// Gripper 0's releases in `steps`, in order: the delivery, and the zone it is set down in
/// (`None`: placed on its target), as [`Grasp`] names them.
fn release_sequence(scene: &Scene, steps: &[PlanStep]) -> Vec<(usize, Option<usize>)> {
    let mut out = Vec::new();
    for step in steps {
        let Some(state) = step.end_effectors.first() else {
            continue;
        };
        let Some(j) = state
            .delivery
            .as_deref()
            .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
        else {
            continue;
        };
        let at = step.deliveries[j];
        match state.action {
            Action::Place => out.push((j, None)),
            Action::SetDown => {
                out.push((j, scene.zone_holding(j, at, crate::geometry::PROOF_SLACK_M)));
            }
            _ => {}
        }
    }
    out
}
