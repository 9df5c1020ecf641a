//! A scene built in code, one box at a time, without filling every struct by hand: the way a
//! library user (a script generating tables, a test) writes a scene. [`SceneBuilder::build`]
//! validates it exactly as a scene file is validated, so a built scene is never trusted more
//! than a read one.

use glam::DVec3;

use super::{
    Buffer, Delivery, EndEffector, Obstacle, Planning, Scene, SceneError, Workspace,
    DEFAULT_MAX_GRASPS, SCENE_FORMAT,
};

/// The time step a built scene starts with (s): the bundled scenes' Δt.
pub const DEFAULT_DT_SECS: f64 = 0.5;
/// The step count a built scene starts with: 15 steps per delivery, the paper's N_stp for its
/// one-delivery figures, set when [`SceneBuilder::build`] runs unless
/// [`SceneBuilder::planning`] gave one.
pub const DEFAULT_STEPS_PER_DELIVERY: u64 = 15;

/// Builds a [`Scene`] step by step; see [`Scene::builder`].
///
/// ```
/// use glam::DVec3;
/// use pickmilp::Scene;
///
/// let scene = Scene::builder("one box past a post")
///     .workspace(DVec3::new(0.0, -0.3, 0.0), DVec3::new(0.8, 0.3, 0.4))
///     .gripper("gripper", DVec3::splat(0.04), DVec3::new(0.4, 0.0, 0.3), DVec3::new(0.4, 0.2, 0.2))
///     .delivery("A", DVec3::splat(0.05), DVec3::new(0.2, 0.1, 0.025), DVec3::new(0.6, -0.1, 0.025))
///     .obstacle("post", DVec3::new(0.4, 0.2, 0.05), DVec3::new(0.05, 0.05, 0.1))
///     .planning(0.5, 10)
///     .build()?;
/// assert_eq!(scene.deliveries.len(), 1);
///
/// // Bad input is an error that names the field, as for a scene file.
/// let err = Scene::builder("no gripper")
///     .workspace(DVec3::ZERO, DVec3::ONE)
///     .build()
///     .unwrap_err();
/// assert_eq!(err.field, "end_effectors");
/// # Ok::<(), pickmilp::SceneError>(())
/// ```
#[derive(Clone, Debug)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct SceneBuilder {
    scene: Scene,
    planning_given: bool,
}

impl Scene {
    /// A builder of a scene called `name`: an empty workspace of one cubic metre, no box, and
    /// the planning defaults ([`DEFAULT_DT_SECS`], [`DEFAULT_STEPS_PER_DELIVERY`] per delivery,
    /// α = 1).
    pub fn builder(name: impl Into<String>) -> SceneBuilder {
        SceneBuilder {
            scene: Scene {
                format: SCENE_FORMAT.to_string(),
                name: name.into(),
                description: String::new(),
                workspace: Workspace {
                    min: DVec3::ZERO,
                    max: DVec3::ONE,
                },
                end_effectors: Vec::new(),
                deliveries: Vec::new(),
                obstacles: Vec::new(),
                buffers: Vec::new(),
                planning: Planning {
                    dt: DEFAULT_DT_SECS,
                    steps: DEFAULT_STEPS_PER_DELIVERY,
                    alpha: 1.0,
                    max_grasps: DEFAULT_MAX_GRASPS,
                },
            },
            planning_given: false,
        }
    }
}

impl SceneBuilder {
    /// One sentence on what the scene shows.
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.scene.description = text.into();
        self
    }

    /// The workspace's two corners (m).
    pub fn workspace(mut self, min: DVec3, max: DVec3) -> Self {
        self.scene.workspace = Workspace { min, max };
        self
    }

    /// A gripper of full `size`, centred at `start` at t = 0, with a speed bound per axis
    /// (m, m, m/s).
    pub fn gripper(
        mut self,
        name: impl Into<String>,
        size: DVec3,
        start: DVec3,
        max_speed: DVec3,
    ) -> Self {
        self.scene.end_effectors.push(EndEffector {
            name: name.into(),
            size,
            start,
            max_speed,
        });
        self
    }

    /// A delivery of full `size` to carry from centre `start` to centre `target` (m), with no
    /// grasp margin; [`SceneBuilder::margin`] sets one.
    pub fn delivery(
        mut self,
        name: impl Into<String>,
        size: DVec3,
        start: DVec3,
        target: DVec3,
    ) -> Self {
        self.scene.deliveries.push(Delivery {
            name: name.into(),
            size,
            start,
            target,
            margin: DVec3::ZERO,
        });
        self
    }

    /// The grasp margin b^mgn of the delivery added last (m); nothing when there is none yet.
    pub fn margin(mut self, margin: DVec3) -> Self {
        if let Some(d) = self.scene.deliveries.last_mut() {
            d.margin = margin;
        }
        self
    }

    /// A fixed obstacle of full `size` centred at `center` (m).
    pub fn obstacle(mut self, name: impl Into<String>, center: DVec3, size: DVec3) -> Self {
        self.scene.obstacles.push(Obstacle {
            name: name.into(),
            center,
            size,
        });
        self
    }

    /// A buffer zone of full `size` centred at `center` (m), where deliveries may be set down.
    pub fn buffer(mut self, name: impl Into<String>, center: DVec3, size: DVec3) -> Self {
        self.scene.buffers.push(Buffer {
            name: name.into(),
            center,
            size,
        });
        self
    }

    /// The time step Δt (s) and the number of steps N_stp.
    pub fn planning(mut self, dt_secs: f64, steps: u64) -> Self {
        self.scene.planning.dt = dt_secs;
        self.scene.planning.steps = steps;
        self.planning_given = true;
        self
    }

    /// α of the distance weights (Eq. 29).
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.scene.planning.alpha = alpha;
        self
    }

    /// The scene, validated as a scene file is ([`Scene::validate`]).
    pub fn build(mut self) -> Result<Scene, SceneError> {
        if !self.planning_given {
            let deliveries = self.scene.deliveries.len().max(1) as u64;
            self.scene.planning.steps = DEFAULT_STEPS_PER_DELIVERY * deliveries;
        }
        self.scene.validate()?;
        Ok(self.scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_built_scene_is_the_bundled_one_it_copies() {
        let bundled = crate::scene::presets::preset("one-delivery")
            .and_then(Result::ok)
            .expect("bundled");
        let d = &bundled.deliveries[0];
        let e = &bundled.end_effectors[0];
        let o = &bundled.obstacles[0];
        let built = Scene::builder(bundled.name.clone())
            .description(bundled.description.clone())
            .workspace(bundled.workspace.min, bundled.workspace.max)
            .gripper(e.name.clone(), e.size, e.start, e.max_speed)
            .delivery(d.name.clone(), d.size, d.start, d.target)
            .margin(d.margin)
            .obstacle(o.name.clone(), o.center, o.size)
            .planning(bundled.planning.dt, bundled.planning.steps)
            .alpha(bundled.planning.alpha)
            .build()
            .expect("valid");
        assert_eq!(built, bundled);
    }

    /// A unit workspace with one gripper above it and box A to carry along x.
    fn one_box(name: &str) -> SceneBuilder {
        Scene::builder(name)
            .gripper(
                "g",
                DVec3::splat(0.04),
                DVec3::new(0.5, 0.5, 0.8),
                DVec3::splat(0.2),
            )
            .delivery(
                "A",
                DVec3::splat(0.05),
                DVec3::new(0.2, 0.2, 0.025),
                DVec3::new(0.8, 0.2, 0.025),
            )
    }

    #[test]
    fn the_default_horizon_grows_with_the_deliveries() {
        let built = one_box("two")
            .delivery(
                "B",
                DVec3::splat(0.05),
                DVec3::new(0.2, 0.8, 0.025),
                DVec3::new(0.8, 0.8, 0.025),
            )
            .build()
            .expect("valid");
        assert_eq!(built.planning.steps, 2 * DEFAULT_STEPS_PER_DELIVERY);
    }

    #[test]
    fn a_built_scene_is_validated() {
        let err = one_box("overlap")
            .obstacle("wall", DVec3::new(0.2, 0.2, 0.05), DVec3::splat(0.1))
            .build()
            .expect_err("the obstacle covers the delivery's start");
        assert!(
            err.field.starts_with("obstacles") || err.field.starts_with("deliveries"),
            "{err}"
        );
    }
}
