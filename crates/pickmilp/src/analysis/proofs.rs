//! The proofs the fast mode relies on, checked against a plan: every lower bound on a step
//! (completion, each pick and place, the grasp windows) and on the objective holds for every
//! plan of the model, so a verified plan that breaks one shows a false bound without knowing
//! the optimum. The differential harness runs this on every plan it gets; a user can run it on
//! a plan of their own.

use crate::plan::Plan;
use crate::scene::Scene;

/// Where a verified plan of `scene` breaks a lower bound of
/// [`crate::analysis::bounds::step_bounds`] or of its own schedule
/// ([`crate::analysis::bounds::StepBounds::schedule_lower_bounds`]), each in words (empty: it
/// breaks none). `held_chains`: the model ties held deliveries (`ModelOptions::ties_held_deliveries`).
pub fn bound_violations(scene: &Scene, plan: &Plan, held_chains: bool) -> Vec<String> {
    let bounds = crate::analysis::bounds::step_bounds(scene, held_chains);
    let mut out = Vec::new();
    if let Some(c) = plan.completion_step.filter(|&c| c < bounds.completion) {
        out.push(format!(
            "completes at {c}, before the completion bound {}",
            bounds.completion
        ));
    }
    // The large tables' bounds hold for every plan, though they run only past the enumerable:
    // the assignment bound on completion, and the objective's and J_dist's own lower bounds
    // (each compared at its own scale).
    let legs = crate::analysis::bounds::all_legs(scene, &bounds, held_chains);
    if let Some(relaxed) = legs.map(|l| crate::analysis::bounds::relaxed_completion(&l)) {
        if let Some(c) = plan.completion_step.filter(|&c| c < relaxed) {
            out.push(format!(
                "completes at {c}, before the assignment bound {relaxed}"
            ));
        }
    }
    if let (Some(t), Some(d)) = (plan.j_time, plan.j_dist) {
        let least_dist = crate::analysis::lower::distance_lower_bound(scene);
        if least_dist > d + DISTANCE_BOUND_TOLERANCE * d.max(least_dist) {
            out.push(format!(
                "travels J_dist {d:.9}, below the distance lower bound {least_dist:.9}"
            ));
        }
        let own = t + d + plan.j_route.unwrap_or(0.0);
        let least = crate::analysis::lower::objective_lower_bound(scene, &bounds);
        if least > own + DISTANCE_BOUND_TOLERANCE * own.max(least) {
            out.push(format!(
                "has objective {own:.9}, below the objective lower bound {least:.9}"
            ));
        }
    }
    let index = |name: &Option<String>| {
        name.as_deref()
            .and_then(|n| scene.deliveries.iter().position(|d| d.name == n))
    };
    let mut picked = vec![false; scene.deliveries.len()];
    for step in &plan.steps {
        for (i, e) in step.end_effectors.iter().enumerate() {
            let Some(j) = index(&e.delivery) else {
                continue;
            };
            if e.action == crate::plan::Action::Pick && !picked[j] {
                picked[j] = true;
                let bound = bounds.earliest_grasp[i][j];
                if step.t < bound {
                    out.push(format!(
                        "{} picks {} at {}, before its bound {bound}",
                        scene.end_effectors[i].name, scene.deliveries[j].name, step.t
                    ));
                }
            }
            if e.action == crate::plan::Action::Place && step.t < bounds.earliest_done[j] {
                out.push(format!(
                    "{} is placed at {}, before its bound {}",
                    scene.deliveries[j].name, step.t, bounds.earliest_done[j]
                ));
            }
        }
    }
    // The bounds of the plan's own schedule (its completion, each gripper's J_dist) hold.
    if let (Some(c), Some(_)) = (plan.completion_step, bounds.legs.as_ref()) {
        let schedule = crate::analysis::schedule::schedule_of(scene, &plan.steps);
        match bounds.schedule_lower_bounds(scene, &schedule, c, held_chains) {
            None => out.push(format!(
                "completes at {c}, before its schedule {schedule:?} can end"
            )),
            Some(b) => {
                for (i, &bound) in b.distance.iter().enumerate() {
                    let own = crate::plan::gripper_distance_term(scene, &plan.steps, i);
                    if bound > own + DISTANCE_BOUND_TOLERANCE * own.max(bound) {
                        out.push(format!(
                            "{} travels J_dist {own:.9}, below its schedule's bound {bound:.9}",
                            scene.end_effectors[i].name
                        ));
                    }
                }
            }
        }
    }
    // Every grasp lies inside its gripper's windows for the plan's own completion step.
    let windows = plan.completion_step.and_then(|c| {
        bounds
            .grasp_windows(c)
            .or_else(|| crate::analysis::schedule::regrasp_windows(scene, c, held_chains))
    });
    if let Some(windows) = windows {
        for step in &plan.steps {
            for (i, e) in step.end_effectors.iter().enumerate() {
                let Some(j) = index(&e.delivery) else {
                    continue;
                };
                let w = &windows[i][j];
                let t = step.t;
                let inside = match e.action {
                    crate::plan::Action::Pick => w.pick.get(t).copied().unwrap_or(false),
                    crate::plan::Action::Carry => w.hold.get(t).copied().unwrap_or(false),
                    crate::plan::Action::Place | crate::plan::Action::SetDown => {
                        w.place.get(t).copied().unwrap_or(false)
                    }
                    crate::plan::Action::Move => true,
                };
                if !inside {
                    out.push(format!(
                        "{:?} of {} by {} at {t} is outside its grasp window",
                        e.action, scene.deliveries[j].name, scene.end_effectors[i].name
                    ));
                }
            }
        }
    }
    out
}

/// Relative slack of the J_dist bound check: the plan's positions are a solver's, within its
/// tolerances (about 1e-6 m on a way of a metre).
const DISTANCE_BOUND_TOLERANCE: f64 = 1e-5;
