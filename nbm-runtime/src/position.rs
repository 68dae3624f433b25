//! Position functions Π(φ): cam profiles built from standard laws, lift tables, measured lift
//! points, Fourier series, linear ratios and user code (docs/model.md, "Position functions").
//!
//! Everything is validated and precomputed in [`Cam::new`]; [`Cam::eval`] then only reads, so it
//! never allocates and never panics (a non-finite angle gives a NaN lift); user functions are
//! called as they are.
//!
//! A cam has two paths. [`Cam::eval`] is the reference: the laws' formulas as nbm-core states
//! them, a search from the first segment, libm's sine. [`Cam::eval_to`] is the fast path the
//! compiled models take: it computes only the derivatives its [`Order`] asks for, finds the
//! segment in O(1), reduces the angle with one turn in mind and evaluates the laws from
//! precomputed tables with a sine specialised to their arguments. The two agree to about 1e-15
//! of each derivative's peak.

use alloc::sync::Arc;
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::TAU;
use core::fmt;

mod breakpoints;
mod formula;
mod quintic;
mod sincos;

pub use nbm_core::law::Law;
pub use nbm_core::lift::{LiftPoints, PointsError, PointsProblem, Smoothing};
pub use nbm_core::values::{Lift, PositionFunction, PositionLaw, Segment};
pub use quintic::{FitReport, Peak};

use breakpoints::Breakpoints;
use formula::Formula;
use quintic::QuinticSpline;

const NAN_LIFT: Lift = Lift {
    value: f64::NAN,
    d1: f64::NAN,
    d2: f64::NAN,
    d3: f64::NAN,
};

/// How many derivatives of Π an evaluation by [`Cam::eval_to`] computes; the [`Lift`] fields
/// above them are NaN.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Π and Π′: the lifts and their rates in forces and energies.
    Velocity,
    /// Π, Π′ and Π″: what `acceleration`, `residual` and the matrices need.
    Acceleration,
    /// Π to Π‴: Π‴ enters only the Jacobians.
    Jerk,
}

/// `values` (Π, Π′, Π″, Π‴) with the derivatives above the `D`-th NaN.
#[inline]
fn lift_to<const D: usize>(values: [f64; 4]) -> Lift {
    let [value, d1, d2, d3] = values;
    Lift {
        value,
        d1: if D >= 1 { d1 } else { f64::NAN },
        d2: if D >= 2 { d2 } else { f64::NAN },
        d3: if D >= 3 { d3 } else { f64::NAN },
    }
}

/// Why a position law cannot be used. Segment and sample fields are 0-based indices; the
/// messages count segments from 1, as a person reading the parameter list does.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    #[error("the profile has no segments")]
    Empty,
    #[error("segment {}: the angle is not finite", segment + 1)]
    NonFiniteAngle { segment: usize },
    #[error("segment {}: the angle must be positive", segment + 1)]
    NonPositiveAngle { segment: usize },
    /// `total` in radians.
    #[error("the profile's angles add up to {}° instead of 360°", rounded_degrees(*total))]
    AnglesDoNotCloseRevolution { total: f64 },
    #[error("the profile ends at a lift of {final_lift} m instead of returning to 0")]
    LiftDoesNotReturn { final_lift: f64 },
    #[error("segment {}: the lift is not finite", segment + 1)]
    NonFiniteLift { segment: usize },
    #[error("a lift table needs at least 3 samples, got {len}")]
    TableTooShort { len: usize },
    #[error("the lift table's sample {index} (0-based) is not finite")]
    NonFiniteSample { index: usize },
    #[error("a coefficient of the position function is not finite")]
    NonFiniteCoefficient,
    /// Measured lift points that break a rule of [`LiftPoints::checked`].
    #[error("{}", points_message(.0))]
    LiftPoints(PointsError),
    /// `angle` in radians: where the spline's knots have too few points under them (a
    /// smoothing fit), or points so close that they do not tell its B-splines apart.
    #[error(
        "the lift points do not determine a spline on {knots} knots near {}°: too few lie \
         there, or they nearly coincide (with smoothing, give fewer knots)",
        rounded_degrees(*angle)
    )]
    SplineUndetermined { knots: usize, angle: f64 },
}

/// A lift points error, naming its point counted from 1 where it has one.
fn points_message(error: &PointsError) -> alloc::string::String {
    match error.point {
        Some(point) => alloc::format!("lift point {}: {error}", point + 1),
        None => alloc::format!("lift points: {error}"),
    }
}

/// An angle in degrees rounded to 1e-9°, far below the 1e-9 relative tolerance of a closing
/// profile (3.6e-7°): a total that was rejected never prints as 360, but 350° does not print as
/// 350.00000000000006.
fn rounded_degrees(radians: f64) -> f64 {
    libm::round(radians.to_degrees() * 1e9) / 1e9
}

/// A profile segment ready to evaluate: `law == None` is a dwell.
#[derive(Clone, Copy, Debug)]
struct Piece {
    start: f64,
    end: f64,
    angle: f64,
    /// Lift before the segment.
    base: f64,
    /// Lift change over the segment.
    step: f64,
    law: Option<Law>,
    /// The fast path's: step/angleᵈ for d = 0 … 3, and the law's formulas (none for a dwell).
    scales: [f64; 4],
    formulas: &'static [Formula],
}

impl Piece {
    fn eval(&self, w: f64) -> Lift {
        match self.law {
            None => Lift {
                value: self.base,
                ..Lift::default()
            },
            Some(law) => {
                // Clamped because the last segment also receives angles in the rounding gap
                // between the summed angles and 2π.
                let u = ((w - self.start) / self.angle).clamp(0.0, 1.0);
                let [s0, s1, s2, s3] = law.eval(u);
                let inv = 1.0 / self.angle;
                Lift {
                    value: self.base + self.step * s0,
                    d1: self.step * s1 * inv,
                    d2: self.step * s2 * inv * inv,
                    d3: self.step * s3 * inv * inv * inv,
                }
            }
        }
    }

    /// As [`Piece::eval`] to the `D`-th derivative, from the law's tables.
    #[inline]
    fn eval_to<const D: usize>(&self, w: f64) -> Lift {
        if self.formulas.is_empty() {
            return lift_to::<D>([self.base, 0.0, 0.0, 0.0]);
        }
        // The reference's u to the bit: where a law's derivatives cancel to zero at the ends
        // (Poly4567's Π′ falls as (1 − u)³), an ulp of u changes what its rounding leaves.
        let u = ((w - self.start) / self.angle).clamp(0.0, 1.0);
        let [s0, s1, s2, s3] = formula::eval::<D>(self.formulas, u);
        let [k0, k1, k2, k3] = self.scales;
        lift_to::<D>([self.base + k0 * s0, k1 * s1, k2 * s2, k3 * s3])
    }

    /// Π'' at the start and at the end of the segment.
    fn end_accelerations(&self) -> [f64; 2] {
        match self.law {
            None => [0.0, 0.0],
            Some(law) => {
                let scale = self.step / (self.angle * self.angle);
                let [a0, a1] = law.end_accelerations();
                [scale * a0, scale * a1]
            }
        }
    }
}

#[derive(Clone, Debug)]
struct Profile {
    pieces: Vec<Piece>,
    /// Where the pieces after the first start, for the fast path.
    starts: Breakpoints,
}

impl Profile {
    fn new(segments: &[Segment]) -> Result<Profile, ProfileError> {
        if segments.is_empty() {
            return Err(ProfileError::Empty);
        }
        let mut pieces = Vec::with_capacity(segments.len());
        let mut start = 0.0;
        let mut lift = 0.0_f64;
        let mut max_lift = 0.0_f64;
        for (index, segment) in segments.iter().enumerate() {
            let (angle, step, law) = match *segment {
                Segment::Dwell { angle } => (angle, 0.0, None),
                Segment::Rise { law, angle, lift } => {
                    if !lift.is_finite() {
                        return Err(ProfileError::NonFiniteLift { segment: index });
                    }
                    (angle, lift, Some(law))
                }
                Segment::Return { law, angle } => (angle, -lift, Some(law)),
            };
            if !angle.is_finite() {
                return Err(ProfileError::NonFiniteAngle { segment: index });
            }
            if angle <= 0.0 {
                return Err(ProfileError::NonPositiveAngle { segment: index });
            }
            let inv_angle = 1.0 / angle;
            pieces.push(Piece {
                start,
                end: start + angle,
                angle,
                base: lift,
                step,
                law,
                scales: [
                    step,
                    step * inv_angle,
                    step * inv_angle * inv_angle,
                    step * inv_angle * inv_angle * inv_angle,
                ],
                formulas: law.map_or(&[], formula::formulas),
            });
            start += angle;
            // A return lands on exactly 0 rather than on lift − lift's rounding.
            lift = if matches!(segment, Segment::Return { .. }) {
                0.0
            } else {
                lift + step
            };
            max_lift = max_lift.max(libm::fabs(lift));
        }
        if libm::fabs(start - TAU) > 1e-9 * TAU {
            return Err(ProfileError::AnglesDoNotCloseRevolution { total: start });
        }
        if libm::fabs(lift) > 1e-12 * max_lift {
            return Err(ProfileError::LiftDoesNotReturn { final_lift: lift });
        }
        // The first piece ending after an angle is the last starting at or before it: its ends
        // but the last are the pieces' starts but the first.
        let starts = pieces.iter().take(pieces.len().saturating_sub(1));
        let starts = starts.map(|piece| piece.end);
        let starts = Breakpoints::new(starts.collect());
        Ok(Profile { pieces, starts })
    }

    fn eval(&self, w: f64) -> Lift {
        match self
            .pieces
            .iter()
            .find(|piece| w < piece.end)
            .or(self.pieces.last())
        {
            Some(piece) => piece.eval(w),
            None => NAN_LIFT,
        }
    }

    /// As [`Profile::eval`] to the `D`-th derivative: the first piece ending after `w` (or the
    /// last) found in O(1).
    #[inline]
    fn eval_to<const D: usize>(&self, w: f64) -> Lift {
        self.pieces
            .get(self.starts.count_to(w))
            .map_or(NAN_LIFT, |piece| piece.eval_to::<D>(w))
    }

    fn max_lift(&self) -> f64 {
        self.pieces.iter().fold(0.0, |max, piece| {
            max.max(libm::fabs(piece.base))
                .max(libm::fabs(piece.base + piece.step))
        })
    }

    fn acceleration_jumps(&self) -> Vec<usize> {
        let n = self.pieces.len();
        let mut jumps = Vec::new();
        for (index, piece) in self.pieces.iter().enumerate() {
            let [first, last] = piece.end_accelerations();
            let previous = self.pieces[(index + n - 1) % n].end_accelerations()[1];
            let next = self.pieces[(index + 1) % n].end_accelerations()[0];
            let jumps_at = |own: f64, other: f64| {
                own != 0.0
                    && libm::fabs(own - other) > 1e-9 * libm::fabs(own).max(libm::fabs(other))
            };
            if jumps_at(first, previous) || jumps_at(last, next) {
                jumps.push(index);
            }
        }
        jumps
    }
}

/// Periodic cubic spline through uniformly spaced samples: C² everywhere, Π‴ piecewise constant.
#[derive(Clone, Debug)]
struct Spline {
    spacing: f64,
    /// Per interval k, the cubic a + b t + c t² + d t³ in t = φ − k·spacing.
    coefficients: Vec<[f64; 4]>,
}

impl Spline {
    fn new(samples: &[f64]) -> Result<Spline, ProfileError> {
        let n = samples.len();
        if n < 3 {
            return Err(ProfileError::TableTooShort { len: n });
        }
        if let Some(index) = samples.iter().position(|y| !y.is_finite()) {
            return Err(ProfileError::NonFiniteSample { index });
        }
        let h = TAU / n as f64;
        let sample = |k: usize| samples[k % n];
        // Second derivatives M_k from M_{k-1} + 4 M_k + M_{k+1} = 6/h² (y_{k-1} − 2 y_k + y_{k+1}),
        // a cyclic tridiagonal system.
        let rhs: Vec<f64> = (0..n)
            .map(|k| 6.0 / (h * h) * (sample(k + n - 1) - 2.0 * sample(k) + sample(k + 1)))
            .collect();
        let m = solve_cyclic_141(&rhs);
        let coefficients = (0..n)
            .map(|k| {
                let (y0, y1) = (sample(k), sample(k + 1));
                let (m0, m1) = (m[k], m[(k + 1) % n]);
                [
                    y0,
                    (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0,
                    0.5 * m0,
                    (m1 - m0) / (6.0 * h),
                ]
            })
            .collect();
        Ok(Spline {
            spacing: h,
            coefficients,
        })
    }

    /// Π and its first `D` derivatives at `w`.
    #[inline]
    fn eval<const D: usize>(&self, w: f64) -> Lift {
        let last = self.coefficients.len().saturating_sub(1);
        // `as usize` saturates, and the clamp keeps w = 2π (a rounding result) in the last interval.
        let k = (libm::floor(w / self.spacing) as usize).min(last);
        let Some(&[a, b, c, d]) = self.coefficients.get(k) else {
            return NAN_LIFT;
        };
        let t = w - k as f64 * self.spacing;
        lift_to::<D>([
            a + t * (b + t * (c + t * d)),
            b + t * (2.0 * c + t * 3.0 * d),
            2.0 * c + t * 6.0 * d,
            6.0 * d,
        ])
    }

    fn max_lift(&self) -> f64 {
        let h = self.spacing;
        self.coefficients
            .iter()
            .map(|&[a, b, c, d]| {
                let at = |t: f64| libm::fabs(a + t * (b + t * (c + t * d)));
                // Interior extrema are the roots of S' = b + 2c t + 3d t² inside [0, h].
                let mut max = at(0.0).max(at(h));
                for t in quadratic_roots(3.0 * d, 2.0 * c, b).into_iter().flatten() {
                    if (0.0..=h).contains(&t) {
                        max = max.max(at(t));
                    }
                }
                max
            })
            .fold(0.0, f64::max)
    }
}

/// Real roots of p t² + q t + r (either may be None).
fn quadratic_roots(p: f64, q: f64, r: f64) -> [Option<f64>; 2] {
    if p == 0.0 {
        return [(q != 0.0).then(|| -r / q), None];
    }
    let discriminant = q * q - 4.0 * p * r;
    if discriminant < 0.0 {
        return [None, None];
    }
    // The numerically stable pairing: never subtract nearly equal numbers.
    let s = -0.5 * (q + libm::copysign(libm::sqrt(discriminant), q));
    [Some(s / p), (s != 0.0).then(|| r / s)]
}

/// Solves the cyclic system with 4 on the diagonal and 1 on both off-diagonals and corners
/// (the periodic spline's), by the Sherman–Morrison correction of a tridiagonal solve.
fn solve_cyclic_141(rhs: &[f64]) -> Vec<f64> {
    let n = rhs.len();
    let gamma = -4.0;
    let mut diagonal = vec![4.0; n];
    diagonal[0] -= gamma;
    diagonal[n - 1] -= 1.0 / gamma;
    let x = solve_tridiagonal_1(&diagonal, rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = 1.0;
    let z = solve_tridiagonal_1(&diagonal, &u);
    let factor = (x[0] + x[n - 1] / gamma) / (1.0 + z[0] + z[n - 1] / gamma);
    x.iter().zip(&z).map(|(x, z)| x - factor * z).collect()
}

/// Thomas algorithm for a tridiagonal system with unit off-diagonals.
fn solve_tridiagonal_1(diagonal: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = rhs.len();
    let mut upper = vec![0.0; n];
    let mut x = vec![0.0; n];
    let mut previous_upper = 0.0;
    let mut previous_x = 0.0;
    for k in 0..n {
        let pivot = diagonal[k] - previous_upper;
        upper[k] = 1.0 / pivot;
        x[k] = (rhs[k] - previous_x) / pivot;
        previous_upper = upper[k];
        previous_x = x[k];
    }
    for k in (0..n - 1).rev() {
        x[k] -= upper[k] * x[k + 1];
    }
    x
}

#[derive(Clone, Debug)]
struct Fourier {
    a0: f64,
    /// (a_k, b_k) for k = 1, 2, …
    terms: Vec<(f64, f64)>,
}

impl Fourier {
    fn new(a0: f64, a: &[f64], b: &[f64]) -> Result<Fourier, ProfileError> {
        let all_finite =
            a0.is_finite() && a.iter().chain(b).all(|coefficient| coefficient.is_finite());
        if !all_finite {
            return Err(ProfileError::NonFiniteCoefficient);
        }
        let terms = (0..a.len().max(b.len()))
            .map(|k| {
                (
                    a.get(k).copied().unwrap_or(0.0),
                    b.get(k).copied().unwrap_or(0.0),
                )
            })
            .collect();
        Ok(Fourier { a0, terms })
    }

    /// Π and its first `D` derivatives at `w`, each harmonic's sine and cosine from `sincos`:
    /// libm's on the reference path.
    #[inline]
    fn eval<const D: usize>(&self, w: f64, sincos: impl Fn(f64) -> (f64, f64)) -> Lift {
        let mut lift = [self.a0, 0.0, 0.0, 0.0];
        for (index, &(a, b)) in self.terms.iter().enumerate() {
            let k = (index + 1) as f64;
            let (s, c) = sincos(k * w);
            let even = a * c + b * s;
            let odd = b * c - a * s;
            lift[0] += even;
            if D >= 1 {
                lift[1] += k * odd;
            }
            if D >= 2 {
                lift[2] -= k * k * even;
            }
            if D >= 3 {
                lift[3] -= k * k * k * odd;
            }
        }
        lift_to::<D>(lift)
    }

    /// The peak of |Π|: the best of a sampling fine enough to land in the peak's basin (16 points
    /// per period of the highest harmonic), polished by Newton steps on Π' = 0.
    fn max_lift(&self) -> f64 {
        let samples = 16 * self.terms.len().max(4);
        let spacing = TAU / samples as f64;
        let (best_angle, best) = (0..samples)
            .map(|k| {
                let angle = k as f64 * spacing;
                (angle, libm::fabs(self.eval::<0>(angle, libm::sincos).value))
            })
            .fold((0.0, 0.0), |best, candidate| {
                if candidate.1 > best.1 {
                    candidate
                } else {
                    best
                }
            });
        let mut angle = best_angle;
        for _ in 0..20 {
            let lift = self.eval::<2>(angle, libm::sincos);
            if lift.d2 == 0.0 {
                break;
            }
            let step = (lift.d1 / lift.d2).clamp(-spacing, spacing);
            angle -= step;
            if libm::fabs(step) <= 1e-14 {
                break;
            }
        }
        best.max(libm::fabs(self.eval::<0>(angle, libm::sincos).value))
    }
}

#[derive(Clone)]
enum Kind {
    Profile(Profile),
    Table(Spline),
    Points(QuinticSpline, FitReport),
    Fourier(Fourier),
    Linear(f64),
    User(Arc<dyn PositionFunction + Send + Sync>),
}

impl fmt::Debug for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Kind::Profile(profile) => f.debug_tuple("Profile").field(profile).finish(),
            Kind::Table(spline) => f.debug_tuple("Table").field(spline).finish(),
            Kind::Points(spline, report) => {
                f.debug_tuple("Points").field(spline).field(report).finish()
            }
            Kind::Fourier(fourier) => f.debug_tuple("Fourier").field(fourier).finish(),
            Kind::Linear(ratio) => f.debug_tuple("Linear").field(ratio).finish(),
            Kind::User(_) => f.write_str("User(..)"),
        }
    }
}

/// `x` reduced to [0, 2π], or None where it is not finite (which would make the reduction NaN
/// anyway, but a dwell would then hide it behind its constant lift). Within a turn of [0, 2π),
/// where a simulation's angles mostly are, the number of turns is known without dividing, and
/// the same as floor(x/2π) would give. The clamp catches x/2π rounding up to the next integer
/// (a tiny negative remainder) and, past 2⁵³, a reduction that has lost every digit.
#[inline]
fn reduce(x: f64) -> Option<f64> {
    // A cam's angle less its phase is mostly within (−2π, 2π). There no clamp is needed: x + 2π
    // rounds to at most 2π, and x − 2π is exact.
    if x >= 0.0 {
        if x < TAU {
            return Some(x);
        }
        if x < 2.0 * TAU {
            return Some(x - TAU);
        }
    } else if x >= -TAU {
        return Some(x + TAU);
    }
    x.is_finite()
        .then(|| (x - TAU * libm::floor(x / TAU)).clamp(0.0, TAU))
}

/// Samples for the peak of a user function, which is known only through its values.
const USER_PEAK_SAMPLES: usize = 4096;

/// A validated, ready-to-evaluate cam: position function plus phase. Evaluates Π(φ − phase).
#[derive(Clone, Debug)]
pub struct Cam {
    kind: Kind,
    phase: f64,
    max_lift: f64,
}

impl Cam {
    /// Validates and precomputes `law`. A non-finite `phase` is accepted here (every lift is then
    /// NaN); parameter validation rejects it before it gets this far.
    pub fn new(law: &PositionLaw, phase: f64) -> Result<Cam, ProfileError> {
        let (kind, max_lift) = match law {
            PositionLaw::Profile(segments) => {
                let profile = Profile::new(segments)?;
                let max = profile.max_lift();
                (Kind::Profile(profile), max)
            }
            PositionLaw::Table(samples) => {
                let spline = Spline::new(samples)?;
                let max = spline.max_lift();
                (Kind::Table(spline), max)
            }
            PositionLaw::Points(points) => {
                let (spline, report) = QuinticSpline::fit(points)?;
                let max = spline.max_lift();
                (Kind::Points(spline, report), max)
            }
            PositionLaw::Fourier { a0, a, b } => {
                let fourier = Fourier::new(*a0, a, b)?;
                let max = fourier.max_lift();
                (Kind::Fourier(fourier), max)
            }
            PositionLaw::Linear { ratio } => {
                if !ratio.is_finite() {
                    return Err(ProfileError::NonFiniteCoefficient);
                }
                (Kind::Linear(*ratio), libm::fabs(*ratio) * TAU)
            }
            PositionLaw::User(function) => {
                let max = (0..USER_PEAK_SAMPLES)
                    .map(|k| {
                        let angle = TAU * k as f64 / USER_PEAK_SAMPLES as f64;
                        libm::fabs(function.eval(angle).value)
                    })
                    .fold(0.0, f64::max);
                (Kind::User(Arc::clone(function)), max)
            }
        };
        Ok(Cam {
            kind,
            phase,
            max_lift,
        })
    }

    /// Π and its derivatives at cam-shaft angle `angle`, i.e. the law at `angle − phase`. User
    /// functions receive that angle as it is; the periodic laws reduce it to [0, 2π) first.
    #[inline]
    pub fn eval(&self, angle: f64) -> Lift {
        let x = angle - self.phase;
        match &self.kind {
            Kind::Profile(profile) => reduce(x).map_or(NAN_LIFT, |w| profile.eval(w)),
            Kind::Table(spline) => reduce(x).map_or(NAN_LIFT, |w| spline.eval::<3>(w)),
            Kind::Points(spline, _) => reduce(x).map_or(NAN_LIFT, |w| spline.eval(w)),
            Kind::Fourier(fourier) => {
                reduce(x).map_or(NAN_LIFT, |w| fourier.eval::<3>(w, libm::sincos))
            }
            Kind::Linear(ratio) if x.is_finite() => Lift {
                value: ratio * x,
                d1: *ratio,
                d2: 0.0,
                d3: 0.0,
            },
            Kind::Linear(_) => NAN_LIFT,
            Kind::User(function) => function.eval(x),
        }
    }

    /// Π and its derivatives up to `order` at cam-shaft angle `angle`, as [`Cam::eval`] gives
    /// them to about 1e-15 of each derivative's peak, but at the cost of what is asked: the
    /// fields above `order` are NaN. The compiled models' path.
    #[inline]
    pub fn eval_to(&self, angle: f64, order: Order) -> Lift {
        match order {
            Order::Velocity => self.fast::<1>(angle),
            Order::Acceleration => self.fast::<2>(angle),
            Order::Jerk => self.fast::<3>(angle),
        }
    }

    fn fast<const D: usize>(&self, angle: f64) -> Lift {
        let x = angle - self.phase;
        match &self.kind {
            Kind::Profile(profile) => reduce(x).map_or(NAN_LIFT, |w| profile.eval_to::<D>(w)),
            Kind::Table(spline) => reduce(x).map_or(NAN_LIFT, |w| spline.eval::<D>(w)),
            Kind::Points(spline, _) => reduce(x).map_or(NAN_LIFT, |w| spline.eval_to::<D>(w)),
            Kind::Fourier(fourier) => {
                reduce(x).map_or(NAN_LIFT, |w| fourier.eval::<D>(w, sincos::sincos))
            }
            Kind::Linear(_) | Kind::User(_) => {
                let lift = self.eval(angle);
                lift_to::<D>([lift.value, lift.d1, lift.d2, lift.d3])
            }
        }
    }

    /// The largest |lift| over a revolution (for normalizing perturbations); for Linear,
    /// |ratio|·2π. Exact for profiles, tables and lift points; for Fourier series and user functions, found by
    /// sampling (and Newton polishing for Fourier).
    pub fn max_lift(&self) -> f64 {
        self.max_lift
    }

    /// For a law fitted to measured lift points, its peaks of |Π′|, |Π″|, |Π‴| and how far it
    /// passes from the points; None for every other law.
    pub fn fit_report(&self) -> Option<&FitReport> {
        match &self.kind {
            Kind::Points(_, report) => Some(report),
            _ => None,
        }
    }

    /// Indices of profile segments whose law jumps in acceleration where it meets its neighbours
    /// (Harmonic next to anything with a different acceleration, e.g. a dwell); empty for
    /// non-profiles. Used to warn "infinite jerk".
    pub fn acceleration_jumps(&self) -> Vec<usize> {
        match &self.kind {
            Kind::Profile(profile) => profile.acceleration_jumps(),
            _ => Vec::new(),
        }
    }
}
