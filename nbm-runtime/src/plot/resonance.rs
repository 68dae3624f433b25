//! The resonance curve of a sweep.

use std::path::Path;

use super::axis::{self, Axis, Zero};
use super::panel::{color, number, segments, Curve, Figure, Panel, GREY, RED};
use super::{PlotError, HELD_ON_CAM};
use crate::simulate::{BranchSummary, Extreme, Finish};
use crate::sweep::{Sweep, SweepRow, VariantResult};

/// The resonance curve of a sweep: the peak follower perturbation of each branch (in % of its
/// cam lift where every variant has one, else in µm) against the speed (rpm; for a parameter
/// sweep, against the parameter), and the smallest contact force of each branch (N) with the
/// zero line. The speeds at which followers first leave their cams
/// ([`Sweep::separation_speeds`]) are marked by dashed lines; failed variants are left out of the
/// curves and marked by red crosses along the bottom of the first chart. Variants held on their
/// cams past a loss of contact ([`VariantResult::held_on_cam`]: bilateral contact laws) are
/// drawn grey and dashed, with a legend saying they are not the mechanism's motion; with a law
/// that lets the follower lift off they are real results, drawn as the others. The subtitle says
/// whether the variants ran to their steady state, or for a set number of revolutions from the
/// rigid rotation (the peaks may then still be the transient of the start), or reached none.
pub fn resonance_figure<E>(sweep: &Sweep<E>, path: impl AsRef<Path>) -> Result<(), PlotError> {
    let speed = sweep.parameter == "rpm";
    let mut ok: Vec<(f64, &VariantResult)> = sweep
        .rows
        .iter()
        .filter_map(|row| row.result.as_ref().ok().map(|r| (sweep_x(sweep, row), r)))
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
        .map(|row| sweep_x(sweep, row))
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
    let x_desc = sweep_x_desc(sweep);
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
    subtitle += &duration_note(&ok);
    if !failed.is_empty() {
        subtitle += &format!(", {} failed (red crosses)", failed.len());
    }
    if ok.iter().any(|(_, r)| r.held_on_cam()) {
        subtitle += "; grey dashed: held on the cam past the loss of contact";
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
        row_height: 500,
        rows: vec![vec![top], vec![bottom]],
    }
    .save(path.as_ref())
}

/// Whether the variants' peaks are those of a steady state, for the subtitle: runs of a set
/// number of revolutions from the rigid rotation, or that reached no steady state, may still
/// show the transient of the start, whose peaks can differ from the steady ones by tens of per
/// cent.
fn duration_note(ok: &[(f64, &VariantResult)]) -> String {
    let of = ok.len();
    let mut completed = Vec::new();
    let mut unsettled = Vec::new();
    for (_, result) in ok {
        match result.finish {
            Finish::Completed { revolutions } => completed.push(revolutions),
            Finish::NotSteady { revolutions, .. } => unsettled.push(revolutions as f64),
            Finish::Steady { .. } | Finish::Stopped { .. } => {}
        }
    }
    let span = |revolutions: &[f64]| {
        let lo = revolutions.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = revolutions
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        if hi - lo < 1e-9 {
            format!("{lo}")
        } else {
            format!("{lo}–{hi}")
        }
    };
    let mut notes = Vec::new();
    if !completed.is_empty() {
        notes.push(format!(
            "not a steady state: {} of {of} ran {} revolutions from the rigid rotation, and their \
             peaks may still be the transient of the start",
            completed.len(),
            span(&completed)
        ));
    }
    if !unsettled.is_empty() {
        notes.push(format!(
            "{} of {of} reached no steady state in {} revolutions",
            unsettled.len(),
            span(&unsettled)
        ));
    }
    if notes.is_empty() {
        String::from(", each to its steady state")
    } else {
        format!("; {}", notes.join("; "))
    }
}

/// Where a row of a sweep goes along the x axis: its speed (rpm), or for a parameter sweep its
/// value.
pub(crate) fn sweep_x<E>(sweep: &Sweep<E>, row: &SweepRow<E>) -> f64 {
    if sweep.parameter == "rpm" {
        row.rpm
    } else {
        row.value
    }
}

/// The name of the x axis of [`sweep_x`].
pub(crate) fn sweep_x_desc<E>(sweep: &Sweep<E>) -> String {
    if sweep.parameter == "rpm" {
        String::from("motor speed (rpm)")
    } else {
        let rpm = sweep.rows.first().map_or(f64::NAN, |r| r.rpm);
        format!("{} (at {} rpm)", sweep.parameter, number(rpm))
    }
}

/// A variant's summary of branch `b`.
fn branch_summary(r: &VariantResult, b: usize) -> Option<BranchSummary> {
    r.summary.branches.iter().find(|s| s.branch == b).cloned()
}

/// Each branch's peak follower perturbation and smallest contact force over the variants (`ok`,
/// sorted by x), and whether the peaks are in proportion to the lift (when every variant has one).
/// Variants held on their cams make grey dashed curves of their own, the first labelled.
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
        let peak: Vec<(f64, f64, bool)> = ok
            .iter()
            .map(|&(x, r)| {
                let p = branch_summary(r, b).and_then(|s| s.peak_follower);
                let y = match p {
                    Some(p) if normalized => p.normalized.map_or(f64::NAN, |n| 100.0 * n.abs()),
                    Some(p) => 1e6 * p.value.abs(),
                    None => f64::NAN,
                };
                (x, y, r.held_on_cam())
            })
            .collect();
        let force: Vec<(f64, f64, bool)> = ok
            .iter()
            .map(|&(x, r)| {
                let f = branch_summary(r, b).and_then(|s| s.min_contact_force);
                (x, f.map_or(f64::NAN, |f| f.value), r.held_on_cam())
            })
            .collect();
        for (points, curves) in [(peak, &mut peak_curves), (force, &mut force_curves)] {
            let (physical, held) = split_held(&points);
            if !physical.is_empty() {
                curves
                    .push(Curve::line(format!("branch {b}"), color(k), physical).with_points(many));
            }
            if !held.is_empty() {
                let labelled = curves.iter().any(|c| c.label == HELD_ON_CAM);
                let label = if labelled { "" } else { HELD_ON_CAM };
                curves.push(Curve::line(String::from(label), GREY, held).dashed_line());
            }
        }
    }
    (peak_curves, force_curves, normalized)
}

/// Runs of points, each drawn joined.
type Runs = Vec<Vec<(f64, f64)>>;

/// A curve's points `(x, y, held on the cam)` as the runs of the variants not held, and the runs
/// around the held ones (with the neighbour on each side, so that the curve goes on unbroken
/// where it changes style).
fn split_held(points: &[(f64, f64, bool)]) -> (Runs, Runs) {
    let physical = segments(
        points
            .iter()
            .map(|&(x, y, held)| (x, if held { f64::NAN } else { y })),
    );
    let held_shown = |k: usize| points.get(k).is_some_and(|p| p.2 && axis::plottable(p.1));
    let held = segments(points.iter().enumerate().map(|(k, &(x, y, _))| {
        let near = held_shown(k) || held_shown(k + 1) || k.checked_sub(1).is_some_and(held_shown);
        (x, if near { y } else { f64::NAN })
    }));
    (physical, held)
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
