//! Parameter values in generated code: `Default` from the descriptor's own complete params, and
//! (with the runtime's `std`) loading params from YAML at run time against the compiled structure.

use nbm_core::ir::Ir;
use nbm_core::literal::{self, Literal};
use nbm_core::values::ResolvedParams;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// `from_yaml` on the model and its params, and serde's `Deserialize` for the params, all from
/// the `params` schema; emitted only when the runtime has `std`.
pub fn from_values(ir: &Ir, name: &Ident, params_name: &Ident) -> TokenStream {
    let bending = (!ir.layout.bendings.is_empty())
        .then(|| quote! { bending: nbm::bending_params(values.bending.as_ref())?, });
    quote! {
        ::nbm_runtime::__private::with_std! {
            #[allow(clippy::all)]
            impl #params_name {
                /// Parameters from YAML: a bare `params` mapping, or a whole descriptor whose
                /// structure must be this model's.
                pub fn from_yaml(source: &str) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    let values = ::nbm_runtime::__private::load_params(source, Self::DESCRIPTOR)?;
                    Self::from_values(&values)
                }

                fn from_values(
                    values: &::nbm_runtime::__private::ResolvedParams,
                ) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    use ::nbm_runtime::__private as nbm;
                    ::core::result::Result::Ok(Self {
                        motor: ::core::clone::Clone::clone(&values.motor),
                        stations: nbm::array(&values.stations, "shaft stations")?,
                        cams: nbm::array(&values.cams, "cams")?,
                        mains: nbm::array(&values.mains, "main masses")?,
                        additionals: nbm::array(&values.additionals, "additional masses")?,
                        seats: nbm::array(&values.seats, "seats (compiled from the descriptor's `seat`s)")?,
                        #bending
                    })
                }

                const DESCRIPTOR: &'static str = #name::DESCRIPTOR;
            }

            impl #name {
                /// The model from YAML parameters: a bare `params` mapping, or a whole descriptor
                /// whose structure must be this model's.
                pub fn from_yaml(source: &str) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    ::core::result::Result::Ok(Self::new(#params_name::from_yaml(source)?)?)
                }
            }

            impl<'de> ::nbm_runtime::__private::serde::Deserialize<'de> for #params_name {
                fn deserialize<D>(deserializer: D) -> ::core::result::Result<Self, D::Error>
                where
                    D: ::nbm_runtime::__private::serde::Deserializer<'de>,
                {
                    let spec = ::nbm_runtime::__private::ParamsSpec::deserialize(deserializer)?;
                    let values = ::nbm_runtime::__private::resolve_params(&spec, Self::DESCRIPTOR)
                        .map_err(<D::Error as ::nbm_runtime::__private::serde::de::Error>::custom)?;
                    Self::from_values(&values)
                        .map_err(<D::Error as ::nbm_runtime::__private::serde::de::Error>::custom)
                }
            }
        }
    }
}

/// `Default` for the params struct, from the descriptor's own (complete) params: each record
/// written as the literal its definition gives, chains as the params struct's fixed-size arrays.
pub fn default_impl(ir: &Ir, params_name: &Ident, values: &ResolvedParams) -> TokenStream {
    let motor = values.motor.literal();
    let stations = values.stations.iter().map(Literal::literal);
    let cams = values.cams.iter().map(Literal::literal);
    let mains = values.mains.iter().map(Literal::literal);
    let additionals = values.additionals.iter().map(Literal::literal);
    let seats = values.seats.iter().map(Literal::literal);
    let bending = values
        .bending
        .as_ref()
        .filter(|_| !ir.layout.bendings.is_empty())
        .map(|bending| {
            let record = literal::path("BendingParams");
            let zeta = bending.zeta.literal();
            let stations = bending.stations.iter().map(Literal::literal);
            let shaft = bending.shaft.literal();
            quote! { bending: #record { zeta: #zeta, stations: [#(#stations),*], shaft: #shaft }, }
        });
    quote! {
        /// The parameters written in the descriptor.
        #[allow(clippy::all)]
        impl ::core::default::Default for #params_name {
            fn default() -> Self {
                Self {
                    motor: #motor,
                    stations: [#(#stations),*],
                    cams: [#(#cams),*],
                    mains: [#(#mains),*],
                    additionals: [#(#additionals),*],
                    seats: [#(#seats),*],
                    #bending
                }
            }
        }
    }
}
