//! The orbit camera of the 3D view: it circles a target point, z up (the scene's frame).
//!
//! Everything is in metres and radians. The same matrices drive the wgpu shader, the labels
//! painted by egui and the mouse picking, so what the user clicks is what is drawn.

use glam::{Mat4, Vec2, Vec3, Vec4, Vec4Swizzles as _};
use serde::{Deserialize, Serialize};

/// Vertical field of view (rad).
const FOV_Y_RAD: f32 = 0.7;
/// Closest the camera may come to its target (m).
const MIN_DISTANCE_M: f32 = 0.05;
/// Farthest the camera may go (m).
const MAX_DISTANCE_M: f32 = 50.0;
/// Pitch stays short of the poles so that "up" stays defined (rad).
const MAX_PITCH_RAD: f32 = 1.5;
/// Orbit speed (rad per point dragged).
const ORBIT_RAD_PER_POINT: f32 = 0.008;
/// Zoom speed: the distance shrinks by a factor e per this many points scrolled (a browser's
/// wheel notch is about 50–100 points, so a notch is a tenth of the way or less).
const ZOOM_POINTS_PER_E: f32 = 1000.0;
/// Closest zoom, as a fraction of the distance at which the scene fits the view: a box of
/// the scene still fills the view, and the camera never dives into the table.
const CLOSEST_ZOOM_OF_FIT: f32 = 0.15;
/// Farthest zoom, as a multiple of the fitting distance: the scene stays a few hundred points
/// wide, never a dot.
const FARTHEST_ZOOM_OF_FIT: f32 = 4.0;
/// The view's width over its height before it has been drawn once.
const DEFAULT_ASPECT: f32 = 1.6;
/// A change of the view's width over height smaller than this is no change (a pixel's
/// rounding as panels settle).
const ASPECT_TOLERANCE: f32 = 0.01;

/// The standard views.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ViewPreset {
    /// Looking down the z axis.
    Top,
    /// Looking along +y (x to the right, z up).
    Front,
    /// Looking along −x (y to the right, z up).
    Side,
    /// From a corner above.
    Isometric,
}

impl ViewPreset {
    /// All presets, in the order of the toolbar.
    pub const ALL: [ViewPreset; 4] = [
        ViewPreset::Top,
        ViewPreset::Front,
        ViewPreset::Side,
        ViewPreset::Isometric,
    ];

    /// Button label.
    pub fn label(self) -> &'static str {
        match self {
            ViewPreset::Top => "Top",
            ViewPreset::Front => "Front",
            ViewPreset::Side => "Side",
            ViewPreset::Isometric => "Iso",
        }
    }

    /// (yaw, pitch) of the preset (rad).
    fn angles(self) -> (f32, f32) {
        use std::f32::consts::FRAC_PI_2;
        match self {
            ViewPreset::Top => (-FRAC_PI_2, MAX_PITCH_RAD),
            ViewPreset::Front => (-FRAC_PI_2, 0.0),
            ViewPreset::Side => (0.0, 0.0),
            ViewPreset::Isometric => (-2.2, 0.6),
        }
    }
}

/// An orbit camera.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// The point looked at (m).
    pub target: Vec3,
    /// Angle around z of the eye, seen from the target (rad).
    pub yaw_rad: f32,
    /// Elevation of the eye (rad).
    pub pitch_rad: f32,
    /// Eye–target distance (m).
    pub distance_m: f32,
    /// The distance at which the last fitted box filled the view (m); zoom stays within
    /// [`CLOSEST_ZOOM_OF_FIT`] and [`FARTHEST_ZOOM_OF_FIT`] of it. 0: never fitted.
    pub fit_distance_m: f32,
    /// The view's width over its height, as last drawn (`fit` sees the whole box across
    /// the narrower of the two angles of view).
    #[serde(skip)]
    pub aspect: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        let (yaw_rad, pitch_rad) = ViewPreset::Isometric.angles();
        Self {
            target: Vec3::new(0.4, 0.0, 0.1),
            yaw_rad,
            pitch_rad,
            distance_m: 1.4,
            fit_distance_m: 0.0,
            aspect: DEFAULT_ASPECT,
        }
    }
}

impl OrbitCamera {
    /// Looks at the box `[min, max]` from `preset`, far enough to see all of it.
    pub fn fit(&mut self, preset: ViewPreset, min: Vec3, max: Vec3) {
        let (yaw, pitch) = preset.angles();
        self.yaw_rad = yaw;
        self.pitch_rad = pitch;
        self.target = (min + max) * 0.5;
        self.distance_m = self.fitting_distance(min, max);
        self.fit_distance_m = self.distance_m;
    }

    /// The distance at which the box `[min, max]` fills the view, across the narrower of its
    /// two angles of view (a view narrower than tall sees less across than up).
    fn fitting_distance(&self, min: Vec3, max: Vec3) -> f32 {
        let radius = (max - min).length() * 0.5;
        let aspect = if self.aspect > 0.0 {
            self.aspect
        } else {
            DEFAULT_ASPECT
        };
        let half_tan = (FOV_Y_RAD * 0.5).tan() * aspect.min(1.0);
        (radius / half_tan * 1.1).clamp(MIN_DISTANCE_M, MAX_DISTANCE_M)
    }

    /// Tells the camera the view's shape as drawn. A camera still at its fitted distance (not
    /// zoomed since) is fitted again to `[min, max]` from where it looks: a first frame in a
    /// narrow window, or a panel dragged wider, never cuts the scene off.
    pub fn set_aspect(&mut self, aspect: f32, min: Vec3, max: Vec3) {
        if (self.aspect - aspect).abs() <= ASPECT_TOLERANCE {
            return;
        }
        let at_fit = self.fit_distance_m > 0.0
            && (self.distance_m - self.fit_distance_m).abs() <= self.fit_distance_m * 1e-4;
        self.aspect = aspect;
        if at_fit {
            self.distance_m = self.fitting_distance(min, max);
            self.fit_distance_m = self.distance_m;
        }
    }

    /// Eye position (m).
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        self.target + self.distance_m * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// Unit vector from the eye to the target.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye()).normalize_or_zero()
    }

    /// World to camera.
    pub fn view_from_world(&self) -> Mat4 {
        look_at_rh(self.eye(), self.target, Vec3::Z)
    }

    /// World to clip space (wgpu's depth range 0..1) for a viewport of `aspect` = w / h.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let near = (self.distance_m * 0.01).max(0.001);
        let far = self.distance_m * 20.0 + 10.0;
        perspective_rh(FOV_Y_RAD, aspect.max(1e-3), near, far) * self.view_from_world()
    }

    /// Orbits by a mouse drag of `delta` points.
    pub fn orbit(&mut self, delta: Vec2) {
        self.yaw_rad -= delta.x * ORBIT_RAD_PER_POINT;
        self.pitch_rad =
            (self.pitch_rad + delta.y * ORBIT_RAD_PER_POINT).clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
    }

    /// Pans by a drag of `delta` points in a viewport `height_points` tall.
    pub fn pan(&mut self, delta: Vec2, height_points: f32) {
        let metres_per_point =
            2.0 * self.distance_m * (FOV_Y_RAD * 0.5).tan() / height_points.max(1.0);
        let forward = self.forward();
        let right = forward.cross(Vec3::Z).normalize_or(Vec3::X);
        let up = right.cross(forward);
        self.target += (-delta.x * right + delta.y * up) * metres_per_point;
    }

    /// Zooms by a scroll of `scroll_points` (positive: closer).
    pub fn zoom(&mut self, scroll_points: f32) {
        let (closest, farthest) = if self.fit_distance_m > 0.0 {
            (
                (self.fit_distance_m * CLOSEST_ZOOM_OF_FIT).max(MIN_DISTANCE_M),
                (self.fit_distance_m * FARTHEST_ZOOM_OF_FIT).min(MAX_DISTANCE_M),
            )
        } else {
            (MIN_DISTANCE_M, MAX_DISTANCE_M)
        };
        self.distance_m =
            (self.distance_m * (-scroll_points / ZOOM_POINTS_PER_E).exp()).clamp(closest, farthest);
    }
}

/// Right-handed view matrix: the camera at `eye` looks at `center`, `up` is up.
fn look_at_rh(eye: Vec3, center: Vec3, up: Vec3) -> Mat4 {
    let f = (center - eye).normalize_or(Vec3::NEG_Z);
    let s = f.cross(up).normalize_or(Vec3::X);
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Right-handed perspective projection onto wgpu's clip space (depth 0 at `near`, 1 at `far`).
fn perspective_rh(fov_y_rad: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let h = 1.0 / (0.5 * fov_y_rad).tan();
    let w = h / aspect;
    let r = far / (near - far);
    Mat4::from_cols(
        Vec4::new(w, 0.0, 0.0, 0.0),
        Vec4::new(0.0, h, 0.0, 0.0),
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// A camera and the viewport it draws into: projection both ways.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    /// World to clip.
    pub clip_from_world: Mat4,
    /// Clip to world.
    pub world_from_clip: Mat4,
    /// Viewport origin (points).
    pub origin: Vec2,
    /// Viewport size (points).
    pub size: Vec2,
}

impl Projection {
    /// The projection of `camera` into a viewport at `origin` of `size` points.
    pub fn new(camera: &OrbitCamera, origin: Vec2, size: Vec2) -> Self {
        let clip_from_world = camera.clip_from_world(size.x / size.y.max(1.0));
        Self {
            clip_from_world,
            world_from_clip: clip_from_world.inverse(),
            origin,
            size,
        }
    }

    /// Screen position (points) and depth (0 near, 1 far) of `world`, or `None` behind the eye.
    pub fn to_screen(&self, world: Vec3) -> Option<(Vec2, f32)> {
        let clip = self.clip_from_world * world.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        let screen = self.origin
            + Vec2::new(
                (ndc.x + 1.0) * 0.5 * self.size.x,
                (1.0 - ndc.y) * 0.5 * self.size.y,
            );
        Some((screen, ndc.z))
    }

    /// The ray (origin, unit direction) through the screen point `screen` (points).
    pub fn ray(&self, screen: Vec2) -> (Vec3, Vec3) {
        let rel = (screen - self.origin) / self.size.max(Vec2::ONE);
        let ndc = Vec2::new(rel.x * 2.0 - 1.0, 1.0 - rel.y * 2.0);
        let near = self.world_from_clip.project_point3(ndc.extend(0.0));
        let far = self.world_from_clip.project_point3(ndc.extend(1.0));
        (near, (far - near).normalize_or(Vec3::NEG_Z))
    }
}

/// Distance along the ray to its first hit of the box `[min, max]`, if any (slab method).
pub fn ray_box(origin: Vec3, dir: Vec3, min: Vec3, max: Vec3) -> Option<f32> {
    let inv = dir.recip();
    let t1 = (min - origin) * inv;
    let t2 = (max - origin) * inv;
    let t_near = t1.min(t2).max_element();
    let t_far = t1.max(t2).min_element();
    (t_far >= t_near.max(0.0)).then_some(t_near.max(0.0))
}

/// Where the ray meets the plane through `point` with normal `normal`, if in front.
pub fn ray_plane(origin: Vec3, dir: Vec3, point: Vec3, normal: Vec3) -> Option<Vec3> {
    let denom = dir.dot(normal);
    if denom.abs() < 1e-6 {
        return None;
    }
    let t = (point - origin).dot(normal) / denom;
    (t > 0.0).then(|| origin + dir * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_through_a_projected_point_hits_it() {
        let camera = OrbitCamera::default();
        let projection = Projection::new(&camera, Vec2::new(10.0, 20.0), Vec2::new(800.0, 600.0));
        let p = Vec3::new(0.3, 0.1, 0.05);
        let (screen, depth) = projection.to_screen(p).expect("in front");
        assert!((0.0..1.0).contains(&depth));
        let (origin, dir) = projection.ray(screen);
        let closest = origin + dir * (p - origin).dot(dir);
        assert!((closest - p).length() < 1e-4, "{closest} vs {p}");
        let half = Vec3::splat(0.01);
        assert!(ray_box(origin, dir, p - half, p + half).is_some());
        assert!(ray_box(origin, dir, p + 10.0 * half, p + 12.0 * half).is_none());
    }

    /// Every corner of `[min, max]` on screen in a viewport of `size` points.
    fn all_corners_seen(camera: &OrbitCamera, min: Vec3, max: Vec3, size: Vec2) -> bool {
        let projection = Projection::new(camera, Vec2::ZERO, size);
        (0..8).all(|k| {
            let corner = Vec3::new(
                if k & 1 == 0 { min.x } else { max.x },
                if k & 2 == 0 { min.y } else { max.y },
                if k & 4 == 0 { min.z } else { max.z },
            );
            projection.to_screen(corner).is_some_and(|(s, _)| {
                s.x > -1.0 && s.x < size.x + 1.0 && s.y > -1.0 && s.y < size.y + 1.0
            })
        })
    }

    #[test]
    fn fit_sees_the_whole_box_in_wide_and_in_narrow_views() {
        let (min, max) = (Vec3::new(0.0, -0.3, 0.0), Vec3::new(0.8, 0.3, 0.4));
        // 800 × 600, and what is left between the side panels at 1280 × 800.
        for size in [Vec2::new(800.0, 600.0), Vec2::new(560.0, 640.0)] {
            let mut camera = OrbitCamera {
                aspect: size.x / size.y,
                ..OrbitCamera::default()
            };
            for preset in ViewPreset::ALL {
                camera.fit(preset, min, max);
                assert!(
                    all_corners_seen(&camera, min, max, size),
                    "{preset:?} {size}"
                );
            }
        }
    }

    #[test]
    fn zoom_stays_within_reach_of_the_fitted_scene() {
        let (min, max) = (Vec3::new(0.0, -0.3, 0.0), Vec3::new(0.8, 0.3, 0.4));
        let mut camera = OrbitCamera::default();
        camera.fit(ViewPreset::Isometric, min, max);
        let fitted = camera.distance_m;
        for _ in 0..50 {
            camera.zoom(-100.0);
        }
        assert!((camera.distance_m - fitted * FARTHEST_ZOOM_OF_FIT).abs() < 1e-4);
        for _ in 0..100 {
            camera.zoom(100.0);
        }
        assert!((camera.distance_m - fitted * CLOSEST_ZOOM_OF_FIT).abs() < 1e-4);
        // Five wheel notches out from the fit still show the whole scene, small.
        camera.fit(ViewPreset::Isometric, min, max);
        for _ in 0..5 {
            camera.zoom(-100.0);
        }
        assert!(all_corners_seen(&camera, min, max, Vec2::new(800.0, 600.0)));
    }
}
