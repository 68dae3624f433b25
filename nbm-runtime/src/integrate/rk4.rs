//! The classic fixed-step Runge–Kutta method of order 4, for real-time loops.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::{
    accelerate, begin, check_state, clamp, evaluate, non_finite_bits, positive, stage_failure,
    IntegrationError, Integrator, State, Stats, StepEnds, StepOutcome, FIXED_STRETCH,
};
use crate::model::System;

/// Classic RK4 on `x = (q, q̇)`, `x′ = (q̇, q̈(t, q, q̇))`, at a fixed step.
///
/// Each step evaluates the acceleration at its end as well, for the cubic Hermite dense output;
/// that value is the next step's first stage, so a run costs four evaluations a step (plus one
/// at the start, and one more whenever the caller changes the state).
///
/// A step makes one pass over the state per stage, summing the stage's position and velocity
/// (and the running sums of the stage derivatives) and testing the velocity for finiteness in
/// the same pass: it carries the acceleration before it, with a non-zero weight, while a
/// position can only overflow (the step's end is tested whole). Its storage is inside the
/// integrator: the step's ends and five stage vectors.
#[derive(Clone, Debug)]
pub struct Rk4<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    h: f64,
    stats: Stats,
    /// The last step, valid while `valid`.
    ends: StepEnds<D>,
    valid: bool,
    /// A stage's position and velocity.
    q: OVector<f64, D>,
    v: OVector<f64, D>,
    /// Stage 2's velocity, then the sum of stages 2 and 3's.
    v23: OVector<f64, D>,
    /// Stage 2's acceleration, then the sum of stages 2 and 3's.
    a23: OVector<f64, D>,
    /// Stage 3's acceleration, then stage 4's.
    a: OVector<f64, D>,
}

impl<D: Dim> Rk4<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator for models of dimension `dim` (a model's `dim()`), taking steps of size
    /// `step` (s).
    pub fn new(dim: D, step: f64) -> Result<Self, IntegrationError> {
        let zero = || OVector::zeros_generic(dim, U1);
        Ok(Rk4 {
            h: positive(step, "the RK4 step must be positive and finite")?,
            stats: Stats::default(),
            ends: StepEnds::zeros(dim),
            valid: false,
            q: zero(),
            v: zero(),
            v23: zero(),
            a23: zero(),
            a: zero(),
        })
    }

    /// The step size.
    pub fn step_size(&self) -> f64 {
        self.h
    }
}

impl<D: Dim> Integrator<D> for Rk4<D>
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
        let resumed = self.valid && self.ends.ends_at(state);
        self.valid = false;
        let Rk4 {
            ends,
            q,
            v,
            v23,
            a23,
            a,
            stats,
            ..
        } = self;
        let t0 = state.t;
        if resumed {
            ends.a0.copy_from(&ends.a1);
        } else {
            check_state(state)?;
            accelerate(model, stats, t0, &state.q, &state.qd, &mut ends.a0)
                .map_err(|coordinate| IntegrationError::NonFinite { t: t0, coordinate })?;
        }
        stats.steps += 1;
        let (h, last) = clamp(t0, self.h, t_end, FIXED_STRETCH);
        let t1 = if last { t_end } else { t0 + h };
        let half = 0.5 * h;
        let sixth = h / 6.0;
        let n = state.q.len();
        let failed = |(t, coordinate)| IntegrationError::NonFinite { t, coordinate };
        // Each pass reads its inputs and writes its outputs as slices of one length, which
        // frees it of bounds checks to vectorize.
        let mut bits = 0;

        // Stage 2, and the step's start stored as it is read.
        {
            let (q0, v0, a0) = (
                &mut ends.q0.as_mut_slice()[..n],
                &mut ends.v0.as_mut_slice()[..n],
                &ends.a0.as_slice()[..n],
            );
            let (qs, vs) = (&state.q.as_slice()[..n], &state.qd.as_slice()[..n]);
            let (q, v) = (&mut q.as_mut_slice()[..n], &mut v.as_mut_slice()[..n]);
            for i in 0..n {
                (q0[i], v0[i]) = (qs[i], vs[i]);
                q[i] = q0[i] + v0[i] * half;
                v[i] = v0[i] + a0[i] * half;
                bits |= non_finite_bits(v[i]);
            }
        }
        if bits != 0 {
            return Err(failed(stage_failure(t0, &ends.a0, t0 + half, q, v)));
        }
        evaluate(model, stats, t0 + half, q, v, a23);

        // Stage 3.
        {
            let (q0, v0) = (&ends.q0.as_slice()[..n], &ends.v0.as_slice()[..n]);
            let (q, v) = (&mut q.as_mut_slice()[..n], &mut v.as_mut_slice()[..n]);
            let (v23, a2) = (&mut v23.as_mut_slice()[..n], &a23.as_slice()[..n]);
            for i in 0..n {
                let v2 = v[i];
                q[i] = q0[i] + v2 * half;
                v23[i] = v2;
                v[i] = v0[i] + a2[i] * half;
                bits |= non_finite_bits(v[i]);
            }
        }
        if bits != 0 {
            return Err(failed(stage_failure(t0 + half, a23, t0 + half, q, v)));
        }
        evaluate(model, stats, t0 + half, q, v, a);

        // Stage 4, and the running sums.
        {
            let (q0, v0) = (&ends.q0.as_slice()[..n], &ends.v0.as_slice()[..n]);
            let (q, v) = (&mut q.as_mut_slice()[..n], &mut v.as_mut_slice()[..n]);
            let (v23, a23, a3) = (
                &mut v23.as_mut_slice()[..n],
                &mut a23.as_mut_slice()[..n],
                &a.as_slice()[..n],
            );
            for i in 0..n {
                let v3 = v[i];
                q[i] = q0[i] + v3 * h;
                v23[i] += v3;
                v[i] = v0[i] + a3[i] * h;
                a23[i] += a3[i];
                bits |= non_finite_bits(v[i]);
            }
        }
        if bits != 0 {
            return Err(failed(stage_failure(t0 + half, a, t1, q, v)));
        }
        evaluate(model, stats, t1, q, v, a);

        // The step's end, summed as `q0 + (v0 + 2 (v2 + v3) + v4) h / 6`.
        {
            let (q0, v0, a0) = (
                &ends.q0.as_slice()[..n],
                &ends.v0.as_slice()[..n],
                &ends.a0.as_slice()[..n],
            );
            let (q1, v1) = (
                &mut ends.q1.as_mut_slice()[..n],
                &mut ends.v1.as_mut_slice()[..n],
            );
            let (v4, v23, a23, a4) = (
                &v.as_slice()[..n],
                &v23.as_slice()[..n],
                &a23.as_slice()[..n],
                &a.as_slice()[..n],
            );
            for i in 0..n {
                q1[i] = q0[i] + (v0[i] + v23[i] * 2.0 + v4[i]) * sixth;
                v1[i] = v0[i] + (a0[i] + a23[i] * 2.0 + a4[i]) * sixth;
                bits |= non_finite_bits(q1[i]) | non_finite_bits(v1[i]);
            }
        }
        if bits != 0 {
            return Err(failed(stage_failure(t1, a, t1, &ends.q1, &ends.v1)));
        }
        // The end's acceleration enters no sum of this step: tested here.
        accelerate(model, stats, t1, &ends.q1, &ends.v1, &mut ends.a1)
            .map_err(|coordinate| IntegrationError::NonFinite { t: t1, coordinate })?;

        stats.accepted += 1;
        (ends.t0, ends.t1) = (t0, t1);
        state.t = t1;
        state.q.copy_from(&ends.q1);
        state.qd.copy_from(&ends.v1);
        self.valid = true;
        Ok(if last {
            StepOutcome::ReachedEnd
        } else {
            StepOutcome::Advanced
        })
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        self.valid.then(|| self.ends.hermite(t)).flatten()
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.h)
    }
}
