//! What the macro emits when the descriptor is wrong: every error, plus a stub of the items so
//! that the user's code around the macro does not report errors of its own.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::front::Failure;
use crate::input::Input;

pub fn expand(input: &Input, failure: &Failure) -> TokenStream {
    let errors = failure.errors.iter().map(syn::Error::to_compile_error);
    let vis = &input.vis;
    let name = &input.name;
    let params = format_ident!("{}Params", name);
    let track = crate::emit::track_files(&failure.files);
    quote! {
        #(#errors)*
        #track
        #vis struct #name;
        #vis struct #params;
        impl #name {
            pub fn new(_: #params) -> ::core::result::Result<Self, ::nbm_runtime::ParamError> {
                ::core::unreachable!("the descriptor did not compile")
            }
        }
    }
}
