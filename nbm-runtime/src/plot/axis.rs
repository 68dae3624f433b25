//! One axis of a chart: its range, where its ticks go and how they read. Ranges come from the
//! data (finite values only, padded and rounded out to a tick), so that every chart has a sensible
//! range whatever it is given: no data, a single value, NaN.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

/// Values a chart can place: finite and far from overflowing the pixel arithmetic.
pub(crate) fn plottable(v: f64) -> bool {
    v.is_finite() && v.abs() < 1e100
}

/// How a linear axis treats 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Zero {
    /// The range is the data's.
    Free,
    /// The range holds 0 with room around it (a zero line to see).
    Within,
    /// The range starts (or ends) at 0 where the data is all on one side: magnitudes.
    Edge,
}

/// A linear axis with its own ticks: `major` carry labels and bold grid lines,
/// `minor` light grid lines.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Axis {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
    /// Decimals of a label; `None` for scientific notation.
    decimals: Option<usize>,
}

impl Axis {
    /// A linear axis over exactly `lo..hi` with ticks every `step` and grid lines every `minor`.
    pub(crate) fn fixed(lo: f64, hi: f64, step: f64, minor: f64) -> Axis {
        Axis {
            lo,
            hi,
            major: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor),
            decimals: Some(decimals(step)),
        }
    }

    /// The cam angle within a revolution: 0–360° with a tick every 30°.
    pub(crate) fn degrees() -> Axis {
        Axis::fixed(0.0, 360.0, 30.0, 10.0)
    }

    /// A linear axis holding every plottable value, padded a little and rounded out to about
    /// `ticks` nice ticks; `zero` says how it treats 0. Without values, about −1…1.
    pub(crate) fn linear(values: impl IntoIterator<Item = f64>, zero: Zero, ticks: usize) -> Axis {
        let Some((lo, hi)) = bounds(values) else {
            return Axis::nice(-1.0, 1.0, ticks, 0.03);
        };
        match zero {
            Zero::Free => Axis::nice(lo, hi, ticks, 0.03),
            Zero::Within => Axis::nice(lo.min(0.0), hi.max(0.0), ticks, 0.03),
            Zero::Edge => {
                let mut axis = Axis::nice(lo.min(0.0), hi.max(0.0), ticks, 0.03);
                if lo >= 0.0 && axis.lo < 0.0 {
                    axis.lo = 0.0;
                } else if hi <= 0.0 && axis.hi > 0.0 {
                    axis.hi = 0.0;
                }
                let (lo, hi) = (axis.lo, axis.hi);
                axis.major.retain(|&v| v >= lo && v <= hi);
                axis.minor.retain(|&v| v >= lo && v <= hi);
                axis
            }
        }
    }

    /// A linear axis around `lo..hi` (padded by `pad` of the span each side), rounded out to
    /// about `ticks` nice ticks.
    pub(crate) fn nice(lo: f64, hi: f64, ticks: usize, pad: f64) -> Axis {
        let magnitude = lo.abs().max(hi.abs());
        let (mut lo, mut hi) = (lo, hi);
        // A constant: a range around it, of a tenth of its size (or ±1 around 0).
        let least = (magnitude * 1e-9).max(f64::MIN_POSITIVE * 1e10);
        if hi - lo <= least {
            let half = if magnitude > 0.0 {
                magnitude * 0.1
            } else {
                1.0
            };
            lo -= half;
            hi += half;
        }
        let span = hi - lo;
        lo -= pad * span;
        hi += pad * span;
        let step = nice_step((hi - lo) / ticks.max(1) as f64);
        let lo = (lo / step).floor() * step;
        let hi = (hi / step).ceil() * step;
        let scientific = magnitude >= 1e6 || (magnitude > 0.0 && magnitude < 1e-4);
        Axis {
            lo,
            hi,
            major: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor_step(step)),
            decimals: (!scientific).then(|| decimals(step)),
        }
    }

    pub(crate) fn lo(&self) -> f64 {
        self.lo
    }

    pub(crate) fn hi(&self) -> f64 {
        self.hi
    }

    /// Where `v` falls along the axis, 0 at `lo` and 1 at `hi`.
    pub(crate) fn fraction(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }

    /// `lo + f (hi − lo)` along the axis.
    pub(crate) fn at(&self, f: f64) -> f64 {
        self.lo + f * (self.hi - self.lo)
    }

    /// The same axis with every value multiplied by `scale` (> 0): a second scale of the same
    /// quantity (e.g. deflection in % of the lift next to µm), with ticks of its own.
    pub(crate) fn scaled(&self, scale: f64, ticks: usize) -> Axis {
        let mut axis = Axis::nice(self.lo * scale, self.hi * scale, ticks, 0.0);
        // Keep the exact range, so that both scales read the same curve.
        axis.lo = self.lo * scale;
        axis.hi = self.hi * scale;
        axis.major
            .retain(|&v| v >= axis.lo - 1e-9 * (axis.hi - axis.lo));
        axis.major
            .retain(|&v| v <= axis.hi + 1e-9 * (axis.hi - axis.lo));
        axis.minor.clear();
        axis
    }

    /// A tick's label.
    pub(crate) fn label(&self, v: f64) -> String {
        let step = match self.major.as_slice() {
            [a, b, ..] => b - a,
            _ => self.hi - self.lo,
        };
        // No "-0".
        let v = if v.abs() < 1e-9 * step.abs() { 0.0 } else { v };
        match self.decimals {
            Some(d) => format!("{v:.d$}"),
            None => format!("{v:.2e}"),
        }
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let f = self.fraction(*value);
        let f = if f.is_finite() { f } else { 0.0 };
        let pixel = limit.0 as f64 + f * (limit.1 - limit.0) as f64;
        // `as` saturates: a value far off the axis lands on the edge of the canvas, not in
        // an overflow.
        pixel.round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        format!("{value}")
    }

    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

/// The smallest and largest plottable values.
fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|&v| plottable(v))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// 1, 2, 2.5 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let raw = if raw > 0.0 && raw.is_finite() {
        raw
    } else {
        1.0
    };
    let magnitude = 10f64.powf(raw.log10().floor());
    let norm = raw / magnitude;
    let factor = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|&f| f >= norm * (1.0 - 1e-9))
        .unwrap_or(10.0);
    factor * magnitude
}

/// The light grid under ticks of `step`.
fn minor_step(step: f64) -> f64 {
    let magnitude = 10f64.powf(step.log10().floor());
    if ((step / magnitude) - 2.0).abs() < 1e-9 {
        step / 4.0
    } else {
        step / 5.0
    }
}

/// The decimals that write multiples of `step` exactly.
fn decimals(step: f64) -> usize {
    (0..=12)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0)
        })
        .unwrap_or(12)
}

/// The multiples of `step` in `lo..=hi` (at most a few thousand).
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && plottable(lo) && plottable(hi) && hi >= lo) || (hi - lo) / step > 5000.0 {
        return Vec::new();
    }
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_nice_and_hold_the_data() {
        let axis = Axis::linear([0.3, 9.7], Zero::Free, 6);
        assert!(axis.lo() <= 0.3 && axis.hi() >= 9.7);
        assert_eq!(axis.label(axis.major[1]), "2");
        let axis = Axis::linear([f64::NAN, 5.0], Zero::Free, 6);
        assert!(axis.lo() < 5.0 && axis.hi() > 5.0, "{axis:?}");
        let axis = Axis::linear([], Zero::Within, 6);
        assert!(
            axis.lo() <= -1.0 && axis.hi() >= 1.0 && axis.hi() <= 2.0,
            "{axis:?}"
        );
        let axis = Axis::linear([120.0, 130.0], Zero::Within, 6);
        assert!(axis.lo() < 0.0);
        let axis = Axis::linear([120.0, 130.0], Zero::Edge, 6);
        assert_eq!(axis.lo(), 0.0);
        assert!(axis.hi() >= 130.0);
        assert_eq!(axis.label(-0.0), "0");
    }

    #[test]
    fn extreme_values_give_usable_axes() {
        for values in [
            [1e-300, 2e-300],
            [1e99, -1e99],
            [5.0, 5.0],
            [0.0, 0.0],
            [-1e-12, 1e-12],
            [1e6, 1e6 + 1e-3],
            [f64::INFINITY, f64::NAN],
        ] {
            for zero in [Zero::Free, Zero::Within, Zero::Edge] {
                let axis = Axis::linear(values, zero, 5);
                assert!(axis.lo() < axis.hi(), "{values:?}: {axis:?}");
                assert!(!axis.major.is_empty(), "{values:?}: {axis:?}");
                for &v in &axis.major {
                    assert!(!axis.label(v).is_empty());
                }
            }
        }
    }
}
