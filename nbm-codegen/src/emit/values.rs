//! Parameter values in generated code: `Default` from the descriptor's own complete params, and
//! (with the runtime's `std`) loading params from YAML at run time against the compiled structure.

use nbm_core::ir::Ir;
use nbm_core::values::{
    DampingValue, DriveValue, LawName, PositionValue, ResolvedParams, SegmentValue, ShaftValue,
    SupportKindValue,
};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

const P: fn() -> TokenStream = || quote! { ::nbm_runtime::params };

/// A float literal; non-finite values (YAML's `.nan`, `.inf`) become constants so that `new`
/// reports them by element instead of the macro failing.
fn num(x: f64) -> TokenStream {
    if x.is_nan() {
        quote! { ::core::f64::NAN }
    } else if x == f64::INFINITY {
        quote! { ::core::f64::INFINITY }
    } else if x == f64::NEG_INFINITY {
        quote! { ::core::f64::NEG_INFINITY }
    } else {
        quote! { #x }
    }
}

/// `from_yaml` on the model and its params, and serde's `Deserialize` for the params, all from
/// the `params` schema; emitted only when the runtime has `std`.
pub fn from_values(ir: &Ir, name: &Ident, params_name: &Ident) -> TokenStream {
    let bending = (!ir.layout.bendings.is_empty())
        .then(|| quote! { bending: nbm::bending_params(values.bending.as_ref())?, });
    quote! {
        ::nbm_runtime::__private::with_std! {
            #[allow(clippy::all)]
            impl #params_name {
                /// Parameters from YAML: a bare `params` mapping, or a whole descriptor whose
                /// structure must be this model's.
                pub fn from_yaml(source: &str) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    let values = ::nbm_runtime::__private::load_params(source, Self::DESCRIPTOR)?;
                    Self::from_values(&values)
                }

                fn from_values(
                    values: &::nbm_runtime::__private::ResolvedParams,
                ) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    use ::nbm_runtime::__private as nbm;
                    ::core::result::Result::Ok(Self {
                        motor: ::core::convert::From::from(&values.motor),
                        stations: nbm::array(&values.stations)?,
                        cams: nbm::array(&values.cams)?,
                        mains: nbm::array(&values.mains)?,
                        additionals: nbm::array(&values.additionals)?,
                        #bending
                    })
                }

                const DESCRIPTOR: &'static str = #name::DESCRIPTOR;
            }

            impl #name {
                /// The model from YAML parameters: a bare `params` mapping, or a whole descriptor
                /// whose structure must be this model's.
                pub fn from_yaml(source: &str) -> ::core::result::Result<Self, ::nbm_runtime::LoadError> {
                    ::core::result::Result::Ok(Self::new(#params_name::from_yaml(source)?)?)
                }
            }

            impl<'de> ::nbm_runtime::__private::serde::Deserialize<'de> for #params_name {
                fn deserialize<D>(deserializer: D) -> ::core::result::Result<Self, D::Error>
                where
                    D: ::nbm_runtime::__private::serde::Deserializer<'de>,
                {
                    let spec = ::nbm_runtime::__private::ParamsSpec::deserialize(deserializer)?;
                    let values = ::nbm_runtime::__private::resolve_params(&spec, Self::DESCRIPTOR)
                        .map_err(<D::Error as ::nbm_runtime::__private::serde::de::Error>::custom)?;
                    Self::from_values(&values)
                        .map_err(<D::Error as ::nbm_runtime::__private::serde::de::Error>::custom)
                }
            }
        }
    }
}

fn damping(value: DampingValue) -> TokenStream {
    let p = P();
    match value {
        DampingValue::Zeta(z) => {
            let z = num(z);
            quote! { #p::Damping::Zeta(#z) }
        }
        DampingValue::Coefficient(b) => {
            let b = num(b);
            quote! { #p::Damping::Coefficient(#b) }
        }
    }
}

fn law(law: LawName) -> TokenStream {
    let variant = match law {
        LawName::Cycloidal => quote!(Cycloidal),
        LawName::Harmonic => quote!(Harmonic),
        LawName::Poly345 => quote!(Poly345),
        LawName::Poly4567 => quote!(Poly4567),
        LawName::ModifiedSine => quote!(ModifiedSine),
        LawName::ModifiedTrapezoid => quote!(ModifiedTrapezoid),
    };
    quote! { ::nbm_runtime::position::Law::#variant }
}

fn position(value: &PositionValue) -> TokenStream {
    let pos = quote! { ::nbm_runtime::position };
    let vec = quote! { ::nbm_runtime::__private::Vec::from };
    match value {
        PositionValue::Profile(segments) => {
            let segments = segments.iter().map(|s| match *s {
                SegmentValue::Dwell { angle } => {
                    let angle = num(angle);
                    quote! { #pos::Segment::Dwell { angle: #angle } }
                }
                SegmentValue::Rise {
                    law: l,
                    angle,
                    lift,
                } => {
                    let (l, angle, lift) = (law(l), num(angle), num(lift));
                    quote! { #pos::Segment::Rise { law: #l, angle: #angle, lift: #lift } }
                }
                SegmentValue::Return { law: l, angle } => {
                    let (l, angle) = (law(l), num(angle));
                    quote! { #pos::Segment::Return { law: #l, angle: #angle } }
                }
            });
            quote! { #pos::PositionLaw::Profile(#vec([#(#segments),*])) }
        }
        PositionValue::Table(samples) => {
            let samples = samples.iter().copied().map(num);
            quote! { #pos::PositionLaw::Table(#vec([#(#samples),*])) }
        }
        PositionValue::Fourier { a0, a, b } => {
            let a0 = num(*a0);
            let a = a.iter().copied().map(num);
            let b = b.iter().copied().map(num);
            quote! { #pos::PositionLaw::Fourier { a0: #a0, a: #vec([#(#a),*]), b: #vec([#(#b),*]) } }
        }
        PositionValue::Linear { ratio } => {
            let ratio = num(*ratio);
            quote! { #pos::PositionLaw::Linear { ratio: #ratio } }
        }
    }
}

/// `Default` for the params struct, from the descriptor's own (complete) params.
pub fn default_impl(ir: &Ir, params_name: &Ident, values: &ResolvedParams) -> TokenStream {
    let p = P();
    let motor_inertia = num(values.motor.inertia);
    let drive = match values.motor.drive {
        DriveValue::Constant(m) => {
            let m = num(m);
            quote! { ::nbm_runtime::drive::Drive::Constant(#m) }
        }
        DriveValue::Linear {
            torque,
            speed,
            slope,
        } => {
            let (torque, speed, slope) = (num(torque), num(speed), num(slope));
            quote! {
                ::nbm_runtime::drive::Drive::Linear { torque: #torque, speed: #speed, slope: #slope }
            }
        }
    };
    let stations = values.stations.iter().map(|s| {
        let (inertia, stiffness, d) = (num(s.inertia), num(s.stiffness), damping(s.damping));
        quote! { #p::StationParams { inertia: #inertia, stiffness: #stiffness, damping: #d } }
    });
    let cams = values.cams.iter().map(|c| {
        let (position, phase) = (position(&c.position), num(c.phase));
        quote! { #p::CamParams { position: #position, phase: #phase } }
    });
    let mains = values.mains.iter().map(|m| {
        let (mass, stiffness, d) = (num(m.mass), num(m.stiffness), damping(m.damping));
        let (cs, cd, force) = (
            num(m.closing.stiffness),
            damping(m.closing.damping),
            num(m.closing.force),
        );
        quote! {
            #p::MainParams {
                mass: #mass,
                stiffness: #stiffness,
                damping: #d,
                closing: #p::ClosingParams { stiffness: #cs, damping: #cd, force: #force },
            }
        }
    });
    let additionals = values.additionals.iter().map(|a| {
        let (mass, stiffness, d) = (num(a.mass), num(a.stiffness), damping(a.damping));
        quote! { #p::AdditionalParams { mass: #mass, stiffness: #stiffness, damping: #d } }
    });
    let bending = values
        .bending
        .as_ref()
        .filter(|_| !ir.layout.bendings.is_empty())
        .map(|b| {
            let zeta = num(b.zeta);
            let stations = b.stations.iter().map(|s| {
                let (mass, at) = (num(s.mass), num(s.at));
                quote! { #p::BendingStation { mass: #mass, at: #at } }
            });
            let shaft = match &b.shaft {
                ShaftValue::Flexibility(rows) => {
                    let size = rows.len();
                    let entries = rows.iter().flatten().copied().map(num);
                    quote! {
                        #p::Shaft::Flexibility(::nbm_runtime::nalgebra::DMatrix::from_row_slice(
                            #size, #size, &[#(#entries),*],
                        ))
                    }
                }
                ShaftValue::Beam { length, ei, supports } => {
                    let (length, ei) = (num(*length), num(*ei));
                    let supports = supports.iter().map(|s| {
                        let at = num(s.at);
                        let kind = match s.kind {
                            SupportKindValue::Pinned => quote!(Pinned),
                            SupportKindValue::Clamped => quote!(Clamped),
                        };
                        quote! { ::nbm_runtime::beam::Support { at: #at, kind: ::nbm_runtime::beam::SupportKind::#kind } }
                    });
                    quote! {
                        #p::Shaft::Beam(::nbm_runtime::beam::Beam {
                            length: #length,
                            ei: #ei,
                            supports: ::nbm_runtime::__private::Vec::from([#(#supports),*]),
                        })
                    }
                }
            };
            quote! { bending: #p::BendingParams { zeta: #zeta, stations: [#(#stations),*], shaft: #shaft }, }
        });
    quote! {
        /// The parameters written in the descriptor.
        #[allow(clippy::all)]
        impl ::core::default::Default for #params_name {
            fn default() -> Self {
                Self {
                    motor: #p::MotorParams { inertia: #motor_inertia, drive: #drive },
                    stations: [#(#stations),*],
                    cams: [#(#cams),*],
                    mains: [#(#mains),*],
                    additionals: [#(#additionals),*],
                    #bending
                }
            }
        }
    }
}
