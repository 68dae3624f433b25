//! Time integrators for second-order models `r(t, q, q̇, q̈) = 0`.
//!
//! Every integrator advances a [`State`] by one accepted step per call to [`Integrator::step`],
//! never past the `t_end` it is given (the last step is clamped onto it), keeps its stage storage
//! inside itself (no heap allocation in a step, `no_std`), counts its work in [`Stats`] and
//! interpolates the last step with [`Integrator::dense`].
//!
//! - [`Rk4`]: fixed-step classic Runge–Kutta on `x = (q, q̇)`, for real-time loops.
//! - [`Dopri5`]: Dormand–Prince 5(4) as in Hairer's DOPRI5 (error norm, PI step control, initial
//!   step estimate, continuous extension), adaptive or at a fixed step.
//! - [`GeneralizedAlpha`]: implicit Chung–Hulbert generalized-α (Newmark's average acceleration
//!   and HHT-α as special cases), Newton on the model's analytic Jacobians, fixed or adaptive.
//!
//! The integrators remember the state they left behind: when the next call gets that same state
//! they reuse what they know about it (DOPRI5's first stage, the end accelerations of RK4 and
//! generalized-α); a state changed by the caller in between (an event, a restart) is taken as a
//! new start.

mod dopri5;
mod generalized_alpha;
mod lu;
mod method;
mod rk4;

use core::fmt;

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, U1};

use crate::model::System;

pub use dopri5::{Dopri5, Dopri5Options};
pub use generalized_alpha::{AlphaCoefficients, GeneralizedAlpha, GeneralizedAlphaOptions};
pub use method::{AnyIntegrator, Method, MethodError, MethodName, DEFAULT_RHO_INF};
pub use rk4::Rk4;

/// What went wrong in a step, and when. `coordinate` indexes `Model::coordinates()`; the
/// message names it by index ([`IntegrationError::describe`] lets a caller that knows the names
/// write one instead).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationError {
    /// A non-finite state component or model output appeared.
    NonFinite { t: f64, coordinate: usize },
    /// The adaptive step cannot shrink further; `coordinate` had the largest estimated error.
    StepTooSmall {
        t: f64,
        step: f64,
        coordinate: usize,
    },
    /// Newton's iteration did not converge; `coordinate` had the largest scaled residual.
    NewtonDiverged {
        t: f64,
        iterations: usize,
        coordinate: usize,
    },
    /// The step budget (`max_steps` in the options) is spent.
    TooManySteps { t: f64, steps: usize },
    /// An option or argument is out of range; the text says which and why.
    InvalidOptions(&'static str),
}

impl IntegrationError {
    /// The message, with the coordinate it refers to written as `coordinate` writes it.
    pub fn describe(
        &self,
        f: &mut fmt::Formatter<'_>,
        coordinate: &dyn fmt::Display,
    ) -> fmt::Result {
        match *self {
            IntegrationError::NonFinite { t, .. } => {
                write!(f, "non-finite value of {coordinate} at t = {t} s")
            }
            IntegrationError::StepTooSmall { t, step, .. } => write!(
                f,
                "step size {step} s too small at t = {t} s (largest error in {coordinate})"
            ),
            IntegrationError::NewtonDiverged { t, iterations, .. } => write!(
                f,
                "Newton iteration did not converge in {iterations} iterations at t = {t} s \
                 (largest residual in {coordinate})"
            ),
            IntegrationError::TooManySteps { t, steps } => {
                write!(f, "all {steps} allowed steps taken at t = {t} s")
            }
            IntegrationError::InvalidOptions(why) => write!(f, "invalid options: {why}"),
        }
    }

    /// The coordinate the error refers to, if any.
    pub fn coordinate(&self) -> Option<usize> {
        match *self {
            IntegrationError::NonFinite { coordinate, .. }
            | IntegrationError::StepTooSmall { coordinate, .. }
            | IntegrationError::NewtonDiverged { coordinate, .. } => Some(coordinate),
            IntegrationError::TooManySteps { .. } | IntegrationError::InvalidOptions(_) => None,
        }
    }
}

/// `coordinate 3`: a coordinate by its index.
struct Indexed(Option<usize>);

impl fmt::Display for Indexed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, "coordinate {i}"),
            None => Ok(()),
        }
    }
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.describe(f, &Indexed(self.coordinate()))
    }
}

impl core::error::Error for IntegrationError {}

/// Work counters since the integrator was built.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps attempted: `accepted + rejected`, plus one that failed with an error.
    pub steps: usize,
    pub accepted: usize,
    /// Steps rejected and retried smaller, after the error test or a failed stage or Newton
    /// iteration.
    pub rejected: usize,
    /// Model evaluations: calls of `acceleration` or `residual`.
    pub evaluations: usize,
    /// Calls of `jacobians`.
    pub jacobians: usize,
    /// LU factorizations of the Newton iteration matrix.
    pub factorizations: usize,
}

/// The state of a second-order system: `Copy` for a generated model's `State<Const<N>>`.
#[derive(Clone, Debug, PartialEq)]
pub struct State<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    pub t: f64,
    pub q: OVector<f64, D>,
    pub qd: OVector<f64, D>,
}

impl<const N: usize> Copy for State<Const<N>> {}

impl<D: Dim> State<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Time 0 and every coordinate and rate 0, in dimension `dim`.
    pub fn zeros(dim: D) -> Self {
        State {
            t: 0.0,
            q: OVector::zeros_generic(dim, U1),
            qd: OVector::zeros_generic(dim, U1),
        }
    }

    /// The dimension of the state.
    pub fn dim(&self) -> D {
        self.q.shape_generic().0
    }
}

/// Why a call of [`Integrator::step`] returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// One step was taken and `t_end` lies ahead.
    Advanced,
    /// The state is at `t_end` (reached by this step, or already there).
    ReachedEnd,
}

/// How the step size is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stepping {
    /// Error-controlled steps; `initial: None` estimates the first one (Hairer's `hinit`).
    Adaptive { initial: Option<f64> },
    /// Every step of this size (the last one clamped to `t_end`), without error control.
    Fixed(f64),
}

impl Default for Stepping {
    fn default() -> Self {
        Stepping::Adaptive { initial: None }
    }
}

impl Stepping {
    /// The step size, when it is fixed.
    pub fn fixed(&self) -> Option<f64> {
        match *self {
            Stepping::Fixed(h) => Some(h),
            Stepping::Adaptive { .. } => None,
        }
    }
}

impl Stepping {
    fn validate(self) -> Result<(), IntegrationError> {
        match self {
            Stepping::Adaptive { initial: None } => Ok(()),
            Stepping::Adaptive { initial: Some(h) } => {
                positive(h, "the initial step must be positive and finite").map(drop)
            }
            Stepping::Fixed(h) => {
                positive(h, "the fixed step must be positive and finite").map(drop)
            }
        }
    }
}

/// The absolute tolerance that goes with a relative tolerance `rtol` when only `rtol` is given
/// (a sweep, the steady run of a Floquet analysis): a thousandth of it.
///
/// A component's error weight is `atol + rtol |y|`, so whatever is smaller than `atol / rtol`
/// is held to the absolute `atol`. At 1e-3 that is the deflections (m) and their rates (m/s),
/// a millimetre or less and passing through zero, where a purely relative test would ask for
/// ever more accuracy; they are resolved to `rtol` of a millimetre (a nanometre at rtol 1e-6),
/// while the shaft angles and speeds, of order one and more, stay under relative control.
pub fn default_atol(rtol: f64) -> f64 {
    1e-3 * rtol
}

/// A time integrator of second-order models.
pub trait Integrator<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Advances `state` by one accepted step towards `t_end`, never beyond it. On error the
    /// state is left as it was.
    fn step<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &mut State<D>,
        t_end: f64,
    ) -> Result<StepOutcome, IntegrationError>;

    /// `(q, q̇)` at `t` within the last accepted step `[t_prev, t_now]`; `None` outside it, before
    /// the first step and after a failed one.
    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)>;

    /// Work done so far.
    fn stats(&self) -> Stats;

    /// The step size of an integrator at a fixed step; `None` for an adaptive one.
    fn fixed_step(&self) -> Option<f64> {
        None
    }

    /// The coordinate that limited the last step of an adaptive integrator: the one with the
    /// largest error estimate. `None` at a fixed step, where no coordinate limits it.
    fn limiting_coordinate(&self) -> Option<usize> {
        None
    }
}

/// How far beyond its size a fixed step may stretch to land on `t_end`: enough to absorb the
/// rounding of `t` accumulated over many steps, so that no sliver of a step is left over.
const FIXED_STRETCH: f64 = 1.0 + 1e-9;
/// Hairer's stretch for adaptive steps: a last step up to 1 % longer rather than a tiny one after.
const ADAPTIVE_STRETCH: f64 = 1.01;

fn positive(x: f64, why: &'static str) -> Result<f64, IntegrationError> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(IntegrationError::InvalidOptions(why))
    }
}

/// A positive step bound: finite or `f64::INFINITY`.
fn step_bound(x: f64, why: &'static str) -> Result<(), IntegrationError> {
    if x > 0.0 {
        Ok(())
    } else {
        Err(IntegrationError::InvalidOptions(why))
    }
}

fn tolerances(rtol: f64, atol: f64) -> Result<(), IntegrationError> {
    if !(rtol >= 0.0 && rtol.is_finite()) {
        return Err(IntegrationError::InvalidOptions(
            "rtol must be non-negative and finite",
        ));
    }
    positive(atol, "atol must be positive and finite").map(drop)
}

fn first_non_finite<D: Dim>(v: &OVector<f64, D>) -> Option<usize>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    // `0 · x` is ±0 for every finite x and NaN otherwise. Summed in four independent lanes, it
    // says without a branch per element (the check runs on every stage) whether to look.
    let values = v.as_slice();
    let mut lanes = [0.0; 4];
    let mut chunks = values.chunks_exact(4);
    for chunk in &mut chunks {
        for (lane, x) in lanes.iter_mut().zip(chunk) {
            *lane += 0.0 * x;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|x| 0.0 * x).sum();
    if lanes.iter().sum::<f64>() + rest == 0.0 {
        None
    } else {
        values.iter().position(|x| !x.is_finite())
    }
}

/// Checks the times; `Ok(false)` when the state is already at `t_end` and nothing is to be done.
fn begin<D: Dim>(state: &State<D>, t_end: f64) -> Result<bool, IntegrationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if t_end.is_nan() {
        return Err(IntegrationError::InvalidOptions("t_end must not be NaN"));
    }
    if !state.t.is_finite() {
        return Err(IntegrationError::InvalidOptions(
            "the state's time must be finite",
        ));
    }
    Ok(state.t < t_end)
}

/// Checks the values of a state the integrator has not produced itself.
fn check_state<D: Dim>(state: &State<D>) -> Result<(), IntegrationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    match first_non_finite(&state.q).or_else(|| first_non_finite(&state.qd)) {
        Some(coordinate) => Err(IntegrationError::NonFinite {
            t: state.t,
            coordinate,
        }),
        None => Ok(()),
    }
}

/// One counted call of `acceleration`, its output unchecked: the caller tests it where it reads
/// it anyway.
fn evaluate<M: System<D> + ?Sized, D: Dim>(
    model: &M,
    stats: &mut Stats,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
    qdd: &mut OVector<f64, D>,
) where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    stats.evaluations += 1;
    model.acceleration(t, q, qd, qdd);
}

/// One counted call of `acceleration`; `Err` names the first non-finite component.
fn accelerate<M: System<D> + ?Sized, D: Dim>(
    model: &M,
    stats: &mut Stats,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
    qdd: &mut OVector<f64, D>,
) -> Result<(), usize>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    evaluate(model, stats, t, q, qd, qdd);
    first_non_finite(qdd).map_or(Ok(()), Err)
}

/// The bits of `x − x`: those of `+0` for a finite `x`, a NaN's otherwise. OR-ed over the
/// components a pass writes, they tell after the pass whether any is not finite, without a
/// branch per component that would keep the pass from vectorizing.
#[inline(always)]
#[allow(clippy::eq_op)] // `x − x` is the test itself: 0 but for infinities and NaN
fn non_finite_bits(x: f64) -> u64 {
    (x - x).to_bits()
}

/// Where a stage whose position `q` or velocity `v` (at `t`) came out not finite failed: at the
/// acceleration `a` (of time `t_a`) its sums weigh, when that is not finite (every weight is
/// non-zero, so it reaches the sums), else at the sums themselves, which overflowed.
fn stage_failure<D: Dim>(
    t_a: f64,
    a: &OVector<f64, D>,
    t: f64,
    q: &OVector<f64, D>,
    v: &OVector<f64, D>,
) -> (f64, usize)
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    match first_non_finite(a) {
        Some(i) => (t_a, i),
        None => (
            t,
            first_non_finite(q)
                .or_else(|| first_non_finite(v))
                .unwrap_or_default(),
        ),
    }
}

/// Whether two vectors hold the same values to the bit: the XOR of every pair, OR-ed over the
/// components, which vectorizes where a comparison that stops at the first difference does not.
fn same_bits<D: Dim>(a: &OVector<f64, D>, b: &OVector<f64, D>) -> bool
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    a.as_slice()
        .iter()
        .zip(b.as_slice())
        .fold(0, |bits, (x, y)| bits | (x.to_bits() ^ y.to_bits()))
        == 0
}

/// The acceleration at the start of an integration, from a state already checked.
fn start_acceleration<M: System<D> + ?Sized, D: Dim>(
    model: &M,
    stats: &mut Stats,
    state: &State<D>,
) -> Result<OVector<f64, D>, IntegrationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut a = OVector::zeros_generic(state.dim(), U1);
    accelerate(model, stats, state.t, &state.q, &state.qd, &mut a).map_err(|coordinate| {
        IntegrationError::NonFinite {
            t: state.t,
            coordinate,
        }
    })?;
    Ok(a)
}

/// The acceleration a step starts from: the last step's end value when `state` is where that
/// step ended, else (a new start: the caller changed the state) computed afresh after checking
/// the state, with `true`.
fn step_start<M: System<D> + ?Sized, D: Dim>(
    last: Option<StepEnds<D>>,
    model: &M,
    stats: &mut Stats,
    state: &State<D>,
) -> Result<(OVector<f64, D>, bool), IntegrationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    match last {
        Some(ends) if ends.ends_at(state) => Ok((ends.a1, false)),
        _ => {
            check_state(state)?;
            Ok((start_acceleration(model, stats, state)?, true))
        }
    }
}

/// The step to take from `t` with proposal `h` and whether it lands on `t_end`.
fn clamp(t: f64, h: f64, t_end: f64, stretch: f64) -> (f64, bool) {
    if t + stretch * h >= t_end {
        (t_end - t, true)
    } else {
        (h, false)
    }
}

/// Whether an adaptive step `h` has shrunk to rounding level at `t` (Hairer's test, plus a floor
/// for `t = 0`).
fn too_small(t: f64, h: f64) -> bool {
    0.1 * h <= f64::EPSILON * libm::fabs(t) || h < f64::MIN_POSITIVE
}

/// Hairer's `hinit` (DOPRI5): a first step from the size of the solution, its derivative and an
/// estimate of its second derivative, for a method of the given order, on the first-order system
/// `(q, q̇)' = (q̇, q̈)`. Costs one evaluation.
#[allow(clippy::too_many_arguments)] // the first-order system's pieces, kept apart on purpose
fn initial_step<M: System<D> + ?Sized, D: Dim>(
    model: &M,
    stats: &mut Stats,
    state: &State<D>,
    a0: &OVector<f64, D>,
    order: f64,
    rtol: f64,
    atol: f64,
    hmax: f64,
) -> f64
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let sk = |y: f64| atol + rtol * libm::fabs(y);
    // y = (q, q̇) and f0 = (q̇, q̈), in that order as Hairer sums them.
    let y = state.q.iter().chain(state.qd.iter());
    let f0 = state.qd.iter().chain(a0.iter());
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (&y, &f) in y.zip(f0) {
        let s = sk(y);
        dnf += (f / s) * (f / s);
        dny += (y / s) * (y / s);
    }
    let h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        libm::sqrt(dny / dnf) * 0.01
    }
    .min(hmax);
    // An explicit Euler step to estimate the second derivative.
    let q1 = &state.q + &state.qd * h;
    let qd1 = &state.qd + a0 * h;
    let mut a1 = OVector::zeros_generic(state.dim(), U1);
    if accelerate(model, stats, state.t + h, &q1, &qd1, &mut a1).is_err() {
        // The probe says nothing about the second derivative; keep the first guess and let step
        // rejection shrink it.
        return h;
    }
    let mut der2 = 0.0;
    for i in 0..state.q.len() {
        let d = (qd1[i] - state.qd[i]) / sk(state.q[i]);
        der2 += d * d;
    }
    for i in 0..state.q.len() {
        let d = (a1[i] - a0[i]) / sk(state.qd[i]);
        der2 += d * d;
    }
    let der12 = (libm::sqrt(der2) / h).max(libm::sqrt(dnf));
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        libm::pow(0.01 / der12, 1.0 / order)
    };
    (100.0 * h).min(h1).min(hmax)
}

/// Whether `t` lies in the step `[t0, t1]`, give or take the rounding of a time computed as
/// `t0 + θ (t1 − t0)`.
fn within_step(t: f64, t0: f64, t1: f64) -> bool {
    let slack = 4.0 * f64::EPSILON * libm::fabs(t0).max(libm::fabs(t1));
    t0 - slack <= t && t <= t1 + slack
}

/// The ends of one step with their accelerations: cubic Hermite dense output (q with q̇, q̇ with
/// q̈), and the end acceleration the next step starts from.
#[derive(Clone, Debug)]
struct StepEnds<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    t0: f64,
    q0: OVector<f64, D>,
    v0: OVector<f64, D>,
    a0: OVector<f64, D>,
    t1: f64,
    q1: OVector<f64, D>,
    v1: OVector<f64, D>,
    a1: OVector<f64, D>,
}

impl<D: Dim> StepEnds<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn zeros(dim: D) -> Self {
        let zero = || OVector::zeros_generic(dim, U1);
        StepEnds {
            t0: 0.0,
            q0: zero(),
            v0: zero(),
            a0: zero(),
            t1: 0.0,
            q1: zero(),
            v1: zero(),
            a1: zero(),
        }
    }

    /// Whether `state` is exactly where this step ended (so `a1` is its acceleration).
    fn ends_at(&self, state: &State<D>) -> bool {
        state.t == self.t1 && same_bits(&state.q, &self.q1) && same_bits(&state.qd, &self.v1)
    }

    fn hermite(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        if !within_step(t, self.t0, self.t1) {
            return None;
        }
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let (h00, h10) = (
            (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
            s * (1.0 - s) * (1.0 - s),
        );
        let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
        let q = &self.q0 * h00 + &self.v0 * (h10 * h) + &self.q1 * h01 + &self.v1 * (h11 * h);
        let v = &self.v0 * h00 + &self.a0 * (h10 * h) + &self.v1 * h01 + &self.a1 * (h11 * h);
        Some((q, v))
    }
}
