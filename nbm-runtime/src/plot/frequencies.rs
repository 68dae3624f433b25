//! Natural frequencies over the frozen cam angle.

use std::path::Path;

use super::axis::{plottable, Axis, Zero};
use super::panel::{color, number, Curve, Figure, Panel};
use super::PlotError;
use crate::analysis::{track_modes, Modes};
use crate::simulate::degrees_in_revolution;

/// Below this MAC with its shape at the angle before, a mode may have been taken for another
/// (near-degenerate modes mix their shapes): its line breaks there rather than join the two.
const SURE_MAC: f64 = 0.8;
/// Panels a row, and the height of a row (px).
const COLUMNS: usize = 2;
const ROW_HEIGHT: u32 = 330;

/// The lowest `count` oscillatory natural frequencies (Hz) against the frozen cam angle (°), as
/// [`modes_over_revolution`](crate::analysis::modes_over_revolution) gives them. Each mode is
/// followed over the angles by its shape ([`track_modes`]: the best MAC between neighbouring
/// angles), not ranked by frequency, so that it keeps its colour where its frequency crosses
/// another's; each has a panel of its own whose range is its own variation, with its mean and
/// its spread (half the range, in % of the mean) in the caption. Its line breaks where the MAC
/// with the shape at the angle before is below 0.8, where it may have been taken for another
/// mode; the subtitle gives the lowest MAC between neighbouring angles, which says how sure the
/// tracking is.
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
    let mut data: Vec<(f64, &Modes)> = data
        .iter()
        .map(|(angle, modes)| (degrees_in_revolution(*angle), modes))
        .filter(|(x, _)| x.is_finite())
        .collect();
    if data.is_empty() {
        return Err(PlotError::NoData(String::from("no cam angles")));
    }
    data.sort_by(|a, b| a.0.total_cmp(&b.0));
    let tracks = track_modes(data.iter().map(|(_, modes)| *modes), count);
    if tracks.is_empty() {
        return Err(PlotError::NoData(String::from(
            "no oscillatory modes at the first cam angle",
        )));
    }
    let panels: Vec<Panel> = tracks
        .iter()
        .enumerate()
        .map(|(k, track)| {
            let points: Vec<(f64, f64)> = data
                .iter()
                .zip(&track.modes)
                .map(|((x, modes), index)| {
                    let f = index
                        .and_then(|i| modes.oscillatory().nth(i))
                        .map_or(f64::NAN, |m| m.frequency_hz);
                    (*x, f)
                })
                .collect();
            let finite: Vec<f64> = points
                .iter()
                .map(|p| p.1)
                .filter(|f| f.is_finite())
                .collect();
            let (lo, hi) = finite
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
                    (lo.min(f), hi.max(f))
                });
            let mean = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
            let caption = if finite.is_empty() {
                format!("Mode {}", k + 1)
            } else {
                format!(
                    "Mode {}: {} … {} Hz, mean {} Hz, ±{:.2} %",
                    k + 1,
                    number(lo),
                    number(hi),
                    number(mean),
                    50.0 * (hi - lo) / mean
                )
            };
            let runs = sure_runs(&points, &track.mac);
            let curve = Curve::line(String::new(), color(k), runs).with_points(points.len() <= 90);
            Panel::new(
                caption,
                String::from("frequency (Hz)"),
                Axis::degrees(),
                vec![curve],
                Zero::Free,
            )
            .x_desc("frozen cam angle φ0 (°)")
        })
        .collect();
    let found = panels.len();
    let mut panels = panels.into_iter().peekable();
    let mut rows = Vec::new();
    while panels.peek().is_some() {
        rows.push(panels.by_ref().take(COLUMNS).collect());
    }
    let total = data
        .iter()
        .map(|(_, m)| m.oscillatory().count())
        .max()
        .unwrap_or(0);
    let lowest_mac = tracks
        .iter()
        .flat_map(|t| t.mac.iter().copied())
        .filter(|m| m.is_finite())
        .fold(1.0_f64, f64::min);
    Figure {
        title: String::from("Natural frequencies over the cam angle"),
        subtitle: format!(
            "the lowest {found} of {total} oscillatory modes at {} frozen cam angles, each \
             followed by its shape; lowest MAC between neighbouring angles {lowest_mac:.3} \
             (lines break below {SURE_MAC})",
            data.len()
        ),
        row_height: ROW_HEIGHT,
        rows,
    }
    .save(path.as_ref())
}

/// A mode's points as the runs drawn joined: each breaks at a missing frequency, and where the
/// shape's MAC with the one before falls below [`SURE_MAC`].
fn sure_runs(points: &[(f64, f64)], mac: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for (&(x, f), &mac) in points.iter().zip(mac) {
        let shown = plottable(x) && plottable(f);
        // NaN (no shape before) breaks the line too.
        let sure = mac >= SURE_MAC;
        if (!shown || !sure) && !run.is_empty() {
            runs.push(core::mem::take(&mut run));
        }
        if shown {
            run.push((x, f));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}
