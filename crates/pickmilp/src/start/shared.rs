//! The constructive plan with several grippers: the work shared as the bounds' best
//! assignments share it, each gripper's part planned alone as [`crate::analysis::reach`] plans one
//! gripper (the others waiting at their starts), and the parts played together, one gripper
//! waiting at its start as long as another is in its way.
//!
//! Why: with one gripper doing everything, the fast mode's start completes far later than two
//! grippers sharing the work, and the horizon is cut to the start's completion: the solver
//! then carries many steps of binaries and has no incumbent near the optimum. This plan is
//! checked like every start, row by row and by the verifier, before it is used; when it fails,
//! the one-gripper start remains.

use crate::analysis::bounds::StepBounds;
use crate::analysis::schedule::{best_assignments, ranked_orders};
use crate::formulation::Formulation;
use crate::plan::PlanStep;
use crate::scene::Scene;

/// Assignments of the deliveries to the grippers tried, the best by their bound first.
const MAX_ASSIGNMENTS_TRIED: usize = 6;

/// Orders tried for one gripper's part.
const MAX_ORDERS_TRIED: usize = 24;

/// Plans of several grippers sharing the work, with their completion steps, earliest first,
/// each padded to `formulation.steps + 1` states; empty with one gripper, or when no shared
/// plan fits in the horizon without a collision.
pub fn shared_plans(
    scene: &Scene,
    formulation: &Formulation,
    bounds: &StepBounds,
) -> Vec<(Vec<PlanStep>, usize)> {
    if scene.end_effectors.len() < 2 {
        return Vec::new();
    }
    let Some(legs) = bounds.legs.as_ref() else {
        return Vec::new();
    };
    let horizon = formulation.steps;
    let mut out: Vec<(Vec<PlanStep>, usize)> = Vec::new();
    for (_, parts) in best_assignments(bounds, MAX_ASSIGNMENTS_TRIED) {
        // Each gripper's part alone; an assignment with a part that does not fit is dropped.
        let own: Option<Vec<Own>> = parts
            .iter()
            .enumerate()
            .filter(|(_, part)| !part.is_empty())
            .map(|(g, part)| {
                let orders = ranked_orders(&legs[g], part, MAX_ORDERS_TRIED);
                let steps =
                    crate::start::fastest::fastest_for(scene, formulation, g, &orders, horizon)?;
                Some(Own {
                    gripper: g,
                    deliveries: part.clone(),
                    steps,
                })
            })
            .collect();
        let Some(mut own) = own else {
            continue;
        };
        if own.len() < 2 {
            continue; // one gripper does everything: the one-gripper start covers it
        }
        // The longest part first; then also the other way round.
        own.sort_by_key(|o| std::cmp::Reverse(o.steps.len()));
        for attempt in 0..2 {
            if attempt == 1 {
                own.reverse();
            }
            if let Some(mut plan) = play_together(scene, &own, horizon) {
                let completion = plan.len() - 1;
                crate::plan::pad_to(&mut plan, horizon);
                if !out.iter().any(|(p, _)| *p == plan) {
                    out.push((plan, completion));
                }
                break;
            }
        }
    }
    out.sort_by_key(|(_, completion)| *completion);
    out
}

/// One gripper's part planned alone.
struct Own {
    gripper: usize,
    deliveries: Vec<usize>,
    steps: Vec<PlanStep>,
}

/// The parts played together, each started after the smallest delay (in `own`'s order) for
/// which nothing collides with the parts before it; `None` when some part finds no delay that
/// fits in `horizon`.
fn play_together(scene: &Scene, own: &[Own], horizon: usize) -> Option<Vec<PlanStep>> {
    let mut delays: Vec<usize> = Vec::new();
    for (k, part) in own.iter().enumerate() {
        let length = part.steps.len() - 1;
        let found = (0..=horizon.checked_sub(length)?).find(|&d| {
            let mut trial = delays.clone();
            trial.push(d);
            let merged = merge(scene, &own[..=k], &trial);
            crate::verify::collisions(scene, &merged).is_empty()
        })?;
        delays.push(found);
    }
    Some(merge(scene, own, &delays))
}

/// The states of the parts `own` started after `delays` (each gripper waits at its start
/// before), to the last step of the last part; grippers and deliveries of no part stay put.
fn merge(scene: &Scene, own: &[Own], delays: &[usize]) -> Vec<PlanStep> {
    let end = own
        .iter()
        .zip(delays)
        .map(|(o, d)| d + o.steps.len() - 1)
        .max()
        .unwrap_or(0);
    (0..=end)
        .map(|t| {
            let mut step = PlanStep::start(scene);
            step.t = t;
            for (o, &d) in own.iter().zip(delays) {
                let local = &o.steps[t.saturating_sub(d).min(o.steps.len() - 1)];
                step.end_effectors[o.gripper] = local.end_effectors[o.gripper].clone();
                for &j in &o.deliveries {
                    step.deliveries[j] = local.deliveries[j];
                }
            }
            step
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formulation::{build, ModelOptions};

    #[test]
    fn two_grippers_share_the_preset_and_the_plan_is_a_start_of_the_model() {
        let scene = crate::scene::presets::preset("two-grippers")
            .and_then(Result::ok)
            .expect("preset");
        let full = build(&scene, ModelOptions::default()).expect("builds");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let plans = shared_plans(&scene, &full, &bounds);
        let (steps, completion) = plans.first().cloned().expect("a shared plan");
        assert!(completion >= bounds.completion);
        // Both grippers pick something.
        for i in 0..2 {
            assert!(
                steps
                    .iter()
                    .any(|s| s.end_effectors[i].action == crate::Action::Pick),
                "gripper {i} idles"
            );
        }
        // Earlier than the first gripper doing everything.
        let (_, alone) = crate::start::fastest::fastest_plan(&scene, &full).expect("a plan");
        assert!(completion < alone, "{completion} vs {alone}");
        // A plan the verifier accepts and the model can represent.
        let plan = crate::plan::plan_of_steps(&scene, steps.clone());
        assert!(crate::verify(&scene, &plan).is_valid());
        let short = build(
            &scene,
            ModelOptions {
                horizon: Some(completion),
                ..ModelOptions::default()
            },
        )
        .expect("builds");
        assert!(crate::formulation::assignment(&scene, &short, &steps[..=completion]).is_some());
    }
}
