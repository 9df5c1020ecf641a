//! The paper's metrics on paired instances: each model against the Baseline on the same
//! instance, and each model's tightness (its LP relaxation's bound against its optimum).
//!
//! A ratio is taken per instance and then summarised (median, and the geometric mean with its
//! 99 % confidence interval from Student's t on the logarithms), so that one hard instance
//! does not weigh more than an easy one; only instances that both sides solved to proven
//! optimality count, since a solve stopped by the limit has no time to find or prove anything.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::rows::{label, ResultRow};
use super::stats::{mean, mean_ci99, median};

/// One paired comparison: per-instance ratios of a quantity, model over Baseline.
struct Ratios(Vec<f64>);

impl Ratios {
    /// The ratios of `quantity` on instances both sides solved to proven optimality.
    fn of(
        rows: &[&ResultRow],
        base: &[&ResultRow],
        quantity: impl Fn(&ResultRow) -> Option<f64>,
    ) -> Ratios {
        let base_by_instance: BTreeMap<&str, &ResultRow> = base
            .iter()
            .filter(|r| r.is_optimal())
            .map(|r| (r.key.instance.as_str(), *r))
            .collect();
        Ratios(
            rows.iter()
                .filter(|r| r.is_optimal())
                .filter_map(|r| {
                    let b = base_by_instance.get(r.key.instance.as_str())?;
                    let (ours, theirs) = (quantity(r)?, quantity(b)?);
                    (ours > 0.0 && theirs > 0.0).then_some(ours / theirs)
                })
                .collect(),
        )
    }

    /// "median ×, geometric mean × [99 % CI], n": as a change in percent.
    fn cell(&self) -> String {
        let Some(med) = median(&self.0) else {
            return "– (no pair both optimal)".into();
        };
        let logs: Vec<f64> = self.0.iter().map(|r| r.ln()).collect();
        let pct = |ratio: f64| format!("{:+.0} %", 100.0 * (ratio - 1.0));
        match mean_ci99(&logs) {
            Some((m, half)) if self.0.len() >= 2 => format!(
                "{} (geo. mean {} [{}, {}], n = {})",
                pct(med),
                pct(m.exp()),
                pct((m - half).exp()),
                pct((m + half).exp()),
                self.0.len()
            ),
            _ => format!("{} (n = {})", pct(med), self.0.len()),
        }
    }
}

/// The root gap of a solve: how far below its optimum its LP relaxation's bound lies,
/// relative to the optimum (only for proven optima).
fn root_gap(row: &ResultRow) -> Option<f64> {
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
    let _ = writeln!(md, "\nPaired against the Baseline of the same variant, on the instances both solved to proven optimality (per-instance ratio: the median, and the geometric mean with its 99 % confidence interval):\n");
    let _ = writeln!(
        md,
        "| model | time to proof | time to its final plan | LP iterations | nodes | nodes to its final plan |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (m, v) in labs.iter().filter(|(m, _)| m != "baseline") {
        let rows = &per_label[&label(m, v)];
        let base = base_of(v);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            label(m, v),
            Ratios::of(rows, base, |r| Some(r.seconds)).cell(),
            Ratios::of(rows, base, |r| r.last_plan_seconds).cell(),
            Ratios::of(rows, base, |r| r.lp_iterations.map(|x| x as f64)).cell(),
            Ratios::of(rows, base, |r| r.nodes.map(|x| x as f64)).cell(),
            // Plans found at the root (0 nodes) have no ratio: counted as 1 node.
            Ratios::of(rows, base, |r| r.last_plan_nodes.map(|n| n.max(1) as f64)).cell(),
        );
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
        let ratios = Ratios::of(&hard, &base, |r| Some(r.seconds));
        // a: 2.0, b: 0.5; c is unproven on the Baseline's side.
        let mut got = ratios.0.clone();
        got.sort_by(f64::total_cmp);
        assert_eq!(got, vec![0.5, 2.0]);
        // Their geometric mean is 1: no change.
        assert!(
            ratios.cell().contains("geo. mean +0 %"),
            "{}",
            ratios.cell()
        );
        assert_eq!(root_gap(hard[0]), Some((0.5 - 0.4) / 0.5));
        assert_eq!(root_gap(base[2]), None);
    }
}
