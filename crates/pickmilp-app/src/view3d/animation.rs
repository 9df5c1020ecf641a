//! The plan's animation as one self-contained animated SVG, for slides: the view's picture at
//! evenly spaced instants of the plan, each shown in turn by SVG's own animation (SMIL, which
//! browsers and slide tools that embed SVG play without a script), with a legend of the
//! grippers' and the deliveries' colours and the time.
//!
//! Each instant is the whole picture ([`super::svg`]'s body with the playhead's frame), so what
//! plays is what the view draws, frame for frame; the price is size (about 20 kB a frame on
//! the bundled scenes), bounded by [`MAX_FRAMES`].

use std::fmt::Write as _;

use glam::Vec2;
use pickmilp::Scene;

use super::svg::{escape, hex, svg_body, svg_open};
use super::{delivery_color, gripper_color, Frame, Overlay, ViewOptions};

/// Frames per second of plan time: two per step of the paper's Δt = 0.5 s.
pub const FRAMES_PER_SECOND: f64 = 4.0;
/// The most frames an animation holds; a longer plan gets fewer per second.
pub const MAX_FRAMES: usize = 240;

/// The instants (s) the animation shows of a plan `duration_secs` long: evenly spaced from 0
/// to the end, both included.
pub fn frame_times(duration_secs: f64) -> Vec<f64> {
    let wanted = (duration_secs * FRAMES_PER_SECOND).ceil() as usize + 1;
    let n = wanted.clamp(1, MAX_FRAMES);
    if n == 1 {
        return vec![0.0];
    }
    (0..n)
        .map(|k| duration_secs * k as f64 / (n - 1) as f64)
        .collect()
}

/// A plan of `scene` `duration_secs` long, shown at each of its `frames` (the instant and the
/// positions then, as the playhead has them at the instants of [`frame_times`]), as an
/// animated SVG `size` points wide and high, as the view shows it with `options` and
/// `overlay` (whose frame is replaced at each instant), looping.
pub fn animated_svg(
    scene: &Scene,
    options: &ViewOptions,
    overlay: &mut Overlay<'_>,
    frames: &[(f64, Frame)],
    duration_secs: f64,
    size: Vec2,
) -> String {
    let n = frames.len();
    // Each frame holds for one frame's share of the loop; the last one too.
    let loop_secs = if n > 1 {
        duration_secs * n as f64 / (n - 1) as f64
    } else {
        1.0
    };
    let mut svg = svg_open(size);
    for (k, (t, frame)) in frames.iter().enumerate() {
        overlay.frame = Some(frame.clone());
        let (values, key_times) = visibility_keys(k, n);
        let _ = writeln!(
            svg,
            r#"<g visibility="{}"><animate attributeName="visibility" values="{values}" keyTimes="{key_times}" dur="{loop_secs:.3}s" repeatCount="indefinite" calcMode="discrete"/>"#,
            if k == 0 { "visible" } else { "hidden" },
        );
        svg.push_str(&svg_body(scene, options, overlay, size));
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="20" text-anchor="end" font-family="sans-serif" font-size="14" fill="#202030">t = {t:.2} s</text></g>"##,
            size.x - 10.0
        );
    }
    legend(&mut svg, scene, size);
    svg.push_str("</svg>\n");
    svg
}

/// The `values` and `keyTimes` that show frame `k` of `n` for its share of the loop only.
fn visibility_keys(k: usize, n: usize) -> (String, String) {
    let at = |i: usize| format!("{:.6}", i as f64 / n as f64);
    match (k, n) {
        (_, 1) => ("visible".into(), "0".into()),
        (0, _) => ("visible;hidden".into(), format!("0;{}", at(1))),
        (k, n) if k + 1 == n => ("hidden;visible".into(), format!("0;{}", at(k))),
        (k, _) => (
            "hidden;visible;hidden".into(),
            format!("0;{};{}", at(k), at(k + 1)),
        ),
    }
}

/// Each gripper's and delivery's colour and name, in the picture's bottom left corner.
fn legend(svg: &mut String, scene: &Scene, size: Vec2) {
    let entries: Vec<(String, eframe::egui::Color32)> = scene
        .end_effectors
        .iter()
        .enumerate()
        .map(|(i, e)| (format!("gripper {}", e.name), gripper_color(i)))
        .chain(
            scene
                .deliveries
                .iter()
                .enumerate()
                .map(|(j, d)| (format!("delivery {}", d.name), delivery_color(j))),
        )
        .collect();
    let top = size.y - 10.0 - 16.0 * entries.len() as f32;
    for (row, (name, color)) in entries.iter().enumerate() {
        let y = top + 16.0 * row as f32;
        let _ = writeln!(
            svg,
            r##"<rect x="10" y="{y:.1}" width="12" height="12" fill="{}"/><text x="28" y="{:.1}" font-family="sans-serif" font-size="12" fill="#282832">{}</text>"##,
            hex(*color),
            y + 10.0,
            escape(name)
        );
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn frames_cover_the_plan_evenly_and_are_capped() {
        let times = frame_times(15.0);
        assert_eq!(times.len(), 61);
        assert_eq!((times[0], times[60]), (0.0, 15.0));
        assert_eq!(frame_times(1000.0).len(), MAX_FRAMES);
        assert_eq!(frame_times(0.0), vec![0.0]);
    }

    #[test]
    fn each_frame_shows_for_its_share_only() {
        assert_eq!(
            visibility_keys(0, 4),
            ("visible;hidden".into(), "0;0.250000".into())
        );
        assert_eq!(
            visibility_keys(2, 4),
            ("hidden;visible;hidden".into(), "0;0.500000;0.750000".into())
        );
        assert_eq!(
            visibility_keys(3, 4),
            ("hidden;visible".into(), "0;0.750000".into())
        );
    }

    #[test]
    fn the_animation_plays_the_plan_frame_by_frame() {
        let scene = pickmilp::scene::presets::default_scene();
        let settings = crate::solve::job::SolveSettings {
            solver: pickmilp::SolverKind::Highs,
            ..Default::default()
        };
        let plan = pickmilp::solve(&scene, &settings.request(), &mut |_| {}).expect("solves");
        assert!(plan.verified);
        // One frame per step (the app's are the playhead's, `ui::timeline::frame_at`).
        let frames: Vec<(f64, Frame)> = plan
            .steps
            .iter()
            .map(|s| {
                let frame = Frame {
                    end_effectors: s.end_effectors.iter().map(|e| e.position).collect(),
                    deliveries: s.deliveries.clone(),
                    step: s.t,
                };
                (s.t as f64 * plan.dt, frame)
            })
            .collect();
        let duration = plan.steps.len().saturating_sub(1) as f64 * plan.dt;
        let options = ViewOptions::default();
        let mut overlay = Overlay {
            paths: crate::view3d::plan_paths(&plan),
            ..Overlay::default()
        };
        let size = Vec2::new(800.0, 600.0);
        let svg = animated_svg(&scene, &options, &mut overlay, &frames, duration, size);
        let n = frames.len();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<animate ").count(), n);
        assert_eq!(svg.matches("<g visibility=\"visible\">").count(), 1);
        // The frames differ where the plan moves: the first and the middle are not the same.
        let frames: Vec<&str> = svg.split("<g visibility=").skip(1).collect();
        assert_eq!(frames.len(), n);
        // What a frame draws, without its time label (which alone differs between frames).
        let body = |f: &str| {
            let drawn = f.split_once("/>").map_or("", |(_, b)| b);
            drawn
                .rsplit_once("<text")
                .map_or(drawn, |(b, _)| b)
                .to_owned()
        };
        assert_ne!(body(frames[0]), body(frames[n / 2]), "the boxes move");
        assert!(
            svg.contains("delivery A") && svg.contains("gripper gripper"),
            "a legend"
        );
    }
}
