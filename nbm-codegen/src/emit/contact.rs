//! The cams of `Model`: their position functions, their branches, their contact laws, and the
//! contact force at each.

use std::collections::BTreeSet;

use nbm_core::literal::{self, Literal};
use proc_macro2::TokenStream;
use quote::quote;

use super::terms::{factor_cam, index};
use super::Emitter;

impl Emitter<'_> {
    /// `cams`, `cam_branches`, `contact_laws` and `contact_force`.
    pub(super) fn cam_methods(&self) -> TokenStream {
        let vector = self.vector();
        let law_type = literal::path("ContactLaw");
        let laws = self.ir.contacts.iter().map(|contact| contact.law.literal());
        let contact_force = self.contact_force();
        quote! {
            fn cams(&self) -> &[::nbm_runtime::position::Cam] {
                &self.cams
            }

            fn cam_branches(&self) -> &[usize] {
                &Self::CAM_BRANCHES
            }

            fn contact_laws(&self) -> &[#law_type] {
                &[#(#laws),*]
            }

            fn contact_force(&self, cam: usize, q: &#vector, qd: &#vector) -> f64 {
                #contact_force
            }
        }
    }

    /// The body of `contact_force`: one arm per cam with the value of its contact force (what
    /// its law transmits of its element's force), as the rows compute it, and NaN for any other
    /// index.
    fn contact_force(&self) -> TokenStream {
        if self.ir.contacts.is_empty() {
            return quote! { f64::NAN };
        }
        let arms = self.ir.contacts.iter().map(|contact| {
            let needed: BTreeSet<usize> = self
                .ir
                .force_terms(contact.element)
                .iter()
                .filter_map(|t| factor_cam(t.factor))
                .collect();
            let bindings = self.cam_bindings(&needed);
            let value = self.force_value(contact.element);
            let c = index(contact.cam);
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
