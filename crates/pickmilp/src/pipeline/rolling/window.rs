//! One window of a large table: the scene it is (a few deliveries, everything else at rest as
//! obstacles, the grippers where they are), a plan of it joined onto the plan so far, and a
//! plan of it spliced into a whole plan in place of the steps it replaces.
//!
//! A window starts and ends at a *boundary*: a step at which no gripper holds a delivery, so
//! that every delivery rests at its start or on its target (the large-table planner uses no
//! buffer zone) and the world is what a scene can describe. The window's plan is a plan of the
//! window's own model; what joins it to the rest (the grippers' empty moves to where the rest
//! of the plan picks up) is built here, and the whole plan goes through the verifier before it
//! is anything.

use glam::DVec3;

use crate::plan::{Action, EndEffectorState, PlanStep};
use crate::scene::{Delivery, Obstacle, Planning, Scene, DEFAULT_MAX_GRASPS};
use crate::start::lift::{highest_top, TRAVEL_CLEARANCE_M};

/// Slack of the "both ends in one region" test of an empty move (m): points this close to a
/// face count as beyond it. The verifier, which checks every segment exactly, has the last word.
const REGION_SLACK_M: f64 = 1e-9;

/// How close (m) a window leaves a gripper to where the old plan had it for the old plan's way
/// on to be kept: a solver's rounding, far below the verifier's tolerance.
const SAME_SPOT_M: f64 = 1e-7;

/// How near (m, along x and along y) a resting delivery must be to where a window picks, places
/// or starts a gripper to be an obstacle of the window's scene from the start: that is where
/// grippers and loads come down to the table. The others are left out of the window's model
/// (which keeps it small), and the joined plan is checked against all of them
/// ([`crate::verify::collisions`]); one that is hit joins the window's obstacles and the
/// window is planned again. The fewer obstacles, the straighter the windows' constructive
/// plans: on a table of 30 (boxes 5 cm apart) 8 cm gave a first plan 16 % further from the
/// bound than 5 cm does (0.637 against 0.550).
const NEAR_M: f64 = 0.05;

/// The deliveries resting as at `state`, outside `window`, within [`NEAR_M`] of a start or a
/// target of the window's deliveries or of a gripper.
pub(super) fn near(scene: &Scene, state: &PlanStep, window: &[usize]) -> Vec<usize> {
    let spots: Vec<DVec3> = window
        .iter()
        .flat_map(|&j| [state.deliveries[j], scene.deliveries[j].target])
        .chain(state.end_effectors.iter().map(|e| e.position))
        .collect();
    (0..scene.deliveries.len())
        .filter(|j| !window.contains(j))
        .filter(|&j| {
            let p = state.deliveries[j];
            spots
                .iter()
                .any(|s| (s.x - p.x).abs() <= NEAR_M && (s.y - p.y).abs() <= NEAR_M)
        })
        .collect()
}

/// The scene of the window that starts at `state` and moves `window` (indices into `scene`'s
/// deliveries) within `steps` steps: the grippers start where `state` has them, the deliveries
/// of `keep` are obstacles where they rest (the others are left out), and there is no buffer
/// zone.
pub(super) fn window_scene(
    scene: &Scene,
    state: &PlanStep,
    (window, keep): (&[usize], &[usize]),
    steps: usize,
) -> Scene {
    let mut end_effectors = scene.end_effectors.clone();
    for (ee, s) in end_effectors.iter_mut().zip(&state.end_effectors) {
        ee.start = s.position;
    }
    let deliveries: Vec<Delivery> = window
        .iter()
        .map(|&j| Delivery {
            start: state.deliveries[j],
            ..scene.deliveries[j].clone()
        })
        .collect();
    let mut obstacles = scene.obstacles.clone();
    obstacles.extend(
        keep.iter()
            .copied()
            .filter(|j| !window.contains(j))
            .map(|j| Obstacle {
                name: format!("{} (at rest)", scene.deliveries[j].name),
                center: state.deliveries[j],
                size: scene.deliveries[j].size,
            }),
    );
    Scene {
        name: format!("{}: a window of {} deliveries", scene.name, window.len()),
        description: String::new(),
        end_effectors,
        deliveries,
        obstacles,
        buffers: Vec::new(),
        planning: Planning {
            steps: steps as u64,
            max_grasps: DEFAULT_MAX_GRASPS,
            ..scene.planning
        },
        ..scene.clone()
    }
}

/// The whole scene's state at step `t` with the window's plan at its step `local` laid over
/// `base` (the state the window started from): the grippers and the window's deliveries from
/// the window, everything else from `base`.
fn overlay(base: &PlanStep, window: &[usize], local: &PlanStep, t: usize) -> PlanStep {
    let mut step = base.clone();
    step.t = t;
    step.end_effectors.clone_from(&local.end_effectors);
    for (k, &j) in window.iter().enumerate() {
        step.deliveries[j] = local.deliveries[k];
    }
    step
}

/// Appends the window's plan (`local`, its steps 0..=completion, step 0 being the last state of
/// `steps`) to `steps`. The last state keeps its own actions (a place there is the previous
/// window's).
pub(super) fn append(steps: &mut Vec<PlanStep>, window: &[usize], local: &[PlanStep]) {
    let Some(base) = steps.last().cloned() else {
        return;
    };
    for s in local.iter().skip(1) {
        let t = base.t + s.t;
        steps.push(overlay(&base, window, s, t));
    }
}

/// The window's plan `local` as states of the whole scene, from `state` on (`state` first).
pub(super) fn joined(state: &PlanStep, window: &[usize], local: &[PlanStep]) -> Vec<PlanStep> {
    let mut steps = vec![state.clone()];
    append(&mut steps, window, local);
    steps
}

/// The whole plan's states `steps` (from a boundary on) as states of a window's scene that
/// moves `window`: its deliveries only, t from 0, and step 0 a start (every gripper moving).
pub(super) fn local_states(window: &[usize], steps: &[PlanStep]) -> Vec<PlanStep> {
    steps
        .iter()
        .enumerate()
        .map(|(t, s)| {
            let mut local = PlanStep {
                t,
                end_effectors: s.end_effectors.clone(),
                deliveries: window.iter().map(|&j| s.deliveries[j]).collect(),
            };
            if t == 0 {
                for e in &mut local.end_effectors {
                    e.action = Action::Move;
                    e.delivery = None;
                }
            }
            local
        })
        .collect()
}

/// Whether no gripper holds a delivery at `step`: a boundary a window may start or end at.
pub(super) fn is_boundary(step: &PlanStep) -> bool {
    step.end_effectors.iter().all(|e| !e.action.is_grasping())
}

/// The boundaries of a plan up to its completion at which a window may start or end: step 0,
/// and each step at which a delivery is placed while no gripper holds one.
pub(super) fn boundaries(steps: &[PlanStep], completion: usize) -> Vec<usize> {
    let mut out = vec![0];
    out.extend(
        (1..=completion.min(steps.len().saturating_sub(1))).filter(|&t| {
            is_boundary(&steps[t]) && steps[t].end_effectors.iter().any(|e| e.action.is_release())
        }),
    );
    out
}

/// The deliveries picked between the steps `from` and `to`, in the order of their first pick.
pub(super) fn picked_between(
    scene: &Scene,
    steps: &[PlanStep],
    from: usize,
    to: usize,
) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for step in &steps[from + 1..=to] {
        for e in &step.end_effectors {
            if e.action != Action::Pick {
                continue;
            }
            let Some(j) = e
                .delivery
                .as_deref()
                .and_then(|name| scene.deliveries.iter().position(|d| d.name == name))
            else {
                continue;
            };
            if !out.contains(&j) {
                out.push(j);
            }
        }
    }
    out
}

/// A plan with the steps `from..=to` (both boundaries) replaced by the window's plan `local`
/// (steps 0..=completion of the window's scene, which started at `steps[from]` and moves
/// `window`). Every gripper then travels empty from where the window left it to where the old
/// plan next picks (or stays, when it picks no more), and the rest of the old plan follows,
/// shifted by as many steps as that takes (a gripper the window left where the old plan had
/// it keeps the old plan's way): the result is `None` when an empty move cannot be built, and
/// must still pass the verifier.
pub(super) fn splice(
    scene: &Scene,
    steps: &[PlanStep],
    (from, to): (usize, usize),
    window: &[usize],
    local: &[PlanStep],
) -> Option<Vec<PlanStep>> {
    let last_local = local.last()?;
    let mut out: Vec<PlanStep> = steps[..=from].to_vec();
    append(&mut out, window, local);
    let end = from + last_local.t;
    let rest = &steps[to..];
    // Each gripper's next pick after `to`, and the empty move there from where the window left it.
    let mut moves: Vec<(Option<usize>, Vec<DVec3>)> = Vec::new();
    for i in 0..scene.end_effectors.len() {
        let here = last_local.end_effectors[i].position;
        let next_pick = rest
            .iter()
            .position(|s| s.end_effectors[i].action == Action::Pick)
            .map(|k| to + k);
        let path = match next_pick {
            // Where the old plan had it: its own way on to the pick.
            Some(p) if here.distance(steps[to].end_effectors[i].position) <= SAME_SPOT_M => steps
                [to..=p]
                .iter()
                .map(|s| s.end_effectors[i].position)
                .collect(),
            Some(p) => empty_move(
                scene,
                &steps[to],
                i,
                here,
                steps[p].end_effectors[i].position,
            )?,
            None => vec![here],
        };
        moves.push((next_pick, path));
    }
    // The old plan's steps from `to` on run `shift` steps later (earlier when negative).
    let mut shift = end as isize - to as isize;
    for (next_pick, path) in &moves {
        if let Some(p) = next_pick {
            shift = shift.max((end + path.len() - 1) as isize - *p as isize);
        }
    }
    let resume = (to as isize + shift) as usize;
    let last_old = steps.len() - 1;
    let total = (last_old as isize + shift) as usize;
    for t in end + 1..=total {
        let old_t = (t as isize - shift).max(to as isize) as usize;
        let mut step = steps[old_t].clone();
        step.t = t;
        if t < resume {
            step.deliveries.clone_from(&steps[to].deliveries);
        }
        for (i, (next_pick, path)) in moves.iter().enumerate() {
            let resumed = next_pick.is_some_and(|p| t >= (p as isize + shift) as usize);
            if !resumed {
                step.end_effectors[i] = EndEffectorState {
                    position: path[(t - end).min(path.len() - 1)],
                    action: Action::Move,
                    delivery: None,
                };
            }
        }
        out.push(step);
    }
    Some(out)
}

/// The positions of gripper `i` moving empty from `from` to `to` at top speed while the world
/// rests as at `state` (positions 0..=k, `from` first, `to` last): straight when every step
/// keeps both its ends in one region of every obstacle and every resting delivery (the model's
/// rule for a move, Eqs. 18–23), else up above everything, across and down; `None` when
/// neither can be built.
pub(super) fn empty_move(
    scene: &Scene,
    state: &PlanStep,
    i: usize,
    from: DVec3,
    to: DVec3,
) -> Option<Vec<DVec3>> {
    let straight = line(scene, i, from, to);
    if keeps_regions(scene, state, i, &straight) {
        return Some(straight);
    }
    let ee = &scene.end_effectors[i];
    let ceiling = scene.workspace.max.z - ee.half_size().z;
    let top = highest_top(scene, &state.deliveries, None);
    let up = (top + TRAVEL_CLEARANCE_M + ee.half_size().z)
        .max(from.z)
        .max(to.z);
    if up > ceiling {
        return None;
    }
    let mut path = line(scene, i, from, from.with_z(up));
    for (a, b) in [(from.with_z(up), to.with_z(up)), (to.with_z(up), to)] {
        path.extend(line(scene, i, a, b).into_iter().skip(1));
    }
    keeps_regions(scene, state, i, &path).then_some(path)
}

/// The straight move of gripper `i` from `a` to `b` at top speed, in whole steps.
fn line(scene: &Scene, i: usize, a: DVec3, b: DVec3) -> Vec<DVec3> {
    let ee = &scene.end_effectors[i];
    let k = crate::analysis::bounds::chebyshev_steps(a, b, ee.max_speed, scene.planning.dt);
    (0..=k)
        .map(|s| {
            if s == k {
                b
            } else {
                a + (b - a) * (s as f64 / k as f64)
            }
        })
        .collect()
}

/// Whether every pair of consecutive positions of gripper `i` lies in one region of every
/// obstacle and of every delivery resting as at `state`: beyond one face of the box grown by
/// the gripper's half size.
fn keeps_regions(scene: &Scene, state: &PlanStep, i: usize, path: &[DVec3]) -> bool {
    let half = scene.end_effectors[i].half_size();
    let boxes = scene
        .obstacles
        .iter()
        .map(|o| (o.center, 0.5 * o.size))
        .chain(
            state
                .deliveries
                .iter()
                .zip(&scene.deliveries)
                .map(|(p, d)| (*p, d.half_size())),
        );
    let boxes: Vec<(DVec3, DVec3)> = boxes.collect();
    path.windows(2).all(|pair| {
        boxes.iter().all(|&(center, size)| {
            let reach = size + half - DVec3::splat(REGION_SLACK_M);
            (0..3).any(|a| {
                pair.iter().all(|p| p[a] <= center[a] - reach[a])
                    || pair.iter().all(|p| p[a] >= center[a] + reach[a])
            })
        })
    })
}
