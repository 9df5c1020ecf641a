//! The least-cost assignment of rows to columns (the Hungarian method, with potentials), for
//! the large tables' completion bound: every delivery gets one predecessor (a gripper's start
//! or another delivery), each used at most once, at the least total leg cost. A tour is one
//! such assignment, so the least one bounds every tour; it is cheap (cubic in the deliveries)
//! where the orders themselves are far too many to enumerate.

/// The least total cost of a perfect assignment in the square matrix `cost` (row `i` to column
/// `col[i]`, each column once); `None` for an empty or non-square matrix, or when every perfect
/// assignment uses a forbidden entry (`None` in `cost`).
pub fn least_assignment(cost: &[Vec<Option<u64>>]) -> Option<u64> {
    let n = cost.len();
    if n == 0 || cost.iter().any(|r| r.len() != n) {
        return None;
    }
    // Forbidden entries weigh more than any assignment of allowed ones can.
    let largest = cost.iter().flatten().flatten().copied().max().unwrap_or(0);
    let forbidden = (largest as i128 + 1) * (n as i128 + 1);
    let c = |i: usize, j: usize| cost[i][j].map_or(forbidden, i128::from);
    // 1-based arrays of the textbook method: u, v the potentials, p[j] the row of column j.
    let (mut u, mut v) = (vec![0i128; n + 1], vec![0i128; n + 1]);
    let (mut p, mut way) = (vec![0usize; n + 1], vec![0usize; n + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![i128::MAX; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let (mut delta, mut j1) = (i128::MAX, 0);
            for j in 1..=n {
                if used[j] {
                    continue;
                }
                let reduced = c(i0 - 1, j - 1) - u[i0] - v[j];
                if reduced < minv[j] {
                    minv[j] = reduced;
                    way[j] = j0;
                }
                if minv[j] < delta {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let total: i128 = (1..=n).map(|j| c(p[j] - 1, j - 1)).sum();
    (total < forbidden).then_some(total as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every permutation's cost, the least of them: the check of small cases.
    fn by_enumeration(cost: &[Vec<Option<u64>>]) -> Option<u64> {
        let mut best: Option<u64> = None;
        let mut items: Vec<usize> = (0..cost.len()).collect();
        crate::analysis::schedule::permutations(&mut items, 0, &mut |perm| {
            let total: Option<u64> = perm.iter().enumerate().map(|(i, &j)| cost[i][j]).sum();
            if let Some(t) = total {
                best = Some(best.map_or(t, |b| b.min(t)));
            }
        });
        best
    }

    #[test]
    fn the_least_assignment_is_that_of_every_permutation() {
        let mut rng = crate::scene::instances::SplitMix64::new(3);
        for n in 1..=6 {
            for _ in 0..40 {
                let cost: Vec<Vec<Option<u64>>> = (0..n)
                    .map(|_| {
                        (0..n)
                            .map(|_| {
                                let r = rng.next_u64();
                                (!r.is_multiple_of(5)).then_some(r % 17)
                            })
                            .collect()
                    })
                    .collect();
                assert_eq!(least_assignment(&cost), by_enumeration(&cost), "{cost:?}");
            }
        }
        assert_eq!(least_assignment(&[]), None);
    }
}
