//! The interface every model, generated or loaded at run time, implements.

use nalgebra::{SMatrix, SVector};

/// The matrix form `Mj q̈ + Mb q̇ + Mc q = Feq` at one state (SPEC §4, canonical split).
#[derive(Clone, Debug, PartialEq)]
pub struct Matrices<const N: usize> {
    pub mj: SMatrix<f64, N, N>,
    pub mb: SMatrix<f64, N, N>,
    pub mc: SMatrix<f64, N, N>,
    pub feq: SVector<f64, N>,
}

impl<const N: usize> Matrices<N> {
    pub fn zeros() -> Self {
        Matrices {
            mj: SMatrix::zeros(),
            mb: SMatrix::zeros(),
            mc: SMatrix::zeros(),
            feq: SVector::zeros(),
        }
    }
}

impl<const N: usize> Default for Matrices<N> {
    fn default() -> Self {
        Self::zeros()
    }
}

/// The partial derivatives of the residual `r(t, q, q̇, q̈)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobians<const N: usize> {
    pub dr_dq: SMatrix<f64, N, N>,
    pub dr_dqd: SMatrix<f64, N, N>,
    pub dr_dqdd: SMatrix<f64, N, N>,
}

impl<const N: usize> Jacobians<N> {
    pub fn zeros() -> Self {
        Jacobians {
            dr_dq: SMatrix::zeros(),
            dr_dqd: SMatrix::zeros(),
            dr_dqdd: SMatrix::zeros(),
        }
    }
}

impl<const N: usize> Default for Jacobians<N> {
    fn default() -> Self {
        Self::zeros()
    }
}

/// An n-BM with N degrees of freedom, `r(t, q, q̇, q̈) = 0`.
///
/// Implementations allocate nothing and never panic on finite input.
pub trait Model<const N: usize> {
    /// Coordinate names in order (SPEC §2.3).
    fn coordinates(&self) -> [&'static str; N];
    /// The residual: each equation of motion as left side minus right side.
    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        r: &mut SVector<f64, N>,
    );
    /// The accelerations that make the residual vanish.
    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &mut SVector<f64, N>,
    );
    /// `Mj`, `Mb`, `Mc` and `Feq` at a state; every entry of `out` is written.
    fn matrices(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, out: &mut Matrices<N>);
    /// `∂r/∂q`, `∂r/∂q̇`, `∂r/∂q̈` at a state; every entry of `out` is written.
    fn jacobians(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut Jacobians<N>,
    );
    /// Total mechanical energy (kinetic plus potential, SPEC §4).
    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64;
}
