//! One branch over the cam angle: the paper's Figs 5.2–5.5.

use std::path::Path;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::axis::{Axis, Zero};
use super::cam_angle::{names, pretty, units, Run, CAM_ANGLE, ROW_HEIGHT, SUBSYSTEMS};
use super::panel::{below, color, number, Curve, Figure, Panel, GREEN, IDEAL, RED};
use super::PlotError;
use crate::contact::Switch;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;
use crate::simulate::{Direction, Simulation};

/// The paper's Figs 5.2–5.5 for one branch: for each subsystem the branch has (S1 shaft
/// torsion, S2 main masses, S3 additional masses, S4 bending), a row with the dynamic
/// perturbation of each of its inertial points on the left (station twists φs − φ0 in mrad,
/// deflections in µm, with a second scale in % of the cam lift for the followers) and its
/// perturbed speed on the right (rad/s, mm/s); then the main masses' absolute lift `P + y` (mm)
/// and acceleration `P̈ + ÿ` (m/s², from [`Sample::qdd`](crate::simulate::Sample::qdd)) with the
/// cam's ideal `P = Π(φc)` and `P̈` dashed (docs/model.md, "Equations of motion"); then the
/// contact force F between cam and follower
/// (N, with the zero line below which contact is lost, and crosses where the follower leaves the
/// cam and lands again), for a branch with unilateral elements their gaps (mm) beside it, and
/// the motor speed (rpm), all over the cam angle.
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
    rows.extend(absolute_motion_row(&run, branch));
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
    // The gaps read against the contact force, and need its width: the motor speed then takes
    // a row of its own.
    match gap_panel(&run, branch) {
        Some(gaps) => {
            bottom.push(gaps);
            rows.push(bottom);
            rows.push(vec![run.motor_speed_panel()]);
        }
        None => {
            bottom.push(run.motor_speed_panel());
            rows.push(bottom);
        }
    }
    Figure {
        title: format!(
            "Branch {branch}: dynamic perturbations and perturbed speeds over the cam angle"
        ),
        subtitle: match lift {
            Some(h) => format!("{}; cam lift h = {} mm", run.description(), number(h * 1e3)),
            None => run.description(),
        },
        row_height: ROW_HEIGHT,
        rows,
    }
    .save(path.as_ref())
}

/// The absolute lift (mm) and acceleration (m/s²) of the branch's main masses, the ideal motion
/// of the cam plus each one's deviation y, with the ideal motion dashed beneath: what a valve
/// does, rather than how far it strays. None for a branch without a cam.
fn absolute_motion_row<D: Dim>(run: &Run<'_, D>, branch: usize) -> Option<Vec<Panel>>
where
    DefaultAllocator: Allocator<D>,
{
    run.cam(branch)?;
    let mains = run.of_kind(branch, Kind::Main);
    let panel = |acceleration: bool| {
        let mut curves: Vec<Curve> = mains
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let name = pretty(&run.coordinates[i]);
                let label = if acceleration {
                    format!("{name}: P̈ + ÿ")
                } else {
                    format!("{name}: P + y")
                };
                Curve::line(label, color(k), run.absolute(branch, Some(i), acceleration))
            })
            .collect();
        let (ideal, caption, unit) = if acceleration {
            (
                "P̈ = Π′φ̈ + Π″φ̇²: rigid mechanism",
                "S2 main mass: absolute acceleration",
                "acceleration (m/s²)",
            )
        } else {
            (
                "P = Π(φ): ideal lift",
                "S2 main mass: absolute lift",
                "lift (mm)",
            )
        };
        curves.push(
            Curve::line(
                String::from(ideal),
                IDEAL,
                run.absolute(branch, None, acceleration),
            )
            .dashed_line(),
        );
        Panel::new(
            format!("{caption} (cam of branch {branch})"),
            String::from(unit),
            Axis::degrees(),
            curves,
            if acceleration {
                Zero::Within
            } else {
                Zero::Edge
            },
        )
    };
    Some(vec![panel(false), panel(true)])
}

/// The gaps of the branch's unilateral elements (mm): between cam and follower beyond the lash
/// (the lash itself on the base circle), and between the seated mass and its seat, with crosses
/// where that mass lands on the seat, so that bounces too small to see are counted too; none for
/// a branch without unilateral elements. While the valve is open its seat gap is its lift, which
/// would flatten the gaps a jump and a bounce leave: the chart stops at the largest gap between
/// cam and follower, or at a twentieth of the lift where that is smaller, and the seat gap
/// leaves it at the top.
fn gap_panel<D: Dim>(run: &Run<'_, D>, branch: usize) -> Option<Panel>
where
    DefaultAllocator: Allocator<D>,
{
    let switches = run.switches_of(branch);
    if switches.is_empty() {
        return None;
    }
    let mains = run.of_kind(branch, Kind::Main);
    let name = |i: Option<&usize>| i.map_or_else(String::new, |&i| pretty(&run.coordinates[i]));
    let (follower, seated) = (name(mains.first()), name(mains.last()));
    let largest = |runs: &[Vec<(f64, f64)>]| runs.iter().flatten().map(|p| p.1).reduce(f64::max);
    let contact = switches
        .iter()
        .find(|(_, s)| matches!(s, Switch::Contact { .. }))
        .map(|&(k, _)| run.gap(k));
    let seat = switches
        .iter()
        .find(|(_, s)| matches!(s, Switch::Seat { .. }))
        .map(|&(k, _)| run.gap(k));
    let mut curves = Vec::new();
    let mut parts = Vec::new();
    let contact_gap = contact.as_deref().and_then(largest);
    if let Some(gap) = contact {
        parts.push("cam to follower");
        curves.push(Curve::line(format!("gap cam–{follower}"), color(0), gap));
    }
    if let Some(gap) = seat {
        let cap = match (contact_gap, largest(&gap)) {
            (Some(c), Some(lift)) if lift > c => Some(c.max(lift / 20.0)),
            _ => None,
        };
        let gap = match cap {
            Some(cap) => {
                parts.push("valve to seat (its lift leaves the chart)");
                below(gap, cap)
            }
            None => {
                parts.push("valve to seat");
                gap
            }
        };
        curves.push(Curve::line(format!("gap {seated}–seat"), color(1), gap));
        let landings = run.seat_changes(branch, Direction::Rising);
        if !landings.is_empty() {
            curves.push(Curve::markers(
                format!("{seated} lands on its seat"),
                color(4),
                landings,
            ));
        }
    }
    Some(
        Panel::new(
            format!("Gaps of branch {branch}: {}", parts.join(", ")),
            String::from("gap (mm)"),
            Axis::degrees(),
            curves,
            Zero::Edge,
        )
        .x_desc(CAM_ANGLE),
    )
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
