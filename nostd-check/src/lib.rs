//! nbm models in a `#![no_std]` crate: an inline descriptor and the 16-BM file, evaluated with
//! stack-only buffers, and a two-branch model stepped by the fixed-step integrators the way a
//! firmware's timer interrupt would step it.
//!
//! Nothing here allocates: the integrators keep their storage inside themselves, on the stack
//! of the caller. That is a few kilobytes for [`CamPair`] (N = 9). For a large model keep the
//! integrator in a `static` instead: `GeneralizedAlpha<Const<65>>` (the 16-BM) holds about
//! 135 KB, three 65×65 Jacobians and an LU factorization, far more than an interrupt's stack.
#![no_std]

use nbm_runtime::integrate::{
    AlphaCoefficients, GeneralizedAlpha, GeneralizedAlphaOptions, IntegrationError, Integrator,
    Rk4, State, Stepping,
};
use nbm_runtime::nalgebra::{Const, SVector};
use nbm_runtime::{nbm_model, Model};

nbm_model! { pub struct TwoBranch { de: [[1, 1, 1], [0, 1, 1], [0, 1, 0], [0, 1, 1]] } }
nbm_model! { pub struct Camshaft16 = "../examples/models/camshaft16.yaml"; }
nbm_model! { pub struct CamPair = "models/two_branch.yaml"; }

/// The state of [`CamPair`].
pub type PairState = State<Const<{ CamPair::DOF }>>;

/// The accelerations of the 16-BM at a state, as a real-time loop would ask for them.
pub fn accelerations(
    model: &Camshaft16,
    t: f64,
    q: &SVector<f64, 65>,
    qd: &SVector<f64, 65>,
) -> SVector<f64, 65> {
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

/// Two branches of the 16-BM, with the parameters written in `models/two_branch.yaml`.
pub fn cam_pair() -> Result<CamPair, nbm_runtime::ParamError> {
    CamPair::new(CamPairParams::default())
}

/// The rigid rotation at `speed` (rad/s) at time 0: every shaft angle turning at the speed,
/// nothing deflected (what `nbm_runtime::simulate::rigid_rotation` gives with `std`).
pub fn rigid_rotation(speed: f64) -> PairState {
    let mut state: PairState = State::zeros(Const);
    for (rate, name) in state.qd.iter_mut().zip(CamPair::COORDINATES) {
        if name.starts_with("phi") {
            *rate = speed;
        }
    }
    state
}

/// `ticks` fixed RK4 steps of `h` (s) from `start`, one call of `step` per tick.
pub fn step_rk4(
    model: &CamPair,
    start: PairState,
    h: f64,
    ticks: usize,
) -> Result<PairState, IntegrationError> {
    let integrator = Rk4::new(Const, h)?;
    run(integrator, model, start, h, ticks)
}

/// `ticks` fixed steps of `h` (s) of Chung–Hulbert generalized-α with spectral radius
/// `rho_inf` at infinite frequency, from `start`, one call of `step` per tick.
pub fn step_generalized_alpha(
    model: &CamPair,
    start: PairState,
    h: f64,
    rho_inf: f64,
    ticks: usize,
) -> Result<PairState, IntegrationError> {
    let options = GeneralizedAlphaOptions {
        stepping: Stepping::Fixed(h),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let integrator =
        GeneralizedAlpha::new(Const, AlphaCoefficients::chung_hulbert(rho_inf)?, options)?;
    run(integrator, model, start, h, ticks)
}

/// The real-time loop: each tick aims at its own time `t0 + k h`, so that rounding never
/// accumulates into a drift of the clock.
fn run<I: Integrator<Const<{ CamPair::DOF }>>>(
    mut integrator: I,
    model: &CamPair,
    start: PairState,
    h: f64,
    ticks: usize,
) -> Result<PairState, IntegrationError> {
    let mut state = start;
    for tick in 1..=ticks {
        integrator.step(model, &mut state, start.t + tick as f64 * h)?;
    }
    Ok(state)
}
