//! The lowest modes of a large model by shift-invert: a block Krylov space of
//! `(A − σI)⁻¹` with one factorization, and the Rayleigh–Ritz pairs of `A` in it, without the
//! whole eigen-decomposition.

use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{Complex, DMatrix, DMatrixView, DVector, DefaultAllocator, Dim, Dyn, OVector, LU};

use super::eigen::{unit_largest, Decomposition};
use super::{classifier, enough, modulus, one_of_pair, state_matrix, AnalysisError, Mode, Modes};
use crate::model::System;

/// How close a Ritz pair of `(A − σI)⁻¹` must be to an eigenpair to be taken: its residual
/// over its Ritz value.
const RESIDUAL: f64 = 1e-9;

/// The residual under which a Ritz pair is taken for an eigenvalue on its way to convergence.
const EMERGING: f64 = 1e-4;

/// How little the modes taken may move from one extension of the space to the next, relative,
/// to be the space's answer: a missing eigenvalue among them would move them.
const SETTLED: f64 = 1e-8;

/// The shift, in units of the largest |λ|: below the slowest vibrations, and away from the
/// eigenvalue 0 of a free shaft (whose Jordan block the Krylov space would take at a cost).
const SHIFT: f64 = 1e-4;

/// How many times the projected matrix is perturbed where its Schur form does not converge.
const PERTURBATIONS: usize = 4;

/// Power iterations that estimate the largest |λ|: its size only sets what counts as 0 and as
/// real, both orders of magnitude apart from the eigenvalues they sort.
const POWER_ITERATIONS: usize = 48;

/// The `count` lowest oscillatory modes (with the rigid-body, overdamped and drive modes below
/// them) as [`lowest_modes`](super::lowest_modes) gives them, found without the whole
/// decomposition: for a large model, where that decomposition's O(N³) is long.
///
/// The modes are the Ritz pairs of a block Krylov space of `(A − σI)⁻¹`, `σ` a small negative
/// shift, with one LU factorization of an N × N matrix (the state matrix's `(A − σI) x = b`
/// reduces to the quadratic pencil `L₁ + σ L₂ − σ² I` of its lower blocks); the space grows
/// until the modes reported have converged (residual 1e-9 of their Ritz values), no Ritz value
/// below them is still converging, and they did not move since the space was last grown. Its
/// blocks are of `2 count + 4` vectors, so that an eigenvalue repeated up to that many times
/// (identical branches in a dwell) is found as often as it is repeated. The frequencies and
/// damping ratios agree with [`modes`](super::modes) to about 1e-10 where the modes are well
/// apart, 1e-7 inside a tight cluster; the kinds are decided alike, with the largest |λ|
/// estimated by power iteration. It is the faster for a large model and a few well-separated
/// lowest modes; where the last mode asked for lies in a tight cluster, the space grows large.
///
/// `count` is at least 1 and at most the number of coordinates
/// ([`AnalysisError::InvalidOptions`] otherwise); a model with fewer oscillatory modes gives
/// them all.
pub fn lowest_modes_shift_invert<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
    count: usize,
) -> Result<Modes, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let n = model.dim().value();
    if count == 0 {
        return Err(AnalysisError::InvalidOptions(
            "the number of lowest modes must be at least 1",
        ));
    }
    if count > n {
        return Err(AnalysisError::InvalidOptions(
            "more lowest modes asked for than the model has coordinates",
        ));
    }
    let a = state_matrix(model, t, q, qd)?;
    let scale = spectral_radius(&a);
    let operator = ShiftInvert::new(&a, SHIFT * scale)?;
    let classify = classifier(model, q, scale);
    let size = 2 * n;
    let block = (2 * count + 4).min(size);
    let mut space = Krylov::new(size, block);
    // The modes taken at the last extension, by ascending |λ|.
    let mut before: Vec<Complex<f64>> = Vec::new();
    loop {
        // About half the space again at each Rayleigh–Ritz step, so that there are few of them.
        space.extend(&operator, block, (space.dimension() / (2 * block)).max(1));
        let complete = space.dimension() == size;
        // The lowest Ritz values only: beside each vibration's pair, room for the Ritz values
        // that belong to no eigenvalue yet.
        let examined = if complete { size } else { 4 * count + 16 };
        let pairs = space.ritz_pairs(operator.sigma, n, examined)?;
        let candidates = pairs
            .iter()
            .filter(|p| (complete || p.residual <= RESIDUAL) && one_of_pair(&p.eigenvalue, scale));
        let mut modes: Vec<Mode> = Vec::new();
        for pair in candidates {
            if enough(&modes, Some(count)) {
                break;
            }
            modes.push(classify(pair.eigenvalue, pair.shape.clone()));
        }
        let highest = modes.last().map_or(0.0, |m| modulus(&m.eigenvalue));
        // An eigenvalue below the highest mode taken that is still converging. The Ritz values
        // that belong to no eigenvalue (the operator is far from normal) keep residuals of
        // 1e-2 and more.
        let emerging = pairs.iter().any(|p| {
            p.residual > RESIDUAL && p.residual < EMERGING && modulus(&p.eigenvalue) <= highest
        });
        let now: Vec<Complex<f64>> = modes.iter().map(|m| m.eigenvalue).collect();
        let settled = now.len() == before.len()
            && now
                .iter()
                .zip(&before)
                .all(|(x, y)| modulus(&(x - y)) <= SETTLED * modulus(y));
        if complete || (enough(&modes, Some(count)) && !emerging && settled) {
            return Ok(Modes::ranked(modes));
        }
        before = now;
    }
}

/// `(A − σI)⁻¹` for the state matrix `A = [0 I; L₁ L₂]`: with `x = (u, v)` and `b = (b₁, b₂)`,
/// `v = b₁ + σ u` and `(L₁ + σ L₂ − σ² I) u = b₂ − L₂ b₁ + σ b₁`, one N × N factorization.
struct ShiftInvert {
    sigma: f64,
    lower_right: DMatrix<f64>,
    pencil: LU<f64, Dyn, Dyn>,
}

impl ShiftInvert {
    /// The operator at `−shift`, or at a shift a little further where that one is an
    /// eigenvalue (the pencil singular).
    fn new(a: &DMatrix<f64>, shift: f64) -> Result<ShiftInvert, AnalysisError> {
        let n = a.nrows() / 2;
        let lower_left = a.view((n, 0), (n, n));
        let lower_right = a.view((n, n), (n, n)).into_owned();
        let mut sigma = -shift.max(f64::MIN_POSITIVE);
        for _ in 0..8 {
            let mut pencil = lower_left + &lower_right * sigma;
            for i in 0..n {
                pencil[(i, i)] -= sigma * sigma;
            }
            let pencil = pencil.lu();
            if pencil.is_invertible() {
                return Ok(ShiftInvert {
                    sigma,
                    lower_right,
                    pencil,
                });
            }
            sigma *= 1.375;
        }
        Err(AnalysisError::InvalidOptions(
            "no shift near 0 leaves the state matrix regular",
        ))
    }

    fn apply(&self, x: &DVector<f64>) -> DVector<f64> {
        let n = self.lower_right.nrows();
        let (b1, b2) = (x.rows(0, n), x.rows(n, n));
        let mut rhs = b2 - &self.lower_right * b1 + b1 * self.sigma;
        self.pencil.solve_mut(&mut rhs);
        let mut y = DVector::zeros(2 * n);
        y.rows_mut(n, n).copy_from(&(b1 + &rhs * self.sigma));
        y.rows_mut(0, n).copy_from(&rhs);
        y
    }
}

/// An orthonormal basis `V` of a block Krylov space and `W = (A − σI)⁻¹ V`, column by column.
struct Krylov {
    size: usize,
    basis: Vec<f64>,
    images: Vec<f64>,
    /// The deterministic pseudo-random numbers of the starting block and of any vector that
    /// replaces one the space already holds.
    seed: u64,
}

/// One Ritz pair, as an eigenpair of `A`.
struct RitzPair {
    eigenvalue: Complex<f64>,
    /// The first N components, of unit largest component.
    shape: DVector<Complex<f64>>,
    /// `‖W y − θ V y‖ / (|θ| ‖V y‖)`.
    residual: f64,
}

impl Krylov {
    fn new(size: usize, block: usize) -> Krylov {
        let mut space = Krylov {
            size,
            basis: Vec::new(),
            images: Vec::new(),
            seed: 0x9e37_79b9_7f4a_7c15,
        };
        for _ in 0..block {
            let v = space.random();
            space.append(v);
        }
        space
    }

    fn dimension(&self) -> usize {
        self.basis.len() / self.size
    }

    fn basis(&self) -> DMatrixView<'_, f64> {
        DMatrixView::from_slice(&self.basis, self.size, self.dimension())
    }

    fn images(&self) -> DMatrixView<'_, f64> {
        DMatrixView::from_slice(&self.images, self.size, self.images.len() / self.size)
    }

    fn random(&mut self) -> DVector<f64> {
        DVector::from_fn(self.size, |_, _| pseudo_random(&mut self.seed))
    }

    /// Appends `v` orthogonalized against the basis (twice, classical Gram–Schmidt), or a
    /// random vector instead where `v` lies in the space already; false where the space is
    /// the whole space.
    fn append(&mut self, mut v: DVector<f64>) -> bool {
        while self.dimension() < self.size {
            let norm = v.norm();
            for _ in 0..2 {
                let basis = self.basis();
                let coefficients = basis.tr_mul(&v);
                v -= basis * coefficients;
            }
            let left = v.norm();
            if left > 1e-8 * norm && left > 0.0 {
                self.basis.extend(v.unscale(left).iter());
                return true;
            }
            v = self.random();
        }
        false
    }

    /// `steps` blocks of `block` new basis vectors, each from the images of the block before,
    /// and their images.
    fn extend(&mut self, operator: &ShiftInvert, block: usize, steps: usize) {
        for _ in 0..steps {
            self.image(operator);
            let columns = self.dimension();
            for k in columns.saturating_sub(block)..columns {
                let v = self.images().column(k).into_owned();
                if !self.append(v) {
                    break;
                }
            }
        }
        self.image(operator);
    }

    /// The images of the basis vectors that have none yet.
    fn image(&mut self, operator: &ShiftInvert) {
        for k in self.images.len() / self.size..self.dimension() {
            let w = operator.apply(&self.basis().column(k).into_owned());
            self.images.extend(w.iter());
        }
    }

    /// The `count` Rayleigh–Ritz pairs of `Vᵀ W` of the least |λ|, as eigenpairs of `A`
    /// (`λ = σ + 1/θ`) by ascending |λ|, each with the first `rows` components of its vector
    /// `V y`.
    fn ritz_pairs(
        &self,
        sigma: f64,
        rows: usize,
        count: usize,
    ) -> Result<Vec<RitzPair>, AnalysisError> {
        let (v, w) = (self.basis(), self.images());
        let mut projected = v.tr_mul(&w);
        let mut decomposition = Decomposition::new(&projected);
        // The QR iteration has no exceptional shifts, and may cycle where an eigenvalue is
        // repeated (identical branches): a perturbation at the size of rounding breaks the tie,
        // and the residuals below are those of the perturbed pairs.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..PERTURBATIONS {
            if decomposition.is_ok() {
                break;
            }
            let size = 64.0 * f64::EPSILON * projected.amax();
            projected
                .iter_mut()
                .for_each(|x| *x += size * pseudo_random(&mut seed));
            decomposition = Decomposition::new(&projected);
        }
        let decomposition = decomposition?;
        let thetas = decomposition.eigenvalues();
        let m = thetas.len();
        let eigenvalue =
            |theta: &Complex<f64>| Complex::new(sigma, 0.0) + Complex::new(1.0, 0.0) / theta;
        let mut lowest: Vec<usize> = (0..m).collect();
        lowest.sort_by(|&x, &y| {
            modulus(&eigenvalue(&thetas[x])).total_cmp(&modulus(&eigenvalue(&thetas[y])))
        });
        lowest.truncate(count);
        let vectors = decomposition.eigenvectors(&lowest, m);
        let pairs = lowest
            .iter()
            .map(|&i| thetas[i])
            .zip(vectors)
            .map(|(theta, y)| {
                let (y_re, y_im) = (y.map(|c| c.re), y.map(|c| c.im));
                let (x_re, x_im) = (v * &y_re, v * &y_im);
                // W y − θ V y, against |θ| ‖V y‖.
                let r_re = w * &y_re - (&x_re * theta.re - &x_im * theta.im);
                let r_im = w * &y_im - (&x_re * theta.im + &x_im * theta.re);
                let residual = libm::hypot(r_re.norm(), r_im.norm());
                let size = modulus(&theta) * libm::hypot(x_re.norm(), x_im.norm());
                let shape = DVector::from_fn(rows, |i, _| Complex::new(x_re[i], x_im[i]));
                RitzPair {
                    eigenvalue: eigenvalue(&theta),
                    shape: unit_largest(shape),
                    residual: residual / size,
                }
            })
            .collect();
        Ok(pairs)
    }
}

/// A pseudo-random number in [−1, 1) (xorshift), the same on every run.
fn pseudo_random(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// An estimate of the largest |λ| of `a`: the mean growth of `‖aᵏ x‖` over the last
/// [`POWER_ITERATIONS`] of twice as many steps.
fn spectral_radius(a: &DMatrix<f64>) -> f64 {
    let mut x = DVector::from_fn(a.nrows(), |i, _| 1.0 + (i % 7) as f64 / 7.0);
    x.unscale_mut(x.norm());
    let mut log = 0.0;
    for step in 0..2 * POWER_ITERATIONS {
        let y = a * &x;
        let norm = y.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return 0.0;
        }
        if step >= POWER_ITERATIONS {
            log += libm::log(norm);
        }
        x = y.unscale(norm);
    }
    libm::exp(log / POWER_ITERATIONS as f64)
}
