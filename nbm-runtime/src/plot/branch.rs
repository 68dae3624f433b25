//! One branch over the cam angle: the paper's Figs 5.2–5.5.

use std::path::Path;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::axis::{Axis, Zero};
use super::cam_angle::{names, units, Run, CAM_ANGLE, ROW_HEIGHT, SUBSYSTEMS, WIDTH};
use super::panel::{color, number, Curve, Figure, Panel, GREEN, RED};
use super::PlotError;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;
use crate::simulate::{Direction, Simulation};

/// The paper's Figs 5.2–5.5 for one branch: for each subsystem the branch has (S1 shaft
/// torsion, S2 main masses, S3 additional masses, S4 bending), a row with the dynamic
/// perturbation of each of its inertial points on the left (station twists φs − φ0 in mrad,
/// deflections in µm, with a second scale in % of the cam lift for the followers) and its
/// perturbed speed on the right (rad/s, mm/s); then the contact force F between cam and follower
/// (N, with the zero line below which contact is lost, and crosses where the follower leaves the
/// cam and lands again) and the motor speed (rpm), all over the cam angle.
pub fn branch_figure<D, M, I>(
    simulation: &Simulation<'_, D, M, I>,
    branch: usize,
    path: impl AsRef<Path>,
) -> Result<(), PlotError>
where
    D: Dim,
    M: System<D> + ?Sized,
    I: Integrator<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let run = Run::of(simulation);
    run.check_branch(branch)?;
    run.check()?;
    let lift = run.lift(branch);
    let mut rows = Vec::new();
    for subsystem in &SUBSYSTEMS {
        let indices = run.of_kind(branch, subsystem.kind);
        if indices.is_empty() {
            continue;
        }
        let (unit, rate_unit) = units(subsystem);
        let curves = |rate: bool| -> Vec<Curve> {
            indices
                .iter()
                .enumerate()
                .map(|(k, &i)| {
                    let (name, rate_name) = names(&run.coordinates[i]);
                    let label = if rate { rate_name } else { name };
                    Curve::line(label, color(k), run.perturbation(i, rate))
                })
                .collect()
        };
        let left = Panel::new(
            format!("{}: dynamic perturbation", subsystem.title),
            unit,
            Axis::degrees(),
            curves(false),
            Zero::Free,
        );
        let left = match subsystem.kind {
            Kind::Main | Kind::Additional => lift_scale(left, subsystem.symbol, lift),
            _ => left,
        };
        let right = Panel::new(
            format!("{}: perturbed speed", subsystem.title),
            rate_unit,
            Axis::degrees(),
            curves(true),
            Zero::Free,
        );
        rows.push(vec![left, right]);
    }
    let mut bottom = Vec::new();
    if let Some(cam) = run.cam(branch) {
        let force = Curve::line(format!("F{branch}"), color(0), run.contact_force(cam));
        let mut curves = vec![force];
        for (direction, label, c) in [
            (Direction::Falling, "leaves the cam", RED),
            (Direction::Rising, "back on the cam", GREEN),
        ] {
            let at = run.contact_changes(branch, direction);
            if !at.is_empty() {
                curves.push(Curve::markers(String::from(label), c, at));
            }
        }
        bottom.push(
            Panel::new(
                format!("Contact force F{branch} between cam and follower"),
                String::from("contact force F (N)"),
                Axis::degrees(),
                curves,
                Zero::Within,
            )
            .zero_line("F = 0: contact lost below")
            .x_desc(CAM_ANGLE),
        );
    }
    bottom.push(run.motor_speed_panel());
    rows.push(bottom);
    Figure {
        title: format!(
            "Branch {branch}: dynamic perturbations and perturbed speeds over the cam angle"
        ),
        subtitle: match lift {
            Some(h) => format!("{}; cam lift h = {} mm", run.description(), number(h * 1e3)),
            None => run.description(),
        },
        width: WIDTH,
        row_height: ROW_HEIGHT,
        rows,
    }
    .save(path.as_ref())
}

/// The second scale of a follower chart: µm in % of the lift `h` (m).
fn lift_scale(panel: Panel, symbol: &str, lift: Option<f64>) -> Panel {
    match lift {
        Some(h) if h > 0.0 && h.is_finite() => {
            let desc = format!("{symbol}/h (% of the lift)");
            panel.secondary(1e-4 / h, desc)
        }
        _ => panel,
    }
}
