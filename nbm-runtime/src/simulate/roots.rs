//! Locating where a function of time changes sign within one step, on the dense output.

/// The Illinois variant of regula falsi: superlinear, and never leaves the bracket.
///
/// `f(t_lo) = f_lo` and `f(t_hi) = f_hi` must differ in sign (or one be zero). Returns the time
/// of the sign change to within a few ulps of `t`, or `None` if `f` cannot be evaluated inside
/// the bracket.
pub(crate) fn sign_change(
    mut f: impl FnMut(f64) -> Option<f64>,
    (mut t_lo, mut f_lo): (f64, f64),
    (mut t_hi, mut f_hi): (f64, f64),
) -> Option<f64> {
    const MAX_ITERATIONS: usize = 200;
    if f_lo == 0.0 {
        return Some(t_lo);
    }
    if f_hi == 0.0 {
        return Some(t_hi);
    }
    // Which end was kept last time: keeping the same end twice halves its value (Illinois).
    let mut kept = 0i8;
    for _ in 0..MAX_ITERATIONS {
        let width = t_hi - t_lo;
        if width <= 4.0 * f64::EPSILON * libm::fabs(t_lo).max(libm::fabs(t_hi)) {
            break;
        }
        let mut t = t_hi - f_hi * width / (f_hi - f_lo);
        if !(t > t_lo && t < t_hi) {
            t = t_lo + 0.5 * width;
        }
        let value = f(t)?;
        if value == 0.0 {
            return Some(t);
        }
        if (value < 0.0) == (f_lo < 0.0) {
            t_lo = t;
            f_lo = value;
            if kept == 1 {
                f_hi *= 0.5;
            }
            kept = 1;
        } else {
            t_hi = t;
            f_hi = value;
            if kept == -1 {
                f_lo *= 0.5;
            }
            kept = -1;
        }
    }
    Some(if libm::fabs(f_lo) <= libm::fabs(f_hi) {
        t_lo
    } else {
        t_hi
    })
}
