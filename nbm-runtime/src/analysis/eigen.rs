//! Eigenvalues and eigenvectors of a real matrix from one real Schur decomposition of its scaled
//! and balanced version: the eigenvectors are those of the quasi-triangular factor by back
//! substitution, taken back through the Schur vectors and the balancing, so that every mode's
//! shape costs O(N²) on top of the O(N³) decomposition.

use alloc::vec::Vec;

use nalgebra::{Complex, DMatrix, DVector, Schur};

use super::AnalysisError;

/// The QR iterations the real Schur form may take, per row of the matrix (it usually needs
/// two or three).
pub const SCHUR_ITERATIONS_PER_ROW: usize = 100;

/// Sweeps of [`balance`] at most: each halves the imbalance of most rows, so that a few suffice
/// for any matrix nbm builds.
const BALANCING_SWEEPS: usize = 32;

/// How large a component of an eigenvector of the triangular factor may grow in the back
/// substitution before the vector is scaled down (far from overflow, even summed over rows).
const GROWTH_LIMIT: f64 = 1e100;

/// `a = 2^exponent · D B D⁻¹` with `B = Q T Qᵀ` the real Schur form: `T` upper quasi-triangular
/// (a 2 × 2 block on the diagonal per complex pair), `Q` orthogonal, `D` diagonal (powers of
/// two).
pub(super) struct Decomposition {
    q: DMatrix<f64>,
    t: DMatrix<f64>,
    /// The diagonal of `D`.
    balance: Vec<f64>,
    exponent: i32,
    /// The eigenvalues of `B`, in the order of `T`'s diagonal; a pair's `+i` one first.
    scaled: Vec<Complex<f64>>,
}

impl Decomposition {
    /// The decomposition of `a`, scaled and balanced as [`eigenvalues`](super::eigenvalues)
    /// says, in at most [`SCHUR_ITERATIONS_PER_ROW`] iterations a row, else
    /// [`AnalysisError::NoConvergence`].
    pub(super) fn new(a: &DMatrix<f64>) -> Result<Decomposition, AnalysisError> {
        if a.iter().any(|x| !x.is_finite()) {
            return Err(AnalysisError::NonFinite { coordinate: 0 });
        }
        let largest = a.iter().fold(0.0_f64, |m, x| m.max(libm::fabs(*x)));
        let exponent = if largest > 0.0 {
            libm::ilogb(largest)
        } else {
            0
        };
        let mut balanced = a.map(|x| libm::scalbn(x, -exponent));
        let balance = balance(&mut balanced);
        let iterations = SCHUR_ITERATIONS_PER_ROW * a.nrows().max(10);
        let schur = Schur::try_new(balanced, f64::EPSILON, iterations)
            .ok_or(AnalysisError::NoConvergence { iterations })?;
        let scaled = schur.complex_eigenvalues().iter().copied().collect();
        let (q, t) = schur.unpack();
        Ok(Decomposition {
            q,
            t,
            balance,
            exponent,
            scaled,
        })
    }

    /// The eigenvalues of `a`, in the order of `T`'s diagonal.
    pub(super) fn eigenvalues(&self) -> Vec<Complex<f64>> {
        self.scaled
            .iter()
            .map(|l| {
                Complex::new(
                    libm::scalbn(l.re, self.exponent),
                    libm::scalbn(l.im, self.exponent),
                )
            })
            .collect()
    }

    /// The first `rows` components of the eigenvectors of `a` for the eigenvalues at `indices`
    /// (positions in [`Decomposition::eigenvalues`]), each of unit largest component, the
    /// largest first.
    ///
    /// Each vector of `T` comes from its own back substitution; they are taken through `Q`
    /// together, in one matrix product.
    pub(super) fn eigenvectors(
        &self,
        indices: &[usize],
        rows: usize,
    ) -> Vec<DVector<Complex<f64>>> {
        let size = self.t.nrows();
        let mut of_t = DMatrix::zeros(size, 2 * indices.len());
        for (column, &index) in indices.iter().enumerate() {
            let (re, im) = self.triangular_eigenvector(index);
            of_t.view_mut((0, 2 * column), (re.len(), 1)).copy_from(&re);
            of_t.view_mut((0, 2 * column + 1), (im.len(), 1))
                .copy_from(&im);
        }
        let rows = rows.min(size);
        let of_b = self.q.rows(0, rows) * of_t;
        (0..indices.len())
            .map(|column| {
                let v = DVector::from_fn(rows, |i, _| {
                    let d = self.balance[i];
                    Complex::new(d * of_b[(i, 2 * column)], d * of_b[(i, 2 * column + 1)])
                });
                unit_largest(v)
            })
            .collect()
    }

    /// The eigenvector `z` of `T` for the eigenvalue at `index`, as real and imaginary parts
    /// (its components past the eigenvalue's block are 0 and left out): `z` is 1 at the
    /// eigenvalue's own row (a pair's block: the block's eigenvector), and the rows above follow
    /// by back substitution, column by column. A pivot that vanishes (an eigenvalue repeated
    /// above) is replaced by a tiny one, as LAPACK's `trevc` does, which gives the nearest
    /// eigenvector for a repeated eigenvalue and a large but finite one for a defective one.
    fn triangular_eigenvector(&self, index: usize) -> (DVector<f64>, DVector<f64>) {
        let t = &self.t;
        let size = t.nrows();
        // The eigenvector of a pair's `−i` eigenvalue is the conjugate of its `+i` one's.
        let lower_of_pair = index > 0 && t[(index, index - 1)] != 0.0;
        let first = if lower_of_pair { index - 1 } else { index };
        let mu = self.scaled[first];
        let in_pair = first + 1 < size && t[(first + 1, first)] != 0.0;
        let end = if in_pair { first + 2 } else { first + 1 };
        let smin = (f64::EPSILON * (mu.re.abs() + mu.im.abs())).max(f64::MIN_POSITIVE);
        let mut z = alloc::vec![Complex::new(0.0, 0.0); end];
        if in_pair {
            // `(a − μ) x + b y = 0` from the block's first row, or `c x + (d − μ) y = 0` from its
            // second, whichever has the larger off-diagonal entry.
            let (a, b) = (t[(first, first)], t[(first, first + 1)]);
            let (c, d) = (t[(first + 1, first)], t[(first + 1, first + 1)]);
            if b.abs() >= c.abs() {
                z[first] = Complex::new(b, 0.0);
                z[first + 1] = mu - a;
            } else {
                z[first] = mu - d;
                z[first + 1] = Complex::new(c, 0.0);
            }
        } else {
            z[first] = Complex::new(1.0, 0.0);
        }
        // `w = −T[.., done] z[done]` over the rows still to solve, updated a column at a time.
        let mut w_re = DVector::zeros(first);
        let mut w_im = DVector::zeros(first);
        let subtract =
            |w_re: &mut DVector<f64>, w_im: &mut DVector<f64>, j: usize, zj: Complex<f64>| {
                let rows = w_re.len();
                let column = t.column(j);
                let column = column.rows(0, rows);
                w_re.axpy(-zj.re, &column, 1.0);
                w_im.axpy(-zj.im, &column, 1.0);
            };
        for (j, &zj) in z.iter().enumerate().skip(first) {
            subtract(&mut w_re, &mut w_im, j, zj);
        }
        let mut j = first;
        while j > 0 {
            let row = j - 1;
            let w =
                |i: usize, w_re: &DVector<f64>, w_im: &DVector<f64>| Complex::new(w_re[i], w_im[i]);
            let shift = |i: usize| Complex::new(t[(i, i)], 0.0) - mu;
            let block = row > 0 && t[(row, row - 1)] != 0.0;
            let top = if block { row - 1 } else { row };
            if block {
                let (p, q) = (shift(top), Complex::new(t[(top, row)], 0.0));
                let (r, s) = (Complex::new(t[(row, top)], 0.0), shift(row));
                let (r1, r2) = (w(top, &w_re, &w_im), w(row, &w_re, &w_im));
                let mut det = p * s - q * r;
                if super::modulus(&det) < smin {
                    det = Complex::new(smin, 0.0);
                }
                z[top] = (r1 * s - q * r2) / det;
                z[row] = (p * r2 - r * r1) / det;
            } else {
                let mut p = shift(row);
                if super::modulus(&p) < smin {
                    p = Complex::new(smin, 0.0);
                }
                z[row] = w(row, &w_re, &w_im) / p;
            }
            w_re.resize_vertically_mut(top, 0.0);
            w_im.resize_vertically_mut(top, 0.0);
            for (i, &zi) in z.iter().enumerate().take(row + 1).skip(top) {
                subtract(&mut w_re, &mut w_im, i, zi);
            }
            let largest = z[top..=row].iter().map(super::modulus).fold(0.0, f64::max);
            if largest > GROWTH_LIMIT {
                let scale = 1.0 / largest;
                z.iter_mut().for_each(|x| *x *= scale);
                w_re.scale_mut(scale);
                w_im.scale_mut(scale);
            }
            j = top;
        }
        let conjugate = if lower_of_pair { -1.0 } else { 1.0 };
        (
            DVector::from_iterator(end, z.iter().map(|x| x.re)),
            DVector::from_iterator(end, z.iter().map(|x| conjugate * x.im)),
        )
    }
}

/// `v` divided by its largest component (by modulus), which becomes 1; `v` itself where it is
/// 0 or not finite.
pub(super) fn unit_largest(mut v: DVector<Complex<f64>>) -> DVector<Complex<f64>> {
    if let Some(pivot) = v
        .iter()
        .copied()
        .max_by(|x, y| super::modulus(x).total_cmp(&super::modulus(y)))
        .filter(|p| super::modulus(p) > 0.0)
    {
        v.iter_mut().for_each(|c| *c /= pivot);
    }
    v
}

/// Parlett–Reinsch balancing by powers of two (LAPACK's `gebal` without permutations), in at
/// most [`BALANCING_SWEEPS`] sweeps; returns the diagonal `D` of the similarity `D⁻¹ m D` it
/// made. nalgebra's `balance_parlett_reinsch` repeats its sweeps until none changes a row,
/// which with entries near the bottom of the floating-point range (their squares underflow, so
/// the norms it compares are rounded to nothing) may be never. Here the norms are sums of
/// magnitudes, each row's factor is bounded by what keeps its entries finite, and a balance that
/// would make an entry non-finite is not taken.
fn balance(m: &mut DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut d = alloc::vec![1.0; n];
    for _ in 0..BALANCING_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let others = || (0..n).filter(move |&j| j != i);
            let column: f64 = others().map(|j| libm::fabs(m[(j, i)])).sum();
            let row: f64 = others().map(|j| libm::fabs(m[(i, j)])).sum();
            if !(column > 0.0 && row > 0.0 && (column + row).is_finite()) {
                continue;
            }
            // The power of two that brings column and row closest: f = 2^k with
            // column·f ≈ row / f.
            let k = (libm::ilogb(row) - libm::ilogb(column)) / 2;
            if k == 0 {
                continue;
            }
            let f = libm::scalbn(1.0, k);
            if (column * f + row / f) < 0.95 * (column + row)
                && m.column(i).iter().all(|x| (x * f).is_finite())
                && m.row(i).iter().all(|x| (x / f).is_finite())
            {
                m.column_mut(i).scale_mut(f);
                m.row_mut(i).unscale_mut(f);
                d[i] *= f;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    d
}
