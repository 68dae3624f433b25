//! The simulation driver against independent truth: closed-form event times, energy balance of
//! the free undamped 16-BM, the quasi-static separation angle of a follower, a steady state that
//! repeats when run on, and the generated model against DynamicModel.

use std::f64::consts::{PI, TAU};

use nbm_runtime::coordinate::{Coordinate, Kind};
use nbm_runtime::integrate::{
    default_atol, AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha,
    GeneralizedAlphaOptions, IntegrationError, Integrator, Rk4, State, Stepping,
};
use nbm_runtime::nalgebra::{Const, Dyn, SVector};
use nbm_runtime::position::Cam;
use nbm_runtime::simulate::{
    rigid_rotation, Crossing, Direction, Duration, Event, EventSource, Finish, Sample, Simulation,
    SimulationError, SimulationOptions,
};
use nbm_runtime::{DynamicModel, Jacobians, Matrices, Model, PositionLaw, System};
use nbm_testkit::models::Camshaft16;
use nbm_testkit::oracle::largest_sample_difference;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");
const RPM_600: f64 = 600.0 * TAU / 60.0;

fn dopri(rtol: f64) -> Dopri5Options {
    Dopri5Options {
        rtol,
        atol: default_atol(rtol),
        max_steps: usize::MAX,
        ..Default::default()
    }
}

fn revolutions(k: f64, samples: usize) -> SimulationOptions {
    SimulationOptions {
        duration: Duration::Revolutions(k),
        samples_per_revolution: samples,
        ..Default::default()
    }
}

/// A motor turning freely at constant speed and an oscillator `x″ = −ω² x` beside it, whose
/// displacement doubles as the contact force of a cam on branch 1: every zero crossing is at
/// `t = (k + ½) π / ω`.
struct Oscillator {
    omega: f64,
    cams: [Cam; 1],
    /// From this time on the acceleration is NaN (a model that breaks down).
    breaks_at: f64,
}

impl Oscillator {
    fn new(omega: f64) -> Self {
        Oscillator {
            omega,
            cams: [Cam::new(&PositionLaw::Linear { ratio: 0.0 }, 0.0).unwrap()],
            breaks_at: f64::INFINITY,
        }
    }
}

impl Model<2> for Oscillator {
    fn coordinates(&self) -> [&'static str; 2] {
        ["phi0", "y1"]
    }
    fn layout(&self) -> [Coordinate; 2] {
        let follower = Coordinate {
            kind: Kind::Main,
            branch: 1,
            index: 1,
            count: 1,
        };
        [Coordinate::MOTOR, follower]
    }
    fn residual(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        qdd: &SVector<f64, 2>,
        r: &mut SVector<f64, 2>,
    ) {
        r[0] = qdd[0];
        r[1] = qdd[1] + self.omega * self.omega * q[1];
    }
    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        qdd: &mut SVector<f64, 2>,
    ) {
        qdd[0] = 0.0;
        qdd[1] = if t >= self.breaks_at {
            f64::NAN
        } else {
            -self.omega * self.omega * q[1]
        };
    }
    fn matrices(
        &self,
        _t: f64,
        _q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        out: &mut Matrices<2>,
    ) {
        *out = Matrices::zeros();
        out.mj[(0, 0)] = 1.0;
        out.mj[(1, 1)] = 1.0;
        out.mc[(1, 1)] = self.omega * self.omega;
    }
    fn jacobians(
        &self,
        _t: f64,
        _q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        _qdd: &SVector<f64, 2>,
        out: &mut Jacobians<2>,
    ) {
        *out = Jacobians::zeros();
        out.dr_dqdd[(0, 0)] = 1.0;
        out.dr_dqdd[(1, 1)] = 1.0;
        out.dr_dq[(1, 1)] = self.omega * self.omega;
    }
    fn energy(&self, q: &SVector<f64, 2>, qd: &SVector<f64, 2>) -> f64 {
        0.5 * (qd[0] * qd[0] + qd[1] * qd[1] + self.omega * self.omega * q[1] * q[1])
    }
    fn cams(&self) -> &[Cam] {
        &self.cams
    }
    fn cam_branches(&self) -> &[usize] {
        &[1]
    }
    fn contact_force(&self, cam: usize, q: &SVector<f64, 2>, _qd: &SVector<f64, 2>) -> f64 {
        if cam == 0 {
            q[1]
        } else {
            f64::NAN
        }
    }
}

fn oscillator_start() -> State<Const<2>> {
    State {
        t: 0.0,
        q: SVector::from([0.0, 1.0]),
        qd: SVector::from([TAU, 0.0]),
    }
}

#[test]
fn events_are_located_within_a_nanosecond_in_both_directions() {
    let omega = 7.3;
    let model = Oscillator::new(omega);
    let integrator = Dopri5::new(Const, dopri(1e-10)).unwrap();
    // At φ̇0 = 2π the revolutions are seconds: five of them hold 11 crossings.
    let mut simulation =
        Simulation::new(&model, integrator, oscillator_start(), revolutions(5.0, 36))
            .unwrap()
            .with_event(Event::new("x rising", Direction::Rising, |_, q, _| q[1]))
            .with_event(Event::new("x falling", Direction::Falling, |_, q, _| q[1]));
    assert_eq!(
        simulation.run().unwrap(),
        Finish::Completed { revolutions: 5.0 }
    );
    let crossings = simulation.crossings();
    let expected: Vec<f64> = (0..)
        .map(|k| (k as f64 + 0.5) * PI / omega)
        .take_while(|&t| t < 5.0)
        .collect();
    assert_eq!(expected.len(), 12);
    for source in [
        EventSource::Contact { branch: 1 },
        EventSource::User { index: 0 },
        EventSource::User { index: 1 },
    ] {
        let found: Vec<_> = crossings.iter().filter(|c| c.source == source).collect();
        let wanted: Vec<(usize, f64)> = expected
            .iter()
            .copied()
            .enumerate()
            .filter(|(k, _)| match source {
                EventSource::User { index: 0 } => k % 2 == 1,
                EventSource::User { .. } => k % 2 == 0,
                EventSource::Contact { .. } | EventSource::Unilateral { .. } => true,
            })
            .collect();
        assert_eq!(found.len(), wanted.len(), "{source:?}: {found:?}");
        for (c, (k, t)) in found.iter().zip(&wanted) {
            assert!((c.t - t).abs() < 1e-9, "{source:?} {k}: {} vs {t}", c.t);
            let direction = if k % 2 == 0 {
                Direction::Falling
            } else {
                Direction::Rising
            };
            assert_eq!(c.direction, direction);
            assert!((c.angle - TAU * c.t).abs() < 1e-8);
        }
    }
    assert!(crossings.windows(2).all(|w| w[0].t <= w[1].t));
}

#[test]
fn samples_sit_at_uniform_motor_angles() {
    let model = Oscillator::new(3.0);
    let integrator = Dopri5::new(Const, dopri(1e-9)).unwrap();
    let mut simulation =
        Simulation::new(&model, integrator, oscillator_start(), revolutions(2.5, 8)).unwrap();
    simulation.run().unwrap();
    let samples = simulation.samples();
    assert_eq!(samples.len(), 20);
    for (k, s) in samples.iter().enumerate() {
        let angle = TAU * k as f64 / 8.0;
        assert_eq!(s.angle, angle);
        assert!((s.q[0] - angle).abs() < 1e-12, "{k}: {}", s.q[0]);
        assert!((s.t - angle / TAU).abs() < 1e-12);
        assert!((s.q[1] - (3.0 * s.t).cos()).abs() < 1e-8);
        assert_eq!(s.contact_forces, vec![s.q[1]]);
    }
    // The run ends exactly at 2.5 revolutions.
    assert!((simulation.state().q[0] - 2.5 * TAU).abs() < 1e-12);
}

#[test]
fn a_stopping_event_ends_the_run_at_the_event() {
    let omega = 2.0;
    let model = Oscillator::new(omega);
    let integrator = Dopri5::new(Const, dopri(1e-10)).unwrap();
    let mut simulation =
        Simulation::new(&model, integrator, oscillator_start(), revolutions(3.0, 36))
            .unwrap()
            .with_event(Event::new("x up", Direction::Rising, |_, q, _| q[1]).stopping());
    let finish = simulation.run().unwrap();
    let t = 1.5 * PI / omega;
    match finish {
        Finish::Stopped { event: 0, t: at } => assert!((at - t).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    assert!((simulation.state().t - t).abs() < 1e-9);
    assert!(simulation.samples().iter().all(|s| s.t <= t));
    assert_eq!(simulation.samples().len(), (36.0 * t).ceil() as usize);
}

#[test]
fn a_breaking_model_is_an_error_naming_time_and_coordinate_and_keeps_the_samples() {
    let mut model = Oscillator::new(1.0);
    model.breaks_at = 0.6;
    let integrator = Rk4::new(Const, 1e-3).unwrap();
    let mut simulation =
        Simulation::new(&model, integrator, oscillator_start(), revolutions(1.0, 10)).unwrap();
    let error = simulation.run().unwrap_err();
    match &error {
        SimulationError::Integration {
            error: IntegrationError::NonFinite { t, coordinate: 1 },
            coordinate: Some(name),
        } => {
            assert!((0.6..0.602).contains(t), "{t}");
            assert_eq!(name, "y1");
        }
        other => panic!("{other:?}"),
    }
    assert!(error.to_string().contains("y1"), "{error}");
    assert_eq!(simulation.samples().len(), 6);
}

#[test]
fn a_diverging_run_is_an_error_before_the_numbers_overflow() {
    // RK4 at 1 ms is beyond the stability limit of the 16-BM's stiffest modes.
    let model = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let integrator = Rk4::new(Const, 1e-3).unwrap();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(5.0, 360)).unwrap();
    match simulation.run() {
        Err(SimulationError::Diverged {
            t,
            coordinate,
            value,
        }) => {
            assert!(t > 0.0 && t < 0.5, "{t}");
            assert!(
                value.is_finite() && value.abs() > 1.0,
                "{coordinate}: {value}"
            );
            let i = Camshaft16::COORDINATES
                .iter()
                .position(|&c| c == coordinate)
                .unwrap();
            assert!(i > 0);
        }
        other => panic!("{other:?}"),
    }
    assert!(simulation
        .samples()
        .iter()
        .all(|s| s.q.iter().all(|x| x.abs() < 1e3)));
}

#[test]
fn bad_options_and_starts_are_errors() {
    let model = Oscillator::new(1.0);
    let run = |start: State<Const<2>>, options: SimulationOptions| {
        let integrator = Dopri5::new(Const, dopri(1e-6)).unwrap();
        Simulation::new(&model, integrator, start, options).err()
    };
    let good = revolutions(1.0, 10);
    for (options, why) in [
        (revolutions(0.0, 10), "revolutions"),
        (revolutions(f64::NAN, 10), "revolutions"),
        (revolutions(1.0, 0), "samples_per_revolution"),
        (
            SimulationOptions {
                duration: Duration::SteadyState {
                    tolerance: 0.0,
                    max_revolutions: 10,
                },
                ..good
            },
            "tolerance",
        ),
        (
            SimulationOptions {
                duration: Duration::SteadyState {
                    tolerance: 1e-3,
                    max_revolutions: 1,
                },
                ..good
            },
            "max_revolutions",
        ),
        (
            SimulationOptions {
                time_limit: Some(-1.0),
                ..good
            },
            "time limit",
        ),
        (
            SimulationOptions {
                max_twist: 0.0,
                ..good
            },
            "max_twist",
        ),
    ] {
        let error = run(oscillator_start(), options).expect("an error");
        assert!(error.to_string().contains(why), "{error}");
    }
    let mut backwards = oscillator_start();
    backwards.qd[0] = -1.0;
    assert!(run(backwards, good)
        .unwrap()
        .to_string()
        .contains("forward"));
    let mut nan = oscillator_start();
    nan.q[1] = f64::NAN;
    assert!(run(nan, good).unwrap().to_string().contains("finite"));
}

/// A braking motor (a constant negative torque) ends the run when its speed reverses, long
/// before the time limit, saying when and at what speed.
#[test]
fn a_stalled_motor_is_an_error() {
    let model = DynamicModel::from_yaml(&CAMSHAFT16.replace(
        "drive: { linear: { torque: 0.15, speed: 62.832, slope: 10.0 } }",
        "drive: { constant: -2000.0 }",
    ))
    .unwrap();
    let integrator = Dopri5::new(model.dim(), dopri(1e-6)).unwrap();
    let start = rigid_rotation(&model, 1.0);
    let options = SimulationOptions {
        time_limit: Some(0.2),
        ..revolutions(1.0, 36)
    };
    let mut simulation = Simulation::new(&model, integrator, start, options).unwrap();
    match simulation.run() {
        Err(error @ SimulationError::Reversed { t, speed }) => {
            assert!(t < 0.05, "{t}");
            assert!(speed <= 0.0, "{speed}");
            assert!(
                error
                    .to_string()
                    .contains("the motor stalled: its speed reversed"),
                "{error}"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// The 16-BM without damping and without drive torque.
fn free_undamped_16bm() -> String {
    let text = CAMSHAFT16
        .replace(
            "drive: { linear: { torque: 0.15, speed: 62.832, slope: 10.0 } }",
            "drive: { constant: 0.0 }",
        )
        .replace("zeta: 0.02", "zeta: 0.0")
        .replace("zeta: 0.05", "zeta: 0.0")
        .replace("zeta: 0.03", "zeta: 0.0");
    let zetas = text.matches("zeta: ").count();
    assert_eq!(zetas, 5);
    assert_eq!(
        text.matches("zeta: 0.0,").count()
            + text.matches("zeta: 0.0 ").count()
            + text.matches("zeta: 0.0\n").count(),
        zetas
    );
    assert!(text.contains("constant: 0.0"));
    text
}

#[test]
fn energy_of_the_free_undamped_16bm_drifts_less_than_1e_6_over_10_revolutions() {
    let model = Camshaft16::from_yaml(&free_undamped_16bm()).unwrap();
    let start = rigid_rotation(&model, RPM_600);
    let e0 = Model::energy(&model, &start.q, &start.qd);
    let integrator = Dopri5::new(Const, dopri(1e-10)).unwrap();
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(10.0, 36)).unwrap();
    simulation.run().unwrap();
    assert_eq!(simulation.samples().len(), 360);
    let drift = simulation
        .samples()
        .iter()
        .map(|s| (Model::energy(&model, &s.q, &s.qd) - e0).abs() / e0)
        .fold(0.0, f64::max);
    println!("largest relative energy drift over 10 revolutions: {drift:.3e}");
    assert!(drift < 1e-6, "{drift}");
    // Not trivially constant: the followers did move.
    let peak = simulation.summary().branches[0].peak_follower.unwrap();
    assert!(peak.value.abs() > 1e-7, "{peak:?}");
}

#[test]
fn generated_and_dynamic_models_simulate_alike() {
    let generated = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let dynamic = DynamicModel::from_yaml(CAMSHAFT16).unwrap();
    let options = revolutions(0.5, 72);
    for stepping in [Stepping::Fixed(2e-5), Stepping::default()] {
        let integrator = Dopri5Options {
            stepping,
            ..dopri(1e-8)
        };
        let mut a = Simulation::new(
            &generated,
            Dopri5::new(Const, integrator).unwrap(),
            rigid_rotation(&generated, RPM_600),
            options,
        )
        .unwrap();
        let mut b = Simulation::new(
            &dynamic,
            Dopri5::new(dynamic.dim(), integrator).unwrap(),
            rigid_rotation(&dynamic, RPM_600),
            options,
        )
        .unwrap();
        assert_eq!(a.run().unwrap(), b.run().unwrap());
        let difference = largest_sample_difference(a.samples(), b.samples());
        println!("{stepping:?}: largest difference {difference:.2e} of the range");
        // At a fixed step only the models' rounding differs; adaptive runs may also take
        // different steps, within the tolerance.
        let bound = if stepping == Stepping::default() {
            1e-5
        } else {
            1e-9
        };
        assert!(difference < bound, "{stepping:?}: {difference}");
        assert_eq!(a.crossings().len(), b.crossings().len());
    }
}

#[test]
fn a_steady_state_repeats_when_run_on() {
    let model = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let options = SimulationOptions {
        duration: Duration::SteadyState {
            tolerance: 1e-3,
            max_revolutions: 100,
        },
        samples_per_revolution: 90,
        ..Default::default()
    };
    let mut simulation = Simulation::new(
        &model,
        Dopri5::new(Const, dopri(1e-8)).unwrap(),
        rigid_rotation(&model, RPM_600),
        options,
    )
    .unwrap();
    let revolutions_run = match simulation.run().unwrap() {
        Finish::Steady {
            revolutions,
            deviation,
        } => {
            assert!(deviation <= 1e-3);
            revolutions
        }
        other => panic!("{other:?}"),
    };
    assert!(revolutions_run >= 3);
    assert_eq!(simulation.samples().len(), 90 * revolutions_run);
    assert_eq!(simulation.window().len(), 90);
    // Independent check: one more revolution from where the run ended repeats the last one.
    let end = *simulation.state();
    assert!((end.q[0] - TAU * revolutions_run as f64).abs() < 1e-9);
    let last = simulation.window().to_vec();
    let mut more = Simulation::new(
        &model,
        Dopri5::new(Const, dopri(1e-8)).unwrap(),
        end,
        revolutions(1.0, 90),
    )
    .unwrap();
    more.run().unwrap();
    for i in 1..65 {
        let series = |samples: &[Sample<Const<65>>]| -> Vec<f64> {
            samples
                .iter()
                .map(|s| if i <= 16 { s.q[i] - s.q[0] } else { s.q[i] })
                .collect()
        };
        let (old, new) = (series(&last), series(more.samples()));
        let range = new.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - new.iter().cloned().fold(f64::INFINITY, f64::min);
        let difference = old
            .iter()
            .zip(&new)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            difference <= 2e-3 * range,
            "coordinate {i}: {difference} of {range}"
        );
    }
    let summary = simulation.summary();
    assert_eq!(summary.branches.len(), 16);
    assert!(summary.speed.fluctuation > 0.0 && summary.speed.fluctuation < 0.1);
    assert!(summary.branches.iter().all(|b| b.contact_loss.is_none()));
}

/// A run written out as it goes: a revolution at a time, its new rows taken and the rest
/// forgotten. It ends as the run that keeps everything, with the same rows, summary and
/// finish, while it never holds more than three revolutions of samples.
#[test]
fn a_run_that_forgets_what_it_wrote_gives_the_same_rows_and_summary() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let options = SimulationOptions {
        duration: Duration::SteadyState {
            tolerance: 1e-4,
            max_revolutions: 40,
        },
        samples_per_revolution: 72,
        ..Default::default()
    };
    let start = rigid_rotation(&model, 300.0 * TAU / 60.0);
    let dopri5 = || Dopri5::new(Dyn(model.dof()), dopri(1e-7)).unwrap();
    let mut whole = Simulation::new(&model, dopri5(), start.clone(), options).unwrap();
    let finish = whole.run().unwrap();

    let mut streamed = Simulation::new(&model, dopri5(), start, options).unwrap();
    let mut rows = Vec::new();
    let mut most_kept = 0;
    let streamed_finish = loop {
        let finish = streamed.run_revolutions(1).unwrap();
        rows.extend(streamed.states_table_from(rows.len()).rows);
        streamed.forget_samples_before(rows.len());
        most_kept = most_kept.max(streamed.samples().len());
        if let Some(finish) = finish {
            break finish;
        }
    };
    assert!(
        matches!(finish, Finish::Steady { revolutions, .. } if revolutions > 4),
        "{finish:?}"
    );
    assert_eq!(streamed_finish, finish);
    assert_eq!(rows, whole.states_table().rows);
    assert_eq!(streamed.sample_count(), whole.samples().len());
    assert_eq!(streamed.summary(), whole.summary());
    assert!(most_kept <= 3 * 72, "kept {most_kept} samples");
}

/// One branch whose follower is held by a weak closing spring: at speed it leaves the cam where
/// the cam decelerates it more than the spring can hold.
const WEAK_SPRING: &str = include_str!("../examples/models/weak_spring.yaml");

#[test]
fn a_follower_leaving_its_cam_is_reported_with_branch_and_time() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let speed = 104.72; // 1000 rpm
    let alpha = GeneralizedAlpha::new(
        model.dim(),
        AlphaCoefficients::chung_hulbert(0.9).unwrap(),
        GeneralizedAlphaOptions {
            stepping: Stepping::Fixed(2e-6),
            ..Default::default()
        },
    )
    .unwrap();
    for (integrator, (crossings, min_force)) in [
        (
            "dopri5",
            contact_run(
                &model,
                Dopri5::new(model.dim(), dopri(1e-9)).unwrap(),
                speed,
            ),
        ),
        ("gen-alpha", contact_run(&model, alpha, speed)),
    ] {
        let loss = crossings
            .iter()
            .find(|c| c.is_contact_loss())
            .unwrap_or_else(|| panic!("{integrator}: no loss of contact in {crossings:?}"));
        assert_eq!(loss.source, EventSource::Contact { branch: 1 });
        assert!(min_force < 0.0);
        // Quasi-statically (stiff, well-damped contact, motor at constant speed) the contact
        // force is m P̈ + c′ P + g: with the cycloidal rise P = h (x/β − sin(2πx/β)/2π), it
        // vanishes where 0.3 · 2π h/β² Ω² sin(2πx/β) + 1000 P + 60 = 0, in the rise's second
        // half. Solved by bisection here.
        let (h, beta) = (0.01, PI / 2.0);
        let force = |x: f64| {
            let u = TAU * x / beta;
            let p = h * (x / beta - u.sin() / TAU);
            let pdd = TAU * h / (beta * beta) * u.sin() * speed * speed;
            0.3 * pdd + 1e3 * p + 60.0
        };
        let (mut lo, mut hi) = (beta / 2.0, beta);
        assert!(force(lo) > 0.0 && force(0.75 * beta) < 0.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if force(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert!(
            (loss.angle - lo).abs() < 0.5f64.to_radians(),
            "{integrator}: leaves at {:.3}°, quasi-statically at {:.3}°",
            loss.angle.to_degrees(),
            lo.to_degrees()
        );
        assert!((loss.t - loss.angle / speed).abs() < 1e-4);
        // Contact comes back later in the revolution.
        assert!(crossings
            .iter()
            .any(|c| c.direction == Direction::Rising && c.t > loss.t));
    }
}

/// One revolution from the rigid rotation: the crossings and the smallest contact force of
/// branch 1.
fn contact_run<I: Integrator<Dyn>>(
    model: &DynamicModel,
    integrator: I,
    speed: f64,
) -> (Vec<Crossing>, f64) {
    let start = rigid_rotation(model, speed);
    let mut simulation = Simulation::new(model, integrator, start, revolutions(1.0, 360)).unwrap();
    simulation.run().unwrap();
    let min = simulation.summary().branches[0]
        .min_contact_force
        .unwrap()
        .value;
    (simulation.crossings().to_vec(), min)
}

/// The column of `table` named `name`.
fn column(table: &nbm_runtime::simulate::SampleTable, name: &str) -> Vec<f64> {
    let k = table
        .header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", table.header));
    table.rows.iter().map(|row| row[k]).collect()
}

/// The valve's absolute lift, its rate and its acceleration in states.csv are one motion: the
/// rate is the lift's derivative and the acceleration the rate's, by central differences over
/// the samples, and each coordinate's acceleration is its rate's.
#[test]
fn the_valve_lift_its_rate_and_its_acceleration_agree_with_finite_differences() {
    let model = DynamicModel::from_yaml(CAMSHAFT16).unwrap();
    let dopri5 = Dopri5::new(Dyn(model.dof()), dopri(1e-10)).unwrap();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, dopri5, start, revolutions(1.5, 7200)).unwrap();
    simulation.run().unwrap();
    let table = simulation.states_table();
    let t = column(&table, "t_s");
    for (position, rate) in [
        ("lift3_m", "lift3_dot_m_s"),
        ("lift3_dot_m_s", "lift3_ddot_m_s2"),
        ("z3_dot_m_s", "z3_ddot_m_s2"),
        ("phi3_dot_rad_s", "phi3_ddot_rad_s2"),
    ] {
        let (x, v) = (column(&table, position), column(&table, rate));
        let range = v.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // From the second revolution's half on: the start's transient has died down there.
        let worst = (t.len() / 2..t.len() - 1)
            .map(|k| ((x[k + 1] - x[k - 1]) / (t[k + 1] - t[k - 1]) - v[k]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 2e-3 * range,
            "{rate}: off by {worst:e} of a range {range:e}"
        );
    }
    // Branch 3's valve is its additional mass: its lift is the cam's plus z3.
    let (lift, z) = (column(&table, "lift3_m"), column(&table, "z3_m"));
    let phi3 = column(&table, "phi3_rad");
    let cam = &model.cams()[2];
    for k in 0..t.len() {
        assert!((lift[k] - (cam.eval(phi3[k]).value + z[k])).abs() < 1e-15);
    }
}

/// A very stiff follower on a cam on a heavy motor, run at its drive's nominal speed, moves as
/// the cam law says: the valve's acceleration is `Π″ ω²` (the motor's speed barely changes, and
/// the follower lags the cam by the contact's `2ζ/ω_n`, 8 µs here).
#[test]
fn a_rigid_follower_accelerates_as_the_cam_law_times_the_speed_squared() {
    let rigid = "
de: [[1, 0], [0, 1], [0, 0]]
params:
  motor: { inertia: 50.0, drive: { linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } } }
  branch:
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: 0.3, stiffness: 1.0e10, zeta: 0.7, closing: { stiffness: 1.0e3, force: 60.0 } }
";
    let model = DynamicModel::from_yaml(rigid).unwrap();
    let speed = 104.72;
    let dopri5 = Dopri5::new(Dyn(model.dof()), dopri(1e-9)).unwrap();
    let start = rigid_rotation(&model, speed);
    let mut simulation = Simulation::new(&model, dopri5, start, revolutions(3.0, 360)).unwrap();
    simulation.run().unwrap();
    let table = simulation.states_table();
    let (rev, acceleration) = (column(&table, "rev"), column(&table, "lift1_ddot_m_s2"));
    let cam = &model.cams()[0];
    // Cycloidal, 10 mm over 90°: Π″ peaks at 2π h / β².
    let peak = TAU * 0.01 / (PI / 2.0).powi(2) * speed * speed;
    let mut compared = 0;
    for k in (0..rev.len()).filter(|&k| rev[k] == 2.0) {
        let angle = (table.rows[k][1]).to_radians();
        let ideal = cam.eval(angle).d2 * speed * speed;
        assert!(
            (acceleration[k] - ideal).abs() < 3e-3 * peak,
            "at {angle} rad: {} against Π″ω² = {ideal}",
            acceleration[k]
        );
        compared += 1;
    }
    assert_eq!(compared, 360);
    let largest = acceleration.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    assert!(
        (largest / peak - 1.0).abs() < 3e-3,
        "{largest} against {peak}"
    );
}
