//! `nbm equations`: the symbolic model of a descriptor, as text, LaTeX or Mathematica input.

use nbm_core::ir::Ir;
use nbm_core::symbolic::{self, Format};

use crate::{model, output, Failure};

pub const USAGE: &str = "nbm equations MODEL.yaml [--format text|latex|mathematica]";

/// Prints the symbolic model: element forces, the residual and Mj, Mb, Mc, Feq entry by entry.
///
/// Needs the structure only: parameters may be missing.
#[derive(clap::Args)]
#[command(override_usage = USAGE)]
pub struct Args {
    /// The descriptor
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// How the equations are written
    #[arg(long, value_enum, default_value_t = Notation::Text)]
    format: Notation,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Notation {
    /// Plain text
    Text,
    /// LaTeX, in aligned environments
    Latex,
    /// Mathematica input
    Mathematica,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let format = match args.format {
        Notation::Text => Format::Text,
        Notation::Latex => Format::Latex,
        Notation::Mathematica => Format::Mathematica,
    };
    let path = &args.model;
    // The equations depend on the structure only: parameters may be missing.
    let loaded = nbm_core::yaml::load_in(&model::read(path)?, std::path::Path::new(path).parent())
        .map_err(|errors| model::source_errors(path, &errors))?;
    output::stdout(format_args!(
        "{}",
        symbolic::render(&Ir::new(loaded.layout, &loaded.contacts), format)
    ));
    Ok(())
}
