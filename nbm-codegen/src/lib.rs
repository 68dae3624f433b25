//! The code generator behind `nbm_model!`: compiles an n-BM descriptor (docs/model.md, "YAML
//! schema") into the source of a specialized, allocation-free model.
//!
//! A plain library over `proc-macro2`, not the compiler's `proc_macro`, so that it runs (and is
//! tested) outside a macro: `input` parses the macro tokens, `front` lowers either form (inline
//! tokens or a YAML file) into nbm-core's descriptor and IR, `emit` emits the model, and
//! `fallback` emits a stub next to the errors so user code does not drown in secondary errors.
//! Generated code names only `::nbm_runtime` paths.
//!
//! [`expand`] is the macro; [`generated_code`] shows a user the code the macro generates for a
//! descriptor, formatted.

mod emit;
mod fallback;
mod front;
mod input;

use std::fmt;
use std::path::Path;

pub use nbm_core::yaml::SourceError;
use proc_macro2::TokenStream;

/// The expansion of `nbm_model! { ... }` given the macro's `tokens`; descriptor file paths are
/// relative to `manifest_dir` (the user crate's CARGO_MANIFEST_DIR). Every error becomes a
/// `compile_error!` in the returned tokens.
pub fn expand(tokens: TokenStream, manifest_dir: &Path) -> TokenStream {
    let input: input::Input = match syn::parse2(tokens) {
        Ok(input) => input,
        Err(error) => return error.to_compile_error(),
    };
    match front::lower(&input, manifest_dir) {
        Ok(model) => emit::expand(&input.vis, &input.name, &model),
        Err(failure) => fallback::expand(&input, &failure),
    }
}

/// The code that `nbm_model! { pub struct <struct_name> = "<file>"; }` generates when the file
/// holds `descriptor_yaml`, formatted as Rust source: the model struct, its params struct, their
/// constants and methods, and `impl Model<N>`. Only the `include_bytes!` that makes cargo track
/// the descriptor file is left out.
///
/// ```
/// let descriptor = "de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]\n";
/// let code = nbm_codegen::generated_code("TwoBranch", descriptor)?;
/// assert!(code.contains("pub struct TwoBranch {"));
/// assert!(code.contains("impl ::nbm_runtime::Model<5> for TwoBranch {"));
/// # Ok::<(), nbm_codegen::GeneratedCodeError>(())
/// ```
pub fn generated_code(
    struct_name: &str,
    descriptor_yaml: &str,
) -> Result<String, GeneratedCodeError> {
    generated_code_in(struct_name, descriptor_yaml, None)
}

/// [`generated_code`] for a descriptor whose file is in `folder`, from which its lift table files
/// (`table: { file }`) are read (None: the descriptor is text, and naming one is an error).
/// Their `include_bytes!` is left out with the descriptor's.
pub fn generated_code_in(
    struct_name: &str,
    descriptor_yaml: &str,
    folder: Option<&Path>,
) -> Result<String, GeneratedCodeError> {
    let name: syn::Ident = syn::parse_str(struct_name)
        .map_err(|_| GeneratedCodeError::StructName(struct_name.to_owned()))?;
    let model =
        front::lower_yaml(descriptor_yaml, folder).map_err(GeneratedCodeError::Descriptor)?;
    let model = front::Lowered {
        files: Vec::new(),
        ..model
    };
    let tokens = emit::expand(&syn::parse_quote!(pub), &name, &model);
    let file = syn::parse2(tokens).expect("nbm-codegen: the generated code is Rust items");
    Ok(prettyplease::unparse(&file))
}

/// Why [`generated_code`] has no code to show.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GeneratedCodeError {
    /// The struct name is not a Rust identifier, or is a keyword.
    StructName(String),
    /// The descriptor does not compile: every error found, at its line and column.
    Descriptor(Vec<SourceError>),
}

impl fmt::Display for GeneratedCodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeneratedCodeError::StructName(name) => write!(
                f,
                "`{name}` cannot name the model: it must be a Rust identifier, not a keyword"
            ),
            GeneratedCodeError::Descriptor(errors) => {
                let lines: Vec<String> = errors.iter().map(SourceError::to_string).collect();
                f.write_str(&lines.join("\n"))
            }
        }
    }
}

impl std::error::Error for GeneratedCodeError {}
