//! `nbm_model!`: compiles an n-BM descriptor (SPEC §7) into a specialized, allocation-free model.
//!
//! The crate stays thin: `input` parses the macro tokens, `front` lowers either form (inline
//! tokens or a YAML file) into nbm-core's descriptor and IR, `expand` emits the model, and
//! `fallback` emits a stub next to the errors so user code does not drown in secondary errors.
//! Use it through `nbm_runtime::nbm_model!`; generated code names only `::nbm_runtime` paths.

mod expand;
mod fallback;
mod front;
mod input;
mod values;

use proc_macro::TokenStream;

/// Compiles a descriptor into a model struct implementing `nbm_runtime::Model<N>`.
///
/// ```ignore
/// nbm_model! { pub struct Camshaft16 = "models/camshaft16.yaml"; }   // relative to CARGO_MANIFEST_DIR
/// nbm_model! { pub struct TwoBranch { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]] } }
/// ```
#[proc_macro]
pub fn nbm_model(tokens: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(tokens as input::Input);
    match front::lower(&input) {
        Ok(model) => expand::expand(&input, &model),
        Err(failure) => fallback::expand(&input, &failure),
    }
    .into()
}
