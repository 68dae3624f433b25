//! `Name::new`: validates every parameter, naming the element, and precomputes coefficients.
//!
//! Each kind of element is validated by a loop over its parameter records, zipped with the
//! coordinate names: the code is the same size for any number of branches, and the elements are
//! checked in the same order as unrolled (coordinate order, kind after kind).

use nbm_core::ir::{Ir, Param};
use nbm_core::layout::Layout;
use nbm_core::literal::Literal as _;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::terms::{field, index};

/// The runtime's support for generated code.
fn private() -> TokenStream {
    quote! { ::nbm_runtime::__private }
}

/// `pub fn new(params: <Name>Params) -> Result<Self, ParamError>`.
pub fn constructor(ir: &Ir, params_name: &Ident) -> TokenStream {
    let l = &ir.layout;
    let nbm = private();
    let n = index(l.dof());
    let blocks = Blocks::of(l);
    let bending = bending_tables(l);
    let inertias = inertias(l, &blocks);
    let springs = springs(l, &blocks);
    let closing_forces = closing_forces(l, &blocks);
    let cams = cams(l);
    let contacts = contacts(ir);

    quote! {
        /// Validates `params` and builds the model. The error names the element (by its
        /// coordinate, or `cam<j>`) and the parameter.
        pub fn new(params: #params_name) -> ::core::result::Result<Self, ::nbm_runtime::ParamError> {
            #nbm::validate_drive(&params.motor.drive, "phi0")?;
            #bending
            let names = Self::COORDINATES;
            let mut inertia = [0.0; #n];
            inertia[0] = #nbm::positive(params.motor.inertia, "phi0", "inertia")?;
            #inertias
            #springs
            #closing_forces
            #cams
            #contacts
            ::core::result::Result::Ok(Self {
                inv_inertia: inertia.map(|i| 1.0 / i),
                inertia,
                shaft_stiffness,
                shaft_damping,
                chain_stiffness,
                chain_damping,
                closing_stiffness,
                closing_damping,
                closing_force,
                additional_stiffness,
                additional_damping,
                bending_stiffness,
                bending_damping,
                lash,
                seat_stiffness,
                seat_damping,
                seat_position,
                cams,
                drive: params.motor.drive,
            })
        }
    }
}

/// The first coordinate of each block of elements.
struct Blocks {
    stations: usize,
    mains: usize,
    additionals: usize,
    bendings: usize,
}

impl Blocks {
    fn of(l: &Layout) -> Blocks {
        let stations = first_coord(l.stations.iter().map(|s| s.coord), 1);
        let mains = first_coord(l.mains.iter().map(|m| m.coord), 1 + l.stations.len());
        let additionals = first_coord(l.additionals.iter().map(|a| a.coord), mains + l.mains.len());
        let bendings = first_coord(
            l.bendings.iter().map(|w| w.coord),
            additionals + l.additionals.len(),
        );
        Blocks {
            stations,
            mains,
            additionals,
            bendings,
        }
    }
}

/// The first coordinate of a block of elements, whose coordinates are consecutive
/// (docs/model.md, "Coordinates").
fn first_coord(coords: impl IntoIterator<Item = usize>, after: usize) -> usize {
    let coords: Vec<usize> = coords.into_iter().collect();
    let first = coords.first().copied().unwrap_or(after);
    assert!(
        coords.iter().enumerate().all(|(i, &c)| c == first + i),
        "nbm-codegen: the coordinates of a block are consecutive"
    );
    first
}

/// `K` and `B` of the bending stations, validated, as the model stores them (empty without S4).
fn bending_tables(l: &Layout) -> TokenStream {
    if l.bendings.is_empty() {
        return quote! {
            let bending_stiffness: [[f64; 0]; 0] = [];
            let bending_damping: [[f64; 0]; 0] = [];
        };
    }
    let nbm = private();
    let b = index(l.bendings.len());
    let bending_names = l.bendings.iter().map(|w| &l.coordinates[w.coord]);
    quote! {
        let bending: #nbm::Bending<#b> = #nbm::bending(&params.bending, [#(#bending_names),*])?;
        // By column, as nalgebra stores them: `bending_stiffness[l][b]` is K_bl.
        let bending_stiffness = bending.stiffness.data.0;
        let bending_damping = bending.damping.data.0;
    }
}

/// The inertia of every coordinate after the motor's, block by block.
fn inertias(l: &Layout, blocks: &Blocks) -> TokenStream {
    let stations = inertia_loop(
        quote!(stations),
        quote!(inertia),
        "inertia",
        blocks.stations,
    );
    let mains = inertia_loop(quote!(mains), quote!(mass), "mass", blocks.mains);
    let additionals = inertia_loop(
        quote!(additionals),
        quote!(mass),
        "mass",
        blocks.additionals,
    );
    // The bending masses were validated with the rest of the bending parameters.
    let bendings = (!l.bendings.is_empty()).then(|| {
        let first = index(blocks.bendings);
        quote! {
            for (inertia, mass) in inertia.iter_mut().skip(#first).zip(bending.masses) {
                *inertia = mass;
            }
        }
    });
    quote! {
        #stations
        #mains
        #additionals
        #bendings
    }
}

/// The inertia of the block of coordinates from `first`: `record.member` of each of
/// `params.records`, which must be positive.
fn inertia_loop(
    records: TokenStream,
    member: TokenStream,
    label: &str,
    first: usize,
) -> TokenStream {
    let nbm = private();
    let first = index(first);
    quote! {
        for ((inertia, record), name) in inertia
            .iter_mut()
            .skip(#first)
            .zip(&params.#records)
            .zip(names.iter().skip(#first))
        {
            *inertia = #nbm::positive(record.#member, name, #label)?;
        }
    }
}

/// The stiffness and damping of every kind of spring element.
fn springs(l: &Layout, blocks: &Blocks) -> TokenStream {
    let shafts = Springs {
        records: quote!(stations),
        member: quote!(),
        label: "",
        first: blocks.stations,
        count: l.stations.len(),
        stiffness: Param::ShaftStiffness,
        damping: Param::ShaftDamping,
    };
    let chains = Springs {
        records: quote!(mains),
        member: quote!(),
        label: "",
        first: blocks.mains,
        count: l.mains.len(),
        stiffness: Param::ChainStiffness,
        damping: Param::ChainDamping,
    };
    let closings = Springs {
        records: quote!(mains),
        member: quote!(.closing),
        label: "closing.",
        first: blocks.mains,
        count: l.mains.len(),
        stiffness: Param::ClosingStiffness,
        damping: Param::ClosingDamping,
    };
    let additionals = Springs {
        records: quote!(additionals),
        member: quote!(),
        label: "",
        first: blocks.additionals,
        count: l.additionals.len(),
        stiffness: Param::AdditionalStiffness,
        damping: Param::AdditionalDamping,
    };
    let validations = [shafts, chains, closings, additionals].map(|springs| springs.validation());
    quote! { #(#validations)* }
}

/// One kind of spring element: where its parameters are and where the model keeps them.
struct Springs<'a> {
    /// The field of the params holding one record per element.
    records: TokenStream,
    /// The path in a record to the element's `stiffness` and `damping` (empty: the record).
    member: TokenStream,
    /// The prefix of `stiffness` and `damping` in error messages.
    label: &'a str,
    /// The coordinate of the first element, whose inertia sets the damping from ζ.
    first: usize,
    count: usize,
    /// The parameters, and so the model's fields.
    stiffness: fn(usize) -> Param,
    damping: fn(usize) -> Param,
}

impl Springs<'_> {
    /// `let <stiffness> = [..]; let <damping> = [..];`: the stiffness non-negative, the damping
    /// a coefficient or a ratio ζ of the element's critical damping.
    fn validation(&self) -> TokenStream {
        let nbm = private();
        let Springs {
            records, member, ..
        } = self;
        let (stiffness_field, _) = field((self.stiffness)(0));
        let (damping_field, _) = field((self.damping)(0));
        let stiffness_label = format!("{}stiffness", self.label);
        let damping_label = format!("{}damping", self.label);
        let (first, count) = (index(self.first), index(self.count));
        quote! {
            let mut #stiffness_field = [0.0; #count];
            for ((stiffness, record), name) in #stiffness_field
                .iter_mut()
                .zip(&params.#records)
                .zip(names.iter().skip(#first))
            {
                *stiffness = #nbm::non_negative(record #member .stiffness, name, #stiffness_label)?;
            }
            let mut #damping_field = [0.0; #count];
            for ((((damping, record), stiffness), inertia), name) in #damping_field
                .iter_mut()
                .zip(&params.#records)
                .zip(&#stiffness_field)
                .zip(inertia.iter().skip(#first))
                .zip(names.iter().skip(#first))
            {
                *damping = #nbm::damping_coefficient(
                    record #member .damping,
                    *stiffness,
                    *inertia,
                    name,
                    #damping_label,
                )?;
            }
        }
    }
}

/// The closing spring's preload of every main mass, which must be finite.
fn closing_forces(l: &Layout, blocks: &Blocks) -> TokenStream {
    let nbm = private();
    let (first_main, r) = (index(blocks.mains), index(l.mains.len()));
    quote! {
        let mut closing_force = [0.0; #r];
        for ((force, record), name) in closing_force
            .iter_mut()
            .zip(&params.mains)
            .zip(names.iter().skip(#first_main))
        {
            *force = #nbm::finite(record.closing.force, name, "closing.force")?;
        }
    }
}

/// `let cams = [..]`: every cam's position function, built from its profile.
///
/// One `let` per cam rather than an array of `?`s: each early return then drops the cams built
/// so far through one shared chain of drops, where in an array literal every `?` would drop all
/// of the elements before it on its own (O(C²) code).
fn cams(l: &Layout) -> TokenStream {
    let nbm = private();
    let cam_idents: Vec<_> = (0..l.cams.len()).map(|i| format_ident!("cam{i}")).collect();
    let cams = l.cams.iter().enumerate().map(|(i, cam)| {
        let (ident, i, name) = (&cam_idents[i], index(i), format!("cam{}", cam.branch));
        quote! { let #ident = #nbm::cam(&params.cams[#i], #name)?; }
    });
    quote! {
        #(#cams)*
        let cams = [#(#cam_idents),*];
    }
}

/// The lash of every cam's contact, which its law must allow, and every seat's stiffness,
/// damping (ζ on the mass it stops) and position.
fn contacts(ir: &Ir) -> TokenStream {
    let nbm = private();
    let l = &ir.layout;
    let lash = ir.contacts.iter().map(|contact| {
        let (i, name) = (
            index(contact.cam),
            format!("cam{}", l.cams[contact.cam].branch),
        );
        let law = contact.law.literal();
        quote! { #nbm::lash(&params.cams[#i], #law, #name)? }
    });
    let seat_idents: Vec<_> = (0..ir.seats.len())
        .map(|s| format_ident!("seat{s}"))
        .collect();
    let seats = ir.seats.iter().enumerate().map(|(s, seat)| {
        let (ident, si, coord) = (&seat_idents[s], index(s), index(l.mains[seat.main].coord));
        quote! { let #ident = #nbm::seat(&params.seats[#si], inertia[#coord], names[#coord])?; }
    });
    let z = index(ir.seats.len());
    let columns = (0..3).map(|k| {
        let k = index(k);
        quote! { [#(#seat_idents[#k]),*] }
    });
    quote! {
        let lash = [#(#lash),*];
        #(#seats)*
        let [seat_stiffness, seat_damping, seat_position]: [[f64; #z]; 3] = [#(#columns),*];
    }
}
