//! The simulation driver: runs a model over revolutions of the motor or to a steady state,
//! samples it at uniform motor angle, and locates events on the integrator's dense output.
//!
//! ```no_run
//! # use nbm_runtime::{DynamicModel, System};
//! # use nbm_runtime::integrate::{Dopri5, Dopri5Options};
//! # use nbm_runtime::simulate::{rigid_rotation, Duration, Simulation, SimulationOptions};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let model = DynamicModel::from_yaml(&std::fs::read_to_string("model.yaml")?)?;
//! let start = rigid_rotation(&model, 600.0 * std::f64::consts::TAU / 60.0);
//! let integrator = Dopri5::new(model.dim(), Dopri5Options::default())?;
//! let options = SimulationOptions {
//!     duration: Duration::steady_state(),
//!     ..Default::default()
//! };
//! let mut simulation = Simulation::new(&model, integrator, start, options)?;
//! let finish = simulation.run()?;
//! println!("{finish:?}\n{}", simulation.summary());
//! # Ok(())
//! # }
//! ```
//!
//! The driver keeps everything it has recorded: when a run fails (a diverging model, a stalled
//! motor) the samples and crossings up to the failure stay available, and the error says when
//! and in which coordinate. A long run written out as it goes lets go of the samples it has
//! handed out ([`Simulation::forget_samples_before`]) and keeps only what it still needs.
//!
//! Where the model's equations switch from one branch to another (a contact law's switching
//! surface, or a user event marked [`Event::switching`]) the motion is not smooth, and an
//! integrator stepping across the switch would lose its order. The driver locates the switch,
//! moves the state there and restarts the integrator from it.

mod coordinates;
#[cfg(feature = "std")]
mod csv;
mod impacts;
mod roots;
mod summary;

use alloc::boxed::Box;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::TAU;
use core::fmt;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use crate::contact::{ContactLaw, Switch};
use crate::coordinate::Kind;
use crate::integrate::{IntegrationError, Integrator, State, StepOutcome};
use crate::model::System;

pub use coordinates::{
    cam_station, coordinates_of, ideal_motion, normalized_perturbation, perturbation, valves,
    NamedCoordinate, Valve, ValveLift,
};
#[cfg(feature = "std")]
pub use csv::SampleTable;
pub use impacts::{ContactSummary, Impact, SeatSummary, Separation};
pub use summary::{
    BranchSummary, Extreme, Requirements, SpeedSummary, Summary, Violation, Withheld,
    MIN_SAMPLES_PER_REVOLUTION, MIN_STEPS_PER_REVOLUTION,
};

/// How long to run.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Duration {
    /// This many revolutions of the motor (fractions allowed).
    Revolutions(f64),
    /// Revolution after revolution until one repeats the previous: the motor speed and every
    /// other coordinate's perturbation, sample by sample, within `tolerance` of its range over
    /// the revolution (or of its noise floor, [`STEADY_FLOOR`] and [`ANGLE_RESOLUTION`]). Gives
    /// up after `max_revolutions` (and says so in [`Finish::NotSteady`]).
    SteadyState {
        tolerance: f64,
        max_revolutions: usize,
    },
}

impl Duration {
    /// Steady state within 0.1 % of each coordinate's range, in at most 200 revolutions.
    pub fn steady_state() -> Self {
        Duration::SteadyState {
            tolerance: 1e-3,
            max_revolutions: 200,
        }
    }
}

/// The most samples a revolution: one every 0.0036°. Beyond it a run's samples would not fit in
/// memory for a model of any size (each holds every coordinate and rate).
pub const MAX_SAMPLES_PER_REVOLUTION: usize = 100_000;

/// The most revolutions a run takes: days of computing for the largest models, and far beyond
/// any transient (a run's samples can be written out as it goes, so memory does not bound it).
pub const MAX_REVOLUTIONS: usize = 1_000_000;

/// Options of a [`Simulation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationOptions {
    pub duration: Duration,
    /// Samples per revolution of the motor, at uniform angle (360: one a degree), at most
    /// [`MAX_SAMPLES_PER_REVOLUTION`].
    pub samples_per_revolution: usize,
    /// The latest time the run may reach (s); `None` allows 20 times the time the requested
    /// revolutions would take at the starting speed. A motor that stalls ends the run there.
    pub time_limit: Option<f64>,
    /// Bounds on the perturbations beyond which the motion counts as diverged (an unstable
    /// model, or a fixed step beyond the integrator's stability limit, long before the numbers
    /// overflow): deflections of y, z and w (m), and station twists `φ_s − φ0` (rad).
    pub max_deflection: f64,
    pub max_twist: f64,
    /// The shortest step the integrator may take, as a fraction of a revolution's period at the
    /// starting speed (1e-14; the rounding of the time itself after some hundred revolutions): a
    /// step below it cannot carry the run through a revolution. The first step after each start
    /// of the integrator, an estimate rather than the step control's answer, is not held to it.
    pub min_step: f64,
    /// The most integrator steps within one revolution (100 000; the 16-BM at 600 rpm takes
    /// about 1700 with DOPRI5). A fixed step that makes a revolution at the starting speed
    /// longer is refused by [`Simulation::new`].
    pub max_steps_per_revolution: usize,
    /// The motor stalls when its speed stays below this fraction of the starting speed (0.01)
    /// for a revolution's time at the starting speed, or when it turns backwards.
    pub stall_fraction: f64,
    /// The motor runs away when its speed exceeds this multiple of the starting speed (100).
    pub runaway_factor: f64,
    /// The most contact events of one cam within a revolution (1000): a bilateral follower
    /// leaving its cam more often is an error (its contact force chatters about zero); a
    /// unilateral element's further switches in that revolution are stepped over as chatter.
    pub max_contact_events_per_revolution: usize,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            duration: Duration::Revolutions(1.0),
            samples_per_revolution: 360,
            time_limit: None,
            max_deflection: 1.0,
            max_twist: core::f64::consts::PI,
            min_step: 1e-14,
            max_steps_per_revolution: 100_000,
            stall_fraction: 0.01,
            runaway_factor: 100.0,
            max_contact_events_per_revolution: 1000,
        }
    }
}

/// The start the paper's method assumes: every shaft station (and the motor) at angle 0 turning
/// at `speed` (rad/s), every deflection and its rate 0.
pub fn rigid_rotation<D: Dim, M: System<D> + ?Sized>(model: &M, speed: f64) -> State<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut state = State::zeros(model.dim());
    for (i, coordinate) in coordinates_of(model).iter().enumerate() {
        if coordinate.is_shaft_angle() {
            state.qd[i] = speed;
        }
    }
    state
}

/// A motor angle (rad) as degrees within its revolution, [0, 360): the cam angle of the paper's
/// figures.
pub fn degrees_in_revolution(angle: f64) -> f64 {
    let degrees = angle.to_degrees() % 360.0;
    if degrees < 0.0 {
        degrees + 360.0
    } else {
        degrees
    }
}

/// Which sign changes an event reports.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    Either,
}

/// An event function of the state, type-erased so that events of any closure can sit together.
pub type EventFunction<'a, D> = Box<dyn Fn(f64, &OVector<f64, D>, &OVector<f64, D>) -> f64 + 'a>;

/// What the driver does where an event occurs, besides recording it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventAction {
    /// Nothing more: the run goes on.
    Record,
    /// End the run there, with the state at the event.
    Stop,
    /// The model's equations switch branch there (a kink or jump in the model, such as a contact
    /// law's switch): move the state to the event and restart the integrator from it.
    Switch,
}

/// A user event: where `function` changes sign in `direction`, located on the dense output, and
/// what the driver does there.
pub struct Event<'a, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    pub name: String,
    pub direction: Direction,
    pub action: EventAction,
    pub function: EventFunction<'a, D>,
}

impl<'a, D: Dim> Event<'a, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// An event that is recorded and does not stop the run.
    pub fn new(
        name: impl Into<String>,
        direction: Direction,
        function: impl Fn(f64, &OVector<f64, D>, &OVector<f64, D>) -> f64 + 'a,
    ) -> Self {
        Event {
            name: name.into(),
            direction,
            action: EventAction::Record,
            function: Box::new(function),
        }
    }

    /// The same event, ending the run where it occurs.
    pub fn stopping(self) -> Self {
        Event {
            action: EventAction::Stop,
            ..self
        }
    }

    /// The same event, where the run goes on from a restart of the integrator (see
    /// [`EventAction::Switch`]).
    pub fn switching(self) -> Self {
        Event {
            action: EventAction::Switch,
            ..self
        }
    }
}

/// A function of the state whose sign changes the driver locates.
#[derive(Clone, Copy, Debug)]
enum Watched {
    /// The contact force of a bilateral cam, reported both ways (see [`EventSource::Contact`]).
    ContactForce { cam: usize },
    /// The engagement margin of unilateral element `k` (see [`EventSource::Unilateral`]).
    Switch { k: usize },
    /// The user event at this index.
    User { index: usize },
}

/// The functions every run of `model` watches: the contact force of each bilateral cam, then
/// the engagement of each unilateral element. This is where the unilateral elements' switches
/// become events.
fn built_in_watches<D: Dim, M: System<D> + ?Sized>(model: &M) -> Vec<Watched>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let law = |cam| model.contact_laws().get(cam).copied().unwrap_or_default();
    (0..model.cams().len())
        .filter(|&cam| law(cam) == ContactLaw::Bilateral)
        .map(|cam| Watched::ContactForce { cam })
        .chain((0..model.switches().len()).map(|k| Watched::Switch { k }))
        .collect()
}

/// The shortest interval between two restarts at switches of one unilateral element, as a
/// fraction of a revolution at the motor's speed then. Switches closer than this (a follower
/// chattering on its cam) are recorded but stepped over, so that a run cannot stall on them.
const CHATTER_FLOOR: f64 = 1e-6;

/// A sign change located in a step, with what the driver does there.
#[derive(Clone, Copy, Debug)]
struct Located {
    /// Index into `Simulation::watched`.
    watch: usize,
    action: EventAction,
    crossing: Crossing,
}

/// What crossed zero.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventSource {
    /// The contact force of the bilateral cam of `branch` (built in, both directions): falling,
    /// the follower would leave the cam; rising, it would come back.
    Contact { branch: usize },
    /// A unilateral element of `branch` engaging (rising: the follower lands on its cam, the
    /// valve on its seat) or releasing (falling: it lifts off). The driver restarts the
    /// integrator there.
    Unilateral { branch: usize, element: Switch },
    /// The user event at this index, in the order they were added.
    User { index: usize },
}

/// One located sign change.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    pub source: EventSource,
    /// `Rising` or `Falling`.
    pub direction: Direction,
    pub t: f64,
    /// The motor angle φ0 at `t` (rad).
    pub angle: f64,
    /// For a unilateral element, the rate δ̇ of its compression then (m/s, positive closing in:
    /// the landing velocity).
    pub rate: Option<f64>,
    /// For a unilateral element, whether the driver stepped over the switch instead of
    /// restarting at it, because it came too soon after the last one (chattering).
    pub chatter: bool,
}

impl EventSource {
    /// The branch of a built-in event.
    pub fn branch(&self) -> Option<usize> {
        match *self {
            EventSource::Contact { branch } | EventSource::Unilateral { branch, .. } => {
                Some(branch)
            }
            EventSource::User { .. } => None,
        }
    }
}

impl Crossing {
    /// Whether this is a follower leaving its cam.
    pub fn is_contact_loss(&self) -> bool {
        let from_cam = match self.source {
            EventSource::Contact { .. } => true,
            EventSource::Unilateral { element, .. } => matches!(element, Switch::Contact { .. }),
            EventSource::User { .. } => false,
        };
        from_cam && self.direction == Direction::Falling
    }
}

/// The state at one sampled motor angle.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// The motor angle φ0 (rad) the sample was taken at.
    pub angle: f64,
    /// The time φ0 reached it.
    pub t: f64,
    pub q: OVector<f64, D>,
    pub qd: OVector<f64, D>,
    /// The accelerations `q̈` at the sample, from the equations of motion.
    pub qdd: OVector<f64, D>,
    /// The contact force of each cam (N), in the order of `System::cams`.
    pub contact_forces: Vec<f64>,
    /// The gap of each unilateral element (m, 0 while compressed), in the order of
    /// `System::switches`.
    pub gaps: Vec<f64>,
}

/// How a run ended.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Finish {
    /// The requested revolutions are done.
    Completed { revolutions: f64 },
    /// The last revolution repeated the one before within the tolerance.
    Steady { revolutions: usize, deviation: f64 },
    /// `max_revolutions` passed without a steady state; `deviation` (relative to the range, of
    /// coordinate `coordinate`) is how far the last two revolutions differed.
    NotSteady {
        revolutions: usize,
        deviation: f64,
        coordinate: usize,
    },
    /// A stopping user event occurred.
    Stopped { event: usize, t: f64 },
}

/// Why a run could not go on. The simulation keeps what it recorded before.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The integrator failed; `coordinate` names the coordinate its error refers to, and the
    /// message writes it by that name.
    #[error("{}", Named { error, coordinate: coordinate.as_deref() })]
    Integration {
        #[source]
        error: IntegrationError,
        coordinate: Option<String>,
    },
    /// The run reached its time limit `t` having turned `angle` of the `target` (rad) to run.
    #[error(
        "the run reached its time limit t = {t} s having turned {:.3}° of the {:.3}° to run",
        .angle.to_degrees(),
        .target.to_degrees()
    )]
    TimeLimit { t: f64, angle: f64, target: f64 },
    /// The motor's speed stayed below `threshold` (the options' `stall_fraction` of the starting
    /// speed, rad/s) from `since` to `t`, a revolution's time at the starting speed; it was
    /// `speed` then.
    #[error(
        "the motor stalled: its speed stayed below {threshold:.6e} rad/s from t = {since} s to \
         t = {t} s (a revolution's time at the starting speed), and is {speed:.6e} rad/s"
    )]
    Stalled {
        t: f64,
        speed: f64,
        since: f64,
        threshold: f64,
    },
    /// The motor turned backwards: its speed was `speed` (rad/s, not positive) at `t`.
    #[error("the motor stalled: its speed reversed to {speed:.6e} rad/s at t = {t} s")]
    Reversed { t: f64, speed: f64 },
    /// The motor's speed reached `speed` (rad/s) at `t`, beyond the options' `runaway_factor`
    /// times the starting speed `start`.
    #[error(
        "the motor ran away: its speed reached {speed:.6e} rad/s at t = {t} s, more than \
         {factor} times the starting {start:.6e} rad/s"
    )]
    Runaway {
        t: f64,
        speed: f64,
        start: f64,
        factor: f64,
    },
    /// The integrator's step `step` at `t` fell below `floor`, the options' `min_step` of
    /// `period` (a revolution's at the starting speed), held down by the error of `coordinate`.
    #[error(
        "the run cannot progress: the step {step:.3e} s at t = {t:.6e} s is below the floor \
         {floor:.3e} s (a revolution at the starting speed takes {period:.3e} s), held down by \
         the error of {coordinate}"
    )]
    StepTooSmall {
        t: f64,
        step: f64,
        floor: f64,
        period: f64,
        coordinate: String,
    },
    /// More than `steps` steps within one revolution by `t`. `limit` says what kept them short:
    /// the coordinate whose error held an adaptive step down, or, at a fixed step, the motor
    /// whose slowing made the revolution long.
    #[error(
        "the run cannot progress: more than {steps} steps within one revolution by t = {t} s \
         ({limit})"
    )]
    TooManySteps { t: f64, steps: usize, limit: String },
    /// A fixed step `step` (s) would take `steps` steps over a revolution at the starting speed,
    /// more than the options' `max_steps_per_revolution` (`allowed`).
    #[error(
        "the fixed step {step:e} s would take {steps:.3e} steps a revolution at the starting \
         speed, more than the {allowed} allowed"
    )]
    StepTooFine {
        step: f64,
        steps: f64,
        allowed: usize,
    },
    /// The bilateral follower of `branch` left its cam more than `losses` times within one
    /// revolution by `t`: its contact force chatters about zero.
    #[error(
        "the follower of branch {branch} left its cam more than {losses} times within one \
         revolution by t = {t} s: its contact force chatters about zero"
    )]
    EventStorm {
        t: f64,
        branch: usize,
        losses: usize,
    },
    /// A perturbation grew beyond the options' bounds, or a coordinate or rate (`<name>_dot`)
    /// turned non-finite: `coordinate` reached `value` at `t`.
    #[error(
        "the motion diverged: the perturbation of {coordinate} reached {value:e} at t = {t} s"
    )]
    Diverged {
        t: f64,
        coordinate: String,
        value: f64,
    },
    /// An option or the start is unusable; the text says which and why.
    #[error("invalid simulation options: {0}")]
    InvalidOptions(&'static str),
}

/// An integrator's error outside a run (building the integrator), naming no coordinate.
impl From<IntegrationError> for SimulationError {
    fn from(error: IntegrationError) -> Self {
        SimulationError::Integration {
            error,
            coordinate: None,
        }
    }
}

/// An integrator's error with its coordinate by name where the simulation knows it.
struct Named<'a> {
    error: &'a IntegrationError,
    coordinate: Option<&'a str>,
}

impl fmt::Display for Named<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.coordinate {
            Some(name) => self.error.describe(f, &name),
            None => write!(f, "{}", self.error),
        }
    }
}

/// Revolution-to-revolution differences of a perturbation below this (m or rad) count as none
/// in the steady-state test: a nanometre, a nanoradian.
pub const STEADY_FLOOR: f64 = 1e-9;

/// How finely the steady-state test takes the integration to resolve a quantity, relative to
/// the absolute value it is computed from (a station's angle for its twist, the motor speed for
/// itself): runs to rtol 1e-8 or tighter resolve it.
pub const ANGLE_RESOLUTION: f64 = 1e-7;

/// The revolution check of a steady-state run.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Repetition {
    deviation: f64,
    coordinate: usize,
}

/// A model, an integrator and a start, run over motor revolutions (see the module docs).
pub struct Simulation<'a, D: Dim, M: ?Sized, I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    model: &'a M,
    integrator: I,
    state: State<D>,
    options: SimulationOptions,
    /// The latest time the run may reach: the options' limit, or the default one counted from
    /// the start (fixed then, so that a run paused and resumed steps as one that is not).
    time_limit: f64,
    coordinates: Vec<NamedCoordinate>,
    events: Vec<Event<'a, D>>,
    /// The functions whose sign changes are located: the bilateral cams' contact forces, the
    /// unilateral elements' engagement, then the user events.
    watched: Vec<Watched>,
    /// The watched functions at `state`.
    values: Vec<f64>,
    /// The buffer the next step's event values go into (swapped with `values`).
    next_values: Vec<f64>,
    /// The samples kept: `samples[i]` is the run's sample `forgotten + i`.
    samples: Vec<Sample<D>>,
    /// How many of the first samples were let go by [`Simulation::forget_samples_before`].
    forgotten: usize,
    /// The gaps of the unilateral elements at the start (whether a seat held its valve then).
    start_gaps: Vec<f64>,
    crossings: Vec<Crossing>,
    /// Per unilateral element, the time of the last restart at one of its switches.
    last_restart: Vec<f64>,
    /// A switch located inside the last step, where the step is to be taken again to, and the
    /// watches crossed there.
    restart: Option<(f64, Vec<usize>)>,
    impacts: Vec<Impact>,
    /// Per unilateral element, its impact still in progress (index into `impacts`).
    open_impacts: Vec<Option<usize>>,
    /// φ0 at the start: sample k is taken at `angle0 + 2π k / S`.
    angle0: f64,
    /// Revolution boundaries passed so far.
    revolutions: usize,
    last_repetition: Option<Repetition>,
    finish: Option<Finish>,
    /// The motor's speed at the start (rad/s) and a revolution's period at it (s): the scales of
    /// the progress guards.
    start_speed: f64,
    period: f64,
    /// The integrator's accepted steps at the start, then at each revolution boundary.
    boundary_steps: Vec<usize>,
    /// Per watched function, its contact events in the current revolution (see
    /// [`SimulationOptions::max_contact_events_per_revolution`]).
    events_in_revolution: Vec<usize>,
    /// Since when the motor has turned slower than the stall threshold.
    slow_since: Option<f64>,
    /// The time at which the last run failed.
    failed_at: Option<f64>,
    /// Whether the integrator starts afresh at the next step (at the start, after a switch).
    fresh_start: bool,
}

impl<'a, D: Dim, M: System<D> + ?Sized, I: Integrator<D>> Simulation<'a, D, M, I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Checks the options and the start (the motor must turn forward) and takes the first
    /// sample.
    pub fn new(
        model: &'a M,
        integrator: I,
        start: State<D>,
        options: SimulationOptions,
    ) -> Result<Self, SimulationError> {
        let invalid = |why| Err(SimulationError::InvalidOptions(why));
        if !(1..=MAX_SAMPLES_PER_REVOLUTION).contains(&options.samples_per_revolution) {
            return invalid("samples_per_revolution must be from 1 to 100000");
        }
        match options.duration {
            Duration::Revolutions(k) if !(k > 0.0 && k <= MAX_REVOLUTIONS as f64) => {
                return invalid("the number of revolutions must be positive and at most 1000000")
            }
            Duration::SteadyState { tolerance, .. } if !(tolerance > 0.0 && tolerance < 1.0) => {
                return invalid("the steady-state tolerance must lie in (0, 1)")
            }
            Duration::SteadyState {
                max_revolutions, ..
            } if !(2..=MAX_REVOLUTIONS).contains(&max_revolutions) => {
                return invalid("a steady state needs max_revolutions from 2 to 1000000")
            }
            _ => {}
        }
        if !(options.max_deflection > 0.0 && options.max_twist > 0.0) {
            return invalid("max_deflection and max_twist must be positive");
        }
        if !(options.min_step >= 0.0 && options.min_step < 1.0) {
            return invalid("min_step must lie in [0, 1)");
        }
        if options.max_steps_per_revolution == 0 || options.max_contact_events_per_revolution == 0 {
            return invalid(
                "max_steps_per_revolution and max_contact_events_per_revolution must be positive",
            );
        }
        if !(options.stall_fraction >= 0.0 && options.stall_fraction < 1.0) {
            return invalid("stall_fraction must lie in [0, 1)");
        }
        if options.runaway_factor.is_nan() || options.runaway_factor <= 1.0 {
            return invalid("runaway_factor must be above 1");
        }
        if matches!(options.time_limit, Some(limit) if limit.is_nan() || limit <= start.t) {
            return invalid("the time limit must lie after the start");
        }
        if start.q.is_empty() {
            return invalid("the model has no coordinates");
        }
        if !start.q.iter().chain(start.qd.iter()).all(|x| x.is_finite()) || !start.t.is_finite() {
            return invalid("the start must be finite");
        }
        if start.qd[0] <= 0.0 {
            return invalid("the motor must turn forward at the start (phi0_dot > 0)");
        }
        let revolutions = match options.duration {
            Duration::Revolutions(k) => k,
            Duration::SteadyState {
                max_revolutions, ..
            } => max_revolutions as f64,
        };
        let start_speed = start.qd[0];
        let period = TAU / start_speed;
        if let Some(step) = integrator.fixed_step() {
            let steps = period / step;
            if steps > options.max_steps_per_revolution as f64 {
                return Err(SimulationError::StepTooFine {
                    step,
                    steps,
                    allowed: options.max_steps_per_revolution,
                });
            }
        }
        let time_limit = options
            .time_limit
            .unwrap_or(start.t + 20.0 * revolutions * period);
        let boundary_steps = alloc::vec![integrator.stats().accepted];
        let coordinates = coordinates_of(model);
        let watched = built_in_watches(model);
        let mut simulation = Simulation {
            time_limit,
            model,
            integrator,
            angle0: start.q[0],
            state: start,
            options,
            coordinates,
            events: Vec::new(),
            watched,
            values: Vec::new(),
            next_values: Vec::new(),
            samples: Vec::new(),
            forgotten: 0,
            start_gaps: Vec::new(),
            crossings: Vec::new(),
            last_restart: alloc::vec![f64::NEG_INFINITY; model.switches().len()],
            restart: None,
            impacts: Vec::new(),
            open_impacts: alloc::vec![None; model.switches().len()],
            revolutions: 0,
            last_repetition: None,
            finish: None,
            start_speed,
            period,
            boundary_steps,
            events_in_revolution: Vec::new(),
            slow_since: None,
            failed_at: None,
            fresh_start: true,
        };
        simulation.events_in_revolution = alloc::vec![0; simulation.watched.len()];
        simulation.values = simulation.event_values(&simulation.state);
        let first = simulation.sample(simulation.angle0, &simulation.state);
        simulation.start_gaps = first.gaps.clone();
        simulation.samples.push(first);
        Ok(simulation)
    }

    /// Adds a user event (before [`Simulation::run`]).
    pub fn with_event(mut self, event: Event<'a, D>) -> Self {
        self.watched.push(Watched::User {
            index: self.events.len(),
        });
        self.events.push(event);
        self.events_in_revolution.push(0);
        self.values = self.event_values(&self.state);
        self
    }

    pub fn coordinates(&self) -> &[NamedCoordinate] {
        &self.coordinates
    }

    /// The samples kept: all of them, unless [`Simulation::forget_samples_before`] let the
    /// first ones go.
    pub fn samples(&self) -> &[Sample<D>] {
        &self.samples
    }

    /// How many samples the run has taken, those forgotten included: the next one is the run's
    /// sample `sample_count()`.
    pub fn sample_count(&self) -> usize {
        self.forgotten + self.samples.len()
    }

    /// The samples kept from the run's sample `first` on (all kept ones when `first` was
    /// forgotten).
    pub fn samples_from(&self, first: usize) -> &[Sample<D>] {
        &self.samples[first.saturating_sub(self.forgotten).min(self.samples.len())..]
    }

    /// Lets go of the samples before the run's sample `index`, except those the summary's
    /// window and the steady-state check still need (the last complete revolution and the
    /// one under way), so that a run whose samples are written out as it goes keeps its memory
    /// flat however many revolutions it runs.
    pub fn forget_samples_before(&mut self, index: usize) {
        let s = self.options.samples_per_revolution;
        let needed_from = (self.sample_count() / s).saturating_sub(1) * s;
        let until = index.min(needed_from);
        if until > self.forgotten {
            self.samples.drain(..until - self.forgotten);
            self.forgotten = until;
        }
    }

    /// Every located sign change, in time order.
    pub fn crossings(&self) -> &[Crossing] {
        &self.crossings
    }

    /// The current state: at the end of the run, exactly at its last motor angle (or event).
    pub fn state(&self) -> &State<D> {
        &self.state
    }

    pub fn integrator(&self) -> &I {
        &self.integrator
    }

    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// How far the last complete revolution departs from the one before, relative to the ranges
    /// (the steady-state test's deviation, see [`Duration::SteadyState`]): what a run to a
    /// steady state must bring below its tolerance. `None` before two revolutions are complete,
    /// and for a run of a set number of revolutions, which does not compare them.
    pub fn steady_deviation(&self) -> Option<f64> {
        self.last_repetition.map(|r| r.deviation)
    }

    /// How the last run ended; `None` before one has ended.
    pub fn finish(&self) -> Option<Finish> {
        self.finish
    }

    pub fn model(&self) -> &'a M {
        self.model
    }

    /// The motor angle φ0 at the start (rad): sample `k` is at `start_angle + 2π k / S`.
    pub fn start_angle(&self) -> f64 {
        self.angle0
    }

    /// The samples of the last complete revolution once two or more are complete, else all of
    /// them (none is forgotten before two are complete): what the summary describes. A run from the rigid rotation starts with its
    /// followers unloaded; the last revolution is the one the start disturbs least.
    pub fn window(&self) -> &[Sample<D>] {
        let (from, to) = self.window_range();
        &self.samples[from..to]
    }

    /// The time span of [`Simulation::window`]: from its first sample to the next sample (or
    /// the end of the run).
    pub fn window_span(&self) -> (f64, f64) {
        let (from, to) = self.window_range();
        let start = self.samples.get(from).map_or(self.state.t, |s| s.t);
        let end = self.samples.get(to).map_or(self.state.t, |s| s.t);
        (start, end)
    }

    /// The integrator's accepted steps over [`Simulation::window`]: between the revolution
    /// boundaries around it, or since the start.
    fn window_steps(&self) -> usize {
        let s = self.options.samples_per_revolution;
        let complete = self.sample_count() / s;
        let at = |boundary: usize| self.boundary_steps.get(boundary).copied();
        let now = self.integrator.stats().accepted;
        let (from, to) = if complete >= 2 {
            (at(complete - 1), at(complete))
        } else {
            (at(0), Some(now))
        };
        to.unwrap_or(now).saturating_sub(from.unwrap_or(0))
    }

    fn window_range(&self) -> (usize, usize) {
        let s = self.options.samples_per_revolution;
        let complete = self.sample_count() / s;
        if complete >= 2 {
            (
                (complete - 1) * s - self.forgotten,
                complete * s - self.forgotten,
            )
        } else {
            (0, self.samples.len())
        }
    }

    /// Runs to the end of the duration (or to a stopping event).
    pub fn run(&mut self) -> Result<Finish, SimulationError> {
        loop {
            if let Some(finish) = self.run_revolutions(usize::MAX)? {
                return Ok(finish);
            }
        }
    }

    /// Runs on until `count` more revolution boundaries have passed (`None`: the run goes on
    /// at the next call, exactly as [`Simulation::run`] would have gone on) or the run ends
    /// (`Some`). A caller that must answer in between (a Python interpreter honouring Ctrl-C)
    /// runs a revolution at a time.
    pub fn run_revolutions(&mut self, count: usize) -> Result<Option<Finish>, SimulationError> {
        if let Some(finish) = self.finish {
            return Ok(Some(finish));
        }
        let run = self.advance(count);
        if run.is_err() {
            self.failed_at = Some(self.state.t);
        }
        run
    }

    /// The time at which the last run failed, if it did: what the simulation recorded last may
    /// be the failure's rather than the motion's.
    pub fn failed_at(&self) -> Option<f64> {
        self.failed_at
    }

    /// [`Simulation::run_revolutions`], failing where it fails.
    fn advance(&mut self, count: usize) -> Result<Option<Finish>, SimulationError> {
        let pause_at = self.revolutions.saturating_add(count);
        let time_limit = self.time_limit;
        let can_switch = self
            .watched
            .iter()
            .any(|&watched| self.meaning(watched).2 == EventAction::Switch);
        loop {
            let (t0, phi0_start) = (self.state.t, self.state.q[0]);
            // Kept to take the step again if it runs across a switch.
            let start = can_switch.then(|| self.state.clone());
            let outcome = self
                .integrator
                .step(self.model, &mut self.state, time_limit)
                .map_err(|error| self.integration_error(error))?;
            self.check_bounds()?;
            self.check_motor(t0)?;
            self.check_steps(t0, outcome)?;
            let mut values = core::mem::take(&mut self.next_values);
            self.fill_event_values(&self.state, &mut values);
            let finish = self.after_step(t0, phi0_start, values);
            self.check_event_storm()?;
            if let Some(finish) = finish {
                self.finish = Some(finish);
                return Ok(Some(finish));
            }
            if let (Some(start), Some(restart)) = (start, self.restart.take()) {
                self.step_to_switch(start, restart)?;
            }
            if outcome == StepOutcome::ReachedEnd {
                return Err(SimulationError::TimeLimit {
                    t: self.state.t,
                    angle: self.state.q[0] - self.angle0,
                    target: self.target_angle() - self.angle0,
                });
            }
            if self.revolutions >= pause_at {
                return Ok(None);
            }
        }
    }

    /// The motor angle at which the run ends, as far as it is known now.
    fn target_angle(&self) -> f64 {
        match self.options.duration {
            Duration::Revolutions(k) => self.angle0 + TAU * k,
            Duration::SteadyState {
                max_revolutions, ..
            } => self.angle0 + TAU * max_revolutions as f64,
        }
    }

    /// Whether the state is finite and within the perturbation bounds.
    fn check_bounds(&self) -> Result<(), SimulationError> {
        let diverged = |coordinate: String, value| SimulationError::Diverged {
            t: self.state.t,
            coordinate,
            value,
        };
        for (i, coordinate) in self.coordinates.iter().enumerate() {
            if !self.state.q[i].is_finite() {
                return Err(diverged(coordinate.name.clone(), self.state.q[i]));
            }
            if !self.state.qd[i].is_finite() {
                return Err(diverged(
                    alloc::format!("{}_dot", coordinate.name),
                    self.state.qd[i],
                ));
            }
            let bound = match coordinate.layout.kind {
                Kind::Motor => continue,
                Kind::Station => self.options.max_twist,
                Kind::Main | Kind::Additional | Kind::Bending => self.options.max_deflection,
            };
            let value = perturbation(&self.coordinates, i, &self.state.q).unwrap_or(0.0);
            if !value.is_finite() || libm::fabs(value) > bound {
                return Err(diverged(coordinate.name.clone(), value));
            }
        }
        Ok(())
    }

    /// Whether the motor, after the step from `t0`, still turns forward, faster than the stall
    /// threshold (or not for longer than a revolution's time at the starting speed), and not
    /// beyond the runaway bound.
    fn check_motor(&mut self, t0: f64) -> Result<(), SimulationError> {
        let (t, speed) = (self.state.t, self.state.qd[0]);
        if speed <= 0.0 {
            return Err(SimulationError::Reversed { t, speed });
        }
        let factor = self.options.runaway_factor;
        if speed > factor * self.start_speed {
            return Err(SimulationError::Runaway {
                t,
                speed,
                start: self.start_speed,
                factor,
            });
        }
        let threshold = self.options.stall_fraction * self.start_speed;
        if speed >= threshold {
            self.slow_since = None;
            return Ok(());
        }
        let since = *self.slow_since.get_or_insert(t0);
        if t - since >= self.period {
            return Err(SimulationError::Stalled {
                t,
                speed,
                since,
                threshold,
            });
        }
        Ok(())
    }

    /// Whether the step just taken from `t0` keeps the run progressing: not below the step
    /// floor (unless clamped onto the time limit, or the first of a start), and not one too many
    /// in its revolution.
    fn check_steps(&mut self, t0: f64, outcome: StepOutcome) -> Result<(), SimulationError> {
        let first = core::mem::replace(&mut self.fresh_start, false);
        let limiting = self
            .integrator
            .limiting_coordinate()
            .and_then(|i| self.coordinates.get(i));
        let step = self.state.t - t0;
        let floor = self.options.min_step * self.period;
        if outcome == StepOutcome::Advanced && step < floor && !first {
            return Err(SimulationError::StepTooSmall {
                t: t0,
                step,
                floor,
                period: self.period,
                coordinate: limiting.map_or_else(|| String::from("phi0"), |c| c.name.clone()),
            });
        }
        let since_boundary = self.boundary_steps.last().copied().unwrap_or(0);
        let steps = self
            .integrator
            .stats()
            .accepted
            .saturating_sub(since_boundary);
        let allowed = self.options.max_steps_per_revolution;
        if steps <= allowed {
            return Ok(());
        }
        let limit = match limiting {
            Some(c) => alloc::format!(
                "the adaptive step, {step:e} s, held down by the error of {}",
                c.name
            ),
            None => alloc::format!(
                "at a fixed step of {step:e} s, with the motor phi0 slowed to {:.6e} rad/s",
                self.state.qd[0]
            ),
        };
        Err(SimulationError::TooManySteps {
            t: self.state.t,
            steps: allowed,
            limit,
        })
    }

    /// Whether a bilateral follower left its cam more often in this revolution than the options
    /// allow.
    fn check_event_storm(&self) -> Result<(), SimulationError> {
        let allowed = self.options.max_contact_events_per_revolution;
        for (&watched, &count) in self.watched.iter().zip(&self.events_in_revolution) {
            if let (Watched::ContactForce { .. }, true) = (watched, count > allowed) {
                let (source, ..) = self.meaning(watched);
                return Err(SimulationError::EventStorm {
                    t: self.state.t,
                    branch: source.branch().unwrap_or(0),
                    losses: allowed,
                });
            }
        }
        Ok(())
    }

    fn integration_error(&self, error: IntegrationError) -> SimulationError {
        let coordinate = error
            .coordinate()
            .and_then(|i| self.coordinates.get(i))
            .map(|c| c.name.clone());
        SimulationError::Integration { error, coordinate }
    }

    fn event_values(&self, state: &State<D>) -> Vec<f64> {
        let mut values = Vec::new();
        self.fill_event_values(state, &mut values);
        values
    }

    /// The watched functions at `state` into `values`, reusing its storage.
    fn fill_event_values(&self, state: &State<D>, values: &mut Vec<f64>) {
        values.clear();
        values.extend(
            self.watched
                .iter()
                .map(|&watched| self.watched_value(watched, state.t, &state.q, &state.qd)),
        );
    }

    fn watched_value(
        &self,
        watched: Watched,
        t: f64,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
    ) -> f64 {
        match watched {
            Watched::ContactForce { cam } => self.model.contact_force(cam, q, qd),
            Watched::Switch { k } => self.model.engagement(k, q, qd).margin(),
            Watched::User { index } => (self.events[index].function)(t, q, qd),
        }
    }

    /// What a sign change of a watched function is, the directions it counts in, and what the
    /// driver does there.
    fn meaning(&self, watched: Watched) -> (EventSource, Direction, EventAction) {
        match watched {
            Watched::ContactForce { cam } => (
                EventSource::Contact {
                    branch: self.model.cam_branches().get(cam).copied().unwrap_or(0),
                },
                Direction::Either,
                EventAction::Record,
            ),
            Watched::Switch { k } => {
                let element = self.model.switches()[k];
                (
                    EventSource::Unilateral {
                        branch: self
                            .model
                            .cam_branches()
                            .get(element.cam())
                            .copied()
                            .unwrap_or(0),
                        element,
                    },
                    Direction::Either,
                    EventAction::Switch,
                )
            }
            Watched::User { index } => (
                EventSource::User { index },
                self.events[index].direction,
                self.events[index].action,
            ),
        }
    }

    fn sample(&self, angle: f64, state: &State<D>) -> Sample<D> {
        let cams = self.model.cams().len();
        let mut qdd = state.qd.clone();
        self.model
            .acceleration(state.t, &state.q, &state.qd, &mut qdd);
        Sample {
            angle,
            t: state.t,
            q: state.q.clone(),
            qd: state.qd.clone(),
            qdd,
            contact_forces: (0..cams)
                .map(|cam| self.model.contact_force(cam, &state.q, &state.qd))
                .collect(),
            gaps: (0..self.model.switches().len())
                .map(|k| self.model.engagement(k, &state.q, &state.qd).gap())
                .collect(),
        }
    }

    /// The state on the last step's dense output.
    fn dense_state(&self, t: f64) -> Option<State<D>> {
        let (q, qd) = self.integrator.dense(t)?;
        Some(State { t, q, qd })
    }

    /// Where φ0 reaches `angle` in `[t_lo, t1]`, given φ0(t_lo) ≤ angle ≤ φ0(t1).
    fn angle_time(&self, angle: f64, (t_lo, phi_lo): (f64, f64), t1: f64) -> Option<f64> {
        roots::sign_change(
            |t| self.integrator.dense(t).map(|(q, _)| q[0] - angle),
            (t_lo, phi_lo - angle),
            (t1, self.state.q[0] - angle),
        )
    }

    /// Everything that happened in the step just taken from `t0` (`values`: the watched
    /// functions at its end): event crossings, samples, revolution boundaries, and whether the
    /// run ends in it, with the state then moved back to where it ends; or, at a switch, to the
    /// switch, where the next step restarts the integrator.
    fn after_step(&mut self, t0: f64, phi0_start: f64, values: Vec<f64>) -> Option<Finish> {
        let t1 = self.state.t;
        let mut located = self.step_crossings(t0, &values);
        self.floor_chatter(&mut located);
        // The step's dense output holds up to the first stop or switch, no further.
        let cut = located
            .iter()
            .find(|l| l.action != EventAction::Record)
            .copied();
        let t_cut = cut.map_or(f64::INFINITY, |l| l.crossing.t);

        // Samples, revolution boundaries and the end, in angle order. Positions along the run
        // are counted in ticks of one sample, so that a boundary and the sample on it are the
        // same number.
        let s = self.options.samples_per_revolution;
        let end_tick = match self.options.duration {
            Duration::Revolutions(k) => Some(k * s as f64),
            Duration::SteadyState { .. } => None,
        };
        let mut lower = (t0, phi0_start);
        let mut finish = None;
        loop {
            let sample_tick = self.sample_count() as f64;
            let boundary_tick = ((self.revolutions + 1) * s) as f64;
            let tick = end_tick.map_or(sample_tick, |end| end.min(sample_tick));
            let angle = self.angle0 + TAU * tick / s as f64;
            if angle > self.state.q[0] {
                break;
            }
            let Some(t) = self.angle_time(angle, lower, t1) else {
                break;
            };
            if t > t_cut {
                break;
            }
            lower = (t, angle);
            if end_tick == Some(tick) {
                finish = Some((
                    t,
                    Finish::Completed {
                        revolutions: tick / s as f64,
                    },
                ));
                break;
            }
            let at = self.dense_state(t).unwrap_or_else(|| self.state.clone());
            let sample = self.sample(angle, &at);
            self.samples.push(sample);
            if tick == boundary_tick {
                self.revolutions += 1;
                self.boundary_steps.push(self.integrator.stats().accepted);
                self.events_in_revolution.fill(0);
                if let Some(done) = self.check_repetition() {
                    // The boundary's sample opens a revolution that will not run.
                    self.samples.pop();
                    finish = Some((t, done));
                    break;
                }
            }
        }

        // A stop at the time of the cut ends the run, whichever watch sorted first.
        let stop = located
            .iter()
            .find(|l| l.action == EventAction::Stop && l.crossing.t <= t_cut)
            .and_then(|l| match self.watched[l.watch] {
                Watched::User { index } => {
                    let t = l.crossing.t;
                    Some((t, Finish::Stopped { event: index, t }))
                }
                Watched::ContactForce { .. } | Watched::Switch { .. } => None,
            });
        let finish = finish.or(stop);
        let t_end = finish.map_or(t_cut, |(t, _)| t);
        located.retain(|l| l.crossing.t <= t_end);
        self.next_values = core::mem::replace(&mut self.values, values);
        if t_end < t1 {
            if let Some(at) = self.dense_state(t_end) {
                self.state = at;
                self.values = self.event_values(&self.state);
            }
        }
        // Moved to a switch inside the step, the state is a new start for the integrator; at a
        // switch on the step's end it is where the step ended, and the next step starts from an
        // acceleration evaluated there all the same.
        if finish.is_none() && cut.is_some_and(|l| l.action == EventAction::Switch) {
            let crossed: Vec<usize> = located
                .iter()
                .filter(|l| l.crossing.t == t_end)
                .map(|l| l.watch)
                .collect();
            self.restart_on(&crossed);
            self.fresh_start = true;
            if t_end < t1 {
                self.restart = Some((t_end, crossed));
            }
        }
        let crossings: Vec<Crossing> = located.into_iter().map(|l| l.crossing).collect();
        self.track_impacts(&crossings);
        self.crossings.extend(crossings);
        finish.map(|(_, finish)| finish)
    }

    /// The sign changes of the watched functions in the step `[t0, state.t]`, by time.
    fn step_crossings(&self, t0: f64, values: &[f64]) -> Vec<Located> {
        let mut found = Vec::new();
        for (watch, (&before, &after)) in self.values.iter().zip(values).enumerate() {
            let direction = if before > 0.0 && after <= 0.0 {
                Direction::Falling
            } else if before < 0.0 && after >= 0.0 {
                Direction::Rising
            } else {
                continue;
            };
            let watched = self.watched[watch];
            let (source, wanted, action) = self.meaning(watched);
            if wanted != Direction::Either && wanted != direction {
                continue;
            }
            let value_at = |t: f64| {
                let (q, qd) = self.integrator.dense(t)?;
                Some(self.watched_value(watched, t, &q, &qd))
            };
            let Some(t) = roots::sign_change(value_at, (t0, before), (self.state.t, after)) else {
                continue;
            };
            let at = self.integrator.dense(t);
            let angle = at.as_ref().map_or(self.state.q[0], |(q, _)| q[0]);
            let rate = match (watched, &at) {
                (Watched::Switch { k }, Some((q, qd))) => {
                    Some(self.model.engagement(k, q, qd).rate)
                }
                _ => None,
            };
            found.push(Located {
                watch,
                action,
                crossing: Crossing {
                    source,
                    direction,
                    t,
                    angle,
                    rate,
                    chatter: false,
                },
            });
        }
        found.sort_by(|a, b| a.crossing.t.total_cmp(&b.crossing.t));
        found
    }

    /// The restart is on every surface crossed at the switch: rounding must not make the next
    /// step find them crossed again (and restart there forever).
    fn restart_on(&mut self, crossed: &[usize]) {
        for &watch in crossed {
            self.values[watch] = 0.0;
        }
    }

    /// Takes the step from `start` again, now to the switch at `t` located inside it: the step
    /// that found the switch ran across the kink in the forces, this one stops at it.
    fn step_to_switch(
        &mut self,
        start: State<D>,
        (t, crossed): (f64, Vec<usize>),
    ) -> Result<(), SimulationError> {
        let mut state = start;
        while state.t < t {
            self.integrator
                .step(self.model, &mut state, t)
                .map_err(|error| self.integration_error(error))?;
        }
        self.state = state;
        self.values = self.event_values(&self.state);
        self.restart_on(&crossed);
        Ok(())
    }

    /// Counts the contact events of the step: each loss of a bilateral contact, each switch of a
    /// unilateral element. Switches of a unilateral element that come within [`CHATTER_FLOOR`]
    /// of its last restart, or beyond the options' events of a revolution, are recorded but not
    /// restarted at.
    fn floor_chatter(&mut self, located: &mut [Located]) {
        let floor = CHATTER_FLOOR * TAU / self.state.qd[0].abs();
        let allowed = self.options.max_contact_events_per_revolution;
        for l in located.iter_mut() {
            let count = &mut self.events_in_revolution[l.watch];
            let k = match self.watched[l.watch] {
                Watched::ContactForce { .. } if l.crossing.is_contact_loss() => {
                    *count += 1;
                    continue;
                }
                Watched::Switch { k } => k,
                Watched::ContactForce { .. } | Watched::User { .. } => continue,
            };
            *count += 1;
            if l.crossing.t - self.last_restart[k] < floor || *count > allowed {
                l.action = EventAction::Record;
                l.crossing.chatter = true;
            } else {
                self.last_restart[k] = l.crossing.t;
            }
        }
    }

    /// After a revolution boundary of a steady-state run: whether the run ends here.
    fn check_repetition(&mut self) -> Option<Finish> {
        let Duration::SteadyState {
            tolerance,
            max_revolutions,
        } = self.options.duration
        else {
            return None;
        };
        let r = self.revolutions;
        if r < 2 {
            return None;
        }
        let s = self.options.samples_per_revolution;
        let revolution =
            |k: usize| &self.samples[k * s - self.forgotten..(k + 1) * s - self.forgotten];
        let repetition = self.repetition(revolution(r - 2), revolution(r - 1), tolerance);
        self.last_repetition = Some(repetition);
        if repetition.deviation <= tolerance {
            Some(Finish::Steady {
                revolutions: r,
                deviation: repetition.deviation,
            })
        } else if r >= max_revolutions {
            Some(Finish::NotSteady {
                revolutions: r,
                deviation: repetition.deviation,
                coordinate: repetition.coordinate,
            })
        } else {
            None
        }
    }

    /// How far revolution `now` departs from `before`, sample by sample: the motor's speed,
    /// and every other coordinate's perturbation (the positions at every sampled angle; their
    /// rates then repeat to the sampling's resolution, and a stiff mode's rate amplifies the
    /// integration noise of a position beyond any useful tolerance). Each quantity's largest
    /// difference counts against the range it sweeps in `now`, or against its noise floor over
    /// `tolerance` where that is larger; the worst over all.
    fn repetition(&self, before: &[Sample<D>], now: &[Sample<D>], tolerance: f64) -> Repetition {
        let mut worst = Repetition {
            deviation: 0.0,
            coordinate: 0,
        };
        for i in 0..self.coordinates.len() {
            // (value, the absolute quantity it is resolved against)
            let series = |samples: &[Sample<D>]| -> Vec<(f64, f64)> {
                samples
                    .iter()
                    .map(|s| match perturbation(&self.coordinates, i, &s.q) {
                        Some(p) => (p, s.q[i]),
                        None => (s.qd[0], s.qd[0]),
                    })
                    .collect()
            };
            let (old, new) = (series(before), series(now));
            let (lo, hi, big) = new.iter().fold(
                (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64),
                |(lo, hi, big), &(x, absolute)| {
                    (lo.min(x), hi.max(x), big.max(libm::fabs(absolute)))
                },
            );
            // A twist is the difference of two absolute angles that the integration resolves to
            // about their size times its tolerance; a deflection to a nanometre. Differences
            // below that floor count as none, whatever the range (a motion settling to a
            // constant has no range to compare with).
            let floor = STEADY_FLOOR.max(ANGLE_RESOLUTION * big);
            let scale = (hi - lo).max(floor / tolerance).max(f64::MIN_POSITIVE);
            let difference = old
                .iter()
                .zip(&new)
                .map(|(a, b)| libm::fabs(a.0 - b.0))
                .fold(0.0, f64::max);
            let deviation = difference / scale;
            if deviation > worst.deviation || deviation.is_nan() {
                worst = Repetition {
                    deviation,
                    coordinate: i,
                };
            }
        }
        worst
    }
}
