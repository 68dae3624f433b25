//! The structs of a model, `<Name>Params` and `<Name>`, and the constants that describe its
//! structure: coordinates and their layout, equations, descriptor and cam branches.

use nbm_core::ir::Ir;
use nbm_core::literal::Literal as _;
use nbm_core::symbolic::{self, Format};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use syn::Visibility;

use super::terms::index;

/// The sizes of the arrays in the structs: N coordinates, S stations, C cams, R main masses,
/// A additional masses, B bending stations and Z seats.
struct Sizes {
    n: Literal,
    s: Literal,
    c: Literal,
    r: Literal,
    a: Literal,
    b: Literal,
    z: Literal,
}

impl Sizes {
    fn of(ir: &Ir) -> Sizes {
        let l = &ir.layout;
        Sizes {
            n: index(l.dof()),
            s: index(l.stations.len()),
            c: index(l.cams.len()),
            r: index(l.mains.len()),
            a: index(l.additionals.len()),
            b: index(l.bendings.len()),
            z: index(ir.seats.len()),
        }
    }
}

/// `<Name>Params`: one record per element, as the user gives them.
pub fn params_struct(ir: &Ir, vis: &Visibility, name: &Ident, params_name: &Ident) -> TokenStream {
    let Sizes {
        s, c, r, a, b, z, ..
    } = Sizes::of(ir);
    let bending_field = (!ir.layout.bendings.is_empty()).then(|| {
        quote! { pub bending: ::nbm_runtime::params::BendingParams<#b>, }
    });
    let params_doc = format!(
        "Every parameter of [`{name}`], element by element in coordinate order \
         (docs/model.md, \"Parameters\")."
    );
    quote! {
        #[doc = #params_doc]
        #[derive(Clone, Debug)]
        #vis struct #params_name {
            pub motor: ::nbm_runtime::params::MotorParams,
            pub stations: [::nbm_runtime::params::StationParams; #s],
            pub cams: [::nbm_runtime::params::CamParams; #c],
            pub mains: [::nbm_runtime::params::MainParams; #r],
            pub additionals: [::nbm_runtime::params::AdditionalParams; #a],
            pub seats: [::nbm_runtime::params::SeatParams; #z],
            #bending_field
        }
    }
}

/// `<Name>`: the validated parameters and the coefficients `new` precomputes from them.
pub fn model_struct(ir: &Ir, vis: &Visibility, name: &Ident) -> TokenStream {
    let l = &ir.layout;
    let Sizes {
        n,
        s,
        c,
        r,
        a,
        b,
        z,
    } = Sizes::of(ir);
    let model_doc = format!(
        "An n-BM with {} branches and {} degrees of freedom, compiled by `nbm_model!`.\n\n\
         Coordinates: `{}`.",
        l.branch_count(),
        l.dof(),
        l.coordinates.join("`, `")
    );
    quote! {
        #[doc = #model_doc]
        #[derive(Clone, Debug)]
        #vis struct #name {
            inertia: [f64; #n],
            inv_inertia: [f64; #n],
            shaft_stiffness: [f64; #s],
            shaft_damping: [f64; #s],
            chain_stiffness: [f64; #r],
            chain_damping: [f64; #r],
            closing_stiffness: [f64; #r],
            closing_damping: [f64; #r],
            closing_force: [f64; #r],
            additional_stiffness: [f64; #a],
            additional_damping: [f64; #a],
            bending_stiffness: [[f64; #b]; #b],
            bending_damping: [[f64; #b]; #b],
            lash: [f64; #c],
            seat_stiffness: [f64; #z],
            seat_damping: [f64; #z],
            seat_position: [f64; #z],
            cams: [::nbm_runtime::position::Cam; #c],
            drive: ::nbm_runtime::drive::Drive,
        }
    }
}

/// The associated constants of `<Name>`.
pub fn constants(ir: &Ir) -> TokenStream {
    let l = &ir.layout;
    let Sizes { n, c, .. } = Sizes::of(ir);
    let coordinates = &l.coordinates;
    let coordinate_layout = l.coordinate_layout.iter().map(|c| c.literal());
    let cam_branches = l.cams.iter().map(|cam| index(cam.branch));
    let text = symbolic::render(ir, Format::Text);
    let latex = symbolic::render(ir, Format::Latex);
    let mathematica = symbolic::render(ir, Format::Mathematica);
    let descriptor = l.descriptor_yaml();
    quote! {
        /// Degrees of freedom, N.
        pub const DOF: usize = #n;
        /// Coordinate names in order (docs/model.md, "Coordinates").
        pub const COORDINATES: [&'static str; #n] = [#(#coordinates),*];
        /// What each coordinate is, in the same order.
        pub const COORDINATE_LAYOUT: [::nbm_runtime::coordinate::Coordinate; #n] =
            [#(#coordinate_layout),*];
        /// The symbolic model (element forces, residual, Mj, Mb, Mc, Feq) as plain text.
        pub const EQUATIONS_TEXT: &'static str = #text;
        /// The symbolic model as LaTeX.
        pub const EQUATIONS_LATEX: &'static str = #latex;
        /// The symbolic model as Mathematica input, to compare with the original tool.
        pub const EQUATIONS_MATHEMATICA: &'static str = #mathematica;
        /// The structure (DE and MVE) this model was compiled from, as YAML.
        pub const DESCRIPTOR: &'static str = #descriptor;

        /// The branch (1-based) of each cam, in the order of `Model::cams` (docs/model.md,
        /// "Descriptor").
        pub const CAM_BRANCHES: [usize; #c] = [#(#cam_branches),*];
    }
}
