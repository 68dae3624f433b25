//! `Model::matrices`: the linear form r = Mj q̈ + Mb q̇ + Mc q − Feq, entry by entry.

use std::collections::BTreeMap;

use nbm_core::ir::{Row, Var};
use proc_macro2::TokenStream;
use quote::quote;

use super::split::{Helpers, Plan};
use super::terms::{index, product, signed_sum, var, CamOrder};
use super::Emitter;

/// The output an entry belongs to, in the order the writes are emitted.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Output {
    Mj,
    Mb,
    Mc,
    Feq,
}

impl Emitter<'_> {
    /// The method: the outputs zeroed, the bending block copied by its loop, then the rows'
    /// entries, whole or part by part.
    pub(super) fn matrices_method(&self, plan: &Plan, helpers: &mut Helpers) -> TokenStream {
        let n = index(self.ir.dof());
        let (vector, array, matrix) = (self.vector(), self.array(), self.matrix());
        let copy_mc_mb = self
            .bending_loop
            .map(|block| block.copy_blocks(&quote!(mc), &quote!(mb)));
        let rows = match plan {
            Plan::Whole(rows) => self.matrices(rows),
            Plan::Split(split) => {
                let params = quote! {
                    t: f64, q: &#array, qd: &#array,
                    mj: &mut #matrix, mb: &mut #matrix, mc: &mut #matrix, feq: &mut #array
                };
                let calls = helpers.split(
                    "matrices",
                    &split.parts,
                    &params,
                    &quote!(),
                    |_, rows| self.matrices(rows),
                    |f| quote! { self.#f(t, q, qd, mj, mb, mc, feq); },
                );
                quote! { #(#calls)* }
            }
        };
        quote! {
            fn matrices(&self, t: f64, q: &#vector, qd: &#vector, out: &mut ::nbm_runtime::Matrices<#n>) {
                let [q] = &q.data.0;
                let [qd] = &qd.data.0;
                let mj = &mut out.mj.data.0;
                let mb = &mut out.mb.data.0;
                let mc = &mut out.mc.data.0;
                let [feq] = &mut out.feq.data.0;
                *mj = [[0.0; #n]; #n];
                *mb = [[0.0; #n]; #n];
                *mc = [[0.0; #n]; #n];
                *feq = [0.0; #n];
                #copy_mc_mb
                #rows
            }
        }
    }

    /// The writes of `rows`' entries of Mj, Mb, Mc and Feq (the matrices zeroed, and the bending
    /// block written by its loop, before).
    fn matrices(&self, rows: &[&Row]) -> TokenStream {
        let terms = self.terms_of(rows);
        let mut entries: BTreeMap<(Output, usize, usize), Vec<(bool, TokenStream)>> =
            BTreeMap::new();
        for (row, t) in &terms {
            // A constant term moves to the right-hand side.
            let (output, col, negative) = match t.var {
                Var::Acc(k) => (Output::Mj, k, t.negative),
                Var::Vel(k) => (Output::Mb, k, t.negative),
                Var::Pos(k) => (Output::Mc, k, t.negative),
                Var::One | Var::Constant(_) => (Output::Feq, 0, !t.negative),
            };
            let value = product([Some(self.coefficient(t)), var(t.var)]);
            entries.entry((output, col, *row)).or_default().push((
                negative,
                if output == Output::Feq {
                    value
                } else {
                    self.coefficient(t)
                },
            ));
        }
        let writes = entries.iter().map(|(&(output, col, row), items)| {
            let value = signed_sum(items);
            // Inside the bending block the loop has written K or B already.
            let assign = if output != Output::Mj && self.in_bending_block(col, row) {
                quote!(+=)
            } else {
                quote!(=)
            };
            let (col, row) = (index(col), index(row));
            match output {
                Output::Mj => quote! { mj[#col][#row] #assign #value; },
                Output::Mb => quote! { mb[#col][#row] #assign #value; },
                Output::Mc => quote! { mc[#col][#row] #assign #value; },
                Output::Feq => quote! { feq[#row] = #value; },
            }
        });
        let factors = self.factor_bindings(terms.iter().map(|(_, t)| t), CamOrder::Acceleration);
        quote! {
            #factors
            #(#writes)*
        }
    }
}
