//! Any bytes through the scene parser and validator: never a panic; a scene that is accepted
//! survives a round trip through its JSON, passes validation again, and the checks that run
//! before every solve (`explain`, the size estimate) handle it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pickmilp::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = Scene::from_json(text) else {
        return;
    };
    let again = Scene::from_json(&scene.to_json()).expect("an accepted scene round-trips");
    assert_eq!(again, scene, "round trip changes the scene");
    scene.validate().expect("an accepted scene validates");
    let _ = pickmilp::why::explain::explain(&scene);
    let _ = pickmilp::formulation::estimated_columns(&scene);
    for held_chains in [false, true] {
        let _ = pickmilp::analysis::bounds::step_bounds(&scene, held_chains);
    }
});
