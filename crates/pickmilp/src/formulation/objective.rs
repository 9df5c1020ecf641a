//! The objective: J_time (Eq. 28), J_dist (Eq. 29) and J_route (Eq. 33).

use super::{Builder, Model};

/// Adds the objective coefficients; returns the weight given to each J_route column.
pub(super) fn add(b: &mut Builder<'_>) -> f64 {
    // The weights are those of the scene's horizon N even when fewer steps are built (a
    // shorter `horizon`): steps past it are complete and still, and contribute nothing.
    let n = b.scene.steps();
    let built = b.steps;
    let steps_plus_one = (n + 1) as f64;
    // (28) J_time = Σ_t ¬C_t / (N+1) = (built+1)/(N+1) − Σ_{t ≤ built} C_t / (N+1).
    b.milp.objective_constant += (built + 1) as f64 / steps_plus_one;
    for t in 0..=built {
        b.milp.objective[b.vars.complete[t]] -= 1.0 / steps_plus_one;
    }
    // (29) J_dist = Σ_t Σ_i w_t ‖u_{i,t}‖₁, with the weights of `Scene::distance_weight`.
    for t in 0..built {
        let w = b.scene.distance_weight(t);
        for i in 0..b.vars.speed_slack.len() {
            for a in 0..3 {
                b.milp.objective[b.vars.speed_slack[i][t][a]] += w;
            }
        }
    }
    if b.options.model != Model::HardSoft {
        return 0.0;
    }
    // (33) J_route. As printed each column weighs 1, more than all of J_time. Our default
    // weight keeps J_dist + J_route below 1/(N+1): J_dist < N/(N+1)², which leaves
    // 1/(N+1)² for J_route, shared by the route columns of the scene's whole horizon. The
    // count is that of steps 0..=N whatever `built` is, so the weight (and every plan's
    // objective) is a function of the scene alone, never of a horizon cut.
    let per_step = b.vars.route.len() / (built + 1);
    let count = per_step * (n + 1);
    let weight = if b.options.printed_hard {
        1.0
    } else {
        1.0 / (steps_plus_one * steps_plus_one * (count as f64 + 1.0))
    };
    for &c in &b.vars.route {
        b.milp.objective[c] += weight;
    }
    weight
}

#[cfg(test)]
mod tests {
    use crate::formulation::{build, Model, ModelOptions};

    #[test]
    fn the_route_weight_is_a_function_of_the_scene_alone() {
        // A horizon cut used to divide J_route's weight by fewer columns: the same plan then had
        // another objective in the cut model than in the full one.
        let scene = crate::scene::presets::preset("two-deliveries-wall")
            .and_then(Result::ok)
            .expect("preset");
        let options = ModelOptions {
            model: Model::HardSoft,
            ..ModelOptions::default()
        };
        let full = build(&scene, options).expect("builds");
        let cut = build(
            &scene,
            ModelOptions {
                horizon: Some(scene.steps() / 2),
                ..options
            },
        )
        .expect("builds");
        assert!(full.route_weight > 0.0);
        assert_eq!(full.route_weight, cut.route_weight);
        assert!(cut.vars.route.len() < full.vars.route.len());
        // And Hard+Soft is never cut: its steps after completion carry route cost.
        assert!(!options.horizon_cut_is_exact());
    }
}
