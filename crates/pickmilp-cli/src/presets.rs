//! `pickmilp presets`: the bundled scenes.

use pickmilp::scene::presets::PRESETS;
use pickmilp::scene::Scene;

/// Lists each bundled scene with its description.
pub(crate) fn run() {
    for (name, json) in PRESETS {
        let description = Scene::from_json(json)
            .map(|s| s.description)
            .unwrap_or_default();
        println!("{name:22} {description}");
    }
}
