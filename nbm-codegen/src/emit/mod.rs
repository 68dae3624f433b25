//! Emitting the model: the struct, its parameters, validation, and `impl Model<N>` as straight-line
//! code over structural nonzeros only, read off the IR.
//!
//! Compile time is kept linear in the number of branches (`scripts/compile-times.sh`): a dense
//! bending block is a loop over the K and B tables ([`bending::BENDING_LOOP_MIN`]), large models
//! split every method into `#[inline(never)]` parts of a bounded number of branches
//! ([`split::BRANCHES_PER_PART`]), `new` validates each kind of element in a loop, and no
//! expression or array literal grows with n in a way rustc handles quadratically.
//!
//! One file per emitted part: `structure` (the structs and their constants), `constructor`
//! (`new`), `values` (parameters from YAML, `Default`), `forces` (the element-force bindings),
//! one file per method of `Model` (`residual`, `acceleration`, `matrices`, `jacobians`, `energy`,
//! `contact` for the cams and their contact forces), `split` (the parts of large models) and
//! `bending` (the dense bending block); `terms` renders the pieces of expressions they share.

mod acceleration;
mod bending;
mod constructor;
mod contact;
mod energy;
mod forces;
mod jacobians;
mod matrices;
mod residual;
mod split;
mod structure;
mod terms;
#[cfg(test)]
mod tests;
mod values;

use std::path::PathBuf;

use nbm_core::ir::Ir;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use syn::Visibility;

use crate::front::Lowered;
use bending::BendingLoop;
use split::{Helpers, Plan};
use terms::index;

/// `include_bytes!` of each file the model is made of (the descriptor file, its lift tables), so
/// that cargo rebuilds the user crate when one changes.
pub fn track_files(files: &[PathBuf]) -> TokenStream {
    let paths = files.iter().filter_map(|file| file.to_str());
    quote! { #(const _: &[u8] = ::core::include_bytes!(#paths);)* }
}

/// Every item of the model `name` (and of `<name>Params`), declared with `vis`.
pub fn expand(vis: &Visibility, name: &Ident, model: &Lowered) -> TokenStream {
    let ir = &model.ir;
    let params_name = format_ident!("{}Params", name);
    let track = track_files(&model.files);
    let params_struct = structure::params_struct(ir, vis, name, &params_name);
    let model_struct = structure::model_struct(ir, vis, name);
    let constants = structure::constants(ir);
    let new = constructor::constructor(ir, &params_name);
    let from_values = values::from_values(ir, name, &params_name);
    let default = model
        .params
        .as_ref()
        .map(|p| values::default_impl(ir, &params_name, p));
    let model_impl = Emitter::new(ir).model_impl(name);

    quote! {
        #track
        #params_struct
        #model_struct

        #[allow(clippy::all)]
        impl #name {
            #constants
            #new
        }

        #from_values
        #default
        #model_impl
    }
}

/// Emits the methods of `Model` from the IR.
struct Emitter<'a> {
    ir: &'a Ir,
    /// Set when the bending block is emitted as loops (see [`bending::BENDING_LOOP_MIN`]).
    bending_loop: Option<BendingLoop>,
}

impl<'a> Emitter<'a> {
    fn new(ir: &'a Ir) -> Emitter<'a> {
        Emitter {
            ir,
            bending_loop: BendingLoop::of(ir, bending::BENDING_LOOP_MIN),
        }
    }

    /// `impl Model<N>`, and the helpers of its parts when the model is split.
    fn model_impl(&self, name: &Ident) -> TokenStream {
        let n = index(self.ir.dof());
        let plan = Plan::new(self);
        let mut helpers = Helpers::default();
        let residual = self.residual_method(&plan, &mut helpers);
        let acceleration = self.acceleration_method(&plan, &mut helpers);
        let matrices = self.matrices_method(&plan, &mut helpers);
        let jacobians = self.jacobians_method(&plan, &mut helpers);
        let energy = self.energy_method(&plan, &mut helpers);
        let cams = self.cam_methods();
        let helpers = helpers.into_impl(name);

        quote! {
            #helpers

            #[allow(unused_variables, unused_mut, clippy::all)]
            impl ::nbm_runtime::Model<#n> for #name {
                fn coordinates(&self) -> [&'static str; #n] {
                    Self::COORDINATES
                }

                fn layout(&self) -> [::nbm_runtime::coordinate::Coordinate; #n] {
                    Self::COORDINATE_LAYOUT
                }

                #residual
                #acceleration
                #matrices
                #jacobians
                #energy
                #cams
            }
        }
    }

    /// The type of q and its derivatives in `Model`'s signatures.
    fn vector(&self) -> TokenStream {
        let n = index(self.ir.dof());
        quote! { ::nbm_runtime::nalgebra::SVector<f64, #n> }
    }

    /// The same as an array, as the methods' bodies and helpers take it.
    fn array(&self) -> TokenStream {
        let n = index(self.ir.dof());
        quote! { [f64; #n] }
    }

    /// An N × N matrix as nalgebra stores it: by column.
    fn matrix(&self) -> TokenStream {
        let n = index(self.ir.dof());
        quote! { [[f64; #n]; #n] }
    }
}
