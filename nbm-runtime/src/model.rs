//! The interface every model, generated or loaded at run time, implements.
//!
//! [`Model<N>`] is what `nbm_model!` generates: fixed size, on the stack. [`System<D>`] is the same
//! interface over a dimension `D` (`Const<N>` or `Dyn`); integrators, the simulation driver and the
//! analyses are written against it once, and run every `Model<N>` (through a blanket impl) as well
//! as `DynamicModel`.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector, SVector, U1};

use crate::contact::{ContactLaw, Engagement, Switch};
use crate::coordinate::Coordinate;
use crate::position::Cam;

/// The matrix form `Mj q̈ + Mb q̇ + Mc q = Feq` at one state (the canonical split of
/// docs/model.md, "Matrix form"), in dimension `D`.
#[derive(Clone, Debug, PartialEq)]
pub struct MatricesOf<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    pub mj: OMatrix<f64, D, D>,
    pub mb: OMatrix<f64, D, D>,
    pub mc: OMatrix<f64, D, D>,
    pub feq: OVector<f64, D>,
}

/// The matrix form of a generated model.
pub type Matrices<const N: usize> = MatricesOf<Const<N>>;

impl<D: Dim> MatricesOf<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Zero matrices of dimension `dim`.
    pub fn zeros_in(dim: D) -> Self {
        MatricesOf {
            mj: OMatrix::zeros_generic(dim, dim),
            mb: OMatrix::zeros_generic(dim, dim),
            mc: OMatrix::zeros_generic(dim, dim),
            feq: OVector::zeros_generic(dim, U1),
        }
    }
}

impl<const N: usize> Matrices<N> {
    pub fn zeros() -> Self {
        Self::zeros_in(Const)
    }
}

impl MatricesOf<Dyn> {
    pub fn zeros(n: usize) -> Self {
        Self::zeros_in(Dyn(n))
    }
}

impl<const N: usize> Default for Matrices<N> {
    fn default() -> Self {
        Self::zeros()
    }
}

/// The partial derivatives of the residual `r(t, q, q̇, q̈)`, in dimension `D`.
#[derive(Clone, Debug, PartialEq)]
pub struct JacobiansOf<D: Dim>
where
    DefaultAllocator: Allocator<D, D>,
{
    pub dr_dq: OMatrix<f64, D, D>,
    pub dr_dqd: OMatrix<f64, D, D>,
    pub dr_dqdd: OMatrix<f64, D, D>,
}

/// The Jacobians of a generated model.
pub type Jacobians<const N: usize> = JacobiansOf<Const<N>>;

impl<D: Dim> JacobiansOf<D>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// Zero matrices of dimension `dim`.
    pub fn zeros_in(dim: D) -> Self {
        JacobiansOf {
            dr_dq: OMatrix::zeros_generic(dim, dim),
            dr_dqd: OMatrix::zeros_generic(dim, dim),
            dr_dqdd: OMatrix::zeros_generic(dim, dim),
        }
    }
}

impl<const N: usize> Jacobians<N> {
    pub fn zeros() -> Self {
        Self::zeros_in(Const)
    }
}

impl JacobiansOf<Dyn> {
    pub fn zeros(n: usize) -> Self {
        Self::zeros_in(Dyn(n))
    }
}

impl<const N: usize> Default for Jacobians<N> {
    fn default() -> Self {
        Self::zeros()
    }
}

/// An n-BM with N degrees of freedom, `r(t, q, q̇, q̈) = 0`.
///
/// Implementations allocate nothing and never panic on finite input. The cam methods default to
/// a system without cams and `layout` to a system that is no n-BM, so that any second-order
/// system can be integrated and simulated; generated models always provide them.
pub trait Model<const N: usize> {
    /// Coordinate names in order (docs/model.md, "Coordinates").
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
    /// Total mechanical energy, kinetic plus potential (docs/model.md, "Energy").
    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64;

    /// What each coordinate is, in the order of [`Model::coordinates`]. By default every
    /// coordinate is [`Coordinate::PLAIN`].
    fn layout(&self) -> [Coordinate; N] {
        [Coordinate::PLAIN; N]
    }
    /// The position function of each cam, in branch order.
    fn cams(&self) -> &[Cam] {
        &[]
    }
    /// The branch (1-based) of each cam, in the order of [`Model::cams`].
    fn cam_branches(&self) -> &[usize] {
        &[]
    }
    /// The law of each cam's contact, in the order of [`Model::cams`]; a cam without one is
    /// bilateral.
    fn contact_laws(&self) -> &[ContactLaw] {
        &[]
    }
    /// The contact force `F_{j,1}` between cam `cam` (an index into [`Model::cams`]) and its
    /// follower: what the cam's contact law transmits of the element force
    /// `c₁ (w − y₁) + b₁ (ẇ − ẏ₁)`, N, positive while the follower presses on the cam; NaN for an
    /// index out of range.
    fn contact_force(&self, cam: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        let _ = (cam, q, qd);
        f64::NAN
    }
    /// The unilateral elements: each unilateral contact, then its branch's seat, in cam order.
    fn switches(&self) -> &[Switch] {
        &[]
    }
    /// The state of unilateral element `k` (an index into [`Model::switches`]);
    /// [`Engagement::NAN`] out of range.
    fn engagement(&self, k: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Engagement {
        let _ = (k, q, qd);
        Engagement::NAN
    }
}

/// A model in dimension `D`: what integrators, the simulation driver and the analyses use.
/// Implemented for every [`Model<N>`] (`D = Const<N>`) and for `DynamicModel` (`D = Dyn`).
pub trait System<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The number of degrees of freedom, as a dimension.
    fn dim(&self) -> D;
    /// The name of coordinate `i` (docs/model.md, "Coordinates"); empty out of range.
    fn coordinate(&self, i: usize) -> &str;
    /// What coordinate `i` is; [`Coordinate::PLAIN`] out of range.
    fn coordinate_layout(&self, i: usize) -> Coordinate;
    fn residual(
        &self,
        t: f64,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
        qdd: &OVector<f64, D>,
        r: &mut OVector<f64, D>,
    );
    fn acceleration(
        &self,
        t: f64,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
        qdd: &mut OVector<f64, D>,
    );
    fn matrices(&self, t: f64, q: &OVector<f64, D>, qd: &OVector<f64, D>, out: &mut MatricesOf<D>);
    fn jacobians(
        &self,
        t: f64,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
        qdd: &OVector<f64, D>,
        out: &mut JacobiansOf<D>,
    );
    fn energy(&self, q: &OVector<f64, D>, qd: &OVector<f64, D>) -> f64;
    fn cams(&self) -> &[Cam];
    fn cam_branches(&self) -> &[usize];
    fn contact_laws(&self) -> &[ContactLaw];
    fn contact_force(&self, cam: usize, q: &OVector<f64, D>, qd: &OVector<f64, D>) -> f64;
    fn switches(&self) -> &[Switch];
    fn engagement(&self, k: usize, q: &OVector<f64, D>, qd: &OVector<f64, D>) -> Engagement;
}

impl<M: Model<N> + ?Sized, const N: usize> System<Const<N>> for M {
    fn dim(&self) -> Const<N> {
        Const
    }
    fn coordinate(&self, i: usize) -> &str {
        self.coordinates().get(i).copied().unwrap_or("")
    }
    fn coordinate_layout(&self, i: usize) -> Coordinate {
        self.layout().get(i).copied().unwrap_or(Coordinate::PLAIN)
    }
    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        r: &mut SVector<f64, N>,
    ) {
        Model::residual(self, t, q, qd, qdd, r)
    }
    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &mut SVector<f64, N>,
    ) {
        Model::acceleration(self, t, q, qd, qdd)
    }
    fn matrices(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, out: &mut Matrices<N>) {
        Model::matrices(self, t, q, qd, out)
    }
    fn jacobians(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut Jacobians<N>,
    ) {
        Model::jacobians(self, t, q, qd, qdd, out)
    }
    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        Model::energy(self, q, qd)
    }
    fn cams(&self) -> &[Cam] {
        Model::cams(self)
    }
    fn cam_branches(&self) -> &[usize] {
        Model::cam_branches(self)
    }
    fn contact_laws(&self) -> &[ContactLaw] {
        Model::contact_laws(self)
    }
    fn contact_force(&self, cam: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        Model::contact_force(self, cam, q, qd)
    }
    fn switches(&self) -> &[Switch] {
        Model::switches(self)
    }
    fn engagement(&self, k: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Engagement {
        Model::engagement(self, k, q, qd)
    }
}
