//! The standard cam laws, by name: each a unit rise over a unit interval (docs/model.md,
//! "Position functions").

use core::f64::consts::{PI, TAU};

/// The standard cam laws, normalized to a unit rise over a unit interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    Cycloidal,
    Harmonic,
    Poly345,
    Poly4567,
    ModifiedSine,
    ModifiedTrapezoid,
}

impl Law {
    pub const ALL: [Law; 6] = [
        Law::Cycloidal,
        Law::Harmonic,
        Law::Poly345,
        Law::Poly4567,
        Law::ModifiedSine,
        Law::ModifiedTrapezoid,
    ];

    /// The name used in descriptors.
    pub fn as_str(self) -> &'static str {
        match self {
            Law::Cycloidal => "cycloidal",
            Law::Harmonic => "harmonic",
            Law::Poly345 => "poly345",
            Law::Poly4567 => "poly4567",
            Law::ModifiedSine => "modified_sine",
            Law::ModifiedTrapezoid => "modified_trapezoid",
        }
    }

    /// s(u)/h and its derivatives d/du, d²/du², d³/du³ for u in \[0, 1\] (normalized: h = 1).
    /// The formulas of docs/model.md, "Position functions".
    pub fn eval(self, u: f64) -> [f64; 4] {
        match self {
            Law::Cycloidal => {
                let (s, c) = libm::sincos(TAU * u);
                [u - s / TAU, 1.0 - c, TAU * s, TAU * TAU * c]
            }
            Law::Harmonic => {
                let (s, c) = libm::sincos(PI * u);
                [
                    0.5 * (1.0 - c),
                    0.5 * PI * s,
                    0.5 * PI * PI * c,
                    -0.5 * PI * PI * PI * s,
                ]
            }
            Law::Poly345 => {
                let u2 = u * u;
                [
                    u2 * u * (10.0 + u * (-15.0 + 6.0 * u)),
                    u2 * (30.0 + u * (-60.0 + 30.0 * u)),
                    u * (60.0 + u * (-180.0 + 120.0 * u)),
                    60.0 + u * (-360.0 + 360.0 * u),
                ]
            }
            Law::Poly4567 => {
                let u2 = u * u;
                [
                    u2 * u2 * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u))),
                    u2 * u * (140.0 + u * (-420.0 + u * (420.0 - 140.0 * u))),
                    u2 * (420.0 + u * (-1680.0 + u * (2100.0 - 840.0 * u))),
                    u * (840.0 + u * (-5040.0 + u * (8400.0 - 4200.0 * u))),
                ]
            }
            Law::ModifiedSine => modified_sine(u),
            Law::ModifiedTrapezoid => modified_trapezoid(u),
        }
    }

    /// Whether s'' is zero at both ends (false only for Harmonic), i.e. the law joins a dwell
    /// without an acceleration jump.
    pub fn joins_dwell_smoothly(self) -> bool {
        !matches!(self, Law::Harmonic)
    }

    /// s''(0) and s''(1), exactly: evaluating the formulas would leave rounding residues (e.g.
    /// 2π·sin 2π ≠ 0) that a jump test could not tell from a real jump.
    pub fn end_accelerations(self) -> [f64; 2] {
        if self.joins_dwell_smoothly() {
            [0.0, 0.0]
        } else {
            [0.5 * PI * PI, -0.5 * PI * PI]
        }
    }
}

fn modified_sine(u: f64) -> [f64; 4] {
    let k = 1.0 / (4.0 + PI);
    // The outer pieces are quarter waves of period 1/2; the middle one a wave of period 3/2.
    let outer = |offset: f64| {
        let (s, c) = libm::sincos(4.0 * PI * u);
        [
            k * (offset + PI * u - 0.25 * s),
            k * PI * (1.0 - c),
            k * 4.0 * PI * PI * s,
            k * 16.0 * PI * PI * PI * c,
        ]
    };
    if u <= 0.125 {
        outer(0.0)
    } else if u <= 0.875 {
        let (s, c) = libm::sincos(4.0 * PI * u / 3.0 + PI / 3.0);
        [
            k * (2.0 + PI * u - 2.25 * s),
            k * PI * (1.0 - 3.0 * c),
            k * 4.0 * PI * PI * s,
            k * 16.0 * PI * PI * PI / 3.0 * c,
        ]
    } else {
        outer(4.0)
    }
}

fn modified_trapezoid(u: f64) -> [f64; 4] {
    let k = 1.0 / (2.0 + PI);
    let (s, c) = libm::sincos(4.0 * PI * u);
    if u <= 0.125 {
        [
            k * (2.0 * u - s / TAU),
            k * 2.0 * (1.0 - c),
            k * 8.0 * PI * s,
            k * 32.0 * PI * PI * c,
        ]
    } else if u <= 0.375 {
        [
            k * (4.0 * PI * u * u + (2.0 - PI) * u + (PI * PI - 8.0) / (16.0 * PI)),
            k * (8.0 * PI * u + 2.0 - PI),
            k * 8.0 * PI,
            0.0,
        ]
    } else if u <= 0.625 {
        [
            k * ((2.0 + TAU) * u + s / TAU - 0.5 * PI),
            k * (2.0 + TAU + 2.0 * c),
            -k * 8.0 * PI * s,
            -k * 32.0 * PI * PI * c,
        ]
    } else if u <= 0.875 {
        [
            k * (-4.0 * PI * u * u + (2.0 + 7.0 * PI) * u - (33.0 * PI * PI - 8.0) / (16.0 * PI)),
            k * (-8.0 * PI * u + 2.0 + 7.0 * PI),
            -k * 8.0 * PI,
            0.0,
        ]
    } else {
        [
            k * (2.0 * u - s / TAU + PI),
            k * 2.0 * (1.0 - c),
            k * 8.0 * PI * s,
            k * 32.0 * PI * PI * c,
        ]
    }
}
