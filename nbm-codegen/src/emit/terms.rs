//! The pieces of expressions every method is made of: literals, sums and products, the model's
//! parameters, the variables, and the kinematic factors with the bindings they need.

use std::collections::BTreeSet;

use nbm_core::ir::{Factor, Force, Inertial, Param, Row, Term, Var};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::Emitter;

/// An index or a size, unsuffixed as a user would write it.
pub fn index(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// A signed sum `a - b + c` (`0.0` when empty).
pub fn signed_sum(items: &[(bool, TokenStream)]) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, (negative, item)) in items.iter().enumerate() {
        out.extend(match (k, negative) {
            (0, false) => quote! { #item },
            (0, true) => quote! { -#item },
            (_, false) => quote! { + #item },
            (_, true) => quote! { - #item },
        });
    }
    if out.is_empty() {
        quote! { 0.0 }
    } else {
        out
    }
}

/// A product of the non-unit factors (`1.0` when all are unit).
pub fn product(parts: impl IntoIterator<Item = Option<TokenStream>>) -> TokenStream {
    parts
        .into_iter()
        .flatten()
        .reduce(|product, part| quote! { #product * #part })
        .unwrap_or_else(|| quote! { 1.0 })
}

/// How many derivatives of Π a method's cams are evaluated to: each method asks for what its
/// terms use, and the cams compute nothing more (`nbm_runtime::position::Order`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CamOrder {
    /// Π and Π′: forces and energies.
    Velocity,
    /// To Π″: the centripetal terms of the accelerations, the residual and the matrices.
    Acceleration,
    /// To Π‴: the Jacobians.
    Jerk,
}

impl CamOrder {
    fn tokens(self) -> TokenStream {
        let order = quote! { ::nbm_runtime::position::Order };
        match self {
            CamOrder::Velocity => quote! { #order::Velocity },
            CamOrder::Acceleration => quote! { #order::Acceleration },
            CamOrder::Jerk => quote! { #order::Jerk },
        }
    }
}

/// The cam of a kinematic factor.
pub fn factor_cam(factor: Factor) -> Option<usize> {
    match factor {
        Factor::Lift(c) | Factor::Slope(c) | Factor::CurvatureRate(c) => Some(c),
        Factor::One | Factor::Drive => None,
    }
}

/// The cams of the follower rows among `rows`.
pub fn follower_cams(rows: &[&Row]) -> BTreeSet<usize> {
    rows.iter()
        .filter_map(|row| match row.inertial {
            Inertial::Follower { cam } => Some(cam),
            Inertial::Plain => None,
        })
        .collect()
}

/// `camK`: the position function of cam K evaluated at its station's angle.
pub fn cam(cam: usize) -> Ident {
    format_ident!("cam{cam}")
}

/// `lift_accK`: the acceleration P̈ of cam K's lift.
pub fn lift_acc(cam: usize) -> Ident {
    format_ident!("lift_acc{cam}")
}

/// `drive`: the motor's torque and its partials at the motor's angle and speed.
pub fn drive_binding() -> TokenStream {
    quote! { let drive = self.drive.torque(t, q[0], qd[0]); }
}

/// `q[k]`, `qd[k]` or `qdd[k]`, or the parameter of a constant term (nothing for a unit one).
pub fn var(var: Var) -> Option<TokenStream> {
    match var {
        Var::Acc(k) => {
            let k = index(k);
            Some(quote! { qdd[#k] })
        }
        Var::Vel(k) => {
            let k = index(k);
            Some(quote! { qd[#k] })
        }
        Var::Pos(k) => {
            let k = index(k);
            Some(quote! { q[#k] })
        }
        Var::One => None,
        Var::Constant(param) => {
            let (field, i) = field(param);
            let i = index(i);
            Some(quote! { self.#field[#i] })
        }
    }
}

/// `engagedK`: the engagement (1 or 0) of unilateral element K.
pub fn engaged(switch: usize) -> Ident {
    format_ident!("engaged{switch}")
}

/// The model's field holding the parameters of `param`'s kind, one per element, and `param`'s
/// index in it. The bending matrices, stored as arrays of columns, have a field each of their
/// own.
pub(super) fn field(param: Param) -> (Ident, usize) {
    let (name, i) = match param {
        Param::Inertia(k) => ("inertia", k),
        Param::ShaftStiffness(s) => ("shaft_stiffness", s),
        Param::ShaftDamping(s) => ("shaft_damping", s),
        Param::ChainStiffness(i) => ("chain_stiffness", i),
        Param::ChainDamping(i) => ("chain_damping", i),
        Param::ClosingStiffness(i) => ("closing_stiffness", i),
        Param::ClosingDamping(i) => ("closing_damping", i),
        Param::ClosingForce(i) => ("closing_force", i),
        Param::AdditionalStiffness(a) => ("additional_stiffness", a),
        Param::AdditionalDamping(a) => ("additional_damping", a),
        Param::BendingStiffness(a, _) => ("bending_stiffness", a),
        Param::BendingDamping(a, _) => ("bending_damping", a),
        Param::Lash(c) => ("lash", c),
        Param::SeatStiffness(s) => ("seat_stiffness", s),
        Param::SeatDamping(s) => ("seat_damping", s),
        Param::SeatPosition(s) => ("seat_position", s),
    };
    (format_ident!("{name}"), i)
}

impl Emitter<'_> {
    /// The field of the model holding a parameter.
    pub(super) fn param(&self, param: Param) -> TokenStream {
        match param {
            // K and B are stored by column (nalgebra's layout): entry (a, b) is `[b][a]`.
            Param::BendingStiffness(a, b) => {
                let (a, b) = (index(a), index(b));
                quote! { self.bending_stiffness[#b][#a] }
            }
            Param::BendingDamping(a, b) => {
                let (a, b) = (index(a), index(b));
                quote! { self.bending_damping[#b][#a] }
            }
            _ => {
                let (field, i) = field(param);
                let i = index(i);
                quote! { self.#field[#i] }
            }
        }
    }

    /// The terms of a row, without those of the bending forces where the loop writes them.
    pub(super) fn row_terms(&self, row: &Row) -> Vec<Term> {
        if self.bending_loop.is_none() {
            return self.ir.row_terms(row);
        }
        let unrolled = Row {
            forces: row
                .forces
                .iter()
                .filter(|usage| !matches!(usage.force, Force::Bending(_)))
                .copied()
                .collect(),
            ..row.clone()
        };
        self.ir.row_terms(&unrolled)
    }

    /// The terms of `rows`, each with the coordinate of its row, row after row.
    pub(super) fn terms_of(&self, rows: &[&Row]) -> Vec<(usize, Term)> {
        rows.iter()
            .flat_map(|row| self.row_terms(row).into_iter().map(|t| (row.coord, t)))
            .collect()
    }

    /// The speed of cam `cam`'s station.
    pub(super) fn cam_rate(&self, cam: usize) -> TokenStream {
        let phi = index(self.ir.cam_coord(cam));
        quote! { qd[#phi] }
    }

    /// A kinematic factor (nothing for a unit one).
    pub(super) fn factor(&self, factor: Factor) -> Option<TokenStream> {
        match factor {
            Factor::One => None,
            Factor::Lift(c) => {
                let cam = cam(c);
                Some(quote! { #cam.value })
            }
            Factor::Slope(c) => {
                let cam = cam(c);
                Some(quote! { #cam.d1 })
            }
            Factor::CurvatureRate(c) => {
                let (cam, rate) = (cam(c), self.cam_rate(c));
                Some(quote! { (#cam.d2 * #rate) })
            }
            Factor::Drive => Some(quote! { drive.value }),
        }
    }

    /// The coefficient of a term's variable in the matrices and the Jacobians: its element's
    /// engagement, its parameter and its kinematic factor.
    pub(super) fn coefficient(&self, t: &Term) -> TokenStream {
        let gate = t.gate.map(|k| {
            let engaged = engaged(k);
            quote! { #engaged }
        });
        product([gate, t.param.map(|p| self.param(p)), self.factor(t.factor)])
    }

    /// Bindings `camK` for the cams in `cams`: each position function evaluated once per call,
    /// to `order`.
    pub(super) fn cam_bindings(&self, cams: &BTreeSet<usize>, order: CamOrder) -> TokenStream {
        let order = order.tokens();
        let bindings = cams.iter().map(|&c| {
            let (ident, ci, phi) = (cam(c), index(c), index(self.ir.cam_coord(c)));
            quote! { let #ident = self.cams[#ci].eval_to(q[#phi], #order); }
        });
        quote! { #(#bindings)* }
    }

    /// The bindings the coefficients of `terms` need: their cams (to `order`), the drive, then
    /// the engagement of the unilateral elements that gate them.
    pub(super) fn factor_bindings<'t>(
        &self,
        terms: impl IntoIterator<Item = &'t Term>,
        order: CamOrder,
    ) -> TokenStream {
        let mut cams = BTreeSet::new();
        let mut drive = false;
        let mut gates = BTreeSet::new();
        for t in terms {
            cams.extend(factor_cam(t.factor));
            drive |= t.factor == Factor::Drive;
            gates.extend(t.gate);
        }
        for &k in &gates {
            cams.extend(self.switch_cams(k));
        }
        let cams = self.cam_bindings(&cams, order);
        let drive = drive.then(drive_binding);
        let gates = gates.iter().map(|&k| {
            let (spring, force) = self.switch_forces(k);
            let engaged = engaged(k);
            quote! {
                let #engaged = ::nbm_runtime::__private::contact::engagement(#spring, #force);
            }
        });
        quote! {
            #cams
            #drive
            #(#gates)*
        }
    }

    /// `lift_accK`, the acceleration P̈ of the lift of each cam in `cams`, from `qdd`.
    pub(super) fn cam_accelerations(&self, cams: &BTreeSet<usize>) -> TokenStream {
        let bindings = cams.iter().map(|&c| {
            let (ident, pdd, phi) = (cam(c), lift_acc(c), index(self.ir.cam_coord(c)));
            quote! { let #pdd = #ident.d1 * qdd[#phi] + #ident.d2 * qd[#phi] * qd[#phi]; }
        });
        quote! { #(#bindings)* }
    }
}
