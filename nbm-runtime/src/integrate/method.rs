//! An integrator chosen by name and options, as the `nbm` tool and the Python package offer them:
//! one set of defaults and checks for both.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use super::{
    default_atol, AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha,
    GeneralizedAlphaOptions, IntegrationError, Integrator, Rk4, State, Stats, StepOutcome,
    Stepping,
};
use crate::model::System;

/// The integrators by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodName {
    Dopri5,
    GenAlpha,
    Rk4,
}

impl MethodName {
    pub const ALL: [MethodName; 3] = [MethodName::Dopri5, MethodName::GenAlpha, MethodName::Rk4];

    /// The name as written on a command line: `dopri5`, `gen-alpha`, `rk4`.
    pub fn as_str(self) -> &'static str {
        match self {
            MethodName::Dopri5 => "dopri5",
            MethodName::GenAlpha => "gen-alpha",
            MethodName::Rk4 => "rk4",
        }
    }
}

/// Generalized-α's spectral radius at infinite frequency when none is given.
pub const DEFAULT_RHO_INF: f64 = 0.9;

/// Why the options do not make an integrator; each caller words it with its own option names.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MethodError {
    #[error("rho_inf applies to gen-alpha only")]
    RhoInfWithoutGenAlpha,
    #[error("rho_inf must lie in [0, 1], not {0}")]
    RhoInfOutOfRange(f64),
    #[error("rk4 needs a step")]
    Rk4WithoutStep,
}

/// An integrator and its options, checked: adaptive to `rtol` and `atol` unless a fixed step is
/// given (rk4 needs one), with no limit on the number of steps (a run's time limit ends it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    Dopri5(Dopri5Options),
    GeneralizedAlpha(AlphaCoefficients, GeneralizedAlphaOptions),
    Rk4(f64),
}

impl Method {
    /// `atol` defaults to [`default_atol`]`(rtol)`, `rho_inf` to [`DEFAULT_RHO_INF`].
    pub fn new(
        name: MethodName,
        rtol: f64,
        atol: Option<f64>,
        step: Option<f64>,
        rho_inf: Option<f64>,
    ) -> Result<Method, MethodError> {
        if rho_inf.is_some() && name != MethodName::GenAlpha {
            return Err(MethodError::RhoInfWithoutGenAlpha);
        }
        let atol = atol.unwrap_or_else(|| default_atol(rtol));
        let stepping = step.map_or(Stepping::default(), Stepping::Fixed);
        Ok(match name {
            MethodName::Dopri5 => Method::Dopri5(Dopri5Options {
                stepping,
                rtol,
                atol,
                max_steps: usize::MAX,
                ..Default::default()
            }),
            MethodName::GenAlpha => {
                let rho_inf = rho_inf.unwrap_or(DEFAULT_RHO_INF);
                let coefficients = AlphaCoefficients::chung_hulbert(rho_inf)
                    .map_err(|_| MethodError::RhoInfOutOfRange(rho_inf))?;
                Method::GeneralizedAlpha(
                    coefficients,
                    GeneralizedAlphaOptions {
                        stepping,
                        rtol,
                        atol,
                        max_steps: usize::MAX,
                        ..Default::default()
                    },
                )
            }
            MethodName::Rk4 => Method::Rk4(step.ok_or(MethodError::Rk4WithoutStep)?),
        })
    }

    /// The integrator's name.
    pub fn name(&self) -> MethodName {
        match self {
            Method::Dopri5(_) => MethodName::Dopri5,
            Method::GeneralizedAlpha(..) => MethodName::GenAlpha,
            Method::Rk4(_) => MethodName::Rk4,
        }
    }

    /// The fixed step (s), if the integrator takes one.
    pub fn fixed_step(&self) -> Option<f64> {
        match *self {
            Method::Dopri5(options) => options.stepping.fixed(),
            Method::GeneralizedAlpha(_, options) => options.stepping.fixed(),
            Method::Rk4(h) => Some(h),
        }
    }

    /// The integrator for models of dimension `dim`.
    pub fn integrator<D: Dim>(&self, dim: D) -> Result<AnyIntegrator<D>, IntegrationError>
    where
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        Ok(match *self {
            Method::Dopri5(options) => AnyIntegrator::Dopri5(Dopri5::new(dim, options)?),
            Method::GeneralizedAlpha(coefficients, options) => {
                AnyIntegrator::GeneralizedAlpha(GeneralizedAlpha::new(dim, coefficients, options)?)
            }
            Method::Rk4(step) => AnyIntegrator::Rk4(Rk4::new(dim, step)?),
        })
    }
}

/// One of the integrators, chosen at run time.
#[derive(Clone, Debug)]
pub enum AnyIntegrator<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    Dopri5(Dopri5<D>),
    GeneralizedAlpha(GeneralizedAlpha<D>),
    Rk4(Rk4<D>),
}

impl<D: Dim> Integrator<D> for AnyIntegrator<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn step<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &mut State<D>,
        t_end: f64,
    ) -> Result<StepOutcome, IntegrationError> {
        match self {
            AnyIntegrator::Dopri5(i) => i.step(model, state, t_end),
            AnyIntegrator::GeneralizedAlpha(i) => i.step(model, state, t_end),
            AnyIntegrator::Rk4(i) => i.step(model, state, t_end),
        }
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        match self {
            AnyIntegrator::Dopri5(i) => i.dense(t),
            AnyIntegrator::GeneralizedAlpha(i) => i.dense(t),
            AnyIntegrator::Rk4(i) => i.dense(t),
        }
    }

    fn stats(&self) -> Stats {
        match self {
            AnyIntegrator::Dopri5(i) => i.stats(),
            AnyIntegrator::GeneralizedAlpha(i) => i.stats(),
            AnyIntegrator::Rk4(i) => i.stats(),
        }
    }

    fn fixed_step(&self) -> Option<f64> {
        match self {
            AnyIntegrator::Dopri5(i) => i.fixed_step(),
            AnyIntegrator::GeneralizedAlpha(i) => i.fixed_step(),
            AnyIntegrator::Rk4(i) => i.fixed_step(),
        }
    }

    fn limiting_coordinate(&self) -> Option<usize> {
        match self {
            AnyIntegrator::Dopri5(i) => i.limiting_coordinate(),
            AnyIntegrator::GeneralizedAlpha(i) => i.limiting_coordinate(),
            AnyIntegrator::Rk4(i) => i.limiting_coordinate(),
        }
    }
}
