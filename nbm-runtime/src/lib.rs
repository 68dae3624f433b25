//! nbm-runtime: what every nbm model runs on.
//!
//! `#![no_std]` unless the `std` feature (on by default) is enabled; `alloc` is required for
//! building a model (profile tables, beam analysis), never for evaluating one.
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod analysis;
/// Shaft bending: influence coefficients of a beam on supports, and modal damping.
pub use nbm_core::beam;
/// What each coordinate is: subsystem, branch and place in the branch's chain.
pub use nbm_core::coordinate;
pub mod contact;
pub mod drive;
#[cfg(feature = "std")]
mod dynamic;
pub mod integrate;
#[cfg(feature = "std")]
mod load;
pub mod model;
pub mod params;
#[cfg(feature = "plot")]
pub mod plot;
pub mod position;
pub mod simulate;
#[cfg(feature = "sweep")]
pub mod sweep;

#[doc(hidden)]
pub mod __private;

pub use beam::{Beam, BeamError, Support, SupportKind};
pub use contact::{ContactLaw, Engagement, Switch};
pub use coordinate::Coordinate;
pub use drive::{Drive, DriveLaw, Torque};
#[cfg(feature = "std")]
pub use dynamic::DynamicModel;
#[cfg(feature = "std")]
pub use load::LoadError;
pub use model::{Jacobians, JacobiansOf, Matrices, MatricesOf, Model, System};
pub use nalgebra;
pub use nbm_macros::nbm_model;
pub use params::ParamError;
pub use params::{
    AdditionalParams, Bending, BendingParams, BendingStation, CamParams, ClosingParams, Damping,
    MainParams, MotorParams, Problem, Shaft, StationParams,
};
pub use position::{Cam, Law, Lift, PositionFunction, PositionLaw, ProfileError, Segment};
