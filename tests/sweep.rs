//! Sweeps: the same table in any order and with any number of threads, each row the single run
//! it stands for, the separation speed against the quasi-static one, a parameter sweep against
//! the statics of the preload, and the performance checks.

use std::convert::Infallible;
use std::f64::consts::{PI, TAU};

use nbm_runtime::simulate::{Duration, Requirements, Violation};
use nbm_runtime::sweep::{
    parameter_sweep, run_variant, speed_sweep, Sweep, SweepError, SweepOptions, VariantError,
};
use nbm_runtime::{DynamicModel, LoadError};

const WEAK_SPRING: &str = include_str!("../examples/models/weak_spring.yaml");

fn options(threads: usize) -> SweepOptions {
    SweepOptions {
        // The summary describes the last of three revolutions, away from the unloaded start.
        duration: Duration::Revolutions(3.0),
        samples_per_revolution: 180,
        rtol: 1e-7,
        threads: Some(threads),
        progress: false,
        poincare: None,
    }
}

/// The model with its drive characteristic moved to each speed of the sweep.
fn at_speed(model: &DynamicModel) -> impl Fn(f64) -> Result<DynamicModel, Infallible> + Sync + '_ {
    |rpm| Ok(model.with_drive(model.drive().at_speed(rpm * TAU / 60.0)))
}

/// One variant at `rpm`, its drive moved there.
fn single(model: &DynamicModel, rpm: f64) -> nbm_runtime::sweep::VariantResult {
    run_variant(&at_speed(model)(rpm).unwrap(), rpm, &options(1)).unwrap()
}

fn csv<E: std::fmt::Display>(sweep: &Sweep<E>) -> String {
    let mut out = Vec::new();
    sweep.write_csv(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn a_sweep_gives_the_same_table_in_any_order_and_with_any_number_of_threads() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let rpms: Vec<f64> = (1..=8).map(|k| 150.0 * k as f64).collect();
    let one = speed_sweep(&rpms, at_speed(&model), &options(1)).unwrap();
    let two = speed_sweep(&rpms, at_speed(&model), &options(2)).unwrap();
    let four = speed_sweep(&rpms, at_speed(&model), &options(4)).unwrap();
    assert_eq!(one, two);
    assert_eq!(one, four);
    assert_eq!(csv(&one), csv(&two));
    let reversed: Vec<f64> = rpms.iter().rev().copied().collect();
    let backwards = speed_sweep(&reversed, at_speed(&model), &options(2)).unwrap();
    for (row, mirrored) in one.rows.iter().zip(backwards.rows.iter().rev()) {
        assert_eq!(row, mirrored);
    }
    // Rows are in the order asked for, and every one is the single run at its speed.
    assert_eq!(one.rows.iter().map(|r| r.rpm).collect::<Vec<_>>(), rpms);
    assert_eq!(
        one.rows[5].result.as_ref().unwrap(),
        &single(&model, rpms[5])
    );
    let text = csv(&one);
    assert_eq!(text.lines().count(), 1 + rpms.len());
    assert!(text.starts_with(
        "speed_rpm,status,finish,revolutions,speed_fluctuation_of_mean,lost_contact,peak1_of_lift,"
    ));
}

#[test]
fn the_separation_speed_is_close_to_the_quasi_static_one() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let rpms: Vec<f64> = (0..=20).map(|k| 500.0 + 25.0 * k as f64).collect();
    let sweep = speed_sweep(&rpms, at_speed(&model), &options(2)).unwrap();
    let separations = sweep.separation_speeds();
    assert_eq!(separations.len(), 1);
    let (branch, separation) = separations[0];
    assert_eq!(branch, 1);
    let separation = separation.expect("the follower leaves its cam within the sweep");
    // Quasi-statically the contact force is m P̈ + c′ P + g with P̈ = P″ Ω², cycloidal rise of
    // h = 10 mm over β = 90°: contact is lost from the speed at which it first touches zero,
    // Ω² = min over the decelerating half of −(c′ P + g) / (m P″).
    let (h, beta, m, c, g) = (0.01, PI / 2.0, 0.3, 1.0e3, 60.0);
    let critical = (0..=10_000)
        .map(|k| beta * (0.5 + 0.5 * k as f64 / 10_000.0))
        .filter_map(|x| {
            let u = TAU * x / beta;
            let p = h * (x / beta - u.sin() / TAU);
            let p2 = TAU * h / (beta * beta) * u.sin();
            (p2 < 0.0).then(|| (-(c * p + g) / (m * p2)).sqrt())
        })
        .fold(f64::INFINITY, f64::min);
    let quasi_static_rpm = critical * 60.0 / TAU;
    println!("separation at {separation:.1} rpm, quasi-statically {quasi_static_rpm:.1} rpm");
    assert!(
        (separation - quasi_static_rpm).abs() < 0.01 * quasi_static_rpm,
        "{separation} vs {quasi_static_rpm}"
    );
    // It lies between the last row that keeps contact and the first that loses it.
    let force = |rpm: f64| {
        let row = sweep.rows.iter().find(|r| r.rpm == rpm).unwrap();
        let summary = &row.result.as_ref().unwrap().summary;
        summary.branches[0].min_contact_force.unwrap().value
    };
    let first_loss = rpms.iter().copied().find(|&r| force(r) < 0.0).unwrap();
    assert!(separation <= first_loss && separation > first_loss - 25.0);
}

/// The weak-spring model with the closing spring's preload `force` (N) instead of 60 N.
fn with_preload(force: f64) -> Result<DynamicModel, LoadError> {
    DynamicModel::from_yaml(&WEAK_SPRING.replace("force: 60.0", &format!("force: {force:?}")))
}

/// The smallest contact force of the one branch in a row.
fn min_contact_force(sweep: &Sweep<LoadError>, row: usize) -> f64 {
    let result = sweep.rows[row].result.as_ref().unwrap();
    result.summary.branches[0].min_contact_force.unwrap().value
}

#[test]
fn a_parameter_sweep_runs_the_model_of_each_value_and_the_preload_adds_to_the_contact_force() {
    // At 1000 rpm, the descriptor's own drive speed, the 60 N follower leaves its cam.
    let rpm = 1000.0;
    // NaN is no YAML number: its model cannot be built.
    let preloads = [100.0, 80.0, 60.0, 40.0, 20.0, f64::NAN];
    let sweep =
        parameter_sweep("closing.force", &preloads, with_preload, rpm, &options(2)).unwrap();
    assert_eq!(sweep.parameter, "closing.force");
    assert_eq!(sweep.rows.len(), preloads.len());
    // Rows in the order asked for, each the single run of the model built with its value.
    for (row, &force) in sweep.rows.iter().zip(&preloads[..5]) {
        assert_eq!((row.rpm, row.value), (rpm, force));
        let single = run_variant(&with_preload(force).unwrap(), rpm, &options(1)).unwrap();
        assert_eq!(row.result.as_ref().unwrap(), &single, "{force} N");
    }
    // A value whose model cannot be built is a row with the builder's own error.
    let last = sweep.rows.last().unwrap();
    assert!(last.value.is_nan());
    match &last.result {
        Err(VariantError::Build(error)) => assert!(error.to_string().contains("closing.force")),
        other => panic!("{other:?}"),
    }
    // The preload is a constant force on a linear follower: statically the contact spring c₁
    // carries the share c₁ / (c₁ + c′) of it, the closing spring c′ the rest. The smallest
    // contact force over the revolution grows with the preload by as much.
    let (contact, closing) = (1.0e8, 1.0e3);
    let share = contact / (contact + closing);
    for k in 1..5 {
        let gained = min_contact_force(&sweep, k - 1) - min_contact_force(&sweep, k);
        let added = preloads[k - 1] - preloads[k];
        assert!(
            (gained / (share * added) - 1.0).abs() < 1e-4,
            "{gained} N for {added} N"
        );
    }
    assert!(min_contact_force(&sweep, 1) > 0.0, "80 N hold the follower");
    assert!(min_contact_force(&sweep, 2) < 0.0, "60 N let it go");
    let csv = csv(&sweep);
    assert!(
        csv.starts_with("speed_rpm,closing.force_N,status,"),
        "{csv}"
    );
    assert!(
        csv.lines().last().unwrap().starts_with("1000,NaN,\""),
        "{csv}"
    );
}

#[test]
fn a_sweep_without_threads_is_an_error() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let none = SweepOptions {
        threads: Some(0),
        ..options(1)
    };
    let error = speed_sweep(&[600.0], at_speed(&model), &none).unwrap_err();
    assert!(matches!(error, SweepError::NoThreads), "{error:?}");
    assert_eq!(error.to_string(), "a sweep needs at least one thread");
}

#[test]
fn performance_conditions_name_what_fails() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let slow = single(&model, 300.0).summary;
    let fast = single(&model, 1000.0).summary;
    let none = Requirements::default();
    assert_eq!(slow.violations(&none), vec![]);
    let lost = fast.violations(&none);
    assert!(
        matches!(lost.as_slice(), [Violation::ContactLost { branch: 1, .. }]),
        "{lost:?}"
    );
    // Limits tighter than what the slow run reaches are reported with the value reached.
    let peak = slow.branches[0].peak_follower.unwrap();
    let reached = peak.normalized.unwrap().abs();
    let strict = Requirements {
        min_contact_force: 1e6,
        max_peak_perturbation: Some(0.5 * reached),
        max_speed_fluctuation: Some(0.5 * slow.speed.fluctuation),
    };
    let broken = slow.violations(&strict);
    assert_eq!(broken.len(), 3, "{broken:?}");
    assert!(matches!(
        broken[0],
        Violation::ContactForce { branch: 1, .. }
    ));
    assert!(
        matches!(broken[1], Violation::Perturbation { branch: 1, value, .. } if value.abs() == reached)
    );
    assert!(matches!(broken[2], Violation::SpeedFluctuation { .. }));
    assert!(broken[2].to_string().contains("speed fluctuation"));
    let loose = Requirements {
        min_contact_force: 1.0,
        max_peak_perturbation: Some(2.0 * reached),
        max_speed_fluctuation: Some(2.0 * slow.speed.fluctuation),
    };
    assert_eq!(slow.violations(&loose), vec![]);
}
