//! Why the solver found no plan, when the checks before the solve ([`crate::why::explain`]) found
//! nothing: the model is solved again with one family of rows removed at a time. A family
//! whose removal makes the model feasible is what rules every plan out; the answer names it
//! with its equation numbers, and the boxes it concerns.

use crate::milp::{Group, Milp};
use crate::scene::Scene;
use crate::solver::{MilpSolver, SolveOptions, SolveStatus};
use crate::why::explain::{ObjectRef, Reason, ReasonKind};

/// Longest time one relaxed solve may take (s): a diagnosis must stay cheap.
pub const MAX_RELAXED_SOLVE_SECS: f64 = 10.0;

/// A family of rows that can be relaxed together.
#[derive(Clone, Copy, Debug)]
pub struct Family {
    /// In words.
    pub name: &'static str,
    /// Its rows' groups.
    pub groups: &'static [Group],
}

/// The families tried, in order.
pub const FAMILIES: [Family; 2] = [
    Family {
        name: "collision avoidance with the obstacles",
        groups: &[
            Group::EeObsRegion18,
            Group::DlvObsRegion20,
            Group::EeObsPath22,
            Group::DlvObsPath24,
            Group::DlvObsLink31,
        ],
    },
    Family {
        name: "collision avoidance between the moving boxes",
        groups: &[
            Group::EeDlvRegion19,
            Group::DlvDlvRegion21,
            Group::EeDlvPath23,
            Group::DlvDlvPath25,
            Group::DlvDlvLink32,
            Group::EeEeRegion,
            Group::EeEePath,
        ],
    },
];

fn labels(groups: &[Group]) -> String {
    groups
        .iter()
        .map(|g| g.label())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The reason for an infeasible `milp` of `scene` over `steps` steps, found by relaxing each
/// of [`FAMILIES`] in turn with `backend`.
pub fn diagnose(
    scene: &Scene,
    milp: &Milp,
    steps: usize,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
) -> Reason {
    // `options.time_limit_secs` is what is left of the user's budget: the relaxed solves share
    // it, each at most MAX_RELAXED_SOLVE_SECS.
    let started = web_time::Instant::now();
    let budget = options.time_limit_secs.unwrap_or(f64::INFINITY);
    let mut undecided = Vec::new();
    for family in FAMILIES {
        let present = milp.rows.iter().any(|r| family.groups.contains(&r.group));
        if !present {
            continue;
        }
        let left = budget - started.elapsed().as_secs_f64();
        if left <= 0.0 {
            undecided.push(family.name);
            continue;
        }
        let relaxed_options = SolveOptions {
            time_limit_secs: Some(left.min(MAX_RELAXED_SOLVE_SECS)),
            mip_start: None,
            ..options.clone()
        };
        let mut relaxed = milp.clone();
        relaxed.rows.retain(|r| !family.groups.contains(&r.group));
        let status = backend
            .solve(&relaxed, &relaxed_options, &mut |_| {})
            .map(|s| s.status)
            .unwrap_or(SolveStatus::Error);
        match status {
            SolveStatus::Optimal | SolveStatus::Feasible => {
                let objects = if family.groups.contains(&Group::EeObsRegion18) {
                    (0..scene.obstacles.len())
                        .map(ObjectRef::Obstacle)
                        .collect()
                } else {
                    (0..scene.deliveries.len())
                        .map(ObjectRef::Delivery)
                        .collect()
                };
                return Reason {
                    kind: ReasonKind::SolverProved {
                        groups: family.groups.iter().map(|g| g.label().to_owned()).collect(),
                    },
                    message: format!(
                        "the solver proved that no plan exists in {steps} steps, and without the rows of {} ({}) there would be one: {} rules out every plan this horizon allows; give it more steps, or move what is in the way",
                        family.name,
                        labels(family.groups),
                        family.name
                    ),
                    objects,
                };
            }
            SolveStatus::Infeasible => {}
            _ => undecided.push(family.name),
        }
    }
    let tried: Vec<&str> = FAMILIES.iter().map(|f| f.name).collect();
    Reason {
        kind: ReasonKind::SolverProved { groups: vec![] },
        message: if undecided.is_empty() {
            format!(
                "the solver proved that no plan exists in {steps} steps; dropping {} does not help, so the grasp, carry and target rules with the speed limits and the horizon rule it out: give it more steps",
                tried.join(" or ")
            )
        } else {
            format!(
                "the solver proved that no plan exists in {steps} steps; which rows rule it out could not be told in the time left ({:.1} s; {} undecided)",
                started.elapsed().as_secs_f64(),
                undecided.join(", ")
            )
        },
        objects: vec![],
    }
}
