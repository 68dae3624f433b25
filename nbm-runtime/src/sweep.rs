//! Sweeps over speeds or over any parameter: one simulation per variant, run in parallel on every
//! core (rayon), with a progress bar on a terminal (indicatif). The table comes back in the order
//! of the variants whatever the number of threads, and each variant's run is deterministic, so
//! the same sweep always gives the same table.
//!
//! From the table: the resonance curve (peak perturbation and smallest contact force against
//! speed), the speed at which each branch's follower first leaves its cam, and a CSV of every
//! variant. With a [`PoincareSection`], each variant also records one coordinate where the motor
//! angle crosses each multiple of 2π, over revolutions run after its transient: the points of a
//! bifurcation diagram, and a CSV of them.

use core::convert::Infallible;
use core::f64::consts::TAU;
use core::fmt;
use std::io::{self, Write};

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};
use rayon::prelude::*;

use crate::contact::ContactLaw;
use crate::integrate::{default_atol, Dopri5, Dopri5Options, Integrator, Stats};
use crate::model::System;
use crate::simulate::{
    rigid_rotation, BranchSummary, Duration, Finish, NamedCoordinate, Simulation, SimulationError,
    SimulationOptions, Summary,
};

/// How every variant of a sweep is run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepOptions {
    /// Revolutions from the rigid rotation, or to a steady state.
    pub duration: Duration,
    pub samples_per_revolution: usize,
    /// DOPRI5's relative tolerance (atol: [`default_atol`]).
    pub rtol: f64,
    /// Worker threads; `None` for one per core.
    pub threads: Option<usize>,
    /// Whether to draw a progress bar (only ever on a terminal).
    pub progress: bool,
    /// A Poincaré section to record in every variant, or none.
    pub poincare: Option<PoincareSection>,
}

/// The Poincaré section φ0 ≡ 0 (mod 2π) of one coordinate: its value and rate where the motor
/// angle crosses each multiple of 2π, on each of `revolutions` revolutions that follow the
/// variant's run (its [`Duration`], which then must be whole revolutions or a steady state): the
/// run takes the motion past its transient, and these revolutions are kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PoincareSection {
    /// An index into the model's coordinates.
    pub coordinate: usize,
    /// Revolutions kept, a point each.
    pub revolutions: usize,
}

impl PoincareSection {
    /// Revolutions kept by default: enough to tell period 1, 2 or 4 from chaos by eye.
    pub const DEFAULT_REVOLUTIONS: usize = 32;
}

/// The section's coordinate at one crossing of φ0 through a multiple of 2π, located on the
/// integrator's dense output.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionPoint {
    /// The revolution the crossing completes, counted from the variant's start (the first is 1).
    pub revolution: usize,
    /// The time of the crossing (s).
    pub t: f64,
    /// φ0 there (rad): 2π · `revolution` to the precision of the location.
    pub angle: f64,
    /// The coordinate (m or rad, as in `write_states_csv`) and its rate (m/s or rad/s).
    pub value: f64,
    pub rate: f64,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            duration: Duration::Revolutions(5.0),
            samples_per_revolution: 360,
            rtol: 1e-6,
            threads: None,
            progress: true,
            poincare: None,
        }
    }
}

/// What one variant gave.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VariantResult {
    /// How the run the summary describes ended (before the revolutions of a Poincaré section).
    pub finish: Finish,
    /// Over the last revolution of a steady run, else over the whole run.
    pub summary: Summary,
    /// Every integration of the variant, the Poincaré section's revolutions included.
    pub stats: Stats,
    /// The contact law of each cam of the variant's model, in the order of `System::cams`.
    pub contact_laws: Vec<ContactLaw>,
    /// The Poincaré section's points in revolution order; empty without one.
    pub section: Vec<SectionPoint>,
}

impl VariantResult {
    /// Whether a follower left its cam in the summary's window: a located loss, or a smallest
    /// contact force below zero (a follower already off its cam when the window opens).
    pub fn lost_contact(&self) -> bool {
        self.summary.branches.iter().any(BranchSummary::leaves_cam)
    }

    /// Whether the results describe a follower held on its cam where a real one would have
    /// lifted off: contact was lost and every contact law is bilateral (docs/model.md,
    /// "Contact"). Past that point the motion is not the mechanism's.
    pub fn held_on_cam(&self) -> bool {
        self.lost_contact()
            && self
                .contact_laws
                .iter()
                .all(|&law| law == ContactLaw::Bilateral)
    }
}

/// The figures of merit of one variant: the columns of [`Sweep::write_csv`], of the design
/// database and of the Python package's sweep table.
#[derive(Clone, Debug, PartialEq)]
pub struct VariantMetrics {
    /// `completed`, `steady`, `not_steady` or `stopped`.
    pub finish: &'static str,
    /// Revolutions run (NaN for a run a user event stopped).
    pub revolutions: f64,
    /// The motor's `(max − min) / mean` speed over the summary's window.
    pub speed_fluctuation: f64,
    /// [`VariantResult::lost_contact`].
    pub lost_contact: bool,
    /// [`VariantResult::held_on_cam`].
    pub held_on_cam: bool,
    pub branches: Vec<BranchMetrics>,
}

/// One branch's figures of merit; `None` where the branch has no such quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchMetrics {
    pub branch: usize,
    /// The largest follower perturbation, normalized by the lift where there is one.
    pub peak: Option<f64>,
    /// The same divided by the lift; `None` without one.
    pub peak_of_lift: Option<f64>,
    /// The same in metres.
    pub peak_m: Option<f64>,
    /// The smallest contact force (N) and the cam angle where it occurs (degrees in the
    /// revolution).
    pub min_contact: Option<f64>,
    pub min_contact_deg: Option<f64>,
    /// The cam angle where the follower first leaves its cam (degrees in the revolution).
    pub leaves_deg: Option<f64>,
}

impl VariantResult {
    /// Its figures of merit.
    pub fn metrics(&self) -> VariantMetrics {
        let (finish, revolutions) = match self.finish {
            Finish::Completed { revolutions } => ("completed", revolutions),
            Finish::Steady { revolutions, .. } => ("steady", revolutions as f64),
            Finish::NotSteady { revolutions, .. } => ("not_steady", revolutions as f64),
            Finish::Stopped { .. } => ("stopped", f64::NAN),
        };
        let degrees = crate::simulate::degrees_in_revolution;
        VariantMetrics {
            finish,
            revolutions,
            speed_fluctuation: self.summary.speed.fluctuation,
            lost_contact: self.lost_contact(),
            held_on_cam: self.held_on_cam(),
            branches: self
                .summary
                .branches
                .iter()
                .map(|b| {
                    let peak = b.peak_follower;
                    let contact = b.min_contact_force;
                    BranchMetrics {
                        branch: b.branch,
                        peak: peak.map(|p| p.normalized.unwrap_or(p.value).abs()),
                        peak_of_lift: peak.and_then(|p| p.normalized).map(f64::abs),
                        peak_m: peak.map(|p| p.value.abs()),
                        min_contact: contact.map(|c| c.value),
                        min_contact_deg: contact.map(|c| degrees(c.angle)),
                        leaves_deg: b.contact_loss.map(|c| degrees(c.angle)),
                    }
                })
                .collect(),
        }
    }
}

impl VariantMetrics {
    /// The branch with the largest follower peak (normalized where there is a lift), and that
    /// peak.
    pub fn largest_peak(&self) -> Option<(usize, f64)> {
        self.branches
            .iter()
            .filter_map(|b| b.peak.map(|p| (b.branch, p)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The branch with the smallest contact force, and that force (N).
    pub fn smallest_contact(&self) -> Option<(usize, f64)> {
        self.branches
            .iter()
            .filter_map(|b| b.min_contact.map(|f| (b.branch, f)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Why one variant of a sweep has no result. `E` is the error of the sweep's model builder.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VariantError<E> {
    /// The builder could not make the variant's model.
    #[error("{0}")]
    Build(E),
    /// The variant's simulation failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// Why a sweep could not run at all.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The options ask for no threads.
    #[error("a sweep needs at least one thread")]
    NoThreads,
    /// The options ask for more threads than [`max_threads`].
    #[error("{asked} threads are too many: at most {most} ({MAX_THREADS_PER_CORE} a core)")]
    TooManyThreads { asked: usize, most: usize },
    /// The worker threads could not be started.
    #[error("cannot start the sweep's threads: {0}")]
    Threads(#[source] rayon::ThreadPoolBuildError),
}

/// One row of a sweep: the variant's speed and parameter value, and its result or why it
/// failed. `E` is the error of the sweep's model builder; by default one that cannot fail.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow<E = Infallible> {
    pub rpm: f64,
    pub value: f64,
    pub result: Result<VariantResult, VariantError<E>>,
}

/// A whole sweep, rows in the order of the variants.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep<E = Infallible> {
    /// What `value` is: `rpm` for a speed sweep, else the parameter's name.
    pub parameter: String,
    pub rows: Vec<SweepRow<E>>,
}

/// Runs the model `model_at(rpm)` from the rigid rotation at each speed (rpm). For a motor with
/// a linear characteristic, `model_at` should move its nominal speed along (for a DynamicModel:
/// `|rpm| Ok(model.with_drive(model.drive().at_speed(rpm * TAU / 60.0)))`), or every variant
/// will run towards the one speed of the descriptor; for a constant torque, `|_| Ok(model.clone())`.
pub fn speed_sweep<D: Dim, M: System<D>, E: Send, B>(
    rpms: &[f64],
    model_at: B,
    options: &SweepOptions,
) -> Result<Sweep<E>, SweepError>
where
    B: Fn(f64) -> Result<M, E> + Sync,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    sweep("rpm", rpms, |rpm| rpm, model_at, options)
}

/// Runs the model `build(value)` makes for each value, at `rpm`. A value whose model cannot be
/// built is a row with that error.
pub fn parameter_sweep<D: Dim, M: System<D>, E: Send, B>(
    parameter: &str,
    values: &[f64],
    build: B,
    rpm: f64,
    options: &SweepOptions,
) -> Result<Sweep<E>, SweepError>
where
    B: Fn(f64) -> Result<M, E> + Sync,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    sweep(parameter, values, |_| rpm, build, options)
}

/// One row per value: the model `build(value)` run at `rpm_of(value)`.
fn sweep<D: Dim, M: System<D>, E: Send, B>(
    parameter: &str,
    values: &[f64],
    rpm_of: impl Fn(f64) -> f64 + Sync,
    build: B,
    options: &SweepOptions,
) -> Result<Sweep<E>, SweepError>
where
    B: Fn(f64) -> Result<M, E> + Sync,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let rows = parallel(values, options, |&value| {
        let rpm = rpm_of(value);
        SweepRow {
            rpm,
            value,
            result: build(value)
                .map_err(VariantError::Build)
                .and_then(|model| run_variant(&model, rpm, options).map_err(VariantError::from)),
        }
    })?;
    Ok(Sweep {
        parameter: parameter.to_string(),
        rows,
    })
}

/// Threads a sweep may run on, for each core: more only share the cores and cost memory.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The most threads a sweep may run on here: [`MAX_THREADS_PER_CORE`] a core.
pub fn max_threads() -> usize {
    MAX_THREADS_PER_CORE * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `run` over `items` on the options' threads (the rest of the options are for `run`), the
/// results in the order of the items, advancing a progress bar.
pub fn parallel<T: Sync, R: Send>(
    items: &[T],
    options: &SweepOptions,
    run: impl Fn(&T) -> R + Sync,
) -> Result<Vec<R>, SweepError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = options.threads {
        if threads == 0 {
            return Err(SweepError::NoThreads);
        }
        let most = max_threads();
        if threads > most {
            return Err(SweepError::TooManyThreads {
                asked: threads,
                most,
            });
        }
        pool = pool.num_threads(threads);
    }
    let pool = pool.build().map_err(SweepError::Threads)?;
    let bar = if options.progress {
        ProgressBar::new(items.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} variants, {elapsed} elapsed, ~{eta} left",
    ) {
        bar.set_style(style);
    }
    let rows = pool.install(|| {
        items
            .par_iter()
            .map(|item| {
                let row = run(item);
                bar.inc(1);
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    Ok(rows)
}

/// One simulation from the rigid rotation at `rpm`, and the options' Poincaré section.
pub fn run_variant<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    rpm: f64,
    options: &SweepOptions,
) -> Result<VariantResult, SimulationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if let Some(section) = options.poincare {
        check_section(model, section, options.duration)?;
    }
    let start = rigid_rotation(model, rpm * TAU / 60.0);
    let run = SimulationOptions {
        duration: options.duration,
        samples_per_revolution: options.samples_per_revolution,
        ..Default::default()
    };
    let mut simulation = Simulation::new(model, dopri5(model, options)?, start, run)?;
    let finish = simulation.run()?;
    let mut stats = simulation.integrator().stats();
    let section = match options.poincare {
        None => Vec::new(),
        Some(section) => {
            // One sample a revolution, on the section: nothing else of these revolutions is
            // kept, and locating a sample costs about as much as a step.
            let more = SimulationOptions {
                duration: Duration::Revolutions(section.revolutions as f64),
                samples_per_revolution: 1,
                ..run
            };
            let end = simulation.state().clone();
            let done = libm::round((end.q[0] - simulation.start_angle()) / TAU) as usize;
            let mut kept = Simulation::new(model, dopri5(model, options)?, end, more)?;
            kept.run()?;
            stats = total(stats, kept.integrator().stats());
            section_points(&kept, section.coordinate, done)
        }
    };
    Ok(VariantResult {
        finish,
        summary: simulation.summary(),
        stats,
        contact_laws: model.contact_laws().to_vec(),
        section,
    })
}

/// The integrator of every run of a sweep.
fn dopri5<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    options: &SweepOptions,
) -> Result<Dopri5<D>, SimulationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    Ok(Dopri5::new(
        model.dim(),
        Dopri5Options {
            rtol: options.rtol,
            atol: default_atol(options.rtol),
            max_steps: usize::MAX,
            ..Default::default()
        },
    )?)
}

/// Whether `section` can be recorded on `model` over `duration`.
fn check_section<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    section: PoincareSection,
    duration: Duration,
) -> Result<(), SimulationError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let invalid = |why| Err(SimulationError::InvalidOptions(why));
    if section.coordinate >= model.dim().value() {
        return invalid("the Poincaré section's coordinate is not one of the model's");
    }
    if section.revolutions == 0 {
        return invalid("a Poincaré section keeps at least one revolution");
    }
    match duration {
        Duration::Revolutions(k) if k.fract() != 0.0 => {
            invalid("a Poincaré section follows whole revolutions")
        }
        _ => Ok(()),
    }
}

/// The crossings of φ0 through a multiple of 2π in `kept`, a run of whole revolutions sampled
/// once a revolution that starts on one, `done` revolutions into the variant: its samples after
/// the start, located on the dense output like every sample, and its end.
fn section_points<D: Dim, M: System<D> + ?Sized, I: Integrator<D>>(
    kept: &Simulation<'_, D, M, I>,
    coordinate: usize,
    done: usize,
) -> Vec<SectionPoint>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let point =
        |revolution: usize, t: f64, q: &OVector<f64, D>, qd: &OVector<f64, D>| SectionPoint {
            revolution: done + revolution,
            t,
            angle: q[0],
            value: q[coordinate],
            rate: qd[coordinate],
        };
    let samples = kept.samples();
    let end = kept.state();
    samples
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, sample)| point(k, sample.t, &sample.q, &sample.qd))
        // The run's end is its last crossing, where it stops rather than samples.
        .chain([point(samples.len(), end.t, &end.q, &end.qd)])
        .collect()
}

/// The work of two integrations together.
fn total(a: Stats, b: Stats) -> Stats {
    Stats {
        steps: a.steps + b.steps,
        accepted: a.accepted + b.accepted,
        rejected: a.rejected + b.rejected,
        evaluations: a.evaluations + b.evaluations,
        jacobians: a.jacobians + b.jacobians,
        factorizations: a.factorizations + b.factorizations,
    }
}

impl<E> Sweep<E> {
    /// The branches the rows report on (those of the first successful row).
    pub fn branches(&self) -> Vec<usize> {
        self.rows
            .iter()
            .find_map(|row| row.result.as_ref().ok())
            .map_or_else(Vec::new, |r| {
                r.summary.branches.iter().map(|b| b.branch).collect()
            })
    }

    /// For each branch, the lowest speed (rpm) of the sweep at which its follower leaves the
    /// cam: for a bilateral contact, where the smallest contact force crosses zero between two
    /// neighbouring rows (by linear interpolation; the row's own speed when the first row
    /// already has a loss); for a unilateral one, the first row whose follower lifts off (not
    /// the lash opening while its valve is seated). `None` when it never does. Rows are taken in
    /// ascending speed.
    pub fn separation_speeds(&self) -> Vec<(usize, Option<f64>)> {
        let mut rows: Vec<(f64, &VariantResult)> = self
            .rows
            .iter()
            .filter_map(|row| row.result.as_ref().ok().map(|r| (row.rpm, r)))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        self.branches()
            .into_iter()
            .map(|branch| {
                let of_branch = |r: &VariantResult| {
                    r.summary
                        .branches
                        .iter()
                        .find(|b| b.branch == branch)
                        .cloned()
                };
                let mut previous: Option<(f64, f64)> = None;
                let mut separation = None;
                for &(rpm, result) in &rows {
                    let Some(summary) = of_branch(result) else {
                        continue;
                    };
                    let Some(f) = summary.min_contact_force.map(|f| f.value) else {
                        continue;
                    };
                    if f < 0.0 {
                        separation = Some(match previous {
                            Some((rpm0, f0)) => rpm0 + (rpm - rpm0) * f0 / (f0 - f),
                            None => rpm,
                        });
                        break;
                    }
                    // A unilateral force never falls below zero: the follower's lift-off itself
                    // tells, at the first speed it happens.
                    if summary.contact_loss.is_some() {
                        separation = Some(rpm);
                        break;
                    }
                    previous = Some((rpm, f));
                }
                (branch, separation)
            })
            .collect()
    }

    /// One line per variant, every column named with its unit (docs/model.md, "Outputs"):
    /// `speed_rpm`, the parameter (unless the sweep is over speed: its name with
    /// [`parameter_unit`]'s suffix), `status` (`ok` or the error), `finish`, `revolutions`,
    /// `speed_fluctuation_of_mean` (`(max − min) / mean` of the motor speed), `lost_contact`
    /// (`true` when a follower left its cam, [`VariantResult::lost_contact`]), and per branch
    /// `peak<j>_of_lift` (the largest follower perturbation divided by the lift, empty without
    /// one), `peak<j>_m` (the same in metres), `min_contact<j>_N`, `min_contact<j>_deg` and
    /// `leaves<j>_deg` (the cam angle where the follower first leaves, empty if it does not).
    pub fn write_csv(&self, mut out: impl Write) -> io::Result<()>
    where
        E: fmt::Display,
    {
        let branches = self.branches();
        writeln!(out, "{}", self.csv_header(&branches))?;
        for row in &self.rows {
            writeln!(out, "{}", self.csv_line(row, &branches))?;
        }
        out.flush()
    }

    /// The header line of [`Sweep::write_csv`] for the branches `branches`: the start of a
    /// table written a row at a time, as the variants finish.
    pub fn csv_header(&self, branches: &[usize]) -> String {
        let mut header = vec!["speed_rpm".to_string()];
        if self.parameter != "rpm" {
            header.push(parameter_column(&self.parameter));
        }
        header.extend(
            [
                "status",
                "finish",
                "revolutions",
                "speed_fluctuation_of_mean",
                "lost_contact",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        for j in branches {
            header.extend([
                format!("peak{j}_of_lift"),
                format!("peak{j}_m"),
                format!("min_contact{j}_N"),
                format!("min_contact{j}_deg"),
                format!("leaves{j}_deg"),
            ]);
        }
        header.join(",")
    }

    /// The line of [`Sweep::write_csv`] for `row`, under [`Sweep::csv_header`] of `branches`.
    pub fn csv_line(&self, row: &SweepRow<E>, branches: &[usize]) -> String
    where
        E: fmt::Display,
    {
        let mut cells = vec![row.rpm.to_string()];
        if self.parameter != "rpm" {
            cells.push(row.value.to_string());
        }
        match &row.result {
            Err(e) => {
                cells.push(csv_text(&e.to_string()));
                let columns = cells.len() + 4 + 5 * branches.len();
                cells.resize(columns, String::new());
            }
            Ok(r) => {
                let metrics = r.metrics();
                cells.extend([
                    "ok".to_string(),
                    metrics.finish.to_string(),
                    metrics.revolutions.to_string(),
                    metrics.speed_fluctuation.to_string(),
                    metrics.lost_contact.to_string(),
                ]);
                let text = |x: Option<f64>| x.map_or_else(String::new, |x| x.to_string());
                for j in branches {
                    let b = metrics.branches.iter().find(|b| b.branch == *j);
                    cells.extend([
                        text(b.and_then(|b| b.peak_of_lift)),
                        text(b.and_then(|b| b.peak_m)),
                        text(b.and_then(|b| b.min_contact)),
                        text(b.and_then(|b| b.min_contact_deg)),
                        text(b.and_then(|b| b.leaves_deg)),
                    ]);
                }
            }
        }
        cells.join(",")
    }

    /// One line per point of every variant's Poincaré section ([`SweepOptions::poincare`]),
    /// every column named with its unit: `speed_rpm`, the parameter (unless the sweep is over
    /// speed), `rev` (the revolution the crossing completes), `t_s`, then the coordinate
    /// `<coordinate>_<unit>` and its rate `<coordinate>_dot_<unit>_s`, with `unit` its own
    /// (`rad` for the motor and stations, `m` for the rest). Failed variants have no points
    /// (their errors are in [`Sweep::write_csv`]).
    pub fn write_poincare_csv(
        &self,
        coordinate: &NamedCoordinate,
        mut out: impl Write,
    ) -> io::Result<()> {
        let over_speed = self.parameter == "rpm";
        let mut header = vec!["speed_rpm".to_string()];
        if !over_speed {
            header.push(parameter_column(&self.parameter));
        }
        let (name, unit) = (&coordinate.name, coordinate.unit());
        header.extend([
            "rev".to_string(),
            "t_s".to_string(),
            format!("{name}_{unit}"),
            format!("{name}_dot_{unit}_s"),
        ]);
        writeln!(out, "{}", header.join(","))?;
        for row in &self.rows {
            let Ok(result) = &row.result else { continue };
            for point in &result.section {
                let mut cells = vec![row.rpm.to_string()];
                if !over_speed {
                    cells.push(row.value.to_string());
                }
                cells.extend([
                    point.revolution.to_string(),
                    point.t.to_string(),
                    point.value.to_string(),
                    point.rate.to_string(),
                ]);
                writeln!(out, "{}", cells.join(","))?;
            }
        }
        out.flush()
    }
}

/// The column of a swept parameter: its name with [`parameter_unit`]'s suffix, if any.
fn parameter_column(name: &str) -> String {
    match parameter_unit(name) {
        Some(unit) => format!("{name}_{unit}"),
        None => name.to_string(),
    }
}

/// The suffix that gives the unit of the descriptor parameter at `path` (its keys under
/// `params`, docs/model.md, "Parameters"), as the CSV headers write units: `kg`, `N_m` (N/m),
/// `N_m_rad` (N m/rad), `of_critical` for a damping factor ζ, … `None` for a key that already
/// ends with its unit (`phase_deg`) and for a name that is no descriptor key.
pub fn parameter_unit(path: &str) -> Option<&'static str> {
    let keys: Vec<&str> = path
        .split('.')
        .filter(|key| key.parse::<usize>().is_err())
        .collect();
    let under = |section: &str| keys.contains(&section);
    let rotational = under("shaft");
    Some(match *keys.last()? {
        "mass" => "kg",
        "inertia" => "kg_m2",
        "stiffness" if rotational => "N_m_rad",
        "stiffness" => "N_m",
        "b" if under("fourier") => "m",
        "b" if rotational => "N_m_s_rad",
        "b" => "N_s_m",
        "zeta" => "of_critical",
        "force" => "N",
        "constant" | "torque" => "N_m",
        "speed" => "rad_s",
        "slope" => "N_m_s_rad",
        "position" | "lift" | "at" | "length" | "a0" | "a" | "lash" | "table" => "m",
        "angle" | "phase" => "rad",
        "ratio" => "m_rad",
        "EI" => "N_m2",
        "flexibility" => "m_N",
        _ => return None,
    })
}

/// Text as one CSV cell: quoted, with quotes doubled.
fn csv_text(text: &str) -> String {
    format!("\"{}\"", text.replace('"', "\"\"").replace('\n', " "))
}
