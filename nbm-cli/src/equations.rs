//! `nbm equations`: the symbolic model of a descriptor, as text, LaTeX or Mathematica input.

use nbm_core::ir::Ir;
use nbm_core::symbolic::{self, Format};

use crate::args::Args;
use crate::{model, Failure};

pub fn run(raw: &[String]) -> Result<(), Failure> {
    let args = Args::parse(raw, &["format"], &[])?;
    let path = args.single_positional("the model file MODEL.yaml")?;
    let format = match args.text("format").unwrap_or("text") {
        "text" => Format::Text,
        "latex" => Format::Latex,
        "mathematica" => Format::Mathematica,
        other => {
            return Err(format!("unknown format {other:?}: use text, latex or mathematica").into())
        }
    };
    // The equations depend on the structure only: parameters may be missing.
    let loaded = nbm_core::yaml::load(&model::read(path)?)
        .map_err(|errors| model::source_errors(path, &errors))?;
    print!("{}", symbolic::render(&Ir::new(loaded.layout), format));
    Ok(())
}
