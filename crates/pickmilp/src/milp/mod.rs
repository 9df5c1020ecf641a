//! The solver-neutral MILP: columns with bounds and integrality, sparse rows tagged with the
//! equation group that made them, and a linear objective with a constant.
//!
//! It is ours rather than a modelling crate's because the product needs what those hide:
//! row and column counts per equation group (the teaching panel, the benchmark tables), the
//! big-M constants of each group and what they must exceed ([`big_m`]), LP/MPS export for any
//! solver, a row-by-row check of a candidate solution, and one model
//! fed to several backends.

use serde::{Deserialize, Serialize};

pub mod big_m;
pub mod export;

/// Which of the paper's models to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Eqs. (4)–(30): every collision pair has its own region binaries.
    Baseline,
    /// Eqs. (4)–(23), (26)–(29), (31)–(32): a delivery's regions follow its gripper's.
    #[default]
    Hard,
    /// Hard plus the route penalty J_route of Eq. (33).
    HardSoft,
}

impl Model {
    /// The name used on the command line and in plan files.
    pub fn name(self) -> &'static str {
        match self {
            Model::Baseline => "baseline",
            Model::Hard => "hard",
            Model::HardSoft => "hard-soft",
        }
    }

    /// Parses [`Model::name`].
    pub fn from_name(name: &str) -> Option<Model> {
        [Model::Baseline, Model::Hard, Model::HardSoft]
            .into_iter()
            .find(|m| m.name() == name)
    }
}

/// Which equation of the paper (or which of our additions) a row implements, and which
/// variable family a column belongs to. Numbers are the paper's equation numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Group {
    /// (4) gripper dynamics p_{t+1} = p_t + v_t Δt; columns p^ee, v^ee.
    Dynamics4,
    /// (5) a delivery is grasped by at most one gripper.
    OneGripperPerDelivery5,
    /// (6) a gripper grasps at most one delivery; columns θ^gsp.
    OneDeliveryPerGripper6,
    /// (7) pick state: first step of a grasp; columns θ^pck.
    Pick7,
    /// (8) place state: first step after a grasp; columns θ^plc.
    Place8,
    /// (9) carry state θ^cry = θ^gsp − θ^pck; columns θ^cry.
    Carry9,
    /// (10) carried delivery hangs at b^on below its gripper; columns p^dlv.
    CarryOffset10,
    /// (11) at the pick step the gripper is at b^off above the delivery.
    PickOffset11,
    /// (12) at the place step the gripper is at b^off above the delivery.
    PlaceOffset12,
    /// (13) a delivery moves only while grasped.
    RestWhenFree13,
    /// (14) ψ = 1 puts a delivery on its target; columns ψ.
    AtTarget14,
    /// (15) a delivery on its target is not grasped.
    FreeAtTarget15,
    /// (16) a grasp ends exactly when the delivery reaches its target.
    PlacedOnTarget16,
    /// (17) once on its target a delivery stays; all are there at N_stp.
    StaysOnTarget17,
    /// (18) gripper inside a region of an obstacle; columns z^{ee,obs}.
    EeObsRegion18,
    /// (19) gripper inside a region of a delivery; columns z^{ee,dlv}.
    EeDlvRegion19,
    /// (20) delivery inside a region of an obstacle; columns z^{dlv,obs}.
    DlvObsRegion20,
    /// (21) delivery inside a region of another delivery; columns z^{dlv,dlv}.
    DlvDlvRegion21,
    /// (22) gripper shares one obstacle region at consecutive steps.
    EeObsPath22,
    /// (23) gripper shares one delivery region at consecutive steps.
    EeDlvPath23,
    /// (24) delivery shares one obstacle region at consecutive steps (Baseline only).
    DlvObsPath24,
    /// (25) delivery shares one region of another delivery (Baseline only).
    DlvDlvPath25,
    /// (26) completion state C_t; columns C.
    Completion26,
    /// (27) |v| ≤ u for the distance term; columns u.
    Speed27,
    /// (31) Hard: a held delivery's obstacle regions follow its gripper's.
    DlvObsLink31,
    /// (32) Hard: a held delivery's regions of other deliveries follow its gripper's.
    DlvDlvLink32,
    /// Ours: gripper inside a region of another gripper; columns z^{ee,ee}.
    EeEeRegion,
    /// Ours: gripper shares one region of another gripper at consecutive steps.
    EeEePath,
    /// Ours (buffer zones): a set-down flag puts the delivery inside the zone, on its floor;
    /// columns σ.
    BufferZone,
    /// Ours (buffer zones): a set-down happens only at a place step.
    BufferSetDown,
    /// Ours (buffer zones): a delivery is grasped at most `planning.max_grasps` times.
    GraspCap,
    /// Ours (one schedule at a time): each gripper's part of J_dist is at least its schedule's
    /// bound (`analysis::detour`); only in the subproblems of `pipeline::decompose`.
    DistanceBound,
    /// The fixed column that carries the objective's constant in exported files.
    Constant,
}

impl Group {
    /// Every group, in equation order.
    pub const ALL: [Group; 33] = [
        Group::Dynamics4,
        Group::OneGripperPerDelivery5,
        Group::OneDeliveryPerGripper6,
        Group::Pick7,
        Group::Place8,
        Group::Carry9,
        Group::CarryOffset10,
        Group::PickOffset11,
        Group::PlaceOffset12,
        Group::RestWhenFree13,
        Group::AtTarget14,
        Group::FreeAtTarget15,
        Group::PlacedOnTarget16,
        Group::StaysOnTarget17,
        Group::EeObsRegion18,
        Group::EeDlvRegion19,
        Group::DlvObsRegion20,
        Group::DlvDlvRegion21,
        Group::EeObsPath22,
        Group::EeDlvPath23,
        Group::DlvObsPath24,
        Group::DlvDlvPath25,
        Group::Completion26,
        Group::Speed27,
        Group::DlvObsLink31,
        Group::DlvDlvLink32,
        Group::EeEeRegion,
        Group::EeEePath,
        Group::BufferZone,
        Group::BufferSetDown,
        Group::GraspCap,
        Group::DistanceBound,
        Group::Constant,
    ];

    /// The equation label as printed: `(4)`, `(31)`, or `gg` for our gripper–gripper rows.
    pub fn label(self) -> &'static str {
        match self {
            Group::Dynamics4 => "(4)",
            Group::OneGripperPerDelivery5 => "(5)",
            Group::OneDeliveryPerGripper6 => "(6)",
            Group::Pick7 => "(7)",
            Group::Place8 => "(8)",
            Group::Carry9 => "(9)",
            Group::CarryOffset10 => "(10)",
            Group::PickOffset11 => "(11)",
            Group::PlaceOffset12 => "(12)",
            Group::RestWhenFree13 => "(13)",
            Group::AtTarget14 => "(14)",
            Group::FreeAtTarget15 => "(15)",
            Group::PlacedOnTarget16 => "(16)",
            Group::StaysOnTarget17 => "(17)",
            Group::EeObsRegion18 => "(18)",
            Group::EeDlvRegion19 => "(19)",
            Group::DlvObsRegion20 => "(20)",
            Group::DlvDlvRegion21 => "(21)",
            Group::EeObsPath22 => "(22)",
            Group::EeDlvPath23 => "(23)",
            Group::DlvObsPath24 => "(24)",
            Group::DlvDlvPath25 => "(25)",
            Group::Completion26 => "(26)",
            Group::Speed27 => "(27)",
            Group::DlvObsLink31 => "(31)",
            Group::DlvDlvLink32 => "(32)",
            Group::EeEeRegion => "gg-region",
            Group::EeEePath => "gg-path",
            Group::BufferZone => "buf-zone",
            Group::BufferSetDown => "buf-set",
            Group::GraspCap => "buf-cap",
            Group::DistanceBound => "jdist-bound",
            Group::Constant => "const",
        }
    }

    /// Prefix used in row and column names of exported files.
    pub fn ident(self) -> &'static str {
        match self {
            Group::Dynamics4 => "e4",
            Group::OneGripperPerDelivery5 => "e5",
            Group::OneDeliveryPerGripper6 => "e6",
            Group::Pick7 => "e7",
            Group::Place8 => "e8",
            Group::Carry9 => "e9",
            Group::CarryOffset10 => "e10",
            Group::PickOffset11 => "e11",
            Group::PlaceOffset12 => "e12",
            Group::RestWhenFree13 => "e13",
            Group::AtTarget14 => "e14",
            Group::FreeAtTarget15 => "e15",
            Group::PlacedOnTarget16 => "e16",
            Group::StaysOnTarget17 => "e17",
            Group::EeObsRegion18 => "e18",
            Group::EeDlvRegion19 => "e19",
            Group::DlvObsRegion20 => "e20",
            Group::DlvDlvRegion21 => "e21",
            Group::EeObsPath22 => "e22",
            Group::EeDlvPath23 => "e23",
            Group::DlvObsPath24 => "e24",
            Group::DlvDlvPath25 => "e25",
            Group::Completion26 => "e26",
            Group::Speed27 => "e27",
            Group::DlvObsLink31 => "e31",
            Group::DlvDlvLink32 => "e32",
            Group::EeEeRegion => "gg",
            Group::EeEePath => "ggp",
            Group::BufferZone => "bz",
            Group::BufferSetDown => "bs",
            Group::GraspCap => "bc",
            Group::DistanceBound => "jb",
            Group::Constant => "const",
        }
    }

    /// One sentence on what the group does to the plan.
    pub fn meaning(self) -> &'static str {
        match self {
            Group::Dynamics4 => "Each gripper moves by its velocity times Δt per step.",
            Group::OneGripperPerDelivery5 => "No delivery is held by two grippers at once.",
            Group::OneDeliveryPerGripper6 => "A gripper holds at most one delivery at a time.",
            Group::Pick7 => "The pick state is the first step of a grasp.",
            Group::Place8 => "The place state is the first step after a grasp.",
            Group::Carry9 => "Carrying is grasping at this step and the one before.",
            Group::CarryOffset10 => "A carried delivery hangs right below its gripper.",
            Group::PickOffset11 => "At the pick the gripper waits a margin above the delivery.",
            Group::PlaceOffset12 => {
                "At the place the gripper is a margin above the set-down delivery."
            }
            Group::RestWhenFree13 => "A delivery only moves while it is grasped.",
            Group::AtTarget14 => "The 'done' flag of a delivery puts it on its target.",
            Group::FreeAtTarget15 => "A delivery counted as done is not held.",
            Group::PlacedOnTarget16 => {
                "Ending a grasp means the delivery is on its target (or, ours, set down in a buffer zone)."
            }
            Group::StaysOnTarget17 => {
                "Done stays done, and every delivery is done at the last step."
            }
            Group::EeObsRegion18 => "A gripper flagged in a region of an obstacle is inside it.",
            Group::EeDlvRegion19 => "A gripper flagged in a region of a delivery is inside it.",
            Group::DlvObsRegion20 => "A delivery flagged in a region of an obstacle is inside it.",
            Group::DlvDlvRegion21 => {
                "A delivery flagged in a region of another delivery is inside it."
            }
            Group::EeObsPath22 => {
                "Consecutive gripper positions share an obstacle region: no corner cutting."
            }
            Group::EeDlvPath23 => "Consecutive gripper positions share a region of each delivery.",
            Group::DlvObsPath24 => "Consecutive delivery positions share an obstacle region.",
            Group::DlvDlvPath25 => {
                "Consecutive delivery positions share a region of each other delivery."
            }
            Group::Completion26 => "C_t is 1 once every delivery is done for good.",
            Group::Speed27 => "u bounds |v| so that the distance term measures motion.",
            Group::DlvObsLink31 => "A held delivery uses the obstacle region its gripper uses.",
            Group::DlvDlvLink32 => {
                "A held delivery uses the region of another delivery its gripper uses."
            }
            Group::EeEeRegion => "A gripper flagged in a region of another gripper is inside it.",
            Group::EeEePath => "Two grippers keep a separating region over every step.",
            Group::BufferZone => {
                "A delivery set down in a buffer zone rests on its floor, its footprint inside."
            }
            Group::BufferSetDown => "A set-down is the first step after a grasp.",
            Group::GraspCap => "A delivery is grasped at most max_grasps times.",
            Group::DistanceBound => {
                "A gripper travels at least its schedule's way round the obstacles."
            }
            Group::Constant => "Carries the objective's constant term in exported files.",
        }
    }
}

/// Whether a column is continuous or binary.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ColumnKind {
    /// A real value within the bounds.
    Continuous,
    /// 0 or 1.
    Binary,
}

/// One decision variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Identifier safe in LP and MPS files.
    pub name: String,
    /// Lower bound (may be −∞).
    pub lower: f64,
    /// Upper bound (may be +∞).
    pub upper: f64,
    /// Continuous or binary.
    pub kind: ColumnKind,
    /// The variable family (by the equation that introduces it).
    pub group: Group,
}

/// The comparison of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Sense {
    /// Σ a x ≤ rhs.
    Le,
    /// Σ a x ≥ rhs.
    Ge,
    /// Σ a x = rhs.
    Eq,
}

/// One linear constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Identifier safe in LP and MPS files.
    pub name: String,
    /// The equation it implements.
    pub group: Group,
    /// Sparse coefficients (column index, value), one entry per column.
    pub terms: Vec<(usize, f64)>,
    /// The comparison.
    pub sense: Sense,
    /// Right-hand side.
    pub rhs: f64,
}

impl Row {
    /// The row as `lower ≤ terms ≤ upper`, with `infinity` (the backend's own) for no limit.
    pub fn bounds(&self, infinity: f64) -> (f64, f64) {
        match self.sense {
            Sense::Le => (-infinity, self.rhs),
            Sense::Ge => (self.rhs, infinity),
            Sense::Eq => (self.rhs, self.rhs),
        }
    }
}

/// A mixed-integer linear program: minimise `objective · x + objective_constant`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Milp {
    /// The columns.
    pub columns: Vec<Column>,
    /// The rows.
    pub rows: Vec<Row>,
    /// Objective coefficient of each column (same length as `columns`).
    pub objective: Vec<f64>,
    /// Constant term of the objective.
    pub objective_constant: f64,
}

/// Row and column counts of one group.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct GroupCount {
    /// Rows of the group.
    pub rows: usize,
    /// Binary columns the group introduces.
    pub binaries: usize,
    /// Continuous columns the group introduces.
    pub continuous: usize,
}

/// A row or bound that a candidate solution breaks.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// Row or column name.
    pub name: String,
    /// By how much (in the row's units).
    pub amount: f64,
}

impl Milp {
    /// Adds a column and returns its index.
    pub fn add_column(
        &mut self,
        name: String,
        lower: f64,
        upper: f64,
        kind: ColumnKind,
        group: Group,
    ) -> usize {
        self.columns.push(Column {
            name,
            lower,
            upper,
            kind,
            group,
        });
        self.objective.push(0.0);
        self.columns.len() - 1
    }

    /// Adds a row, merging repeated columns and dropping zero coefficients.
    pub fn add_row(
        &mut self,
        name: String,
        group: Group,
        terms: Vec<(usize, f64)>,
        sense: Sense,
        rhs: f64,
    ) {
        let mut merged: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
        for (col, coef) in terms {
            match merged.iter_mut().find(|(c, _)| *c == col) {
                Some(entry) => entry.1 += coef,
                None => merged.push((col, coef)),
            }
        }
        merged.retain(|(_, coef)| *coef != 0.0);
        self.rows.push(Row {
            name,
            group,
            terms: merged,
            sense,
            rhs,
        });
    }

    /// Number of binary columns.
    pub fn binaries(&self) -> usize {
        self.columns
            .iter()
            .filter(|c| c.kind == ColumnKind::Binary)
            .count()
    }

    /// Number of continuous columns.
    pub fn continuous(&self) -> usize {
        self.columns.len() - self.binaries()
    }

    /// Counts per group, in [`Group::ALL`] order, leaving out groups with nothing.
    pub fn group_counts(&self) -> Vec<(Group, GroupCount)> {
        let mut counts: std::collections::BTreeMap<Group, GroupCount> = Default::default();
        for row in &self.rows {
            counts.entry(row.group).or_default().rows += 1;
        }
        for col in &self.columns {
            let entry = counts.entry(col.group).or_default();
            match col.kind {
                ColumnKind::Binary => entry.binaries += 1,
                ColumnKind::Continuous => entry.continuous += 1,
            }
        }
        counts.into_iter().collect()
    }

    /// The LP relaxation: every binary column continuous in its bounds ([0, 1]), nothing else
    /// changed. Its optimum is the root bound before any cut or presolve, the measure of a
    /// formulation's tightness.
    pub fn relaxation(&self) -> Milp {
        let mut relaxed = self.clone();
        for column in &mut relaxed.columns {
            column.kind = ColumnKind::Continuous;
        }
        relaxed
    }

    /// Objective value of `values` (constant included).
    pub fn objective_value(&self, values: &[f64]) -> f64 {
        self.objective_constant
            + self
                .objective
                .iter()
                .zip(values)
                .map(|(c, x)| c * x)
                .sum::<f64>()
    }

    /// Every bound, integrality and row that `values` breaks by more than `tolerance`.
    pub fn check(&self, values: &[f64], tolerance: f64) -> Vec<Violation> {
        let mut out = Vec::new();
        if values.len() != self.columns.len() {
            out.push(Violation {
                name: format!("{} values for {} columns", values.len(), self.columns.len()),
                amount: f64::INFINITY,
            });
            return out;
        }
        for (col, &x) in self.columns.iter().zip(values) {
            let excess = (col.lower - x).max(x - col.upper);
            if !x.is_finite() || excess > tolerance {
                out.push(Violation {
                    name: col.name.clone(),
                    amount: excess,
                });
            }
            if col.kind == ColumnKind::Binary && (x - x.round()).abs() > tolerance {
                out.push(Violation {
                    name: format!("{} (integrality)", col.name),
                    amount: (x - x.round()).abs(),
                });
            }
        }
        for row in &self.rows {
            let lhs: f64 = row.terms.iter().map(|&(c, a)| a * values[c]).sum();
            let excess = match row.sense {
                Sense::Le => lhs - row.rhs,
                Sense::Ge => row.rhs - lhs,
                Sense::Eq => (lhs - row.rhs).abs(),
            };
            if excess > tolerance {
                out.push(Violation {
                    name: row.name.clone(),
                    amount: excess,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finds_broken_rows_bounds_and_integrality() {
        let mut m = Milp::default();
        let x = m.add_column("x".into(), 0.0, 1.0, ColumnKind::Binary, Group::Pick7);
        let y = m.add_column(
            "y".into(),
            0.0,
            10.0,
            ColumnKind::Continuous,
            Group::Dynamics4,
        );
        m.add_row(
            "r".into(),
            Group::Pick7,
            vec![(x, 1.0), (y, 1.0), (y, 1.0)],
            Sense::Le,
            3.0,
        );
        assert_eq!(m.rows[0].terms, vec![(x, 1.0), (y, 2.0)]);
        assert!(m.check(&[1.0, 1.0], 1e-9).is_empty());
        let broken = m.check(&[0.5, 11.0], 1e-9);
        let names: Vec<&str> = broken.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, vec!["x (integrality)", "y", "r"]);
        let counts = m.group_counts();
        assert_eq!(
            counts[0],
            (
                Group::Dynamics4,
                GroupCount {
                    rows: 0,
                    binaries: 0,
                    continuous: 1
                }
            )
        );
        assert_eq!(
            counts[1],
            (
                Group::Pick7,
                GroupCount {
                    rows: 1,
                    binaries: 1,
                    continuous: 0
                }
            )
        );
    }
}
