//! The element forces: one binding per force that a set of rows uses, and each row's signed sum
//! of them, shared by the residual and the acceleration.

use std::collections::BTreeSet;

use nbm_core::ir::{Force, Row, Term};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::terms::{
    cam, drive_binding, factor_cam, follower_cams, index, product, signed_sum, var,
};
use super::Emitter;

/// The binding of an element force.
fn force_ident(force: Force) -> Ident {
    match force {
        Force::Drive => format_ident!("drive"),
        Force::Shaft(s) => format_ident!("shaft{s}"),
        Force::Chain(i) => format_ident!("chain{i}"),
        Force::Closing(i) => format_ident!("closing{i}"),
        Force::Additional(a) => format_ident!("additional{a}"),
        Force::Bending(b) => format_ident!("bending{b}"),
        Force::Seat(s) => format_ident!("seat{s}"),
    }
}

impl Emitter<'_> {
    /// The forces the rows use, once each, in the order the rows first use them; without the
    /// bending forces when the loop computes them.
    fn forces_of(&self, rows: &[&Row]) -> Vec<Force> {
        let mut forces = Vec::new();
        for usage in rows.iter().flat_map(|row| &row.forces) {
            let looped = matches!(usage.force, Force::Bending(_)) && self.bending_loop.is_some();
            if !looped && !forces.contains(&usage.force) {
                forces.push(usage.force);
            }
        }
        forces
    }

    /// The cams whose lift the rows' residual or acceleration needs: in their forces' terms,
    /// forces acting through a cam, and follower inertia.
    pub(super) fn force_cams(&self, rows: &[&Row]) -> BTreeSet<usize> {
        let mut cams: BTreeSet<usize> = self
            .forces_of(rows)
            .into_iter()
            .filter(|&force| force != Force::Drive)
            .flat_map(|force| self.ir.force_terms(force))
            .filter_map(|t| factor_cam(t.factor))
            .collect();
        for row in rows {
            cams.extend(row.forces.iter().filter_map(|usage| usage.through_cam));
        }
        cams.extend(follower_cams(rows));
        cams
    }

    /// The value of an element force other than the drive: the signed sum of its terms (see
    /// [`Self::terms_value`]); for a unilateral element, what its law transmits of that.
    pub(super) fn force_value(&self, force: Force) -> TokenStream {
        let value = self.terms_value(&self.ir.force_terms(force));
        match self.ir.switch_of(force) {
            Some(k) => {
                let spring = self.switch_spring(k);
                quote! { ::nbm_runtime::__private::contact::transmitted(#spring, #value) }
            }
            None => value,
        }
    }

    /// The signed sum of terms, each `param * factor * var`, in the IR's order (the engagement
    /// that gates a term in the matrices has no part in it).
    pub(super) fn terms_value(&self, terms: &[Term]) -> TokenStream {
        let items: Vec<(bool, TokenStream)> = terms
            .iter()
            .map(|t| {
                (
                    t.negative,
                    product([
                        t.param.map(|p| self.param(p)),
                        self.factor(t.factor),
                        var(t.var),
                    ]),
                )
            })
            .collect();
        signed_sum(&items)
    }

    /// One binding per element force the rows use; the drive as `drive`.
    pub(super) fn force_bindings(&self, rows: &[&Row]) -> TokenStream {
        let bindings = self.forces_of(rows).into_iter().map(|force| {
            if force == Force::Drive {
                return drive_binding();
            }
            let ident = force_ident(force);
            let value = self.force_value(force);
            quote! { let #ident = #value; }
        });
        quote! { #(#bindings)* }
    }

    /// `Σ ± force` of a row (the residual without its inertial part).
    pub(super) fn row_forces(&self, row: &Row) -> TokenStream {
        let items: Vec<(bool, TokenStream)> = row
            .forces
            .iter()
            .map(|usage| {
                let ident = force_ident(usage.force);
                let value = match usage.force {
                    Force::Drive => quote! { #ident.value },
                    Force::Bending(b) if self.bending_loop.is_some() => {
                        let b = index(b);
                        quote! { bending[#b] }
                    }
                    _ => quote! { #ident },
                };
                let through = usage.through_cam.map(|c| {
                    let cam = cam(c);
                    quote! { #cam.d1 }
                });
                (usage.negative, product([Some(value), through]))
            })
            .collect();
        signed_sum(&items)
    }
}
