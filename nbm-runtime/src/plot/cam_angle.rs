//! What the figures over the cam angle (one branch, branches compared) take from a simulation,
//! and how they name and scale its subsystems.

use core::f64::consts::TAU;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::axis::{Axis, Zero};
use super::panel::{angle_segments, number, Curve, Panel, REFERENCE};
use super::PlotError;
use crate::contact::Switch;
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;
use crate::position::Cam;
use crate::simulate::{
    cam_station, degrees_in_revolution, ideal_motion, perturbation, Crossing, Direction,
    EventSource, Finish, NamedCoordinate, Sample, Simulation,
};

pub(crate) const CAM_ANGLE: &str = "cam angle φ0 within the revolution (°)";
/// The height of each row of panels of a figure over the cam angle (px).
pub(crate) const ROW_HEIGHT: u32 = 360;

/// What a figure over the cam angle needs of a simulation.
pub(crate) struct Run<'s, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    pub(crate) coordinates: &'s [NamedCoordinate],
    window: &'s [Sample<D>],
    cam_branches: &'s [usize],
    cams: &'s [Cam],
    /// The model's unilateral elements, in the order of `Sample::gaps`.
    switches: &'s [Switch],
    crossings: &'s [Crossing],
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
    pub(crate) fn of<M: System<D> + ?Sized, I: Integrator<D>>(
        simulation: &'s Simulation<'_, D, M, I>,
    ) -> Self
    where
        DefaultAllocator: Allocator<D, D>,
    {
        Run {
            coordinates: simulation.coordinates(),
            window: simulation.window(),
            cam_branches: simulation.model().cam_branches(),
            cams: simulation.model().cams(),
            switches: simulation.model().switches(),
            crossings: simulation.crossings(),
            samples_per_revolution: simulation.options().samples_per_revolution,
            start_angle: simulation.start_angle(),
            partial: simulation.window().len() < simulation.sample_count(),
            steady: matches!(simulation.finish(), Some(Finish::Steady { .. })),
        }
    }

    pub(crate) fn check(&self) -> Result<(), PlotError> {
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

    pub(crate) fn check_branch(&self, branch: usize) -> Result<(), PlotError> {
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
    pub(crate) fn of_kind(&self, branch: usize, kind: Kind) -> Vec<usize> {
        self.coordinates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.layout.branch == branch && c.layout.kind == kind)
            .map(|(i, _)| i)
            .collect()
    }

    pub(crate) fn lift(&self, branch: usize) -> Option<f64> {
        self.coordinates
            .iter()
            .filter(|c| c.layout.branch == branch)
            .find_map(|c| c.lift)
    }

    pub(crate) fn cam(&self, branch: usize) -> Option<usize> {
        self.cam_branches.iter().position(|&b| b == branch)
    }

    /// A quantity of every sample, over the cam angle.
    pub(crate) fn over_angle(
        &self,
        value: impl Fn(&Sample<D>) -> Option<f64>,
    ) -> Vec<Vec<(f64, f64)>> {
        angle_segments(
            self.window
                .iter()
                .map(|s| (s.angle, value(s).unwrap_or(f64::NAN))),
        )
    }

    /// Coordinate `i`'s perturbation (`rate`: its rate) in display units: mrad and rad/s for
    /// station twists, µm and mm/s for deflections.
    pub(crate) fn perturbation(&self, i: usize, rate: bool) -> Vec<Vec<(f64, f64)>> {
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

    /// The absolute motion of deviation `i` (a follower's y or z) on the cam of `branch`: the
    /// ideal motion plus the deviation (docs/model.md, "Equations of motion"), as its lift (mm)
    /// or, with `acceleration`, its acceleration (m/s²); with `i` of `None`, the ideal motion
    /// alone. Empty for a branch without a cam.
    pub(crate) fn absolute(
        &self,
        branch: usize,
        i: Option<usize>,
        acceleration: bool,
    ) -> Vec<Vec<(f64, f64)>> {
        let Some(cam) = self.cam(branch).and_then(|k| self.cams.get(k)) else {
            return Vec::new();
        };
        let c = cam_station(self.coordinates, branch);
        self.over_angle(|s| {
            let [lift, _, ideal_acceleration] = ideal_motion(cam, s.q[c], s.qd[c], s.qdd[c]);
            Some(match (i, acceleration) {
                (None, false) => 1e3 * lift,
                (None, true) => ideal_acceleration,
                (Some(i), false) => 1e3 * (lift + s.q[i]),
                (Some(i), true) => ideal_acceleration + s.qdd[i],
            })
        })
    }

    pub(crate) fn contact_force(&self, cam: usize) -> Vec<Vec<(f64, f64)>> {
        self.over_angle(|s| s.contact_forces.get(cam).copied())
    }

    /// The unilateral elements of `branch`: each one's index into `Sample::gaps`, and which it
    /// is.
    pub(crate) fn switches_of(&self, branch: usize) -> Vec<(usize, Switch)> {
        self.switches
            .iter()
            .enumerate()
            .filter(|(_, s)| self.cam_branches.get(s.cam()) == Some(&branch))
            .map(|(k, &s)| (k, s))
            .collect()
    }

    /// The gap of unilateral element `k` in mm.
    pub(crate) fn gap(&self, k: usize) -> Vec<Vec<(f64, f64)>> {
        self.over_angle(|s| s.gaps.get(k).map(|g| g * 1e3))
    }

    /// Where the follower of `branch` leaves the cam (`Falling`) or lands on it again, within
    /// the window: cam angles.
    pub(crate) fn contact_changes(&self, branch: usize, direction: Direction) -> Vec<(f64, f64)> {
        self.changes(direction, |source| match source {
            EventSource::Contact { branch: b }
            | EventSource::Unilateral {
                branch: b,
                element: Switch::Contact { .. },
            } => b == branch,
            _ => false,
        })
    }

    /// Where the seated mass of `branch` leaves its seat (`Falling`) or lands on it, within the
    /// window: cam angles.
    pub(crate) fn seat_changes(&self, branch: usize, direction: Direction) -> Vec<(f64, f64)> {
        self.changes(direction, |source| {
            matches!(source, EventSource::Unilateral { branch: b, element: Switch::Seat { .. } }
                if b == branch)
        })
    }

    fn changes(&self, direction: Direction, from: impl Fn(EventSource) -> bool) -> Vec<(f64, f64)> {
        let (Some(first), Some(last)) = (self.window.first(), self.window.last()) else {
            return Vec::new();
        };
        self.crossings
            .iter()
            .filter(|c| {
                from(c.source) && c.direction == direction && c.t >= first.t && c.t <= last.t
            })
            .map(|c| (degrees_in_revolution(c.angle), 0.0))
            .collect()
    }

    fn mean_rpm(&self) -> f64 {
        let sum: f64 = self.window.iter().map(|s| s.qd[0]).sum();
        sum / self.window.len().max(1) as f64 * 60.0 / TAU
    }

    /// What the samples are, for a subtitle.
    pub(crate) fn description(&self) -> String {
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

    pub(crate) fn motor_speed_panel(&self) -> Panel {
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
pub(crate) fn pretty(coordinate: &NamedCoordinate) -> String {
    if coordinate.is_shaft_angle() {
        format!("φ{}", coordinate.layout.suffix())
    } else {
        coordinate.name.clone()
    }
}

/// What a subsystem's row of panels shows.
pub(crate) struct Subsystem {
    pub(crate) kind: Kind,
    pub(crate) title: &'static str,
    pub(crate) symbol: &'static str,
}

pub(crate) const SUBSYSTEMS: [Subsystem; 4] = [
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
pub(crate) fn units(subsystem: &Subsystem) -> (String, String) {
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
pub(crate) fn names(coordinate: &NamedCoordinate) -> (String, String) {
    let name = pretty(coordinate);
    if coordinate.layout.kind == Kind::Station {
        (format!("{name} − φ0"), format!("d({name} − φ0)/dt"))
    } else {
        (name.clone(), format!("d{name}/dt"))
    }
}
