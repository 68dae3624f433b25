//! Parameter records written as Rust expressions, for the macro to put a descriptor's own
//! parameters into generated code (feature `tokens`). Generated code reaches the records through
//! the runtime's re-export of [`crate::values`].

use alloc::vec::Vec;
use nalgebra::DMatrix;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::values::{ContactLaw, Law, SupportKind};

/// A value as an expression that builds it in generated code.
pub trait Literal {
    fn literal(&self) -> TokenStream;
}

/// The path of the record type `name` as generated code names it.
pub fn path(name: &str) -> TokenStream {
    let name = Ident::new(name, Span::call_site());
    quote! { ::nbm_runtime::__private::values::#name }
}

/// Non-finite values (YAML's `.nan`, `.inf`) become constants, so that the model's constructor
/// reports them by element instead of the macro failing.
impl Literal for f64 {
    fn literal(&self) -> TokenStream {
        if self.is_nan() {
            quote! { ::core::f64::NAN }
        } else if *self == f64::INFINITY {
            quote! { ::core::f64::INFINITY }
        } else if *self == f64::NEG_INFINITY {
            quote! { ::core::f64::NEG_INFINITY }
        } else {
            quote! { #self }
        }
    }
}

impl<T: Literal> Literal for Vec<T> {
    fn literal(&self) -> TokenStream {
        let items = self.iter().map(Literal::literal);
        quote! { ::nbm_runtime::__private::Vec::from([#(#items),*]) }
    }
}

impl Literal for DMatrix<f64> {
    fn literal(&self) -> TokenStream {
        let (rows, columns) = self.shape();
        let entries = self
            .transpose()
            .iter()
            .map(Literal::literal)
            .collect::<Vec<_>>();
        quote! {
            ::nbm_runtime::nalgebra::DMatrix::from_row_slice(#rows, #columns, &[#(#entries),*])
        }
    }
}

/// An enum of unit variants, written by its variant's name.
macro_rules! unit_enum_literal {
    ($($name:ident),*) => {$(
        impl Literal for $name {
            fn literal(&self) -> TokenStream {
                let enum_path = path(stringify!($name));
                let variant = Ident::new(&alloc::format!("{self:?}"), Span::call_site());
                quote! { #enum_path::#variant }
            }
        }
    )*};
}
unit_enum_literal!(ContactLaw, Law, SupportKind);
