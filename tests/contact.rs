//! Unilateral contact and seats (docs/model.md, "Contact") against independent truth: free flight
//! and landing of a follower against closed forms, the restitution of a drop on the contact's
//! spring-damper, energy through impacts, the generated model against `DynamicModel` and finite
//! differences, random unilateral models, and the bilateral law left as it was.

use std::f64::consts::{PI, TAU};

use nbm_runtime::analysis::{floquet_of_steady, steady_run, FloquetOptions, Stability};
use nbm_runtime::contact::{ContactLaw, Switch};
use nbm_runtime::integrate::{default_atol, Dopri5, Dopri5Options, Rk4, State};
use nbm_runtime::nalgebra::{Complex, Const, DMatrix, DVector, Dyn};
use nbm_runtime::simulate::{
    rigid_rotation, Crossing, Direction, Duration, Event, EventSource, Finish, Simulation,
    SimulationOptions,
};
use nbm_runtime::{DynamicModel, Model, System};
use nbm_testkit::descriptors::{random_descriptor, Regime};
use nbm_testkit::oracle::{self, largest_sample_difference, Generated, State as OracleState};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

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

/// 1000 rpm (rad/s).
const SPEED: f64 = 1000.0 * TAU / 60.0;
/// The cam of the flight tests: a cycloidal rise of `LIFT` over 90°, a 90° dwell, the cycloidal
/// return over 90° and a 90° dwell.
const LIFT: f64 = 0.01;
const FOLLOWER_MASS: f64 = 0.3;
const CLOSING_STIFFNESS: f64 = 1.0e3;
const PRELOAD: f64 = 60.0;

const FLIGHT_CONTACT_STIFFNESS: f64 = 1.0e9;

/// One follower on a cam on the motor itself (no shaft station), on a very stiff, lightly damped
/// unilateral contact, held by a weak closing spring: at 1000 rpm it leaves the cam in the
/// rise's second half and flies. The motor's inertia is so large that its speed does not
/// change measurably (the cam's reaction torque is below 1 N m).
fn flying_follower() -> String {
    format!(
        "de:
  - [1, 0]
  - [0, 1]
  - [0, 0]
params:
  motor: {{ inertia: 1.0e6, drive: {{ constant: 0.0 }} }}
  branch:
    cam:
      profile:
        - {{ rise: {{ law: cycloidal, angle_deg: 90, lift: {LIFT} }} }}
        - {{ dwell: {{ angle_deg: 90 }} }}
        - {{ return: {{ law: cycloidal, angle_deg: 90 }} }}
        - {{ dwell: {{ angle_deg: 90 }} }}
    main: {{ mass: {FOLLOWER_MASS}, stiffness: {FLIGHT_CONTACT_STIFFNESS}, zeta: 0.05,
            closing: {{ stiffness: {CLOSING_STIFFNESS}, force: {PRELOAD} }} }}
    contact: unilateral
"
    )
}

/// The cycloidal law over `beta`: fraction of the lift and its first two derivatives with
/// respect to the angle.
fn cycloidal(x: f64, beta: f64) -> (f64, f64, f64) {
    let u = TAU * x / beta;
    (
        x / beta - u.sin() / TAU,
        (1.0 - u.cos()) / beta,
        TAU * u.sin() / (beta * beta),
    )
}

/// The flight tests' cam lift and its first two derivatives at cam angle `angle`.
fn lift(angle: f64) -> (f64, f64, f64) {
    let quarter = PI / 2.0;
    let x = angle.rem_euclid(TAU);
    let (p, d1, d2) = match (x / quarter) as usize {
        0 => cycloidal(x, quarter),
        1 => (1.0, 0.0, 0.0),
        2 => {
            let (p, d1, d2) = cycloidal(x - PI, quarter);
            (1.0 - p, -d1, -d2)
        }
        _ => (0.0, 0.0, 0.0),
    };
    (LIFT * p, LIFT * d1, LIFT * d2)
}

/// A root of `f` in `[lo, hi]`, where it changes sign, by bisection to the last bit.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let below = f(lo) < 0.0;
    assert_ne!(below, f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) < 0.0) == below {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The rigid rotation at `speed`, with the follower `y1` at rest on the cam's base circle, its
/// contact compressed by the preload.
fn resting_follower(model: &DynamicModel, speed: f64, force: f64, stiffness: f64) -> State<Dyn> {
    let mut start = rigid_rotation(model, speed);
    let follower = model.coordinates().iter().position(|c| c == "y1").unwrap();
    start.q[follower] = -force / stiffness;
    start
}

fn unilateral_crossings(crossings: &[Crossing], element: Switch) -> Vec<Crossing> {
    crossings
        .iter()
        .filter(|c| matches!(c.source, EventSource::Unilateral { element: e, .. } if e == element))
        .copied()
        .collect()
}

#[test]
fn a_flying_follower_leaves_flies_and_lands_as_the_closed_forms_say() {
    let model = DynamicModel::from_yaml(&flying_follower()).unwrap();
    assert_eq!(model.switches(), [Switch::Contact { cam: 0 }]);
    let start = resting_follower(&model, SPEED, PRELOAD, FLIGHT_CONTACT_STIFFNESS);
    let run = |options: SimulationOptions| {
        let integrator = Dopri5::new(model.dim(), dopri(1e-10)).unwrap();
        let mut simulation = Simulation::new(&model, integrator, start.clone(), options).unwrap();
        simulation.run().unwrap();
        simulation
    };
    let simulation = run(revolutions(1.0, 3600));
    let crossings = unilateral_crossings(simulation.crossings(), Switch::Contact { cam: 0 });
    // Quasi-statically the rigid follower presses with m P̈ + c′ P + g, zero in the rise's
    // second half.
    let rigid_force = |angle: f64| {
        let (p, _, d2) = lift(angle);
        FOLLOWER_MASS * d2 * SPEED * SPEED + CLOSING_STIFFNESS * p + PRELOAD
    };
    // P̈ is most negative at 3/4 of the rise.
    let quasi_static = bisect(rigid_force, PI / 4.0, 3.0 * PI / 8.0);
    let lift_off = crossings
        .iter()
        .find(|c| c.is_contact_loss() && !c.chatter)
        .expect("the follower leaves its cam");
    let lift_off_error = (lift_off.angle - quasi_static).to_degrees();
    println!(
        "lift-off at {:.4}°, quasi-statically {:.4}° (error {lift_off_error:.2e}°)",
        lift_off.angle.to_degrees(),
        quasi_static.to_degrees()
    );
    assert!(
        lift_off_error.abs() < 0.5,
        "lifts off at {:.4}°, quasi-statically at {:.4}°",
        lift_off.angle.to_degrees(),
        quasi_static.to_degrees()
    );

    // The state at lift-off: a run that ends there.
    let at_lift_off = run(revolutions(lift_off.angle / TAU, 36));
    let state = at_lift_off.state().clone();
    let (p, d1, _) = lift(state.q[0]);
    let (x0, v0) = (p + state.q[1], d1 * state.qd[0] + state.qd[1]);
    let speed = state.qd[0];
    // In flight only the closing spring and its preload act: m ẍ = −c′ x − g.
    let omega = (CLOSING_STIFFNESS / FOLLOWER_MASS).sqrt();
    let rest = -PRELOAD / CLOSING_STIFFNESS;
    let flight = |t: f64| {
        let tau = t - state.t;
        rest + (x0 - rest) * (omega * tau).cos() + v0 / omega * (omega * tau).sin()
    };
    let cam = |t: f64| lift(state.q[0] + speed * (t - state.t)).0;
    // The first time the flight meets the cam again, after the follower has risen clear of it.
    let dt = 1e-6;
    let mut t = state.t + dt;
    while flight(t + dt) - cam(t + dt) > 0.0 {
        t += dt;
    }
    let landing_time = bisect(|t| flight(t) - cam(t), t, t + dt);
    let landing_angle = state.q[0] + speed * (landing_time - state.t);
    let landing = crossings
        .iter()
        .find(|c| c.direction == Direction::Rising && c.t > lift_off.t)
        .expect("the follower lands");
    let landing_error = (landing.angle - landing_angle).to_degrees();

    let in_flight: Vec<_> = simulation
        .samples()
        .iter()
        .filter(|s| s.t > lift_off.t && s.t < landing.t)
        .collect();
    assert!(
        in_flight.len() > 100,
        "{} samples in flight",
        in_flight.len()
    );
    let flight_error = in_flight
        .iter()
        .map(|s| (lift(s.q[0]).0 + s.q[1] - flight(s.t)).abs() / LIFT)
        .fold(0.0, f64::max);
    let highest_gap = in_flight.iter().map(|s| s.gaps[0]).fold(0.0, f64::max);
    println!(
        "lift-off error {lift_off_error:.2e}°; flight error {flight_error:.2e} of the lift over \
         {} samples (gap up to {highest_gap:.2e} m); lands at {:.4}°, closed form {:.4}° \
         (error {landing_error:.2e}°); speed {:.9} to {:.9} rad/s",
        in_flight.len(),
        landing.angle.to_degrees(),
        landing_angle.to_degrees(),
        start.qd[0],
        simulation.state().qd[0],
    );
    assert!(flight_error < 1e-6, "{flight_error}");
    assert!(in_flight
        .iter()
        .all(|s| s.contact_forces[0] == 0.0 && s.gaps[0] > 0.0));
    // A flight, not a rattle: a thousand times the contact's deflection under the preload.
    assert!(
        highest_gap > 1e3 * PRELOAD / FLIGHT_CONTACT_STIFFNESS,
        "{highest_gap}"
    );
    assert!(landing_error.abs() < 0.05, "{landing_error}°");
}

const DROP_MASS: f64 = 0.3;
const DROP_STIFFNESS: f64 = 1.0e6;
const DROP_ZETA: f64 = 0.2;
const DROP_SPEED: f64 = 0.5;

/// A follower with no closing spring over a cam that does not lift (so that nothing but the
/// contact acts on it), on a contact of law `law` with ζ = `DROP_ZETA`.
fn drop_model(law: &str) -> DynamicModel {
    DynamicModel::from_yaml(&format!(
        "de:
  - [1, 0]
  - [0, 1]
  - [0, 0]
params:
  motor: {{ inertia: 1.0, drive: {{ constant: 0.0 }} }}
  branch:
    cam: {{ linear: {{ ratio: 0.0 }} }}
    main: {{ mass: {DROP_MASS}, stiffness: {DROP_STIFFNESS}, zeta: {DROP_ZETA} }}
    contact: {law}
"
    ))
    .unwrap()
}

/// The follower `height` (m) above the cam, falling onto it at `DROP_SPEED`; the motor at a
/// revolution a second.
fn falling_follower(model: &DynamicModel, height: f64) -> State<Dyn> {
    let mut start = rigid_rotation(model, TAU);
    start.q[1] = height;
    start.qd[1] = -DROP_SPEED;
    start
}

/// The state of `model` from `start` where the motor reaches `angle` (a revolution a second:
/// at the time `angle / 2π`).
fn state_at(model: &DynamicModel, start: &State<Dyn>, angle: f64) -> State<Dyn> {
    let integrator = Dopri5::new(model.dim(), dopri(1e-12)).unwrap();
    let options = revolutions((angle - start.q[0]) / TAU, 36);
    let mut simulation = Simulation::new(model, integrator, start.clone(), options).unwrap();
    simulation.run().unwrap();
    simulation.state().clone()
}

#[test]
fn a_drop_rebounds_with_the_restitution_of_its_contact() {
    // Linear spring-damper, unclamped (the bilateral law): from touching at v, the compression
    // is δ(τ) = v/ω_d e^(−ζωτ) sin(ω_d τ), back to 0 after π/ω_d at e v.
    let omega = (DROP_STIFFNESS / DROP_MASS).sqrt();
    let omega_d = omega * (1.0 - DROP_ZETA * DROP_ZETA).sqrt();
    let restitution = (-DROP_ZETA * PI / (1.0 - DROP_ZETA * DROP_ZETA).sqrt()).exp();
    let bilateral = drop_model("bilateral");
    let touching = falling_follower(&bilateral, 0.0);
    let contact_time = PI / omega_d;
    let apart = state_at(&bilateral, &touching, TAU * contact_time);
    assert!(
        bilateral.switches().is_empty(),
        "a bilateral contact is no switch"
    );
    let measured = apart.qd[1] / DROP_SPEED;
    let relative = (measured - restitution).abs() / restitution;
    println!(
        "unclamped: e = {measured:.10} after π/ω_d, formula {restitution:.10} \
         (relative {relative:.1e}); y1 then {:.1e} m",
        apart.q[1]
    );
    assert!(relative < 1e-6, "{measured} vs {restitution}");
    assert!(apart.q[1].abs() < 1e-10, "{}", apart.q[1]);

    // Clamped (the unilateral law): the contact lets go where c δ + b δ̇ = ω² δ + 2ζω δ̇ would
    // turn negative, still compressed, and the follower flies off at the rate it had then.
    let delta =
        |tau: f64| DROP_SPEED / omega_d * (-DROP_ZETA * omega * tau).exp() * (omega_d * tau).sin();
    let delta_rate = |tau: f64| {
        DROP_SPEED
            * (-DROP_ZETA * omega * tau).exp()
            * ((omega_d * tau).cos() - DROP_ZETA * omega / omega_d * (omega_d * tau).sin())
    };
    let release = bisect(
        |tau| omega * omega * delta(tau) + 2.0 * DROP_ZETA * omega * delta_rate(tau),
        0.5 * PI / omega_d,
        PI / omega_d,
    );
    let clamped_restitution = -delta_rate(release) / DROP_SPEED;
    let unilateral = drop_model("unilateral");
    let height = 1e-4;
    let start = falling_follower(&unilateral, height);
    let integrator = Dopri5::new(unilateral.dim(), dopri(1e-12)).unwrap();
    let mut simulation = Simulation::new(
        &unilateral,
        integrator,
        start.clone(),
        revolutions(0.01, 3600),
    )
    .unwrap();
    simulation.run().unwrap();
    let crossings = unilateral_crossings(simulation.crossings(), Switch::Contact { cam: 0 });
    let [landing, lift_off] = crossings[..] else {
        panic!("one landing and one lift-off expected: {crossings:?}");
    };
    assert_eq!(
        (landing.direction, lift_off.direction),
        (Direction::Rising, Direction::Falling)
    );
    assert!(lift_off.is_contact_loss() && !landing.is_contact_loss());
    assert!(
        (landing.t - height / DROP_SPEED).abs() < 1e-10,
        "{}",
        landing.t
    );
    let (landing_rate, lift_off_rate) = (landing.rate.unwrap(), lift_off.rate.unwrap());
    assert!(
        (landing_rate - DROP_SPEED).abs() < 1e-9 * DROP_SPEED,
        "{landing_rate}"
    );
    let measured = -lift_off_rate / landing_rate;
    let relative = (measured - clamped_restitution).abs() / clamped_restitution;
    let duration_error = lift_off.t - landing.t - release;
    let released = state_at(&unilateral, &start, lift_off.angle);
    let engagement = unilateral.engagement(0, &released.q, &released.qd);
    println!(
        "clamped: e = {measured:.10}, closed form {clamped_restitution:.10} (relative \
         {relative:.1e}); contact {:.6e} s, closed form {release:.6e} s; released at δ = \
         {:.6e} m (closed form {:.6e}), c δ + b δ̇ = {:.1e} N of c δ = {:.3e} N",
        lift_off.t - landing.t,
        engagement.compression,
        delta(release),
        engagement.force,
        engagement.spring,
    );
    assert!(
        clamped_restitution > restitution,
        "the clamp spares the pull"
    );
    assert!(relative < 1e-6, "{measured} vs {clamped_restitution}");
    assert!(duration_error.abs() < 1e-9 * release, "{duration_error}");
    assert!(engagement.compression > 0.0 && engagement.spring > 0.0);
    assert!((engagement.compression - delta(release)).abs() < 1e-6 * delta(release));
    assert!(
        engagement.force.abs() < 1e-6 * engagement.spring,
        "{engagement:?}"
    );
    // Free again, the follower rises at e v: nothing pulls it back.
    let after: Vec<_> = simulation
        .samples()
        .iter()
        .filter(|s| s.t > lift_off.t)
        .collect();
    assert!(after.len() > 10);
    for s in after {
        assert!(
            (s.qd[1] - measured * DROP_SPEED).abs() < 1e-9,
            "{}",
            s.qd[1]
        );
        assert_eq!(s.contact_forces[0], 0.0);
    }
}

/// A light motor, free (no drive torque), turning a cam through an undamped shaft segment; the
/// follower on an undamped unilateral contact under a weak undamped closing spring. Nothing
/// dissipates: the follower bounces on its cam without end.
const BOUNCING: &str = "de:
  - [1, 1]
  - [0, 1]
  - [0, 0]
params:
  motor: { inertia: 2.0e-3, drive: { constant: 0.0 } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 1.0e4 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: 0.3, stiffness: 1.0e8, closing: { stiffness: 1.0e3, force: 60.0 } }
    contact: unilateral
";

#[test]
fn energy_is_conserved_through_many_impacts() {
    let model = DynamicModel::from_yaml(BOUNCING).unwrap();
    let start = resting_follower(&model, SPEED, PRELOAD, 1.0e8);
    let e0 = System::energy(&model, &start.q, &start.qd);
    let integrator = Dopri5::new(model.dim(), dopri(1e-10)).unwrap();
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(3.0, 360)).unwrap();
    assert_eq!(
        simulation.run().unwrap(),
        Finish::Completed { revolutions: 3.0 }
    );
    let drift = simulation
        .samples()
        .iter()
        .map(|s| (System::energy(&model, &s.q, &s.qd) - e0).abs() / e0)
        .fold(0.0, f64::max);
    let crossings = unilateral_crossings(simulation.crossings(), Switch::Contact { cam: 0 });
    let impacts = crossings
        .iter()
        .filter(|c| c.direction == Direction::Rising)
        .count();
    let chattering = crossings.iter().filter(|c| c.chatter).count();
    let speeds = simulation.samples().iter().map(|s| s.qd[0]);
    let (slowest, fastest) = speeds.fold((f64::INFINITY, 0.0_f64), |(lo, hi), w| {
        (lo.min(w), hi.max(w))
    });
    println!(
        "largest relative energy drift {drift:.2e} over 3 revolutions, {impacts} impacts \
         ({chattering} switches stepped over); E0 = {e0:.4} J, motor speed {slowest:.2} to \
         {fastest:.2} rad/s"
    );
    assert!(impacts >= 15, "{impacts} impacts");
    // The motor did trade energy with the follower.
    assert!(fastest - slowest > 1.0, "{slowest}..{fastest}");
    // The drift is the integration's: it scales with rtol (over 10 revolutions about 3e-7,
    // 2e-8 and 4e-9 at rtol 1e-9, 1e-10 and 1e-11).
    assert!(drift < 1e-8, "{drift}");
}

const VALVE_TRAIN: &str = include_str!("../examples/models/valve_train.yaml");

nbm_runtime::nbm_model! { struct ValveTrain = "examples/models/valve_train.yaml"; }

/// Whether every unilateral element of `model` is engaged at `(q, q̇)`.
fn gates(model: &DynamicModel, q: &DVector<f64>, qd: &DVector<f64>) -> Vec<bool> {
    (0..model.switches().len())
        .map(|k| model.engagement(k, q, qd).engaged())
        .collect()
}

/// Whether no central difference of `oracle::jacobians_match_finite_differences` at `s` (its
/// steps: 1e-5 in q, 1e-2 in q̇, scaled by the coordinate where it exceeds 1; q̈ does not
/// enter the engagement) crosses a switching surface, with a margin of two steps.
fn away_from_switches(model: &DynamicModel, s: &OracleState) -> bool {
    let here = gates(model, &s.q, &s.qd);
    (0..s.q.len()).all(|k| {
        [-2.0, 2.0].iter().all(|&side| {
            let mut q = s.q.clone();
            q[k] += side * 1e-5 * q[k].abs().max(1.0);
            let mut qd = s.qd.clone();
            qd[k] += side * 1e-2 * qd[k].abs().max(1.0);
            gates(model, &q, &s.qd) == here && gates(model, &s.q, &qd) == here
        })
    })
}

#[test]
fn generated_and_dynamic_models_agree_engaged_and_released() {
    let generated = ValveTrain::from_yaml(VALVE_TRAIN).unwrap();
    let dynamic = DynamicModel::from_yaml(VALVE_TRAIN).unwrap();
    let switches = [
        Switch::Contact { cam: 0 },
        Switch::Seat { cam: 0 },
        Switch::Seat { cam: 1 },
    ];
    assert_eq!(dynamic.switches(), switches);
    assert_eq!(Model::switches(&generated), switches);
    let mut rng = StdRng::seed_from_u64(41);
    let layout = Model::layout(&generated);
    // Per switch: states seen (engaged, released), and of those checked against finite
    // differences.
    let mut seen = [[0; 2]; 3];
    let mut differenced = [[0; 2]; 3];
    for _ in 0..400 {
        let s = nbm_testkit::random::state(&mut rng, &layout);
        let (q, qd, _) = s.fixed::<9>();
        for (k, counts) in seen.iter_mut().enumerate() {
            let a = Model::engagement(&generated, k, &q, &qd);
            let b = dynamic.engagement(k, &s.q, &s.qd);
            assert_eq!(a.engaged(), b.engaged(), "switch {k}: {a:?} vs {b:?}");
            for (x, y) in [
                (a.compression, b.compression),
                (a.rate, b.rate),
                (a.spring, b.spring),
                (a.force, b.force),
            ] {
                let scale = x.abs().max(y.abs()).max(f64::MIN_POSITIVE);
                assert!((x - y).abs() <= 1e-12 * scale, "switch {k}: {a:?} vs {b:?}");
            }
            counts[usize::from(!a.engaged())] += 1;
        }
        if let Err(e) = oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12) {
            panic!("{e}\nat {s:?}");
        }
        let checks = [
            oracle::matrix_form(&Generated(&generated), &s, 1e-12),
            oracle::matrix_form(&dynamic, &s, 1e-12),
            oracle::acceleration_solves(&Generated(&generated), &s, 1e-10),
            oracle::acceleration_solves(&dynamic, &s, 1e-10),
        ];
        for check in checks {
            if let Err(e) = check {
                panic!("{e}\nat {s:?}");
            }
        }
        if away_from_switches(&dynamic, &s) {
            if let Err(e) = oracle::jacobians_match_finite_differences(&dynamic, &s, 1e-6) {
                panic!("{e}\nat {s:?}");
            }
            for (k, counts) in differenced.iter_mut().enumerate() {
                counts[usize::from(!dynamic.engagement(k, &s.q, &s.qd).engaged())] += 1;
            }
        }
    }
    println!("states per switch (engaged, released): {seen:?}; of them checked against finite differences: {differenced:?}");
    assert!(
        differenced.iter().flatten().all(|&n| n >= 5),
        "{differenced:?}"
    );
}

#[test]
fn generated_and_dynamic_models_run_alike_through_separations() {
    let generated = ValveTrain::from_yaml(VALVE_TRAIN).unwrap();
    let dynamic = DynamicModel::from_yaml(VALVE_TRAIN).unwrap();
    let step = 5e-6;
    let options = revolutions(1.0, 360);
    let mut a = Simulation::new(
        &generated,
        Rk4::new(Const, step).unwrap(),
        rigid_rotation(&generated, SPEED),
        options,
    )
    .unwrap();
    let mut b = Simulation::new(
        &dynamic,
        Rk4::new(dynamic.dim(), step).unwrap(),
        rigid_rotation(&dynamic, SPEED),
        options,
    )
    .unwrap();
    assert_eq!(a.run().unwrap(), b.run().unwrap());
    let difference = largest_sample_difference(a.samples(), b.samples());
    let (ca, cb) = (a.crossings(), b.crossings());
    let switched = |element: Switch, direction: Direction| {
        unilateral_crossings(ca, element)
            .iter()
            .filter(|c| c.direction == direction)
            .count()
    };
    let counts: Vec<_> = [
        Switch::Contact { cam: 0 },
        Switch::Seat { cam: 0 },
        Switch::Seat { cam: 1 },
    ]
    .into_iter()
    .map(|e| {
        (
            switched(e, Direction::Rising),
            switched(e, Direction::Falling),
        )
    })
    .collect();
    let time_difference = ca
        .iter()
        .zip(cb)
        .map(|(x, y)| (x.t - y.t).abs())
        .fold(0.0, f64::max);
    println!(
        "RK4 at {step:e} s: largest difference {difference:.2e} of the range; crossings \
         (rising, falling) per switch {counts:?}, {} in all, times within {time_difference:.1e} s",
        ca.len()
    );
    assert_eq!(ca.len(), cb.len());
    assert!(ca.iter().zip(cb).all(|(x, y)| x.source == y.source
        && x.direction == y.direction
        && x.chatter == y.chatter));
    assert!(time_difference < 1e-12, "{time_difference}");
    // The valve leaves its seat and the follower its cam, and both come back.
    assert!(counts[..2]
        .iter()
        .all(|&(rising, falling)| rising >= 1 && falling >= 1));
    assert!(difference < 1e-11, "{difference}");
}

/// `text` (a random descriptor of `nbm_testkit::descriptors`) with every contact unilateral,
/// most with a lash, and most branches' last main mass on a seat near the base circle.
fn with_unilateral_elements(rng: &mut StdRng, text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        match line.strip_prefix("      main: [") {
            Some(entries) => {
                let entries = entries.strip_suffix("}]").expect("a flow list of mappings");
                let seat = if rng.gen_bool(0.7) {
                    format!(
                        ", seat: {{ stiffness: {}, zeta: {}, position: {} }} ",
                        rng.gen_range(1e6..1e8),
                        rng.gen_range(0.0..0.3),
                        rng.gen_range(-1e-4..1e-4)
                    )
                } else {
                    String::new()
                };
                out.push_str(&format!("      main: [{entries}{seat}}}]\n"));
                let contact = if rng.gen_bool(0.8) {
                    format!("{{ unilateral: {{ lash: {} }} }}", rng.gen_range(0.0..3e-4))
                } else {
                    "unilateral".to_string()
                };
                out.push_str(&format!("      contact: {contact}\n"));
            }
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

#[test]
fn random_unilateral_models_run_to_the_end_and_only_push() {
    const MODELS: u64 = 64;
    let mut switches = 0;
    let mut crossings = 0;
    for seed in 0..MODELS {
        let mut rng = StdRng::seed_from_u64(seed);
        let bilateral = random_descriptor(&mut rng, 1..=3, Regime::Forced);
        let text = with_unilateral_elements(&mut rng, &bilateral);
        let model = DynamicModel::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert!(model
            .contact_laws()
            .iter()
            .all(|&law| law == ContactLaw::Unilateral));
        switches += model.switches().len();
        let integrator = Dopri5::new(model.dim(), Dopri5Options::default()).unwrap();
        let start = rigid_rotation(&model, rng.gen_range(30.0..120.0));
        let mut simulation = Simulation::new(&model, integrator, start, revolutions(0.25, 360))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        let finish = simulation
            .run()
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"));
        assert_eq!(finish, Finish::Completed { revolutions: 0.25 }, "{text}");
        assert_eq!(simulation.samples().len(), 90);
        crossings += simulation.crossings().len();
        for s in simulation.samples() {
            for (k, element) in model.switches().iter().enumerate() {
                let gap = s.gaps[k];
                assert!(gap.is_finite() && gap >= 0.0, "seed {seed}: {gap}\n{text}");
                if let Switch::Contact { cam } = *element {
                    let force = s.contact_forces[cam];
                    assert!(force >= 0.0, "seed {seed}: contact force {force}\n{text}");
                    // Apart, a follower feels nothing from its cam.
                    assert!(
                        gap == 0.0 || force == 0.0,
                        "seed {seed}: {gap} {force}\n{text}"
                    );
                }
            }
        }
    }
    println!("{MODELS} random models, {switches} unilateral elements, {crossings} crossings");
    assert!(crossings > MODELS as usize, "the elements did switch");
}

const WEAK_SPRING: &str = include_str!("../examples/models/weak_spring.yaml");

nbm_runtime::nbm_model! { struct WeakSpring = "examples/models/weak_spring.yaml"; }

/// A run's end, samples and crossings, bit for bit: a bilateral crossing's rate is NaN, which
/// `==` would not equal to itself.
type Bits = (
    Finish,
    Vec<Vec<u64>>,
    Vec<(EventSource, Direction, [u64; 3], bool)>,
);

/// One revolution of the weak spring's model at 1000 rpm, as bits.
fn weak_spring_run<D, M>(model: &M) -> Bits
where
    D: nbm_runtime::nalgebra::Dim,
    M: System<D>,
    nbm_runtime::nalgebra::DefaultAllocator: nbm_runtime::nalgebra::allocator::Allocator<D>
        + nbm_runtime::nalgebra::allocator::Allocator<D, D>,
{
    assert_eq!(model.contact_laws(), [ContactLaw::Bilateral]);
    assert!(model.switches().is_empty());
    let integrator = Dopri5::new(model.dim(), dopri(1e-9)).unwrap();
    let start = rigid_rotation(model, SPEED);
    let mut simulation = Simulation::new(model, integrator, start, revolutions(1.0, 360)).unwrap();
    let finish = simulation.run().unwrap();
    // The follower would leave its cam: the bilateral law reports it and holds on.
    assert!(simulation.crossings().iter().any(|c| c.is_contact_loss()));
    assert!(simulation
        .samples()
        .iter()
        .any(|s| s.contact_forces[0] < 0.0));
    let samples = simulation
        .samples()
        .iter()
        .map(|s| {
            assert!(s.gaps.is_empty());
            [s.angle, s.t]
                .into_iter()
                .chain(s.q.iter().copied())
                .chain(s.qd.iter().copied())
                .chain(s.contact_forces.iter().copied())
                .map(f64::to_bits)
                .collect()
        })
        .collect();
    let crossings = simulation
        .crossings()
        .iter()
        .map(|c| {
            let numbers = [c.t, c.angle, c.rate.unwrap_or(f64::NAN)].map(f64::to_bits);
            (c.source, c.direction, numbers, c.chatter)
        })
        .collect();
    (finish, samples, crossings)
}

#[test]
fn an_explicit_bilateral_contact_changes_nothing() {
    let explicit = WEAK_SPRING.replace("  branch:\n", "  branch:\n    contact: bilateral\n");
    assert!(explicit.contains("contact: bilateral"));
    let dynamic = weak_spring_run(&DynamicModel::from_yaml(WEAK_SPRING).unwrap());
    let dynamic_explicit = weak_spring_run(&DynamicModel::from_yaml(&explicit).unwrap());
    assert!(
        dynamic == dynamic_explicit,
        "DynamicModel: the explicit law changed the run"
    );
    let generated = weak_spring_run(&WeakSpring::from_yaml(WEAK_SPRING).unwrap());
    let generated_explicit = weak_spring_run(&WeakSpring::from_yaml(&explicit).unwrap());
    assert!(
        generated == generated_explicit,
        "generated: the explicit law changed the run"
    );
}

#[test]
fn a_stopping_event_at_a_switch_ends_the_run_there() {
    let model = drop_model("unilateral");
    let start = falling_follower(&model, 1e-4);
    let integrator = Dopri5::new(model.dim(), dopri(1e-12)).unwrap();
    let landed = |_: f64, q: &DVector<f64>, qd: &DVector<f64>| model.engagement(0, q, qd).margin();
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(0.01, 3600))
        .unwrap()
        .with_event(Event::new("landed", Direction::Rising, landed).stopping());
    let finish = simulation.run().unwrap();
    let landing = 1e-4 / DROP_SPEED;
    match finish {
        Finish::Stopped { event: 0, t } => assert!((t - landing).abs() < 1e-10, "{t}"),
        other => panic!("the run should stop on landing at {landing} s: {other:?}"),
    }
}

/// The Jacobian of the revolution map `x ↦ x(φ0 + 2π)` on the section of the start's motor angle
/// (over every coordinate and rate but φ0), by central differences of runs at rtol 1e-13 that
/// locate every switch on their way. Its eigenvalues are the motion's nontrivial Floquet
/// multipliers.
fn section_map(model: &DynamicModel, start: &State<Dyn>) -> DMatrix<f64> {
    let n = model.dof();
    let one_revolution = |from: State<Dyn>| {
        let integrator = Dopri5::new(model.dim(), dopri(1e-13)).unwrap();
        let mut simulation = Simulation::new(model, integrator, from, revolutions(1.0, 4)).unwrap();
        simulation.run().unwrap();
        let end = simulation.state();
        DVector::from_iterator(2 * n, end.q.iter().chain(end.qd.iter()).copied())
    };
    let x0 = DVector::from_iterator(2 * n, start.q.iter().chain(start.qd.iter()).copied());
    let at = |x: &DVector<f64>| State {
        t: start.t,
        q: x.rows(0, n).into_owned(),
        qd: x.rows(n, n).into_owned(),
    };
    let mut map = DMatrix::zeros(2 * n - 1, 2 * n - 1);
    for i in 1..2 * n {
        let step = 1e-5 * x0[i].abs().max(if i < n { 1e-4 } else { 1e-2 });
        let (mut plus, mut minus) = (x0.clone(), x0.clone());
        plus[i] += step;
        minus[i] -= step;
        let change = (one_revolution(at(&plus)) - one_revolution(at(&minus))) / (2.0 * step);
        for k in 1..2 * n {
            map[(k - 1, i - 1)] = change[k];
        }
    }
    map
}

/// A follower whose own motion lasts over a revolution (the contact mode keeps about a third of
/// its amplitude), so that the multipliers carry what happens at each switch: at 850 rpm it
/// leaves its cam once a revolution; at 880 rpm it lands, bounces twice and lands again. (From
/// 890 to 900 rpm its motion does not settle within the 400 revolutions the analysis allows.)
const BOUNCING_FOLLOWER: &str = include_str!("../examples/models/bouncing_follower.yaml");

/// The moduli above 1e-6 of `multipliers`, by descending size.
fn moduli(multipliers: impl IntoIterator<Item = Complex<f64>>) -> Vec<f64> {
    let mut moduli: Vec<f64> = multipliers
        .into_iter()
        .map(|mu| mu.norm())
        .filter(|&r| r > 1e-6)
        .collect();
    moduli.sort_by(|a, b| b.total_cmp(a));
    moduli
}

#[test]
fn floquet_multipliers_through_separations_and_bounces_equal_finite_differences() {
    let model = DynamicModel::from_yaml(BOUNCING_FOLLOWER).unwrap();
    for (rpm, landings) in [(850.0, 1), (880.0, 3)] {
        let speed = rpm * TAU / 60.0;
        let model = model.with_drive(model.drive().at_speed(speed));
        let options = FloquetOptions {
            rtol: 1e-10,
            steady_tolerance: 1e-6,
            min_steps: 80_000,
            ..Default::default()
        };
        let simulation = steady_run(&model, speed, &options).unwrap();
        let floquet = floquet_of_steady(&simulation, options).unwrap();
        let first = &simulation.window()[0];
        let start = State {
            t: first.t,
            q: first.q.clone(),
            qd: first.qd.clone(),
        };
        let revolution = first.t..=first.t + floquet.period;
        let landed = simulation
            .crossings()
            .iter()
            .filter(|c| c.direction == Direction::Rising && revolution.contains(&c.t))
            .count();
        assert_eq!(landed, landings, "{rpm} rpm");
        assert_eq!(floquet.switches, 2 * landings, "{rpm} rpm");
        assert_eq!(floquet.stability, Stability::Stable, "{rpm} rpm");

        let trivial = floquet.trivial;
        let saltation = moduli(
            floquet
                .multipliers
                .iter()
                .copied()
                .filter(|&mu| mu != trivial),
        );
        let differences = moduli(
            section_map(&model, &start)
                .complex_eigenvalues()
                .iter()
                .copied(),
        );
        println!(
            "{rpm} rpm: {} switches, trivial multiplier {trivial:.8}; |μ| from saltation \
             matrices {saltation:.8?}, from finite differences {differences:.8?}",
            floquet.switches
        );
        assert_eq!(saltation.len(), differences.len(), "{rpm} rpm");
        for (a, b) in saltation.iter().zip(&differences) {
            assert!((a - b).abs() < 1e-5, "{rpm} rpm: {a} vs {b}");
        }
        assert!((trivial - 1.0).norm() < 1e-5, "{rpm} rpm: {trivial}");
    }
}

const VALVE_BOUNCE: &str = include_str!("../examples/models/valve_bounce.yaml");

/// The summary of a steady run of valve_bounce.yaml at `rpm`.
fn valve_bounce_at(rpm: f64) -> nbm_runtime::simulate::BranchSummary {
    let model = DynamicModel::from_yaml(VALVE_BOUNCE).unwrap();
    let speed = rpm * TAU / 60.0;
    let model = model.with_drive(model.drive().at_speed(speed));
    let integrator = Dopri5::new(model.dim(), dopri(1e-6)).unwrap();
    let options = SimulationOptions {
        duration: Duration::steady_state(),
        ..Default::default()
    };
    let start = rigid_rotation(&model, speed);
    let mut simulation = Simulation::new(&model, integrator, start, options).unwrap();
    assert!(matches!(simulation.run().unwrap(), Finish::Steady { .. }));
    simulation.summary().branches.remove(0)
}

#[test]
fn the_lash_opening_on_the_seated_valve_is_no_loss_of_contact_and_a_jump_is() {
    let calm = valve_bounce_at(2000.0);
    let contact = calm.contact.expect("a unilateral contact");
    assert_eq!(contact.separations.len(), 1, "{contact:?}");
    assert!(contact.separations[0].seated, "{contact:?}");
    assert_eq!(calm.contact_loss, None);
    let seat = calm.seat.expect("a seat");
    assert!(
        (seat.landings_per_revolution - 1.0).abs() < 0.05,
        "{seat:?}"
    );
    assert_eq!(
        seat.bounces_per_revolution,
        seat.landings_per_revolution - 1.0
    );

    let floating = valve_bounce_at(2700.0);
    let contact = floating.contact.expect("a unilateral contact");
    let jump = contact
        .separations
        .iter()
        .find(|s| !s.seated)
        .expect("a jump");
    assert_eq!(floating.contact_loss, Some(jump.lift_off));
    assert!(jump
        .landing
        .is_some_and(|landing| landing.t > jump.lift_off.t));
    assert!(floating.seat.expect("a seat").bounces_per_revolution >= 1.0);
}

#[test]
fn parameters_without_a_compiled_seat_are_refused_by_name() {
    // Branch 1's valve without its seat; branch 2 keeps its own.
    let seated = "closing: { stiffness: 2.0e4, zeta: 0.02, force: 250.0 },\n            \
                  seat: { stiffness: 1.0e8, zeta: 0.1, position: 0.0 } }";
    assert!(VALVE_TRAIN.contains(seated));
    let unseated = VALVE_TRAIN.replace(
        seated,
        "closing: { stiffness: 2.0e4, zeta: 0.02, force: 250.0 } }",
    );
    let error = ValveTrain::from_yaml(&unseated).unwrap_err().to_string();
    assert_eq!(
        error,
        "the parameters have 1 seats (compiled from the descriptor's `seat`s) for a model with 2"
    );
}
