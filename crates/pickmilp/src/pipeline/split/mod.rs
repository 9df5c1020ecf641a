//! One schedule of several grippers solved one gripper at a time: each gripper's own part of
//! the restricted model, without the rows that tie it to the other grippers, then the parts
//! joined and checked against the whole.
//!
//! Why: a schedule fixes who carries what, so what couples the grippers is only that they keep
//! apart (their boxes and the deliveries the other one carries) and that J_time counts the
//! last of them. Branch and bound over both at once multiplies their search trees (two
//! grippers, three deliveries: 150–400 nodes a schedule), while alone the busy gripper's part
//! (pinned) closes at its root and the other's in 10–400 nodes. Where the parts' plans keep
//! apart, the joined plan is the schedule's optimum; where they meet, a gripper planned again
//! among the others' fixed plans mends it, and its plan is usually within the gap of the bound.
//!
//! Exact: each part is a relaxation. It keeps only rows whose columns (other than fixed ones)
//! are its gripper's or shared (the completion flags C_t, static deliveries), so every plan of
//! the schedule meets them; its objective is J_time plus that gripper's J_dist. With C_t
//! forced to 0 before a step T no plan of the schedule can complete before, the parts' dual
//! bounds β_i bound each plan completing at T from below by Σ_i β_i − (k − 1) J_time(T)
//! (J_time is counted once, J_dist_i once in each part). Plans completing later cost at least
//! J_time(T + 1) plus the schedule's distance bounds, earlier ones are ruled out by the part
//! that ends last ([`bound::lower_bound`]). With an incumbent, the last part is given as cutoff the
//! bound it would need for the schedule to be pruned ([`bound::prune_target`]): a part with no plan
//! below it shows that bound without being solved to its optimum. The parts' plans are joined
//! and, where the grippers meet, mended ([`join`]); every joined plan is a solution of the whole
//! restricted model, so one of the schedule.

use crate::analysis::schedule::Schedule;
use crate::formulation::{Formulation, PairKind};
use crate::milp::{Group, Milp};
use crate::scene::Scene;
use crate::solver::{MilpSolver, SolveOptions, SolveStatus, SolverError};

mod bound;
mod join;
mod wait;

use bound::{lower_bound, part_answer, prune_target, time_term, PartAnswer};

/// Which part of a split model a column belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Part {
    /// Not yet known (an auxiliary column: read from the rows it is in).
    Unknown,
    /// In every part: the completion flags, the objective's constant, static deliveries.
    Shared,
    /// One gripper's: its motion, its grasps, the deliveries it carries, its pairs.
    Gripper(usize),
    /// Ties two grippers: their pair, a delivery one carries against the other.
    Coupling,
}

impl Part {
    /// The part of a column that two others' columns share.
    fn join(self, other: Part) -> Part {
        match (self, other) {
            (Part::Shared, x) | (x, Part::Shared) => x,
            (a, b) if a == b => a,
            _ => Part::Coupling,
        }
    }
}

/// What solving a schedule one gripper at a time found.
#[derive(Clone, Debug)]
pub(crate) struct Split {
    /// Every plan of the schedule costs at least this.
    pub lower: f64,
    /// The joined plan (objective and column values), where one was found ([`join`]).
    pub plan: Option<(f64, Vec<f64>)>,
    /// The nodes and LP iterations of every solve.
    pub counts: Tally,
}

/// Whether a model can be split by grippers: several of them, no buffer zones (a delivery set
/// down may be picked by another) and no J_route (Hard+Soft: its costs sit on regions of a
/// gripper against the deliveries, the other gripper's too, and [`bound::lower_bound`] bounds a part's
/// cost by its J_dist alone).
pub(crate) fn applies(f: &Formulation) -> bool {
    f.vars.p_ee.len() > 1 && f.vars.set_down.iter().all(Vec::is_empty) && f.route_weight == 0.0
}

/// The part of every column of `milp` (the model of `f` restricted to `schedule`), `None` when
/// some column with a cost is left to no part.
fn column_parts(f: &Formulation, milp: &Milp, schedule: &Schedule) -> Option<Vec<Part>> {
    let v = &f.vars;
    let mut carrier: Vec<Option<usize>> = vec![None; v.p_dlv.len()];
    for (i, order) in schedule.iter().enumerate() {
        for &j in order {
            carrier[j] = Some(i);
        }
    }
    let owner = |j: usize| carrier[j].map_or(Part::Shared, Part::Gripper);
    let mut part = vec![Part::Unknown; milp.columns.len()];
    for i in 0..v.p_ee.len() {
        let motion = [&v.p_ee[i], &v.v_ee[i], &v.speed_slack[i]];
        for c in motion.into_iter().flatten().flatten() {
            part[*c] = Part::Gripper(i);
        }
        let grasps = [&v.grasp[i], &v.pick[i], &v.place[i], &v.carry[i]];
        for c in grasps.into_iter().flatten().flatten() {
            part[*c] = Part::Gripper(i);
        }
    }
    for j in 0..v.p_dlv.len() {
        for c in v.p_dlv[j].iter().flatten().chain(&v.at_target[j]) {
            part[*c] = owner(j);
        }
    }
    for &c in &v.complete {
        part[c] = Part::Shared;
    }
    // A delivery resting at step t (its position fixed) ties nothing at that step.
    let fixed = |c: usize| milp.columns[c].lower == milp.columns[c].upper;
    let side = |j: usize, t: usize| {
        if v.p_dlv[j][t].iter().all(|&c| fixed(c)) {
            Part::Shared
        } else {
            owner(j)
        }
    };
    for pair in &v.pairs {
        for (t, cols) in steps_of(&pair.z).into_iter().enumerate() {
            let p = match pair.kind {
                PairKind::EeObs => Part::Gripper(pair.a),
                PairKind::EeDlv => Part::Gripper(pair.a).join(side(pair.b, t)),
                PairKind::DlvObs => owner(pair.a),
                PairKind::DlvDlv => match side(pair.a, t).join(side(pair.b, t)) {
                    // Both at rest: the pair is its first delivery's.
                    Part::Shared => owner(pair.a),
                    p => p,
                },
                PairKind::EeEe => Part::Coupling,
            };
            for c in cols {
                part[c] = p;
            }
        }
    }
    for (c, col) in milp.columns.iter().enumerate() {
        if col.group == Group::Constant {
            part[c] = Part::Shared;
        }
    }
    propagate(milp, &mut part);
    // Every cost must be one part's, or J_time's (which `lower_bound` counts once).
    let flags: std::collections::HashSet<usize> = v.complete.iter().copied().collect();
    let counted = |c: usize| match part[c] {
        Part::Gripper(_) => true,
        Part::Shared => flags.contains(&c),
        Part::Unknown | Part::Coupling => false,
    };
    (0..part.len())
        .all(|c| milp.objective[c] == 0.0 || counted(c))
        .then_some(part)
}

/// The columns of `z[r][t]` step by step: each step's columns of every region.
fn steps_of(z: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let steps = z.iter().map(Vec::len).max().unwrap_or(0);
    (0..steps)
        .map(|t| z.iter().filter_map(|r| r.get(t).copied()).collect())
        .collect()
}

/// Gives each auxiliary column the part of the rows it is in (a row of one gripper's columns
/// makes its unknown columns that gripper's; a row that ties grippers makes them coupling),
/// until nothing changes; the columns left are coupling. Fixed columns tie nothing.
fn propagate(milp: &Milp, part: &mut [Part]) {
    let fixed = |c: usize| milp.columns[c].lower == milp.columns[c].upper;
    loop {
        let mut changed = false;
        for row in &milp.rows {
            let known = row
                .terms
                .iter()
                .filter(|&&(c, _)| !fixed(c) && part[c] != Part::Unknown)
                .fold(Part::Shared, |acc, &(c, _)| acc.join(part[c]));
            if known == Part::Shared {
                continue;
            }
            for &(c, _) in &row.terms {
                if part[c] == Part::Unknown && !fixed(c) {
                    part[c] = known;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    for p in part.iter_mut().filter(|p| **p == Part::Unknown) {
        *p = Part::Coupling;
    }
}

/// Gripper `i`'s part of `milp`: the rows whose unfixed columns are its own or shared, the
/// cost of its own and the shared columns only, and C_t = 0 for t < `not_before`.
fn part_model(f: &Formulation, milp: &Milp, parts: &[Part], i: usize, not_before: usize) -> Milp {
    let own = |c: usize| matches!(parts[c], Part::Shared) || parts[c] == Part::Gripper(i);
    let fixed = |c: usize| milp.columns[c].lower == milp.columns[c].upper;
    let mut out = milp.clone();
    out.rows
        .retain(|r| r.terms.iter().all(|&(c, _)| own(c) || fixed(c)));
    // Each cost in the one part it belongs to (a fixed column's too), so that the parts'
    // objectives add up to the whole's with J_time counted once per part.
    for (c, cost) in out.objective.iter_mut().enumerate() {
        if !own(c) {
            *cost = 0.0;
        }
    }
    for &c in &f.vars.complete[..not_before.min(f.vars.complete.len())] {
        out.columns[c].upper = out.columns[c].upper.min(0.0);
        out.columns[c].lower = out.columns[c].lower.min(0.0);
    }
    out
}

/// How a part's solve ended.
enum Ended {
    /// Proven optimal within its gap.
    Optimal(PartAnswer),
    /// No plan: neither has the schedule.
    Infeasible,
    /// No plan below the cutoff it was given: its bound is at least that.
    CutOff,
    /// Stopped first (the time limit, a cancel) or not proven.
    Unproven,
}

/// The least share of the gap a part is asked to close, as a fraction of the whole's gap per
/// gripper: a quarter of an even share.
const LEAST_SHARE: f64 = 4.0;

impl Split {
    /// What a split that ended unproven tells: nothing but its counts.
    fn unproven(tally: Tally) -> Split {
        Split {
            lower: f64::NEG_INFINITY,
            plan: None,
            counts: tally,
        }
    }

    /// A schedule without a plan.
    fn infeasible(tally: Tally) -> Split {
        Split {
            lower: f64::INFINITY,
            plan: None,
            counts: tally,
        }
    }
}

/// What solving one part needs beside the part: the model, the backend, the clock and the
/// schedule's J_time and distance bounds (for the share of the gap each part is asked to close).
struct PartSolver<'a> {
    f: &'a Formulation,
    backend: &'a dyn MilpSolver,
    options: &'a SolveOptions,
    clock: Clock<'a>,
    /// J_time at the schedule's earliest completion.
    time: f64,
    distance_lower: &'a [f64],
}

impl PartSolver<'_> {
    /// Gripper `i`'s part of `milp` (labelled by `parts`) with C_t = 0 before `not_before`,
    /// solved to close `share` of the objective (at least a [`LEAST_SHARE`] of an even share of
    /// the gap), below `cutoff` if given.
    fn solve(
        &self,
        (milp, parts): (&Milp, &[Part]),
        (i, not_before): (usize, usize),
        (share, cutoff): (f64, Option<f64>),
        tally: &mut Tally,
    ) -> Result<Ended, SolverError> {
        let Some(left) = self.clock.left() else {
            return Ok(Ended::Unproven);
        };
        let model = part_model(self.f, milp, parts, i, not_before);
        let estimate = self.time + self.distance_lower.get(i).copied().unwrap_or(0.0);
        // Never nothing: a part asked to close exactly may search long; where the parts leave
        // more than the whole's gap, the caller solves the schedule whole.
        let gap = self.options.mip_rel_gap;
        let least = gap / (LEAST_SHARE * self.f.vars.p_ee.len() as f64);
        let part_options = SolveOptions {
            mip_rel_gap: (share / estimate).clamp(least, gap),
            objective_cutoff: cutoff,
            ..left
        };
        let s = self.backend.solve(&model, &part_options, &mut |_| {})?;
        tally.add(&s);
        Ok(match s.status {
            SolveStatus::Infeasible if cutoff.is_some() => Ended::CutOff,
            SolveStatus::Infeasible => Ended::Infeasible,
            _ => part_answer(self.f, &model, s, part_options.mip_rel_gap)
                .map(|mut a| {
                    // At or above its cutoff a plan says only that none lies below it: HiGHS
                    // keeps such a plan but prunes by the cutoff, so its gap says nothing of
                    // the part's optimum there (microlp ignores the cutoff: its bound stands).
                    if let Some(c) = cutoff.filter(|&c| a.objective >= c) {
                        a.bound = a.bound.min(c);
                    }
                    a
                })
                .map_or(Ended::Unproven, Ended::Optimal),
        })
    }
}

/// Solves `milp` (the model of `f` restricted to `schedule`) one gripper at a time; `None` when
/// it cannot be split, a bound of −∞ when a part did not end proven (the caller then solves it
/// whole).
/// `completion` is a step no plan of the schedule completes before, `distance_lower` each
/// gripper's least J_dist in them.
pub(crate) fn solve(
    (scene, f, milp, schedule): (&Scene, &Formulation, &Milp, &Schedule),
    (completion, distance_lower, incumbent): (usize, &[f64], Option<f64>),
    backend: &dyn MilpSolver,
    options: &SolveOptions,
) -> Result<Option<Split>, SolverError> {
    let Some(parts) = column_parts(f, milp, schedule) else {
        return Ok(None);
    };
    let Some(time) = time_term(f, completion) else {
        return Ok(None);
    };
    let grippers = f.vars.p_ee.len();
    let solver = PartSolver {
        f,
        backend,
        options,
        clock: Clock {
            options,
            started: web_time::Instant::now(),
        },
        time,
        distance_lower,
    };
    let mut tally = Tally::new();
    // The gap the joined plan may leave, shared out as the parts are solved: the busiest
    // gripper first (its part is pinned and closes at its root, leaving nearly all of it to
    // the ones with slack). Where the parts use more, the caller's check says so.
    let mut budget = options.mip_rel_gap * (time + distance_lower.iter().sum::<f64>());
    let mut order: Vec<usize> = (0..grippers).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(schedule.get(i).map_or(0, Vec::len)));
    let mut answers: Vec<Option<PartAnswer>> = (0..grippers).map(|_| None).collect();
    for (k, &i) in order.iter().enumerate() {
        // The last part need only show that the schedule cannot beat the incumbent.
        let prune = (k + 1 == grippers)
            .then(|| prune_target(f, &answers, completion, incumbent, options.mip_rel_gap))
            .flatten();
        let share = budget / (grippers - k) as f64;
        let ended = solver.solve(
            (milp, &parts),
            (i, completion),
            (share, prune.map(|p| p.cutoff)),
            &mut tally,
        )?;
        let a = match ended {
            Ended::Optimal(a) => a,
            // A relaxation without a plan: the schedule has none.
            Ended::Infeasible => return Ok(Some(Split::infeasible(tally))),
            Ended::CutOff => {
                let later = time_term(f, completion + 1).map_or(f64::INFINITY, |time| {
                    time + distance_lower.iter().sum::<f64>()
                });
                let lower = prune.map_or(f64::NEG_INFINITY, |p| p.lower).min(later);
                return Ok(Some(Split {
                    lower,
                    plan: None,
                    counts: tally,
                }));
            }
            Ended::Unproven => return Ok(Some(Split::unproven(tally))),
        };
        budget -= a.objective - a.bound;
        answers[i] = Some(a);
    }
    let mut answers: Vec<PartAnswer> = answers.into_iter().flatten().collect();
    let last = answers
        .iter()
        .map(|a| a.completion)
        .max()
        .unwrap_or(completion);
    if last >= f.vars.complete.len() {
        // A part that never counts itself complete (its flags need not be 1): nothing to bound.
        return Ok(Some(Split::unproven(tally)));
    }
    // The part that ends last: no plan of it completes earlier where its bound says so.
    let latest = answers
        .iter()
        .position(|a| a.completion == last)
        .unwrap_or(0);
    let latest_bound = answers[latest].bound;
    for i in 0..grippers {
        if answers[i].completion < last {
            budget += answers[i].objective - answers[i].bound;
            let ended = solver.solve((milp, &parts), (i, last), (budget, None), &mut tally)?;
            let Ended::Optimal(a) = ended else {
                // From `last` on the part has no plan, or none proven: that bounds nothing.
                return Ok(Some(Split::unproven(tally)));
            };
            budget -= a.objective - a.bound;
            answers[i] = a;
        }
    }
    let lower = lower_bound(
        f,
        &answers,
        (completion, last),
        (latest, latest_bound),
        distance_lower,
    );
    // No need to join plans that cannot beat the incumbent.
    let beaten = incumbent.is_some_and(|b| lower >= b - options.mip_rel_gap * b.abs());
    let plan = if beaten {
        None
    } else {
        // Where the plans meet, a gripper's part solved again with the deliveries of the others
        // that rest where they start (its plan then keeps clear of them); built when needed.
        let mut rested: Option<(Milp, Option<Vec<Part>>)> = None;
        let mut again = |i: usize, tally: &mut Tally| {
            let (model, labels) = rested.get_or_insert_with(|| {
                let model = super::schedule_rows::with_resting_deliveries(scene, f, milp);
                let labels = column_parts(f, &model, schedule);
                (model, labels)
            });
            let Some(labels) = labels.as_deref() else {
                return Ok(None);
            };
            let ended = solver.solve((model, labels), (i, last), (budget, None), tally)?;
            Ok(match ended {
                Ended::Optimal(a) => Some(a),
                _ => None,
            })
        };
        let limits = join::Limits {
            clock: &solver.clock,
            backend,
            incumbent,
            lower,
        };
        join::join(
            (scene, f, schedule),
            (milp, &parts, &answers),
            &mut again,
            &limits,
            &mut tally,
        )?
    };
    Ok(Some(Split {
        lower,
        plan,
        counts: tally,
    }))
}

/// The time a split may take: each solve gets what is left of the caller's limit, without
/// cutoff or start (the parts are other models than the caller's).
struct Clock<'a> {
    options: &'a SolveOptions,
    started: web_time::Instant,
}

impl Clock<'_> {
    /// The options of the next solve; `None` when no time is left or the solve was cancelled.
    fn left(&self) -> Option<SolveOptions> {
        let elapsed = self.started.elapsed().as_secs_f64();
        let time_limit_secs = self.options.time_limit_secs.map(|l| l - elapsed);
        if self.options.is_cancelled() || time_limit_secs.is_some_and(|t| t <= 0.0) {
            return None;
        }
        Some(SolveOptions {
            time_limit_secs,
            objective_cutoff: None,
            mip_start: None,
            ..self.options.clone()
        })
    }
}

/// Branch-and-bound nodes and LP iterations summed over several solves (`None` once a backend
/// could not say).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tally {
    /// Nodes of every solve.
    pub nodes: Option<u64>,
    /// LP iterations of every solve.
    pub iterations: Option<u64>,
}

impl Tally {
    /// Nothing counted yet.
    pub fn new() -> Self {
        Tally {
            nodes: Some(0),
            iterations: Some(0),
        }
    }

    /// Adds one solve's counts.
    pub fn add(&mut self, s: &crate::solver::MilpSolution) {
        self.merge(Tally {
            nodes: s.stats.nodes,
            iterations: s.stats.lp_iterations,
        });
    }

    /// Adds another tally.
    pub fn merge(&mut self, other: Tally) {
        self.nodes = self.nodes.zip(other.nodes).map(|(a, b)| a + b);
        self.iterations = self.iterations.zip(other.iterations).map(|(a, b)| a + b);
    }
}

#[cfg(all(test, feature = "highs"))]
mod tests {
    use super::*;
    use crate::solver::HighsSolver;

    #[test]
    fn each_schedules_split_bound_holds_and_its_joined_plan_is_the_schedules() {
        // The bench's two-gripper instance g2-d2-i006 two steps past its completion bound: every
        // schedule has slack. For each, solved whole and one gripper at a time, without and with
        // incumbents: the split's bound is at most the whole's optimum, its plan is one of the
        // schedule's and within the gap of it, the split proves some schedule on its own, and an
        // incumbent below a schedule's optimum prunes some schedule through the last part's
        // cutoff.
        let scene = crate::test_support::bench_instance(2, 6, 20, 2);
        let held_chains = true;
        let bounds = crate::analysis::bounds::step_bounds(&scene, held_chains);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion + 2);
        assert!(applies(&cut));
        let (schedules, _) = bounds
            .schedules_that_fit(cut.steps, 100)
            .expect("schedules");
        let options = SolveOptions::default();
        let (mut proven, mut pruned) = (0, 0);
        for schedule in &schedules {
            let windows = bounds
                .schedule_windows(schedule, cut.steps)
                .expect("windows");
            let milp = crate::formulation::restricted(&cut, &windows);
            let sb = bounds
                .schedule_lower_bounds(&scene, schedule, cut.steps, held_chains)
                .expect("bound");
            let whole = crate::solver::solve_checked(&HighsSolver, &milp, &options, &mut |_| {})
                .expect("solves");
            let split_with = |incumbent: Option<f64>| {
                solve(
                    (&scene, &cut, &milp, schedule),
                    (sb.completion, &sb.distance, incumbent),
                    &HighsSolver,
                    &options,
                )
                .expect("solves")
                .expect("splits")
            };
            let Some(optimum) = whole
                .objective
                .filter(|_| whole.status == SolveStatus::Optimal)
            else {
                assert_eq!(whole.status, SolveStatus::Infeasible, "{schedule:?}");
                assert!(
                    split_with(None).plan.is_none(),
                    "{schedule:?}: a plan where none is"
                );
                continue;
            };
            // Without an incumbent; with ones the schedule cannot beat (within the gap of its
            // optimum, and below it: the last part's cutoff may prune the schedule); and with one
            // it beats by more than the gap (the cutoff must not prune it).
            let gap = options.mip_rel_gap;
            let incumbents = [
                None,
                Some(optimum * (1.0 + gap / 2.0)),
                Some(optimum * (1.0 - 100.0 * gap)),
                Some(optimum * (1.0 + 3.0 * gap)),
            ];
            for incumbent in incumbents {
                let split = split_with(incumbent);
                assert!(
                    split.lower <= optimum,
                    "{schedule:?}, incumbent {incumbent:?}: bound {} above the optimum {optimum}",
                    split.lower
                );
                if let Some(b) = incumbent.filter(|_| split.plan.is_none()) {
                    // A last part with no plan below its cutoff claims exactly this bound.
                    pruned += usize::from(split.lower == b - gap * b);
                }
                let Some((objective, values)) = &split.plan else {
                    continue;
                };
                assert!(milp
                    .check(values, crate::start::MILP_CHECK_TOLERANCE)
                    .is_empty());
                assert!((milp.objective_value(values) - objective).abs() <= 1e-12);
                assert!(*objective >= optimum * (1.0 - gap));
                proven += usize::from(objective - split.lower <= gap * objective);
            }
        }
        assert!(pruned > 0, "no schedule pruned by a cutoff");
        assert!(
            proven > 0,
            "no schedule of {} proven by its split",
            schedules.len()
        );
    }
}
