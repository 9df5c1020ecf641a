//! Inference on paired instances: the Wilcoxon signed-rank test and a bootstrap confidence
//! interval of the median, the two the paper's claims are judged by (`paired.rs`).
//!
//! Both are exact or seeded, so that a report regenerated from the same rows says the same: the
//! signed-rank test takes its p-value from the exact null distribution of the rank sum (ties
//! get their average rank, and the distribution is the one of those ranks), not from the
//! normal approximation; the bootstrap draws its resamples from SplitMix64 with a fixed seed.

use pickmilp::scene::instances::SplitMix64;

use super::stats::quantile;

/// The outcome of a two-sided Wilcoxon signed-rank test of "the differences are symmetric
/// about 0".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignedRank {
    /// Non-zero differences tested (zeros are dropped, as Wilcoxon's test does).
    pub n: usize,
    /// The sum of the ranks of the positive differences (R's `V`).
    pub w_plus: f64,
    /// The two-sided p-value from the exact null distribution.
    pub p_two_sided: f64,
}

/// Differences closer to zero than this are ties with zero (relative to the largest |d|):
/// log-ratios of counts or times equal up to rounding are no evidence either way.
const ZERO_RELATIVE: f64 = 1e-12;

/// The two-sided Wilcoxon signed-rank test of `diffs` (paired differences, here the
/// logarithms of per-instance ratios); `None` when no difference is non-zero.
pub fn signed_rank(diffs: &[f64]) -> Option<SignedRank> {
    let scale = diffs.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let mut nonzero: Vec<f64> = diffs
        .iter()
        .copied()
        .filter(|d| d.is_finite() && d.abs() > ZERO_RELATIVE * scale)
        .collect();
    if nonzero.is_empty() {
        return None;
    }
    nonzero.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    // Average ranks of tied |d|, doubled so that every rank is an integer.
    let n = nonzero.len();
    let mut doubled_ranks = vec![0usize; n];
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && (nonzero[j + 1].abs() - nonzero[i].abs()).abs() <= ZERO_RELATIVE * scale
        {
            j += 1;
        }
        // Ranks i+1 ..= j+1 average to (i + j + 2) / 2; doubled: i + j + 2.
        for r in &mut doubled_ranks[i..=j] {
            *r = i + j + 2;
        }
        i = j + 1;
    }
    let w_plus_doubled: usize = nonzero
        .iter()
        .zip(&doubled_ranks)
        .filter(|(d, _)| **d > 0.0)
        .map(|(_, r)| r)
        .sum();
    // Under the null each rank carries its sign with probability 1/2, independently:
    // the distribution of the doubled positive rank sum by dynamic programming.
    let total: usize = doubled_ranks.iter().sum();
    let mut probability = vec![0.0f64; total + 1];
    probability[0] = 1.0;
    let mut reach = 0;
    for &r in &doubled_ranks {
        for s in (0..=reach).rev() {
            let p = probability[s] * 0.5;
            probability[s] = p;
            probability[s + r] += p;
        }
        reach += r;
    }
    let at_most: f64 = probability[..=w_plus_doubled].iter().sum();
    let at_least: f64 = probability[w_plus_doubled..].iter().sum();
    Some(SignedRank {
        n,
        w_plus: w_plus_doubled as f64 / 2.0,
        p_two_sided: (2.0 * at_most.min(at_least)).min(1.0),
    })
}

/// Resamples of the bootstrap: enough that the 0.5 % and 99.5 % quantiles of the resampled
/// medians are stable to a few units in the last digit the report prints.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;

/// The bootstrap's seed: fixed, so that a report says the same each time it is written.
const BOOTSTRAP_SEED: u64 = 0x5EED_B007;

/// The percentile bootstrap's 99 % confidence interval of the median of `values`; `None`
/// for fewer than two values.
pub fn median_ci99(values: &[f64]) -> Option<(f64, f64)> {
    let n = values.len();
    if n < 2 {
        return None;
    }
    let mut rng = SplitMix64::new(BOOTSTRAP_SEED);
    let mut sample = vec![0.0; n];
    let medians: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            for s in &mut sample {
                // The high bits, reduced to an index; the bias of `% n` is below 2^-50.
                *s = values[((rng.next_u64() >> 11) % n as u64) as usize];
            }
            quantile(&sample, 0.5).unwrap_or(f64::NAN)
        })
        .collect();
    Some((quantile(&medians, 0.005)?, quantile(&medians, 0.995)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[expect(
        clippy::approx_constant,
        reason = "3.14 is a measurement of R's example, not π"
    )]
    fn the_signed_rank_test_matches_rs_wilcox_test() {
        // R's `wilcox.test(x, y, paired = TRUE)` example (Hollander & Wolfe): V = 40,
        // p-value = 0.03906 (exactly 20/512).
        let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let diffs: Vec<f64> = x.iter().zip(&y).map(|(a, b)| a - b).collect();
        let test = signed_rank(&diffs).expect("non-zero differences");
        assert_eq!(test.n, 9);
        assert_eq!(test.w_plus, 40.0);
        assert!((test.p_two_sided - 20.0 / 512.0).abs() < 1e-12, "{test:?}");
        // Symmetric: the other sign gives the same p-value.
        let negated: Vec<f64> = diffs.iter().map(|d| -d).collect();
        let other = signed_rank(&negated).expect("non-zero differences");
        assert_eq!(other.w_plus, 5.0);
        assert!((other.p_two_sided - test.p_two_sided).abs() < 1e-12);
    }

    #[test]
    fn ties_get_their_average_rank_and_zeros_are_dropped() {
        // |d| = 1, 1, 2 and a zero: ranks 1.5, 1.5, 3; positives 1.5 + 3.
        let test = signed_rank(&[1.0, -1.0, 2.0, 0.0]).expect("non-zero differences");
        assert_eq!(test.n, 3);
        assert_eq!(test.w_plus, 4.5);
        // Null: sums of {1.5, 1.5, 3} over the 8 sign patterns: 0, 1.5, 1.5, 3, 3, 4.5, 4.5, 6;
        // P(W+ >= 4.5) = 3/8, doubled.
        assert!((test.p_two_sided - 0.75).abs() < 1e-12, "{test:?}");
        assert_eq!(signed_rank(&[0.0, 0.0]), None);
    }

    #[test]
    fn all_positive_differences_are_significant_only_when_there_are_enough() {
        // Five positives: p = 2/32; ten: 2/1024.
        let five = signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0]).expect("non-zero differences");
        assert!((five.p_two_sided - 2.0 / 32.0).abs() < 1e-12);
        let ten: Vec<f64> = (1..=10).map(f64::from).collect();
        let ten = signed_rank(&ten).expect("non-zero differences");
        assert!((ten.p_two_sided - 2.0 / 1024.0).abs() < 1e-12);
    }

    #[test]
    fn the_bootstrap_interval_holds_the_median_and_is_seeded() {
        let values: Vec<f64> = (0..41).map(|i| f64::from(i) * 0.1).collect();
        let (lo, hi) = median_ci99(&values).expect("two values or more");
        assert!(lo < 2.0 && 2.0 < hi, "[{lo}, {hi}]");
        assert!(lo >= 0.0 && hi <= 4.0);
        assert_eq!(median_ci99(&values), Some((lo, hi)));
        assert_eq!(median_ci99(&[1.0]), None);
        // One value repeated: no spread.
        assert_eq!(median_ci99(&[3.0, 3.0, 3.0]), Some((3.0, 3.0)));
    }
}
