//! Branches compared over the cam angle: the paper's Fig. 5.6.

use std::path::Path;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::axis::{Axis, Zero};
use super::cam_angle::{names, pretty, units, Run, CAM_ANGLE, ROW_HEIGHT, SUBSYSTEMS};
use super::panel::{color, number, Curve, Figure, Panel};
use super::PlotError;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;
use crate::simulate::Simulation;

/// The paper's Fig. 5.6: branches compared, one colour per branch, over the cam angle. A row for
/// each of the shaft twist at the branch's cam station (S1, mrad), the first main mass (S2, µm)
/// and the bending under the cam (S4, µm) that the branches have, the perturbation on the left and
/// the perturbed speed on the right; then the contact forces (N, with the zero line) and the main
/// mass perturbation in % of each branch's lift.
pub fn branches_figure<D, M, I>(
    simulation: &Simulation<'_, D, M, I>,
    branches: &[usize],
    path: impl AsRef<Path>,
) -> Result<(), PlotError>
where
    D: Dim,
    M: System<D> + ?Sized,
    I: Integrator<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let run = Run::of(simulation);
    let mut chosen: Vec<usize> = Vec::new();
    for &b in branches {
        run.check_branch(b)?;
        if !chosen.contains(&b) {
            chosen.push(b);
        }
    }
    if chosen.is_empty() {
        return Err(PlotError::InvalidInput(String::from(
            "no branches to compare",
        )));
    }
    run.check()?;
    let mut rows = subsystem_rows(&run, &chosen);
    rows.push(bottom_row(&run, &chosen));
    let list: Vec<String> = chosen.iter().map(|b| b.to_string()).collect();
    Figure {
        title: format!(
            "Branches {} compared: dynamic perturbations and perturbed speeds",
            list.join(", ")
        ),
        subtitle: run.description(),
        row_height: ROW_HEIGHT,
        rows,
    }
    .save(path.as_ref())
}

/// The point of branch `b` that a row of subsystem `kind` shows: its cam station, its first main
/// mass, its bending station.
fn point<D: Dim>(run: &Run<'_, D>, b: usize, kind: Kind) -> Option<usize>
where
    DefaultAllocator: Allocator<D>,
{
    let indices = run.of_kind(b, kind);
    match kind {
        Kind::Station => indices.last().copied(),
        _ => indices.first().copied(),
    }
}

/// A row per subsystem (but S3) that a chosen branch has: the perturbation on the left, the
/// perturbed speed on the right, a curve per branch.
fn subsystem_rows<D: Dim>(run: &Run<'_, D>, chosen: &[usize]) -> Vec<Vec<Panel>>
where
    DefaultAllocator: Allocator<D>,
{
    let mut rows = Vec::new();
    for subsystem in SUBSYSTEMS.iter().filter(|s| s.kind != Kind::Additional) {
        let shown: Vec<(usize, usize, usize)> = chosen
            .iter()
            .enumerate()
            .filter_map(|(k, &b)| point(run, b, subsystem.kind).map(|i| (k, b, i)))
            .collect();
        if shown.is_empty() {
            continue;
        }
        let (unit, rate_unit) = units(subsystem);
        let curves = |rate: bool| -> Vec<Curve> {
            shown
                .iter()
                .map(|&(k, b, i)| {
                    let (name, rate_name) = names(&run.coordinates[i]);
                    let name = if rate { rate_name } else { name };
                    Curve::line(
                        format!("branch {b}: {name}"),
                        color(k),
                        run.perturbation(i, rate),
                    )
                })
                .collect()
        };
        let what = match subsystem.kind {
            Kind::Station => "S1 shaft torsion at the cams",
            Kind::Bending => "S4 shaft bending under the cams",
            _ => subsystem.title,
        };
        rows.push(vec![
            Panel::new(
                format!("{what}: dynamic perturbation"),
                unit,
                Axis::degrees(),
                curves(false),
                Zero::Free,
            ),
            Panel::new(
                format!("{what}: perturbed speed"),
                rate_unit,
                Axis::degrees(),
                curves(true),
                Zero::Free,
            ),
        ]);
    }
    rows
}

/// The last row: the contact forces and the main masses in proportion to their lifts, or the
/// motor speed where the branches have neither.
fn bottom_row<D: Dim>(run: &Run<'_, D>, chosen: &[usize]) -> Vec<Panel>
where
    DefaultAllocator: Allocator<D>,
{
    let mut bottom = Vec::new();
    let forces: Vec<Curve> = chosen
        .iter()
        .enumerate()
        .filter_map(|(k, &b)| {
            let cam = run.cam(b)?;
            Some(Curve::line(
                format!("branch {b}: F{b}"),
                color(k),
                run.contact_force(cam),
            ))
        })
        .collect();
    if !forces.is_empty() {
        bottom.push(
            Panel::new(
                String::from("Contact forces between cams and followers"),
                String::from("contact force F (N)"),
                Axis::degrees(),
                forces,
                Zero::Within,
            )
            .zero_line("F = 0: contact lost below")
            .x_desc(CAM_ANGLE),
        );
    }
    let normalized: Vec<Curve> = chosen
        .iter()
        .enumerate()
        .filter_map(|(k, &b)| {
            let i = point(run, b, Kind::Main)?;
            let h = run.lift(b)?;
            let name = pretty(&run.coordinates[i]);
            Some(Curve::line(
                format!("branch {b}: {name}/h, h = {} mm", number(h * 1e3)),
                color(k),
                run.over_angle(|s| Some(100.0 * s.q[i] / h)),
            ))
        })
        .collect();
    if !normalized.is_empty() {
        bottom.push(
            Panel::new(
                String::from("S2 main mass in proportion to the cam lift"),
                String::from("y/h (%)"),
                Axis::degrees(),
                normalized,
                Zero::Free,
            )
            .x_desc(CAM_ANGLE),
        );
    }
    if bottom.is_empty() {
        bottom.push(run.motor_speed_panel());
    }
    bottom
}
