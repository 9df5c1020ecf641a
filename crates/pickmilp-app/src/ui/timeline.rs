//! The plan over time: the playhead, what is where under it, and the timeline panel with a
//! lane per gripper.
//!
//! Between two steps everything moves on the straight segment joining them: exactly the
//! segments the verifier checked, so the animation never shows a motion that was not verified.

use eframe::egui::{self, Color32, Rect, Sense, Stroke, StrokeKind};
use glam::DVec3;
use pickmilp::{Action, Plan, Scene};
use serde::{Deserialize, Serialize};

use crate::view3d::Frame;

/// Playback speeds offered (multiples of real time).
pub const SPEEDS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];

/// The playhead and how it moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Playback {
    /// Plan time under the playhead (s).
    pub t_secs: f64,
    /// Whether time advances.
    pub playing: bool,
    /// Multiple of real time.
    pub speed: f64,
    /// Start over at the end.
    pub looping: bool,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            t_secs: 0.0,
            playing: true,
            speed: 1.0,
            looping: true,
        }
    }
}

impl Playback {
    /// Advances the playhead by `dt_secs` of real time over a plan lasting `duration_secs`.
    pub fn advance(&mut self, dt_secs: f64, duration_secs: f64) {
        if !self.playing || duration_secs <= 0.0 {
            return;
        }
        self.t_secs += dt_secs * self.speed;
        if self.t_secs > duration_secs {
            if self.looping {
                self.t_secs = 0.0;
            } else {
                self.t_secs = duration_secs;
                self.playing = false;
            }
        }
    }
}

/// Length of the plan (s): its last step.
pub fn duration_secs(plan: &Plan) -> f64 {
    plan.steps.len().saturating_sub(1) as f64 * plan.dt
}

/// Everything's position at `t_secs`, interpolated linearly between the two steps around it.
pub fn frame_at(plan: &Plan, t_secs: f64) -> Option<Frame> {
    interpolated_frame(plan.steps.len(), plan.dt, t_secs, |k| {
        let step = &plan.steps[k];
        (
            step.end_effectors.iter().map(|e| e.position).collect(),
            step.deliveries.clone(),
        )
    })
}

/// The positions at `t_secs` of `states` states `dt_secs` apart, interpolated linearly
/// between the two around it; `at(k)` gives state `k`'s gripper and delivery centres. A
/// plan's frames ([`frame_at`]) and the LP relaxation's are both made here.
pub fn interpolated_frame(
    states: usize,
    dt_secs: f64,
    t_secs: f64,
    at: impl Fn(usize) -> (Vec<DVec3>, Vec<DVec3>),
) -> Option<Frame> {
    let last = states.checked_sub(1)?;
    let x = (t_secs / dt_secs).clamp(0.0, last as f64);
    let k = (x.floor() as usize).min(last);
    let next = (k + 1).min(last);
    let f = x - k as f64;
    let ((ee_a, dlv_a), (ee_b, dlv_b)) = (at(k), at(next));
    let lerp =
        |a: Vec<DVec3>, b: Vec<DVec3>| a.iter().zip(&b).map(|(p, q)| p.lerp(*q, f)).collect();
    Some(Frame {
        end_effectors: lerp(ee_a, ee_b),
        deliveries: lerp(dlv_a, dlv_b),
        step: k,
    })
}

/// One coloured segment of a lane: steps `[first, last]` doing `action` on `delivery`.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// First step.
    pub first: usize,
    /// Last step (inclusive).
    pub last: usize,
    /// What the gripper does.
    pub action: Action,
    /// The delivery concerned.
    pub delivery: Option<String>,
}

/// The lane of gripper `i`: runs of equal (action, delivery).
pub fn lane(plan: &Plan, i: usize) -> Vec<Segment> {
    let mut segments: Vec<Segment> = Vec::new();
    for step in &plan.steps {
        let Some(state) = step.end_effectors.get(i) else {
            continue;
        };
        match segments.last_mut() {
            Some(s) if s.action == state.action && s.delivery == state.delivery => s.last = step.t,
            _ => segments.push(Segment {
                first: step.t,
                last: step.t,
                action: state.action,
                delivery: state.delivery.clone(),
            }),
        }
    }
    segments
}

/// Colour of an action in the timeline.
pub fn action_color(action: Action) -> Color32 {
    match action {
        Action::Move => Color32::from_rgb(120, 140, 170),
        Action::Pick => Color32::from_rgb(60, 170, 90),
        Action::Carry => Color32::from_rgb(235, 150, 40),
        Action::Place => Color32::from_rgb(150, 90, 200),
        Action::SetDown => Color32::from_rgb(40, 160, 150),
    }
}

/// Name of an action in the timeline.
pub fn action_name(action: Action) -> &'static str {
    match action {
        Action::Move => "move",
        Action::Pick => "pick",
        Action::Carry => "carry",
        Action::Place => "place",
        Action::SetDown => "set down",
    }
}

/// The lanes' name for assistive technology (and for the UI tests that find them).
pub const TIMELINE_LANES_LABEL: &str = "timeline lanes";
/// Width of the lanes' right margin (points).
pub const LANES_RIGHT_MARGIN: f32 = 4.0;

/// Height of one lane (points).
pub const LANE_HEIGHT: f32 = 26.0;
/// Width of the lane labels (points).
pub const LABEL_WIDTH: f32 = 90.0;

/// The timeline panel: transport controls, a lane per gripper, the playhead to scrub.
pub fn timeline_ui(ui: &mut egui::Ui, plan: &Plan, scene: &Scene, playback: &mut Playback) {
    let duration = duration_secs(plan);
    transport_ui(ui, playback, duration);
    position_ui(ui, plan, playback, duration);
    ui.spacing_mut().slider_width = (ui.available_width() - 120.0).max(100.0);
    ui.add(
        egui::Slider::new(&mut playback.t_secs, 0.0..=duration.max(1e-9))
            .text("playhead (s)")
            .show_value(false),
    );
    lanes_ui(ui, plan, scene, playback, duration);
}

/// The transport and the playhead alone, over `duration` seconds (the LP relaxation drawn
/// without a plan: nothing to put in lanes).
pub fn playhead_ui(ui: &mut egui::Ui, playback: &mut Playback, duration: f64) {
    transport_ui(ui, playback, duration);
    ui.label(format!("t = {:.2} s of {duration:.2} s", playback.t_secs));
    ui.spacing_mut().slider_width = (ui.available_width() - 120.0).max(100.0);
    ui.add(
        egui::Slider::new(&mut playback.t_secs, 0.0..=duration.max(1e-9))
            .text("playhead (s)")
            .show_value(false),
    );
}

/// Play / Pause, Restart, Loop and the speeds.
fn transport_ui(ui: &mut egui::Ui, playback: &mut Playback, duration: f64) {
    ui.horizontal(|ui| {
        let label = if playback.playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            if !playback.playing && playback.t_secs >= duration {
                playback.t_secs = 0.0;
            }
            playback.playing = !playback.playing;
        }
        if ui
            .button("Restart")
            .on_hover_text("Back to the start")
            .clicked()
        {
            playback.t_secs = 0.0;
        }
        ui.checkbox(&mut playback.looping, "Loop");
        ui.label("Speed");
        for s in SPEEDS {
            ui.selectable_value(&mut playback.speed, s, format!("{s}×"));
        }
    });
}

/// Where the playhead is, in seconds and steps, and when everything is placed.
fn position_ui(ui: &mut egui::Ui, plan: &Plan, playback: &Playback, duration: f64) {
    ui.horizontal(|ui| {
        let step = (playback.t_secs / plan.dt).floor() as usize;
        ui.label(format!(
            "t = {:.2} s of {:.2} s · step {} of {}",
            playback.t_secs,
            duration,
            step.min(plan.steps.len().saturating_sub(1)),
            plan.steps.len().saturating_sub(1)
        ));
        if let Some(done) = plan.completion_secs() {
            ui.label(format!("· all placed at {done:.2} s"));
        }
    });
}

/// The strip of the lanes over plan time, right of their labels.
struct Track {
    /// Where the lanes are drawn (points).
    rect: Rect,
    /// The plan's length (s).
    duration: f64,
}

impl Track {
    /// The x (points) of plan time `t_secs`.
    fn x_of(&self, t_secs: f64) -> f32 {
        self.rect.min.x + (t_secs / self.duration.max(1e-9)) as f32 * self.rect.width()
    }
}

/// The lanes, the step ticks and the playhead; a click or drag on them moves the playhead
/// (and pauses).
fn lanes_ui(ui: &mut egui::Ui, plan: &Plan, scene: &Scene, playback: &mut Playback, duration: f64) {
    let lanes = scene.end_effectors.len();
    let width = ui.available_width();
    let (rect, response) = ui.allocate_exact_size(
        egui::vec2(width, LANE_HEIGHT * lanes as f32 + 18.0),
        Sense::click_and_drag(),
    );
    response
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Group, true, TIMELINE_LANES_LABEL));
    let painter = ui.painter_at(rect);
    let track = Track {
        rect: Rect::from_min_max(
            rect.min + egui::vec2(LABEL_WIDTH, 0.0),
            egui::pos2(rect.max.x - LANES_RIGHT_MARGIN, rect.max.y - 18.0),
        ),
        duration,
    };
    let text_color = ui.visuals().text_color();
    let mut cells = Vec::new();
    for (i, ee) in scene.end_effectors.iter().enumerate() {
        let y0 = track.rect.min.y + i as f32 * LANE_HEIGHT;
        painter.text(
            egui::pos2(rect.min.x + 4.0, y0 + LANE_HEIGHT * 0.5),
            egui::Align2::LEFT_CENTER,
            &ee.name,
            egui::FontId::proportional(14.0),
            text_color,
        );
        cells.extend(
            draw_lane(&painter, &track, plan, i, y0)
                .into_iter()
                .map(|(cell, what)| (cell, format!("{}: {what}", ee.name))),
        );
    }
    draw_ticks(&painter, &track, plan, text_color);
    painter.rect_stroke(
        track.rect,
        2.0,
        Stroke::new(1.0, Color32::GRAY),
        StrokeKind::Outside,
    );
    let x = track.x_of(playback.t_secs);
    painter.line_segment(
        [
            egui::pos2(x, track.rect.min.y - 2.0),
            egui::pos2(x, track.rect.max.y + 2.0),
        ],
        Stroke::new(2.0, Color32::RED),
    );
    // Every segment, however short, says what it is under the pointer.
    let hovered = response.hover_pos().and_then(|pos| {
        cells
            .iter()
            .find(|(cell, _)| cell.expand(1.0).contains(pos))
    });
    if let Some((_, what)) = hovered {
        response.clone().on_hover_text_at_pointer(what);
    }
    if let Some(pos) = response.interact_pointer_pos() {
        let f = ((pos.x - track.rect.min.x) / track.rect.width()).clamp(0.0, 1.0) as f64;
        playback.t_secs = f * duration;
        playback.playing = false;
    }
}

/// Narrowest segment (points) that is named in full ("carry B"); a narrower one down to
/// [`SHORT_LABEL_POINTS`] shows its delivery's name only, and every one its tooltip.
const FULL_LABEL_POINTS: f32 = 30.0;
/// Narrowest segment (points) that shows its delivery's name.
const SHORT_LABEL_POINTS: f32 = 10.0;

/// The coloured segments of gripper `i`'s lane, its top at `y0`, named where they are wide
/// enough; returns each segment's cell and what it is, for the tooltip.
fn draw_lane(
    painter: &egui::Painter,
    track: &Track,
    plan: &Plan,
    i: usize,
    y0: f32,
) -> Vec<(Rect, String)> {
    let mut cells = Vec::new();
    for seg in lane(plan, i) {
        // A step's state holds over the segment to the next step; the last step is a point.
        let end = (seg.last + 1)
            .min(plan.steps.len().saturating_sub(1))
            .max(seg.first);
        let (x0, x1) = (
            track.x_of(seg.first as f64 * plan.dt),
            track.x_of(end as f64 * plan.dt),
        );
        let cell = Rect::from_min_max(
            egui::pos2(x0, y0 + 3.0),
            egui::pos2(x1.max(x0 + 3.0), y0 + LANE_HEIGHT - 3.0),
        );
        painter.rect_filled(cell, 3.0, action_color(seg.action));
        let text = match &seg.delivery {
            Some(d) => format!("{} {d}", action_name(seg.action)),
            None => action_name(seg.action).to_owned(),
        };
        let label = if cell.width() > FULL_LABEL_POINTS {
            Some(text.clone())
        } else if cell.width() > SHORT_LABEL_POINTS {
            seg.delivery.clone()
        } else {
            None
        };
        if let Some(label) = label {
            painter.text(
                cell.center(),
                egui::Align2::CENTER_CENTER,
                label,
                egui::FontId::proportional(12.0),
                Color32::BLACK,
            );
        }
        let steps = if seg.first == seg.last {
            format!("step {}", seg.first)
        } else {
            format!("steps {}–{}", seg.first, seg.last)
        };
        let what = format!(
            "{text}, {steps} ({:.2}–{:.2} s)",
            seg.first as f64 * plan.dt,
            (seg.last + 1) as f64 * plan.dt
        );
        cells.push((cell, what));
    }
    cells
}

/// A tick under the lanes at every step, longer and numbered every fifth.
fn draw_ticks(painter: &egui::Painter, track: &Track, plan: &Plan, text_color: Color32) {
    for t in 0..plan.steps.len() {
        let x = track.x_of(t as f64 * plan.dt);
        let long = t % 5 == 0;
        let bottom = track.rect.max.y;
        painter.line_segment(
            [
                egui::pos2(x, bottom),
                egui::pos2(x, bottom + if long { 6.0 } else { 3.0 }),
            ],
            Stroke::new(1.0, text_color),
        );
        if long {
            painter.text(
                egui::pos2(x, bottom + 7.0),
                egui::Align2::CENTER_TOP,
                t.to_string(),
                egui::FontId::proportional(10.0),
                text_color,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use pickmilp::plan::{EndEffectorState, PlanStep};

    fn plan() -> Plan {
        let state = |x: f64, action| EndEffectorState {
            position: DVec3::new(x, 0.0, 0.1),
            action,
            delivery: (action != Action::Move).then(|| "A".to_owned()),
        };
        let step = |t, x, action| PlanStep {
            t,
            end_effectors: vec![state(x, action)],
            deliveries: vec![DVec3::new(x, 0.0, 0.0)],
        };
        let json = serde_json::json!({
            "format": "pickmilp-plan/1", "status": "optimal", "model": "hard", "solver": "microlp",
            "dt": 0.5, "objective": null, "j_time": null, "j_dist": null, "j_route": null,
            "completion_step": 3, "verified": true,
            "stats": {"binaries": 0, "continuous": 0, "constraints": 0, "seconds": 0.0},
            "steps": []
        });
        let mut plan: Plan = serde_json::from_value(json).expect("plan");
        plan.steps = vec![
            step(0, 0.0, Action::Move),
            step(1, 0.1, Action::Pick),
            step(2, 0.2, Action::Carry),
            step(3, 0.4, Action::Place),
        ];
        plan
    }

    #[test]
    fn frames_interpolate_between_steps() {
        let plan = plan();
        let f = frame_at(&plan, 0.75).expect("frame");
        assert_eq!(f.step, 1);
        assert!((f.end_effectors[0].x - 0.15).abs() < 1e-12);
        let end = frame_at(&plan, 99.0).expect("frame");
        assert!((end.end_effectors[0].x - 0.4).abs() < 1e-12);
    }

    #[test]
    fn lanes_group_equal_actions() {
        let segments = lane(&plan(), 0);
        let actions: Vec<Action> = segments.iter().map(|s| s.action).collect();
        assert_eq!(
            actions,
            [Action::Move, Action::Pick, Action::Carry, Action::Place]
        );
        assert_eq!(segments[1].delivery.as_deref(), Some("A"));
    }

    #[test]
    fn playback_loops_or_stops() {
        let mut p = Playback::default();
        p.advance(2.0, 1.5);
        assert_eq!(p.t_secs, 0.0);
        p.looping = false;
        p.advance(2.0, 1.5);
        assert_eq!(p.t_secs, 1.5);
        assert!(!p.playing);
    }
}
