//! The cams of `Model`: their position functions, their branches, and the contact force at each.

use std::collections::BTreeSet;

use proc_macro2::TokenStream;
use quote::quote;

use super::terms::{factor_cam, index};
use super::Emitter;

impl Emitter<'_> {
    /// `cams`, `cam_branches` and `contact_force`.
    pub(super) fn cam_methods(&self) -> TokenStream {
        let vector = self.vector();
        let contact_force = self.contact_force();
        quote! {
            fn cams(&self) -> &[::nbm_runtime::position::Cam] {
                &self.cams
            }

            fn cam_branches(&self) -> &[usize] {
                &Self::CAM_BRANCHES
            }

            fn contact_force(&self, cam: usize, q: &#vector, qd: &#vector) -> f64 {
                #contact_force
            }
        }
    }

    /// The body of `contact_force`: one arm per cam with the value of its contact force (the
    /// chain element of its first main mass), as the rows compute it, and NaN for any other
    /// index.
    fn contact_force(&self) -> TokenStream {
        let cams = self.ir.layout.cams.len();
        if cams == 0 {
            return quote! { f64::NAN };
        }
        let arms = (0..cams).map(|c| {
            let force = self
                .ir
                .contact(c)
                .expect("nbm-codegen: every cam drives a first main mass");
            let needed: BTreeSet<usize> = self
                .ir
                .force_terms(force)
                .iter()
                .filter_map(|t| factor_cam(t.factor))
                .collect();
            let bindings = self.cam_bindings(&needed);
            let value = self.force_value(force);
            let c = index(c);
            quote! { #c => { #bindings #value } }
        });
        quote! {
            let [q] = &q.data.0;
            let [qd] = &qd.data.0;
            match cam {
                #(#arms)*
                _ => f64::NAN,
            }
        }
    }
}
