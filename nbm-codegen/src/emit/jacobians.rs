//! `Model::jacobians`: ∂r/∂q, ∂r/∂q̇ and ∂r/∂q̈, analytic, entry by entry.

use std::collections::BTreeMap;

use nbm_core::ir::{Factor, Row, Term, Var};
use proc_macro2::TokenStream;
use quote::quote;

use super::split::{Helpers, Plan};
use super::terms::{cam, engaged, index, product, signed_sum, var, CamOrder};
use super::Emitter;

/// Which matrix of `Jacobians` an entry belongs to.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Partial {
    Q,
    Qd,
    Qdd,
}

impl Emitter<'_> {
    /// The method: the matrices zeroed, the bending block copied by its loop, then the rows'
    /// entries, whole or part by part.
    pub(super) fn jacobians_method(&self, plan: &Plan, helpers: &mut Helpers) -> TokenStream {
        let n = index(self.ir.dof());
        let (vector, array, matrix) = (self.vector(), self.array(), self.matrix());
        let copy_dq_dqd = self
            .bending_loop
            .map(|block| block.copy_blocks(&quote!(dq), &quote!(dqd)));
        let rows = match plan {
            Plan::Whole(rows) => self.jacobians(rows),
            Plan::Split(split) => {
                let params = quote! {
                    t: f64, q: &#array, qd: &#array, qdd: &#array,
                    dq: &mut #matrix, dqd: &mut #matrix, dqdd: &mut #matrix
                };
                let calls = helpers.split(
                    "jacobians",
                    &split.parts,
                    &params,
                    &quote!(),
                    |_, rows| self.jacobians(rows),
                    |f| quote! { self.#f(t, q, qd, qdd, dq, dqd, dqdd); },
                );
                quote! { #(#calls)* }
            }
        };
        quote! {
            fn jacobians(
                &self,
                t: f64,
                q: &#vector,
                qd: &#vector,
                qdd: &#vector,
                out: &mut ::nbm_runtime::Jacobians<#n>,
            ) {
                let [q] = &q.data.0;
                let [qd] = &qd.data.0;
                let [qdd] = &qdd.data.0;
                let dq = &mut out.dr_dq.data.0;
                let dqd = &mut out.dr_dqd.data.0;
                let dqdd = &mut out.dr_dqdd.data.0;
                *dq = [[0.0; #n]; #n];
                *dqd = [[0.0; #n]; #n];
                *dqdd = [[0.0; #n]; #n];
                #copy_dq_dqd
                #rows
            }
        }
    }

    /// The writes of `rows`' entries of the Jacobians (zeroed, and the bending block written,
    /// before).
    fn jacobians(&self, rows: &[&Row]) -> TokenStream {
        let terms = self.terms_of(rows);
        let mut entries: BTreeMap<(Partial, usize, usize), Vec<(bool, TokenStream)>> =
            BTreeMap::new();
        for (row, t) in &terms {
            for (partial, col, value) in self.partials(t) {
                entries
                    .entry((partial, col, *row))
                    .or_default()
                    .push((t.negative, value));
            }
        }
        let writes = entries.iter().map(|(&(partial, col, row), items)| {
            let value = signed_sum(items);
            // Inside the bending block the loop has written K or B already.
            let assign = if partial != Partial::Qdd && self.in_bending_block(col, row) {
                quote!(+=)
            } else {
                quote!(=)
            };
            let (col, row) = (index(col), index(row));
            let matrix = match partial {
                Partial::Q => quote!(dq),
                Partial::Qd => quote!(dqd),
                Partial::Qdd => quote!(dqdd),
            };
            quote! { #matrix[#col][#row] #assign #value; }
        });
        let factors = self.factor_bindings(terms.iter().map(|(_, t)| t), CamOrder::Jerk);
        quote! {
            #factors
            #(#writes)*
        }
    }

    /// The nonzero partials of a term, each `(matrix, column, value)`: through its variable,
    /// then through its kinematic factor (Π → Π′ → Π″ → Π‴ along the cam angle, Π″ φ̇ along the
    /// cam speed, the drive's partials).
    fn partials(&self, t: &Term) -> Vec<(Partial, usize, TokenStream)> {
        let mut partials = Vec::new();
        let coefficient = self.coefficient(t);
        match t.var {
            Var::Acc(k) => partials.push((Partial::Qdd, k, coefficient)),
            Var::Vel(k) => partials.push((Partial::Qd, k, coefficient)),
            Var::Pos(k) => partials.push((Partial::Q, k, coefficient)),
            Var::One | Var::Constant(_) => {}
        }
        let gate = t.gate.map(|k| {
            let engaged = engaged(k);
            quote! { #engaged }
        });
        let param = t.param.map(|p| self.param(p));
        let var = var(t.var);
        // The term with its kinematic factor replaced by `derivative`.
        let with = |derivative: TokenStream| {
            product([gate.clone(), param.clone(), Some(derivative), var.clone()])
        };
        match t.factor {
            Factor::One => {}
            Factor::Lift(c) => {
                let cam = cam(c);
                partials.push((Partial::Q, self.ir.cam_coord(c), with(quote! { #cam.d1 })));
            }
            Factor::Slope(c) => {
                let cam = cam(c);
                partials.push((Partial::Q, self.ir.cam_coord(c), with(quote! { #cam.d2 })));
            }
            Factor::CurvatureRate(c) => {
                let (phi, rate) = (self.ir.cam_coord(c), self.cam_rate(c));
                let cam = cam(c);
                partials.push((Partial::Q, phi, with(quote! { (#cam.d3 * #rate) })));
                partials.push((Partial::Qd, phi, with(quote! { #cam.d2 })));
            }
            Factor::Drive => {
                partials.push((Partial::Q, 0, with(quote! { drive.d_angle })));
                partials.push((Partial::Qd, 0, with(quote! { drive.d_speed })));
            }
        }
        partials
    }
}
