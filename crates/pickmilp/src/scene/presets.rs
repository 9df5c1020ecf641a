//! The bundled scenes of `crates/pickmilp/scenes/`, embedded so that the CLI and the app work without
//! any file next to them. The first is the default.

use crate::scene::{Scene, SceneError};

/// (name, JSON) of every bundled scene; the first is the default.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "two-deliveries-wall",
        include_str!("../../scenes/two-deliveries-wall.json"),
    ),
    (
        "one-delivery",
        include_str!("../../scenes/one-delivery.json"),
    ),
    (
        "three-deliveries",
        include_str!("../../scenes/three-deliveries.json"),
    ),
    (
        "two-grippers",
        include_str!("../../scenes/two-grippers.json"),
    ),
    ("tall-wall", include_str!("../../scenes/tall-wall.json")),
    ("low-shelf", include_str!("../../scenes/low-shelf.json")),
    ("swap", include_str!("../../scenes/swap.json")),
    ("ring", include_str!("../../scenes/ring.json")),
    (
        "lift-through",
        include_str!("../../scenes/lift-through.json"),
    ),
];

/// Name of the default scene.
pub const DEFAULT_PRESET: &str = "two-deliveries-wall";

/// The bundled scene called `name`, parsed and validated.
pub fn preset(name: &str) -> Option<Result<Scene, SceneError>> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, json)| Scene::from_json(json))
}

/// The default scene ([`DEFAULT_PRESET`]): the layout every generated instance shares.
pub fn default_scene() -> Scene {
    preset(DEFAULT_PRESET)
        .and_then(Result::ok)
        .expect("the bundled default scene is valid (every_preset_is_valid_and_described)")
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_preset_is_valid_and_described() {
        for (name, json) in super::PRESETS {
            let scene = crate::Scene::from_json(json).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!scene.description.is_empty(), "{name} has no description");
        }
    }
}
