//! Dormand–Prince 5(4) as in Hairer's DOPRI5 (Hairer, Nørsett & Wanner, vol. I, §II.4–5).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::{
    begin, check_state, clamp, evaluate, first_non_finite, initial_step, non_finite_bits,
    same_bits, stage_failure, start_acceleration, step_bound, tolerances, too_small, within_step,
    IntegrationError, Integrator, State, Stats, StepOutcome, Stepping, ADAPTIVE_STRETCH,
    FIXED_STRETCH,
};
use crate::model::System;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
// The stage coefficients, row by row: stage `s` (0 to 6, 0 the step's start) sums the derivatives
// of the stages before it; stage 6 is the fifth-order solution, whose derivative is the next
// step's first (FSAL). Zero coefficients are left out, with the stages they would weigh.
const A1: [f64; 1] = [0.2];
const A2: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A3: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A4: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A5: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// Stage 6, the solution: no weight on stage 1.
const A6: [f64; 5] = [
    35.0 / 384.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// Fifth- minus fourth-order weights of the stages 0, 2, 3, 4, 5 and 6 (stage 1 has none): the
/// local error estimate.
const E: [f64; 6] = [
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Shampine's dense output coefficients (Hairer's `contd5`) of the stages 0, 2, 3, 4, 5 and 6.
const DENSE: [f64; 6] = [
    -12715105075.0 / 11282082432.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Options of [`Dopri5`]; the defaults are Hairer's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Options {
    pub stepping: Stepping,
    /// Relative tolerance (scalar, on every component of `(q, q̇)`).
    pub rtol: f64,
    /// Absolute tolerance (scalar, on every component of `(q, q̇)`).
    pub atol: f64,
    /// Largest step; `f64::INFINITY` for none.
    pub hmax: f64,
    /// Steps (accepted and rejected) this integrator may attempt over its life, like Hairer's
    /// `NMAX` for one integration; `usize::MAX` for no limit.
    pub max_steps: usize,
    /// Safety factor of the step proposal (`SAFE`, 0.9).
    pub safety: f64,
    /// Exponent of the previous error in the PI controller (`BETA`, 0.04; 0 is plain I control).
    pub beta: f64,
    /// Smallest step ratio (`FAC1`, 0.2).
    pub facmin: f64,
    /// Largest step ratio (`FAC2`, 10).
    pub facmax: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options {
            stepping: Stepping::default(),
            rtol: 1e-6,
            atol: 1e-9,
            hmax: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            beta: 0.04,
            facmin: 0.2,
            facmax: 10.0,
        }
    }
}

impl Dopri5Options {
    pub fn validate(&self) -> Result<(), IntegrationError> {
        let invalid = |why| Err(IntegrationError::InvalidOptions(why));
        self.stepping.validate()?;
        tolerances(self.rtol, self.atol)?;
        step_bound(self.hmax, "hmax must be positive")?;
        if self.max_steps == 0 {
            return invalid("max_steps must be positive");
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return invalid("safety must lie in (1e-4, 1)");
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return invalid("beta must lie in [0, 0.2]");
        }
        if !(self.facmin > 0.0 && self.facmin <= 1.0) {
            return invalid("facmin must lie in (0, 1]");
        }
        if !(self.facmax >= 1.0 && self.facmax.is_finite()) {
            return invalid("facmax must be at least 1 and finite");
        }
        Ok(())
    }
}

/// Dormand–Prince 5(4) with FSAL on `x = (q, q̇)`, `x′ = (q̇, q̈)`: Hairer's error norm, PI step
/// control and initial step, and the fourth-order continuous extension; or at a fixed step.
///
/// A step makes one pass over the state per stage, summing the stage's positions and velocities
/// and testing the velocities for finiteness in the same pass (see `stage_sums`); the solution's
/// pass also sums the error estimate of the positions, and one more pass that of the
/// velocities. The sums are taken in the order of Hairer's code, so that the arithmetic is
/// dopri5.f's. The stage velocities are kept where they are computed, and the solution where
/// its stage left it, so that nothing is copied but the state itself.
#[derive(Clone, Debug)]
pub struct Dopri5<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    options: Dopri5Options,
    stats: Stats,
    /// The next step to try; `None` until estimated.
    h: Option<f64>,
    /// The PI controller's previous error (`FACOLD`).
    facold: f64,
    /// Whether the last attempt was rejected (`REJECT`).
    reject: bool,
    /// The velocities of stages 1 to 6 (`kq[s - 1]`; stage 0's is the start's q̇). Stage 6's is
    /// the solution's.
    kq: [OVector<f64, D>; 6],
    /// The accelerations of stages 0 to 6.
    kv: [OVector<f64, D>; 7],
    /// The positions of the last stage summed: after a step, the solution's.
    q: OVector<f64, D>,
    /// The squared scaled errors `(h e_i / sk_i)²` of the last estimate, of q and of q̇: the
    /// error norm's terms, kept for the coordinate that limits the step. (Within a step, the q̇
    /// half holds the estimate's sums until the solution's acceleration completes them.)
    scaled: [OVector<f64, D>; 2],
    /// The start of the last accepted step, of size `h_last`, ending at `t1` in `(q, kq[5])`;
    /// valid while `valid`.
    start: State<D>,
    t1: f64,
    h_last: f64,
    valid: bool,
}

impl<D: Dim> Dopri5<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator for models of dimension `dim` (a model's `dim()`).
    pub fn new(dim: D, options: Dopri5Options) -> Result<Self, IntegrationError> {
        options.validate()?;
        let h = match options.stepping {
            Stepping::Fixed(h) => Some(h),
            Stepping::Adaptive { initial } => initial.map(|h| h.min(options.hmax)),
        };
        let zero = || OVector::zeros_generic(dim, U1);
        Ok(Dopri5 {
            options,
            stats: Stats::default(),
            h,
            facold: 1e-4,
            reject: false,
            kq: core::array::from_fn(|_| zero()),
            kv: core::array::from_fn(|_| zero()),
            q: zero(),
            scaled: core::array::from_fn(|_| zero()),
            start: State::zeros(dim),
            t1: 0.0,
            h_last: 0.0,
            valid: false,
        })
    }

    pub fn options(&self) -> &Dopri5Options {
        &self.options
    }

    /// The step the next call will try first (`None` before the initial estimate).
    pub fn next_step_size(&self) -> Option<f64> {
        self.h
    }

    /// Stages 1 to 6 from `kv[0]` at `state`, leaving the fifth-order solution in
    /// `(q, kq[5])`, and with `estimate` the error estimate's terms in `scaled` but for the
    /// solution's acceleration; or the time and coordinate of the first non-finite value.
    fn stages<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &State<D>,
        h: f64,
        estimate: bool,
    ) -> Result<(), (f64, usize)> {
        let [v1, v2, v3, v4, v5, v6] = &mut self.kq;
        let [a0, a1, a2, a3, a4, a5, a6] = &mut self.kv;
        let (v0, q, stats) = (&state.qd, &mut self.q, &mut self.stats);
        // A stage's time and its predecessor's.
        let t = |s: usize| (state.t + C[s - 1] * h, state.t + C[s] * h);
        // Each stage's outputs are read by the later ones only.
        let a0 = &*a0;
        stage(model, stats, t(1), [a0], q, v1, a1, |q, v| {
            stage_sums(state, h, A1, [v0], [a0], q, v, false)
        })?;
        let (v1, a1) = (&*v1, &*a1);
        let (kq, kv) = ([v0, v1], [a0, a1]);
        stage(model, stats, t(2), kv, q, v2, a2, |q, v| {
            stage_sums(state, h, A2, kq, kv, q, v, false)
        })?;
        let (v2, a2) = (&*v2, &*a2);
        let (kq, kv) = ([v0, v1, v2], [a0, a1, a2]);
        stage(model, stats, t(3), kv, q, v3, a3, |q, v| {
            stage_sums(state, h, A3, kq, kv, q, v, false)
        })?;
        let (v3, a3) = (&*v3, &*a3);
        let (kq, kv) = ([v0, v1, v2, v3], [a0, a1, a2, a3]);
        stage(model, stats, t(4), kv, q, v4, a4, |q, v| {
            stage_sums(state, h, A4, kq, kv, q, v, false)
        })?;
        let (v4, a4) = (&*v4, &*a4);
        let (kq, kv) = ([v0, v1, v2, v3, v4], [a0, a1, a2, a3, a4]);
        stage(model, stats, t(5), kv, q, v5, a5, |q, v| {
            stage_sums(state, h, A5, kq, kv, q, v, false)
        })?;
        let (v5, a5) = (&*v5, &*a5);
        let (kq, kv) = ([v0, v2, v3, v4, v5], [a0, a2, a3, a4, a5]);
        if estimate {
            let (rtol, atol) = (self.options.rtol, self.options.atol);
            let [scaled_q, partial_v] = &mut self.scaled;
            stage(model, stats, t(6), kv, q, v6, a6, |q, v| {
                let terms = (scaled_q, partial_v, rtol, atol);
                solution_sums(state, h, kq, kv, q, v, terms)
            })
        } else {
            stage(model, stats, t(6), kv, q, v6, a6, |q, v| {
                stage_sums(state, h, A6, kq, kv, q, v, true)
            })
        }
    }

    /// Hairer's error norm of the last step, from the terms `stages` left and the solution's
    /// acceleration; keeps the terms in `scaled`.
    fn error(&mut self, state: &State<D>, h: f64) -> f64 {
        let (rtol, atol) = (self.options.rtol, self.options.atol);
        let n = state.q.len();
        let [scaled_q, scaled_v] = &mut self.scaled;
        let (v0, v1, a6) = (&state.qd, &self.kq[5], &self.kv[6]);
        for i in 0..n {
            // The last term of the estimate's sum, in its order.
            let e = scaled_v[i] + E[5] * a6[i];
            scaled_v[i] = scaled_square(e, h, v0[i], v1[i], rtol, atol);
        }
        if n == 0 {
            return 0.0;
        }
        // In Hairer's order, q before q̇, one term after the other.
        let sum = scaled_q
            .as_slice()
            .iter()
            .chain(scaled_v.as_slice())
            .fold(0.0, |sum, r| sum + r);
        libm::sqrt(sum / (2 * n) as f64)
    }

    /// The coordinate with the largest term of the last error estimate (the first of equals, q
    /// before q̇); 0 before any estimate.
    fn worst(&self) -> usize {
        let (mut worst, mut largest) = (0, -1.0);
        for part in &self.scaled {
            for (i, &r) in part.as_slice().iter().enumerate() {
                if r > largest {
                    (worst, largest) = (i, r);
                }
            }
        }
        worst
    }

    fn accept(&mut self, state: &mut State<D>, h: f64, t1: f64) {
        self.stats.accepted += 1;
        self.start.clone_from(state);
        state.t = t1;
        state.q.copy_from(&self.q);
        state.qd.copy_from(&self.kq[5]);
        self.t1 = t1;
        self.h_last = h;
        self.valid = true;
    }
}

/// One stage at `t`: its position `q` and velocity `v` by `sums`, then its acceleration `qdd`.
/// `kv` are the accelerations the sums weigh, the last one of the stage before, at `t_prev`.
#[allow(clippy::too_many_arguments)] // a stage's inputs and outputs, kept apart to borrow apart
#[inline(always)]
fn stage<M: System<D> + ?Sized, D: Dim, const S: usize>(
    model: &M,
    stats: &mut Stats,
    (t_prev, t): (f64, f64),
    kv: [&OVector<f64, D>; S],
    q: &mut OVector<f64, D>,
    v: &mut OVector<f64, D>,
    qdd: &mut OVector<f64, D>,
    sums: impl FnOnce(&mut OVector<f64, D>, &mut OVector<f64, D>) -> u64,
) -> Result<(), (f64, usize)>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if sums(q, v) != 0 {
        return Err(stage_failure(t_prev, kv[S - 1], t, q, v));
    }
    evaluate(model, stats, t, q, v, qdd);
    Ok(())
}

/// `q = q0 + h (a_0 kq_0 + a_1 kq_1 + …)` and `v` likewise from `kv`, in one pass, each sum taken
/// left to right as in Hairer's code; returns the `non_finite_bits` of the velocities, OR-ed, and
/// with `positions` those of the positions too.
///
/// The velocities carry every acceleration the stages weigh, all with non-zero weights: a
/// non-finite acceleration shows in them. A position can only overflow, from finite velocities;
/// the solution's, which the state takes, are tested, those within the step are not.
#[allow(clippy::too_many_arguments)] // a stage's sums, their inputs and outputs
#[inline(always)]
fn stage_sums<D: Dim, const S: usize>(
    state: &State<D>,
    h: f64,
    a: [f64; S],
    kq: [&OVector<f64, D>; S],
    kv: [&OVector<f64, D>; S],
    q: &mut OVector<f64, D>,
    v: &mut OVector<f64, D>,
    positions: bool,
) -> u64
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut bits = 0;
    for i in 0..q.len() {
        let (mut sq, mut sv) = (a[0] * kq[0][i], a[0] * kv[0][i]);
        for j in 1..S {
            sq += a[j] * kq[j][i];
            sv += a[j] * kv[j][i];
        }
        q[i] = state.q[i] + h * sq;
        v[i] = state.qd[i] + h * sv;
        bits |= non_finite_bits(v[i]);
        if positions {
            bits |= non_finite_bits(q[i]);
        }
    }
    bits
}

/// The solution's sums (`stage_sums` of stage 6), and in the same pass the error estimate from
/// the velocities they read and the one they make: the q half's terms into `scaled_q`, and the
/// q̇ half's sum but its last term, the solution's acceleration, into `partial_v`.
#[inline(always)]
fn solution_sums<D: Dim>(
    state: &State<D>,
    h: f64,
    kq: [&OVector<f64, D>; 5],
    kv: [&OVector<f64, D>; 5],
    q: &mut OVector<f64, D>,
    v: &mut OVector<f64, D>,
    (scaled_q, partial_v, rtol, atol): (&mut OVector<f64, D>, &mut OVector<f64, D>, f64, f64),
) -> u64
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut bits = 0;
    for i in 0..q.len() {
        let (mut sq, mut sv) = (A6[0] * kq[0][i], A6[0] * kv[0][i]);
        let (mut eq, mut ev) = (E[0] * kq[0][i], E[0] * kv[0][i]);
        for j in 1..5 {
            sq += A6[j] * kq[j][i];
            sv += A6[j] * kv[j][i];
            eq += E[j] * kq[j][i];
            ev += E[j] * kv[j][i];
        }
        q[i] = state.q[i] + h * sq;
        v[i] = state.qd[i] + h * sv;
        bits |= non_finite_bits(q[i]) | non_finite_bits(v[i]);
        eq += E[5] * v[i];
        scaled_q[i] = scaled_square(eq, h, state.q[i], q[i], rtol, atol);
        partial_v[i] = ev;
    }
    bits
}

/// Hairer's term `(h e / sk)²` of a component with error estimate `e`, going from `y0` to `y1`:
/// `sk = atol + rtol max(|y0|, |y1|)`.
#[inline(always)]
fn scaled_square(e: f64, h: f64, y0: f64, y1: f64, rtol: f64, atol: f64) -> f64 {
    let (a, b) = (libm::fabs(y0), libm::fabs(y1));
    // Both finite: the comparison is the maximum, without `f64::max`'s care for NaN.
    let sk = atol + rtol * if a > b { a } else { b };
    let r = e * h / sk;
    r * r
}

impl<D: Dim> Integrator<D> for Dopri5<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn step<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &mut State<D>,
        t_end: f64,
    ) -> Result<StepOutcome, IntegrationError> {
        if !begin(state, t_end)? {
            return Ok(StepOutcome::ReachedEnd);
        }
        let Dopri5Options {
            rtol,
            atol,
            hmax,
            max_steps,
            safety,
            beta,
            facmin,
            facmax,
            ..
        } = self.options;
        let fsal = self.valid
            && state.t == self.t1
            && same_bits(&state.q, &self.q)
            && same_bits(&state.qd, &self.kq[5]);
        // The stages about to be overwritten are the dense output's.
        self.valid = false;
        if fsal {
            // First same as last: the previous step's last stage is this one's first.
            let (first, last) = self.kv.split_at_mut(6);
            first[0].copy_from(&last[0]);
        } else {
            check_state(state)?;
            self.kv[0] = start_acceleration(model, &mut self.stats, state)?;
            // A new start: the controller forgets the old history.
            self.facold = 1e-4;
            self.reject = false;
        }
        let fixed = matches!(self.options.stepping, Stepping::Fixed(_));
        let mut h = match self.h {
            Some(h) => h,
            None => initial_step(
                model,
                &mut self.stats,
                state,
                &self.kv[0],
                5.0,
                rtol,
                atol,
                hmax.min(t_end - state.t),
            ),
        };
        let (expo1, facc1, facc2) = (0.2 - beta * 0.75, 1.0 / facmin, 1.0 / facmax);
        // Why the last attempt of this call failed when it was not the error test.
        let mut non_finite = None;
        loop {
            let t = state.t;
            if self.stats.steps >= max_steps {
                self.h = Some(h);
                return Err(IntegrationError::TooManySteps {
                    t,
                    steps: max_steps,
                });
            }
            if too_small(t, h) {
                self.h = Some(h);
                return Err(non_finite.unwrap_or(IntegrationError::StepTooSmall {
                    t,
                    step: h,
                    coordinate: self.worst(),
                }));
            }
            let stretch = if fixed {
                FIXED_STRETCH
            } else {
                ADAPTIVE_STRETCH
            };
            let (h_try, last) = clamp(t, h, t_end, stretch);
            let t1 = if last { t_end } else { t + h_try };
            self.stats.steps += 1;
            let mut outcome = self.stages(model, state, h_try, !fixed);
            let err = match outcome {
                Ok(()) if !fixed => self.error(state, h_try),
                _ => 0.0,
            };
            // The solution's acceleration enters no stage's sums: the error norm tests it, and
            // at a fixed step, which has none, this test.
            if outcome.is_ok() && (fixed || !err.is_finite()) {
                if let Some(i) = first_non_finite(&self.kv[6]) {
                    outcome = Err((t + h_try, i));
                }
            }
            match outcome {
                Err((t, coordinate)) if fixed => {
                    return Err(IntegrationError::NonFinite { t, coordinate });
                }
                Err((t, coordinate)) => {
                    // Too long a step can overflow; shrink as far as the controller allows and
                    // report the value if it persists down to the smallest step.
                    self.stats.rejected += 1;
                    self.reject = true;
                    non_finite = Some(IntegrationError::NonFinite { t, coordinate });
                    h = h_try * facmin;
                    continue;
                }
                Ok(()) => {}
            }
            if fixed {
                self.accept(state, h_try, t1);
                return Ok(if last {
                    StepOutcome::ReachedEnd
                } else {
                    StepOutcome::Advanced
                });
            }
            let fac11 = libm::pow(err, expo1);
            // Lund stabilization: the PI controller.
            let fac = (fac11 / libm::pow(self.facold, beta) / safety)
                .min(facc1)
                .max(facc2);
            let mut h_new = h_try / fac;
            if err <= 1.0 {
                self.facold = err.max(1e-4);
                self.accept(state, h_try, t1);
                h_new = h_new.min(hmax);
                if self.reject {
                    h_new = h_new.min(h_try);
                }
                self.reject = false;
                // A step shortened to land on t_end says little about the next one: keep the
                // proposal it replaced if that is longer.
                self.h = Some(if last { h_new.max(h) } else { h_new });
                return Ok(if last {
                    StepOutcome::ReachedEnd
                } else {
                    StepOutcome::Advanced
                });
            }
            self.stats.rejected += 1;
            self.reject = true;
            non_finite = None;
            h = h_try / facc1.min(fac11 / safety);
        }
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        if !(self.valid && within_step(t, self.start.t, self.t1)) {
            return None;
        }
        let h = self.h_last;
        let theta = (t - self.start.t) / h;
        let theta1 = 1.0 - theta;
        let part = |k: [&OVector<f64, D>; 6], y0: &OVector<f64, D>, y1: &OVector<f64, D>| {
            let mut y = y0.clone();
            for i in 0..y.len() {
                let ydiff = y1[i] - y0[i];
                let bspl = h * k[0][i] - ydiff;
                let rcont4 = ydiff - h * k[5][i] - bspl;
                let mut rcont5 = DENSE[0] * k[0][i];
                for (d, ks) in DENSE.iter().zip(&k).skip(1) {
                    rcont5 += d * ks[i];
                }
                y[i] = y0[i]
                    + theta * (ydiff + theta1 * (bspl + theta * (rcont4 + theta1 * h * rcont5)));
            }
            y
        };
        let [_, v2, v3, v4, v5, v6] = &self.kq;
        let [a0, _, a2, a3, a4, a5, a6] = &self.kv;
        let v0 = &self.start.qd;
        Some((
            part([v0, v2, v3, v4, v5, v6], &self.start.q, &self.q),
            part([a0, a2, a3, a4, a5, a6], v0, v6),
        ))
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn fixed_step(&self) -> Option<f64> {
        self.options.stepping.fixed()
    }

    fn limiting_coordinate(&self) -> Option<usize> {
        self.fixed_step().is_none().then(|| self.worst())
    }
}
