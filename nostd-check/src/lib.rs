//! nbm models in a `#![no_std]` crate: an inline descriptor and the 16-BM file, evaluated with
//! stack-only buffers.
#![no_std]

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{nbm_model, Model};

nbm_model! { pub struct TwoBranch { de: [[1, 1, 1], [0, 1, 1], [0, 1, 0], [0, 1, 1]] } }
nbm_model! { pub struct Camshaft16 = "../examples/models/camshaft16.yaml"; }

/// The accelerations of the 16-BM at a state, as a real-time loop would ask for them.
pub fn accelerations(model: &Camshaft16, t: f64, q: &SVector<f64, 65>, qd: &SVector<f64, 65>) -> SVector<f64, 65> {
    let mut qdd = SVector::zeros();
    model.acceleration(t, q, qd, &mut qdd);
    qdd
}

/// The 16-BM with the parameters written in its descriptor.
pub fn camshaft() -> Result<Camshaft16, nbm_runtime::ParamError> {
    Camshaft16::new(Camshaft16Params::default())
}

/// The energy of the inline model, to show that a model without parameters in its descriptor
/// is built from parameters given in code.
pub fn energy(model: &TwoBranch, q: &SVector<f64, 8>, qd: &SVector<f64, 8>) -> f64 {
    model.energy(q, qd)
}
