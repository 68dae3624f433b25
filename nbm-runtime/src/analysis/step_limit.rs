//! How large a fixed step may be for a model: from the eigenvalues of its state matrix at the
//! start, the step at which the fastest modes leave an explicit method's stability region, or
//! are no longer resolved by the implicit one.

use core::f64::consts::PI;
use core::fmt;

use nalgebra::allocator::Allocator;
use nalgebra::{Complex, DefaultAllocator, Dim};

use super::{eigenvalues, modulus, state_matrix, AnalysisError};
use crate::integrate::{MethodName, State};
use crate::model::System;

/// The stability polynomial `R(z)` of classic RK4, coefficients from `z⁰`: a mode `λ` stays
/// bounded while `|R(hλ)| ≤ 1`, which reaches `|hλ| = 2√2 ≈ 2.83` on the imaginary axis (an
/// undamped mode) and 2.785 on the real one.
const RK4_STABILITY: [f64; 5] = [1.0, 1.0, 1.0 / 2.0, 1.0 / 6.0, 1.0 / 24.0];

/// The stability polynomial of DOPRI5's fifth-order solution (Hairer, Nørsett & Wanner I,
/// §II.4): 3.31 on the real axis, barely 1 along the imaginary one.
const DOPRI5_STABILITY: [f64; 7] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 600.0,
];

/// How far along its direction `|hλ|` is scanned for the edge of a stability region, in steps
/// of [`SCAN_STEP`]: beyond the reach of both explicit methods in every direction.
const SCAN_REACH: f64 = 8.0;
const SCAN_STEP: f64 = 1e-2;

/// `|R(z)|` up to this above 1 counts as stable: the rounding of a mode on the imaginary axis,
/// and an undamped eigenvalue's real part of rounding size.
const STABLE_SLACK: f64 = 1e-9;

/// What bounds a fixed step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepBound {
    /// An explicit method (rk4, dopri5): beyond it the mode grows without bound.
    Stability,
    /// Generalized-α, unconditionally stable: beyond it a step spans more than half the mode's
    /// period, which it can no longer resolve (it aliases, or is damped away numerically).
    Resolution,
}

/// The largest fixed step of a method for a model at a state, and the mode that sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimit {
    pub method: MethodName,
    pub bound: StepBound,
    /// The step (s).
    pub limit: f64,
    /// The eigenvalue of the state matrix that sets it (1/s).
    pub eigenvalue: Complex<f64>,
}

impl StepLimit {
    /// The mode's undamped natural frequency `|λ| / 2π` (Hz).
    pub fn frequency_hz(&self) -> f64 {
        modulus(&self.eigenvalue) / (2.0 * PI)
    }

    /// `Err` when `step` (s) is above the limit.
    pub fn check(&self, step: f64) -> Result<(), StepTooLarge> {
        if step > self.limit {
            Err(StepTooLarge { step, limit: *self })
        } else {
            Ok(())
        }
    }
}

/// A fixed step above its [`StepLimit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTooLarge {
    pub step: f64,
    pub limit: StepLimit,
}

impl fmt::Display for StepTooLarge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let limit = &self.limit;
        let why = match limit.bound {
            StepBound::Stability => "stability limit",
            StepBound::Resolution => "resolution limit (two steps a period)",
        };
        write!(
            f,
            "the fixed step {:e} s is above {}'s {why} {:.3e} s for the mode at {:.1} Hz",
            self.step,
            limit.method.as_str(),
            limit.limit,
            limit.frequency_hz()
        )
    }
}

/// The largest fixed step of `method` for `model` linearized at `state` (the state matrix, as
/// [`super::modes`] has it), over every mode; `None` when no mode bounds it (a model without
/// vibrations).
///
/// - rk4 and dopri5: the step at which `hλ` of some mode leaves the method's stability region,
///   along that mode's own direction in the complex plane (for an undamped mode of RK4,
///   `2√2 / ω`). Modes that grow by themselves (`Re λ > 0`) are the model's, not the method's,
///   and are left out.
/// - gen-alpha: half the period of the fastest oscillatory mode, `π / |λ|`: a longer step cannot
///   represent the mode at all.
pub fn fixed_step_limit<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    state: &State<D>,
    method: MethodName,
) -> Result<Option<StepLimit>, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let matrix = state_matrix(model, state.t, &state.q, &state.qd)?;
    let (bound, polynomial): (StepBound, &[f64]) = match method {
        MethodName::Rk4 => (StepBound::Stability, &RK4_STABILITY),
        MethodName::Dopri5 => (StepBound::Stability, &DOPRI5_STABILITY),
        MethodName::GenAlpha => (StepBound::Resolution, &[]),
    };
    let mut best: Option<StepLimit> = None;
    for eigenvalue in eigenvalues(&matrix)? {
        let size = modulus(&eigenvalue);
        let limit = match bound {
            _ if size == 0.0 => continue,
            StepBound::Stability if eigenvalue.re > STABLE_SLACK * size => continue,
            StepBound::Stability => stability_reach(polynomial, eigenvalue / size) / size,
            StepBound::Resolution if eigenvalue.im == 0.0 => continue,
            StepBound::Resolution => PI / size,
        };
        if best.is_none_or(|b| limit < b.limit) {
            best = Some(StepLimit {
                method,
                bound,
                limit,
                eigenvalue,
            });
        }
    }
    Ok(best)
}

/// The first `r` at which `|R(r·direction)|` exceeds 1, `direction` of modulus 1: scanned
/// outward, then bisected.
fn stability_reach(polynomial: &[f64], direction: Complex<f64>) -> f64 {
    let stable = |r: f64| {
        let z = direction * r;
        let value = polynomial
            .iter()
            .rev()
            .fold(Complex::new(0.0, 0.0), |sum, &c| sum * z + c);
        modulus(&value) <= 1.0 + STABLE_SLACK
    };
    let mut inside = 0.0;
    while inside < SCAN_REACH && stable(inside + SCAN_STEP) {
        inside += SCAN_STEP;
    }
    let mut outside = inside + SCAN_STEP;
    for _ in 0..50 {
        let middle = 0.5 * (inside + outside);
        if stable(middle) {
            inside = middle;
        } else {
            outside = middle;
        }
    }
    inside
}
