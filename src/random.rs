//! Random states and parameters of realistic magnitude, to check models at states nobody chose.

use std::f64::consts::PI;

use nbm_runtime::beam::{Beam, Support, SupportKind};
use nbm_runtime::drive::Drive;
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::params::{
    AdditionalParams, BendingParams, BendingStation, CamParams, ClosingParams, Damping, MainParams,
    MotorParams, Shaft, StationParams,
};
use nbm_runtime::position::{Law, PositionLaw, Segment};
use rand::Rng;

use crate::oracle::State;

/// A state at which every coordinate has a plausible value: the shaft anywhere on the revolution
/// at a few hundred rpm, twisted by milliradians; deviations of a fraction of a millimetre.
pub fn state<const N: usize, R: Rng>(rng: &mut R, coordinates: &[&str; N]) -> State<N> {
    state_at_speed(rng, coordinates, 20.0..80.0)
}

/// As [`state`], with the shaft turning at a speed drawn from `speeds` [rad/s].
pub fn state_at_speed<const N: usize, R: Rng>(
    rng: &mut R,
    coordinates: &[&str; N],
    speeds: std::ops::Range<f64>,
) -> State<N> {
    let angle = rng.gen_range(0.0..2.0 * PI);
    let speed = rng.gen_range(speeds);
    let mut s = State {
        t: rng.gen_range(0.0..1.0),
        q: SVector::zeros(),
        qd: SVector::zeros(),
        qdd: SVector::zeros(),
    };
    for (i, name) in coordinates.iter().enumerate() {
        if name.starts_with("phi") {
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

fn damping<R: Rng>(rng: &mut R, damped: bool) -> Damping {
    match (damped, rng.gen_bool(0.5)) {
        (false, _) => Damping::Coefficient(0.0),
        (true, true) => Damping::Zeta(rng.gen_range(0.01..0.1)),
        (true, false) => Damping::Coefficient(rng.gen_range(1.0..50.0)),
    }
}

/// The motor with a linear characteristic, or (undriven) a zero torque.
pub fn motor<R: Rng>(rng: &mut R, driven: bool) -> MotorParams {
    MotorParams {
        inertia: rng.gen_range(0.2..1.0),
        drive: if driven {
            Drive::Linear {
                torque: rng.gen_range(10.0..50.0),
                speed: rng.gen_range(30.0..80.0),
                slope: rng.gen_range(1.0..20.0),
            }
        } else {
            Drive::Constant(0.0)
        },
    }
}

pub fn station<R: Rng>(rng: &mut R, damped: bool) -> StationParams {
    StationParams {
        inertia: rng.gen_range(1e-3..5e-3),
        stiffness: rng.gen_range(2e4..1e5),
        damping: damping(rng, damped),
    }
}

/// What a set of random parameters is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Damped, driven by a linear motor characteristic, cams of every kind.
    Forced,
    /// Undamped, undriven, and with smooth (Fourier) cams, so that energy is conserved and its
    /// rate can be taken by finite differences.
    Conservative,
}

/// A smooth cam: a Fourier series with a lift of about a centimetre, at a random phase.
pub fn smooth_cam<R: Rng>(rng: &mut R) -> CamParams {
    let lift = rng.gen_range(0.005..0.012);
    CamParams {
        position: PositionLaw::Fourier {
            a0: lift / 2.0,
            a: vec![-lift / 2.0, rng.gen_range(-0.1..0.1) * lift],
            b: vec![
                rng.gen_range(-0.1..0.1) * lift,
                rng.gen_range(-0.05..0.05) * lift,
            ],
        },
        phase: rng.gen_range(0.0..2.0 * PI),
    }
}

/// A cam with one of the position functions users write: profiles of several laws, a sampled
/// table, a Fourier series; at a random phase.
pub fn cam<R: Rng>(rng: &mut R) -> CamParams {
    let lift = rng.gen_range(0.005..0.012);
    let position = match rng.gen_range(0..4) {
        0 | 1 => {
            let laws = [
                Law::Cycloidal,
                Law::Poly345,
                Law::Poly4567,
                Law::ModifiedSine,
                Law::ModifiedTrapezoid,
            ];
            let rise = rng.gen_range(60.0..120.0_f64).to_radians();
            let top = rng.gen_range(0.0..60.0_f64).to_radians();
            let back = rng.gen_range(60.0..120.0_f64).to_radians();
            PositionLaw::Profile(vec![
                Segment::Rise {
                    law: laws[rng.gen_range(0..laws.len())],
                    angle: rise,
                    lift,
                },
                Segment::Dwell { angle: top },
                Segment::Return {
                    law: laws[rng.gen_range(0..laws.len())],
                    angle: back,
                },
                Segment::Dwell {
                    angle: 2.0 * PI - rise - top - back,
                },
            ])
        }
        2 => PositionLaw::Table(
            (0..72)
                .map(|k| {
                    let x = 2.0 * PI * k as f64 / 72.0;
                    lift * (0.5 - 0.5 * x.cos()) * (1.0 + 0.2 * (2.0 * x).sin())
                })
                .collect(),
        ),
        _ => PositionLaw::Fourier {
            a0: lift / 2.0,
            a: vec![-lift / 2.0, 0.1 * lift],
            b: vec![0.05 * lift, -0.02 * lift],
        },
    };
    CamParams {
        position,
        phase: rng.gen_range(0.0..2.0 * PI),
    }
}

pub fn main<R: Rng>(rng: &mut R, damped: bool) -> MainParams {
    MainParams {
        mass: rng.gen_range(0.1..0.5),
        stiffness: rng.gen_range(1e6..8e6),
        damping: damping(rng, damped),
        closing: ClosingParams {
            stiffness: rng.gen_range(1e4..4e4),
            damping: damping(rng, damped),
            force: rng.gen_range(100.0..400.0),
        },
    }
}

pub fn additional<R: Rng>(rng: &mut R, damped: bool) -> AdditionalParams {
    AdditionalParams {
        mass: rng.gen_range(0.05..0.2),
        stiffness: rng.gen_range(5e6..2e7),
        damping: damping(rng, damped),
    }
}

/// Bending stations spread along a shaft of length 1.2 m on the given supports.
pub fn bending<const B: usize, R: Rng>(
    rng: &mut R,
    damped: bool,
    supports: &[(f64, SupportKind)],
) -> BendingParams<B> {
    let length = 1.2;
    BendingParams {
        zeta: if damped {
            rng.gen_range(0.01..0.05)
        } else {
            0.0
        },
        stations: std::array::from_fn(|b| BendingStation {
            mass: rng.gen_range(0.5..1.5),
            at: length * (b as f64 + 0.5) / B as f64 + rng.gen_range(-0.01..0.01),
        }),
        shaft: Shaft::Beam(Beam {
            length,
            ei: rng.gen_range(5e3..1e4),
            supports: supports
                .iter()
                .map(|&(at, kind)| Support {
                    at: at * length,
                    kind,
                })
                .collect(),
        }),
    }
}

/// Random parameters of a [`Kind`] for a generated `…Params` struct:
/// `random_params!(TableAParams, rng, Kind::Forced)`, or with bending on the given supports (as
/// fractions of the shaft length) `random_params!(XParams, rng, kind, bending: &[...])`.
#[macro_export]
macro_rules! random_params {
    ($ty:ident, $rng:expr, $kind:expr $(, bending: $supports:expr)?) => {{
        let rng = &mut *$rng;
        let damped = $kind == $crate::random::Kind::Forced;
        $ty {
            motor: $crate::random::motor(rng, damped),
            stations: ::std::array::from_fn(|_| $crate::random::station(rng, damped)),
            cams: ::std::array::from_fn(|_| {
                if damped {
                    $crate::random::cam(rng)
                } else {
                    $crate::random::smooth_cam(rng)
                }
            }),
            mains: ::std::array::from_fn(|_| $crate::random::main(rng, damped)),
            additionals: ::std::array::from_fn(|_| $crate::random::additional(rng, damped)),
            $(bending: $crate::random::bending(rng, damped, $supports),)?
        }
    }};
}
