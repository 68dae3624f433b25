//! Natural frequencies over the frozen cam angle.

use std::path::Path;

use super::axis::{self, Axis, Zero};
use super::panel::{color, number, segments, Curve, Figure, Panel};
use super::PlotError;
use crate::analysis::Modes;
use crate::simulate::degrees_in_revolution;

/// The lowest `count` oscillatory natural frequencies (Hz) against the frozen cam angle (°), one
/// line per rank (the lowest frequency at each angle, the second lowest, …), as
/// [`modes_over_revolution`](crate::analysis::modes_over_revolution) gives them. The frequency
/// axis is logarithmic where the frequencies span more than a factor of 20.
pub fn frequencies_figure(
    data: &[(f64, Modes)],
    count: usize,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    if count == 0 {
        return Err(PlotError::InvalidInput(String::from(
            "the number of modes to plot must be positive",
        )));
    }
    if data.is_empty() {
        return Err(PlotError::NoData(String::from("no cam angles")));
    }
    let mut points: Vec<(f64, Vec<f64>)> = data
        .iter()
        .map(|(angle, modes)| {
            let frequencies = modes
                .oscillatory()
                .map(|m| m.frequency_hz)
                .take(count)
                .collect();
            (degrees_in_revolution(*angle), frequencies)
        })
        .filter(|(x, _)| x.is_finite())
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let found = points.iter().map(|(_, f)| f.len()).max().unwrap_or(0);
    if found == 0 {
        return Err(PlotError::NoData(String::from(
            "no oscillatory modes at any cam angle",
        )));
    }
    let values = || {
        points
            .iter()
            .flat_map(|(_, f)| f.iter().copied())
            .filter(|&f| axis::plottable(f) && f > 0.0)
    };
    let (lo, hi) = values().fold((f64::INFINITY, 0.0_f64), |(lo, hi), f| {
        (lo.min(f), hi.max(f))
    });
    let log = hi > 0.0 && lo.is_finite() && hi / lo > 20.0;
    let curves: Vec<Curve> = (0..found)
        .map(|k| {
            let series = points
                .iter()
                .map(|(x, f)| (*x, f.get(k).copied().unwrap_or(f64::NAN)))
                .map(|(x, f)| (x, if log && f <= 0.0 { f64::NAN } else { f }));
            let segments = segments(series);
            let range = segments
                .iter()
                .flatten()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.1), hi.max(p.1))
                });
            let label = if range.0 <= range.1 {
                format!(
                    "mode {}: {} … {} Hz",
                    k + 1,
                    number(range.0),
                    number(range.1)
                )
            } else {
                format!("mode {}", k + 1)
            };
            Curve::line(label, color(k), segments).with_points(points.len() <= 90)
        })
        .collect();
    let mut panel = Panel::new(
        String::from("Natural frequencies of the system linearized at frozen cam angles"),
        String::from("natural frequency (Hz)"),
        Axis::degrees(),
        curves,
        Zero::Free,
    )
    .x_desc("frozen cam angle φ0 (°)");
    if log {
        panel.y = Axis::logarithmic(values());
    }
    let total = data
        .iter()
        .map(|(_, m)| m.oscillatory().count())
        .max()
        .unwrap_or(0);
    Figure {
        title: String::from("Natural frequencies over the cam angle"),
        subtitle: format!(
            "the lowest {found} of {total} oscillatory modes at {} cam angles, ranked by frequency{}",
            points.len(),
            if log { "; logarithmic scale" } else { "" }
        ),
        row_height: 700,
        rows: vec![vec![panel]],
    }
    .save(path.as_ref())
}
