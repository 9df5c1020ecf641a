//! The decomposition against the model solved whole (HiGHS).

use super::groups::groups;
use super::*;
use crate::solver::HighsSolver;
use crate::solver::SolveStatus;

/// A scene's step bounds, its model cut `past` steps after their completion bound, and the
/// schedules the decomposition solves there ([`worth_it`]).
struct Cut {
    bounds: StepBounds,
    f: Formulation,
    schedules: Vec<Schedule>,
}

impl Cut {
    fn of(scene: &Scene, past: usize) -> Cut {
        let bounds = crate::analysis::bounds::step_bounds(scene, true);
        let f = crate::test_support::tightened_cut(scene, bounds.completion + past);
        let schedules = worth_it(&bounds, &f).expect("decomposes");
        Cut {
            bounds,
            f,
            schedules,
        }
    }

    /// The decomposition's problem of `scene`, without a start.
    fn problem<'a>(&'a self, scene: &'a Scene) -> Problem<'a> {
        Problem {
            scene,
            formulation: &self.f,
            bounds: &self.bounds,
            schedules: &self.schedules,
            start: None,
        }
    }
}

/// Solves the model cut whole and one group of its schedules at a time: both optimal, the same
/// objective within the gap. Returns the decomposition's solution.
fn parts_match_whole(scene: &Scene, cut: &Cut) -> MilpSolution {
    let options = SolveOptions::default();
    let whole =
        solver::solve_checked(&HighsSolver, &cut.f.milp, &options, &mut |_| {}).expect("solves");
    let problem = cut.problem(scene);
    let parts = solve(&problem, &HighsSolver, &options, &mut |_| {}).expect("solves");
    assert_eq!(
        (whole.status, parts.status),
        (SolveStatus::Optimal, SolveStatus::Optimal)
    );
    let (a, b) = (
        whole.objective.unwrap_or(f64::NAN),
        parts.objective.unwrap_or(f64::NAN),
    );
    assert!(
        (a - b).abs() <= 2e-4 * a.abs(),
        "whole {a} vs one at a time {b}"
    );
    parts
}

#[test]
fn a_plan_the_bounds_prove_alone_says_no_solver_ran() {
    // The bench's d4-i001 (one gripper, four deliveries): every schedule's bound meets the
    // constructive plan within the gap, so the answer is proven with no solve and says so;
    // d4-i000 needs a solve and says nothing of the kind.
    let request = crate::pipeline::SolveRequest::fast(crate::formulation::Model::Hard);
    let note = |index: usize| {
        let scene = crate::test_support::bench_instance(4, index, 60, 1);
        let plan = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
        assert_eq!(plan.status, SolveStatus::Optimal);
        assert!(plan.verified, "{:?}", plan.violations);
        (plan.stats.nodes, plan.message)
    };
    assert_eq!(note(1), (Some(0), Some(PROVEN_BY_BOUNDS.to_owned())));
    let (nodes, message) = note(0);
    assert!(nodes.is_some_and(|n| n > 0), "{nodes:?}");
    assert_eq!(message, None);
}

/// How far two exact optima may differ (relative): the solvers' own tolerances.
const EXACT_AGREE: f64 = 1e-7;

#[test]
fn a_group_its_split_leaves_open_is_solved_whole_after_the_others() {
    // g2-d2-i006 two steps past its bound, every solve asked to close exactly: no joined plan
    // is within that gap of its split's bound, so each split leaves its group open, and the
    // group is solved whole in the second pass, after every split. The least optimum is the
    // whole model's, to the solver's tolerance, not a joined plan's (within 1e-4 of it).
    let scene = crate::test_support::bench_instance(2, 6, 20, 2);
    let cut = Cut::of(&scene, 2);
    let exact = SolveOptions {
        mip_rel_gap: 0.0,
        ..SolveOptions::default()
    };
    let whole =
        solver::solve_checked(&HighsSolver, &cut.f.milp, &exact, &mut |_| {}).expect("solves");
    let optimum = whole.objective.expect("an optimum");
    let problem = cut.problem(&scene);
    let parts = solve(&problem, &HighsSolver, &exact, &mut |_| {}).expect("solves");
    assert_eq!(parts.status, SolveStatus::Optimal);
    // The best plan is the whole solve's, not a joined one: no note of a join.
    assert!(parts.message.is_none(), "{:?}", parts.message);
    let objective = parts.objective.expect("a plan");
    assert!(
        (objective - optimum).abs() <= EXACT_AGREE * optimum.abs(),
        "{objective} against the whole model's {optimum}"
    );
}

#[test]
fn one_schedule_at_a_time_gives_the_whole_models_optimum() {
    // Three deliveries over the wall at the completion bound: several orders fit, each
    // pinned. The least optimum over them must be the model's.
    let scene = crate::test_support::scene("three-deliveries");
    let cut = Cut::of(&scene, 0);
    let schedules = &cut.schedules;
    assert!(schedules.len() > 1);
    let parts = parts_match_whole(&scene, &cut);
    let values = parts.values.expect("values");
    assert!(cut
        .f
        .milp
        .check(&values, crate::start::MILP_CHECK_TOLERANCE)
        .is_empty());
    // Grouped schedules (the way many are solved) give it too.
    let grouped = groups(schedules, 2);
    assert!(grouped.iter().map(Vec::len).sum::<usize>() == schedules.len());
}

#[test]
fn two_grippers_decompose_at_any_slack_and_keep_the_optimum() {
    // The bench's two-gripper instance g2-d2-i006, at the horizon its constructive start
    // completes at (two steps past the bound): there the schedules have slack, so one
    // gripper's rule (slack ≤ 1) would not decompose; with two it does, and the least
    // optimum over the schedules is the model's.
    let scene = crate::test_support::bench_instance(2, 6, 20, 2);
    let cut = Cut::of(&scene, 2);
    let horizon = cut.f.steps;
    let (_, slack) = cut
        .bounds
        .schedules_that_fit(horizon, MAX_SCHEDULES)
        .expect("schedules");
    assert!(
        slack > MAX_SLACK_STEPS,
        "slack {slack} at horizon {horizon}"
    );
    let parts = parts_match_whole(&scene, &cut);
    // The answer says how it was reached: a split's joined plan, and how it was mended.
    let message = parts.message.expect("a note on the answer");
    assert!(
        message.starts_with("the grippers were planned one at a time"),
        "{message}"
    );
}

#[test]
fn a_search_stopped_early_bounds_its_plan_by_the_groups_left_open() {
    // A table of two grippers and four deliveries (decomposed by schedule; the constructive
    // start completes at step 32, the optimum at 15), cancelled before any group is solved (its
    // plan the start, 6.6 % above the optimum) and at the first report of a plan (where the groups left may all be beaten by it): the groups not
    // yet settled bound every plan, so the answer's
    // bound lies between the fast mode's own lower bound and the optimum, and so does every
    // bound reported on the way.
    use std::sync::atomic::{AtomicBool, Ordering};
    let scene = crate::scene::tables::generate(4, 2, 1).expect("a table");
    let mut request = crate::pipeline::SolveRequest::fast(crate::formulation::Model::Hard);
    let optimum = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
    assert_eq!(optimum.status, SolveStatus::Optimal);
    let optimum = optimum.objective.expect("an optimum");
    let step_bounds = crate::analysis::bounds::step_bounds(&scene, true);
    let ours = crate::analysis::lower::objective_lower_bound(&scene, &step_bounds);
    for at_once in [true, false] {
        let cancel = std::sync::Arc::new(AtomicBool::new(at_once));
        request.options.cancel = Some(cancel.clone());
        let mut reported = Vec::new();
        let plan = crate::pipeline::solve(&scene, &request, &mut |p| {
            reported.extend(p.dual_bound);
            if p.primal_bound.is_some() {
                cancel.store(true, Ordering::Relaxed);
            }
        })
        .expect("solves");
        assert!(plan.verified);
        let objective = plan.objective.expect("a plan");
        assert!(
            reported.iter().all(|&b| b <= optimum),
            "{reported:?} against {optimum}"
        );
        if !at_once && plan.status == SolveStatus::Optimal {
            // The groups left after the first plan were all beaten by it.
            assert!(objective <= optimum * (1.0 + request.options.mip_rel_gap));
            continue;
        }
        assert_eq!(plan.status, SolveStatus::Feasible, "{:?}", plan.message);
        assert!(
            !at_once || objective > optimum * 1.05,
            "the start is no optimum"
        );
        let bound = plan.stats.objective_bound.expect("a bound");
        assert!(
            bound > ours && bound <= optimum,
            "{ours} < {bound} ≤ {optimum}"
        );
        assert_eq!(
            plan.stats.mip_gap,
            Some(solver::relative_gap(objective, bound))
        );
    }
}

#[test]
fn a_search_stopped_before_any_plan_still_bounds_every_plan() {
    // The same table without a start, cancelled before any group is solved: no plan, but the
    // least bound of the groups (every plan is in one of them) is the answer's bound, at or
    // below the optimum.
    let scene = crate::scene::tables::generate(4, 2, 1).expect("a table");
    let request = crate::pipeline::SolveRequest::fast(crate::formulation::Model::Hard);
    let optimum = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
    let optimum = optimum.objective.expect("an optimum");
    let cut = Cut::of(&scene, 2);
    let problem = cut.problem(&scene);
    let options = SolveOptions {
        cancel: Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
            true,
        ))),
        ..SolveOptions::default()
    };
    let answer = solve(&problem, &HighsSolver, &options, &mut |_| {}).expect("solves");
    assert_eq!(answer.status, SolveStatus::Cancelled);
    let least = groups::ordered_groups(&problem)
        .iter()
        .map(|g| g.lower)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(answer.stats.objective_bound, Some(least));
    assert!(least <= optimum && answer.stats.mip_gap.is_none());
}

#[test]
fn one_grippers_pinned_schedules_are_solved_each_alone_past_the_usual_cap() {
    // The bench's six-box table `table-g1-d6-i000` at its completion bound: every order that
    // fits ends there (pinned), more than `MAX_SUBPROBLEMS` of them, and each is a group alone.
    let scene = crate::scene::tables::generate(6, 1, 16_665_094_317_260_265_730).expect("a table");
    let cut = Cut::of(&scene, 0);
    let schedules = &cut.schedules;
    assert!(
        schedules.len() > groups::MAX_SUBPROBLEMS,
        "{}",
        schedules.len()
    );
    let ordered = groups::ordered_groups(&cut.problem(&scene));
    assert_eq!(ordered.len(), schedules.len());
    assert!(ordered.iter().all(|g| g.schedule.is_some()));
}
