//! The big-M constants of a model as built, read off its rows: for each equation group, how
//! large its M values are and how large the columns' bounds say they must be.
//!
//! A big-M row switches a constraint on and off with one binary: `d + M·z ≤ b + M` holds
//! `d ≤ b` when `z = 1` and must say nothing when `z = 0`, which it does only if `b + M` is at
//! least the largest value `d` can take. So M must exceed that largest value less `b`; a
//! larger M is valid but gives a weaker LP relaxation (the fractional `z` a relaxation picks
//! switches the row off for less). This is what a class on big-M formulations looks for, and
//! it is read from the rows themselves, so it is true of the model the solver gets (with the
//! fast mode's bounds when they are on).
//!
//! A row counts as a big-M row when it is an inequality with exactly one binary column and
//! continuous ones only besides, every one bounded and at least one a position, velocity or
//! speed (a row of logic columns in [0, 1], as the path rows' auxiliaries, is logic, not a
//! big-M); the binary's coefficient is its M, and the bounds of the continuous columns give
//! what it must exceed.

use super::{ColumnKind, Group, Milp, Sense};

/// The big-M rows of one group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BigMGroup {
    /// The group.
    pub group: Group,
    /// How many of its rows are big-M rows.
    pub rows: usize,
    /// The smallest M (the binary's coefficient, in the row's unit: metres for positions).
    pub m_min: f64,
    /// The largest M.
    pub m_max: f64,
    /// The largest of what the rows' M must exceed, by the columns' bounds.
    pub needed_max: f64,
    /// The most any row's M exceeds what it needs (0: every M as small as the bounds allow).
    pub excess_max: f64,
    /// Rows whose M is below what the bounds alone need (their switched-off state still cuts
    /// some values within the bounds: valid only through other rows).
    pub below_needed: usize,
}

/// The families of the geometric columns: the grippers' positions and velocities (4), their
/// speeds (27) and the deliveries' positions (introduced with Eq. 10).
const GEOMETRIC_GROUPS: [Group; 3] = [Group::Dynamics4, Group::Speed27, Group::CarryOffset10];

/// Below this (in the row's unit) an M and what it needs are the same.
const SAME_M_TOLERANCE: f64 = 1e-9;

/// One big-M row: its M and what it must exceed.
fn row_big_m(milp: &Milp, row: &super::Row) -> Option<(f64, f64)> {
    if row.sense == Sense::Eq {
        return None;
    }
    let mut binary = None;
    let (mut lo, mut hi) = (0.0, 0.0);
    let mut geometric = false;
    for &(col, coef) in &row.terms {
        let column = &milp.columns[col];
        match column.kind {
            ColumnKind::Binary => {
                if binary.replace(coef).is_some() {
                    return None;
                }
            }
            ColumnKind::Continuous => {
                if !column.lower.is_finite() || !column.upper.is_finite() {
                    return None;
                }
                geometric |= GEOMETRIC_GROUPS.contains(&column.group);
                let (a, b) = (coef * column.lower, coef * column.upper);
                lo += a.min(b);
                hi += a.max(b);
            }
        }
    }
    let c = binary?;
    if !geometric {
        return None;
    }
    // The active state's right-hand side, then what the switched-off state must allow.
    let needed = match row.sense {
        Sense::Le => hi - (row.rhs - c.max(0.0)),
        Sense::Ge => (row.rhs - c.min(0.0)) - lo,
        Sense::Eq => return None,
    };
    Some((c.abs(), needed))
}

impl Milp {
    /// The big-M rows of each group that has some, in [`Group::ALL`] order.
    pub fn big_m_groups(&self) -> Vec<BigMGroup> {
        let mut groups: std::collections::BTreeMap<Group, BigMGroup> = Default::default();
        for row in &self.rows {
            let Some((m, needed)) = row_big_m(self, row) else {
                continue;
            };
            let g = groups.entry(row.group).or_insert(BigMGroup {
                group: row.group,
                rows: 0,
                m_min: f64::INFINITY,
                m_max: 0.0,
                needed_max: f64::NEG_INFINITY,
                excess_max: 0.0,
                below_needed: 0,
            });
            g.rows += 1;
            g.m_min = g.m_min.min(m);
            g.m_max = g.m_max.max(m);
            g.needed_max = g.needed_max.max(needed);
            g.excess_max = g.excess_max.max(m - needed);
            if m < needed - SAME_M_TOLERANCE {
                g.below_needed += 1;
            }
        }
        groups.into_values().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x in [0, 2]: `x + M z ≤ 1 + M` (z = 1 holds x ≤ 1, z = 0 needs M ≥ 1) and
    /// `x + M'·(1 − z) ≥ 1.5` (z = 1 holds x ≥ 1.5, z = 0 needs M' ≥ 1.5).
    fn milp(m: f64, m_ge: f64) -> Milp {
        let mut milp = Milp::default();
        let x = milp.add_column(
            "x".into(),
            0.0,
            2.0,
            ColumnKind::Continuous,
            Group::Dynamics4,
        );
        let z = milp.add_column(
            "z".into(),
            0.0,
            1.0,
            ColumnKind::Binary,
            Group::EeObsRegion18,
        );
        milp.add_row(
            "le".into(),
            Group::EeObsRegion18,
            vec![(x, 1.0), (z, m)],
            Sense::Le,
            1.0 + m,
        );
        // x + M'(1 − z) ≥ 1.5  ⇔  x − M' z ≥ 1.5 − M'.
        milp.add_row(
            "ge".into(),
            Group::EeDlvRegion19,
            vec![(x, 1.0), (z, -m_ge)],
            Sense::Ge,
            1.5 - m_ge,
        );
        // Not big-M rows: an equality, and a row of binaries only.
        milp.add_row(
            "eq".into(),
            Group::Pick7,
            vec![(x, 1.0), (z, 1.0)],
            Sense::Eq,
            1.0,
        );
        milp.add_row("bin".into(), Group::Pick7, vec![(z, 1.0)], Sense::Le, 1.0);
        milp
    }

    #[test]
    fn each_rows_m_and_what_the_bounds_need_of_it() {
        let groups = milp(1.0, 1.5).big_m_groups();
        assert_eq!(groups.len(), 2);
        let le = groups[0];
        assert_eq!((le.group, le.rows), (Group::EeObsRegion18, 1));
        assert_eq!((le.m_min, le.m_max), (1.0, 1.0));
        // x ≤ 1 when on; off it must allow x = 2: M ≥ 1.
        assert!((le.needed_max - 1.0).abs() < 1e-12);
        assert_eq!(le.below_needed, 0);
        let ge = groups[1];
        // x ≥ 1.5 when on; off it must allow x = 0: M' ≥ 1.5.
        assert_eq!(ge.group, Group::EeDlvRegion19);
        assert!((ge.needed_max - 1.5).abs() < 1e-12);
        assert!(ge.excess_max.abs() < 1e-12);
    }

    #[test]
    fn a_loose_m_shows_its_excess_and_a_short_one_is_counted() {
        let groups = milp(3.0, 1.0).big_m_groups();
        assert!((groups[0].excess_max - 2.0).abs() < 1e-12, "{groups:?}");
        assert_eq!(groups[0].below_needed, 0);
        assert_eq!(groups[1].below_needed, 1, "M' = 1 < 1.5 cuts x in [0, 0.5)");
    }
}
