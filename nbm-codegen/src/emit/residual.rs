//! `Model::residual`: r = Mj q̈ + Σ ± element forces, row by row.

use nbm_core::ir::{Inertial, Param, Row};
use proc_macro2::TokenStream;
use quote::quote;

use super::split::{Helpers, Plan};
use super::terms::{follower_cams, index, lift_acc, CamOrder};
use super::Emitter;

impl Emitter<'_> {
    /// The method: the loop's bending forces, then the rows, whole or part by part.
    pub(super) fn residual_method(&self, plan: &Plan, helpers: &mut Helpers) -> TokenStream {
        let (vector, array) = (self.vector(), self.array());
        let bending_forces = self.bending_forces();
        let rows = match plan {
            Plan::Whole(rows) => self.residual(rows),
            Plan::Split(split) => {
                let (bending_param, bending_arg) = (self.bending_param(), self.bending_arg());
                let params = quote! {
                    t: f64, q: &#array, qd: &#array, qdd: &#array, #bending_param r: &mut #array
                };
                let calls = helpers.split(
                    "residual",
                    &split.parts,
                    &params,
                    &quote!(),
                    |_, rows| self.residual(rows),
                    |f| quote! { self.#f(t, q, qd, qdd, #bending_arg r); },
                );
                quote! { #(#calls)* }
            }
        };
        quote! {
            fn residual(&self, t: f64, q: &#vector, qd: &#vector, qdd: &#vector, r: &mut #vector) {
                let [q] = &q.data.0;
                let [qd] = &qd.data.0;
                let [qdd] = &qdd.data.0;
                let [r] = &mut r.data.0;
                #bending_forces
                #rows
            }
        }
    }

    /// The residual of `rows`.
    fn residual(&self, rows: &[&Row]) -> TokenStream {
        let statements = rows.iter().map(|row| {
            let k = index(row.coord);
            let inertia = self.param(Param::Inertia(row.coord));
            let forces = self.row_forces(row);
            match row.inertial {
                Inertial::Plain => quote! { r[#k] = #inertia * qdd[#k] + #forces; },
                Inertial::Follower { cam } => {
                    let pdd = lift_acc(cam);
                    quote! { r[#k] = #inertia * (#pdd + qdd[#k]) + #forces; }
                }
            }
        });
        let cams = self.cam_bindings(&self.force_cams(rows), CamOrder::Acceleration);
        let forces = self.force_bindings(rows);
        let lift_acc = self.cam_accelerations(&follower_cams(rows));
        quote! {
            #cams
            #forces
            #lift_acc
            #(#statements)*
        }
    }
}
