//! The resonance curve of a sweep.

use std::path::Path;

use super::axis::{self, Axis, Zero};
use super::panel::{color, number, segments, Curve, Figure, Panel, RED};
use super::PlotError;
use crate::simulate::{BranchSummary, Extreme};
use crate::sweep::{Sweep, VariantResult};

/// The resonance curve of a sweep: the peak follower perturbation of each branch (in % of its
/// cam lift where every variant has one, else in µm) against the speed (rpm; for a parameter
/// sweep, against the parameter), and the smallest contact force of each branch (N) with the
/// zero line. The speeds at which followers first leave their cams
/// ([`Sweep::separation_speeds`]) are marked by dashed lines; failed variants are left out of the
/// curves and marked by red crosses along the bottom of the first chart.
pub fn resonance_figure<E>(sweep: &Sweep<E>, path: impl AsRef<Path>) -> Result<(), PlotError> {
    let speed = sweep.parameter == "rpm";
    let x_of = |rpm: f64, value: f64| if speed { rpm } else { value };
    let mut ok: Vec<(f64, &VariantResult)> = sweep
        .rows
        .iter()
        .filter_map(|row| {
            row.result
                .as_ref()
                .ok()
                .map(|r| (x_of(row.rpm, row.value), r))
        })
        .filter(|(x, _)| axis::plottable(*x))
        .collect();
    ok.sort_by(|a, b| a.0.total_cmp(&b.0));
    if sweep.rows.is_empty() {
        return Err(PlotError::NoData(String::from("the sweep has no rows")));
    }
    if ok.is_empty() {
        return Err(PlotError::NoData(String::from(
            "every variant of the sweep failed",
        )));
    }
    let failed: Vec<f64> = sweep
        .rows
        .iter()
        .filter(|row| row.result.is_err())
        .map(|row| x_of(row.rpm, row.value))
        .filter(|x| axis::plottable(*x))
        .collect();
    let branches = sweep.branches();
    let (peak_curves, force_curves, normalized) = curves(&ok, &branches);
    let xs: Vec<f64> = ok
        .iter()
        .map(|p| p.0)
        .chain(failed.iter().copied())
        .collect();
    let x_axis = {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Axis::nice(lo, hi, 8, 0.02)
    };
    let x_desc = if speed {
        String::from("motor speed (rpm)")
    } else {
        let rpm = sweep.rows.first().map_or(f64::NAN, |r| r.rpm);
        format!("{} (at {} rpm)", sweep.parameter, number(rpm))
    };
    let mut top = Panel::new(
        String::from("Peak dynamic perturbation of the followers"),
        String::from(if normalized {
            "peak |y|/h, |z|/h (% of the lift)"
        } else {
            "peak |y|, |z| (µm)"
        }),
        x_axis.clone(),
        peak_curves,
        Zero::Edge,
    )
    .x_desc(&x_desc);
    let mut bottom = Panel::new(
        String::from("Smallest contact force between cam and follower"),
        String::from("min contact force F (N)"),
        x_axis,
        force_curves,
        Zero::Within,
    )
    .zero_line("F = 0: the follower leaves the cam below")
    .x_desc(&x_desc);
    let separations = if speed {
        mark_separations(sweep, &branches, &mut top, &mut bottom)
    } else {
        Vec::new()
    };
    if !failed.is_empty() {
        let y = top.y.at(0.04);
        top.curves.push(Curve::markers(
            format!("failed variant ({})", failed.len()),
            RED,
            failed.iter().map(|&x| (x, y)).collect(),
        ));
    }
    let mut subtitle = format!("{} of {} variants ran", ok.len(), sweep.rows.len());
    if !failed.is_empty() {
        subtitle += &format!(", {} failed (red crosses)", failed.len());
    }
    if speed {
        subtitle += &if separations.is_empty() {
            String::from("; every follower keeps contact over the sweep")
        } else {
            format!("; followers leave their cams: {}", separations.join(", "))
        };
    }
    Figure {
        title: if speed {
            String::from("Resonance curve: peak perturbations and contact forces over the speed")
        } else {
            format!(
                "Sweep over {}: peak perturbations and contact forces",
                sweep.parameter
            )
        },
        subtitle,
        width: 1200,
        row_height: 420,
        rows: vec![vec![top], vec![bottom]],
    }
    .save(path.as_ref())
}

/// A variant's summary of branch `b`.
fn branch_summary(r: &VariantResult, b: usize) -> Option<BranchSummary> {
    r.summary.branches.iter().find(|s| s.branch == b).cloned()
}

/// Each branch's peak follower perturbation and smallest contact force over the variants (`ok`,
/// sorted by x), and whether the peaks are in proportion to the lift (when every variant has one).
fn curves(ok: &[(f64, &VariantResult)], branches: &[usize]) -> (Vec<Curve>, Vec<Curve>, bool) {
    let peaks: Vec<Option<Extreme>> = ok
        .iter()
        .flat_map(|(_, r)| {
            branches
                .iter()
                .map(|&b| branch_summary(r, b).and_then(|s| s.peak_follower))
        })
        .collect();
    let normalized = peaks.iter().flatten().next().is_some()
        && peaks
            .iter()
            .flatten()
            .all(|p| p.normalized.is_some_and(f64::is_finite));
    let mut peak_curves = Vec::new();
    let mut force_curves = Vec::new();
    let many = ok.len() <= 60;
    for (k, &b) in branches.iter().enumerate() {
        let peak = ok.iter().map(|&(x, r)| {
            let p = branch_summary(r, b).and_then(|s| s.peak_follower);
            let y = match p {
                Some(p) if normalized => p.normalized.map_or(f64::NAN, |n| 100.0 * n.abs()),
                Some(p) => 1e6 * p.value.abs(),
                None => f64::NAN,
            };
            (x, y)
        });
        let peak = segments(peak);
        if !peak.is_empty() {
            peak_curves.push(Curve::line(format!("branch {b}"), color(k), peak).with_points(many));
        }
        let force = segments(ok.iter().map(|&(x, r)| {
            let f = branch_summary(r, b).and_then(|s| s.min_contact_force);
            (x, f.map_or(f64::NAN, |f| f.value))
        }));
        if !force.is_empty() {
            force_curves
                .push(Curve::line(format!("branch {b}"), color(k), force).with_points(many));
        }
    }
    (peak_curves, force_curves, normalized)
}

/// Dashed lines at the speeds where followers first leave their cams; their descriptions.
fn mark_separations<E>(
    sweep: &Sweep<E>,
    branches: &[usize],
    top: &mut Panel,
    bottom: &mut Panel,
) -> Vec<String> {
    let mut separations = Vec::new();
    for (k, (b, at)) in sweep.separation_speeds().into_iter().enumerate() {
        let Some(at) = at.filter(|x| axis::plottable(*x)) else {
            continue;
        };
        let k = branches.iter().position(|&x| x == b).unwrap_or(k);
        let label = format!("branch {b} leaves the cam at ≈ {} rpm", number(at));
        top.vertical_line(at, String::new(), color(k));
        bottom.vertical_line(at, label, color(k));
        separations.push(format!("branch {b} at {} rpm", number(at)));
    }
    separations
}
