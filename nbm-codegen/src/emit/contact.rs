//! The cams of `Model`: their position functions, their branches, their contact laws, and the
//! contact force at each; the unilateral elements (docs/model.md, "Contact"), their state, and
//! the expressions of their law.

use std::collections::BTreeSet;

use nbm_core::literal::{self, Literal};
use proc_macro2::TokenStream;
use quote::quote;

use nbm_core::ir::SwitchKind;

use super::terms::{factor_cam, index, CamOrder};
use super::Emitter;

impl Emitter<'_> {
    /// `cams`, `cam_branches`, `contact_laws`, `contact_force`, `switches` and `engagement`.
    pub(super) fn cam_methods(&self) -> TokenStream {
        let vector = self.vector();
        let law_type = literal::path("ContactLaw");
        let laws = self.ir.contacts.iter().map(|contact| contact.law.literal());
        let contact_force = self.contact_force();
        let switches = self.ir.switches.iter().map(|switch| {
            let cam = index(switch.cam);
            match switch.kind {
                SwitchKind::Contact => {
                    quote! { ::nbm_runtime::contact::Switch::Contact { cam: #cam } }
                }
                SwitchKind::Seat => quote! { ::nbm_runtime::contact::Switch::Seat { cam: #cam } },
            }
        });
        let engagement = self.engagement();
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

            fn switches(&self) -> &[::nbm_runtime::contact::Switch] {
                &[#(#switches),*]
            }

            fn engagement(
                &self,
                k: usize,
                q: &#vector,
                qd: &#vector,
            ) -> ::nbm_runtime::contact::Engagement {
                #engagement
            }
        }
    }

    /// The body of `engagement`: one arm per unilateral element with its compression, spring
    /// force and spring-damper force, and NaN for any other index.
    fn engagement(&self) -> TokenStream {
        if self.ir.switches.is_empty() {
            return quote! { ::nbm_runtime::contact::Engagement::NAN };
        }
        let arms = self.ir.switches.iter().enumerate().map(|(k, switch)| {
            let bindings = self.cam_bindings(&self.switch_cams(k), CamOrder::Velocity);
            let compression = self.terms_value(&self.ir.compression_terms(k));
            let rate = self.terms_value(&self.ir.compression_rate_terms(k));
            let stiffness = self.switch_stiffness(k);
            let force = self.terms_value(&self.ir.force_terms(switch.element));
            let k = index(k);
            quote! {
                #k => {
                    #bindings
                    let compression = #compression;
                    ::nbm_runtime::contact::Engagement {
                        compression,
                        rate: #rate,
                        spring: #stiffness * compression,
                        force: #force,
                    }
                }
            }
        });
        quote! {
            let [q] = &q.data.0;
            let [qd] = &qd.data.0;
            match k {
                #(#arms)*
                _ => ::nbm_runtime::contact::Engagement::NAN,
            }
        }
    }

    /// The cams whose lift unilateral element `k`'s law needs.
    pub(super) fn switch_cams(&self, k: usize) -> BTreeSet<usize> {
        let element = self.ir.switches[k].element;
        self.ir
            .force_terms(element)
            .iter()
            .chain(&self.ir.compression_terms(k))
            .filter_map(|t| factor_cam(t.factor))
            .collect()
    }

    /// The stiffness c of unilateral element `k`.
    fn switch_stiffness(&self, k: usize) -> TokenStream {
        let (stiffness, _) = self
            .ir
            .spring(self.ir.switches[k].element)
            .expect("a unilateral element is a spring");
        self.param(stiffness)
    }

    /// `c * (δ)`, the spring force of unilateral element `k`.
    pub(super) fn switch_spring(&self, k: usize) -> TokenStream {
        let stiffness = self.switch_stiffness(k);
        let compression = self.terms_value(&self.ir.compression_terms(k));
        quote! { #stiffness * (#compression) }
    }

    /// The spring force `c δ` and the spring-damper force `c δ + b δ̇` of unilateral element `k`,
    /// what its law decides by.
    pub(super) fn switch_forces(&self, k: usize) -> (TokenStream, TokenStream) {
        let element = self.ir.switches[k].element;
        (
            self.switch_spring(k),
            self.terms_value(&self.ir.force_terms(element)),
        )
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
            let bindings = self.cam_bindings(&needed, CamOrder::Velocity);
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
