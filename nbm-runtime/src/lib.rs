//! nbm-runtime: what every nbm model runs on.
//!
//! `#![no_std]` unless the `std` feature (on by default) is enabled; `alloc` is required for
//! building a model (profile tables, beam analysis), never for evaluating one.
//!
//! A model compiled by [`nbm_model!`] from its DE, with its parameters read at run time, and its
//! modes and a run from the rigid rotation:
//!
//! ```
//! use nbm_runtime::analysis::modes;
//! use nbm_runtime::integrate::{Dopri5, Dopri5Options};
//! use nbm_runtime::simulate::{rigid_rotation, Duration, Simulation, SimulationOptions};
//! use nbm_runtime::{nbm_model, Model, System};
//!
//! // Table 1 (a) of the paper: two branches, each a shaft station and a spring-closed follower.
//! nbm_model! { pub struct TwoBranch { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]] } }
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let model = TwoBranch::from_yaml(
//!     "
//! motor: { inertia: 0.5, drive: { linear: { torque: 2.0, speed: 62.832, slope: 5.0 } } }
//! branch:
//!   shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.02 }
//!   cam: { profile: [{ rise: { law: cycloidal, angle_deg: 120, lift: 0.008 } },
//!                    { return: { law: cycloidal, angle_deg: 120 } }, { dwell: { angle_deg: 120 } }] }
//!   main: { mass: 0.3, stiffness: 5.0e6, zeta: 0.05, closing: { stiffness: 2.0e4, force: 300 } }
//! branches: { 2: { cam: { phase_deg: 180 } } }
//! ",
//! )?;
//! assert_eq!(model.coordinates(), ["phi0", "phi1", "phi2", "y1", "y2"]);
//!
//! let speed = 62.832; // rad/s: 600 rpm
//! let start = rigid_rotation(&model, speed);
//! let spectrum = modes(&model, start.t, &start.q, &start.qd)?;
//! assert!(spectrum.main_frequency().unwrap() > 100.0); // Hz
//!
//! let integrator = Dopri5::new(model.dim(), Dopri5Options::default())?;
//! let options = SimulationOptions { duration: Duration::steady_state(), ..Default::default() };
//! let mut simulation = Simulation::new(&model, integrator, start, options)?;
//! simulation.run()?;
//! let summary = simulation.summary();
//! assert!(summary.branches.iter().all(|b| !b.leaves_cam())); // the followers stay on
//! println!("{summary}");
//! # Ok(())
//! # }
//! ```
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
pub use position::{
    Cam, FitReport, Law, Lift, LiftPoints, Peak, PositionFunction, PositionLaw, ProfileError,
    Segment, Smoothing,
};
