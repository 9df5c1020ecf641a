//! Reading a plan out of a MILP solution: positions and actions per step, the objective's
//! parts, and the completion step. The plan is then checked by the verifier, never trusted.

use glam::DVec3;

use super::Formulation;
use crate::plan::{
    completion_step, distance_term, is_on, pad_to, Action, EndEffectorState, Plan, PlanStep,
    PLAN_FORMAT,
};
use crate::scene::Scene;
use crate::solver::{MilpSolution, SolveStats, SolverKind};

/// Reads the plan out of a MILP solution. `verified` is left false: the caller runs the
/// verifier.
pub fn extract(
    scene: &Scene,
    formulation: &Formulation,
    solution: &MilpSolution,
    solver: SolverKind,
) -> Plan {
    let mut plan = Plan {
        format: PLAN_FORMAT.to_string(),
        status: solution.status,
        model: formulation.options.model,
        printed_hard: formulation.options.is_printed_hard(),
        solver,
        dt: scene.planning.dt,
        objective: solution.objective,
        j_time: None,
        j_dist: None,
        j_route: None,
        completion_step: None,
        stats: SolveStats {
            steps_built: Some(formulation.steps),
            ..solution.stats.clone()
        },
        verified: false,
        violations: Vec::new(),
        reasons: Vec::new(),
        message: solution.message.clone(),
        steps: Vec::new(),
    };
    let Some(x) = solution
        .values
        .as_ref()
        .filter(|_| solution.status.has_solution())
    else {
        return plan;
    };
    let mut steps = states(scene, formulation, x);
    pad_to(&mut steps, scene.steps());
    let completion = completion_step(scene, &steps);
    plan.completion_step = completion;
    plan.j_time = completion.map(|c| c as f64 / (scene.steps() + 1) as f64);
    plan.j_dist = Some(distance_term(scene, &steps));
    let route_on = formulation
        .vars
        .route
        .iter()
        .filter(|&&c| is_on(x[c]))
        .count();
    plan.j_route = Some(formulation.route_weight * route_on as f64);
    plan.steps = steps;
    plan
}

/// The states t = 0..=steps of the solution `x`: positions, and each gripper's action from
/// its grasp flags at t and t − 1.
pub(crate) fn states(scene: &Scene, formulation: &Formulation, x: &[f64]) -> Vec<PlanStep> {
    let v = &formulation.vars;
    let n = formulation.steps;
    let (n_ee, n_dlv) = (scene.end_effectors.len(), scene.deliveries.len());
    let vec3 = |cols: &[usize; 3]| DVec3::new(x[cols[0]], x[cols[1]], x[cols[2]]);
    let grasped = |i: usize, j: usize, t: usize| -> bool { t <= n && is_on(x[v.grasp[i][j][t]]) };
    let mut steps: Vec<PlanStep> = Vec::with_capacity(n + 1);
    for t in 0..=n {
        let end_effectors = (0..n_ee)
            .map(|i| {
                let held_now = (0..n_dlv).find(|&j| grasped(i, j, t));
                let held_before = (t > 0)
                    .then(|| (0..n_dlv).find(|&j| grasped(i, j, t - 1)))
                    .flatten();
                let (action, delivery) = match (held_now, held_before) {
                    (Some(j), Some(jp)) if j == jp => (Action::Carry, Some(j)),
                    (Some(j), _) => (Action::Pick, Some(j)),
                    // A grasp that ends off the target ends in a buffer zone (Eq. 16, ours).
                    (None, Some(jp)) if is_on(x[v.at_target[jp][t]]) => (Action::Place, Some(jp)),
                    (None, Some(jp)) => (Action::SetDown, Some(jp)),
                    (None, None) => (Action::Move, None),
                };
                EndEffectorState {
                    position: vec3(&v.p_ee[i][t]),
                    action,
                    delivery: delivery.map(|j| scene.deliveries[j].name.clone()),
                }
            })
            .collect();
        let deliveries = (0..n_dlv)
            .map(|j| {
                let held_before = t > 0 && (0..n_ee).any(|i| grasped(i, j, t - 1));
                if t == 0 {
                    scene.deliveries[j].start
                } else if !held_before {
                    // Not grasped over the last segment: it rests where it was (Eq. 13); copy
                    // the position exactly rather than the solver's value within tolerance.
                    steps[t - 1].deliveries[j]
                } else {
                    vec3(&v.p_dlv[j][t])
                }
            })
            .collect();
        steps.push(PlanStep {
            t,
            end_effectors,
            deliveries,
        });
    }
    steps
}
