//! `nbm codegen`: the Rust code `nbm_model!` generates for a descriptor, formatted.

use nbm_codegen::{generated_code_in, GeneratedCodeError};

use crate::{model, output, Failure};

pub const USAGE: &str = "nbm codegen MODEL.yaml [--name NAME]";

/// Prints the Rust code that `nbm_model! { pub struct NAME = "MODEL.yaml"; }` generates: the model
/// struct, its params struct, their constants and methods, and `impl Model<N>`.
///
/// Needs the structure only: parameters may be missing (there is then no `Default`).
#[derive(clap::Args)]
#[command(override_usage = USAGE)]
pub struct Args {
    /// The descriptor
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// The model struct's name
    #[arg(long, value_name = "NAME", default_value = "Model")]
    name: String,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let path = &args.model;
    match generated_code_in(
        &args.name,
        &model::read(path)?,
        std::path::Path::new(path).parent(),
    ) {
        Ok(code) => {
            output::stdout(format_args!("{code}"));
            Ok(())
        }
        Err(GeneratedCodeError::Descriptor(errors)) => Err(model::source_errors(path, &errors)),
        Err(error) => Err(Failure::Usage(error.to_string())),
    }
}
