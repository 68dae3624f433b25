//! LU factorization with partial pivoting, in place and on the stack.
//!
//! nalgebra's static `SMatrix::lu()` needs `Const<N>: DimMin<Const<N>>`, which nalgebra provides
//! only up to N = 127 and which every generic caller would have to repeat as a bound; this one
//! works for any N.

use nalgebra::{SMatrix, SVector};

#[derive(Clone, Copy, Debug)]
pub(crate) struct Lu<const N: usize> {
    /// The matrix to factor, then L (unit lower, below the diagonal) and U over it.
    lu: SMatrix<f64, N, N>,
    /// Row `k` was swapped with row `pivots[k]` at elimination step `k`.
    pivots: [usize; N],
}

impl<const N: usize> Lu<N> {
    pub(crate) fn new() -> Self {
        Lu {
            lu: SMatrix::zeros(),
            pivots: [0; N],
        }
    }

    /// Where to write the matrix before [`Lu::factor`].
    pub(crate) fn matrix_mut(&mut self) -> &mut SMatrix<f64, N, N> {
        &mut self.lu
    }

    /// Factors the matrix written through `matrix_mut`; `Err(k)` names a column left without a
    /// finite non-zero pivot (singular, or not finite).
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let lu = &mut self.lu;
        for k in 0..N {
            let mut pivot = k;
            let mut largest = libm::fabs(lu[(k, k)]);
            for i in k + 1..N {
                let candidate = libm::fabs(lu[(i, k)]);
                if candidate > largest {
                    largest = candidate;
                    pivot = i;
                }
            }
            if !(largest > 0.0 && largest.is_finite()) {
                return Err(k);
            }
            self.pivots[k] = pivot;
            if pivot != k {
                lu.swap_rows(k, pivot);
            }
            let diagonal = lu[(k, k)];
            for i in k + 1..N {
                lu[(i, k)] /= diagonal;
            }
            // Column by column, the storage order.
            for j in k + 1..N {
                let factor = lu[(k, j)];
                if factor != 0.0 {
                    for i in k + 1..N {
                        lu[(i, j)] -= lu[(i, k)] * factor;
                    }
                }
            }
        }
        Ok(())
    }

    /// Overwrites `b` with the solution of `A x = b`, for the last successful factorization.
    pub(crate) fn solve(&self, b: &mut SVector<f64, N>) {
        let lu = &self.lu;
        for (k, &pivot) in self.pivots.iter().enumerate() {
            b.swap_rows(k, pivot);
        }
        for j in 0..N {
            let bj = b[j];
            if bj != 0.0 {
                for i in j + 1..N {
                    b[i] -= lu[(i, j)] * bj;
                }
            }
        }
        for j in (0..N).rev() {
            b[j] /= lu[(j, j)];
            let bj = b[j];
            for i in 0..j {
                b[i] -= lu[(i, j)] * bj;
            }
        }
    }
}
