//! LU factorization with partial pivoting, in place, in storage allocated once.
//!
//! nalgebra's `lu()` needs `D: DimMin<D>`, which nalgebra provides for `Const<N>` only up to
//! N = 127 and which every generic caller would have to repeat as a bound; this one works in any
//! dimension, and factors without allocating.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

#[derive(Clone, Debug)]
pub(crate) struct Lu<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The matrix to factor, then L (unit lower, below the diagonal) and U over it.
    lu: OMatrix<f64, D, D>,
    /// Row `k` was swapped with row `pivots[k]` at elimination step `k`.
    pivots: OVector<usize, D>,
}

impl<D: Dim> Lu<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    pub(crate) fn new(dim: D) -> Self {
        Lu {
            lu: OMatrix::zeros_generic(dim, dim),
            pivots: OVector::zeros_generic(dim, U1),
        }
    }

    /// Where to write the matrix before [`Lu::factor`].
    pub(crate) fn matrix_mut(&mut self) -> &mut OMatrix<f64, D, D> {
        &mut self.lu
    }

    /// Factors the matrix written through `matrix_mut`; `Err(k)` names a column left without a
    /// finite non-zero pivot (singular, or not finite).
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let lu = &mut self.lu;
        let n = lu.nrows();
        for k in 0..n {
            let mut pivot = k;
            let mut largest = libm::fabs(lu[(k, k)]);
            for i in k + 1..n {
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
            for i in k + 1..n {
                lu[(i, k)] /= diagonal;
            }
            // Column by column, the storage order.
            for j in k + 1..n {
                let factor = lu[(k, j)];
                if factor != 0.0 {
                    for i in k + 1..n {
                        lu[(i, j)] -= lu[(i, k)] * factor;
                    }
                }
            }
        }
        Ok(())
    }

    /// Overwrites `b` with the solution of `A x = b`, for the last successful factorization.
    pub(crate) fn solve(&self, b: &mut OVector<f64, D>) {
        let lu = &self.lu;
        let n = lu.nrows();
        for (k, &pivot) in self.pivots.iter().enumerate() {
            b.swap_rows(k, pivot);
        }
        for j in 0..n {
            let bj = b[j];
            if bj != 0.0 {
                for i in j + 1..n {
                    b[i] -= lu[(i, j)] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= lu[(j, j)];
            let bj = b[j];
            for i in 0..j {
                b[i] -= lu[(i, j)] * bj;
            }
        }
    }
}
