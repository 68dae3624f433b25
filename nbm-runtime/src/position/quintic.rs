//! The periodic quintic spline of measured lift points (docs/model.md, "Position functions"): a
//! periodic B-spline of degree 5, C⁴ everywhere (so Π‴ is continuous), fitted by least squares.
//!
//! Interpolation is the least-squares fit whose knots are the points' own angles: the system is
//! square and the spline passes through every point. Smoothing puts the knots at uniform angles,
//! fewer than the points. Either way the normal equations are symmetric positive definite and
//! cyclically banded (each point touches six consecutive B-splines), solved by a Cholesky
//! factorization of their envelope in O(knots) work and memory. The spline is then stored as one
//! polynomial per knot interval, which is what [`QuinticSpline::eval`] reads.

use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::TAU;

use nbm_core::lift::{LiftPoints, Smoothing};

use super::breakpoints::Breakpoints;
use super::{lift_to, Lift, ProfileError, NAN_LIFT};

const DEGREE: usize = 5;

/// The B-splines that are not zero on a knot interval: DEGREE + 1 of them.
const ORDER: usize = DEGREE + 1;

/// A pivot of the normal equations below this fraction of its diagonal entry means the points
/// do not determine the B-spline: too few of them under its support.
const PIVOT_TOLERANCE: f64 = 1e-10;

/// The peak of |f| over a revolution and the angle (radians, of the law before its phase, as in
/// the lift table) where it occurs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub angle: f64,
}

/// What a cam law fitted to measured lift points is like: its peaks, and how far it passes from
/// the points (about 1e-15 m when it interpolates them). SI units: m/rad, m/rad², m/rad³ and m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitReport {
    /// The peak of |Π′|.
    pub velocity: Peak,
    /// The peak of |Π″|.
    pub acceleration: Peak,
    /// The peak of |Π‴|.
    pub jerk: Peak,
    /// √(mean of (Π(θᵢ) − yᵢ)²) over the points fitted.
    pub rms_residual: f64,
    /// The largest |Π(θᵢ) − yᵢ|, at its point's angle.
    pub max_residual: Peak,
    /// The points fitted (a point at 360° repeating the one at 0° is left out when interpolating).
    pub points: usize,
    /// The spline's knots: the points' angles when interpolating, `smoothing.knots` otherwise.
    pub knots: usize,
}

/// A periodic spline of degree 5 over [0, 2π), one polynomial per knot interval.
#[derive(Clone, Debug)]
pub(super) struct QuinticSpline {
    /// The knots, increasing, in [0, 2π); interval k runs from knot k to knot k + 1 (the last to
    /// the first plus 2π).
    knots: Breakpoints,
    /// Per interval, the Taylor coefficients at its first knot: Π = Σ c[d] tᵈ, t = φ − knot.
    pieces: Vec<[f64; ORDER]>,
}

impl QuinticSpline {
    /// The spline of `points` and what it is like.
    pub(super) fn fit(points: &LiftPoints) -> Result<(QuinticSpline, FitReport), ProfileError> {
        let (angles, lifts) = points.checked().map_err(ProfileError::LiftPoints)?;
        let knots: Vec<f64> = match points.smoothing {
            None => angles.to_vec(),
            Some(Smoothing { knots }) => {
                (0..knots).map(|k| TAU * k as f64 / knots as f64).collect()
            }
        };
        let basis = Basis { knots: &knots };
        let count = knots.len();
        let mut normal = Envelope::cyclic(count, DEGREE);
        let mut rhs = vec![0.0; count];
        for (&angle, &lift) in angles.iter().zip(lifts) {
            // A point at 2π (smoothing keeps it) is a measurement at 0.
            let angle = if angle >= TAU { angle - TAU } else { angle };
            let span = basis.span(angle);
            let values = basis.derivatives(span, angle)[0];
            let index = |r: usize| basis.coefficient(span, r);
            for r in 0..ORDER {
                rhs[index(r)] += values[r] * lift;
                for s in 0..=r {
                    normal.add(index(r), index(s), values[r] * values[s]);
                }
            }
        }
        let coefficients = normal.solve(rhs).map_err(|row| {
            // B-spline `row` is centred on knot row + 3.
            let centre = basis.knot(row as isize + 3);
            ProfileError::SplineUndetermined {
                knots: count,
                angle: centre - TAU * libm::floor(centre / TAU),
            }
        })?;
        let pieces = (0..count)
            .map(|k| {
                let derivatives = basis.derivatives(k as isize, knots[k]);
                let mut piece = [0.0; ORDER];
                let mut factorial = 1.0;
                for (d, (coefficient, row)) in piece.iter_mut().zip(&derivatives).enumerate() {
                    factorial *= d.max(1) as f64;
                    let value: f64 = (0..ORDER)
                        .map(|r| row[r] * coefficients[basis.coefficient(k as isize, r)])
                        .sum();
                    *coefficient = value / factorial;
                }
                piece
            })
            .collect();
        let spline = QuinticSpline {
            knots: Breakpoints::new(knots),
            pieces,
        };
        let report = spline.report(angles, lifts);
        Ok((spline, report))
    }

    /// Π and its first three derivatives at `w` in [0, 2π], the interval found by a binary
    /// search.
    pub(super) fn eval(&self, w: f64) -> Lift {
        let knots = self.knots.points();
        self.eval_with::<3>(w, |w| knots.partition_point(|&knot| knot <= w))
    }

    /// As [`QuinticSpline::eval`] to the `D`-th derivative, the interval found in O(1).
    #[inline]
    pub(super) fn eval_to<const D: usize>(&self, w: f64) -> Lift {
        self.eval_with::<D>(w, |w| self.knots.count_to(w))
    }

    /// Π and its first `D` derivatives at `w`, in the interval that `count_to`, the number of
    /// knots at or below an angle, gives. Angles before the first knot belong to the last
    /// interval, which closes the revolution.
    #[inline]
    fn eval_with<const D: usize>(&self, w: f64, count_to: impl Fn(f64) -> usize) -> Lift {
        let knots = self.knots.points();
        let Some(&first) = knots.first() else {
            return NAN_LIFT;
        };
        let w = if w < first { w + TAU } else { w };
        let Some(k) = count_to(w).checked_sub(1) else {
            return NAN_LIFT;
        };
        let (Some(&[c0, c1, c2, c3, c4, c5]), Some(&knot)) = (self.pieces.get(k), knots.get(k))
        else {
            return NAN_LIFT;
        };
        let t = w - knot;
        lift_to::<D>([
            c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5)))),
            c1 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5))),
            2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5)),
            6.0 * c3 + t * (24.0 * c4 + t * 60.0 * c5),
        ])
    }

    /// Interval k's length.
    fn length(&self, k: usize) -> f64 {
        let knots = self.knots.points();
        let next = knots.get(k + 1).copied();
        next.unwrap_or(knots[0] + TAU) - knots[k]
    }

    /// The peak of |d-th derivative of Π| over the revolution.
    fn peak(&self, d: usize) -> Peak {
        let mut best = Peak {
            value: 0.0,
            angle: 0.0,
        };
        for (k, piece) in self.pieces.iter().enumerate() {
            let mut polynomial = piece.to_vec();
            for _ in 0..d {
                polynomial = derivative(&polynomial);
            }
            let length = self.length(k);
            let turning = roots_in(&derivative(&polynomial), length);
            for t in [0.0, length].into_iter().chain(turning) {
                let value = libm::fabs(horner(&polynomial, t));
                if value > best.value {
                    let angle = self.knots.points()[k] + t;
                    best = Peak {
                        value,
                        angle: if angle >= TAU { angle - TAU } else { angle },
                    };
                }
            }
        }
        best
    }

    /// The largest |Π| over the revolution.
    pub(super) fn max_lift(&self) -> f64 {
        self.peak(0).value
    }

    fn report(&self, angles: &[f64], lifts: &[f64]) -> FitReport {
        let mut squares = 0.0;
        let mut max_residual = Peak {
            value: 0.0,
            angle: 0.0,
        };
        for (&angle, &lift) in angles.iter().zip(lifts) {
            let residual = libm::fabs(self.eval(angle).value - lift);
            squares += residual * residual;
            if residual > max_residual.value {
                max_residual = Peak {
                    value: residual,
                    angle: if angle >= TAU { angle - TAU } else { angle },
                };
            }
        }
        FitReport {
            velocity: self.peak(1),
            acceleration: self.peak(2),
            jerk: self.peak(3),
            rms_residual: libm::sqrt(squares / angles.len() as f64),
            max_residual,
            points: angles.len(),
            knots: self.knots.points().len(),
        }
    }
}

/// The periodic B-splines of degree 5 on `knots` (increasing, in [0, 2π)), extended by
/// periodicity: knot i + K is knot i plus 2π. B-spline i is not zero on knots i to i + 6.
struct Basis<'k> {
    knots: &'k [f64],
}

impl Basis<'_> {
    fn knot(&self, i: isize) -> f64 {
        let count = self.knots.len() as isize;
        let turns = i.div_euclid(count);
        self.knots[i.rem_euclid(count) as usize] + TAU * turns as f64
    }

    /// The interval holding `x` in [0, 2π): the last knot at or before it, -1 before the first.
    fn span(&self, x: f64) -> isize {
        self.knots.partition_point(|&knot| knot <= x) as isize - 1
    }

    /// The coefficient of the r-th B-spline not zero on interval `span`.
    fn coefficient(&self, span: isize, r: usize) -> usize {
        (span - DEGREE as isize + r as isize).rem_euclid(self.knots.len() as isize) as usize
    }

    /// Row d holds the d-th derivative at `x` of each B-spline not zero on interval `span`
    /// (The NURBS Book, algorithm A2.3).
    fn derivatives(&self, span: isize, x: f64) -> [[f64; ORDER]; ORDER] {
        let mut ndu = [[0.0; ORDER]; ORDER];
        let (mut left, mut right) = ([0.0; ORDER], [0.0; ORDER]);
        ndu[0][0] = 1.0;
        for j in 1..=DEGREE {
            left[j] = x - self.knot(span + 1 - j as isize);
            right[j] = self.knot(span + j as isize) - x;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders = [[0.0; ORDER]; ORDER];
        for (r, value) in ders[0].iter_mut().enumerate() {
            *value = ndu[r][DEGREE];
        }
        let p = DEGREE as isize;
        for r in 0..=p {
            let mut a = [[0.0; ORDER]; 2];
            let (mut s1, mut s2) = (0, 1);
            a[0][0] = 1.0;
            for k in 1..=p {
                let mut d = 0.0;
                let (rk, pk) = (r - k, p - k);
                if r >= k {
                    a[s2][0] = a[s1][0] / ndu[(pk + 1) as usize][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk as usize];
                }
                let j1 = if rk >= -1 { 1 } else { -rk };
                let j2 = if r - 1 <= pk { k - 1 } else { p - r };
                for j in j1..=j2 {
                    let (j, column) = (j as usize, (rk + j) as usize);
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[(pk + 1) as usize][column];
                    d += a[s2][j] * ndu[column][pk as usize];
                }
                if r <= pk {
                    a[s2][k as usize] =
                        -a[s1][(k - 1) as usize] / ndu[(pk + 1) as usize][r as usize];
                    d += a[s2][k as usize] * ndu[r as usize][pk as usize];
                }
                ders[k as usize][r as usize] = d;
                core::mem::swap(&mut s1, &mut s2);
            }
        }
        // The k-th derivative carries the factor DEGREE! / (DEGREE − k)!.
        let mut factor = 1.0;
        for (k, row) in ders.iter_mut().enumerate().skip(1) {
            factor *= (DEGREE + 1 - k) as f64;
            for value in row.iter_mut() {
                *value *= factor;
            }
        }
        ders
    }
}

/// A symmetric matrix stored by the lower part of each row from its first nonzero column, and
/// factored in place (Cholesky) within that envelope, which it does not fill in.
struct Envelope {
    first: Vec<usize>,
    rows: Vec<Vec<f64>>,
}

impl Envelope {
    /// Zero, with room for entries (i, j) whose cyclic distance is at most `band`: a band, and
    /// the last `band` rows whole (the corners' fill-in).
    fn cyclic(size: usize, band: usize) -> Envelope {
        let first: Vec<usize> = (0..size)
            .map(|i| {
                if i + band >= size {
                    0
                } else {
                    i.saturating_sub(band)
                }
            })
            .collect();
        let rows = first
            .iter()
            .enumerate()
            .map(|(i, &f)| vec![0.0; i + 1 - f])
            .collect();
        Envelope { first, rows }
    }

    /// Adds `value` to entries (i, j) and (j, i), which must lie in the envelope.
    fn add(&mut self, i: usize, j: usize, value: f64) {
        let (i, j) = (i.max(j), i.min(j));
        self.rows[i][j - self.first[i]] += value;
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.rows[i][j - self.first[i]]
    }

    /// The solution x of A x = `rhs`, or the first row whose pivot is not positive enough.
    fn solve(mut self, rhs: Vec<f64>) -> Result<Vec<f64>, usize> {
        let size = self.rows.len();
        for i in 0..size {
            let diagonal = self.at(i, i);
            for j in self.first[i]..=i {
                let from = self.first[i].max(self.first[j]);
                let dot: f64 = (from..j).map(|m| self.at(i, m) * self.at(j, m)).sum();
                let value = self.at(i, j) - dot;
                let entry = if j < i {
                    value / self.at(j, j)
                } else if value > PIVOT_TOLERANCE * diagonal {
                    libm::sqrt(value)
                } else {
                    return Err(i);
                };
                self.rows[i][j - self.first[i]] = entry;
            }
        }
        let mut x = rhs;
        for i in 0..size {
            let dot: f64 = (self.first[i]..i).map(|m| self.at(i, m) * x[m]).sum();
            x[i] = (x[i] - dot) / self.at(i, i);
        }
        for i in (0..size).rev() {
            x[i] /= self.at(i, i);
            for m in self.first[i]..i {
                x[m] -= self.at(i, m) * x[i];
            }
        }
        Ok(x)
    }
}

/// Σ c[d] tᵈ.
fn horner(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |sum, &c| sum * t + c)
}

fn derivative(c: &[f64]) -> Vec<f64> {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(d, &c)| d as f64 * c)
        .collect()
}

/// The real roots in [0, h] of Σ c[d] tᵈ. The polynomial is monotone between consecutive roots
/// of its derivative (found the same way), so bisecting each such stretch where it changes sign
/// finds every root.
fn roots_in(c: &[f64], h: f64) -> Vec<f64> {
    let Some(degree) = c.iter().rposition(|&c| c != 0.0) else {
        return Vec::new();
    };
    let c = &c[..=degree];
    if degree == 0 {
        return Vec::new();
    }
    let mut bounds = vec![0.0];
    bounds.extend(roots_in(&derivative(c), h));
    bounds.push(h);
    let mut roots = Vec::new();
    for pair in bounds.windows(2) {
        let (mut a, mut b) = (pair[0], pair[1]);
        let (fa, fb) = (horner(c, a), horner(c, b));
        if fa == 0.0 {
            roots.push(a);
            continue;
        }
        if fb == 0.0 || fa.is_sign_negative() == fb.is_sign_negative() {
            continue;
        }
        loop {
            let middle = 0.5 * (a + b);
            if middle <= a || middle >= b {
                break;
            }
            if horner(c, middle).is_sign_negative() == fa.is_sign_negative() {
                a = middle;
            } else {
                b = middle;
            }
        }
        roots.push(0.5 * (a + b));
    }
    if horner(c, h) == 0.0 {
        roots.push(h);
    }
    roots
}
