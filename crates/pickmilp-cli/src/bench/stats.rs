//! The statistics of the report: quantiles, means with 99 % confidence intervals, kernel
//! density estimates and the mean relative MIP gap over time.
//!
//! Student's t comes from statrs. The kernel density estimate stays here: a Gaussian kernel
//! with Silverman's rule of thumb is a few lines, and statrs' own (`kde`) brings nalgebra and a
//! k-d tree into the CLI's build for them.

use statrs::distribution::{ContinuousCDF, StudentsT};

/// The q-quantile (0..=1) with linear interpolation between order statistics; `None` when empty.
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(v[lo] + (v[hi] - v[lo]) * (pos - lo as f64))
}

/// Median.
pub fn median(values: &[f64]) -> Option<f64> {
    quantile(values, 0.5)
}

/// Mean; `None` when empty.
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// Sample standard deviation; 0 for fewer than two values.
pub fn std_dev(values: &[f64]) -> f64 {
    let Some(m) = mean(values) else { return 0.0 };
    if values.len() < 2 {
        return 0.0;
    }
    (values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (values.len() - 1) as f64).sqrt()
}

/// The two-sided 99 % quantile of Student's t with `dof` degrees of freedom (statrs' inverse
/// CDF at 0.995); infinite with none.
pub fn t_99(dof: usize) -> f64 {
    if dof == 0 {
        return f64::INFINITY;
    }
    StudentsT::new(0.0, 1.0, dof as f64).map_or(f64::INFINITY, |t| t.inverse_cdf(0.995))
}

/// Mean and the half width of its 99 % confidence interval.
pub fn mean_ci99(values: &[f64]) -> Option<(f64, f64)> {
    let m = mean(values)?;
    if values.len() < 2 {
        return Some((m, 0.0));
    }
    Some((
        m,
        t_99(values.len() - 1) * std_dev(values) / (values.len() as f64).sqrt(),
    ))
}

/// Gaussian kernel density estimate at `x`, with Silverman's rule-of-thumb bandwidth.
pub fn kde(values: &[f64], xs: &[f64]) -> Vec<f64> {
    let n = values.len() as f64;
    if values.is_empty() {
        return vec![0.0; xs.len()];
    }
    let iqr = quantile(values, 0.75).unwrap_or(0.0) - quantile(values, 0.25).unwrap_or(0.0);
    let spread = std_dev(values).min(if iqr > 0.0 { iqr / 1.34 } else { f64::INFINITY });
    let h = (0.9 * spread * n.powf(-0.2)).max(1e-3);
    let norm = 1.0 / (n * h * (2.0 * std::f64::consts::PI).sqrt());
    xs.iter()
        .map(|&x| {
            norm * values
                .iter()
                .map(|v| (-0.5 * ((x - v) / h).powi(2)).exp())
                .sum::<f64>()
        })
        .collect()
}

/// Relative gap of a primal and a dual bound, in [0, 1]; 1 without a primal bound.
pub fn relative_gap(primal: Option<f64>, dual: Option<f64>) -> f64 {
    match (primal, dual) {
        (Some(p), Some(d)) => ((p - d).abs() / p.abs().max(1e-9)).min(1.0),
        _ => 1.0,
    }
}

/// One solve's gap as a step function of time: the progress reports in time order, and the
/// final gap from the end of the solve on.
pub struct GapTrace {
    /// (seconds, relative gap) at each report.
    pub points: Vec<(f64, f64)>,
    /// When the solve ended.
    pub end_seconds: f64,
    /// The gap from then on (0 when optimal).
    pub final_gap: f64,
}

impl GapTrace {
    /// The gap at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        if t >= self.end_seconds {
            return self.final_gap;
        }
        self.points
            .iter()
            .take_while(|(s, _)| *s <= t)
            .last()
            .map_or(1.0, |&(_, g)| g)
    }
}

/// Mean gap and its 99 % half width at each time of `grid`.
pub fn mean_gap_curve(traces: &[GapTrace], grid: &[f64]) -> Vec<(f64, f64, f64)> {
    grid.iter()
        .map(|&t| {
            let values: Vec<f64> = traces.iter().map(|tr| tr.at(t)).collect();
            let (m, hw) = mean_ci99(&values).unwrap_or((1.0, 0.0));
            (t, m, hw)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_and_means() {
        let v = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(median(&v), Some(2.5));
        assert_eq!(quantile(&v, 0.25), Some(1.75));
        assert_eq!(mean(&v), Some(2.5));
        assert_eq!(median(&[]), None);
    }

    #[test]
    fn t_quantiles_are_close_to_the_table() {
        // Two-sided 99 % quantiles of the printed tables: 63.657 (1), 9.925 (2), 3.169 (10),
        // 3.106 (11), 2.845 (20), 2.750 (30).
        for (dof, table) in [(1, 63.657), (2, 9.925), (10, 3.169)] {
            assert!((t_99(dof) - table).abs() < 0.005, "{dof}: {}", t_99(dof));
        }
        assert_eq!(t_99(0), f64::INFINITY);
        assert!((t_99(11) - 3.106).abs() < 0.005, "{}", t_99(11));
        assert!((t_99(20) - 2.845).abs() < 0.005, "{}", t_99(20));
        assert!((t_99(30) - 2.750).abs() < 0.005, "{}", t_99(30));
    }

    #[test]
    fn kde_integrates_to_one() {
        let values = [1.0, 2.0, 2.5, 3.0, 7.0];
        let xs: Vec<f64> = (0..2000).map(|i| -5.0 + i as f64 * 0.01).collect();
        let area: f64 = kde(&values, &xs).iter().sum::<f64>() * 0.01;
        assert!((area - 1.0).abs() < 1e-3, "{area}");
    }

    #[test]
    fn gap_trace_is_a_step_function() {
        let tr = GapTrace {
            points: vec![(1.0, 0.5), (2.0, 0.1)],
            end_seconds: 3.0,
            final_gap: 0.0,
        };
        assert_eq!(
            (tr.at(0.5), tr.at(1.5), tr.at(2.5), tr.at(9.0)),
            (1.0, 0.5, 0.1, 0.0)
        );
    }
}
