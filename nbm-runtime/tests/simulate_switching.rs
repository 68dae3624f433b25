//! Switches: where an event marked as a switch occurs, the simulation driver moves the state to
//! it and restarts the integrator (the path a contact law's switching surfaces take), and a
//! model whose contacts are all bilateral never switches.

use std::cell::RefCell;
use std::f64::consts::{PI, TAU};

use nbm_runtime::contact::{Engagement, Switch};
use nbm_runtime::integrate::{Dopri5, Dopri5Options, Integrator, State, Stats};
use nbm_runtime::nalgebra::{Const, SVector};
use nbm_runtime::simulate::{
    rigid_rotation, Direction, Duration, Event, EventSource, Finish, Simulation, SimulationOptions,
};
use nbm_runtime::{ContactLaw, Coordinate, DynamicModel, Jacobians, Matrices, Model, System};

/// A motor turning freely at 2π rad/s beside an oscillator `x″ = −ω² x` started at `x = 1`, so
/// that `x = cos ωt` falls through zero at `t = (2k + ½) π / ω`. Every evaluation of the
/// acceleration is recorded.
struct Oscillator {
    omega: f64,
    evaluations: RefCell<Vec<State<Const<2>>>>,
}

impl Oscillator {
    fn new(omega: f64) -> Self {
        Oscillator {
            omega,
            evaluations: RefCell::new(Vec::new()),
        }
    }
}

impl Model<2> for Oscillator {
    fn coordinates(&self) -> [&'static str; 2] {
        ["phi0", "x"]
    }
    fn layout(&self) -> [Coordinate; 2] {
        [Coordinate::MOTOR, Coordinate::PLAIN]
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
        qd: &SVector<f64, 2>,
        qdd: &mut SVector<f64, 2>,
    ) {
        self.evaluations
            .borrow_mut()
            .push(State { t, q: *q, qd: *qd });
        qdd[0] = 0.0;
        qdd[1] = -self.omega * self.omega * q[1];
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
}

const OMEGA: f64 = 7.3;

fn dopri() -> Dopri5<Const<2>> {
    let options = Dopri5Options {
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: usize::MAX,
        ..Default::default()
    };
    Dopri5::new(Const, options).unwrap()
}

/// Evaluations beyond those of DOPRI5's steps: 6 per step attempted (the first stage is the last
/// one of the step before), 2 to begin (the first stage and the initial step's estimate), and 1
/// for every restart.
fn restarts(stats: Stats) -> usize {
    stats.evaluations - 2 - 6 * stats.steps
}

/// Three revolutions (three seconds) of the oscillator with the event "x falls through zero".
type Run<'a> = Simulation<'a, Const<2>, Oscillator, Dopri5<Const<2>>>;

fn run<'a>(model: &'a Oscillator, event: Event<'a, Const<2>>) -> Run<'a> {
    let start = State {
        t: 0.0,
        q: SVector::from([0.0, 1.0]),
        qd: SVector::from([TAU, 0.0]),
    };
    let options = SimulationOptions {
        duration: Duration::Revolutions(3.0),
        samples_per_revolution: 36,
        ..Default::default()
    };
    let mut simulation = Simulation::new(model, dopri(), start, options)
        .unwrap()
        .with_event(event);
    simulation.run().unwrap();
    simulation
}

fn x_falls() -> Event<'static, Const<2>> {
    Event::new("x falls", Direction::Falling, |_, q, _| q[1])
}

#[test]
fn a_switch_restarts_the_integrator_from_the_state_at_the_located_switch() {
    let switching_model = Oscillator::new(OMEGA);
    let switching = run(&switching_model, x_falls().switching());
    let recording_model = Oscillator::new(OMEGA);
    let recording = run(&recording_model, x_falls());

    // The switches are where x falls through zero, each found once.
    let expected: Vec<f64> = (0..4)
        .map(|k| (2 * k) as f64 * PI / OMEGA + 0.5 * PI / OMEGA)
        .collect();
    assert!(expected[3] < 3.0 && expected[3] + TAU / OMEGA > 3.0);
    let switches: Vec<_> = switching.crossings().iter().collect();
    assert_eq!(switches.len(), expected.len(), "{switches:?}");
    for (crossing, t) in switches.iter().zip(&expected) {
        assert_eq!(crossing.source, EventSource::User { index: 0 });
        assert_eq!(crossing.direction, Direction::Falling);
        assert!((crossing.t - t).abs() < 1e-9, "{} vs {t}", crossing.t);
    }

    // The integrator restarted at each switch, and only there: a restart costs one evaluation,
    // at the switch's own time. (The step taken again up to the switch begins where the step
    // across it did, at a state already evaluated.)
    assert_eq!(restarts(recording.integrator().stats()), 0);
    assert_eq!(restarts(switching.integrator().stats()), expected.len());
    let evaluations = switching_model.evaluations.borrow();
    for crossing in &switches {
        assert!(
            evaluations.iter().any(|state| state.t == crossing.t),
            "no evaluation at the switch at t = {}",
            crossing.t
        );
    }

    // The run goes on from the state at the switch: the one a run stopping there ends in (the
    // two runs are the same up to it), here from the step taken again up to it, there on the
    // dense output; the two agree to the integrator's accuracy.
    let stopping_model = Oscillator::new(OMEGA);
    let stopping = run(&stopping_model, x_falls().stopping());
    let first = switches[0].t;
    assert_eq!(
        stopping.finish(),
        Some(Finish::Stopped { event: 0, t: first })
    );
    let restart = evaluations
        .iter()
        .rfind(|state| state.t == first)
        .expect("an evaluation at the first switch");
    let exact = State {
        t: first,
        q: SVector::from([TAU * first, (OMEGA * first).cos()]),
        qd: SVector::from([TAU, -OMEGA * (OMEGA * first).sin()]),
    };
    for state in [restart, stopping.state()] {
        assert!((state.q - exact.q).norm() < 1e-8, "{state:?} vs {exact:?}");
        assert!(
            (state.qd - exact.qd).norm() < 1e-8,
            "{state:?} vs {exact:?}"
        );
    }

    // The samples are those of the smooth motion, continuous across the switches, and up to the
    // first switch those of the run that does not restart.
    let (samples, unswitched) = (switching.samples(), recording.samples());
    assert_eq!(samples.len(), 108);
    assert_eq!(samples.len(), unswitched.len());
    for (sample, other) in samples.iter().zip(unswitched) {
        assert_eq!(sample.angle, other.angle);
        assert!(
            (sample.q[1] - (OMEGA * sample.t).cos()).abs() < 1e-8,
            "{sample:?}"
        );
        assert!((sample.q[1] - other.q[1]).abs() < 1e-8);
        if sample.t <= first {
            assert_eq!(sample, other);
        }
    }
    assert!((switching.state().q[0] - 3.0 * TAU).abs() < 1e-12);
}

/// One branch whose follower leaves its cam at 1000 rpm (see the descriptor's comment).
const WEAK_SPRING: &str = include_str!("../../examples/models/weak_spring.yaml");

#[test]
fn bilateral_contacts_report_the_follower_leaving_its_cam_and_never_switch() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    assert_eq!(System::contact_laws(&model), [ContactLaw::Bilateral]);
    let start = rigid_rotation(&model, 104.72);
    let options = Dopri5Options {
        rtol: 1e-8,
        atol: 1e-11,
        max_steps: usize::MAX,
        ..Default::default()
    };
    let integrator = Dopri5::new(model.dim(), options).unwrap();
    let options = SimulationOptions {
        duration: Duration::Revolutions(1.0),
        ..Default::default()
    };
    let mut simulation = Simulation::new(&model, integrator, start, options).unwrap();
    simulation.run().unwrap();
    assert!(simulation.crossings().iter().any(|c| c.is_contact_loss()));
    let stats = simulation.integrator().stats();
    assert_eq!(stats.evaluations, 2 + 6 * stats.steps);
}

/// A motor turning freely at 2π rad/s whose one unilateral element switches every 5e-8
/// revolution (its margin is `sin(K φ0)`): a follower chattering far faster than the driver's
/// floor on restarts.
struct Chattering;

const CHATTER_WAVENUMBER: f64 = 1e7;

impl Model<1> for Chattering {
    fn coordinates(&self) -> [&'static str; 1] {
        ["phi0"]
    }
    fn layout(&self) -> [Coordinate; 1] {
        [Coordinate::MOTOR]
    }
    fn residual(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        _qd: &SVector<f64, 1>,
        qdd: &SVector<f64, 1>,
        r: &mut SVector<f64, 1>,
    ) {
        r[0] = qdd[0];
    }
    fn acceleration(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        _qd: &SVector<f64, 1>,
        qdd: &mut SVector<f64, 1>,
    ) {
        qdd[0] = 0.0;
    }
    fn matrices(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        _qd: &SVector<f64, 1>,
        out: &mut Matrices<1>,
    ) {
        *out = Matrices::zeros();
        out.mj[(0, 0)] = 1.0;
    }
    fn jacobians(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        _qd: &SVector<f64, 1>,
        _qdd: &SVector<f64, 1>,
        out: &mut Jacobians<1>,
    ) {
        *out = Jacobians::zeros();
        out.dr_dqdd[(0, 0)] = 1.0;
    }
    fn energy(&self, _q: &SVector<f64, 1>, qd: &SVector<f64, 1>) -> f64 {
        0.5 * qd[0] * qd[0]
    }
    fn switches(&self) -> &[Switch] {
        &[Switch::Contact { cam: 0 }]
    }
    fn engagement(&self, k: usize, q: &SVector<f64, 1>, _qd: &SVector<f64, 1>) -> Engagement {
        if k != 0 {
            return Engagement::NAN;
        }
        let margin = (CHATTER_WAVENUMBER * q[0]).sin();
        Engagement {
            compression: margin,
            rate: 0.0,
            spring: margin,
            force: margin,
        }
    }
}

#[test]
fn a_chattering_element_is_stepped_over_past_the_floor_and_the_run_ends() {
    let revolutions = 1e-3;
    let start = State {
        t: 0.0,
        q: SVector::from([0.0]),
        qd: SVector::from([TAU]),
    };
    let options = SimulationOptions {
        duration: Duration::Revolutions(revolutions),
        samples_per_revolution: 36_000,
        ..Default::default()
    };
    let mut simulation = Simulation::new(&Chattering, dopri1(), start, options).unwrap();
    assert_eq!(simulation.run().unwrap(), Finish::Completed { revolutions });
    let crossings = simulation.crossings();
    let restarts: Vec<_> = crossings.iter().filter(|c| !c.chatter).collect();
    let stepped_over = crossings.len() - restarts.len();
    println!(
        "{} switches located, {} restarted at, {stepped_over} stepped over, {} steps",
        crossings.len(),
        restarts.len(),
        simulation.integrator().stats().steps
    );
    assert!(stepped_over > 0, "{crossings:?}");
    // Restarts come no closer than the floor of 1e-6 revolution: at most one per 1e-6 of the
    // run (its 1e-3 revolution at 1 revolution per second).
    for pair in restarts.windows(2) {
        assert!(pair[1].t - pair[0].t >= 1e-6 * (1.0 - 1e-9), "{pair:?}");
    }
    assert!(restarts.len() <= 1001, "{}", restarts.len());
    assert!(crossings.iter().all(|c| matches!(
        c.source,
        EventSource::Unilateral {
            element: Switch::Contact { cam: 0 },
            ..
        }
    )));
}

/// DOPRI5 whose steps are short enough to see every other switch of [`Chattering`].
fn dopri1() -> Dopri5<Const<1>> {
    let options = Dopri5Options {
        rtol: 1e-10,
        atol: 1e-13,
        hmax: 2e-8,
        max_steps: usize::MAX,
        ..Default::default()
    };
    Dopri5::new(Const, options).unwrap()
}
