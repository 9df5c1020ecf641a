//! The differential harness: the default mode against the model as built.
//!
//! Why: the fast exact mode fixes columns from lower bounds, cuts the horizon, and the checks
//! before a solve can declare a scene infeasible. Each of those is a proof, and a proof that is
//! wrong on one scene in a thousand still makes PickMILP print "optimal" or "infeasible" where
//! it is not. Arguing exactness is not enough: this module generates scenes chosen to be nasty
//! for exactly those tricks (clusters of small posts within one step, boxes snapped face to face
//! with obstacles and with each other, low ceilings and shelves, targets against walls, one to
//! three grippers of different speeds, deliveries already on their targets, margins, α ≠ 1),
//! solves each in the default mode and as built (no bound, no start, no horizon cut, no check
//! before the solve), and compares what the two claim.
//!
//! Run it with `pickmilp differential` (or `cargo xtask differential CASES`); a bounded run is
//! part of the test command, and every disagreement it ever found is kept under `tests/scenes/`.

use glam::DVec3;

use crate::families::Family;
use pickmilp::analysis::proofs::bound_violations;
use pickmilp::formulation::Model;
use pickmilp::plan::Plan;
use pickmilp::scene::Scene;
use pickmilp::solver::{SolveOptions, SolveStatus, SolverKind};
use pickmilp::{PlanError, SolveRequest};

/// One case: a scene and how to solve it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The scene (valid).
    pub scene: Scene,
    /// The model both sides build.
    pub model: Model,
    /// Whether the default side solves lexicographically.
    pub lexicographic: bool,
}

/// Settings of a comparison.
#[derive(Clone, Debug)]
pub struct HarnessOptions {
    /// Wall-clock limit of each solve (s). A side that hits it makes the case unknown.
    pub time_limit_secs: f64,
    /// Relative MIP gap of both sides; the objectives must agree within it.
    pub mip_rel_gap: f64,
    /// The backend of both sides.
    pub solver: SolverKind,
}

impl Default for HarnessOptions {
    fn default() -> Self {
        Self {
            time_limit_secs: 30.0,
            mip_rel_gap: 1e-5,
            solver: SolverKind::default_for_build(),
        }
    }
}

/// What a comparison concluded.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Both sides claim the same: status, completion step, objective within the gap.
    Agree,
    /// One side could not conclude (a time limit): nothing was proven either way.
    Unknown(String),
    /// The default mode claims something the model as built refutes, or a plan failed.
    Disagree(String),
}

impl Verdict {
    /// Whether this is a disagreement.
    pub fn is_disagreement(&self) -> bool {
        matches!(self, Verdict::Disagree(_))
    }
}

/// Both plans and the verdict.
#[derive(Clone, Debug)]
pub struct Report {
    /// The verdict.
    pub verdict: Verdict,
    /// The default mode's plan.
    pub default: Plan,
    /// The model as built, solved plainly.
    pub plain: Plan,
}

/// The request of the default side: the fast exact mode with the checks before the solve,
/// exactly as `pickmilp solve` and the app run it.
fn default_request(case: &Case, options: &HarnessOptions) -> SolveRequest {
    let mut request = SolveRequest::fast(case.model);
    request.lexicographic = case.lexicographic;
    request.solver = options.solver;
    request.options = solve_options(options);
    request
}

/// The request of the reference side: the model as built over the scene's whole horizon, no
/// bound, no start, no check before the solve.
fn plain_request(case: &Case, options: &HarnessOptions) -> SolveRequest {
    let mut request = SolveRequest::plain(case.model);
    request.diagnose = false;
    request.solver = options.solver;
    request.options = solve_options(options);
    request
}

fn solve_options(options: &HarnessOptions) -> SolveOptions {
    SolveOptions {
        time_limit_secs: Some(options.time_limit_secs),
        mip_rel_gap: options.mip_rel_gap,
        threads: 1,
        ..SolveOptions::default()
    }
}

/// Solves `case` both ways and compares; also checks every step bound against the plain
/// side's plan, whatever its status (a verified plan of the model must respect every bound).
pub fn compare(case: &Case, options: &HarnessOptions) -> Result<Report, PlanError> {
    let default =
        pickmilp::pipeline::solve(&case.scene, &default_request(case, options), &mut |_| {})?;
    let plain = pickmilp::pipeline::solve(&case.scene, &plain_request(case, options), &mut |_| {})?;
    let mut verdict = judge(&default, &plain, options.mip_rel_gap);
    if !verdict.is_disagreement() && plain.verified {
        let held = pickmilp::formulation::ModelOptions {
            model: case.model,
            ..pickmilp::formulation::ModelOptions::default()
        }
        .ties_held_deliveries();
        let broken = bound_violations(&case.scene, &plain, held);
        if !broken.is_empty() {
            verdict = Verdict::Disagree(format!(
                "a verified plan breaks the step bounds: {}",
                broken.join("; ")
            ));
        }
    }
    Ok(Report {
        verdict,
        default,
        plain,
    })
}

/// Whether two objectives agree within the relative gap both solves stopped at (and the rows'
/// feasibility tolerance, for objectives near zero).
fn within_gap(a: f64, b: f64, gap: f64) -> bool {
    (a - b).abs() <= gap * a.abs().max(b.abs()) + OBJECTIVE_NOISE
}

/// Objective differences below this are rounding in the solver's rows, not a different plan.
const OBJECTIVE_NOISE: f64 = 1e-8;

/// The verdict on a default plan against the plain one.
pub fn judge(default: &Plan, plain: &Plan, gap: f64) -> Verdict {
    use SolveStatus as S;
    for (side, plan) in [("default", default), ("plain", plain)] {
        if plan.status.has_solution() && !plan.verified {
            return Verdict::Disagree(format!(
                "the {side} plan failed verification: {}",
                plan.violations.join("; ")
            ));
        }
        if plan.status == S::Error {
            return Verdict::Disagree(format!(
                "the {side} solve failed: {}",
                plan.message.clone().unwrap_or_default()
            ));
        }
    }
    let objective = |p: &Plan| p.objective.unwrap_or(f64::NAN);
    // A bound the default mode claims holds for every plan of the model, the plain one's too.
    if let (Some(bound), true) = (default.stats.objective_bound, plain.status.has_solution()) {
        if bound > objective(plain) && !within_gap(bound, objective(plain), gap) {
            return Verdict::Disagree(format!(
                "the default mode's lower bound {bound:.9} is above the plain model's verified plan {:.9}",
                objective(plain)
            ));
        }
    }
    match (default.status, plain.status) {
        (S::Optimal, S::Optimal) => {
            if default.completion_step != plain.completion_step {
                Verdict::Disagree(format!(
                    "both optimal, but the default mode completes at {:?} and the plain model at {:?}",
                    default.completion_step, plain.completion_step
                ))
            } else if !within_gap(objective(default), objective(plain), gap) {
                Verdict::Disagree(format!(
                    "both optimal at step {:?}, but the objectives differ beyond the gap: default {:.9}, plain {:.9}",
                    default.completion_step,
                    objective(default),
                    objective(plain)
                ))
            } else {
                Verdict::Agree
            }
        }
        (S::Infeasible, S::Infeasible) => Verdict::Agree,
        (S::Infeasible, p) if p.has_solution() => Verdict::Disagree(format!(
            "the default mode says infeasible ({}), the plain model has a verified plan completing at {:?}",
            reasons_text(default),
            plain.completion_step
        )),
        (d, S::Infeasible) if d.has_solution() => Verdict::Disagree(format!(
            "the plain model is infeasible, the default mode has a plan completing at {:?}",
            default.completion_step
        )),
        (S::Optimal, S::Feasible) => {
            // The plain plan is a plan of the full model: the default optimum may not be worse.
            if objective(plain) < objective(default)
                && !within_gap(objective(default), objective(plain), gap)
            {
                Verdict::Disagree(format!(
                    "the default mode claims the optimum {:.9}, the plain model found a better plan {:.9}",
                    objective(default),
                    objective(plain)
                ))
            } else {
                Verdict::Unknown("the plain model did not prove its optimum in time".into())
            }
        }
        (S::Feasible, S::Optimal) => {
            if objective(default) < objective(plain)
                && !within_gap(objective(default), objective(plain), gap)
            {
                Verdict::Disagree(format!(
                    "the default mode found a plan {:.9} better than the plain model's optimum {:.9}",
                    objective(default),
                    objective(plain)
                ))
            } else {
                Verdict::Unknown("the default mode did not prove its optimum in time".into())
            }
        }
        (d, p) => Verdict::Unknown(format!(
            "no conclusion to compare: default {}, plain {}",
            d.name(),
            p.name()
        )),
    }
}

fn reasons_text(plan: &Plan) -> String {
    if plan.reasons.is_empty() {
        "proven by the solver".to_owned()
    } else {
        plan.reasons
            .iter()
            .map(|r| r.message.as_str())
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// The most solves [`shrink`] spends.
pub const SHRINK_BUDGET: usize = 80;

/// A smaller case that still disagrees: objects dropped one at a time, margins, α and the
/// horizon simplified, as long as the comparison still disagrees. At most `budget` comparisons.
pub fn shrink(case: &Case, options: &HarnessOptions, budget: usize) -> Case {
    let mut best = case.clone();
    let mut spent = 0;
    loop {
        let mut improved = false;
        for candidate in reductions(&best) {
            if spent >= budget {
                return best;
            }
            if candidate.scene.validate().is_err() {
                continue;
            }
            spent += 1;
            if compare(&candidate, options).is_ok_and(|r| r.verdict.is_disagreement()) {
                best = candidate;
                improved = true;
                break;
            }
        }
        if !improved {
            return best;
        }
    }
}

/// Every one-step simplification of a case.
fn reductions(case: &Case) -> Vec<Case> {
    let mut out = Vec::new();
    let with = |f: &dyn Fn(&mut Scene)| {
        let mut c = case.clone();
        f(&mut c.scene);
        c
    };
    let s = &case.scene;
    for k in 0..s.obstacles.len() {
        out.push(with(&|s| {
            s.obstacles.remove(k);
        }));
    }
    if s.deliveries.len() > 1 {
        for j in 0..s.deliveries.len() {
            out.push(with(&|s| {
                s.deliveries.remove(j);
            }));
        }
    }
    if s.end_effectors.len() > 1 {
        for i in 0..s.end_effectors.len() {
            out.push(with(&|s| {
                s.end_effectors.remove(i);
            }));
        }
    }
    if case.lexicographic {
        let mut c = case.clone();
        c.lexicographic = false;
        out.push(c);
    }
    if s.deliveries.iter().any(|d| d.margin != DVec3::ZERO) {
        out.push(with(&|s| {
            s.deliveries.iter_mut().for_each(|d| d.margin = DVec3::ZERO);
        }));
    }
    if s.planning.alpha != 1.0 {
        out.push(with(&|s| s.planning.alpha = 1.0));
    }
    if s.planning.steps > 1 {
        out.push(with(&|s| s.planning.steps -= 1));
    }
    out
}

/// The case `index` of a run seeded `seed`: an adversarial scene
/// ([`crate::adversarial`]) with a model drawn for it (Hard half the time, the Baseline
/// and Hard+Soft a quarter each) and lexicographic solving now and then. The same on every
/// machine; `None` only when no valid scene came out of the generator's draws.
pub fn adversarial_case(seed: u64, index: u64) -> Option<Case> {
    family_case(Family::Mixed, seed, index)
}

/// The case `index` of family `family` ([`crate::families`]) in a run seeded `seed`,
/// its model and lexicographic solving drawn as [`adversarial_case`] draws them (the mixed
/// family is exactly that). The grasp family draws the Baseline as often as Hard: under a
/// shelf the two differ.
pub fn family_case(family: Family, seed: u64, index: u64) -> Option<Case> {
    let (scene, mut draw) = crate::families::scene(family, seed, index)?;
    let weights = match family {
        Family::Grasp => [1.0, 1.0, 1.0],
        _ => [2.0, 1.0, 1.0],
    };
    let model = [Model::Hard, Model::Baseline, Model::HardSoft][draw.weighted(&weights)];
    let lexicographic = draw.chance(LEXICOGRAPHIC_SHARE);
    Some(Case {
        scene,
        model,
        lexicographic,
    })
}

/// How often a case is solved lexicographically on the default side.
const LEXICOGRAPHIC_SHARE: f64 = 0.15;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_judge_tells_agreement_from_disagreement() {
        let scene = pickmilp::scene::presets::preset("one-delivery")
            .and_then(Result::ok)
            .expect("preset");
        let plain =
            pickmilp::pipeline::solve(&scene, &SolveRequest::plain(Model::Hard), &mut |_| {})
                .expect("solves");
        assert_eq!(judge(&plain, &plain, 1e-4), Verdict::Agree);
        let mut later = plain.clone();
        later.completion_step = later.completion_step.map(|c| c + 1);
        assert!(judge(&later, &plain, 1e-4).is_disagreement());
        let mut worse = plain.clone();
        worse.objective = worse.objective.map(|o| o * (1.0 + 1e-3));
        assert!(judge(&worse, &plain, 1e-4).is_disagreement());
        let mut overbound = plain.clone();
        overbound.status = SolveStatus::Feasible;
        overbound.stats.objective_bound = plain.objective.map(|o| o * (1.0 + 1e-3));
        assert!(judge(&overbound, &plain, 1e-4).is_disagreement());
        overbound.stats.objective_bound = plain.objective.map(|o| o * (1.0 - 1e-3));
        assert!(!judge(&overbound, &plain, 1e-4).is_disagreement());
        let mut infeasible = plain.clone();
        infeasible.status = SolveStatus::Infeasible;
        assert!(judge(&infeasible, &plain, 1e-4).is_disagreement());
        let mut timed_out = plain.clone();
        timed_out.status = SolveStatus::TimeLimit;
        assert!(matches!(
            judge(&infeasible, &timed_out, 1e-4),
            Verdict::Unknown(_)
        ));
    }
}
