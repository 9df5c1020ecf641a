//! The teaching panel: every equation group of the formulation with its meaning, its readable
//! form and its size for the current scene and model; the paper's Table I; where this project
//! reads the paper differently; and, for the step under the playhead, which region each
//! collision pair is in.

use eframe::egui::{self, RichText};
use pickmilp::formulation::{Formulation, PairKind};
use pickmilp::milp::Group;
use pickmilp::{Plan, Scene};

use crate::document::Item;

/// The equation of a group in readable form (Unicode, the paper's symbols).
pub fn equation(group: Group) -> &'static str {
    match group {
        Group::Dynamics4 => "p_i,t+1 = p_i,t + v_i,t·Δt,  |v_i,t| ≤ v_max,i",
        Group::OneGripperPerDelivery5 => "Σ_i θgsp_i,j,t ≤ 1",
        Group::OneDeliveryPerGripper6 => "Σ_j θgsp_i,j,t ≤ 1",
        Group::Pick7 => "θpck_i,j,t = θgsp_i,j,t and not θgsp_i,j,t−1",
        Group::Place8 => "θplc_i,j,t = θgsp_i,j,t−1 and not θgsp_i,j,t",
        Group::Carry9 => "θcry_i,j,t = θgsp_i,j,t − θpck_i,j,t",
        Group::CarryOffset10 => "θcry_i,j,t = 1 => p_dlv j,t = p_ee i,t − b_on",
        Group::PickOffset11 => "θpck_i,j,t = 1 => p_ee i,t = p_dlv j,t + b_off",
        Group::PlaceOffset12 => "θplc_i,j,t = 1 => p_ee i,t = p_dlv j,t + b_off",
        Group::RestWhenFree13 => "Σ_i θgsp_i,j,t = 0 => p_dlv j,t+1 = p_dlv j,t",
        Group::AtTarget14 => "ψ_j,t = 1 => p_dlv j,t = p_target j",
        Group::FreeAtTarget15 => "ψ_j,t + Σ_i θgsp_i,j,t ≤ 1",
        Group::PlacedOnTarget16 => "θplc_i,j,t ≤ ψ_j,t",
        Group::StaysOnTarget17 => "ψ_j,t ≤ ψ_j,t+1,  ψ_j,N = 1",
        Group::EeObsRegion18 => {
            "z_r = 1 => p_ee − p_obs beyond face r (+ half sizes),  Σ_r z_r ≥ 1"
        }
        Group::EeDlvRegion19 => "z_r = 1 => p_ee − p_dlv beyond face r,  Σ_r z_r ≥ 1",
        Group::DlvObsRegion20 => "z_r = 1 => p_dlv − p_obs beyond face r,  Σ_r z_r ≥ 1",
        Group::DlvDlvRegion21 => "z_r = 1 => p_dlv j1 − p_dlv j2 beyond face r,  Σ_r z_r ≥ 1",
        Group::EeObsPath22 => "some r: z_r,t = z_r,t+1 = 1  (gripper–obstacle)",
        Group::EeDlvPath23 => "some r: z_r,t = z_r,t+1 = 1  (gripper–delivery)",
        Group::DlvObsPath24 => "some r: z_r,t = z_r,t+1 = 1  (delivery–obstacle)",
        Group::DlvDlvPath25 => "some r: z_r,t = z_r,t+1 = 1  (delivery–delivery)",
        Group::Completion26 => "C_t ≤ ψ_j,t for all j,  J_time = Σ_t (1 − C_t)/(N+1)",
        Group::Speed27 => "−u_i,t ≤ v_i,t ≤ u_i,t,  J_dist = α Σ u_i,t·Δt",
        Group::DlvObsLink31 => "z_dlv,obs j,k,r,t ≥ z_ee,obs i,k,r,t and θcry_i,j,t",
        Group::DlvDlvLink32 => "z_dlv,dlv j1,j2,r,t ≥ z_ee,dlv i,j2,r,t and θcry_i,j1,t",
        Group::EeEeRegion => "z_r = 1 => p_ee i1 − p_ee i2 beyond face r,  Σ_r z_r ≥ 1",
        Group::EeEePath => "some r: z_r,t = z_r,t+1 = 1  (gripper–gripper)",
        Group::BufferZone => "σ_j,k,t = 1 => p_dlv j,t in zone k's footprint, on its floor",
        Group::BufferSetDown => {
            "σ_j,k,t ≤ Σ_i θplc_i,j,t;  (16): ψ_j,t+1 − ψ_j,t + Σ_k σ_j,k,t+1 ≥ grasp ends"
        }
        Group::GraspCap => "Σ_i,t θpck_i,j,t ≤ max_grasps",
        Group::DistanceBound => "Σ_t w_t ‖u_i,t‖₁ ≥ the schedule's bound on gripper i's J_dist",
        Group::Constant => "objective constant (export only)",
    }
}

/// What a group constrains in the 3D view: the boxes to emphasise and the pairs whose
/// regions to draw.
pub fn highlight(group: Group, scene: &Scene) -> (Vec<Item>, Vec<PairKind>) {
    let grippers = || (0..scene.end_effectors.len()).map(Item::Gripper);
    let deliveries = || (0..scene.deliveries.len()).map(Item::Delivery);
    let targets = || (0..scene.deliveries.len()).map(Item::Target);
    let obstacles = || (0..scene.obstacles.len()).map(Item::Obstacle);
    match group {
        Group::Dynamics4 | Group::Speed27 | Group::DistanceBound => (grippers().collect(), vec![]),
        Group::OneGripperPerDelivery5
        | Group::OneDeliveryPerGripper6
        | Group::Pick7
        | Group::Place8
        | Group::Carry9
        | Group::CarryOffset10
        | Group::PickOffset11
        | Group::PlaceOffset12
        | Group::RestWhenFree13 => (grippers().chain(deliveries()).collect(), vec![]),
        Group::AtTarget14
        | Group::FreeAtTarget15
        | Group::PlacedOnTarget16
        | Group::StaysOnTarget17
        | Group::Completion26 => (deliveries().chain(targets()).collect(), vec![]),
        Group::EeObsRegion18 | Group::EeObsPath22 => (
            grippers().chain(obstacles()).collect(),
            vec![PairKind::EeObs],
        ),
        Group::EeDlvRegion19 | Group::EeDlvPath23 => (
            grippers().chain(deliveries()).collect(),
            vec![PairKind::EeDlv],
        ),
        Group::DlvObsRegion20 | Group::DlvObsPath24 | Group::DlvObsLink31 => (
            deliveries().chain(obstacles()).collect(),
            vec![PairKind::DlvObs],
        ),
        Group::DlvDlvRegion21 | Group::DlvDlvPath25 | Group::DlvDlvLink32 => {
            (deliveries().collect(), vec![PairKind::DlvDlv])
        }
        Group::EeEeRegion | Group::EeEePath => (grippers().collect(), vec![PairKind::EeEe]),
        Group::BufferZone | Group::BufferSetDown | Group::GraspCap => (
            deliveries()
                .chain((0..scene.buffers.len()).map(Item::Buffer))
                .collect(),
            vec![],
        ),
        Group::Constant => (vec![], vec![]),
    }
}

/// What the panel reports back: the group under the mouse.
#[derive(Clone, Copy, Debug, Default)]
pub struct FormulationResponse {
    /// The hovered group.
    pub hovered: Option<Group>,
}

/// The formulation panel. `formulation`: the model of the scene, or why it did not build
/// (`None`: the scene is not valid).
pub fn formulation_ui(
    ui: &mut egui::Ui,
    scene: &Scene,
    formulation: Result<&Formulation, Option<&pickmilp::SceneError>>,
    plan_step: Option<(&Plan, usize)>,
) -> FormulationResponse {
    let mut out = FormulationResponse::default();
    let f = match formulation {
        Ok(f) => f,
        Err(Some(too_large)) => {
            ui.label(format!(
                "This scene's whole model is not built: {}. Solve (in the fast mode) plans it window by window instead, each window a small model of its own.",
                too_large.message
            ));
            return out;
        }
        Err(None) => {
            ui.label("The scene is not valid: fix it to see its model.");
            return out;
        }
    };
    summary_ui(ui, f);
    ui.label(
        RichText::new("Hover a row to see in 3D what it constrains.")
            .small()
            .weak(),
    );
    out.hovered = groups_ui(ui, f);
    ui.separator();
    if let Some(group) = big_m_ui(ui, f) {
        out.hovered = Some(group);
    }
    ui.separator();
    table_one_ui(ui);
    ui.separator();
    ui.strong("Where this project reads the paper differently");
    for (note, switch) in DEPARTURES {
        ui.label(format!("• {note} ({switch})"));
    }
    if let Some((plan, step)) = plan_step {
        ui.separator();
        ui.strong(format!("Regions at step {step} (under the playhead)"));
        region_table_ui(ui, scene, f, plan, step);
    }
    out
}

/// Which model, over how many steps, and its size.
fn summary_ui(ui: &mut egui::Ui, f: &Formulation) {
    let options = f.options;
    ui.label(format!(
        "Model {}{}{} over {} steps: {} rows, {} binaries, {} continuous.",
        options.model.name(),
        if options.is_printed_hard() {
            " (Eqs. 31–33 as printed)"
        } else {
            ""
        },
        if options.tightened {
            " (tightened bounds)"
        } else {
            ""
        },
        f.steps,
        f.milp.rows.len(),
        f.milp.binaries(),
        f.milp.continuous()
    ));
}

/// A row per equation group: its counts, meaning and form. Returns the group under the mouse.
fn groups_ui(ui: &mut egui::Ui, f: &Formulation) -> Option<Group> {
    let mut hovered_group = None;
    let counts = f.milp.group_counts();
    egui::Grid::new("formulation groups")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            ui.strong("eq.");
            ui.strong("rows");
            ui.strong("binaries");
            ui.strong("continuous");
            ui.strong("meaning · form");
            ui.end_row();
            for (group, count) in counts {
                let mut hovered = false;
                hovered |= ui.label(group.label()).hovered();
                hovered |= ui.label(count.rows.to_string()).hovered();
                hovered |= ui.label(count.binaries.to_string()).hovered();
                hovered |= ui.label(count.continuous.to_string()).hovered();
                hovered |= ui
                    .add(
                        egui::Label::new(format!("{}\n{}", group.meaning(), equation(group)))
                            .wrap(),
                    )
                    .hovered();
                if hovered {
                    hovered_group = Some(group);
                }
                ui.end_row();
            }
        });
    hovered_group
}

/// Each big-M group's M values and what the columns' bounds say they must exceed
/// (`Milp::big_m_groups`). Returns the group under the mouse.
fn big_m_ui(ui: &mut egui::Ui, f: &Formulation) -> Option<Group> {
    let groups = f.milp.big_m_groups();
    if groups.is_empty() {
        return None;
    }
    ui.strong("Big-M constants").on_hover_text(
        "A big-M row d + M·z ≤ b + M holds d ≤ b when z = 1 and must say nothing when z = 0: M must be at least the largest d less b. A larger M is valid but loosens the LP relaxation: a fractional z switches the row off for less.",
    );
    let mut hovered_group = None;
    egui::Grid::new("big-M groups")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            ui.strong("eq.");
            ui.strong("rows");
            ui.strong("M");
            ui.strong("must exceed");
            ui.strong("slack");
            ui.end_row();
            for g in groups {
                let mut hovered = false;
                hovered |= ui.label(g.group.label()).hovered();
                hovered |= ui.label(g.rows.to_string()).hovered();
                let m = if (g.m_max - g.m_min).abs() < 1e-9 {
                    format!("{:.3}", g.m_max)
                } else {
                    format!("{:.3}–{:.3}", g.m_min, g.m_max)
                };
                hovered |= ui.label(m).hovered();
                hovered |= ui.label(format!("{:.3}", g.needed_max)).hovered();
                let (excess, why) = if g.below_needed > 0 {
                    (
                        format!("{} rows under", g.below_needed),
                        format!("{} rows have an M below what the columns' bounds alone need: they hold through other rows (e.g. a speed limit), a tighter M than the bounds give; the largest slack elsewhere is {:.3}", g.below_needed, g.excess_max),
                    )
                } else if g.excess_max < 5e-4 {
                    ("0".to_owned(), "every M as small as the columns' bounds allow".to_owned())
                } else {
                    (
                        format!("≤ {:.3}", g.excess_max),
                        format!("the most an M exceeds what its row needs by the columns' bounds: {:.3} (a position fixed by its bounds, as the start's, needs less)", g.excess_max),
                    )
                };
                hovered |= ui.label(excess).on_hover_text(why).hovered();
                if hovered {
                    hovered_group = Some(g.group);
                }
                ui.end_row();
            }
        });
    ui.label(
        RichText::new(
            "In the row's unit (metres for positions); \"must exceed\": the largest value the switched-off side takes within the columns' bounds, less the switched-on limit. Read from the rows of the model as built, with the fast mode's bounds when it is on.",
        )
        .small()
        .weak(),
    );
    hovered_group
}

/// The paper's Table I: what sets the three models apart.
fn table_one_ui(ui: &mut egui::Ui) {
    ui.strong("The paper's Table I");
    egui::Grid::new("table one").striped(true).show(ui, |ui| {
        for row in [
            [
                "model",
                "z_dlv,• in",
                "constraints besides (4)–(23), (26)–(29)",
                "objective",
            ],
            ["Baseline", "{0, 1}", "(24), (25)", "J_time + J_dist"],
            ["Hard", "[0, 1]", "(31), (32)", "J_time + J_dist"],
            ["Hard+Soft", "[0, 1]", "(31)–(33)", "+ J_route"],
        ] {
            for cell in row {
                ui.label(cell);
            }
            ui.end_row();
        }
    });
}

/// This project's readings of the paper, and whether a printed model switches each off.
pub const DEPARTURES: [(&str, &str); 5] = [
    ("Eq. (7) as printed makes (9) equal −1 at the step before every grasp, so no grasp could start: we read the pick state as the first step of a grasp.", "in every model, not switchable"),
    ("The printed Hard model links a delivery's regions to its gripper's only while carried; on the pick and place steps the delivery is then unconstrained and can pass through another box (the preset lift-through). We link pick, carry and place steps.", "switched off by \"Eqs. (31)–(32) as printed\""),
    ("Eqs. (31)–(32) as one-sided rows (y ≥ z + θ − 1): the same optimum with a third of the rows.", "switched off by \"Eqs. (31)–(32) as printed\""),
    ("J_route is scaled below one step of J_time, so that it cannot trade a later completion for a shorter route.", "switched off by \"Eqs. (31)–(33) as printed\""),
    ("Several grippers get collision pairs among themselves (the paper has one).", "in every model, not switchable"),
];

fn pair_name(scene: &Scene, kind: PairKind, a: usize, b: usize) -> String {
    let ee = |i: usize| scene.end_effectors.get(i).map_or("?", |e| e.name.as_str());
    let dl = |j: usize| scene.deliveries.get(j).map_or("?", |d| d.name.as_str());
    let ob = |k: usize| scene.obstacles.get(k).map_or("?", |o| o.name.as_str());
    match kind {
        PairKind::EeObs => format!("{} – {}", ee(a), ob(b)),
        PairKind::EeDlv => format!("{} – {}", ee(a), dl(b)),
        PairKind::DlvObs => format!("{} – {}", dl(a), ob(b)),
        PairKind::DlvDlv => format!("{} – {}", dl(a), dl(b)),
        PairKind::EeEe => format!("{} – {}", ee(a), ee(b)),
    }
}

fn region_table_ui(ui: &mut egui::Ui, scene: &Scene, f: &Formulation, plan: &Plan, step: usize) {
    let Some(state) = plan.steps.get(step) else {
        return;
    };
    let position = |kind: PairKind, a: usize, b: usize| {
        let ee = |i: usize| state.end_effectors.get(i).map(|s| s.position);
        let dl = |j: usize| state.deliveries.get(j).copied();
        let ob = |k: usize| scene.obstacles.get(k).map(|o| o.center);
        Some(match kind {
            PairKind::EeObs => ee(a)? - ob(b)?,
            PairKind::EeDlv => ee(a)? - dl(b)?,
            PairKind::DlvObs => dl(a)? - ob(b)?,
            PairKind::DlvDlv => dl(a)? - dl(b)?,
            PairKind::EeEe => ee(a)? - ee(b)?,
        })
    };
    egui::Grid::new("regions at step")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("pair");
            ui.strong("in regions");
            ui.end_row();
            for pair in &f.vars.pairs {
                let Some(d) = position(pair.kind, pair.a, pair.b) else {
                    continue;
                };
                let inside: Vec<String> = pair
                    .regions
                    .regions
                    .iter()
                    .filter(|r| r.contains(d, pickmilp::verify::COLLISION_TOLERANCE_M))
                    .map(|r| r.face.short_name())
                    .collect();
                ui.label(pair_name(scene, pair.kind, pair.a, pair.b));
                ui.label(if pair.regions.always_clear.is_some() {
                    "can never meet".to_owned()
                } else if inside.is_empty() {
                    "none (overlapping!)".to_owned()
                } else {
                    inside.join(", ")
                });
                ui.end_row();
            }
        });
}
