//! Reference problems for the integrator tests, as hand-written `Model` impls (independent of the
//! compiler): a linear spring–mass chain with its exact modal solution, and the Arenstorf orbit.

// Each test binary uses its own part of this module.
#![allow(dead_code)]

use nalgebra::{DMatrix, SMatrix, SVector};
use nbm_runtime::integrate::{IntegrationError, Integrator, State, StepOutcome};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::{Jacobians, Matrices, Model};

/// `M q̈ + C q̇ + K q = 0`: masses in series, spring `i` between mass `i − 1` and mass `i`
/// (spring 0 to the ground), Rayleigh damping `C = a M + b K`.
#[derive(Clone, Debug)]
pub struct Chain<const N: usize> {
    pub m: SVector<f64, N>,
    pub k: SMatrix<f64, N, N>,
    pub c: SMatrix<f64, N, N>,
    pub rayleigh: (f64, f64),
    /// Residual rows in reverse order: the same motion, but an iteration matrix whose
    /// factorization needs row exchanges.
    pub reversed: bool,
}

impl<const N: usize> Chain<N> {
    pub fn new(masses: [f64; N], springs: [f64; N], rayleigh: (f64, f64)) -> Self {
        let mut k = SMatrix::zeros();
        for i in 0..N {
            k[(i, i)] += springs[i];
            if i > 0 {
                k[(i - 1, i - 1)] += springs[i];
                k[(i - 1, i)] -= springs[i];
                k[(i, i - 1)] -= springs[i];
            }
        }
        let m = SVector::from(masses);
        let c = SMatrix::from_diagonal(&m) * rayleigh.0 + k * rayleigh.1;
        Chain {
            m,
            k,
            c,
            rayleigh,
            reversed: false,
        }
    }

    /// Natural frequencies (rad/s) and mass-normalized mode shapes `Φ` (`Φᵀ M Φ = I`).
    pub fn modes(&self) -> (Vec<f64>, DMatrix<f64>) {
        let root = self.m.map(f64::sqrt);
        let kt = DMatrix::from_fn(N, N, |i, j| self.k[(i, j)] / (root[i] * root[j]));
        let eigen = kt.symmetric_eigen();
        let omegas = eigen
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt())
            .collect();
        let phi = DMatrix::from_fn(N, N, |i, j| eigen.eigenvectors[(i, j)] / root[i]);
        (omegas, phi)
    }

    pub fn omega_max(&self) -> f64 {
        self.modes().0.into_iter().fold(0.0, f64::max)
    }

    /// The exact `(q, q̇)` at time `t` from `(q0, v0)` at 0, mode by mode (every mode
    /// underdamped).
    pub fn exact(
        &self,
        q0: &SVector<f64, N>,
        v0: &SVector<f64, N>,
        t: f64,
    ) -> (SVector<f64, N>, SVector<f64, N>) {
        let (omegas, phi) = self.modes();
        let mut q = SVector::zeros();
        let mut v = SVector::zeros();
        for (j, &w) in omegas.iter().enumerate() {
            // η = Φᵀ M q.
            let (mut eta, mut etad) = (0.0, 0.0);
            for i in 0..N {
                eta += phi[(i, j)] * self.m[i] * q0[i];
                etad += phi[(i, j)] * self.m[i] * v0[i];
            }
            let zeta = (self.rayleigh.0 / w + self.rayleigh.1 * w) / 2.0;
            assert!(zeta < 1.0, "mode {j} is not underdamped");
            let wd = w * (1.0 - zeta * zeta).sqrt();
            let (s, c) = (wd * t).sin_cos();
            let decay = (-zeta * w * t).exp();
            let b = (etad + zeta * w * eta) / wd;
            let x = decay * (eta * c + b * s);
            let xd = decay * ((b * wd - zeta * w * eta) * c - (eta * wd + zeta * w * b) * s);
            for i in 0..N {
                q[i] += phi[(i, j)] * x;
                v[i] += phi[(i, j)] * xd;
            }
        }
        (q, v)
    }

    fn order_rows(&self, r: &mut SVector<f64, N>) {
        if self.reversed {
            r.as_mut_slice().reverse();
        }
    }

    fn order_matrix(&self, m: &mut SMatrix<f64, N, N>) {
        if self.reversed {
            for i in 0..N / 2 {
                m.swap_rows(i, N - 1 - i);
            }
        }
    }
}

impl<const N: usize> Model<N> for Chain<N> {
    fn coordinates(&self) -> [&'static str; N] {
        ["x"; N]
    }

    fn residual(
        &self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        r: &mut SVector<f64, N>,
    ) {
        *r = qdd.component_mul(&self.m) + self.c * qd + self.k * q;
        self.order_rows(r);
    }

    fn acceleration(
        &self,
        _t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &mut SVector<f64, N>,
    ) {
        *qdd = -(self.c * qd + self.k * q).component_div(&self.m);
    }

    fn matrices(
        &self,
        _t: f64,
        _q: &SVector<f64, N>,
        _qd: &SVector<f64, N>,
        out: &mut Matrices<N>,
    ) {
        out.mj = SMatrix::from_diagonal(&self.m);
        out.mb = self.c;
        out.mc = self.k;
        out.feq = SVector::zeros();
        self.order_matrix(&mut out.mj);
        self.order_matrix(&mut out.mb);
        self.order_matrix(&mut out.mc);
    }

    fn jacobians(
        &self,
        _t: f64,
        _q: &SVector<f64, N>,
        _qd: &SVector<f64, N>,
        _qdd: &SVector<f64, N>,
        out: &mut Jacobians<N>,
    ) {
        out.dr_dq = self.k;
        out.dr_dqd = self.c;
        out.dr_dqdd = SMatrix::from_diagonal(&self.m);
        self.order_matrix(&mut out.dr_dq);
        self.order_matrix(&mut out.dr_dqd);
        self.order_matrix(&mut out.dr_dqdd);
    }

    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        0.5 * qd.component_mul(&self.m).dot(qd) + 0.5 * (self.k * q).dot(q)
    }
}

/// The four-mass chain of the convergence and dense-output tests, and its start.
pub fn test_chain() -> (Chain<4>, State<Const<4>>) {
    let chain = Chain::new([1.0, 2.0, 1.0, 1.5], [4.0, 3.0, 5.0, 2.0], (0.05, 0.01));
    let start = State {
        t: 0.0,
        q: SVector::from([0.1, -0.2, 0.3, 0.05]),
        qd: SVector::from([0.0, 0.5, -0.3, 0.2]),
    };
    (chain, start)
}

/// The restricted three-body problem in rotating coordinates (Hairer, Nørsett & Wanner, vol. I,
/// §II.0), written in second-order form in `(y1, y2)`.
pub struct Arenstorf;

pub const MU: f64 = 0.012277471;
// The published values, digit for digit.
#[allow(clippy::excessive_precision)]
pub const ARENSTORF_PERIOD: f64 = 17.0652165601579625588917206249;

#[allow(clippy::excessive_precision)]
pub fn arenstorf_start() -> State<Const<2>> {
    State {
        t: 0.0,
        q: SVector::from([0.994, 0.0]),
        qd: SVector::from([0.0, -2.00158510637908252240537862224]),
    }
}

impl Arenstorf {
    /// Distances cubed and to the fifth power from the two bodies, and the offsets from them.
    fn geometry(q: &SVector<f64, 2>) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (u1, u2) = (q[0] + MU, q[0] - (1.0 - MU));
        // As dr_dopri5.f computes them, so that the arithmetic matches.
        let (s1, s2) = (u1 * u1 + q[1] * q[1], u2 * u2 + q[1] * q[1]);
        let (d1, d2) = (s1 * s1.sqrt(), s2 * s2.sqrt());
        ([u1, u2], [d1, d2], [d1 * s1, d2 * s2])
    }

    fn forces(q: &SVector<f64, 2>, qd: &SVector<f64, 2>) -> SVector<f64, 2> {
        let ([u1, u2], [d1, d2], _) = Self::geometry(q);
        let mu1 = 1.0 - MU;
        SVector::from([
            q[0] + 2.0 * qd[1] - mu1 * u1 / d1 - MU * u2 / d2,
            q[1] - 2.0 * qd[0] - mu1 * q[1] / d1 - MU * q[1] / d2,
        ])
    }
}

impl Model<2> for Arenstorf {
    fn coordinates(&self) -> [&'static str; 2] {
        ["y1", "y2"]
    }

    fn residual(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        qd: &SVector<f64, 2>,
        qdd: &SVector<f64, 2>,
        r: &mut SVector<f64, 2>,
    ) {
        *r = qdd - Self::forces(q, qd);
    }

    fn acceleration(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        qd: &SVector<f64, 2>,
        qdd: &mut SVector<f64, 2>,
    ) {
        *qdd = Self::forces(q, qd);
    }

    fn matrices(&self, _t: f64, q: &SVector<f64, 2>, qd: &SVector<f64, 2>, out: &mut Matrices<2>) {
        // r = q̈ + Mb q̇ + Mc q − Feq with the Coriolis terms in Mb, the centrifugal ones in Mc
        // and gravitation in Feq.
        out.mj = SMatrix::identity();
        out.mb = SMatrix::<f64, 2, 2>::new(0.0, -2.0, 2.0, 0.0);
        out.mc = -SMatrix::<f64, 2, 2>::identity();
        out.feq = Self::forces(q, qd) + out.mb * qd + out.mc * q;
    }

    fn jacobians(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        _qdd: &SVector<f64, 2>,
        out: &mut Jacobians<2>,
    ) {
        let ([u1, u2], [d1, d2], [p1, p2]) = Self::geometry(q);
        let mu1 = 1.0 - MU;
        let y2 = q[1];
        let f11 =
            1.0 - mu1 * (1.0 / d1 - 3.0 * u1 * u1 / p1) - MU * (1.0 / d2 - 3.0 * u2 * u2 / p2);
        let f12 = 3.0 * mu1 * u1 * y2 / p1 + 3.0 * MU * u2 * y2 / p2;
        let f22 =
            1.0 - mu1 * (1.0 / d1 - 3.0 * y2 * y2 / p1) - MU * (1.0 / d2 - 3.0 * y2 * y2 / p2);
        // r = q̈ − f(q, q̇).
        out.dr_dq = -SMatrix::<f64, 2, 2>::new(f11, f12, f12, f22);
        out.dr_dqd = SMatrix::<f64, 2, 2>::new(0.0, -2.0, 2.0, 0.0);
        out.dr_dqdd = SMatrix::identity();
    }

    /// The Jacobi integral, conserved along the motion.
    fn energy(&self, q: &SVector<f64, 2>, qd: &SVector<f64, 2>) -> f64 {
        let ([u1, u2], _, _) = Self::geometry(q);
        let (r1, r2) = (
            (u1 * u1 + q[1] * q[1]).sqrt(),
            (u2 * u2 + q[1] * q[1]).sqrt(),
        );
        0.5 * qd.norm_squared() - 0.5 * q.norm_squared() - (1.0 - MU) / r1 - MU / r2
    }
}

/// Steps until `t_end`, returning the number of calls.
pub fn run<const N: usize, I: Integrator<Const<N>>, M: Model<N>>(
    integrator: &mut I,
    model: &M,
    state: &mut State<Const<N>>,
    t_end: f64,
) -> Result<usize, IntegrationError> {
    let mut calls = 0;
    loop {
        calls += 1;
        if integrator.step(model, state, t_end)? == StepOutcome::ReachedEnd {
            return Ok(calls);
        }
    }
}

/// The largest difference over all components of two `(q, q̇)` pairs.
pub fn max_diff<const N: usize>(
    a: (&SVector<f64, N>, &SVector<f64, N>),
    b: (&SVector<f64, N>, &SVector<f64, N>),
) -> f64 {
    (a.0 - b.0).amax().max((a.1 - b.1).amax())
}

/// Least-squares slope of `log(error)` against `log(h)`.
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}
