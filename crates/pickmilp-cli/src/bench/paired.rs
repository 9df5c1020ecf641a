//! The paper's metrics on paired instances: each model against the Baseline on the same
//! instance, and each model's tightness (its LP relaxation's bound against its optimum).
//!
//! A ratio is taken per instance and then summarised, so that one hard instance does not weigh
//! more than an easy one: the median ratio with its 99 % bootstrap interval, and the two-sided
//! Wilcoxon signed-rank test of the log-ratios (`inference.rs`). Those use the instances both
//! sides solved to proven optimality. A solve stopped by its limit is censored data: it is
//! counted as such, never as its limit time; for the time to proof, where a censored time is
//! a lower bound, the report also says the interval that the median over *all* instances must
//! lie in, whatever the censored solves would have taken.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::inference::{median_ci99, signed_rank};
use super::rows::{label, ResultRow};
use super::stats::{mean, median};

/// One paired comparison: per-instance ratios of a quantity, model over Baseline, and the
/// pairs censored by a limit.
struct Ratios {
    /// Ratios on the instances both sides proved optimal.
    proven: Vec<f64>,
    /// Pairs whose model solve was stopped by its limit while the Baseline's was proven.
    censored_model: usize,
    /// Pairs whose Baseline solve was stopped while the model's was proven.
    censored_base: usize,
    /// Pairs where both were stopped.
    censored_both: usize,
    /// For the time to proof: the interval that holds the median ratio over every pair.
    all_median: Option<(f64, f64)>,
}

impl Ratios {
    /// The ratios of `quantity`, paired by instance. With `time_bounds`, the quantity is the
    /// time to proof, and a censored solve's recorded time is a lower bound on it.
    fn of(
        rows: &[&ResultRow],
        base: &[&ResultRow],
        quantity: impl Fn(&ResultRow) -> Option<f64>,
        time_bounds: bool,
    ) -> Ratios {
        let base_by_instance: BTreeMap<&str, &ResultRow> =
            base.iter().map(|r| (r.key.instance.as_str(), *r)).collect();
        let mut out = Ratios {
            proven: Vec::new(),
            censored_model: 0,
            censored_base: 0,
            censored_both: 0,
            all_median: None,
        };
        // Per pair, the interval its ratio lies in (for the time to proof).
        let mut intervals: Vec<(f64, f64)> = Vec::new();
        for r in rows {
            let Some(b) = base_by_instance.get(r.key.instance.as_str()) else {
                continue;
            };
            let known = (r.seconds > 0.0 && b.seconds > 0.0).then(|| r.seconds / b.seconds);
            let state = |x: &ResultRow| (x.is_optimal(), x.stopped_by_limit());
            match (state(r), state(b)) {
                ((true, _), (true, _)) => {
                    if let (Some(ours), Some(theirs)) = (quantity(r), quantity(b)) {
                        if ours > 0.0 && theirs > 0.0 {
                            out.proven.push(ours / theirs);
                            intervals.push((ours / theirs, ours / theirs));
                        }
                    }
                }
                // The model took at least its recorded time: the ratio is at least `known`.
                ((false, true), (true, _)) => {
                    out.censored_model += 1;
                    intervals.extend(known.map(|k| (k, f64::INFINITY)));
                }
                // The Baseline took at least its recorded time: the ratio is at most `known`.
                ((true, _), (false, true)) => {
                    out.censored_base += 1;
                    intervals.extend(known.map(|k| (0.0, k)));
                }
                ((false, true), (false, true)) => {
                    out.censored_both += 1;
                    intervals.push((0.0, f64::INFINITY));
                }
                // An unverified plan or a failed solve: neither a time nor a bound on one.
                _ => {}
            }
        }
        if time_bounds && out.censored() > 0 {
            let lower: Vec<f64> = intervals.iter().map(|i| i.0).collect();
            let upper: Vec<f64> = intervals.iter().map(|i| i.1).collect();
            out.all_median = middle(&lower).zip(middle(&upper));
        }
        out
    }

    /// Pairs with a censored side.
    fn censored(&self) -> usize {
        self.censored_model + self.censored_base + self.censored_both
    }

    /// The median ratio of the proven pairs with its 99 % bootstrap interval, as changes in
    /// percent.
    fn median_cell(&self) -> String {
        let Some(med) = median(&self.proven) else {
            return "– (no pair both proven)".into();
        };
        match median_ci99(&self.proven) {
            Some((lo, hi)) => format!("{} [{}, {}]", pct(med), pct(lo), pct(hi)),
            None => pct(med),
        }
    }

    /// The Wilcoxon signed-rank test's two-sided p-value on the proven pairs' log-ratios.
    fn test_cell(&self) -> String {
        let logs: Vec<f64> = self.proven.iter().map(|r| r.ln()).collect();
        signed_rank(&logs).map_or("–".into(), |t| format_p(t.p_two_sided))
    }

    /// The censored pairs: model / Baseline / both stopped by the limit.
    fn censored_cell(&self) -> String {
        format!(
            "{} / {} / {}",
            self.censored_model, self.censored_base, self.censored_both
        )
    }
}

/// A ratio as a change in percent.
fn pct(ratio: f64) -> String {
    if ratio.is_infinite() {
        "unbounded".into()
    } else {
        // Rounded first, so that a change of -0.3 % reads "+0 %", not "-0 %".
        let change = (100.0 * (ratio - 1.0)).round() + 0.0;
        format!("{change:+.0} %")
    }
}

/// A p-value with two significant digits.
fn format_p(p: f64) -> String {
    if p >= 0.01 {
        format!("{p:.2}")
    } else {
        format!("{p:.1e}")
    }
}

/// The median of values that may be infinite (the middle one, or the mean of the two middle
/// ones, infinite if either is); `None` when empty.
fn middle(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ if v[n / 2].is_infinite() => Some(f64::INFINITY),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

/// The root gap of a solve: how far below its optimum its LP relaxation's bound lies,
/// relative to the optimum (only for proven optima).
pub fn root_gap(row: &ResultRow) -> Option<f64> {
    let (optimum, bound) = (row.objective?, row.root_lp_bound?);
    (row.is_optimal() && optimum.abs() > 0.0).then(|| (optimum - bound) / optimum.abs())
}

/// The paired comparisons against the Baseline of the same variant (`base_of`), for every
/// model in `labs`; then the tightness table of every model.
pub fn write_paired(
    md: &mut String,
    labs: &[(String, String)],
    per_label: &BTreeMap<String, Vec<&ResultRow>>,
) {
    let Some(fixed_base) = per_label.get("baseline") else {
        return;
    };
    let base_of = |v: &str| per_label.get(&label("baseline", v)).unwrap_or(fixed_base);
    let _ = writeln!(md, "\nPaired against the Baseline of the same variant: per instance the model's value over the Baseline's, on the instances both solved to proven optimality (the median change with its 99 % bootstrap interval, and the two-sided Wilcoxon signed-rank test of the log-ratios). Solves stopped by the limit are censored, counted in the last column (model / Baseline / both), never taken at their limit time; for the time to proof the row below says the interval the median over every instance lies in whatever the censored solves would have taken. Pairs with an unverified plan are left out.\n");
    let _ = writeln!(
        md,
        "| model | quantity | median change [99 % CI] | Wilcoxon p | pairs proven | censored |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    type Quantity = fn(&ResultRow) -> Option<f64>;
    let quantities: [(&str, Quantity); 5] = [
        ("time to proof", |r| Some(r.seconds)),
        ("time to its final plan", |r| r.last_plan_seconds),
        ("LP iterations", |r| r.lp_iterations.map(|x| x as f64)),
        ("nodes", |r| r.nodes.map(|x| x as f64)),
        // Plans found at the root (0 nodes) have no ratio: counted as 1 node.
        ("nodes to its final plan", |r| {
            r.last_plan_nodes.map(|n| n.max(1) as f64)
        }),
    ];
    for (m, v) in labs.iter().filter(|(m, _)| m != "baseline") {
        let rows = &per_label[&label(m, v)];
        let base = base_of(v);
        for (k, (name, quantity)) in quantities.iter().enumerate() {
            // A quantity the run did not record (an older run's rows): no row at all.
            if rows.iter().chain(base).all(|r| quantity(r).is_none()) {
                continue;
            }
            let ratios = Ratios::of(rows, base, quantity, k == 0);
            let _ = writeln!(
                md,
                "| {} | {name} | {} | {} | {} | {} |",
                label(m, v),
                ratios.median_cell(),
                ratios.test_cell(),
                ratios.proven.len(),
                ratios.censored_cell(),
            );
            if let Some((lo, hi)) = ratios.all_median {
                let _ = writeln!(
                    md,
                    "| {} | time to proof, every instance | between {} and {} | – | {} | {} |",
                    label(m, v),
                    pct(lo),
                    pct(hi),
                    ratios.proven.len() + ratios.censored(),
                    ratios.censored_cell(),
                );
            }
        }
    }
    let with_bound: Vec<&(String, String)> = labs
        .iter()
        .filter(|(m, v)| {
            per_label[&label(m, v)]
                .iter()
                .any(|r| r.root_lp_bound.is_some())
        })
        .collect();
    if with_bound.is_empty() {
        return;
    }
    let _ = writeln!(md, "\nTightness of each model as built: its LP relaxation's bound (no cut, no presolve) against the proven optimum; the root gap is (optimum − bound) / optimum:\n");
    let _ = writeln!(md, "| model | LP bound mean | optimum mean (proven) | root gap median | root gap mean | nodes median (proven) |");
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (m, v) in with_bound {
        let rows = &per_label[&label(m, v)];
        let bounds: Vec<f64> = rows.iter().filter_map(|r| r.root_lp_bound).collect();
        let optima: Vec<f64> = rows
            .iter()
            .filter(|r| r.is_optimal())
            .filter_map(|r| r.objective)
            .collect();
        let gaps: Vec<f64> = rows.iter().filter_map(|r| root_gap(r)).collect();
        let nodes: Vec<f64> = rows
            .iter()
            .filter(|r| r.is_optimal())
            .filter_map(|r| r.nodes.map(|n| n as f64))
            .collect();
        let f = |x: Option<f64>, digits: usize| x.map_or("–".into(), |x| format!("{x:.digits$}"));
        let p = |x: Option<f64>| x.map_or("–".into(), |x| format!("{:.1} %", 100.0 * x));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            label(m, v),
            f(mean(&bounds), 4),
            f(mean(&optima), 4),
            p(median(&gaps)),
            p(mean(&gaps)),
            f(median(&nodes), 0),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::rows::Key;

    fn row(instance: &str, model: &str, seconds: f64, optimal: bool) -> ResultRow {
        ResultRow {
            key: Key {
                instance: instance.into(),
                steps: 30,
                model: model.into(),
                variant: "fixed".into(),
                solver: "highs".into(),
            },
            deliveries: 2,
            status: if optimal { "optimal" } else { "feasible" }.into(),
            seconds,
            first_plan_seconds: None,
            last_plan_seconds: Some(seconds / 2.0),
            last_plan_nodes: Some(3),
            binaries: 0,
            binaries_presolved: None,
            constraints: 0,
            constraints_presolved: None,
            nodes: Some(10),
            lp_iterations: Some(100),
            mip_gap: None,
            root_lp_bound: Some(0.4),
            objective: Some(0.5),
            j_time: None,
            j_dist: None,
            j_route: None,
            completion_step: None,
            verified: true,
            threads: 1,
            time_limit: 60.0,
        }
    }

    #[test]
    fn ratios_pair_by_instance_and_skip_unproven_solves() {
        let base_rows = [
            row("a", "baseline", 10.0, true),
            row("b", "baseline", 10.0, true),
            row("c", "baseline", 10.0, false),
        ];
        let hard_rows = [
            row("b", "hard", 5.0, true),
            row("a", "hard", 20.0, true),
            row("c", "hard", 1.0, true),
        ];
        let base: Vec<&ResultRow> = base_rows.iter().collect();
        let hard: Vec<&ResultRow> = hard_rows.iter().collect();
        let ratios = Ratios::of(&hard, &base, |r| Some(r.seconds), true);
        // a: 2.0, b: 0.5; c is unproven on the Baseline's side: censored, not a ratio.
        let mut got = ratios.proven.clone();
        got.sort_by(f64::total_cmp);
        assert_eq!(got, vec![0.5, 2.0]);
        assert_eq!(ratios.censored_cell(), "0 / 1 / 0");
        // Their median is 1.25: +25 %.
        assert!(
            ratios.median_cell().starts_with("+25 %"),
            "{}",
            ratios.median_cell()
        );
        // c's ratio is at most 1 / 10 (the Baseline took at least 10 s): the three ratios
        // are 0.5, 2.0 and one in [0, 0.1], whose median is 0.5 whatever c's is.
        assert_eq!(ratios.all_median, Some((0.5, 0.5)));
        assert_eq!(root_gap(hard[0]), Some((0.5 - 0.4) / 0.5));
        assert_eq!(root_gap(base[2]), None);
        // Had Hard been the one stopped on c (at 30 s, against 10 s), its ratio would be at
        // least 3: the median lies in [2.0, 2.0] for {0.5, 2.0, [3, ∞)}; with a fourth pair
        // where both stopped, in [1.25, ∞).
        let mut base_rows = base_rows;
        base_rows[2] = row("c", "baseline", 10.0, true);
        let mut hard_rows = hard_rows;
        hard_rows[2] = row("c", "hard", 30.0, false);
        let (base, hard): (Vec<&ResultRow>, Vec<&ResultRow>) =
            (base_rows.iter().collect(), hard_rows.iter().collect());
        let ratios = Ratios::of(&hard, &base, |r| Some(r.seconds), true);
        assert_eq!(ratios.censored_cell(), "1 / 0 / 0");
        assert_eq!(ratios.all_median, Some((2.0, 2.0)));
        let (both_b, both_h) = (
            row("d", "baseline", 60.0, false),
            row("d", "hard", 60.0, false),
        );
        let base: Vec<&ResultRow> = base.into_iter().chain([&both_b]).collect();
        let hard: Vec<&ResultRow> = hard.into_iter().chain([&both_h]).collect();
        let ratios = Ratios::of(&hard, &base, |r| Some(r.seconds), true);
        assert_eq!(ratios.censored_cell(), "1 / 0 / 1");
        assert_eq!(ratios.all_median, Some((1.25, f64::INFINITY)));
        // Without time bounds (another quantity) no interval is claimed.
        assert_eq!(
            Ratios::of(&hard, &base, |r| r.nodes.map(|n| n as f64), false).all_median,
            None
        );
    }
}
