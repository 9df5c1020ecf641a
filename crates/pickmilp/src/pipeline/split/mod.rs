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
//! that ends last ([`bound::lower_bound`]). Each part starts from its gripper's fastest plan
//! alone where one fits (checked against the part's rows), so a part whose J_dist row is within
//! its gap closes at its root rather than searching for a plan. With an incumbent, the last part is given as cutoff the
//! bound it would need for the schedule to be pruned ([`bound::prune_target`]): a part with no plan
//! below it, or whose plan lands at or above it, shows that bound without being solved to its
//! optimum, and settles the schedule without a join. The parts' plans are joined
//! and, where the grippers meet, mended ([`join`]); every joined plan is a solution of the whole
//! restricted model, so one of the schedule.

use crate::analysis::schedule::Schedule;
use crate::formulation::{Formulation, PairKind};
use crate::milp::{Group, Milp};
use crate::scene::Scene;
use crate::solver::{MilpSolver, SolveOptions, SolverError};

mod bound;
mod join;
mod part;
mod wait;

use bound::{lower_bound, prune_target, time_term, PartAnswer};
use part::{Clock, Ended, PartAsk, PartSolver};

pub(crate) use join::Mend;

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
    /// What gave the joined plan that ended the join, in order (empty when none came within
    /// the gap of the bound): the record of how the grippers' plans were mended.
    pub mends: Vec<Mend>,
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

impl Split {
    /// What a split that ended unproven tells: nothing but its counts.
    fn unproven(tally: Tally) -> Split {
        Split::ended(f64::NEG_INFINITY, tally)
    }

    /// A split that ended without a plan, every plan of the schedule costing at least
    /// `lower` (+∞: the schedule has none).
    fn ended(lower: f64, tally: Tally) -> Split {
        Split {
            lower,
            plan: None,
            mends: Vec::new(),
            counts: tally,
        }
    }
}

/// A schedule's model, what [`solve`] splits: the scene, its model, that model restricted to
/// the schedule (`milp`) and the schedule.
pub(crate) struct ScheduleModel<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its model.
    pub f: &'a Formulation,
    /// The model restricted to `schedule`.
    pub milp: &'a Milp,
    /// Who carries what, in order.
    pub schedule: &'a Schedule,
}

/// What is known of a schedule's plans before [`solve`]: none completes before `completion`,
/// gripper i's J_dist is at least `distance_lower[i]`, and only plans below `incumbent` count.
pub(crate) struct ScheduleBounds<'a> {
    /// A step no plan of the schedule completes before.
    pub completion: usize,
    /// Each gripper's least J_dist in the schedule.
    pub distance_lower: &'a [f64],
    /// The best plan's objective so far, if any.
    pub incumbent: Option<f64>,
}

/// Solves `model.milp` one gripper at a time; `None` when it cannot be split, a bound of −∞
/// when a part did not end proven (the caller then solves it whole). Each gripper's parts start
/// from its fastest plan alone ([`gripper_plan`]).
pub(crate) fn solve(
    model: &ScheduleModel<'_>,
    known: &ScheduleBounds<'_>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
) -> Result<Option<Split>, SolverError> {
    let plans: Vec<Option<Vec<f64>>> = (0..model.f.vars.p_ee.len())
        .map(|i| gripper_plan(model, i))
        .collect();
    solve_from(model, known, backend, options, &plans)
}

/// [`solve`], gripper i's parts started from `plans[i]` where there is one.
fn solve_from(
    model: &ScheduleModel<'_>,
    known: &ScheduleBounds<'_>,
    backend: &dyn MilpSolver,
    options: &SolveOptions,
    plans: &[Option<Vec<f64>>],
) -> Result<Option<Split>, SolverError> {
    let ScheduleModel { f, milp, .. } = *model;
    let Some(parts) = column_parts(f, milp, model.schedule) else {
        return Ok(None);
    };
    let Some(time) = time_term(f, known.completion) else {
        return Ok(None);
    };
    let solver = PartSolver {
        f,
        backend,
        options,
        clock: Clock {
            options,
            started: web_time::Instant::now(),
        },
        time,
        distance_lower: known.distance_lower,
    };
    let mut run = Run {
        solver: &solver,
        model,
        parts: &parts,
        plans,
        tally: Tally::new(),
        // The gap the joined plan may leave, shared out as the parts are solved; where the
        // parts use more, the caller's check says so.
        budget: options.mip_rel_gap * (time + known.distance_lower.iter().sum::<f64>()),
    };
    let answers = match run.each_part(known)? {
        Parts::Solved(answers) => answers,
        Parts::Ended(lower) => return Ok(Some(Split::ended(lower, run.tally))),
    };
    let Some(aligned) = run.solve_to_last_completion(answers)? else {
        return Ok(Some(Split::unproven(run.tally)));
    };
    let lower = lower_bound(f, &aligned, known.completion, known.distance_lower);
    // No need to join plans that cannot beat the incumbent.
    let beaten = known
        .incumbent
        .is_some_and(|b| lower >= b - options.mip_rel_gap * b.abs());
    let (plan, mends) = if beaten {
        (None, Vec::new())
    } else {
        run.join(&aligned, lower, known.incumbent)?
    };
    Ok(Some(Split {
        lower,
        plan,
        mends,
        counts: run.tally,
    }))
}

/// A join's answer: the plan (objective and column values), if any, and how it was mended.
type Joined = (Option<(f64, Vec<f64>)>, Vec<Mend>);

/// One split as it runs: the part solver, the schedule's model and its columns' parts, the
/// counts so far and what is left of the gap.
struct Run<'a> {
    solver: &'a PartSolver<'a>,
    model: &'a ScheduleModel<'a>,
    parts: &'a [Part],
    /// Each gripper's plan alone ([`gripper_plan`]), where one was built.
    plans: &'a [Option<Vec<f64>>],
    tally: Tally,
    budget: f64,
}

/// How the first pass over the parts ended.
enum Parts {
    /// Every part proven, each gripper's answer at its index.
    Solved(Vec<PartAnswer>),
    /// The schedule settled without a plan: every plan of it costs at least this (+∞: it has
    /// none; −∞: a part did not end proven, nothing is known).
    Ended(f64),
}

/// The parts' answers once every part is solved to the step the last one completes.
struct Aligned {
    /// Each part's answer, at completions up to `last`.
    answers: Vec<PartAnswer>,
    /// The step the last part completes.
    last: usize,
    /// Which part that is.
    latest: usize,
    /// That part's bound from the first pass.
    latest_bound: f64,
}

impl Run<'_> {
    /// Each gripper's part from the schedule's earliest completion on: the busiest gripper
    /// first (its part is pinned and closes at its root, leaving nearly all of the gap to the
    /// ones with slack); the last part, with an incumbent, need only show that the schedule
    /// cannot beat it.
    fn each_part(&mut self, known: &ScheduleBounds<'_>) -> Result<Parts, SolverError> {
        let f = self.solver.f;
        let gap = self.solver.options.mip_rel_gap;
        let grippers = f.vars.p_ee.len();
        let schedule = self.model.schedule;
        let mut order: Vec<usize> = (0..grippers).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(schedule.get(i).map_or(0, Vec::len)));
        let mut answers: Vec<Option<PartAnswer>> = (0..grippers).map(|_| None).collect();
        for (k, &i) in order.iter().enumerate() {
            let prune = (k + 1 == grippers)
                .then(|| prune_target(f, &answers, known.completion, known.incumbent, gap))
                .flatten();
            let ask = PartAsk {
                milp: self.model.milp,
                parts: self.parts,
                gripper: i,
                not_before: known.completion,
                share: self.budget / (grippers - k) as f64,
                cutoff: prune.map(|p| p.cutoff),
                plan: self.plans[i].as_deref(),
            };
            let a = match self.solver.solve(&ask, &mut self.tally)? {
                Ended::Optimal(a) => a,
                // A relaxation without a plan: the schedule has none.
                Ended::Infeasible => return Ok(Parts::Ended(f64::INFINITY)),
                Ended::CutOff => {
                    let later = time_term(f, known.completion + 1).map_or(f64::INFINITY, |time| {
                        time + known.distance_lower.iter().sum::<f64>()
                    });
                    let lower = prune.map_or(f64::NEG_INFINITY, |p| p.lower).min(later);
                    return Ok(Parts::Ended(lower));
                }
                Ended::Unproven => return Ok(Parts::Ended(f64::NEG_INFINITY)),
            };
            if prune.is_some_and(|p| a.objective >= p.cutoff) {
                // A plan at or above the cutoff only says that none lies below it (its bound is
                // capped there): the schedule is settled by the bounds, and its plans, no better
                // than that one's, are not worth joining or mending (two grippers, four
                // deliveries: a part solved again from that plan's later completion and mended,
                // 3 s, for a schedule the cutoff had already pruned).
                let lower = settled_lower(f, &answers, &a, known);
                return Ok(Parts::Ended(lower));
            }
            self.budget -= a.objective - a.bound;
            answers[i] = Some(a);
        }
        Ok(Parts::Solved(answers.into_iter().flatten().collect()))
    }
}

/// Gripper `i`'s fastest plan of its order alone, the other grippers still at their starts, as
/// column values of the schedule's model ([`crate::start::fastest`]): the start of its parts.
fn gripper_plan(model: &ScheduleModel<'_>, i: usize) -> Option<Vec<f64>> {
    let ScheduleModel {
        scene, f, schedule, ..
    } = *model;
    let order = schedule.get(i)?;
    let mut plan =
        crate::start::fastest::fastest_for(scene, f, i, std::slice::from_ref(order), f.steps)?;
    crate::plan::pad_to(&mut plan, f.steps);
    crate::formulation::unchecked_assignment(scene, f, &plan)
}

/// What every plan of the schedule costs at least when the last part (`last`) ended at or
/// above its cutoff, the others' answers in `answers`: the parts' bounds β_i at the schedule's
/// earliest completion T, Σ_i β_i − (k − 1) J_time(T) (the module doc), or J_time(T + 1) plus
/// the distance bounds for the plans completing later.
fn settled_lower(
    f: &Formulation,
    answers: &[Option<PartAnswer>],
    last: &PartAnswer,
    known: &ScheduleBounds<'_>,
) -> f64 {
    let later = time_term(f, known.completion + 1).map_or(f64::INFINITY, |time| {
        time + known.distance_lower.iter().sum::<f64>()
    });
    let at_completion = time_term(f, known.completion).map_or(f64::INFINITY, |time| {
        let others = answers.iter().flatten();
        let k = others.clone().count() as f64;
        others.map(|a| a.bound).sum::<f64>() + last.bound - k * time
    });
    at_completion.min(later)
}

impl Run<'_> {
    /// The parts that complete before the last one solved again from its step; `None` when
    /// that bounds nothing (a part that never counts itself complete, or one not proven from
    /// there).
    fn solve_to_last_completion(
        &mut self,
        mut answers: Vec<PartAnswer>,
    ) -> Result<Option<Aligned>, SolverError> {
        let f = self.solver.f;
        let Some(last) = answers.iter().map(|a| a.completion).max() else {
            return Ok(None);
        };
        if last >= f.vars.complete.len() {
            return Ok(None);
        }
        // The part that ends last: no plan of it completes earlier where its bound says so.
        let latest = answers
            .iter()
            .position(|a| a.completion == last)
            .unwrap_or(0);
        let latest_bound = answers[latest].bound;
        for i in 0..answers.len() {
            if answers[i].completion < last {
                self.budget += answers[i].objective - answers[i].bound;
                let ask = PartAsk {
                    milp: self.model.milp,
                    parts: self.parts,
                    gripper: i,
                    not_before: last,
                    share: self.budget,
                    cutoff: None,
                    plan: self.plans[i].as_deref(),
                };
                let Ended::Optimal(a) = self.solver.solve(&ask, &mut self.tally)? else {
                    return Ok(None);
                };
                self.budget -= a.objective - a.bound;
                answers[i] = a;
            }
        }
        Ok(Some(Aligned {
            answers,
            last,
            latest,
            latest_bound,
        }))
    }

    /// The parts' plans joined ([`join`]); where they meet, a gripper's part solved again with
    /// the deliveries of the others that rest where they start (its plan then keeps clear of
    /// them), built when needed.
    fn join(
        &mut self,
        aligned: &Aligned,
        lower: f64,
        incumbent: Option<f64>,
    ) -> Result<Joined, SolverError> {
        let model = self.model;
        let ScheduleModel {
            scene,
            f,
            milp,
            schedule,
        } = *model;
        let (solver, plans) = (self.solver, self.plans);
        let (last, budget) = (aligned.last, self.budget);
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
            let ask = PartAsk {
                milp: model,
                parts: labels,
                gripper: i,
                not_before: last,
                share: budget,
                cutoff: None,
                plan: plans[i].as_deref(),
            };
            Ok(match solver.solve(&ask, tally)? {
                Ended::Optimal(a) => Some(a),
                _ => None,
            })
        };
        let limits = join::Limits {
            clock: &solver.clock,
            backend: solver.backend,
            incumbent,
            lower,
        };
        join::join(
            model,
            self.parts,
            &aligned.answers,
            &mut again,
            &limits,
            &mut self.tally,
        )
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
    use crate::solver::{HighsSolver, SolveStatus};

    /// The split's joined plan, asserted a plan of `milp` (the schedule's model) within `gap` of
    /// the split's bound.
    pub(super) fn proven_plan(milp: &Milp, split: &Split, gap: f64) {
        let (objective, values) = split.plan.as_ref().expect("a joined plan");
        assert!(milp
            .check(values, crate::start::MILP_CHECK_TOLERANCE)
            .is_empty());
        assert!(objective - split.lower <= gap * objective, "not proven");
    }

    #[test]
    fn a_part_with_slack_starts_from_its_grippers_fastest_plan_and_closes_at_its_root() {
        // The bench's `table-g2-d3-i001` at its completion bound, the schedule [[0], [1, 2]]:
        // the second gripper is pinned, the first has slack and one delivery. Its part's J_dist
        // row is within the gap of its optimum, and its fastest plan alone is a start that
        // HiGHS keeps: the schedule is proven by the split in a few nodes (without the start
        // its part searched 60–70 nodes for a plan, and again with the resting deliveries).
        let scene = crate::test_support::test_scene("table-g2-d3-i001");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion);
        let schedule = vec![vec![0], vec![1, 2]];
        let windows = bounds.schedule_windows(&schedule, cut.steps).expect("fits");
        let sb = bounds
            .schedule_lower_bounds(&scene, &schedule, cut.steps, true)
            .expect("bounds");
        // With its J_dist rows, as the decomposition builds it.
        let mut milp = crate::formulation::restricted(&cut, &windows);
        crate::pipeline::schedule_rows::add_distance_bounds(&cut, &sb.distance, &mut milp);
        let model = ScheduleModel {
            scene: &scene,
            f: &cut,
            milp: &milp,
            schedule: &schedule,
        };
        assert!(
            gripper_plan(&model, 0).is_some(),
            "the gripper with slack has a plan"
        );
        let known = ScheduleBounds {
            completion: sb.completion,
            distance_lower: &sb.distance,
            incumbent: None,
        };
        let options = SolveOptions::default();
        let split = solve(&model, &known, &HighsSolver, &options)
            .expect("solves")
            .expect("splits");
        proven_plan(&milp, &split, options.mip_rel_gap);
        assert!(
            split.counts.nodes.is_some_and(|n| n <= 6),
            "{:?}",
            split.counts
        );
    }

    #[test]
    fn a_last_part_at_its_cutoff_settles_the_schedule_without_a_join() {
        // The bench's table of two grippers and four deliveries (`table-g2-d4-i001`), the
        // schedule [[2, 0], [1, 3]] against the table's optimum: the last
        // part's plan lies at or above its cutoff, which says no plan of the schedule beats the
        // incumbent. The split settles the schedule on its two parts (each closes at its root):
        // no plan, a bound at the incumbent less the gap or above. It used to solve a part
        // again from that plan's later completion and mend the join: about a hundred nodes.
        let scene = crate::test_support::test_scene("table-g2-d4-i001");
        let request = crate::pipeline::SolveRequest::fast(crate::formulation::Model::Hard);
        let best = crate::pipeline::solve(&scene, &request, &mut |_| {}).expect("solves");
        assert_eq!(best.status, SolveStatus::Optimal);
        let incumbent = best.objective.expect("objective");
        let bounds = crate::analysis::bounds::step_bounds(&scene, true);
        // Cut where the fast mode cuts it, at its constructive start's completion, two steps
        // past the bound: every schedule has slack.
        let cut = crate::test_support::tightened_cut(&scene, bounds.completion + 2);
        let schedule = vec![vec![2, 0], vec![1, 3]];
        let windows = bounds.schedule_windows(&schedule, cut.steps).expect("fits");
        let milp = crate::formulation::restricted(&cut, &windows);
        let sb = bounds
            .schedule_lower_bounds(&scene, &schedule, cut.steps, true)
            .expect("bounds");
        assert!(
            sb.objective(scene.steps()) < incumbent,
            "not pruned by its bound alone"
        );
        let model = ScheduleModel {
            scene: &scene,
            f: &cut,
            milp: &milp,
            schedule: &schedule,
        };
        let known = ScheduleBounds {
            completion: sb.completion,
            distance_lower: &sb.distance,
            incumbent: Some(incumbent),
        };
        let options = SolveOptions::default();
        let split = solve(&model, &known, &HighsSolver, &options)
            .expect("solves")
            .expect("splits");
        assert!(split.plan.is_none());
        let gap = options.mip_rel_gap;
        assert!(
            split.lower >= incumbent - gap * incumbent,
            "{}",
            split.lower
        );
        assert!(
            split.counts.nodes.is_some_and(|n| n <= 4),
            "{:?}",
            split.counts
        );
    }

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
                let model = ScheduleModel {
                    scene: &scene,
                    f: &cut,
                    milp: &milp,
                    schedule,
                };
                let known = ScheduleBounds {
                    completion: sb.completion,
                    distance_lower: &sb.distance,
                    incumbent,
                };
                solve(&model, &known, &HighsSolver, &options)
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
