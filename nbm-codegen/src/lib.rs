//! The code generator behind `nbm_model!`: compiles an n-BM descriptor (docs/model.md, "YAML
//! schema") into the source of a specialized, allocation-free model.
//!
//! A plain library over `proc-macro2`, not the compiler's `proc_macro`, so that it runs (and is
//! tested) outside a macro: `input` parses the macro tokens, `front` lowers either form (inline
//! tokens or a YAML file) into nbm-core's descriptor and IR, `emit` emits the model, and
//! `fallback` emits a stub next to the errors so user code does not drown in secondary errors.
//! Generated code names only `::nbm_runtime` paths.

mod emit;
mod fallback;
mod front;
mod input;

use std::path::Path;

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
