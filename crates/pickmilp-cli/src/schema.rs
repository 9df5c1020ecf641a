//! `pickmilp schema`: the JSON Schema of the scene or plan format, generated from the core's
//! types (`pickmilp::plan::schema`); `docs/schemas/` holds the published copies, which a test
//! compares with this output.

use clap::ValueEnum;
use pickmilp::plan::schema;

/// Which format's schema.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum Format {
    /// `pickmilp-scene/1`.
    Scene,
    /// `pickmilp-plan/1`.
    Plan,
}

/// `schema`'s arguments.
#[derive(clap::Args)]
pub(crate) struct SchemaArgs {
    /// The format.
    #[arg(value_enum)]
    format: Format,
}

/// Prints the schema.
pub(crate) fn run(args: SchemaArgs) {
    let text = match args.format {
        Format::Scene => schema::scene_schema(),
        Format::Plan => schema::plan_schema(),
    };
    print!("{text}");
}
