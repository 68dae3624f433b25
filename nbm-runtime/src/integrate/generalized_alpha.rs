//! The generalized-α method of Chung & Hulbert (1993), with Newmark's average acceleration and
//! HHT-α as special cases, solved by Newton's method on the model's analytic Jacobians.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::lu::Lu;
use super::{
    begin, clamp, first_non_finite, initial_step, positive, step_bound, step_start, tolerances,
    too_small, IntegrationError, Integrator, State, Stats, StepEnds, StepOutcome, Stepping,
    ADAPTIVE_STRETCH, FIXED_STRETCH,
};
use crate::model::{JacobiansOf, System};

/// A Newton contraction rate above this marks the Jacobians as outdated: the next step
/// evaluates them afresh (and refactors) instead of reusing them.
const SLOW_CONTRACTION: f64 = 0.3;
/// RADAU5's rule: a step growing by less than this is not grown, so that the factorization of
/// the iteration matrix, which depends on the step, stays valid.
const KEEP_STEP_BELOW: f64 = 1.2;

/// The parameters `αm, αf, β, γ` of one member of the generalized-α family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaCoefficients {
    alpha_m: f64,
    alpha_f: f64,
    beta: f64,
    gamma: f64,
}

impl AlphaCoefficients {
    /// Chung & Hulbert's optimal parameters for a spectral radius `ρ∞ ∈ [0, 1]` at infinite
    /// frequency (1: no numerical dissipation, 0: annihilation of the highest modes in one step).
    pub fn chung_hulbert(rho_inf: f64) -> Result<Self, IntegrationError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(IntegrationError::InvalidOptions(
                "rho_inf must lie in [0, 1]",
            ));
        }
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        Ok(Self::second_order(alpha_m, alpha_f))
    }

    /// Newmark's average acceleration (trapezoidal rule): `αm = αf = 0, γ = ½, β = ¼`.
    pub fn newmark_average_acceleration() -> Self {
        Self::second_order(0.0, 0.0)
    }

    /// Hilber–Hughes–Taylor: `αm = 0, αf = α ∈ [0, ⅓], γ = ½ + α, β = ¼ (1 + α)²`.
    pub fn hht(alpha: f64) -> Result<Self, IntegrationError> {
        if !(0.0..=1.0 / 3.0).contains(&alpha) {
            return Err(IntegrationError::InvalidOptions(
                "the HHT alpha must lie in [0, 1/3]",
            ));
        }
        Ok(Self::second_order(0.0, alpha))
    }

    /// The second-order, unconditionally stable choice `γ = ½ − αm + αf`, `β = ¼ (1 − αm + αf)²`.
    fn second_order(alpha_m: f64, alpha_f: f64) -> Self {
        let gamma = 0.5 - alpha_m + alpha_f;
        AlphaCoefficients {
            alpha_m,
            alpha_f,
            beta: 0.25 * (gamma + 0.5) * (gamma + 0.5),
            gamma,
        }
    }

    pub fn alpha_m(&self) -> f64 {
        self.alpha_m
    }

    pub fn alpha_f(&self) -> f64 {
        self.alpha_f
    }

    pub fn beta(&self) -> f64 {
        self.beta
    }

    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

/// Options of [`GeneralizedAlpha`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneralizedAlphaOptions {
    pub stepping: Stepping,
    /// Relative tolerance on q (error estimate) and on q, q̇ (Newton convergence).
    pub rtol: f64,
    /// Absolute tolerance, likewise.
    pub atol: f64,
    /// Largest step; `f64::INFINITY` for none.
    pub hmax: f64,
    /// Steps (accepted and rejected) this integrator may attempt over its life; `usize::MAX` for
    /// no limit.
    pub max_steps: usize,
    /// Newton iterations allowed per attempt.
    pub max_newton_iterations: usize,
    /// Newton has converged when its estimated remaining error, in units of the tolerances, is
    /// below this.
    pub newton_tolerance: f64,
    /// Safety factor of the step proposal.
    pub safety: f64,
    /// Smallest step ratio after an error-test rejection.
    pub facmin: f64,
    /// Largest step ratio.
    pub facmax: f64,
}

impl Default for GeneralizedAlphaOptions {
    fn default() -> Self {
        GeneralizedAlphaOptions {
            stepping: Stepping::default(),
            rtol: 1e-6,
            atol: 1e-9,
            hmax: f64::INFINITY,
            max_steps: 100_000,
            max_newton_iterations: 7,
            newton_tolerance: 0.01,
            safety: 0.9,
            facmin: 0.2,
            facmax: 5.0,
        }
    }
}

impl GeneralizedAlphaOptions {
    pub fn validate(&self) -> Result<(), IntegrationError> {
        let invalid = |why| Err(IntegrationError::InvalidOptions(why));
        self.stepping.validate()?;
        tolerances(self.rtol, self.atol)?;
        step_bound(self.hmax, "hmax must be positive")?;
        if self.max_steps == 0 {
            return invalid("max_steps must be positive");
        }
        if self.max_newton_iterations == 0 {
            return invalid("max_newton_iterations must be positive");
        }
        positive(
            self.newton_tolerance,
            "newton_tolerance must be positive and finite",
        )?;
        if !(self.safety > 0.0 && self.safety < 1.0) {
            return invalid("safety must lie in (0, 1)");
        }
        if !(self.facmin > 0.0 && self.facmin < 1.0) {
            return invalid("facmin must lie in (0, 1)");
        }
        if !(self.facmax > 1.0 && self.facmax.is_finite()) {
            return invalid("facmax must be greater than 1 and finite");
        }
        Ok(())
    }
}

/// Implicit generalized-α on `r(t, q, q̇, q̈) = 0` with the acceleration-like variable `a`:
///
/// ```text
/// q_{n+1} = q_n + h q̇_n + h² ((½ − β) a_n + β a_{n+1})
/// q̇_{n+1} = q̇_n + h ((1 − γ) a_n + γ a_{n+1})
/// r(t_{n+1−αf}, q_{n+1−αf}, q̇_{n+1−αf}, (1 − αm) a_{n+1} + αm a_n) = 0,   x_{n+1−αf} = (1 − αf) x_{n+1} + αf x_n
/// ```
///
/// solved for `a_{n+1}` by Newton with the iteration matrix
/// `(1 − αm) ∂r/∂q̈ + (1 − αf) γ h ∂r/∂q̇ + (1 − αf) β h² ∂r/∂q`, whose factorization is kept
/// across iterations and steps while the step does not change and convergence stays fast.
/// `a_0` is the model's acceleration. Adaptive steps use the local error estimate
/// `(β − 1/6) h² (a_{n+1} − a_n)` on q (Zienkiewicz & Xie) and halve after a failed Newton
/// iteration. The tolerances bound each step's local error: the global error of a second-order
/// method is about the number of steps times that.
///
/// Known properties of the family, not defects: `a_n` is an algorithmic acceleration, not
/// `q̈(t_n)`, and with `ρ∞ < 1` (or HHT's `α > 0`) modes far beyond the step's resolution
/// overshoot in velocity during the first steps, by a factor growing with `h ω`, before they are
/// damped out.
#[derive(Clone, Debug)]
pub struct GeneralizedAlpha<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    coefficients: AlphaCoefficients,
    options: GeneralizedAlphaOptions,
    stats: Stats,
    /// The next step to try; `None` until estimated.
    h: Option<f64>,
    /// The coordinate with the largest error in the last estimate.
    worst: usize,
    jacobians: JacobiansOf<D>,
    /// Whether `jacobians` may be reused (false at a new start and after slow convergence).
    jacobians_current: bool,
    /// Whether `jacobians` were evaluated since the last accepted step (refreshing them again
    /// would not help a failing iteration).
    jacobians_fresh: bool,
    lu: Lu<D>,
    /// The step the factorization is for; `None` when there is none to reuse.
    lu_step: Option<f64>,
    last: Option<StepEnds<D>>,
}

/// The pieces of one attempted step that do not change during Newton's iteration.
struct Attempt<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    t1: f64,
    t_alpha: f64,
    h: f64,
    /// `q_{n+1}` and `q̇_{n+1}` for `a_{n+1} = 0`.
    q_pred: OVector<f64, D>,
    v_pred: OVector<f64, D>,
    /// `q_{n+1−αf}`, `q̇_{n+1−αf}` and the inertial argument for `a_{n+1} = 0`.
    q_alpha: OVector<f64, D>,
    v_alpha: OVector<f64, D>,
    a_alpha: OVector<f64, D>,
    /// Their derivatives with respect to `a_{n+1}`.
    dq_alpha: f64,
    dv_alpha: f64,
    da_alpha: f64,
}

impl<D: Dim> Attempt<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn alpha_point(
        &self,
        a1: &OVector<f64, D>,
    ) -> (OVector<f64, D>, OVector<f64, D>, OVector<f64, D>) {
        (
            &self.q_alpha + a1 * self.dq_alpha,
            &self.v_alpha + a1 * self.dv_alpha,
            &self.a_alpha + a1 * self.da_alpha,
        )
    }
}

impl<D: Dim> GeneralizedAlpha<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator for models of dimension `dim` (a model's `dim()`).
    pub fn new(
        dim: D,
        coefficients: AlphaCoefficients,
        options: GeneralizedAlphaOptions,
    ) -> Result<Self, IntegrationError> {
        options.validate()?;
        let h = match options.stepping {
            Stepping::Fixed(h) => Some(h),
            Stepping::Adaptive { initial } => initial.map(|h| h.min(options.hmax)),
        };
        Ok(GeneralizedAlpha {
            coefficients,
            options,
            stats: Stats::default(),
            h,
            worst: 0,
            jacobians: JacobiansOf::zeros_in(dim),
            jacobians_current: false,
            jacobians_fresh: false,
            lu: Lu::new(dim),
            lu_step: None,
            last: None,
        })
    }

    pub fn coefficients(&self) -> AlphaCoefficients {
        self.coefficients
    }

    pub fn options(&self) -> &GeneralizedAlphaOptions {
        &self.options
    }

    /// The step the next call will try first (`None` before the initial estimate).
    pub fn next_step_size(&self) -> Option<f64> {
        self.h
    }

    fn attempt(&self, state: &State<D>, a0: &OVector<f64, D>, h: f64, t1: f64) -> Attempt<D> {
        let AlphaCoefficients {
            alpha_m,
            alpha_f,
            beta,
            gamma,
        } = self.coefficients;
        let q_pred = &state.q + &state.qd * h + a0 * (h * h * (0.5 - beta));
        let v_pred = &state.qd + a0 * (h * (1.0 - gamma));
        Attempt {
            t1,
            t_alpha: state.t + (1.0 - alpha_f) * h,
            h,
            q_alpha: &q_pred * (1.0 - alpha_f) + &state.q * alpha_f,
            v_alpha: &v_pred * (1.0 - alpha_f) + &state.qd * alpha_f,
            q_pred,
            v_pred,
            a_alpha: a0 * alpha_m,
            dq_alpha: (1.0 - alpha_f) * beta * h * h,
            dv_alpha: (1.0 - alpha_f) * gamma * h,
            da_alpha: 1.0 - alpha_m,
        }
    }

    /// Solves one step for `a_{n+1}`, refreshing the Jacobians once if the iteration fails with
    /// old ones.
    fn solve<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        attempt: &Attempt<D>,
        a0: &OVector<f64, D>,
    ) -> Result<OVector<f64, D>, IntegrationError> {
        loop {
            if !self.jacobians_current {
                // At the predictor a_{n+1} = a_n, the best guess of where Newton will go.
                let (q, v, a) = attempt.alpha_point(a0);
                model.jacobians(attempt.t_alpha, &q, &v, &a, &mut self.jacobians);
                self.stats.jacobians += 1;
                self.jacobians_current = true;
                self.jacobians_fresh = true;
                self.lu_step = None;
            }
            let result = self
                .factor(attempt)
                .and_then(|()| self.newton(model, attempt, a0));
            match result {
                Ok((a1, contraction)) => {
                    if contraction > SLOW_CONTRACTION {
                        self.jacobians_current = false;
                    }
                    return Ok(a1);
                }
                Err(error) if self.jacobians_fresh => return Err(error),
                Err(_) => self.jacobians_current = false,
            }
        }
    }

    /// Factors the iteration matrix for the attempt's step unless that is done already.
    fn factor(&mut self, attempt: &Attempt<D>) -> Result<(), IntegrationError> {
        // A fixed step's last one, clamped onto t_end, differs from the others by the rounding
        // of t only: the factorization serves it as well.
        if let Some(h) = self.lu_step {
            if libm::fabs(attempt.h - h) <= (FIXED_STRETCH - 1.0) * h {
                return Ok(());
            }
        }
        let JacobiansOf {
            dr_dq,
            dr_dqd,
            dr_dqdd,
        } = &self.jacobians;
        let (cq, cv, ca) = (attempt.dq_alpha, attempt.dv_alpha, attempt.da_alpha);
        let m = self.lu.matrix_mut();
        for (((s, q), v), a) in m
            .iter_mut()
            .zip(dr_dq.iter())
            .zip(dr_dqd.iter())
            .zip(dr_dqdd.iter())
        {
            *s = ca * a + cv * v + cq * q;
        }
        self.stats.factorizations += 1;
        self.lu_step = None;
        self.lu
            .factor()
            .map_err(|coordinate| IntegrationError::NewtonDiverged {
                t: attempt.t1,
                iterations: 0,
                coordinate,
            })?;
        self.lu_step = Some(attempt.h);
        Ok(())
    }

    /// Newton's iteration from the predictor `a_{n+1} = a_n`, with the current factorization.
    /// Returns `a_{n+1}` and the largest contraction rate seen.
    fn newton<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        attempt: &Attempt<D>,
        a0: &OVector<f64, D>,
    ) -> Result<(OVector<f64, D>, f64), IntegrationError> {
        let GeneralizedAlphaOptions {
            rtol,
            atol,
            max_newton_iterations,
            newton_tolerance,
            ..
        } = self.options;
        let (beta, gamma) = (self.coefficients.beta, self.coefficients.gamma);
        let (dq1, dv1) = (beta * attempt.h * attempt.h, gamma * attempt.h);
        let n = a0.len();
        let mut a1 = a0.clone();
        let mut r = OVector::zeros_generic(a0.shape_generic().0, U1);
        let (mut previous, mut contraction, mut worst) = (0.0, 0.0_f64, 0);
        for iteration in 1..=max_newton_iterations {
            let (q, v, a) = attempt.alpha_point(&a1);
            model.residual(attempt.t_alpha, &q, &v, &a, &mut r);
            self.stats.evaluations += 1;
            if let Some(coordinate) = first_non_finite(&r) {
                return Err(IntegrationError::NonFinite {
                    t: attempt.t_alpha,
                    coordinate,
                });
            }
            self.lu.solve(&mut r);
            if let Some(coordinate) = first_non_finite(&r) {
                return Err(IntegrationError::NewtonDiverged {
                    t: attempt.t1,
                    iterations: iteration,
                    coordinate,
                });
            }
            a1 -= &r;
            // The update measured by what it does to q_{n+1} and q̇_{n+1}, in tolerance units.
            let (q1, v1) = (&attempt.q_pred + &a1 * dq1, &attempt.v_pred + &a1 * dv1);
            let (mut sum, mut largest) = (0.0, -1.0);
            for i in 0..n {
                let eq = dq1 * r[i] / (atol + rtol * libm::fabs(q1[i]));
                let ev = dv1 * r[i] / (atol + rtol * libm::fabs(v1[i]));
                sum += eq * eq + ev * ev;
                let e = libm::fabs(eq).max(libm::fabs(ev));
                if e > largest {
                    largest = e;
                    worst = i;
                }
            }
            let norm = if n == 0 {
                0.0
            } else {
                libm::sqrt(sum / (2 * n) as f64)
            };
            if iteration == 1 {
                if norm <= newton_tolerance {
                    return Ok((a1, contraction));
                }
            } else {
                let theta = norm / previous;
                contraction = contraction.max(theta);
                if theta >= 1.0 {
                    return Err(IntegrationError::NewtonDiverged {
                        t: attempt.t1,
                        iterations: iteration,
                        coordinate: worst,
                    });
                }
                // The distance still to go, from the contraction rate.
                if theta / (1.0 - theta) * norm <= newton_tolerance {
                    return Ok((a1, contraction));
                }
            }
            previous = norm;
        }
        Err(IntegrationError::NewtonDiverged {
            t: attempt.t1,
            iterations: max_newton_iterations,
            coordinate: worst,
        })
    }

    /// The local error estimate on q, in tolerance units (RMS), remembering the worst coordinate.
    fn error(
        &mut self,
        state: &State<D>,
        q1: &OVector<f64, D>,
        a0: &OVector<f64, D>,
        a1: &OVector<f64, D>,
        h: f64,
    ) -> f64 {
        let (rtol, atol) = (self.options.rtol, self.options.atol);
        let c = (self.coefficients.beta - 1.0 / 6.0) * h * h;
        let n = q1.len();
        let (mut sum, mut largest) = (0.0, -1.0);
        for i in 0..n {
            let sk = atol + rtol * libm::fabs(state.q[i]).max(libm::fabs(q1[i]));
            let r = c * (a1[i] - a0[i]) / sk;
            sum += r * r;
            if libm::fabs(r) > largest {
                largest = libm::fabs(r);
                self.worst = i;
            }
        }
        if n == 0 {
            0.0
        } else {
            libm::sqrt(sum / n as f64)
        }
    }
}

impl<D: Dim> Integrator<D> for GeneralizedAlpha<D>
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
        let (a0, restarted) = step_start(self.last.take(), model, &mut self.stats, state)?;
        if restarted {
            // Whatever the Jacobians were evaluated at is gone.
            self.jacobians_current = false;
        }
        let GeneralizedAlphaOptions {
            stepping,
            rtol,
            atol,
            hmax,
            max_steps,
            safety,
            facmin,
            facmax,
            ..
        } = self.options;
        let fixed = matches!(stepping, Stepping::Fixed(_));
        let mut h = match self.h {
            Some(h) => h,
            None => initial_step(
                model,
                &mut self.stats,
                state,
                &a0,
                2.0,
                rtol,
                atol,
                hmax.min(t_end - state.t),
            ),
        };
        let mut failure = None;
        let mut rejected = false;
        loop {
            let t0 = state.t;
            if self.stats.steps >= max_steps {
                self.h = Some(h);
                return Err(IntegrationError::TooManySteps {
                    t: t0,
                    steps: max_steps,
                });
            }
            if too_small(t0, h) {
                self.h = Some(h);
                return Err(failure.unwrap_or(IntegrationError::StepTooSmall {
                    t: t0,
                    step: h,
                    coordinate: self.worst,
                }));
            }
            let stretch = if fixed {
                FIXED_STRETCH
            } else {
                ADAPTIVE_STRETCH
            };
            let (h_try, last) = clamp(t0, h, t_end, stretch);
            let t1 = if last { t_end } else { t0 + h_try };
            self.stats.steps += 1;
            let attempt = self.attempt(state, &a0, h_try, t1);
            let a1 = match self.solve(model, &attempt, &a0) {
                Ok(a1) => a1,
                Err(error) if fixed => return Err(error),
                Err(error) => {
                    self.stats.rejected += 1;
                    rejected = true;
                    failure = Some(error);
                    h = 0.5 * h_try;
                    continue;
                }
            };
            let q1 = &attempt.q_pred + &a1 * (self.coefficients.beta * h_try * h_try);
            let v1 = &attempt.v_pred + &a1 * (self.coefficients.gamma * h_try);
            if let Some(coordinate) = first_non_finite(&q1).or_else(|| first_non_finite(&v1)) {
                return Err(IntegrationError::NonFinite { t: t1, coordinate });
            }
            if !fixed {
                let err = self.error(state, &q1, &a0, &a1, h_try);
                // The local error is O(h³).
                let fac = (safety * libm::pow(err, -1.0 / 3.0)).min(facmax);
                if err > 1.0 {
                    self.stats.rejected += 1;
                    rejected = true;
                    failure = None;
                    h = h_try * fac.max(facmin);
                    continue;
                }
                let mut h_new = (h_try * fac).min(hmax);
                if rejected {
                    h_new = h_new.min(h_try);
                }
                if h_new >= h_try && h_new <= KEEP_STEP_BELOW * h_try {
                    h_new = h_try;
                }
                // A step shortened to land on t_end says little about the next one.
                self.h = Some(if last { h_new.max(h) } else { h_new });
            }
            self.stats.accepted += 1;
            self.jacobians_fresh = false;
            let previous = core::mem::replace(
                state,
                State {
                    t: t1,
                    q: q1.clone(),
                    qd: v1.clone(),
                },
            );
            self.last = Some(StepEnds {
                t0,
                q0: previous.q,
                v0: previous.qd,
                a0,
                t1,
                q1,
                v1,
                a1,
            });
            return Ok(if last {
                StepOutcome::ReachedEnd
            } else {
                StepOutcome::Advanced
            });
        }
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        self.last.as_ref()?.hermite(t)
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
