//! What one schedule adds to a model it restricts, beside its grasp windows: rows that bound
//! each gripper's J_dist from below, and a start of its own.
//!
//! Why: the LP relaxation of a model restricted to one schedule still mixes pick steps, and its
//! J_dist bound stays at about two thirds of the optimum (two grippers, three deliveries); the
//! schedule's own bound ([`StepBounds::schedule_lower_bounds`]) is within about 1 % of it with
//! one gripper. microlp, which has no primal heuristics, may search thousands of nodes for a
//! first plan of a schedule whose fastest plan is at hand.
//!
//! Exact: every plan that follows the schedule and completes by the horizon meets the rows
//! (see the bound's doc), and a start is a plan of the model, checked row by row.

use crate::analysis::bounds::StepBounds;
use crate::analysis::schedule::Schedule;
use crate::formulation::Formulation;
use crate::milp::{Group, Milp, Sense};
use crate::scene::Scene;

/// A start that follows `schedule` (one gripper: the fastest plan of its order, as
/// [`crate::start::fastest`] builds it), as column values of `f`; `None` with several grippers
/// or when no such plan fits the horizon.
pub(crate) fn start(scene: &Scene, f: &Formulation, schedule: &Schedule) -> Option<Vec<f64>> {
    let [order] = schedule.as_slice() else {
        return None;
    };
    let mut plan =
        crate::start::fastest::fastest_for(scene, f, 0, std::slice::from_ref(order), f.steps)?;
    crate::plan::pad_to(&mut plan, f.steps);
    crate::formulation::assignment(scene, f, &plan)
}

/// The model whole with the rows of [`add_distance_bounds`], each gripper's least bound over
/// every schedule that fits the horizon (every plan of the model follows one of them; see the
/// module doc of `pipeline::decompose`): for the solves that are not decomposed. `None` when
/// more than `max_schedules` fit or none bounds a gripper above zero.
pub fn with_distance_bounds(
    scene: &Scene,
    bounds: &StepBounds,
    formulation: &Formulation,
    max_schedules: usize,
) -> Option<Milp> {
    let (schedules, _) = bounds.schedules_that_fit(formulation.steps, max_schedules)?;
    let held_chains = formulation.options.ties_held_deliveries();
    let least = schedules
        .iter()
        .map(|s| {
            bounds
                .schedule_lower_bounds(scene, s, formulation.steps, held_chains)
                .map(|b| b.distance)
        })
        .reduce(|a, b| a.zip(b).map(|(a, b)| least_parts(&a, &b)))
        .flatten()?;
    if least.iter().all(|&d| d <= 0.0) {
        return None;
    }
    let mut milp = formulation.milp.clone();
    add_distance_bounds(formulation, &least, &mut milp);
    Some(milp)
}

/// `milp` (the model of `f` restricted to one schedule's windows) with each delivery's
/// position fixed at its start up to the first step at which any gripper may grasp it. Exact:
/// a delivery moves only while grasped (Eq. 13), and the windows allow no grasp before that
/// step, so every plan of the schedule has it there. A delivery whose start lies outside its
/// columns' bounds is left as it is (the solve then says what it finds).
pub(crate) fn with_resting_deliveries(scene: &Scene, f: &Formulation, milp: &Milp) -> Milp {
    let v = &f.vars;
    let mut out = milp.clone();
    for (j, delivery) in scene.deliveries.iter().enumerate() {
        let first_grasp = (0..=f.steps)
            .find(|&t| v.grasp.iter().any(|g| milp.columns[g[j][t]].upper > 0.5))
            .unwrap_or(f.steps);
        let start = delivery.start.to_array();
        let fits = |c: usize, x: f64| milp.columns[c].lower <= x && x <= milp.columns[c].upper;
        for cols in &v.p_dlv[j][..=first_grasp] {
            if cols.iter().zip(start).all(|(&c, x)| fits(c, x)) {
                for (&c, x) in cols.iter().zip(start) {
                    out.columns[c].lower = x;
                    out.columns[c].upper = x;
                }
            }
        }
    }
    out
}

/// Each gripper's least part.
pub(crate) fn least_parts(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x.min(*y)).collect()
}

/// Adds, for each gripper whose part of J_dist (Eq. 29) the group bounds above zero, the row
/// Σ_t w_t ‖u_{i,t}‖₁ ≥ that bound: the restricted model's LP relaxation mixes pick steps
/// and sees far less (about two thirds of the optimum with two grippers and three deliveries),
/// and the rows lift its bound to the schedule's. Exact: every plan of the group meets them
/// ([`StepBounds::schedule_lower_bounds`]). The coefficients are the objective's own.
pub(crate) fn add_distance_bounds(f: &Formulation, parts: &[f64], milp: &mut Milp) {
    for (i, (cols, &bound)) in f.vars.speed_slack.iter().zip(parts).enumerate() {
        if bound <= 0.0 {
            continue;
        }
        let terms: Vec<(usize, f64)> = cols
            .iter()
            .flatten()
            .map(|&c| (c, milp.objective[c]))
            .collect();
        milp.add_row(
            format!("jdist_bound_i{i}"),
            Group::DistanceBound,
            terms,
            Sense::Ge,
            bound,
        );
    }
}

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::formulation::restricted;
    use crate::solver::SolveStatus;

    /// The most schedules listed in these tests (three deliveries have 6 orders).
    const MAX_LISTED: usize = 100;

    #[test]
    fn a_schedules_bounds_hold_for_its_optimum_and_see_the_wall() {
        // Two deliveries over the wall, solved as built: the optimum's own schedule bounds its
        // completion and its J_dist from below, and the way over (or round) the wall is most of
        // that J_dist: without the detours the bound sees only the straight legs.
        let scene = crate::test_support::scene("two-deliveries-wall");
        let mut request = crate::pipeline::SolveRequest::plain(crate::formulation::Model::Hard);
        request.solver = crate::solver::SolverKind::Highs;
        let plan = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
        assert_eq!(plan.status, SolveStatus::Optimal);
        assert!(plan.verified, "{:?}", plan.violations);
        let completion = plan.completion_step.expect("completes");
        let j_dist = plan.j_dist.expect("J_dist");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let schedule = crate::analysis::schedule::schedule_of(&scene, &plan.steps);
        let bound = bounds
            .schedule_lower_bounds(&scene, &schedule, completion, true)
            .expect("the optimum's schedule fits its completion");
        assert!(bound.completion <= completion);
        let d = bound.distance[0];
        assert!(d <= j_dist, "bound {d} above the optimum's J_dist {j_dist}");
        assert!(d >= 0.9 * j_dist, "bound {d} far below J_dist {j_dist}");
        // The same legs without the wall: the straight distances only.
        let mut open = scene.clone();
        open.obstacles.clear();
        let straight = bounds
            .schedule_lower_bounds(&open, &schedule, completion, true)
            .expect("fits")
            .distance[0];
        assert!(straight < 0.85 * d, "straight {straight} vs {d}");
    }

    #[test]
    fn each_pinned_schedules_bound_lies_at_or_below_its_optimum_and_near_it() {
        // A table of three boxes, one gripper, cut at the step bounds' completion: every
        // schedule that fits is pinned (each pick and place step known). Each one's restricted
        // model solved to its optimum: the bound is a bound, and within 1.5 % of that J_dist
        // (0.7 % on this table). The legs round the wall's end are shorter than the climb over
        // it but need a step more: timed, they are not the bound of a leg with no step to spare
        // (without the timing the bound fell to 96.6 % here, and to 92 % on tables of six).
        let scene = crate::scene::tables::generate(3, 1, 7).expect("a table");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion);
        let (schedules, slack) = bounds
            .schedules_that_fit(cut.steps, MAX_LISTED)
            .expect("schedules");
        assert_eq!(slack, 0, "pinned");
        let n = scene.steps();
        let options = crate::solver::SolveOptions {
            mip_rel_gap: 1e-9,
            ..crate::solver::SolveOptions::default()
        };
        let mut least_ratio = f64::INFINITY;
        for s in &schedules {
            let bound = bounds
                .schedule_lower_bounds(&scene, s, cut.steps, true)
                .expect("bounds");
            let windows = bounds.schedule_windows(s, cut.steps).expect("windows");
            let milp = restricted(&cut, &windows);
            let solution = crate::solver::solve_checked(
                &crate::solver::HighsSolver,
                &milp,
                &options,
                &mut |_| {},
            )
            .expect("solves");
            if solution.status == SolveStatus::Infeasible {
                continue;
            }
            assert_eq!(solution.status, SolveStatus::Optimal, "{s:?}");
            let optimum = solution.objective.expect("objective");
            assert!(
                bound.objective(n) <= optimum + 1e-9,
                "{s:?}: bound {} above the optimum {optimum}",
                bound.objective(n)
            );
            // Pinned: J_time is the bound's, the rest J_dist.
            let j_dist = optimum - bound.completion as f64 / (n + 1) as f64;
            least_ratio = least_ratio.min(bound.distance[0] / j_dist);
        }
        assert!(least_ratio.is_finite(), "some schedule has a plan");
        assert!(least_ratio >= 0.985, "bound at {least_ratio} of J_dist");
    }

    #[test]
    fn each_orders_own_start_meets_its_groups_rows() {
        // Three deliveries over the wall, two steps past the bound: every order's fastest plan
        // that fits, as the start of that order's group, satisfies the restricted model with
        // its J_dist rows; each is a plan, so it meets the whole model's rows too.
        let scene = crate::test_support::scene("three-deliveries");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion + 2);
        let (schedules, _) = bounds
            .schedules_that_fit(cut.steps, MAX_LISTED)
            .expect("schedules");
        let whole =
            with_distance_bounds(&scene, &bounds, &cut, MAX_LISTED).expect("rows above zero");
        assert!(whole.rows.len() > cut.milp.rows.len());
        let tolerance = crate::start::MILP_CHECK_TOLERANCE;
        let mut started = 0;
        for s in &schedules {
            let Some(x) = start(&scene, &cut, s) else {
                continue;
            };
            started += 1;
            let windows = bounds.schedule_windows(s, cut.steps).expect("windows");
            let mut milp = restricted(&cut, &windows);
            let bound = bounds
                .schedule_lower_bounds(&scene, s, cut.steps, true)
                .expect("bounds");
            assert!(bound.distance[0] > 0.0);
            add_distance_bounds(&cut, &bound.distance, &mut milp);
            assert!(milp.rows.len() == cut.milp.rows.len() + 1);
            let broken = milp.check(&x, tolerance);
            assert!(broken.is_empty(), "{s:?}: {broken:?}");
            assert!(whole.check(&x, tolerance).is_empty());
        }
        assert!(
            started * 2 >= schedules.len(),
            "{started} of {}",
            schedules.len()
        );
    }
}
