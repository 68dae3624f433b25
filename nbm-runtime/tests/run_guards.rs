//! Every run progresses or fails clearly, and no summary lies: the step floor and the step
//! budget of a revolution, a stalled, reversed or runaway motor, an event storm, divergence at a
//! fixed step too large, the fixed-step limit of the fastest mode, the summary's verdict, and
//! the bounded eigen solver.

use std::f64::consts::{PI, TAU};

use nbm_runtime::analysis::{
    eigenvalues, fixed_step_limit, modes, AnalysisError, StepBound, SCHUR_ITERATIONS_PER_ROW,
};
use nbm_runtime::drive::rad_per_s;
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, MethodName, Rk4, Stepping,
};
use nbm_runtime::nalgebra::{DMatrix, Dyn};
use nbm_runtime::simulate::{
    rigid_rotation, Duration, Simulation, SimulationError, SimulationOptions, Withheld,
    MIN_SAMPLES_PER_REVOLUTION, MIN_STEPS_PER_REVOLUTION,
};
use nbm_runtime::{ContactLaw, DynamicModel, System};

/// One follower on a cycloidal cam (the example `weak_spring.yaml`): a heavy motor, a stiff
/// shaft, a stiff contact and a 60 N preload, so that at 1000 rpm it leaves its cam late in the
/// rise. `{shaft}`, `{drive}` and `{mass}` are filled in by each case.
const FOLLOWER: &str = "
de: [[1, 1], [0, 1], [0, 0]]
params:
  motor: { inertia: 50.0, drive: DRIVE }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: SHAFT, zeta: 0.1 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: MASS, stiffness: 1.0e8, zeta: 0.7,
            closing: { stiffness: 1.0e3, zeta: 0.0, force: 60.0 } }
";

const NOMINAL: &str = "{ linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } }";

fn follower(shaft: &str, drive: &str, mass: &str) -> DynamicModel {
    let text = FOLLOWER
        .replace("SHAFT", shaft)
        .replace("DRIVE", drive)
        .replace("MASS", mass);
    DynamicModel::from_yaml(&text).expect("a valid model")
}

fn nominal() -> DynamicModel {
    follower("1.0e7", NOMINAL, "0.3")
}

fn dopri5(model: &DynamicModel) -> Dopri5<Dyn> {
    let options = Dopri5Options {
        max_steps: usize::MAX,
        ..Default::default()
    };
    Dopri5::new(model.dim(), options).unwrap()
}

fn revolutions(k: f64) -> SimulationOptions {
    SimulationOptions {
        duration: Duration::Revolutions(k),
        ..Default::default()
    }
}

const SPEED: f64 = 1000.0 * TAU / 60.0;

fn run<I: Integrator<Dyn>>(
    model: &DynamicModel,
    integrator: I,
    options: SimulationOptions,
) -> (Result<nbm_runtime::simulate::Finish, SimulationError>, f64) {
    let start = rigid_rotation(model, SPEED);
    let mut simulation = Simulation::new(model, integrator, start, options).unwrap();
    let outcome = simulation.run();
    (outcome, simulation.state().t)
}

#[test]
fn a_step_below_the_floor_ends_the_run_naming_the_coordinate_that_limits_it() {
    // A shaft of 1e11 N m/rad on 1e-3 kg m², the stiffest the loader takes (1e7 rad/s):
    // DOPRI5's stability holds its step near 3e-7 s, below 1e-4 of the 0.06 s revolution.
    let model = follower("1.0e11", NOMINAL, "0.3");
    let options = SimulationOptions {
        min_step: 1e-4,
        ..revolutions(1.0)
    };
    let (outcome, _) = run(&model, dopri5(&model), options);
    match outcome {
        Err(
            ref error @ SimulationError::StepTooSmall {
                step,
                floor,
                period,
                ref coordinate,
                ..
            },
        ) => {
            assert!((period - TAU / SPEED).abs() < 1e-15, "{period}");
            assert!((floor - 1e-4 * period).abs() < 1e-18, "{floor}");
            assert!(step < floor, "{step} {floor}");
            assert!(model.coordinates().contains(coordinate), "{coordinate}");
            let text = error.to_string();
            assert!(text.contains("the run cannot progress"), "{text}");
            assert!(
                text.contains(&format!("held down by the error of {coordinate}")),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_revolution_of_too_many_steps_ends_the_run() {
    // The stiffest shaft the loader takes needs some 2e5 steps a revolution.
    let model = follower("1.0e11", NOMINAL, "0.3");
    let options = SimulationOptions {
        max_steps_per_revolution: 2000,
        ..revolutions(1.0)
    };
    let start = rigid_rotation(&model, SPEED);
    let mut simulation = Simulation::new(&model, dopri5(&model), start, options).unwrap();
    let error = simulation.run().unwrap_err();
    match &error {
        SimulationError::TooManySteps { steps, limit, t } => {
            assert_eq!(*steps, 2000);
            // 2000 steps of some 2.7e-7 s: within a hundredth of the revolution.
            assert!(*t < 1e-2 * TAU / SPEED, "{t}");
            assert!(limit.contains("held down by the error of"), "{limit}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(simulation.integrator().stats().accepted, 2001);
    assert!(error
        .to_string()
        .contains("more than 2000 steps within one revolution"));
}

#[test]
fn a_fixed_step_too_fine_for_a_revolution_is_refused_at_once() {
    let model = nominal();
    let start = rigid_rotation(&model, SPEED);
    let rk4 = Rk4::new(model.dim(), 1e-12).unwrap();
    let refused = Simulation::new(&model, rk4, start, revolutions(1.0)).map(drop);
    match refused {
        Err(
            ref error @ SimulationError::StepTooFine {
                step,
                steps,
                allowed,
            },
        ) => {
            assert_eq!(step, 1e-12);
            assert!(
                (steps - TAU / SPEED / 1e-12).abs() < 1e-3 * steps,
                "{steps}"
            );
            assert_eq!(allowed, 100_000);
            assert!(
                error.to_string().contains("6.000e10 steps a revolution"),
                "{error}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_braking_motor_stalls_when_its_speed_reverses() {
    let model = follower("1.0e7", "{ constant: -20000.0 }", "0.3");
    // −20000 N m on 50 kg m² stops 104.7 rad/s in 0.26 s, after 13.7 rad: far from the ten
    // revolutions to run, and from their time limit of 12 s.
    let (outcome, t_end) = run(&model, dopri5(&model), revolutions(10.0));
    match outcome {
        Err(ref error @ SimulationError::Reversed { t, speed }) => {
            assert!(speed <= 0.0 && speed > -1.0, "{speed}");
            assert!((t - 50.0 * SPEED / 20000.0).abs() < 0.01, "{t}");
            assert_eq!(t, t_end);
            assert!(
                error.to_string().contains("its speed reversed to"),
                "{error}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_motor_held_slow_stalls_after_a_revolutions_time() {
    // The characteristic pulls the motor down to 0.5 rad/s, under 1 % of the start's 104.7.
    let model = follower(
        "1.0e7",
        "{ linear: { torque: 0.0, speed: 0.5, slope: 5.0e4 } }",
        "0.3",
    );
    let (outcome, _) = run(&model, dopri5(&model), revolutions(1.0));
    match outcome {
        Err(
            ref error @ SimulationError::Stalled {
                t,
                speed,
                since,
                threshold,
            },
        ) => {
            assert!((threshold - 0.01 * SPEED).abs() < 1e-12, "{threshold}");
            assert!(speed < threshold && speed > 0.0, "{speed}");
            let period = TAU / SPEED;
            assert!(
                t - since >= period && t - since < 1.1 * period,
                "{since} {t}"
            );
            assert!(error.to_string().contains("the motor stalled"), "{error}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_runaway_drive_ends_the_run() {
    // A negative slope feeds the speed back: it grows as e^(1000 t / 50).
    let model = follower(
        "1.0e7",
        "{ linear: { torque: 100.0, speed: 104.72, slope: -1000.0 } }",
        "0.3",
    );
    let (outcome, _) = run(&model, dopri5(&model), revolutions(1.0e4));
    match outcome {
        Err(
            ref error @ SimulationError::Runaway {
                speed,
                start,
                factor,
                ..
            },
        ) => {
            assert_eq!(factor, 100.0);
            assert_eq!(start, SPEED);
            assert!(speed > 100.0 * SPEED && speed < 110.0 * SPEED, "{speed}");
            assert!(error.to_string().contains("the motor ran away"), "{error}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_bilateral_follower_leaving_its_cam_too_often_is_an_event_storm() {
    // At 1000 rpm the follower leaves its cam twice a revolution.
    let model = nominal();
    let start = rigid_rotation(&model, SPEED);
    let options = revolutions(1.0);
    let mut simulation = Simulation::new(&model, dopri5(&model), start.clone(), options).unwrap();
    simulation.run().unwrap();
    assert_eq!(simulation.contact_losses().count(), 2);
    let storm = SimulationOptions {
        max_contact_events_per_revolution: 1,
        ..options
    };
    let mut simulation = Simulation::new(&model, dopri5(&model), start, storm).unwrap();
    match simulation.run() {
        Err(ref error @ SimulationError::EventStorm { branch, losses, t }) => {
            assert_eq!((branch, losses), (1, 1));
            let second = simulation.contact_losses().nth(1).expect("two losses").t;
            assert_eq!(t, simulation.state().t);
            assert!(t >= second, "{t} {second}");
            assert!(
                error.to_string().contains("left its cam more than 1 times"),
                "{error}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_unilateral_contact_beyond_the_events_of_a_revolution_is_chatter() {
    let text = FOLLOWER
        .replace("SHAFT", "1.0e7")
        .replace("DRIVE", NOMINAL)
        .replace("MASS", "0.3");
    let model = DynamicModel::from_yaml_with_law(&text, Some(ContactLaw::Unilateral)).unwrap();
    let start = rigid_rotation(&model, 3.0 * SPEED);
    let options = SimulationOptions {
        max_contact_events_per_revolution: 1,
        ..revolutions(2.0)
    };
    let mut simulation = Simulation::new(&model, dopri5(&model), start, options).unwrap();
    simulation.run().unwrap();
    let chatter = simulation.crossings().iter().filter(|c| c.chatter).count();
    assert!(chatter > 0, "{:?}", simulation.crossings());
    let summary = simulation.summary();
    let contact = summary.branches[0]
        .contact
        .as_ref()
        .expect("a unilateral contact");
    assert!(contact.chattering > 0);
    assert!(summary
        .to_string()
        .contains("switches stepped over (chattering)"));
}

#[test]
fn rk4_beyond_its_stability_limit_diverges_naming_the_coordinate() {
    let model = nominal();
    let start = rigid_rotation(&model, SPEED);
    let limit = fixed_step_limit(&model, &start, MethodName::Rk4)
        .unwrap()
        .unwrap();
    let rk4 = Rk4::new(model.dim(), 1.1 * limit.limit).unwrap();
    let (outcome, _) = run(&model, rk4, revolutions(1.0));
    match outcome {
        Err(ref error @ SimulationError::Diverged { ref coordinate, .. }) => {
            assert!(model.coordinates().contains(coordinate), "{coordinate}");
            assert!(error.to_string().contains("the motion diverged"), "{error}");
        }
        other => panic!("{other:?}"),
    }
    // Just inside the limit the same run completes.
    let rk4 = Rk4::new(model.dim(), 0.9 * limit.limit).unwrap();
    run(&model, rk4, revolutions(1.0)).0.unwrap();
}

#[test]
fn generalized_alpha_at_a_step_too_large_fails_naming_the_coordinate() {
    let model = DynamicModel::from_yaml(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../examples/models/bouncing_follower.yaml"
        ))
        .unwrap(),
    )
    .unwrap();
    let options = GeneralizedAlphaOptions {
        stepping: Stepping::Fixed(1e-2),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let alpha = AlphaCoefficients::chung_hulbert(0.9).unwrap();
    let integrator = GeneralizedAlpha::new(model.dim(), alpha, options).unwrap();
    let start = rigid_rotation(&model, SPEED);
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(1.0)).unwrap();
    let error = simulation.run().unwrap_err();
    let text = error.to_string();
    assert!(
        matches!(error, SimulationError::Integration { .. }),
        "{error:?}"
    );
    assert!(text.contains("Newton iteration did not converge"), "{text}");
    assert!(text.contains("(largest residual in y1)"), "{text}");
    assert!(!text.contains("coordinate 1"), "{text}");
    // The summary of the failed run gives no verdict on contact.
    let summary = simulation.summary();
    assert!(matches!(summary.withheld, Some(Withheld::RunFailed { .. })));
    assert!(!summary.to_string().contains("contact kept"), "{summary}");
}

/// A motor and one flywheel on a shaft, undamped, without drive torque: one vibration at
/// `ω² = k (1/J0 + 1/J1)`, and the free rotation.
fn flywheel() -> (DynamicModel, f64) {
    let (j0, j1, k): (f64, f64, f64) = (0.5, 2.0e-3, 5.0e4);
    let model = DynamicModel::from_yaml(&format!(
        "
de: [[1, 1], [0, 0], [0, 0]]
params:
  motor: {{ inertia: {j0}, drive: {{ constant: 0.0 }} }}
  branch:
    shaft: {{ inertia: {j1}, stiffness: {k}, zeta: 0.0 }}
"
    ))
    .unwrap();
    (model, (k * (1.0 / j0 + 1.0 / j1)).sqrt())
}

#[test]
fn the_fixed_step_limit_of_a_mass_on_a_spring_is_the_closed_form() {
    let (model, omega) = flywheel();
    let start = rigid_rotation(&model, 10.0);
    let limit = |method| fixed_step_limit(&model, &start, method).unwrap().unwrap();
    // RK4 on the imaginary axis: |hλ| ≤ 2√2.
    let rk4 = limit(MethodName::Rk4);
    assert_eq!(rk4.bound, StepBound::Stability);
    assert!(
        (rk4.limit * omega / 8f64.sqrt() - 1.0).abs() < 1e-6,
        "{}",
        rk4.limit * omega
    );
    assert!((rk4.frequency_hz() - omega / TAU).abs() < 1e-9 * omega);
    // DOPRI5 barely reaches the imaginary axis: its limit for an undamped mode is near 1/ω.
    let dopri5 = limit(MethodName::Dopri5);
    assert!(
        (dopri5.limit * omega - 1.0).abs() < 0.01,
        "{}",
        dopri5.limit * omega
    );
    // Generalized-α: two steps a period.
    let alpha = limit(MethodName::GenAlpha);
    assert_eq!(alpha.bound, StepBound::Resolution);
    assert!(
        (alpha.limit * omega / PI - 1.0).abs() < 1e-9,
        "{}",
        alpha.limit
    );
    let too_large = rk4.check(1.01 * rk4.limit).unwrap_err().to_string();
    assert!(too_large.contains("rk4's stability limit"), "{too_large}");
    assert!(
        too_large.contains(&format!("the mode at {:.1} Hz", omega / TAU)),
        "{too_large}"
    );
    rk4.check(0.99 * rk4.limit).unwrap();
}

#[test]
fn the_rk4_limit_is_where_the_run_turns_unstable() {
    // The flywheel started twisted: inside the limit the twist stays bounded, beyond it grows.
    let (model, omega) = flywheel();
    let mut start = rigid_rotation(&model, 10.0);
    start.q[1] = 1e-3;
    let limit = 8f64.sqrt() / omega;
    let peak = |h: f64| {
        let rk4 = Rk4::new(model.dim(), h).unwrap();
        let options = SimulationOptions {
            samples_per_revolution: 360,
            ..revolutions(5.0)
        };
        let mut simulation = Simulation::new(&model, rk4, start.clone(), options).unwrap();
        let _ = simulation.run();
        simulation
            .samples()
            .iter()
            .map(|s| (s.q[1] - s.q[0]).abs())
            .fold(0.0, f64::max)
    };
    assert!(peak(0.98 * limit) < 2e-3);
    assert!(peak(1.05 * limit) > 1e-2);
}

#[test]
fn a_summary_of_too_few_steps_or_samples_withholds_its_verdict() {
    let model = follower("1.0e7", NOMINAL, "0.3");
    let speed = rad_per_s(300.0);
    let start = rigid_rotation(&model, speed);
    // At 300 rpm the follower keeps its cam: the verdict of a resolved run.
    let mut good =
        Simulation::new(&model, dopri5(&model), start.clone(), revolutions(1.0)).unwrap();
    good.run().unwrap();
    let summary = good.summary();
    assert_eq!(summary.withheld, None);
    assert!(summary.to_string().contains("contact kept"), "{summary}");
    // One generalized-α step over the whole revolution.
    let options = GeneralizedAlphaOptions {
        stepping: Stepping::Fixed(1.0),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let alpha = AlphaCoefficients::chung_hulbert(0.9).unwrap();
    let integrator = GeneralizedAlpha::new(model.dim(), alpha, options).unwrap();
    let mut coarse = Simulation::new(&model, integrator, start.clone(), revolutions(1.0)).unwrap();
    coarse.run().unwrap();
    let summary = coarse.summary();
    assert_eq!(
        summary.withheld,
        Some(Withheld::TooFewSteps {
            per_revolution: 1.0
        })
    );
    let text = summary.to_string();
    assert!(!text.contains("contact kept"), "{text}");
    assert!(
        text.contains(&format!(
            "1.00 integrator steps a revolution, fewer than the {MIN_STEPS_PER_REVOLUTION}"
        )) || text.contains("would LEAVE"),
        "{text}"
    );
    // Eight samples a revolution.
    let sparse = SimulationOptions {
        samples_per_revolution: 8,
        ..revolutions(1.0)
    };
    let mut few = Simulation::new(&model, dopri5(&model), start, sparse).unwrap();
    few.run().unwrap();
    let summary = few.summary();
    assert_eq!(
        summary.withheld,
        Some(Withheld::TooFewSamples { per_revolution: 8 })
    );
    let text = summary.to_string();
    assert!(!text.contains("contact kept"), "{text}");
    assert!(
        text.contains(&format!(
            "no verdict on contact: 8 samples a revolution, fewer than the \
             {MIN_SAMPLES_PER_REVOLUTION}"
        )),
        "{text}"
    );
}

#[test]
fn a_negative_contact_force_without_a_located_loss_is_no_contact_kept() {
    // One generalized-α step of a revolution at 1000 rpm: its samples pull the follower, its
    // single step locates nothing.
    let model = nominal();
    let options = GeneralizedAlphaOptions {
        stepping: Stepping::Fixed(1.0),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let alpha = AlphaCoefficients::chung_hulbert(0.9).unwrap();
    let integrator = GeneralizedAlpha::new(model.dim(), alpha, options).unwrap();
    let start = rigid_rotation(&model, SPEED);
    let mut simulation = Simulation::new(&model, integrator, start, revolutions(1.0)).unwrap();
    simulation.run().unwrap();
    let summary = simulation.summary();
    let branch = &summary.branches[0];
    assert_eq!(branch.contact_loss, None);
    let force = branch.min_contact_force.unwrap().value;
    assert!(force < 0.0, "{force}");
    assert!(branch.leaves_cam());
    let text = summary.to_string();
    assert!(text.contains("the follower would LEAVE the cam"), "{text}");
    assert!(!text.contains("contact kept"), "{text}");
}

#[test]
fn the_eigenvalues_of_a_matrix_of_1e300_scales_converge() {
    // The companion matrix of λ² + 1e-300 λ + 1e-300 … and one whose entries span 1e-300 to
    // 1e300: the balancing that used to spin is bounded, the result exact to rounding.
    let tiny = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1e-300, 0.0]);
    let values = eigenvalues(&tiny).unwrap();
    for l in &values {
        assert!((l.im.abs() / 1e-150 - 1.0).abs() < 1e-12, "{l}");
        assert!(l.re.abs() < 1e-160, "{l}");
    }
    let wide = DMatrix::from_row_slice(
        3,
        3,
        &[0.0, 1e300, 0.0, 1e-300, 0.0, 1e-300, 0.0, 1e300, 2.0],
    );
    let values = eigenvalues(&wide).unwrap();
    assert_eq!(values.len(), 3);
    assert!(values.iter().all(|l| l.re.is_finite() && l.im.is_finite()));
    let error = AnalysisError::NoConvergence {
        iterations: SCHUR_ITERATIONS_PER_ROW * 10,
    };
    assert_eq!(
        error.to_string(),
        "the eigenvalues did not converge in 1000 iterations"
    );
}

#[test]
fn the_modes_of_a_mass_of_1e300_end() {
    // The loader refuses such a mass (below 1e-9 kg); the model itself takes any positive
    // finite one, so it is built from parameters changed after loading.
    let text = FOLLOWER
        .replace("SHAFT", "1.0e7")
        .replace("DRIVE", NOMINAL)
        .replace("MASS", "0.3");
    let loaded = nbm_core::yaml::load(&text).unwrap();
    let nbm_core::yaml::ParamsState::Complete(mut values) = loaded.params else {
        panic!("the follower's parameters are complete")
    };
    values.mains[0].mass = 1e-300;
    let model = DynamicModel::new(loaded.layout, &loaded.contacts, &values).unwrap();
    let start = rigid_rotation(&model, SPEED);
    let found = modes(&model, 0.0, &start.q, &start.qd).unwrap();
    // The follower's own mode: its contact and closing springs on 1e-300 kg.
    let expected = ((1.0e8 + 1.0e3) / 1e-300_f64).sqrt() / TAU;
    let fastest = found
        .oscillatory()
        .map(|m| m.frequency_hz)
        .fold(0.0, f64::max);
    assert!(
        (fastest / expected - 1.0).abs() < 1e-6,
        "{fastest:e} {expected:e}"
    );
}
