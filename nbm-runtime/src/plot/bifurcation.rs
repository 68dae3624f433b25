//! The bifurcation diagram of a sweep with a Poincaré section.

use std::path::Path;

use super::axis::{self, Axis, Zero};
use super::panel::{color, Curve, Figure, Panel, GREY};
use super::resonance::{sweep_x, sweep_x_desc};
use super::{PlotError, HELD_ON_CAM};
use crate::coordinate::Kind;
use crate::simulate::NamedCoordinate;
use crate::sweep::{SectionPoint, Sweep};

/// The bifurcation diagram of a sweep whose variants recorded a Poincaré section
/// ([`SweepOptions::poincare`](crate::sweep::SweepOptions::poincare)) of `coordinate`: one dot
/// per variant and kept revolution, the coordinate at the section against the speed (rpm; for a
/// parameter sweep, against the parameter). Period-1 motion gives one dot per speed, period
/// doubling two, chaos a cloud. A deflection (y, z, w) is drawn in µm, a station as its twist
/// `φ_s − φ0` in mrad, on an axis that holds 0, and the motor, whose angle at the section is 0
/// by definition, by its speed (rad/s). Variants held on their cams past a loss of contact
/// ([`VariantResult::held_on_cam`](crate::sweep::VariantResult::held_on_cam)) are grey dots
/// with a legend saying they are not the mechanism's motion.
pub fn bifurcation_figure<E>(
    sweep: &Sweep<E>,
    coordinate: &NamedCoordinate,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    if sweep.rows.is_empty() {
        return Err(PlotError::NoData(String::from("the sweep has no rows")));
    }
    let (ordinate, y_desc) = ordinate(coordinate);
    // A perturbation reads against 0, the ideal motion: zoomed to its own spread, the scatter
    // of a period-1 motion would be the integration's noise. The motor's speed has no such
    // reference.
    let zero = if coordinate.layout.kind == Kind::Motor {
        Zero::Free
    } else {
        Zero::Within
    };
    let mut physical = Vec::new();
    let mut held = Vec::new();
    let mut ran = 0;
    let mut kept = 0;
    for row in &sweep.rows {
        let Ok(result) = &row.result else { continue };
        ran += 1;
        kept = kept.max(result.section.len());
        let x = sweep_x(sweep, row);
        let dots = result
            .section
            .iter()
            .map(|p| (x, ordinate(p)))
            .filter(|&(x, y)| axis::plottable(x) && axis::plottable(y));
        if result.held_on_cam() {
            held.extend(dots);
        } else {
            physical.extend(dots);
        }
    }
    let count = physical.len() + held.len();
    if count == 0 {
        return Err(PlotError::NoData(String::from(
            "no variant has points of a Poincaré section",
        )));
    }
    let xs = || physical.iter().chain(&held).map(|p| p.0);
    let x_axis = Axis::nice(
        xs().fold(f64::INFINITY, f64::min),
        xs().fold(f64::NEG_INFINITY, f64::max),
        8,
        0.02,
    );
    let mut subtitle = format!(
        "{count} points: the last {kept} revolutions of {ran} of {} variants",
        sweep.rows.len()
    );
    let curves = if held.is_empty() {
        vec![Curve::dots(String::new(), color(0), physical)]
    } else {
        subtitle += "; grey: past the loss of contact, with every follower held on its cam";
        vec![
            Curve::dots(String::from("followers on their cams"), color(0), physical),
            Curve::dots(String::from(HELD_ON_CAM), GREY, held),
        ]
    };
    let panel = Panel::new(
        format!(
            "{} where the motor angle crosses each multiple of 2π",
            coordinate.name
        ),
        y_desc,
        x_axis,
        curves,
        zero,
    )
    .x_desc(&sweep_x_desc(sweep));
    Figure {
        title: format!(
            "Bifurcation diagram: {} at the Poincaré section φ0 ≡ 0 (mod 2π)",
            coordinate.name
        ),
        subtitle,
        row_height: 700,
        rows: vec![vec![panel]],
    }
    .save(path.as_ref())
}

/// What the diagram draws of a section point of `coordinate`, and the axis's name for it.
fn ordinate(coordinate: &NamedCoordinate) -> (fn(&SectionPoint) -> f64, String) {
    let name = &coordinate.name;
    match coordinate.layout.kind {
        Kind::Motor => (|p| p.rate, format!("{name}_dot at the section (rad/s)")),
        Kind::Station => (
            |p| 1e3 * (p.value - p.angle),
            format!("twist {name} − phi0 at the section (mrad)"),
        ),
        Kind::Main | Kind::Additional | Kind::Bending => {
            (|p| 1e6 * p.value, format!("{name} at the section (µm)"))
        }
    }
}
