//! The standard laws as tables for the fast cam path: on each part of the unit interval, s(u) is
//! a polynomial plus one sinusoid, so that one loop evaluates any law to any derivative, and a
//! polynomial law never computes a sine. The formulas are those of docs/model.md, "Position
//! functions" (nbm-core's `Law::eval`, the reference path, which the tests compare to).

use core::f64::consts::{PI, TAU};

use super::sincos::sincos;
use super::Law;

/// The most coefficients of a law's polynomial (Poly4567 is of degree 7).
const TERMS: usize = 8;

/// One formula of a law: s(u) = Σ p[j] uʲ + a sin(ω u + θ) + b cos(ω u + θ), for u up to
/// `until`, with each derivative's polynomial and sinusoid worked out.
#[derive(Debug)]
pub(super) struct Formula {
    until: f64,
    /// Coefficients of dᵈs/duᵈ, lowest power first.
    polynomials: [[f64; TERMS]; 4],
    /// Whether the polynomial is at most quadratic, as every formula but the polynomial laws':
    /// their Horner schemes are then three terms long, unrolled.
    quadratic: bool,
    /// The sinusoid of dᵈs/duᵈ as coefficients of sin and cos of ω u + θ; None for no sinusoid.
    sinusoid: Option<Sinusoid>,
}

#[derive(Debug)]
struct Sinusoid {
    omega: f64,
    theta: f64,
    amplitudes: [[f64; 2]; 4],
}

impl Formula {
    const fn new(until: f64, p: [f64; TERMS], sinusoid: Option<[f64; 4]>) -> Formula {
        let mut polynomials = [p; 4];
        let mut d = 1;
        while d < 4 {
            let mut j = 0;
            while j + 1 < TERMS {
                polynomials[d][j] = (j + 1) as f64 * polynomials[d - 1][j + 1];
                j += 1;
            }
            polynomials[d][TERMS - 1] = 0.0;
            d += 1;
        }
        let sinusoid = match sinusoid {
            None => None,
            Some([a, b, omega, theta]) => {
                let (w2, w3) = (omega * omega, omega * omega * omega);
                Some(Sinusoid {
                    omega,
                    theta,
                    amplitudes: [
                        [a, b],
                        [-omega * b, omega * a],
                        [-w2 * a, -w2 * b],
                        [w3 * b, -w3 * a],
                    ],
                })
            }
        };
        let mut quadratic = true;
        let mut j = 3;
        while j < TERMS {
            quadratic &= p[j] == 0.0;
            j += 1;
        }
        Formula {
            until,
            polynomials,
            quadratic,
            sinusoid,
        }
    }

    /// s and its first `D` derivatives at u (higher entries 0).
    #[inline]
    fn eval<const D: usize>(&self, u: f64) -> [f64; 4] {
        let mut s = [0.0; 4];
        let trig = self.sinusoid.as_ref().map(|sinusoid| {
            let (sin, cos) = sincos(sinusoid.omega * u + sinusoid.theta);
            (sinusoid, sin, cos)
        });
        for (d, value) in s.iter_mut().enumerate().take(D + 1) {
            let coefficients = &self.polynomials[d];
            *value = if self.quadratic {
                horner::<3>(coefficients, u)
            } else {
                horner::<TERMS>(coefficients, u)
            };
            if let Some((sinusoid, sin, cos)) = trig {
                let [a, b] = sinusoid.amplitudes[d];
                *value += a * sin + b * cos;
            }
        }
        s
    }
}

/// Σ c[j] uʲ over the first `N` coefficients (the others are zero); leading zeros leave the
/// sum as it would be without them, to the bit.
#[inline]
fn horner<const N: usize>(c: &[f64; TERMS], u: f64) -> f64 {
    c[..N - 1]
        .iter()
        .rev()
        .fold(c[N - 1], |sum, &c| sum * u + c)
}

/// s(u) of the law of `formulas` and its first `D` derivatives (higher entries 0), u in [0, 1].
#[inline]
pub(super) fn eval<const D: usize>(formulas: &[Formula], u: f64) -> [f64; 4] {
    let formula = match formulas {
        [only] => Some(only),
        _ => formulas
            .iter()
            .find(|formula| u <= formula.until)
            .or(formulas.last()),
    };
    formula.map_or([f64::NAN; 4], |formula| formula.eval::<D>(u))
}

/// The formulas of `law`, in order of u.
pub(super) fn formulas(law: Law) -> &'static [Formula] {
    match law {
        Law::Cycloidal => &CYCLOIDAL,
        Law::Harmonic => &HARMONIC,
        Law::Poly345 => &POLY345,
        Law::Poly4567 => &POLY4567,
        Law::ModifiedSine => &MODIFIED_SINE,
        Law::ModifiedTrapezoid => &MODIFIED_TRAPEZOID,
    }
}

const fn poly<const N: usize>(p: [f64; N]) -> [f64; TERMS] {
    let mut all = [0.0; TERMS];
    let mut j = 0;
    while j < N {
        all[j] = p[j];
        j += 1;
    }
    all
}

/// u − sin(2πu)/2π.
static CYCLOIDAL: [Formula; 1] = [Formula::new(
    1.0,
    poly([0.0, 1.0]),
    Some([-1.0 / TAU, 0.0, TAU, 0.0]),
)];

/// (1 − cos πu)/2.
static HARMONIC: [Formula; 1] = [Formula::new(1.0, poly([0.5]), Some([0.0, -0.5, PI, 0.0]))];

static POLY345: [Formula; 1] = [Formula::new(
    1.0,
    poly([0.0, 0.0, 0.0, 10.0, -15.0, 6.0]),
    None,
)];

static POLY4567: [Formula; 1] = [Formula::new(
    1.0,
    poly([0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0]),
    None,
)];

/// 1/(4 + π), the modified sine's scale.
const MS: f64 = 1.0 / (4.0 + PI);

/// Quarter waves of period 1/2 at the ends, a wave of period 3/2 between them.
static MODIFIED_SINE: [Formula; 3] = [
    Formula::new(
        0.125,
        poly([0.0, MS * PI]),
        Some([-0.25 * MS, 0.0, 4.0 * PI, 0.0]),
    ),
    Formula::new(
        0.875,
        poly([2.0 * MS, MS * PI]),
        Some([-2.25 * MS, 0.0, 4.0 * PI / 3.0, PI / 3.0]),
    ),
    Formula::new(
        1.0,
        poly([4.0 * MS, MS * PI]),
        Some([-0.25 * MS, 0.0, 4.0 * PI, 0.0]),
    ),
];

/// 1/(2 + π), the modified trapezoid's scale.
const MT: f64 = 1.0 / (2.0 + PI);

/// Sine pieces of period 1/2 joined by constant accelerations.
static MODIFIED_TRAPEZOID: [Formula; 5] = [
    Formula::new(
        0.125,
        poly([0.0, 2.0 * MT]),
        Some([-MT / TAU, 0.0, 4.0 * PI, 0.0]),
    ),
    Formula::new(
        0.375,
        poly([
            MT * (PI * PI - 8.0) / (16.0 * PI),
            MT * (2.0 - PI),
            MT * 4.0 * PI,
        ]),
        None,
    ),
    Formula::new(
        0.625,
        poly([-0.5 * PI * MT, (2.0 + TAU) * MT]),
        Some([MT / TAU, 0.0, 4.0 * PI, 0.0]),
    ),
    Formula::new(
        0.875,
        poly([
            -MT * (33.0 * PI * PI - 8.0) / (16.0 * PI),
            MT * (2.0 + 7.0 * PI),
            -MT * 4.0 * PI,
        ]),
        None,
    ),
    Formula::new(
        1.0,
        poly([PI * MT, 2.0 * MT]),
        Some([-MT / TAU, 0.0, 4.0 * PI, 0.0]),
    ),
];
