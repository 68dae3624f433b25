//! The classic fixed-step Runge–Kutta method of order 4, for real-time loops.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::{
    accelerate, begin, clamp, first_non_finite, positive, step_start, IntegrationError, Integrator,
    State, Stats, StepEnds, StepOutcome, FIXED_STRETCH,
};
use crate::model::System;

/// Classic RK4 on `x = (q, q̇)`, `x′ = (q̇, q̈(t, q, q̇))`, at a fixed step.
///
/// Each step evaluates the acceleration at its end as well, for the cubic Hermite dense output;
/// that value is the next step's first stage, so a run costs four evaluations a step (plus one
/// at the start, and one more whenever the caller changes the state).
#[derive(Clone, Debug)]
pub struct Rk4<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    h: f64,
    stats: Stats,
    last: Option<StepEnds<D>>,
}

impl<D: Dim> Rk4<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator for models of dimension `dim` (a model's `dim()`), taking steps of size
    /// `step` (s).
    pub fn new(dim: D, step: f64) -> Result<Self, IntegrationError> {
        let _ = dim;
        Ok(Rk4 {
            h: positive(step, "the RK4 step must be positive and finite")?,
            stats: Stats::default(),
            last: None,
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
        let (a0, _) = step_start(self.last.take(), model, &mut self.stats, state)?;
        self.stats.steps += 1;
        let t0 = state.t;
        let (q0, v0) = (&state.q, &state.qd);
        let (h, last) = clamp(t0, self.h, t_end, FIXED_STRETCH);
        let t1 = if last { t_end } else { t0 + h };
        let half = 0.5 * h;
        let stats = &mut self.stats;
        let mut stage = |t: f64, q: &OVector<f64, D>, v: &OVector<f64, D>| {
            let mut a = OVector::zeros_generic(q.shape_generic().0, U1);
            accelerate(model, stats, t, q, v, &mut a)
                .map(|()| a)
                .map_err(|coordinate| IntegrationError::NonFinite { t, coordinate })
        };

        let (q2, v2) = (q0 + v0 * half, v0 + &a0 * half);
        let a2 = stage(t0 + half, &q2, &v2)?;
        let (q3, v3) = (q0 + &v2 * half, v0 + &a2 * half);
        let a3 = stage(t0 + half, &q3, &v3)?;
        let (q4, v4) = (q0 + &v3 * h, v0 + &a3 * h);
        let a4 = stage(t1, &q4, &v4)?;
        let q1 = q0 + (v0 + (v2 + v3) * 2.0 + v4) * (h / 6.0);
        let v1 = v0 + (&a0 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
        if let Some(coordinate) = first_non_finite(&q1).or_else(|| first_non_finite(&v1)) {
            return Err(IntegrationError::NonFinite { t: t1, coordinate });
        }
        let a1 = stage(t1, &q1, &v1)?;

        self.stats.accepted += 1;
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
        Ok(if last {
            StepOutcome::ReachedEnd
        } else {
            StepOutcome::Advanced
        })
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        self.last.as_ref()?.hermite(t)
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn fixed_step(&self) -> Option<f64> {
        Some(self.h)
    }
}
