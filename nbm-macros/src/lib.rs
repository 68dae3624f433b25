//! `nbm_model!`: compiles an n-BM descriptor (docs/model.md, "YAML schema") into a specialized,
//! allocation-free model.
//!
//! A shim over nbm-codegen, which holds the code generator as a plain library: this crate only
//! converts between `proc_macro` and `proc_macro2` tokens and tells the generator where descriptor
//! paths start. Use it through `nbm_runtime::nbm_model!`; generated code names only
//! `::nbm_runtime` paths.

use std::path::PathBuf;

use proc_macro::TokenStream;

/// Tests run the macro from a copied crate (trybuild); this variable, when set, replaces
/// CARGO_MANIFEST_DIR as the base of descriptor paths.
const MANIFEST_DIR_OVERRIDE: &str = "NBM_MANIFEST_DIR";

/// Compiles a descriptor into a model struct implementing `nbm_runtime::Model<N>`.
///
/// ```ignore
/// nbm_model! { pub struct Camshaft16 = "models/camshaft16.yaml"; }   // relative to CARGO_MANIFEST_DIR
/// nbm_model! { pub struct TwoBranch { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]] } }
/// ```
#[proc_macro]
pub fn nbm_model(tokens: TokenStream) -> TokenStream {
    let manifest_dir = std::env::var_os(MANIFEST_DIR_OVERRIDE)
        .or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"))
        .map(PathBuf::from)
        .unwrap_or_default();
    nbm_codegen::expand(tokens.into(), &manifest_dir).into()
}
