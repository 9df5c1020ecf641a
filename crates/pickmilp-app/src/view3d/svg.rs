//! The 3D view as an SVG picture, for slides and papers: the same triangles and lines the view
//! draws (back to front, as the renderer does), the plan's paths and the names, projected with
//! the view's own camera, as vector shapes that stay sharp at any size.

use std::fmt::Write as _;

use eframe::egui::Color32;
use glam::{Vec2, Vec3};
use pickmilp::Scene;

use super::camera::Projection;
use super::geometry::Rgba;
use super::labels::label_anchors;
use super::render::Vertex;
use super::scene_geometry::build_geometry;
use super::{Overlay, ViewOptions, BACKGROUND};

/// The picture of `scene` as the view shows it with `options` and `overlay`, `size` points wide
/// and high (no selection or hover: a picture shows the scene, not the pointer).
pub fn view_svg(scene: &Scene, options: &ViewOptions, overlay: &Overlay<'_>, size: Vec2) -> String {
    let mut svg = svg_open(size);
    svg.push_str(&svg_body(scene, options, overlay, size));
    svg.push_str("</svg>\n");
    svg
}

/// The picture's opening tag, `size` points wide and high, and its background.
pub(super) fn svg_open(size: Vec2) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#,
        w = size.x,
        h = size.y
    );
    let _ = writeln!(
        svg,
        r#"<rect width="100%" height="100%" fill="{}"/>"#,
        hex(BACKGROUND)
    );
    svg
}

/// Everything the view draws of `scene` with `options` and `overlay`, as SVG elements: the
/// faces back to front, the lines, the paths and the names.
pub(super) fn svg_body(
    scene: &Scene,
    options: &ViewOptions,
    overlay: &Overlay<'_>,
    size: Vec2,
) -> String {
    let projection = Projection::new(&options.camera, Vec2::ZERO, size);
    let geometry = build_geometry(scene, options, None, None, overlay);
    let mut svg = String::new();
    let screen = |v: &Vertex| {
        projection
            .to_screen(Vec3::from_array(v.position))
            .map(|(s, _)| s)
    };
    for triangle in geometry
        .sorted_triangles(options.camera.eye())
        .chunks_exact(3)
    {
        let points: Option<Vec<Vec2>> = triangle.iter().map(screen).collect();
        let Some(points) = points else { continue };
        // Opaque faces get an outline of their own colour, which closes the hairline seams
        // that anti-aliasing leaves between two triangles of a face.
        let color = triangle[0].color;
        let seam = if color[3] >= 1.0 {
            format!(r#" {} stroke-width="0.6""#, paint("stroke", color))
        } else {
            String::new()
        };
        let _ = writeln!(
            svg,
            r#"<polygon points="{}" {}{seam}/>"#,
            points_attr(&points),
            paint("fill", color)
        );
    }
    for line in geometry.lines.chunks_exact(2) {
        let (Some(a), Some(b)) = (screen(&line[0]), screen(&line[1])) else {
            continue;
        };
        let _ = writeln!(
            svg,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke-width="1" {}/>"#,
            a.x,
            a.y,
            b.x,
            b.y,
            paint("stroke", line[0].color)
        );
    }
    if options.paths {
        paths(&mut svg, &projection, overlay);
    }
    if options.labels {
        for (text, top, color) in label_anchors(scene, overlay) {
            let Some((s, _)) = projection.to_screen(top.as_vec3()) else {
                continue;
            };
            let _ = writeln!(
                svg,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-family="sans-serif" font-size="13" fill="{}">{}</text>"#,
                s.x,
                s.y,
                hex(color),
                escape(&text)
            );
        }
    }
    svg
}

/// The paths as polylines, a dot at each step of a gripper's (the compared models' paths
/// first, each in its model's colour), as the view draws them (`labels::draw_paths`).
fn paths(svg: &mut String, projection: &Projection, overlay: &Overlay<'_>) {
    for path in overlay.compared_paths.iter().chain(&overlay.paths) {
        let points: Vec<Vec2> = path
            .points
            .iter()
            .filter_map(|p| projection.to_screen(p.as_vec3()))
            .map(|(s, _)| s)
            .collect();
        let color = path.color;
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-opacity="{:.3}" stroke-width="{}"/>"#,
            points_attr(&points),
            hex(color),
            f32::from(color.a()) / 255.0,
            path.width
        );
        if !path.dots {
            continue;
        }
        for p in points {
            let _ = writeln!(
                svg,
                r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{}"/>"#,
                p.x,
                p.y,
                hex(color)
            );
        }
    }
}

/// `x,y x,y …`.
fn points_attr(points: &[Vec2]) -> String {
    points
        .iter()
        .map(|p| format!("{:.2},{:.2}", p.x, p.y))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `fill="#rrggbb" fill-opacity="a"` (or `stroke…`) for a gamma-space colour.
fn paint(attribute: &str, color: Rgba) -> String {
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!(
        r##"{attribute}="#{:02x}{:02x}{:02x}" {attribute}-opacity="{:.3}""##,
        byte(color[0]),
        byte(color[1]),
        byte(color[2]),
        color[3].clamp(0.0, 1.0)
    )
}

/// `#rrggbb`.
pub(super) fn hex(color: Color32) -> String {
    format!("#{:02x}{:02x}{:02x}", color.r(), color.g(), color.b())
}

/// Text with XML's special characters escaped.
pub(super) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view3d::Overlay;

    fn overlay() -> Overlay<'static> {
        Overlay {
            problem: None,
            reason_items: vec![],
            formulation: None,
            frame: None,
            compared_paths: vec![],
            paths: vec![crate::view3d::PathLine {
                color: crate::view3d::gripper_color(0),
                points: vec![
                    glam::DVec3::new(0.1, 0.0, 0.2),
                    glam::DVec3::new(0.3, 0.0, 0.2),
                ],
                width: 2.0,
                dots: true,
            }],
            highlight_items: vec![],
            highlight_pairs: vec![],
            relaxed_regions: None,
            wgpu: false,
        }
    }

    #[test]
    fn the_picture_holds_every_face_the_view_draws_and_escapes_names() {
        let mut scene = pickmilp::scene::presets::default_scene();
        scene.obstacles[0].name = "wall <&>".into();
        let options = ViewOptions::default();
        let overlay = overlay();
        let svg = view_svg(&scene, &options, &overlay, Vec2::new(800.0, 600.0));
        let geometry = build_geometry(&scene, &options, None, None, &overlay);
        let faces = geometry.sorted_triangles(options.camera.eye()).len() / 3;
        assert!(faces > 0);
        assert_eq!(svg.matches("<polygon").count(), faces);
        assert_eq!(svg.matches("<line").count(), geometry.lines.len() / 2);
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains("wall &lt;&amp;&gt;"), "names escaped");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }
}
