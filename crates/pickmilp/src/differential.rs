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

use crate::formulation::Model;
use crate::instances::SplitMix64;
use crate::plan::Plan;
use crate::scene::{Delivery, EndEffector, Obstacle, Planning, Scene, Workspace, SCENE_FORMAT};
use crate::solver::{SolveOptions, SolveStatus, SolverKind};
use crate::{PlanError, SolveRequest};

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
    request.explain = false;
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
    let default = crate::solve(&case.scene, &default_request(case, options), &mut |_| {})?;
    let plain = crate::solve(&case.scene, &plain_request(case, options), &mut |_| {})?;
    let mut verdict = judge(&default, &plain, options.mip_rel_gap);
    if !verdict.is_disagreement() && plain.verified {
        let held = crate::ModelOptions {
            model: case.model,
            ..crate::ModelOptions::default()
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

/// Where a verified plan of `scene` breaks a lower bound of [`crate::bounds::step_bounds`]
/// (empty: it breaks none). Every bound holds for every plan of the model, so a violation is a
/// false bound, found without knowing the optimum.
pub fn bound_violations(scene: &Scene, plan: &Plan, held_chains: bool) -> Vec<String> {
    let bounds = crate::bounds::step_bounds(scene, held_chains);
    let mut out = Vec::new();
    if let Some(c) = plan.completion_step.filter(|&c| c < bounds.completion) {
        out.push(format!(
            "completes at {c}, before the completion bound {}",
            bounds.completion
        ));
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
            if e.action == crate::Action::Pick && !picked[j] {
                picked[j] = true;
                let bound = bounds.earliest_grasp[i][j];
                if step.t < bound {
                    out.push(format!(
                        "{} picks {} at {}, before its bound {bound}",
                        scene.end_effectors[i].name, scene.deliveries[j].name, step.t
                    ));
                }
            }
            if e.action == crate::Action::Place && step.t < bounds.earliest_done[j] {
                out.push(format!(
                    "{} is placed at {}, before its bound {}",
                    scene.deliveries[j].name, step.t, bounds.earliest_done[j]
                ));
            }
        }
    }
    // Every grasp lies inside its gripper's windows for the plan's own completion step.
    if let Some(windows) = plan.completion_step.and_then(|c| bounds.grasp_windows(c)) {
        for step in &plan.steps {
            for (i, e) in step.end_effectors.iter().enumerate() {
                let Some(j) = index(&e.delivery) else {
                    continue;
                };
                let w = &windows[i][j];
                let t = step.t;
                let inside = match e.action {
                    crate::Action::Pick => w.pick.get(t).copied().unwrap_or(false),
                    crate::Action::Carry => w.hold.get(t).copied().unwrap_or(false),
                    crate::Action::Place => w.place.get(t).copied().unwrap_or(false),
                    crate::Action::Move => true,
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

/// Draws with the knobs the generator needs.
struct Draw(SplitMix64);

impl Draw {
    fn unit(&mut self) -> f64 {
        self.0.uniform((0.0, 1.0))
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform((lo, hi))
    }
    /// An index drawn with the given weights.
    fn weighted(&mut self, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        let mut x = self.unit() * total;
        for (i, w) in weights.iter().enumerate() {
            if x < *w {
                return i;
            }
            x -= w;
        }
        weights.len() - 1
    }
}

/// Grid the snapped scenes put every coordinate on (m): what a user gets from an editor
/// snapping to centimetres, and what puts boxes exactly face to face.
const SNAP_M: f64 = 0.01;

/// The most draws spent looking for a valid scene before a case is given up.
const MAX_ATTEMPTS: usize = 64;

/// The case `index` of a run seeded `seed`: independent of every other case, the same on every
/// machine. `None` only when no valid scene came out of [`MAX_ATTEMPTS`] draws.
pub fn adversarial_case(seed: u64, index: u64) -> Option<Case> {
    let mut draw = Draw(SplitMix64::new(
        crate::instances::instance_seed(seed, 0, index as usize) ^ 0xD1FF_E4E7,
    ));
    for _ in 0..MAX_ATTEMPTS {
        let scene = adversarial_scene(&mut draw, seed, index);
        if scene.validate().is_ok() {
            let model =
                [Model::Hard, Model::Baseline, Model::HardSoft][draw.weighted(&[2.0, 1.0, 1.0])];
            let lexicographic = draw.chance(0.15);
            return Some(Case {
                scene,
                model,
                lexicographic,
            });
        }
    }
    None
}

/// The box of an object resting with its bottom at `floor` (m).
fn resting(x: f64, y: f64, floor: f64, size: DVec3) -> DVec3 {
    DVec3::new(x, y, floor + 0.5 * size.z)
}

/// One draw of an adversarial scene (possibly invalid: the caller draws again).
fn adversarial_scene(draw: &mut Draw, seed: u64, index: u64) -> Scene {
    let snap = draw.chance(0.6);
    let height = [0.4, 0.3, 0.25][draw.weighted(&[6.0, 2.0, 2.0])];
    let workspace = Workspace {
        min: DVec3::new(0.0, -0.3, 0.0),
        max: DVec3::new(0.8, 0.3, height),
    };
    let mut obstacles = Vec::new();
    let mut shelf_tops: Vec<(DVec3, DVec3)> = Vec::new();
    // A wall across the table, full or with a gap at one end.
    if draw.chance(0.4) {
        let tall = draw.range(0.04, (height - 0.2).clamp(0.05, 0.2));
        let length = if draw.chance(0.5) {
            0.6
        } else {
            draw.range(0.3, 0.5)
        };
        let y = if length >= 0.6 {
            0.0
        } else {
            (0.3 - 0.5 * length) * if draw.chance(0.5) { 1.0 } else { -1.0 }
        };
        let size = DVec3::new(draw.range(0.02, 0.06), length, tall);
        obstacles.push(("wall", resting(draw.range(0.3, 0.5), y, 0.0, size), size));
    }
    // A cluster of small posts, all within one step of each other.
    if draw.chance(0.35) {
        let centre = DVec3::new(draw.range(0.1, 0.7), draw.range(-0.2, 0.2), 0.0);
        for _ in 0..(3 + draw.weighted(&[1.0, 1.0, 1.0])) {
            let size = DVec3::new(
                draw.range(0.015, 0.04),
                draw.range(0.015, 0.04),
                draw.range(0.03, 0.15),
            );
            let at = centre + DVec3::new(draw.range(-0.08, 0.08), draw.range(-0.08, 0.08), 0.0);
            obstacles.push(("post", resting(at.x, at.y, 0.0, size), size));
        }
    }
    // A low ceiling over part of the table.
    if draw.chance(0.2) {
        let size = DVec3::new(
            draw.range(0.1, 0.4),
            draw.range(0.2, 0.6),
            draw.range(0.03, 0.08),
        );
        let centre = DVec3::new(
            draw.range(0.2, 0.6),
            draw.range(-0.1, 0.1),
            height - 0.5 * size.z,
        );
        obstacles.push(("ceiling", centre, size));
    }
    // A shelf: a slab in mid-air that deliveries may rest on.
    if draw.chance(0.25) {
        let size = DVec3::new(draw.range(0.1, 0.25), draw.range(0.1, 0.25), 0.02);
        let centre = DVec3::new(
            draw.range(0.15, 0.65),
            draw.range(-0.15, 0.15),
            draw.range(0.06, 0.14),
        );
        shelf_tops.push((centre, size));
        obstacles.push(("shelf", centre, size));
    }
    let obstacles: Vec<Obstacle> = obstacles
        .into_iter()
        .enumerate()
        .map(|(k, (name, center, size))| Obstacle {
            name: format!("{name} {k}"),
            center,
            size,
        })
        .collect();

    let n_ee = 1 + draw.weighted(&[5.0, 3.5, 1.5]);
    let end_effectors: Vec<EndEffector> = (0..n_ee)
        .map(|i| {
            let size = DVec3::splat([0.03, 0.04, 0.05][draw.weighted(&[1.0, 2.0, 1.0])]);
            let factor = [1.0, 1.5, 2.0, 0.5][draw.weighted(&[4.0, 1.0, 1.0, 1.0])];
            EndEffector {
                name: format!("gripper {i}"),
                size,
                start: DVec3::new(
                    draw.range(0.05, 0.75),
                    draw.range(-0.25, 0.25),
                    height - 0.5 * size.z - draw.range(0.0, 0.1),
                ),
                max_speed: DVec3::new(0.4, 0.2, 0.2) * factor,
            }
        })
        .collect();

    // Few enough deliveries for the plain model to finish: the point is the tricks, not size.
    let n_dlv = match n_ee {
        1 => 1 + draw.weighted(&[3.5, 4.5, 2.0]),
        2 => 1 + draw.weighted(&[1.0, 1.0]),
        _ => 1,
    };
    let mut deliveries: Vec<Delivery> = Vec::new();
    for j in 0..n_dlv {
        let size = DVec3::new(
            draw.range(0.03, 0.06),
            draw.range(0.03, 0.06),
            draw.range(0.03, 0.06),
        );
        let margin = [
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, 0.02),
            DVec3::new(0.0, 0.0, 0.01),
        ][draw.weighted(&[3.0, 5.0, 2.0])];
        let place = |draw: &mut Draw| -> DVec3 {
            // On a shelf, against an obstacle's face, against the workspace's side, or free.
            match draw.weighted(&[1.0, 1.5, 0.7, 3.0]) {
                0 if !shelf_tops.is_empty() => {
                    let (c, s) = shelf_tops[0];
                    resting(
                        c.x + draw.range(-0.5, 0.5) * (s.x - size.x).max(0.0),
                        c.y + draw.range(-0.5, 0.5) * (s.y - size.y).max(0.0),
                        c.z + 0.5 * s.z,
                        size,
                    )
                }
                1 if !obstacles.is_empty() => {
                    let o = &obstacles[draw.weighted(&vec![1.0; obstacles.len()])];
                    let (h, oh) = (0.5 * size, 0.5 * o.size);
                    let mut p = resting(o.center.x, o.center.y, 0.0, size);
                    match draw.weighted(&[1.0; 4]) {
                        0 => p.x = o.center.x - oh.x - h.x,
                        1 => p.x = o.center.x + oh.x + h.x,
                        2 => p.y = o.center.y - oh.y - h.y,
                        _ => p.y = o.center.y + oh.y + h.y,
                    }
                    let along = if draw.chance(0.5) { 0 } else { 1 };
                    p[along] += draw.range(-1.0, 1.0) * 0.5 * o.size[along];
                    p
                }
                2 => {
                    let side = if draw.chance(0.5) { 1.0 } else { -1.0 };
                    resting(
                        draw.range(0.05, 0.75),
                        side * (0.3 - 0.5 * size.y),
                        0.0,
                        size,
                    )
                }
                _ => resting(draw.range(0.05, 0.75), draw.range(-0.25, 0.25), 0.0, size),
            }
        };
        let start = place(draw);
        let target = if draw.chance(0.1) { start } else { place(draw) };
        deliveries.push(Delivery {
            name: ((b'A' + j as u8) as char).to_string(),
            size,
            start,
            target,
            margin,
        });
    }
    // A blocked target: a delivery starts where another must go.
    if deliveries.len() > 1 && draw.chance(0.15) {
        let t = deliveries[0].target;
        let floor = t.z - 0.5 * deliveries[0].size.z;
        let s1 = deliveries[1].size;
        deliveries[1].start = resting(t.x + draw.range(-0.02, 0.02), t.y, floor, s1);
    }

    let dt = if draw.chance(0.8) { 0.5 } else { 0.4 };
    let mut scene = Scene {
        format: SCENE_FORMAT.to_owned(),
        name: format!("adversarial {seed}/{index}"),
        description: String::new(),
        workspace,
        end_effectors,
        deliveries,
        obstacles,
        planning: Planning {
            dt,
            steps: 1,
            alpha: [1.0, 0.0, 0.5, 3.0][draw.weighted(&[6.0, 1.5, 1.0, 1.5])],
        },
    };
    if snap {
        snap_scene(&mut scene);
    }
    scene.planning.steps = horizon(draw, &scene);
    scene
}

/// A horizon near what the moves need (some cases too short on purpose), from distances alone
/// so that it does not depend on the bounds under test.
fn horizon(draw: &mut Draw, scene: &Scene) -> u64 {
    let step = scene.end_effectors[0].max_speed * scene.planning.dt;
    let steps_for = |d: DVec3| (d.abs() / step).max_element().ceil();
    let moves: f64 = scene
        .deliveries
        .iter()
        .map(|d| {
            if d.start == d.target {
                0.0
            } else {
                steps_for(d.target - d.start) + 4.0
            }
        })
        .sum();
    let first = scene
        .deliveries
        .first()
        .map_or(0.0, |d| steps_for(d.start - scene.end_effectors[0].start));
    let estimate = moves + first;
    let cap = if scene.end_effectors.len() > 1 {
        MAX_STEPS_SEVERAL
    } else {
        MAX_STEPS_ONE
    };
    (estimate + draw.range(-4.0, 6.0)).round().clamp(3.0, cap) as u64
}

/// The longest horizon drawn with one gripper, and with several: long enough for the moves,
/// short enough for the plain model to finish within the harness's time limit.
const MAX_STEPS_ONE: f64 = 24.0;
/// See [`MAX_STEPS_ONE`].
const MAX_STEPS_SEVERAL: f64 = 18.0;

/// Every coordinate and size of the scene on the [`SNAP_M`] grid (sizes at least one cell).
fn snap_scene(scene: &mut Scene) {
    let snap = |v: DVec3| (v / SNAP_M).round() * SNAP_M;
    let size = |v: DVec3| snap(v).max(DVec3::splat(SNAP_M));
    for e in &mut scene.end_effectors {
        e.size = size(e.size);
        e.start = snap(e.start);
    }
    for d in &mut scene.deliveries {
        d.size = size(d.size);
        // Sizes of an odd number of centimetres put a resting box's centre on half a cell.
        d.start = snap(d.start - 0.5 * d.size) + 0.5 * d.size;
        d.target = snap(d.target - 0.5 * d.size) + 0.5 * d.size;
        d.margin = snap(d.margin);
    }
    for o in &mut scene.obstacles {
        o.size = size(o.size);
        o.center = snap(o.center - 0.5 * o.size) + 0.5 * o.size;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_are_valid_deterministic_and_varied() {
        let cases: Vec<Case> = (0..200).filter_map(|i| adversarial_case(7, i)).collect();
        assert!(
            cases.len() >= 195,
            "only {} valid cases of 200",
            cases.len()
        );
        assert_eq!(adversarial_case(7, 3), adversarial_case(7, 3));
        assert_ne!(adversarial_case(7, 3), adversarial_case(7, 4));
        let count = |f: &dyn Fn(&Case) -> bool| cases.iter().filter(|c| f(c)).count();
        // Every feature the harness promises shows up.
        assert!(count(&|c| c.scene.end_effectors.len() == 2) > 20);
        assert!(count(&|c| c.scene.end_effectors.len() == 3) > 5);
        assert!(count(&|c| c.scene.deliveries.iter().any(Delivery::is_on_target)) > 5);
        assert!(count(&|c| c.scene.obstacles.iter().any(|o| o.name.starts_with("post"))) > 20);
        assert!(
            count(&|c| c
                .scene
                .obstacles
                .iter()
                .any(|o| o.name.starts_with("shelf")))
                > 10
        );
        assert!(
            count(&|c| c
                .scene
                .obstacles
                .iter()
                .any(|o| o.name.starts_with("ceiling")))
                > 10
        );
        assert!(count(&|c| c.scene.planning.alpha != 1.0) > 20);
        assert!(count(&|c| c.model == Model::Baseline) > 20);
        assert!(count(&|c| c.model == Model::HardSoft) > 20);
        assert!(count(&|c| c.lexicographic) > 10);
        // Boxes face to face: a delivery touching an obstacle exactly.
        let touching = count(&|c| {
            c.scene.deliveries.iter().any(|d| {
                c.scene
                    .obstacles
                    .iter()
                    .any(|o| d.start_box().penetration_depth(&o.aabb()).abs() < 1e-9)
            })
        });
        assert!(
            touching > 10,
            "{touching} cases with a delivery touching an obstacle"
        );
    }

    #[test]
    fn the_judge_tells_agreement_from_disagreement() {
        let scene = crate::presets::preset("one-delivery")
            .and_then(Result::ok)
            .expect("preset");
        let plain =
            crate::solve(&scene, &SolveRequest::plain(Model::Hard), &mut |_| {}).expect("solves");
        assert_eq!(judge(&plain, &plain, 1e-4), Verdict::Agree);
        let mut later = plain.clone();
        later.completion_step = later.completion_step.map(|c| c + 1);
        assert!(judge(&later, &plain, 1e-4).is_disagreement());
        let mut worse = plain.clone();
        worse.objective = worse.objective.map(|o| o * (1.0 + 1e-3));
        assert!(judge(&worse, &plain, 1e-4).is_disagreement());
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
