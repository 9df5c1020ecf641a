//! The drawing primitives of the 3D view: coloured boxes (shaded per face) and line segments
//! in world space, the palette, and the back-to-front sort of the triangles.
//!
//! What a scene is drawn as is built from these in [`super::scene_geometry`]; both are kept
//! apart from the wgpu code so that tests can check what would be drawn without a GPU.

use glam::{DVec3, Vec3};

use super::render::Vertex;

/// An RGBA colour in gamma space with straight alpha, 0..1.
pub type Rgba = [f32; 4];

/// Colours of the scene's kinds of box, chosen to stay apart on a projector.
pub mod palette {
    use super::Rgba;
    /// Grippers.
    pub const GRIPPER: Rgba = [0.25, 0.5, 0.95, 1.0];
    /// Deliveries.
    pub const DELIVERY: Rgba = [0.95, 0.6, 0.15, 1.0];
    /// Obstacles.
    pub const OBSTACLE: Rgba = [0.55, 0.55, 0.6, 1.0];
    /// Buffer zones (hatched on their floor).
    pub const BUFFER: Rgba = [0.2, 0.65, 0.6, 1.0];
    /// The table top.
    pub const TABLE: Rgba = [0.82, 0.8, 0.76, 1.0];
    /// A box the validator or a reason points at.
    pub const PROBLEM: Rgba = [0.9, 0.15, 0.15, 1.0];
    /// Selection outline.
    pub const SELECTED: Rgba = [1.0, 0.95, 0.2, 1.0];
    /// Workspace bounds and grid.
    pub const BOUNDS: Rgba = [0.35, 0.35, 0.38, 0.9];
    /// Regions beyond the x faces, y faces, z faces.
    pub const REGION_AXES: [Rgba; 3] = [
        [0.9, 0.25, 0.25, 0.07],
        [0.25, 0.8, 0.3, 0.07],
        [0.3, 0.45, 0.95, 0.07],
    ];
}

/// Opacity of a target's ghost box.
pub const GHOST_ALPHA: f32 = 0.18;

/// Shading of the six faces (−x, +x, −y, +y, −z, +z): a fixed light from above and the front,
/// so that boxes read as boxes without a lighting model.
const FACE_SHADE: [f32; 6] = [0.78, 0.86, 0.7, 0.92, 0.55, 1.0];

/// One face of a box: two triangles, the face's rectangle (for culling and sorting) and its
/// layer (the table is drawn before everything else).
#[derive(Clone, Copy, Debug)]
struct Face {
    vertices: [Vertex; 6],
    min: Vec3,
    max: Vec3,
    normal: Vec3,
    layer: u8,
}

/// Triangles and lines of one frame of the view.
#[derive(Clone, Debug, Default)]
pub struct Geometry {
    faces: Vec<Face>,
    /// Line vertices, two per segment.
    pub lines: Vec<Vertex>,
}

fn v(p: Vec3, color: Rgba) -> Vertex {
    Vertex {
        position: p.to_array(),
        color,
    }
}

/// The eight corners of a box, bit 0 = x, bit 1 = y, bit 2 = z (0: min, 1: max).
fn corners(min: Vec3, max: Vec3) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        )
    })
}

/// Corner indices of each face, in the order of [`FACE_SHADE`] and [`FACE_NORMALS`].
const FACES: [[usize; 4]; 6] = [
    [0, 2, 6, 4],
    [1, 5, 7, 3],
    [0, 4, 5, 1],
    [2, 3, 7, 6],
    [0, 1, 3, 2],
    [4, 6, 7, 5],
];

/// Outward normals of the faces.
const FACE_NORMALS: [Vec3; 6] = [
    Vec3::NEG_X,
    Vec3::X,
    Vec3::NEG_Y,
    Vec3::Y,
    Vec3::NEG_Z,
    Vec3::Z,
];

/// Corner pairs of the twelve edges.
const EDGES: [[usize; 2]; 12] = [
    [0, 1],
    [2, 3],
    [4, 5],
    [6, 7],
    [0, 2],
    [1, 3],
    [4, 6],
    [5, 7],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];

/// Layer of the table: drawn first, under everything.
const FLOOR_LAYER: u8 = 0;
/// Layer of everything else: sorted back to front.
const SCENE_LAYER: u8 = 1;

impl Geometry {
    fn push_box(&mut self, min: DVec3, max: DVec3, color: Rgba, layer: u8) {
        let (lo, hi) = (min.as_vec3(), max.as_vec3());
        let c = corners(lo, hi);
        for ((face, shade), normal) in FACES.iter().zip(FACE_SHADE).zip(FACE_NORMALS) {
            let col = [
                color[0] * shade,
                color[1] * shade,
                color[2] * shade,
                color[3],
            ];
            let vertices =
                [face[0], face[1], face[2], face[0], face[2], face[3]].map(|i| v(c[i], col));
            let (fmin, fmax) = (
                c[face[0]].min(c[face[1]]).min(c[face[2]]).min(c[face[3]]),
                c[face[0]].max(c[face[1]]).max(c[face[2]]).max(c[face[3]]),
            );
            self.faces.push(Face {
                vertices,
                min: fmin,
                max: fmax,
                normal,
                layer,
            });
        }
    }

    /// A filled box from `min` to `max` (m), shaded per face.
    pub fn solid_box(&mut self, min: DVec3, max: DVec3, color: Rgba) {
        self.push_box(min, max, color, SCENE_LAYER);
    }

    /// A filled box drawn before everything else (the table).
    pub fn floor_box(&mut self, min: DVec3, max: DVec3, color: Rgba) {
        self.push_box(min, max, color, FLOOR_LAYER);
    }

    /// The twelve edges of a box.
    pub fn box_edges(&mut self, min: DVec3, max: DVec3, color: Rgba) {
        let c = corners(min.as_vec3(), max.as_vec3());
        for [a, b] in EDGES {
            self.lines.push(v(c[a], color));
            self.lines.push(v(c[b], color));
        }
    }

    /// A line segment.
    pub fn line(&mut self, a: DVec3, b: DVec3, color: Rgba) {
        self.lines.push(v(a.as_vec3(), color));
        self.lines.push(v(b.as_vec3(), color));
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.faces.len() * 2
    }

    /// The triangles that face `eye`, floor first, then back to front by the distance from
    /// the eye to each face's nearest point (painter's algorithm; boxes do not overlap, so
    /// their front faces sort correctly).
    pub fn sorted_triangles(&self, eye: Vec3) -> Vec<Vertex> {
        let mut order: Vec<(u8, f32, usize)> = self
            .faces
            .iter()
            .enumerate()
            .filter(|(_, f)| (eye - f.min).dot(f.normal) > 0.0 || (eye - f.max).dot(f.normal) > 0.0)
            .map(|(i, f)| {
                (
                    f.layer,
                    -(eye.clamp(f.min, f.max) - eye).length_squared(),
                    i,
                )
            })
            .collect();
        order.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        order
            .into_iter()
            .flat_map(|(_, _, i)| self.faces[i].vertices)
            .collect()
    }
}

/// The colour `c` with alpha `a`.
pub fn with_alpha(c: Rgba, a: f32) -> Rgba {
    [c[0], c[1], c[2], a]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_twelve_triangles_and_edges_sorted_far_first() {
        let mut g = Geometry::default();
        g.solid_box(DVec3::ZERO, DVec3::ONE, palette::DELIVERY);
        g.solid_box(DVec3::splat(5.0), DVec3::splat(6.0), palette::OBSTACLE);
        g.box_edges(DVec3::ZERO, DVec3::ONE, palette::SELECTED);
        assert_eq!(g.triangle_count(), 24);
        assert_eq!(g.lines.len(), 24);
        let sorted = g.sorted_triangles(Vec3::splat(-1.0));
        // Seen from a corner, three faces of each box face the eye.
        assert_eq!(sorted.len(), 2 * 3 * 2 * 3);
        // Seen from (-1,-1,-1), the far box comes first.
        assert!(sorted[0].position[0] >= 5.0);
        assert!(sorted[35].position[0] <= 1.0);
    }
}
