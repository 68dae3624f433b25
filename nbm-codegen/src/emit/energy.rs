//! `Model::energy`: the kinetic energy of every coordinate and the potential energy of every
//! spring, closing spring and the bending shaft.

use nbm_core::ir::{Force, Inertial, Param, Row};
use proc_macro2::TokenStream;
use quote::quote;

use super::split::{Helpers, Plan};
use super::terms::{cam, follower_cams, index, CamOrder};
use super::Emitter;

impl Emitter<'_> {
    /// The method: the rows' and forces' energy, whole or part by part, plus the loop's bending
    /// energy.
    pub(super) fn energy_method(&self, plan: &Plan, helpers: &mut Helpers) -> TokenStream {
        let (vector, array) = (self.vector(), self.array());
        let bending_energy = self.bending_loop.map(|block| {
            let energy = block.energy();
            quote! { energy += #energy; }
        });
        let energy = match plan {
            Plan::Whole(rows) => {
                let body = self.energy(rows, &self.ir.forces());
                quote! {
                    let mut energy = { #body };
                    #bending_energy
                    energy
                }
            }
            Plan::Split(split) => {
                let calls = helpers.split(
                    "energy",
                    &split.parts,
                    &quote! { q: &#array, qd: &#array },
                    &quote!(-> f64),
                    |k, rows| self.energy(rows, &split.energy_forces[k]),
                    |f| quote! { self.#f(q, qd) },
                );
                let (first, rest) = calls.split_first().expect("a model has rows");
                quote! {
                    let mut energy = #first;
                    #(energy += #rest;)*
                    #bending_energy
                    energy
                }
            }
        };
        quote! {
            fn energy(&self, q: &#vector, qd: &#vector) -> f64 {
                let [q] = &q.data.0;
                let [qd] = &qd.data.0;
                #energy
            }
        }
    }

    /// The energy of `rows` (kinetic) and of `forces` (potential), as a sum of one statement
    /// per part: type checking a chain of a thousand `+`s takes time quadratic in its length.
    fn energy(&self, rows: &[&Row], forces: &[Force]) -> TokenStream {
        let l = &self.ir.layout;
        let kinetic = rows.iter().map(|row| self.kinetic(row));
        let potential = forces.iter().filter_map(|&force| self.potential(force));
        let mut parts = kinetic.chain(potential);
        let first = parts.next().unwrap_or_else(|| quote! { 0.0 });
        // The cams of the followers' speeds and of the closing springs' stretches.
        let mut cams = follower_cams(rows);
        cams.extend(forces.iter().filter_map(|&force| match force {
            Force::Closing(i) => Some(l.mains[i].cam),
            _ => None,
        }));
        for k in 0..self.ir.switches.len() {
            cams.extend(self.switch_cams(k));
        }
        let cams = self.cam_bindings(&cams, CamOrder::Velocity);
        quote! {
            #cams
            let mut energy = #first;
            #(energy += #parts;)*
            energy
        }
    }

    /// ½ m v² of a row's coordinate, a follower's speed including its cam's lift rate.
    fn kinetic(&self, row: &Row) -> TokenStream {
        let k = index(row.coord);
        let inertia = self.param(Param::Inertia(row.coord));
        match row.inertial {
            Inertial::Plain => quote! { 0.5 * #inertia * qd[#k] * qd[#k] },
            Inertial::Follower { cam: c } => {
                let (ident, rate) = (cam(c), self.cam_rate(c));
                quote! {{ let v = #ident.d1 * #rate + qd[#k]; 0.5 * #inertia * v * v }}
            }
        }
    }

    /// The potential energy of an element force, if it has one to add here: not the drive's,
    /// nor the bending shaft's when the loop adds it.
    fn potential(&self, force: Force) -> Option<TokenStream> {
        let l = &self.ir.layout;
        if let Some(k) = self.ir.switch_of(force) {
            // A unilateral element stores energy only while compressed.
            let compression = self.terms_value(&self.ir.compression_terms(k));
            let (stiffness, _) = self.ir.spring(force)?;
            let stiffness = self.param(stiffness);
            return Some(quote! {{ let d = #compression; 0.5 * (#stiffness * d) * d.max(0.0) }});
        }
        match force {
            Force::Drive | Force::Seat(_) => None,
            Force::Shaft(_) | Force::Chain(_) | Force::Additional(_) => {
                let (stiffness, _) = self.ir.spring(force)?;
                let ends = self.ir.ends(force)?;
                let stiffness = self.param(stiffness);
                let to = index(ends.to);
                let stretch = match ends.from {
                    Some(from) => {
                        let from = index(from);
                        quote! { q[#from] - q[#to] }
                    }
                    None => quote! { -q[#to] },
                };
                Some(quote! {{ let d = #stretch; 0.5 * #stiffness * d * d }})
            }
            Force::Closing(i) => {
                let main = &l.mains[i];
                let (ident, y) = (cam(main.cam), index(main.coord));
                let c = self.param(Param::ClosingStiffness(i));
                let g = self.param(Param::ClosingForce(i));
                Some(quote! {{ let x = #ident.value + q[#y]; (0.5 * #c * x + #g) * x }})
            }
            // The loop's ½ wᵀ K w is added by the caller.
            Force::Bending(_) if self.bending_loop.is_some() => None,
            Force::Bending(b) => {
                let wb = index(l.bendings[b].coord);
                let row = l.bendings.iter().enumerate().map(|(m, other)| {
                    let k = self.param(Param::BendingStiffness(b, m));
                    let wm = index(other.coord);
                    quote! { #k * q[#wm] }
                });
                Some(quote! { 0.5 * q[#wb] * (#(#row)+*) })
            }
        }
    }
}
