//! Parsing and validation of scenes, with errors that name the field and the reason.

use glam::DVec3;

use super::{
    Scene, MAX_BUFFERS, MAX_DELIVERIES, MAX_END_EFFECTORS, MAX_GRASPS, MAX_OBSTACLES, MAX_STEPS,
    SCENE_FORMAT, SCENE_TOLERANCE_M,
};
use crate::geometry::Aabb;

/// What is wrong with a scene; tests and the app match on it, people read the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneErrorKind {
    /// The text is not JSON (the message has the line and column).
    Syntax,
    /// A field the format does not have.
    UnknownField,
    /// A field the format needs is absent.
    MissingField,
    /// A value of the wrong type or length (a string for a number, two coordinates for three).
    WrongType,
    /// `format` is not `pickmilp-scene/1`.
    Format,
    /// A number is NaN or infinite.
    NonFinite,
    /// A size, speed or time step that must be positive is not.
    NonPositive,
    /// A gripper so slow, or a time step so short, that crossing the workspace takes more than
    /// `MAX_CROSSING_STEPS` steps.
    TooSlow,
    /// A margin or weight that must not be negative is.
    Negative,
    /// `planning.steps` is zero or above [`MAX_STEPS`], or `planning.max_grasps` is zero or
    /// above [`MAX_GRASPS`].
    Steps,
    /// No gripper, no delivery, or more objects than the documented caps.
    Count,
    /// A name is empty or used twice.
    Name,
    /// The workspace's `min` is not below its `max` on every axis.
    Workspace,
    /// A box (at its start, target or fixed place) is not inside the workspace.
    OutsideWorkspace,
    /// Two boxes overlap at the start.
    Overlap,
    /// A target overlaps an obstacle or another target.
    TargetOverlap,
    /// A buffer zone neither stands on the table nor on top of an obstacle, or cuts into one.
    Buffer,
    /// The MILP this scene needs would exceed the documented size limit.
    TooLarge,
}

/// Why a scene was refused: the field (a path such as `deliveries[1].size`) and the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct SceneError {
    /// The kind of problem.
    pub kind: SceneErrorKind,
    /// Path of the offending field, `$` for the whole document.
    pub field: String,
    /// The reason, in words.
    pub message: String,
}

impl SceneError {
    fn new(kind: SceneErrorKind, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            kind,
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Deserialises the JSON, mapping serde's errors to field paths and kinds.
pub(super) fn parse(text: &str) -> Result<Scene, SceneError> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let scene: Scene = serde_path_to_error::deserialize(&mut deserializer).map_err(|err| {
        let path = err.path().to_string();
        let inner = err.into_inner();
        let (line, column) = (inner.line(), inner.column());
        let full = inner.to_string();
        let message = match full.rfind(" at line ") {
            Some(cut) => full[..cut].to_string(),
            None => full.clone(),
        };
        let field = if path.is_empty() || path == "." {
            "$".to_string()
        } else {
            path
        };
        let located = format!("{message} (line {line}, column {column})");
        match inner.classify() {
            serde_json::error::Category::Data => {
                let kind = if message.starts_with("unknown field") {
                    SceneErrorKind::UnknownField
                } else if message.starts_with("missing field") {
                    SceneErrorKind::MissingField
                } else {
                    SceneErrorKind::WrongType
                };
                SceneError::new(kind, field, located)
            }
            _ => SceneError::new(
                SceneErrorKind::Syntax,
                "$",
                format!("not valid JSON: {message} (line {line}, column {column})"),
            ),
        }
    })?;
    // Trailing characters after the document are a syntax error too.
    deserializer.end().map_err(|err| {
        SceneError::new(
            SceneErrorKind::Syntax,
            "$",
            format!(
                "not valid JSON: trailing characters (line {}, column {})",
                err.line(),
                err.column()
            ),
        )
    })?;
    Ok(scene)
}

fn finite(field: &str, v: DVec3) -> Result<(), SceneError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::new(
            SceneErrorKind::NonFinite,
            field,
            format!("{v} is not a finite vector"),
        ))
    }
}

fn positive(field: &str, v: DVec3, what: &str) -> Result<(), SceneError> {
    finite(field, v)?;
    if v.min_element() > 0.0 {
        Ok(())
    } else {
        Err(SceneError::new(
            SceneErrorKind::NonPositive,
            field,
            format!(
                "{what} must be positive on every axis, got [{}, {}, {}]",
                v.x, v.y, v.z
            ),
        ))
    }
}

/// A point in a message (m), to the tenth of a millimetre: `[0.4150, 0.1000, 0.0250]`, never
/// a double's noise (`0.41500000000000004`).
fn metres(v: DVec3) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v.x, v.y, v.z)
}

fn inside(field: &str, what: &str, b: &Aabb, scene: &Scene) -> Result<(), SceneError> {
    let ws = &scene.workspace;
    if b.is_inside(ws.min, ws.max, SCENE_TOLERANCE_M) {
        Ok(())
    } else {
        Err(SceneError::new(
            SceneErrorKind::OutsideWorkspace,
            field,
            format!(
                "{what} spans {}..{}, outside the workspace {}..{}",
                metres(b.min),
                metres(b.max),
                metres(ws.min),
                metres(ws.max)
            ),
        ))
    }
}

fn overlaps(a: &Aabb, b: &Aabb) -> bool {
    a.penetration_depth(b) > SCENE_TOLERANCE_M
}

/// Everything checked, in order: the first problem found is reported.
pub(super) fn validate(scene: &Scene) -> Result<(), SceneError> {
    if scene.format != SCENE_FORMAT {
        return Err(SceneError::new(
            SceneErrorKind::Format,
            "format",
            format!("expected \"{SCENE_FORMAT}\", got \"{}\"", scene.format),
        ));
    }
    // Counts first: they bound all later work.
    counts(scene)?;
    planning(&scene.planning)?;
    workspace(&scene.workspace)?;
    names(scene)?;
    grippers(scene)?;
    deliveries(scene)?;
    obstacles(scene)?;
    buffers(scene)?;
    inside_workspace(scene)?;
    start_overlaps(scene)?;
    targets(scene)?;
    buffer_supports(scene)
}

/// At least one gripper and one delivery, and no kind of object past its cap.
fn counts(scene: &Scene) -> Result<(), SceneError> {
    use SceneErrorKind as K;
    if scene.end_effectors.is_empty() {
        return Err(SceneError::new(
            K::Count,
            "end_effectors",
            "at least one gripper is needed",
        ));
    }
    if scene.deliveries.is_empty() {
        return Err(SceneError::new(
            K::Count,
            "deliveries",
            "at least one delivery is needed",
        ));
    }
    for (field, n, cap) in [
        (
            "end_effectors",
            scene.end_effectors.len(),
            MAX_END_EFFECTORS,
        ),
        ("deliveries", scene.deliveries.len(), MAX_DELIVERIES),
        ("obstacles", scene.obstacles.len(), MAX_OBSTACLES),
        ("buffers", scene.buffers.len(), MAX_BUFFERS),
    ] {
        if n > cap {
            return Err(SceneError::new(
                K::Count,
                field,
                format!("{n} given, at most {cap} are supported"),
            ));
        }
    }
    Ok(())
}

/// dt finite and positive, steps within their cap, α finite and not negative.
fn planning(p: &super::Planning) -> Result<(), SceneError> {
    use SceneErrorKind as K;
    if !p.dt.is_finite() {
        return Err(SceneError::new(
            K::NonFinite,
            "planning.dt",
            "must be a finite number",
        ));
    }
    if p.dt <= 0.0 {
        return Err(SceneError::new(
            K::NonPositive,
            "planning.dt",
            format!("must be positive, got {}", p.dt),
        ));
    }
    if p.steps == 0 || p.steps > MAX_STEPS {
        return Err(SceneError::new(
            K::Steps,
            "planning.steps",
            format!("must be between 1 and {MAX_STEPS}, got {}", p.steps),
        ));
    }
    if p.max_grasps == 0 || p.max_grasps > MAX_GRASPS {
        return Err(SceneError::new(
            K::Steps,
            "planning.max_grasps",
            format!("must be between 1 and {MAX_GRASPS}, got {}", p.max_grasps),
        ));
    }
    if !p.alpha.is_finite() {
        return Err(SceneError::new(
            K::NonFinite,
            "planning.alpha",
            "must be a finite number",
        ));
    }
    if p.alpha < 0.0 {
        return Err(SceneError::new(
            K::Negative,
            "planning.alpha",
            format!("must not be negative, got {}", p.alpha),
        ));
    }
    Ok(())
}

/// Finite corners, min below max on every axis.
fn workspace(ws: &super::Workspace) -> Result<(), SceneError> {
    finite("workspace.min", ws.min)?;
    finite("workspace.max", ws.max)?;
    if (ws.max - ws.min).min_element() <= 0.0 {
        return Err(SceneError::new(
            SceneErrorKind::Workspace,
            "workspace",
            "min must be below max on every axis",
        ));
    }
    Ok(())
}

/// Names non-empty and unique among every object.
fn names(scene: &Scene) -> Result<(), SceneError> {
    let mut seen = std::collections::HashSet::new();
    let all = scene
        .end_effectors
        .iter()
        .enumerate()
        .map(|(i, e)| (format!("end_effectors[{i}].name"), &e.name))
        .chain(
            scene
                .deliveries
                .iter()
                .enumerate()
                .map(|(j, d)| (format!("deliveries[{j}].name"), &d.name)),
        )
        .chain(
            scene
                .obstacles
                .iter()
                .enumerate()
                .map(|(k, o)| (format!("obstacles[{k}].name"), &o.name)),
        )
        .chain(
            scene
                .buffers
                .iter()
                .enumerate()
                .map(|(k, o)| (format!("buffers[{k}].name"), &o.name)),
        );
    for (field, name) in all {
        if name.trim().is_empty() {
            return Err(SceneError::new(
                SceneErrorKind::Name,
                field,
                "must not be empty",
            ));
        }
        if !seen.insert(name.as_str()) {
            return Err(SceneError::new(
                SceneErrorKind::Name,
                field,
                format!("\"{name}\" is used by another object"),
            ));
        }
    }
    Ok(())
}

/// The most steps one crossing of the workspace along an axis may take at a gripper's top
/// speed: far beyond any horizon (`planning.steps` ≤ [`MAX_STEPS`]), and small enough that the
/// step counts of the bounds, and their sums over every delivery and gripper, stay exact
/// integers far from overflow (a speed of 1e-300 m/s made a leg `usize::MAX` steps long).
pub const MAX_CROSSING_STEPS: f64 = 1e6;

/// Each gripper: positive size and speeds, a finite start, and fast enough to cross the
/// workspace in at most [`MAX_CROSSING_STEPS`] steps along every axis.
fn grippers(scene: &Scene) -> Result<(), SceneError> {
    let extent = scene.workspace.max - scene.workspace.min;
    let dt = scene.planning.dt;
    for (i, e) in scene.end_effectors.iter().enumerate() {
        positive(&format!("end_effectors[{i}].size"), e.size, "size")?;
        finite(&format!("end_effectors[{i}].start"), e.start)?;
        let field = format!("end_effectors[{i}].max_speed");
        positive(&field, e.max_speed, "max_speed")?;
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            let crossing = extent[a] / (e.max_speed[a] * dt);
            // Written so that NaN (from a refused dt, reported there) passes here.
            if crossing > MAX_CROSSING_STEPS {
                return Err(SceneError::new(
                    SceneErrorKind::TooSlow,
                    field,
                    format!(
                        "at {} m/s along {axis}, crossing the workspace takes {crossing:.3e} steps of planning.dt, more than the {MAX_CROSSING_STEPS:.0e} supported; give at least {:.3e} m/s",
                        e.max_speed[a],
                        extent[a] / (MAX_CROSSING_STEPS * dt)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Each delivery: positive size, finite start, target and margin, no negative margin.
fn deliveries(scene: &Scene) -> Result<(), SceneError> {
    for (j, d) in scene.deliveries.iter().enumerate() {
        positive(&format!("deliveries[{j}].size"), d.size, "size")?;
        finite(&format!("deliveries[{j}].start"), d.start)?;
        finite(&format!("deliveries[{j}].target"), d.target)?;
        finite(&format!("deliveries[{j}].margin"), d.margin)?;
        if d.margin.min_element() < 0.0 {
            return Err(SceneError::new(
                SceneErrorKind::Negative,
                format!("deliveries[{j}].margin"),
                format!("must not be negative, got {}", metres(d.margin)),
            ));
        }
    }
    Ok(())
}

/// Each obstacle: a finite centre, a positive size.
fn obstacles(scene: &Scene) -> Result<(), SceneError> {
    for (k, o) in scene.obstacles.iter().enumerate() {
        finite(&format!("obstacles[{k}].center"), o.center)?;
        positive(&format!("obstacles[{k}].size"), o.size, "size")?;
    }
    Ok(())
}

/// Each buffer zone: a finite centre, a positive size.
fn buffers(scene: &Scene) -> Result<(), SceneError> {
    for (k, z) in scene.buffers.iter().enumerate() {
        finite(&format!("buffers[{k}].center"), z.center)?;
        positive(&format!("buffers[{k}].size"), z.size, "size")?;
    }
    Ok(())
}

/// Each buffer zone stands on the table (the workspace's floor) or on top of an obstacle that
/// carries its whole footprint, and cuts into no obstacle: a delivery set down in it rests on
/// something and touches nothing.
fn buffer_supports(scene: &Scene) -> Result<(), SceneError> {
    for (k, zone) in scene.buffers.iter().enumerate() {
        let field = format!("buffers[{k}]");
        let (b, floor) = (zone.aabb(), zone.floor_z());
        if let Some(o) = scene.obstacles.iter().find(|o| overlaps(&b, &o.aabb())) {
            return Err(SceneError::new(
                SceneErrorKind::Buffer,
                field,
                format!(
                    "the buffer zone \"{}\" cuts into the obstacle \"{}\"",
                    zone.name, o.name
                ),
            ));
        }
        let on_table = (floor - scene.workspace.min.z).abs() <= SCENE_TOLERANCE_M;
        let on_obstacle = scene.obstacles.iter().any(|o| {
            let top = o.aabb();
            (top.max.z - floor).abs() <= SCENE_TOLERANCE_M
                && top.min.x <= b.min.x + SCENE_TOLERANCE_M
                && top.min.y <= b.min.y + SCENE_TOLERANCE_M
                && top.max.x >= b.max.x - SCENE_TOLERANCE_M
                && top.max.y >= b.max.y - SCENE_TOLERANCE_M
        });
        if !on_table && !on_obstacle {
            return Err(SceneError::new(
                SceneErrorKind::Buffer,
                format!("{field}.center"),
                format!(
                    "the buffer zone \"{}\" has its floor at z = {floor:.4} m: it must stand on the table (z = {:.4} m) or on top of an obstacle that carries its whole footprint",
                    zone.name, scene.workspace.min.z
                ),
            ));
        }
    }
    Ok(())
}

/// Every box inside the workspace: grippers, deliveries (start and target), obstacles.
fn inside_workspace(scene: &Scene) -> Result<(), SceneError> {
    for (i, e) in scene.end_effectors.iter().enumerate() {
        inside(
            &format!("end_effectors[{i}].start"),
            "the gripper",
            &e.start_box(),
            scene,
        )?;
    }
    for (j, d) in scene.deliveries.iter().enumerate() {
        inside(
            &format!("deliveries[{j}].start"),
            "the delivery",
            &d.start_box(),
            scene,
        )?;
        inside(
            &format!("deliveries[{j}].target"),
            "the delivery at its target",
            &d.target_box(),
            scene,
        )?;
    }
    for (k, o) in scene.obstacles.iter().enumerate() {
        inside(&format!("obstacles[{k}]"), "the obstacle", &o.aabb(), scene)?;
    }
    for (k, z) in scene.buffers.iter().enumerate() {
        inside(
            &format!("buffers[{k}]"),
            "the buffer zone",
            &z.aabb(),
            scene,
        )?;
    }
    Ok(())
}

/// No two objects overlap at the start.
fn start_overlaps(scene: &Scene) -> Result<(), SceneError> {
    let boxes: Vec<(String, &str, Aabb)> = scene
        .end_effectors
        .iter()
        .enumerate()
        .map(|(i, e)| {
            (
                format!("end_effectors[{i}].start"),
                e.name.as_str(),
                e.start_box(),
            )
        })
        .chain(scene.deliveries.iter().enumerate().map(|(j, d)| {
            (
                format!("deliveries[{j}].start"),
                d.name.as_str(),
                d.start_box(),
            )
        }))
        .chain(
            scene
                .obstacles
                .iter()
                .enumerate()
                .map(|(k, o)| (format!("obstacles[{k}]"), o.name.as_str(), o.aabb())),
        )
        .collect();
    for (a, (_, name_a, box_a)) in boxes.iter().enumerate() {
        for (field_b, name_b, box_b) in &boxes[a + 1..] {
            if overlaps(box_a, box_b) {
                return Err(SceneError::new(
                    SceneErrorKind::Overlap,
                    field_b.clone(),
                    format!(
                        "\"{name_b}\" overlaps \"{name_a}\" at the start by {:.4} m",
                        box_a.penetration_depth(box_b)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Targets clear of obstacles and of each other.
fn targets(scene: &Scene) -> Result<(), SceneError> {
    for (j, d) in scene.deliveries.iter().enumerate() {
        let target = d.target_box();
        for o in &scene.obstacles {
            if overlaps(&target, &o.aabb()) {
                return Err(SceneError::new(
                    SceneErrorKind::TargetOverlap,
                    format!("deliveries[{j}].target"),
                    format!(
                        "the target of \"{}\" overlaps the obstacle \"{}\"",
                        d.name, o.name
                    ),
                ));
            }
        }
        for other in &scene.deliveries[..j] {
            if overlaps(&target, &other.target_box()) {
                return Err(SceneError::new(
                    SceneErrorKind::TargetOverlap,
                    format!("deliveries[{j}].target"),
                    format!(
                        "the target of \"{}\" overlaps the target of \"{}\"",
                        d.name, other.name
                    ),
                ));
            }
        }
    }
    Ok(())
}
