//! The parameter records: one per element, plain data in SI units with angles in radians
//! (docs/model.md, "Parameters"). They are the one definition of what each element needs:
//!
//! - the `params` schema resolves to them ([`ResolvedParams`], chains as `Vec`s in layout order);
//! - the runtime re-exports them, users fill them in, and a model validates them when it is built;
//! - the macro writes a descriptor's own parameters into generated code as Rust expressions built
//!   from the same definitions ([`Literal`], feature `tokens`): adding a field to a record here is
//!   all it takes for the generated `Default` to carry it.
//!
//! User code (a drive characteristic, a position function) is a trait object in the record;
//! descriptors never produce it.

use alloc::sync::Arc;
use alloc::vec::Vec;
use core::fmt;
use nalgebra::DMatrix;

pub use crate::beam::{Beam, Support, SupportKind};
pub use crate::law::Law;
pub use crate::lift::{LiftPoints, Smoothing};
#[cfg(feature = "tokens")]
pub use crate::literal::Literal;

/// A record: a struct of public fields that is also written as a literal of the same struct (with
/// the feature `tokens`), field by field.
macro_rules! record {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$field_meta:meta])* pub $field:ident : $type:ty ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $( $(#[$field_meta])* pub $field: $type ),*
        }

        #[cfg(feature = "tokens")]
        impl $crate::literal::Literal for $name {
            fn literal(&self) -> ::proc_macro2::TokenStream {
                let fields = [$({
                    let value = $crate::literal::Literal::literal(&self.$field);
                    ::quote::quote! { $field: #value }
                }),*];
                let path = $crate::literal::path(stringify!($name));
                ::quote::quote! { #path { #(#fields),* } }
            }
        }
    };
}
pub(crate) use record;

/// How an element's damping is given: a damping factor ζ, or the coefficient b itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Damping {
    Zeta(f64),
    Coefficient(f64),
}

/// Drive torque and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Torque {
    pub value: f64,
    pub d_angle: f64,
    pub d_speed: f64,
}

/// User-supplied drive characteristics.
pub trait DriveLaw {
    fn torque(&self, t: f64, angle: f64, speed: f64) -> Torque;
}

/// The motor's torque characteristic M0(t, φ0, φ̇0).
#[derive(Clone)]
pub enum Drive {
    /// M = the constant.
    Constant(f64),
    /// M = torque + slope·(speed − φ̇0): the nominal torque at the nominal speed, rising as the
    /// motor is slowed down.
    Linear {
        torque: f64,
        speed: f64,
        slope: f64,
    },
    User(Arc<dyn DriveLaw + Send + Sync>),
}

impl Drive {
    /// The same characteristic run at another nominal speed (rad/s): a linear drive's speed is
    /// replaced, keeping its torque and slope; a constant or user drive is returned as it is.
    pub fn at_speed(&self, speed: f64) -> Drive {
        match self {
            Drive::Linear { torque, slope, .. } => Drive::Linear {
                torque: *torque,
                speed,
                slope: *slope,
            },
            other => other.clone(),
        }
    }

    #[inline]
    pub fn torque(&self, t: f64, angle: f64, speed: f64) -> Torque {
        match self {
            Drive::Constant(value) => Torque {
                value: *value,
                ..Torque::default()
            },
            Drive::Linear {
                torque,
                speed: nominal,
                slope,
            } => Torque {
                value: torque + slope * (nominal - speed),
                d_angle: 0.0,
                d_speed: -slope,
            },
            Drive::User(law) => law.torque(t, angle, speed),
        }
    }
}

impl fmt::Debug for Drive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Drive::Constant(value) => f.debug_tuple("Constant").field(value).finish(),
            Drive::Linear {
                torque,
                speed,
                slope,
            } => f
                .debug_struct("Linear")
                .field("torque", torque)
                .field("speed", speed)
                .field("slope", slope)
                .finish(),
            Drive::User(_) => f.write_str("User(..)"),
        }
    }
}

/// Two user drives are equal when they are the same object.
impl PartialEq for Drive {
    fn eq(&self, other: &Drive) -> bool {
        match (self, other) {
            (Drive::Constant(a), Drive::Constant(b)) => a == b,
            (
                Drive::Linear {
                    torque,
                    speed,
                    slope,
                },
                Drive::Linear {
                    torque: t,
                    speed: s,
                    slope: k,
                },
            ) => (torque, speed, slope) == (t, s, k),
            (Drive::User(a), Drive::User(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// Lift and its first three derivatives with respect to the cam angle.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Lift {
    pub value: f64,
    pub d1: f64,
    pub d2: f64,
    pub d3: f64,
}

/// User-supplied position functions.
pub trait PositionFunction {
    fn eval(&self, angle: f64) -> Lift;
}

/// One segment of a cam profile; angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Segment {
    Dwell {
        angle: f64,
    },
    Rise {
        law: Law,
        angle: f64,
        lift: f64,
    },
    /// Back to 0 from the lift reached so far.
    Return {
        law: Law,
        angle: f64,
    },
}

/// A cam's position function Π(φ) (docs/model.md, "Position functions").
#[derive(Clone)]
pub enum PositionLaw {
    Profile(Vec<Segment>),
    /// Lift samples at the uniform angles 2πk/n, k = 0..n (n = the table's length, the sample at
    /// 2π being the first one again), over one revolution.
    Table(Vec<f64>),
    /// Measured lift points at angles of any spacing over one revolution, through which (or,
    /// with smoothing, near which) a periodic quintic spline passes.
    Points(LiftPoints),
    /// a0 + Σ_k a[k-1] cos kφ + b[k-1] sin kφ; a shorter list is padded with zeros.
    Fourier {
        a0: f64,
        a: Vec<f64>,
        b: Vec<f64>,
    },
    /// Π = ratio·φ (not periodic).
    Linear {
        ratio: f64,
    },
    User(Arc<dyn PositionFunction + Send + Sync>),
}

impl fmt::Debug for PositionLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PositionLaw::Profile(segments) => f.debug_tuple("Profile").field(segments).finish(),
            PositionLaw::Table(samples) => f.debug_tuple("Table").field(samples).finish(),
            PositionLaw::Points(points) => f.debug_tuple("Points").field(points).finish(),
            PositionLaw::Fourier { a0, a, b } => f
                .debug_struct("Fourier")
                .field("a0", a0)
                .field("a", a)
                .field("b", b)
                .finish(),
            PositionLaw::Linear { ratio } => {
                f.debug_struct("Linear").field("ratio", ratio).finish()
            }
            PositionLaw::User(_) => f.write_str("User(..)"),
        }
    }
}

/// Two user position functions are equal when they are the same object.
impl PartialEq for PositionLaw {
    fn eq(&self, other: &PositionLaw) -> bool {
        match (self, other) {
            (PositionLaw::Profile(a), PositionLaw::Profile(b)) => a == b,
            (PositionLaw::Table(a), PositionLaw::Table(b)) => a == b,
            (PositionLaw::Points(a), PositionLaw::Points(b)) => a == b,
            (
                PositionLaw::Fourier { a0, a, b },
                PositionLaw::Fourier {
                    a0: a0_other,
                    a: a_other,
                    b: b_other,
                },
            ) => (a0, a, b) == (a0_other, a_other, b_other),
            (PositionLaw::Linear { ratio }, PositionLaw::Linear { ratio: other }) => ratio == other,
            (PositionLaw::User(a), PositionLaw::User(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// How the contact element of a cam, the chain element between the cam and its first main mass,
/// transmits force (docs/model.md, "Contact"). Chosen per branch (`contact` in the `params`
/// schema); what each law does is nbm-runtime's `contact` module.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ContactLaw {
    /// The follower is held on its cam, as in a groove: the element transmits its whole force,
    /// pulling as well as pushing.
    #[default]
    Bilateral,
    /// The follower can only be pushed: the element transmits its spring-damper force, clamped at
    /// zero, while it is compressed beyond the lash ([`CamParams::lash`]), and nothing otherwise.
    Unilateral,
}

impl ContactLaw {
    pub const ALL: [ContactLaw; 2] = [ContactLaw::Bilateral, ContactLaw::Unilateral];

    /// The name used in descriptors.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactLaw::Bilateral => "bilateral",
            ContactLaw::Unilateral => "unilateral",
        }
    }
}

record! {
    /// The motor: S1 station 0.
    #[derive(Clone, Debug, PartialEq)]
    pub struct MotorParams {
        pub inertia: f64,
        pub drive: Drive,
    }
}

record! {
    /// An S1 station and the shaft segment leading into it.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct StationParams {
        pub inertia: f64,
        pub stiffness: f64,
        pub damping: Damping,
    }
}

record! {
    /// A branch's cam: `Π_j(φ) = position(φ − phase)`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct CamParams {
        pub position: PositionLaw,
        /// Phase in radians.
        pub phase: f64,
        /// Lash of the cam's contact (m): how far the follower must be pushed before a unilateral
        /// contact transmits force. Always 0 for a bilateral contact.
        pub lash: f64,
    }
}

record! {
    /// The closing spring of a main mass: stiffness c′, damping, constant force g.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct ClosingParams {
        pub stiffness: f64,
        pub damping: Damping,
        /// Constant force g (N; preload plus weight), acting against the lift.
        pub force: f64,
    }
}

record! {
    /// An S2 main mass, the chain element leading to it and its closing spring.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct MainParams {
        pub mass: f64,
        pub stiffness: f64,
        pub damping: Damping,
        pub closing: ClosingParams,
    }
}

record! {
    /// The seat of a branch's last main mass: a unilateral stop at the absolute position
    /// `position` (m, along the lift), pushing the mass up while it is below it.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct SeatParams {
        pub stiffness: f64,
        pub damping: Damping,
        pub position: f64,
    }
}

record! {
    /// An S3 additional mass and the element leading to it.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct AdditionalParams {
        pub mass: f64,
        pub stiffness: f64,
        pub damping: Damping,
    }
}

record! {
    /// An S4 bending station: its mass and its axial position x (m).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct BendingStation {
        pub mass: f64,
        pub at: f64,
    }
}

/// The shaft's flexibility: the matrix α [m/N] itself, or a beam to compute it from.
#[derive(Clone, Debug, PartialEq)]
pub enum Shaft {
    Flexibility(DMatrix<f64>),
    Beam(Beam),
}

/// The bending subsystem S4: one station per bending coordinate (a fixed-size array in a
/// generated model's parameters, a `Vec` where the structure is known only at run time).
#[derive(Clone, Debug, PartialEq)]
pub struct BendingParams<Stations> {
    /// Modal damping ratio ζb of every bending mode.
    pub zeta: f64,
    pub stations: Stations,
    pub shaft: Shaft,
}

/// Every parameter of a model, each chain in layout order (docs/model.md, "Coordinates").
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedParams {
    pub motor: MotorParams,
    pub stations: Vec<StationParams>,
    pub cams: Vec<CamParams>,
    pub mains: Vec<MainParams>,
    pub additionals: Vec<AdditionalParams>,
    /// One per seated branch, in cam order (docs/model.md, "Contact").
    pub seats: Vec<SeatParams>,
    /// Present exactly when DE has four rows.
    pub bending: Option<BendingParams<Vec<BendingStation>>>,
}

#[cfg(feature = "tokens")]
mod literals {
    use super::*;
    use crate::literal::{path, Literal};
    use proc_macro2::TokenStream;
    use quote::quote;

    impl Literal for Damping {
        fn literal(&self) -> TokenStream {
            let damping = path("Damping");
            match self {
                Damping::Zeta(zeta) => {
                    let zeta = zeta.literal();
                    quote! { #damping::Zeta(#zeta) }
                }
                Damping::Coefficient(b) => {
                    let b = b.literal();
                    quote! { #damping::Coefficient(#b) }
                }
            }
        }
    }

    impl Literal for Drive {
        fn literal(&self) -> TokenStream {
            let drive = path("Drive");
            match self {
                Drive::Constant(torque) => {
                    let torque = torque.literal();
                    quote! { #drive::Constant(#torque) }
                }
                Drive::Linear {
                    torque,
                    speed,
                    slope,
                } => {
                    let (torque, speed, slope) =
                        (torque.literal(), speed.literal(), slope.literal());
                    quote! { #drive::Linear { torque: #torque, speed: #speed, slope: #slope } }
                }
                Drive::User(_) => user_code(),
            }
        }
    }

    impl Literal for Segment {
        fn literal(&self) -> TokenStream {
            let segment = path("Segment");
            match self {
                Segment::Dwell { angle } => {
                    let angle = angle.literal();
                    quote! { #segment::Dwell { angle: #angle } }
                }
                Segment::Rise { law, angle, lift } => {
                    let (law, angle, lift) = (law.literal(), angle.literal(), lift.literal());
                    quote! { #segment::Rise { law: #law, angle: #angle, lift: #lift } }
                }
                Segment::Return { law, angle } => {
                    let (law, angle) = (law.literal(), angle.literal());
                    quote! { #segment::Return { law: #law, angle: #angle } }
                }
            }
        }
    }

    impl Literal for PositionLaw {
        fn literal(&self) -> TokenStream {
            let position = path("PositionLaw");
            match self {
                PositionLaw::Profile(segments) => {
                    let segments = segments.literal();
                    quote! { #position::Profile(#segments) }
                }
                PositionLaw::Table(samples) => {
                    let samples = samples.literal();
                    quote! { #position::Table(#samples) }
                }
                PositionLaw::Points(points) => {
                    let points = points.literal();
                    quote! { #position::Points(#points) }
                }
                PositionLaw::Fourier { a0, a, b } => {
                    let (a0, a, b) = (a0.literal(), a.literal(), b.literal());
                    quote! { #position::Fourier { a0: #a0, a: #a, b: #b } }
                }
                PositionLaw::Linear { ratio } => {
                    let ratio = ratio.literal();
                    quote! { #position::Linear { ratio: #ratio } }
                }
                PositionLaw::User(_) => user_code(),
            }
        }
    }

    impl Literal for Shaft {
        fn literal(&self) -> TokenStream {
            let shaft = path("Shaft");
            match self {
                Shaft::Flexibility(alpha) => {
                    let alpha = alpha.literal();
                    quote! { #shaft::Flexibility(#alpha) }
                }
                Shaft::Beam(beam) => {
                    let beam = beam.literal();
                    quote! { #shaft::Beam(#beam) }
                }
            }
        }
    }

    impl Literal for LiftPoints {
        fn literal(&self) -> TokenStream {
            let (angles, lifts) = (self.angles.literal(), self.lifts.literal());
            let smoothing = match self.smoothing {
                Some(Smoothing { knots }) => {
                    let smoothing = path("Smoothing");
                    quote! { ::core::option::Option::Some(#smoothing { knots: #knots }) }
                }
                None => quote! { ::core::option::Option::None },
            };
            let points = path("LiftPoints");
            quote! { #points { angles: #angles, lifts: #lifts, smoothing: #smoothing } }
        }
    }

    /// A descriptor cannot hold user code, so its parameters never reach this.
    fn user_code() -> TokenStream {
        quote! { ::core::compile_error!("user code cannot be written into generated code") }
    }
}
