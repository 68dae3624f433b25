//! `Model::acceleration`: q̈ from the rows, by forward substitution on the lower-triangular Mj.

use nbm_core::ir::{Inertial, Row};
use proc_macro2::TokenStream;
use quote::quote;

use super::split::{Helpers, Plan};
use super::terms::{follower_cams, index, lift_acc, CamOrder};
use super::Emitter;

impl Emitter<'_> {
    /// The method: the loop's bending forces, then the rows, whole or part by part.
    pub(super) fn acceleration_method(&self, plan: &Plan, helpers: &mut Helpers) -> TokenStream {
        let (vector, array) = (self.vector(), self.array());
        let bending_forces = self.bending_forces();
        let rows = match plan {
            Plan::Whole(rows) => self.acceleration(rows),
            Plan::Split(split) => {
                let (bending_param, bending_arg) = (self.bending_param(), self.bending_arg());
                let params = quote! {
                    t: f64, q: &#array, qd: &#array, #bending_param qdd: &mut #array
                };
                let calls = helpers.split(
                    "acceleration",
                    &split.acceleration_parts,
                    &params,
                    &quote!(),
                    |_, rows| self.acceleration(rows),
                    |f| quote! { self.#f(t, q, qd, #bending_arg qdd); },
                );
                quote! { #(#calls)* }
            }
        };
        quote! {
            fn acceleration(&self, t: f64, q: &#vector, qd: &#vector, qdd: &mut #vector) {
                let [q] = &q.data.0;
                let [qd] = &qd.data.0;
                let [qdd] = &mut qdd.data.0;
                #bending_forces
                #rows
            }
        }
    }

    /// Forward substitution on the lower-triangular Mj for `rows`: shaft and bending rows hold
    /// one acceleration each; follower rows add Π′ φ̈ of their cam station, known by then (in
    /// `rows`, or in a part before).
    fn acceleration(&self, rows: &[&Row]) -> TokenStream {
        let solve = |row: &&Row| {
            let k = index(row.coord);
            let forces = self.row_forces(row);
            match row.inertial {
                Inertial::Plain => quote! { qdd[#k] = -(#forces) * self.inv_inertia[#k]; },
                Inertial::Follower { cam } => {
                    let pdd = lift_acc(cam);
                    quote! { qdd[#k] = -(#forces) * self.inv_inertia[#k] - #pdd; }
                }
            }
        };
        let plain = rows
            .iter()
            .filter(|row| row.inertial == Inertial::Plain)
            .map(solve);
        let followers = rows
            .iter()
            .filter(|row| row.inertial != Inertial::Plain)
            .map(solve);
        let cams = self.cam_bindings(&self.force_cams(rows), CamOrder::Acceleration);
        let forces = self.force_bindings(rows);
        let lift_acc = self.cam_accelerations(&follower_cams(rows));
        quote! {
            #cams
            #forces
            #(#plain)*
            #lift_acc
            #(#followers)*
        }
    }
}
