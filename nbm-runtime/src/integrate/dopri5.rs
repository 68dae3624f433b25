//! Dormand–Prince 5(4) as in Hairer's DOPRI5 (Hairer, Nørsett & Wanner, vol. I, §II.4–5).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::{
    accelerate, begin, check_state, clamp, first_non_finite, initial_step, start_acceleration,
    step_bound, tolerances, too_small, within_step, IntegrationError, Integrator, State, Stats,
    StepOutcome, Stepping, ADAPTIVE_STRETCH, FIXED_STRETCH,
};
use crate::model::System;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
/// Row `s` holds the coefficients of stage `s`; row 6 is also the fifth-order solution (FSAL).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth- minus fourth-order weights: the local error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Shampine's dense output coefficients (Hairer's `contd5`).
const DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// A step's fifth-order `(q, q̇)`.
type Solution<D> = (OVector<f64, D>, OVector<f64, D>);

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
    /// The coordinate with the largest error in the last estimate.
    worst: usize,
    /// Stage derivatives `k_s = (kq_s, kv_s)` of the last step; `kq_s` is the stage's q̇.
    kq: [OVector<f64, D>; 7],
    kv: [OVector<f64, D>; 7],
    /// The last accepted step `start → end` with size `h_last`, valid while `valid`.
    start: State<D>,
    end: State<D>,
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
            worst: 0,
            kq: core::array::from_fn(|_| zero()),
            kv: core::array::from_fn(|_| zero()),
            start: State::zeros(dim),
            end: State::zeros(dim),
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

    /// Stages 2 to 7 from `kq[0], kv[0]` at `state`; returns the fifth-order solution, or the
    /// time and coordinate of the first non-finite value.
    fn stages<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &State<D>,
        h: f64,
    ) -> Result<Solution<D>, (f64, usize)> {
        let (mut q, mut v) = (state.q.clone(), state.qd.clone());
        for s in 1..7 {
            // Sums in Hairer's order, so that the arithmetic matches dopri5.f.
            for i in 0..q.len() {
                let (mut sq, mut sv) = (0.0, 0.0);
                for ((a, kq), kv) in A[s][..s].iter().zip(&self.kq).zip(&self.kv) {
                    sq += a * kq[i];
                    sv += a * kv[i];
                }
                q[i] = state.q[i] + h * sq;
                v[i] = state.qd[i] + h * sv;
            }
            let t = if s == 6 {
                state.t + h
            } else {
                state.t + C[s] * h
            };
            if let Some(i) = first_non_finite(&q).or_else(|| first_non_finite(&v)) {
                return Err((t, i));
            }
            self.kq[s].copy_from(&v);
            accelerate(model, &mut self.stats, t, &q, &v, &mut self.kv[s]).map_err(|i| (t, i))?;
        }
        Ok((q, v))
    }

    /// Hairer's error norm of the last stages, remembering the worst coordinate.
    fn error(
        &mut self,
        state: &State<D>,
        q1: &OVector<f64, D>,
        v1: &OVector<f64, D>,
        h: f64,
    ) -> f64 {
        let (rtol, atol) = (self.options.rtol, self.options.atol);
        let n = state.q.len();
        let (mut sum, mut largest) = (0.0, -1.0);
        // q first, then q̇: Hairer's component order for (y1, y2, y1', y2', …).
        for (k, y0, y1) in [(&self.kq, &state.q, q1), (&self.kv, &state.qd, v1)] {
            for i in 0..n {
                let mut e = 0.0;
                for (s, ks) in k.iter().enumerate() {
                    e += E[s] * ks[i];
                }
                let sk = atol + rtol * libm::fabs(y0[i]).max(libm::fabs(y1[i]));
                let r = e * h / sk;
                sum += r * r;
                if libm::fabs(r) > largest {
                    largest = libm::fabs(r);
                    self.worst = i;
                }
            }
        }
        if n == 0 {
            0.0
        } else {
            libm::sqrt(sum / (2 * n) as f64)
        }
    }

    fn accept(
        &mut self,
        state: &mut State<D>,
        q1: OVector<f64, D>,
        v1: OVector<f64, D>,
        h: f64,
        t1: f64,
    ) {
        self.stats.accepted += 1;
        self.start.clone_from(state);
        *state = State {
            t: t1,
            q: q1,
            qd: v1,
        };
        self.end.clone_from(state);
        self.h_last = h;
        self.valid = true;
    }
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
        let fsal = self.valid && self.end == *state;
        // The stages about to be overwritten are the dense output's.
        self.valid = false;
        if fsal {
            // First same as last: the previous step's last stage is this one's first.
            // (Swapped rather than copied: stage 7 is computed afresh.)
            self.kq.swap(0, 6);
            self.kv.swap(0, 6);
        } else {
            check_state(state)?;
            self.kq[0].copy_from(&state.qd);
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
                    coordinate: self.worst,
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
            let (q1, v1) = match self.stages(model, state, h_try) {
                Ok(y1) => y1,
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
            };
            if fixed {
                self.accept(state, q1, v1, h_try, t1);
                return Ok(if last {
                    StepOutcome::ReachedEnd
                } else {
                    StepOutcome::Advanced
                });
            }
            let err = self.error(state, &q1, &v1, h_try);
            let fac11 = libm::pow(err, expo1);
            // Lund stabilization: the PI controller.
            let fac = (fac11 / libm::pow(self.facold, beta) / safety)
                .min(facc1)
                .max(facc2);
            let mut h_new = h_try / fac;
            if err <= 1.0 {
                self.facold = err.max(1e-4);
                self.accept(state, q1, v1, h_try, t1);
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
        if !(self.valid && within_step(t, self.start.t, self.end.t)) {
            return None;
        }
        let h = self.h_last;
        let theta = (t - self.start.t) / h;
        let theta1 = 1.0 - theta;
        let part = |k: &[OVector<f64, D>; 7], y0: &OVector<f64, D>, y1: &OVector<f64, D>| {
            let mut y = y0.clone();
            for i in 0..y.len() {
                let ydiff = y1[i] - y0[i];
                let bspl = h * k[0][i] - ydiff;
                let rcont4 = ydiff - h * k[6][i] - bspl;
                let mut rcont5 = 0.0;
                for (s, ks) in k.iter().enumerate() {
                    rcont5 += DENSE[s] * ks[i];
                }
                y[i] = y0[i]
                    + theta * (ydiff + theta1 * (bspl + theta * (rcont4 + theta1 * h * rcont5)));
            }
            y
        };
        Some((
            part(&self.kq, &self.start.q, &self.end.q),
            part(&self.kv, &self.start.qd, &self.end.qd),
        ))
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn fixed_step(&self) -> Option<f64> {
        self.options.stepping.fixed()
    }

    fn limiting_coordinate(&self) -> Option<usize> {
        self.fixed_step().is_none().then_some(self.worst)
    }
}
