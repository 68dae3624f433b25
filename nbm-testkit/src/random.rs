//! Random states of realistic magnitude, to check models at states nobody chose.

use std::f64::consts::PI;

use nbm_core::coordinate::{Coordinate, Kind};
use nbm_core::Layout;
use nbm_runtime::nalgebra::DVector;
use rand::Rng;

use crate::descriptors::Structure;
use crate::oracle::State;

/// A state at which every coordinate has a plausible value: the shaft anywhere on the revolution
/// at a few hundred rpm, twisted by milliradians; deviations of a fraction of a millimetre.
pub fn state<R: Rng>(rng: &mut R, coordinates: &[Coordinate]) -> State {
    state_at_speed(rng, coordinates, 20.0..80.0)
}

/// As [`state`], with the shaft turning at a speed drawn from `speeds` [rad/s].
pub fn state_at_speed<R: Rng>(
    rng: &mut R,
    coordinates: &[Coordinate],
    speeds: std::ops::Range<f64>,
) -> State {
    let n = coordinates.len();
    let angle = rng.gen_range(0.0..2.0 * PI);
    let speed = rng.gen_range(speeds);
    let mut s = State {
        t: rng.gen_range(0.0..1.0),
        q: DVector::zeros(n),
        qd: DVector::zeros(n),
        qdd: DVector::zeros(n),
    };
    for (i, coordinate) in coordinates.iter().enumerate() {
        if matches!(coordinate.kind, Kind::Motor | Kind::Station) {
            s.q[i] = angle + rng.gen_range(-2e-3..2e-3);
            s.qd[i] = speed + rng.gen_range(-0.5..0.5);
            s.qdd[i] = rng.gen_range(-500.0..500.0);
        } else {
            s.q[i] = rng.gen_range(-2e-4..2e-4);
            s.qd[i] = rng.gen_range(-0.05..0.05);
            s.qdd[i] = rng.gen_range(-200.0..200.0);
        }
    }
    s
}

/// The structure of a compiled model, from its `DESCRIPTOR` (or any descriptor's text).
pub fn structure_of(descriptor: &str) -> Structure {
    let layout: Layout = nbm_core::yaml::load(descriptor)
        .expect("a compiled model's descriptor is valid")
        .layout;
    Structure {
        de: layout.de(),
        mve: layout.mve(),
    }
}
