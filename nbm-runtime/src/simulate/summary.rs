//! What a run amounts to, per branch: peak perturbations, the smallest contact force, where a
//! follower leaves its cam, and the motor's speed fluctuation (docs/model.md, "Outputs").

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim};

use super::{
    degrees_in_revolution, normalized_perturbation, perturbation, ContactSummary, Crossing,
    NamedCoordinate, Sample, SeatSummary, Simulation,
};
use crate::coordinate::Kind;
use crate::integrate::Integrator;
use crate::model::System;

/// The sample where a quantity is largest in magnitude (or smallest, for contact forces).
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extreme {
    /// The signed value there (m, rad or N).
    pub value: f64,
    /// The value divided by the cam lift, for followers.
    pub normalized: Option<f64>,
    /// The coordinate it belongs to (for contact forces, the branch's first main mass).
    pub coordinate: usize,
    /// The motor angle (rad) and time of the sample.
    pub angle: f64,
    pub t: f64,
}

/// One branch's results over the summary's window.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct BranchSummary {
    pub branch: usize,
    /// The largest perturbation of a main or additional mass, ranked by its normalized value
    /// where the branch has a lift.
    pub peak_follower: Option<Extreme>,
    /// The largest twist `φ_s − φ0` of the branch's shaft stations.
    pub peak_twist: Option<Extreme>,
    /// The largest bending deflection under the branch's cam.
    pub peak_bending: Option<Extreme>,
    /// The smallest contact force between cam and follower.
    pub min_contact_force: Option<Extreme>,
    /// Where the follower first leaves the cam within the window (every loss of the run is in
    /// `Simulation::crossings`); not where the lash opens while the valve rests on its seat.
    pub contact_loss: Option<Crossing>,
    /// The flights and impacts of a unilateral contact.
    pub contact: Option<ContactSummary>,
    /// The landings of the branch's seat.
    pub seat: Option<SeatSummary>,
}

impl BranchSummary {
    /// Whether the follower leaves its cam in the window: a located loss, or a sample whose
    /// contact force is negative (a bilateral follower pulled by its cam, where a real one would
    /// have left it; a loss inside one step may have no sign change at the step's ends).
    pub fn leaves_cam(&self) -> bool {
        self.contact_loss.is_some() || self.min_contact_force.is_some_and(|f| f.value < 0.0)
    }
}

/// The fewest integrator steps a revolution of the window must hold for the summary to give a
/// verdict on contact: events are looked for at the ends of the steps, and the samples between
/// are interpolated, so that a loss can hide inside a step that spans a good part of a cam's
/// rise.
pub const MIN_STEPS_PER_REVOLUTION: f64 = 16.0;

/// The fewest samples a revolution of the window must hold for the summary to give a verdict on
/// contact (one every 22.5°): the smallest contact force is a sampled one.
pub const MIN_SAMPLES_PER_REVOLUTION: usize = 16;

/// Why a summary gives no verdict on contact ("contact kept"): what it is built from cannot
/// show it.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Withheld {
    /// The run failed; its state was at `t` then. What it recorded last may be the failure's,
    /// not the motion's.
    RunFailed { t: f64 },
    /// The window's integrator steps per revolution, fewer than [`MIN_STEPS_PER_REVOLUTION`].
    TooFewSteps { per_revolution: f64 },
    /// The samples per revolution, fewer than [`MIN_SAMPLES_PER_REVOLUTION`].
    TooFewSamples { per_revolution: usize },
}

impl fmt::Display for Withheld {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Withheld::RunFailed { t } => {
                write!(f, "the run failed; its records end at t = {t:.6e} s")
            }
            Withheld::TooFewSteps { per_revolution } => write!(
                f,
                "{per_revolution:.2} integrator steps a revolution, fewer than the \
                 {MIN_STEPS_PER_REVOLUTION} that resolve a revolution"
            ),
            Withheld::TooFewSamples { per_revolution } => write!(
                f,
                "{per_revolution} samples a revolution, fewer than the \
                 {MIN_SAMPLES_PER_REVOLUTION} that resolve a revolution"
            ),
        }
    }
}

/// The motor speed φ̇0 over the window, rad/s.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedSummary {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    /// `(max − min) / mean`.
    pub fluctuation: f64,
}

/// The results of a run over [`Simulation::window`]: the last complete revolution once two are
/// complete, else the whole run.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub coordinates: Vec<String>,
    pub branches: Vec<BranchSummary>,
    pub speed: SpeedSummary,
    /// The time span of the window.
    pub from: f64,
    pub to: f64,
    /// Why the summary gives no verdict on contact, if it does not.
    pub withheld: Option<Withheld>,
}

impl<D: Dim, M: System<D> + ?Sized, I: Integrator<D>> Simulation<'_, D, M, I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The summary over [`Simulation::window`].
    pub fn summary(&self) -> Summary {
        let window = self.window();
        let (from, to) = self.window_span();
        let coordinates = self.coordinates();
        let branch_count = coordinates
            .iter()
            .map(|c| c.layout.branch)
            .max()
            .unwrap_or(0);
        let cam_branches = self.model().cam_branches();
        let branches = (1..=branch_count)
            .map(|branch| {
                let of_kind = |kinds: &[Kind]| {
                    coordinates
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| {
                            c.layout.branch == branch && kinds.contains(&c.layout.kind)
                        })
                        .map(|(i, _)| i)
                        .collect::<Vec<_>>()
                };
                let cam = cam_branches.iter().position(|&b| b == branch);
                let first_main = of_kind(&[Kind::Main]).first().copied();
                BranchSummary {
                    branch,
                    peak_follower: peak(
                        window,
                        coordinates,
                        &of_kind(&[Kind::Main, Kind::Additional]),
                    ),
                    peak_twist: peak(window, coordinates, &of_kind(&[Kind::Station])),
                    peak_bending: peak(window, coordinates, &of_kind(&[Kind::Bending])),
                    min_contact_force: cam
                        .zip(first_main)
                        .and_then(|(cam, coordinate)| min_contact(window, cam, coordinate)),
                    contact_loss: self
                        .contact_losses()
                        .copied()
                        .find(|c| c.source.branch() == Some(branch) && (from..=to).contains(&c.t)),
                    contact: cam.and_then(|cam| self.contact_summary(cam, window, (from, to))),
                    seat: cam.and_then(|cam| self.seat_summary(cam, window, (from, to))),
                }
            })
            .collect();
        Summary {
            coordinates: coordinates.iter().map(|c| c.name.clone()).collect(),
            branches,
            speed: speed(window),
            from,
            to,
            withheld: self.withheld(),
        }
    }

    /// Why the window cannot support a verdict on contact, if it cannot.
    fn withheld(&self) -> Option<Withheld> {
        let per_revolution = self.options().samples_per_revolution;
        let revolutions = self.window().len() as f64 / per_revolution as f64;
        if let Some(t) = self.failed_at() {
            Some(Withheld::RunFailed { t })
        } else if per_revolution < MIN_SAMPLES_PER_REVOLUTION {
            Some(Withheld::TooFewSamples { per_revolution })
        } else {
            let steps = self.window_steps() as f64 / revolutions;
            (steps < MIN_STEPS_PER_REVOLUTION).then_some(Withheld::TooFewSteps {
                per_revolution: steps,
            })
        }
    }
}

/// The largest perturbation among `indices` over the samples, ranked by the normalized value
/// where there is one.
fn peak<D: Dim>(
    samples: &[Sample<D>],
    coordinates: &[NamedCoordinate],
    indices: &[usize],
) -> Option<Extreme>
where
    DefaultAllocator: Allocator<D>,
{
    let mut best: Option<(f64, Extreme)> = None;
    for sample in samples {
        for &i in indices {
            let Some(value) = perturbation(coordinates, i, &sample.q) else {
                continue;
            };
            let normalized = normalized_perturbation(coordinates, i, &sample.q);
            let rank = libm::fabs(normalized.unwrap_or(value));
            if best.is_none_or(|(r, _)| rank > r) {
                best = Some((
                    rank,
                    Extreme {
                        value,
                        normalized,
                        coordinate: i,
                        angle: sample.angle,
                        t: sample.t,
                    },
                ));
            }
        }
    }
    best.map(|(_, extreme)| extreme)
}

fn min_contact<D: Dim>(samples: &[Sample<D>], cam: usize, coordinate: usize) -> Option<Extreme>
where
    DefaultAllocator: Allocator<D>,
{
    samples
        .iter()
        .filter_map(|sample| {
            Some(Extreme {
                value: *sample.contact_forces.get(cam)?,
                normalized: None,
                coordinate,
                angle: sample.angle,
                t: sample.t,
            })
        })
        .min_by(|a, b| a.value.total_cmp(&b.value))
}

fn speed<D: Dim>(samples: &[Sample<D>]) -> SpeedSummary
where
    DefaultAllocator: Allocator<D>,
{
    let (mut min, mut max, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for sample in samples {
        let v = sample.qd[0];
        min = min.min(v);
        max = max.max(v);
        sum += v;
    }
    let mean = sum / samples.len().max(1) as f64;
    SpeedSummary {
        min,
        max,
        mean,
        fluctuation: (max - min) / mean,
    }
}

/// A unilateral contact's flights and impacts, on one indented line.
fn write_contact(f: &mut fmt::Formatter<'_>, c: &ContactSummary) -> fmt::Result {
    let deg = degrees_in_revolution;
    write!(f, "    contact: {} separation(s)", c.separations.len())?;
    let lash = c.separations.iter().filter(|s| s.seated).count();
    if lash > 0 {
        write!(f, " ({lash} with the valve on its seat: the lash opening)")?;
    }
    if let Some(first) = c.separations.first() {
        write!(
            f,
            ", the first lifts off at {:.2}°",
            deg(first.lift_off.angle)
        )?;
        match first.landing {
            Some(landing) => write!(f, ", lands at {:.2}°", deg(landing.angle))?,
            None => write!(f, ", still in flight at the end")?,
        }
        write!(f, ", largest gap {:.3e} m", first.largest_gap)?;
    }
    write!(f, "; {:.2} impacts/rev", c.impacts_per_revolution)?;
    if let Some(force) = c.peak_impact_force {
        write!(f, ", peak impact force {force:.1} N")?;
    }
    if let Some(v) = c.landing_velocity {
        write!(f, ", landing velocity {v:.4} m/s")?;
    }
    if c.chattering > 0 {
        write!(f, ", {} switches stepped over (chattering)", c.chattering)?;
    }
    writeln!(f)
}

/// A seat's landings, on one indented line.
fn write_seat(f: &mut fmt::Formatter<'_>, s: &SeatSummary) -> fmt::Result {
    write!(
        f,
        "    seat: {:.2} landings/rev ({:.2} bounces/rev)",
        s.landings_per_revolution, s.bounces_per_revolution
    )?;
    if let Some(v) = s.seating_velocity {
        write!(f, ", seating velocity {v:.4} m/s")?;
    }
    if s.chattering > 0 {
        write!(f, ", {} switches stepped over (chattering)", s.chattering)?;
    }
    writeln!(f)
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |i: usize| self.coordinates.get(i).map_or("?", String::as_str);
        let deg = degrees_in_revolution;
        writeln!(f, "over t = {:.6} … {:.6} s:", self.from, self.to)?;
        for b in &self.branches {
            write!(f, "branch {:>2}:", b.branch)?;
            if let Some(p) = b.peak_follower {
                write!(f, " peak {} = {:+.4e} m", name(p.coordinate), p.value)?;
                if let Some(n) = p.normalized {
                    write!(f, " ({:+.3} % of the lift)", 100.0 * n)?;
                }
                write!(f, " at {:.1}°;", deg(p.angle))?;
            }
            if let Some(p) = b.peak_twist {
                write!(
                    f,
                    " twist {} − phi0 = {:+.4e} rad at {:.1}°;",
                    name(p.coordinate),
                    p.value,
                    deg(p.angle)
                )?;
            }
            if let Some(p) = b.peak_bending {
                write!(
                    f,
                    " bending {} = {:+.4e} m at {:.1}°;",
                    name(p.coordinate),
                    p.value,
                    deg(p.angle)
                )?;
            }
            if let Some(c) = b.min_contact_force {
                write!(
                    f,
                    " min contact force {:.1} N at {:.1}°",
                    c.value,
                    deg(c.angle)
                )?;
            }
            match (b.contact_loss, b.min_contact_force) {
                (Some(loss), _) => writeln!(
                    f,
                    "; the follower LEAVES the cam at {:.2}° (t = {:.6} s)",
                    deg(loss.angle),
                    loss.t
                )?,
                (None, Some(c)) if c.value < 0.0 => writeln!(
                    f,
                    "; the follower would LEAVE the cam (a negative contact force)"
                )?,
                (None, Some(_)) => match self.withheld {
                    Some(why) => writeln!(f, "; no verdict on contact: {why}")?,
                    None => writeln!(f, "; contact kept")?,
                },
                (None, None) => writeln!(f)?,
            }
            if let Some(c) = &b.contact {
                write_contact(f, c)?;
            }
            if let Some(s) = &b.seat {
                write_seat(f, s)?;
            }
        }
        let s = &self.speed;
        write!(
            f,
            "motor speed: mean {:.4} rad/s ({:.2} rpm), min {:.4}, max {:.4}, fluctuation {:.4e}",
            s.mean,
            s.mean * 60.0 / core::f64::consts::TAU,
            s.min,
            s.max,
            s.fluctuation
        )
    }
}

/// The performance conditions a design must meet: the follower stays on its cam (with a margin,
/// if wanted), and optional limits on the followers' peak perturbation and the motor's speed
/// fluctuation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Requirements {
    /// The smallest acceptable contact force (N); 0 means only that contact is never lost.
    pub min_contact_force: f64,
    /// The largest acceptable peak follower perturbation, normalized by the lift (or in metres
    /// for a branch whose cam has no lift).
    pub max_peak_perturbation: Option<f64>,
    /// The largest acceptable `(φ̇0max − φ̇0min) / φ̇0mean`.
    pub max_speed_fluctuation: Option<f64>,
}

impl Default for Requirements {
    fn default() -> Self {
        Requirements {
            min_contact_force: 0.0,
            max_peak_perturbation: None,
            max_speed_fluctuation: None,
        }
    }
}

/// One requirement a run does not meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Violation {
    /// The follower of `branch` leaves its cam at motor angle `angle` (rad), time `t`.
    ContactLost {
        branch: usize,
        angle: f64,
        t: f64,
    },
    /// The contact force of `branch` falls to `force` (N) at `angle`, below the required margin.
    ContactForce {
        branch: usize,
        force: f64,
        angle: f64,
    },
    /// A follower of `branch` (coordinate `coordinate`) is perturbed by `value` beyond `limit`.
    Perturbation {
        branch: usize,
        coordinate: usize,
        value: f64,
        limit: f64,
    },
    SpeedFluctuation {
        value: f64,
        limit: f64,
    },
}

impl Summary {
    /// Every requirement the summarized run breaks; empty when the design passes.
    pub fn violations(&self, requirements: &Requirements) -> Vec<Violation> {
        let mut found = Vec::new();
        for b in &self.branches {
            if let Some(loss) = b.contact_loss {
                found.push(Violation::ContactLost {
                    branch: b.branch,
                    angle: loss.angle,
                    t: loss.t,
                });
            } else if let Some(c) = b.min_contact_force {
                if c.value < requirements.min_contact_force {
                    found.push(Violation::ContactForce {
                        branch: b.branch,
                        force: c.value,
                        angle: c.angle,
                    });
                }
            }
            if let (Some(limit), Some(peak)) = (requirements.max_peak_perturbation, b.peak_follower)
            {
                let value = peak.normalized.unwrap_or(peak.value);
                if libm::fabs(value) > limit {
                    found.push(Violation::Perturbation {
                        branch: b.branch,
                        coordinate: peak.coordinate,
                        value,
                        limit,
                    });
                }
            }
        }
        if let Some(limit) = requirements.max_speed_fluctuation {
            if self.speed.fluctuation.is_nan() || self.speed.fluctuation > limit {
                found.push(Violation::SpeedFluctuation {
                    value: self.speed.fluctuation,
                    limit,
                });
            }
        }
        found
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Violation::ContactLost { branch, angle, t } => write!(
                f,
                "the follower of branch {branch} leaves its cam at {:.2}° (t = {t:.6} s)",
                degrees_in_revolution(angle)
            ),
            Violation::ContactForce {
                branch,
                force,
                angle,
            } => write!(
                f,
                "the contact force of branch {branch} falls to {force:.1} N at {:.2}°",
                degrees_in_revolution(angle)
            ),
            Violation::Perturbation {
                branch,
                value,
                limit,
                ..
            } => write!(
                f,
                "a follower of branch {branch} is perturbed by {value:+.4e}, beyond {limit:e}"
            ),
            Violation::SpeedFluctuation { value, limit } => {
                write!(f, "the speed fluctuation {value:.4e} exceeds {limit:e}")
            }
        }
    }
}
