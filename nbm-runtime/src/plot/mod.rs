//! Figures as SVG (issue 5): the paper's Figs 5.2–5.6 from a simulation, natural frequencies over
//! the cam angle, and the resonance curve of a speed sweep.
//!
//! ```no_run
//! # use nbm_runtime::{DynamicModel, System};
//! # use nbm_runtime::integrate::{Dopri5, Dopri5Options};
//! # use nbm_runtime::simulate::{rigid_rotation, Duration, Simulation, SimulationOptions};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let model = DynamicModel::from_yaml(&std::fs::read_to_string("model.yaml")?)?;
//! # let integrator = Dopri5::new(model.dim(), Dopri5Options::default())?;
//! let start = rigid_rotation(&model, 600.0 * std::f64::consts::TAU / 60.0);
//! let options = SimulationOptions { duration: Duration::steady_state(), ..Default::default() };
//! let mut simulation = Simulation::new(&model, integrator, start, options)?;
//! simulation.run()?;
//! nbm_runtime::plot::branch_figure(&simulation, 1, "branch1.svg")?;
//! nbm_runtime::plot::branches_figure(&simulation, &[1, 2, 3], "branches.svg")?;
//! # Ok(())
//! # }
//! ```
//!
//! Every figure is one SVG file: a title, a line saying what the data is, and panels with a
//! caption, axes named with their units, a grid and a legend placed where it hides least. The
//! cam angle axis runs over one revolution, 0–360°, from the simulation's
//! [`window`](crate::simulate::Simulation::window) (the last revolution of a steady state; the
//! revolutions of any other run lie over each other). Text is SVG `<text>` in a generic
//! `sans-serif` family, which every SVG viewer renders with its own fonts: no font files are
//! needed or read. Non-finite values leave gaps; nothing to plot at all is an error.

mod axis;
mod panel;

use std::format;
use std::path::Path;
use std::string::{String, ToString};
use std::vec;
use std::vec::Vec;

use core::f64::consts::TAU;
use core::fmt;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};
use plotters::drawing::DrawingAreaErrorKind;

use crate::analysis::Modes;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;
use crate::simulate::{
    degrees_in_revolution, perturbation, Direction, EventSource, Finish, NamedCoordinate, Sample,
    Simulation,
};
use crate::sweep::{Sweep, VariantResult};

use axis::{Axis, Zero};
use panel::{angle_segments, color, number, segments, Curve, Figure, Panel, GREEN, RED, REFERENCE};

/// Why a figure was not written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlotError {
    /// There is nothing to plot; the text says what is missing.
    NoData(String),
    /// An argument is unusable (an unknown branch, a count of 0); the text says which.
    InvalidInput(String),
    /// Drawing or writing the file failed (an I/O error, for instance).
    Drawing(String),
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::NoData(why) => write!(f, "nothing to plot: {why}"),
            PlotError::InvalidInput(why) => write!(f, "cannot plot: {why}"),
            PlotError::Drawing(why) => write!(f, "cannot draw the figure: {why}"),
        }
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Drawing(error.to_string())
    }
}

const CAM_ANGLE: &str = "cam angle φ0 within the revolution (°)";
const WIDTH: u32 = 1500;
const ROW_HEIGHT: u32 = 300;

/// What a figure over the cam angle needs of a simulation.
struct Run<'s, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    coordinates: &'s [NamedCoordinate],
    window: &'s [Sample<D>],
    cam_branches: &'s [usize],
    crossings: &'s [crate::simulate::Crossing],
    samples_per_revolution: usize,
    start_angle: f64,
    /// Whether the window is the last complete revolution of a longer run.
    partial: bool,
    steady: bool,
}

impl<'s, D: Dim> Run<'s, D>
where
    DefaultAllocator: Allocator<D>,
{
    fn of<M: System<D> + ?Sized, I: Integrator<D>>(simulation: &'s Simulation<'_, D, M, I>) -> Self
    where
        DefaultAllocator: Allocator<D, D>,
    {
        Run {
            coordinates: simulation.coordinates(),
            window: simulation.window(),
            cam_branches: simulation.model().cam_branches(),
            crossings: simulation.crossings(),
            samples_per_revolution: simulation.options().samples_per_revolution,
            start_angle: simulation.start_angle(),
            partial: simulation.window().len() < simulation.samples().len(),
            steady: matches!(simulation.finish(), Some(Finish::Steady { .. })),
        }
    }

    fn check(&self) -> Result<(), PlotError> {
        if self.window.is_empty() {
            return Err(PlotError::NoData("the simulation has no samples".into()));
        }
        Ok(())
    }

    /// The branches the model has (1..=n).
    fn branch_count(&self) -> usize {
        self.coordinates
            .iter()
            .map(|c| c.layout.branch)
            .max()
            .unwrap_or(0)
    }

    fn check_branch(&self, branch: usize) -> Result<(), PlotError> {
        if branch == 0 || !self.coordinates.iter().any(|c| c.layout.branch == branch) {
            let n = self.branch_count();
            return Err(PlotError::InvalidInput(if n == 0 {
                format!("branch {branch}: the model has no branches")
            } else {
                format!("branch {branch}: the model has branches 1 to {n}")
            }));
        }
        Ok(())
    }

    /// The coordinates of `kind` in `branch`, in the model's order.
    fn of_kind(&self, branch: usize, kind: Kind) -> Vec<usize> {
        self.coordinates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.layout.branch == branch && c.layout.kind == kind)
            .map(|(i, _)| i)
            .collect()
    }

    fn lift(&self, branch: usize) -> Option<f64> {
        self.coordinates
            .iter()
            .filter(|c| c.layout.branch == branch)
            .find_map(|c| c.lift)
    }

    fn cam(&self, branch: usize) -> Option<usize> {
        self.cam_branches.iter().position(|&b| b == branch)
    }

    /// A quantity of every sample, over the cam angle.
    fn over_angle(&self, value: impl Fn(&Sample<D>) -> Option<f64>) -> Vec<Vec<(f64, f64)>> {
        angle_segments(
            self.window
                .iter()
                .map(|s| (s.angle, value(s).unwrap_or(f64::NAN))),
        )
    }

    /// Coordinate `i`'s perturbation (`rate`: its rate) in display units: mrad and rad/s for
    /// station twists, µm and mm/s for deflections.
    fn perturbation(&self, i: usize, rate: bool) -> Vec<Vec<(f64, f64)>> {
        let station = self.coordinates[i].layout.kind == Kind::Station;
        let scale = match (station, rate) {
            (true, false) => 1e3,
            (true, true) => 1.0,
            (false, false) => 1e6,
            (false, true) => 1e3,
        };
        self.over_angle(|s| {
            let x = if rate { &s.qd } else { &s.q };
            perturbation(self.coordinates, i, x).map(|v| v * scale)
        })
    }

    fn contact_force(&self, cam: usize) -> Vec<Vec<(f64, f64)>> {
        self.over_angle(|s| s.contact_forces.get(cam).copied())
    }

    /// Where the follower of `branch` leaves the cam (`Falling`) or lands on it again, within
    /// the window: cam angles.
    fn contact_changes(&self, branch: usize, direction: Direction) -> Vec<(f64, f64)> {
        let (Some(first), Some(last)) = (self.window.first(), self.window.last()) else {
            return Vec::new();
        };
        self.crossings
            .iter()
            .filter(|c| {
                c.source == EventSource::Contact { branch }
                    && c.direction == direction
                    && c.t >= first.t
                    && c.t <= last.t
            })
            .map(|c| (degrees_in_revolution(c.angle), 0.0))
            .collect()
    }

    fn mean_rpm(&self) -> f64 {
        let sum: f64 = self.window.iter().map(|s| s.qd[0]).sum();
        sum / self.window.len().max(1) as f64 * 60.0 / TAU
    }

    /// What the samples are, for a subtitle.
    fn description(&self) -> String {
        let (first, last) = match (self.window.first(), self.window.last()) {
            (Some(first), Some(last)) => (first, last),
            _ => return String::from("no samples"),
        };
        let revolutions = self.window.len() as f64 / self.samples_per_revolution.max(1) as f64;
        let what = if self.partial {
            let k = ((first.angle - self.start_angle) / TAU).round() + 1.0;
            if self.steady {
                format!("revolution {k:.0}, the last of the steady state")
            } else {
                format!("revolution {k:.0} of the run, the last complete one")
            }
        } else if revolutions > 1.0 + 1e-9 {
            format!("{revolutions:.2} revolutions, overlaid")
        } else {
            format!("{revolutions:.2} revolution from the start")
        };
        format!(
            "{what}: {} sample{}, t = {:.4} … {:.4} s, mean motor speed {} rpm",
            self.window.len(),
            if self.window.len() == 1 { "" } else { "s" },
            first.t,
            last.t,
            number(self.mean_rpm())
        )
    }

    fn motor_speed_panel(&self) -> Panel {
        let curve = Curve::line(
            String::from("dφ0/dt"),
            REFERENCE,
            self.over_angle(|s| Some(s.qd[0] * 60.0 / TAU)),
        );
        Panel::new(
            String::from("Motor speed"),
            String::from("motor speed (rpm)"),
            Axis::degrees(),
            vec![curve],
            Zero::Free,
        )
        .x_desc(CAM_ANGLE)
    }
}

/// A legend name: `phi3.2` as `φ3.2`.
fn pretty(coordinate: &NamedCoordinate) -> String {
    if coordinate.is_shaft_angle() {
        format!("φ{}", coordinate.layout.suffix())
    } else {
        coordinate.name.clone()
    }
}

/// What a subsystem's row of panels shows.
struct Subsystem {
    kind: Kind,
    title: &'static str,
    symbol: &'static str,
}

const SUBSYSTEMS: [Subsystem; 4] = [
    Subsystem {
        kind: Kind::Station,
        title: "S1 shaft torsion",
        symbol: "φs − φ0",
    },
    Subsystem {
        kind: Kind::Main,
        title: "S2 main mass",
        symbol: "y",
    },
    Subsystem {
        kind: Kind::Additional,
        title: "S3 additional mass",
        symbol: "z",
    },
    Subsystem {
        kind: Kind::Bending,
        title: "S4 shaft bending under the cam",
        symbol: "w",
    },
];

/// The axis names of a subsystem's perturbation and its rate.
fn units(subsystem: &Subsystem) -> (String, String) {
    match subsystem.kind {
        Kind::Station | Kind::Motor => (
            String::from("twist φs − φ0 (mrad)"),
            String::from("d(φs − φ0)/dt (rad/s)"),
        ),
        _ => (
            format!("{} (µm)", subsystem.symbol),
            format!("d{}/dt (mm/s)", subsystem.symbol),
        ),
    }
}

/// The legend names of coordinate `i`'s perturbation and rate.
fn names(coordinate: &NamedCoordinate) -> (String, String) {
    let name = pretty(coordinate);
    if coordinate.layout.kind == Kind::Station {
        (format!("{name} − φ0"), format!("d({name} − φ0)/dt"))
    } else {
        (name.clone(), format!("d{name}/dt"))
    }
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
    // The point of each branch a row shows: its cam station, its first main mass, its bending.
    let point = |b: usize, kind: Kind| -> Option<usize> {
        let indices = run.of_kind(b, kind);
        match kind {
            Kind::Station => indices.last().copied(),
            _ => indices.first().copied(),
        }
    };
    let mut rows = Vec::new();
    for subsystem in SUBSYSTEMS.iter().filter(|s| s.kind != Kind::Additional) {
        let shown: Vec<(usize, usize, usize)> = chosen
            .iter()
            .enumerate()
            .filter_map(|(k, &b)| point(b, subsystem.kind).map(|i| (k, b, i)))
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
            let i = point(b, Kind::Main)?;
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
    rows.push(bottom);
    let list: Vec<String> = chosen.iter().map(|b| b.to_string()).collect();
    Figure {
        title: format!(
            "Branches {} compared: dynamic perturbations and perturbed speeds",
            list.join(", ")
        ),
        subtitle: run.description(),
        width: WIDTH,
        row_height: ROW_HEIGHT,
        rows,
    }
    .save(path.as_ref())
}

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
        width: 1200,
        row_height: 640,
        rows: vec![vec![panel]],
    }
    .save(path.as_ref())
}

/// The resonance curve of a sweep: the peak follower perturbation of each branch (in % of its
/// cam lift where every variant has one, else in µm) against the speed (rpm; for a parameter
/// sweep, against the parameter), and the smallest contact force of each branch (N) with the
/// zero line. The speeds at which followers first leave their cams
/// ([`Sweep::separation_speeds`]) are marked by dashed lines; failed variants are left out of the
/// curves and marked by red crosses along the bottom of the first chart.
pub fn resonance_figure(sweep: &Sweep, path: impl AsRef<Path>) -> Result<(), PlotError> {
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
    let branch =
        |r: &'_ VariantResult, b: usize| r.summary.branches.iter().find(|s| s.branch == b).cloned();
    let peaks: Vec<Option<crate::simulate::Extreme>> = ok
        .iter()
        .flat_map(|(_, r)| {
            branches
                .iter()
                .map(|&b| branch(r, b).and_then(|s| s.peak_follower))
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
            let p = branch(r, b).and_then(|s| s.peak_follower);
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
            let f = branch(r, b).and_then(|s| s.min_contact_force);
            (x, f.map_or(f64::NAN, |f| f.value))
        }));
        if !force.is_empty() {
            force_curves
                .push(Curve::line(format!("branch {b}"), color(k), force).with_points(many));
        }
    }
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
    let mut separations = Vec::new();
    if speed {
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
    }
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
