//! sin and cos together for the fast cam path: the arguments of the cam laws lie within a few
//! turns, where one Cody–Waite reduction by π/2 is exact enough, and libm's general reduction
//! (the branches for huge arguments, NaN and infinities) is dead weight.
//!
//! The reduction and the two kernels are fdlibm's (the ones the `libm` crate uses, so with and
//! without std), less the remainder's tail: the results equal `libm::sincos` to within an ulp
//! or two, which the tests below check against 1e-15 relative. Arguments beyond the reduction's range go to `libm::sincos`.

use core::f64::consts::FRAC_2_PI;

/// 1.5·2⁵²: adding it rounds a double below 2⁵¹ to an integer (round to nearest).
const TO_INT: f64 = 1.5 / f64::EPSILON;
/// π/2 in three pieces of 33 bits and their tails, for the one to three rounds of the reduction.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_1T: f64 = 6.077_100_506_506_192e-11;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;
const PIO2_3T: f64 = 8.478_427_660_368_9e-32;

/// Below 2¹⁹·π/2 the quadrant fits 19 bits, so quadrant × PIO2_1 (33 bits) is exact.
const REDUCTION_LIMIT: f64 = 823_549.6;

/// The minimax polynomials of sin and cos on [−π/4, π/4].
const S: [f64; 6] = [
    -1.666_666_666_666_663_2e-1,
    8.333_333_333_322_49e-3,
    -1.984_126_982_985_795e-4,
    2.755_731_370_707_006_8e-6,
    -2.505_076_025_340_686_3e-8,
    1.589_690_995_211_55e-10,
];
const C: [f64; 6] = [
    4.166_666_666_666_66e-2,
    -1.388_888_888_887_411e-3,
    2.480_158_728_947_673e-5,
    -2.755_731_435_139_066_3e-7,
    2.087_572_321_298_175e-9,
    -1.135_964_755_778_819_5e-11,
];

/// (sin x, cos x).
#[inline]
pub(super) fn sincos(x: f64) -> (f64, f64) {
    // NaN fails the comparison too.
    let in_range = libm::fabs(x) < REDUCTION_LIMIT;
    if !in_range {
        return libm::sincos(x);
    }
    let (quadrant, y) = reduce(x);
    let (s, c) = (sin_kernel(y), cos_kernel(y));
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x − n·π/2 rounded, with n the nearest integer to x/(π/2), for |x| below the limit; n's last
/// two bits, the quadrant, as the last bits of n + 1.5·2⁵². fdlibm also keeps the remainder's
/// rounding error for the kernels; leaving it out moves the result by an ulp at most.
#[inline]
fn reduce(x: f64) -> (u64, f64) {
    let exponent = |v: f64| (v.to_bits() >> 52) as i32 & 0x7ff;
    let shifted = x * FRAC_2_PI + TO_INT;
    let n = shifted - TO_INT;
    let mut r = x - n * PIO2_1;
    let mut w = n * PIO2_1T;
    let mut y0 = r - w;
    // More rounds only where x is so close to a multiple of π/2 that the first lost digits.
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        let t = r;
        w = n * PIO2_2;
        r = t - w;
        w = n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = n * PIO2_3;
            r = t - w;
            w = n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    (shifted.to_bits(), y0)
}

/// sin x for |x| ≤ π/4.
#[inline]
fn sin_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    x + z * x * (S[0] + z * r)
}

/// cos x for |x| ≤ π/4: 1 − z/2 and what its rounding lost, added back apart.
#[inline]
fn cos_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, TAU};
    use rand::{Rng, SeedableRng};

    /// Whether `fast` is within 1e-15 of `reference`, relative.
    fn close(fast: f64, reference: f64) -> bool {
        libm::fabs(fast - reference) <= 1e-15 * libm::fabs(reference)
    }

    fn check(x: f64) {
        let (s, c) = sincos(x);
        let (ls, lc) = libm::sincos(x);
        assert!(close(s, ls), "sin({x:e}) = {s:e}, libm {ls:e}");
        assert!(close(c, lc), "cos({x:e}) = {c:e}, libm {lc:e}");
    }

    #[test]
    fn equals_libm_over_the_cam_laws_arguments() {
        // The laws' arguments lie in [0, 4π]; Fourier series reach k·2π for harmonic k.
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        for _ in 0..1_000_000 {
            check(rng.gen_range(-2.0 * TAU..4.0 * TAU));
        }
        for _ in 0..100_000 {
            check(rng.gen_range(-1e5..1e5));
        }
    }

    #[test]
    fn equals_libm_next_to_multiples_of_half_pi() {
        // Where sin or cos crosses zero, the relative error is the reduction's alone.
        for k in -64..=64 {
            let centre = k as f64 * FRAC_PI_2;
            let mut x = centre;
            let mut below = centre;
            for _ in 0..64 {
                check(x);
                check(below);
                x = libm::nextafter(x, f64::INFINITY);
                below = libm::nextafter(below, f64::NEG_INFINITY);
            }
        }
    }

    #[test]
    fn equals_libm_at_tiny_and_special_arguments() {
        for x in [0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e-9, 3e-8] {
            check(x);
        }
        for x in [REDUCTION_LIMIT, 1e7, 1e300] {
            assert_eq!(sincos(x), libm::sincos(x));
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sincos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}
