//! JSON Schemas of `pickmilp-scene/1` and `pickmilp-plan/1`, generated from the types that read
//! and write them, so that the schemas cannot drift from what the parser accepts: the serde
//! attributes (defaults, renames, unknown fields refused) are what the schemas say.
//!
//! A schema is the format's structure only. What a scene must also satisfy (boxes inside the
//! workspace, no overlaps, sizes positive, speeds fast enough) is [`crate::Scene::validate`]'s,
//! with an error naming the field; the schema's descriptions are the types' doc comments.

use schemars::generate::SchemaSettings;
use schemars::JsonSchema;

use crate::plan::{Plan, PLAN_FORMAT};
use crate::scene::{Scene, SCENE_FORMAT};

/// Which side of a format a schema describes.
#[derive(Clone, Copy)]
enum Side {
    /// What the parser accepts (a scene: the defaults it fills in are optional).
    Read,
    /// What the program writes (a plan: every field it always writes is required).
    Written,
}

/// The JSON Schema (draft 2020-12) of `T` as `side` sees it, titled after its format, as
/// pretty JSON text.
fn schema_of<T: JsonSchema>(format: &str, id: &str, side: Side) -> String {
    let settings = SchemaSettings::draft2020_12();
    let settings = match side {
        Side::Read => settings.for_deserialize(),
        Side::Written => settings.for_serialize(),
    };
    let generator = settings.into_generator();
    let mut schema = generator.into_root_schema_for::<T>().to_value();
    schema["$id"] = id.into();
    schema["title"] = format.into();
    // The format tag is one string, not any (the parser refuses any other).
    schema["properties"]["format"]["const"] = format.into();
    // Serialising a JSON value cannot fail.
    serde_json::to_string_pretty(&schema).unwrap_or_default() + "\n"
}

/// The file name the scene format's schema is published under (`docs/schemas/`, the web build).
pub const SCENE_SCHEMA_FILE: &str = "pickmilp-scene-1.schema.json";
/// The file name the plan format's schema is published under.
pub const PLAN_SCHEMA_FILE: &str = "pickmilp-plan-1.schema.json";

/// The JSON Schema of [`SCENE_FORMAT`] files, as the parser reads them (what may be left out
/// is optional).
pub fn scene_schema() -> String {
    schema_of::<Scene>(SCENE_FORMAT, SCENE_SCHEMA_FILE, Side::Read)
}

/// The JSON Schema of [`PLAN_FORMAT`] files, as `pickmilp solve` writes them (every field it
/// always writes is required, `null` where there is no value).
pub fn plan_schema() -> String {
    schema_of::<Plan>(PLAN_FORMAT, PLAN_SCHEMA_FILE, Side::Written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scene_schema_refuses_unknown_fields_and_names_the_required_ones() {
        let schema: serde_json::Value = serde_json::from_str(&scene_schema()).expect("json");
        assert_eq!(schema["additionalProperties"], false);
        let required: Vec<&str> = schema["required"]
            .as_array()
            .expect("required")
            .iter()
            .filter_map(|v| v.as_str())
            .collect();
        for field in [
            "format",
            "name",
            "workspace",
            "end_effectors",
            "deliveries",
            "planning",
        ] {
            assert!(required.contains(&field), "{field} in {required:?}");
        }
        assert!(
            !required.contains(&"obstacles"),
            "obstacles default to none"
        );
        assert_eq!(schema["properties"]["format"]["const"], SCENE_FORMAT);
        let size = &schema["$defs"]["Delivery"]["properties"]["size"];
        assert_eq!(size["minItems"], 3, "{size}");
        assert_eq!(size["maxItems"], 3, "{size}");
    }
}
