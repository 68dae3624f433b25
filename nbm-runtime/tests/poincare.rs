//! The Poincaré section of a sweep on a system whose section is known in closed form: a damped
//! linear oscillator forced at the motor's angle, `ÿ + 2ζω ẏ + ω² y = a cos φ0`, the motor
//! turning at a constant speed Ω. Its steady response is `y = Re(X e^{iφ0})` with
//! `X = a / (ω² − Ω² + 2iζωΩ)`, so at φ0 = 2πk every revolution gives the same point
//! `(Re X, −Ω Im X)`: period 1.

use std::convert::Infallible;
use std::f64::consts::TAU;

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::simulate::{Duration, SimulationError};
use nbm_runtime::sweep::{
    run_variant, speed_sweep, PoincareSection, SectionPoint, SweepOptions, VariantError,
};
use nbm_runtime::{Coordinate, Jacobians, Matrices, Model};

/// 20 Hz, 50 % damping: the transient decays by e^{−2π ζ ω/Ω} a revolution, 0.12 at 1800 rpm.
const OMEGA: f64 = 20.0 * TAU;
const ZETA: f64 = 0.5;
/// The forcing's amplitude (m/s²).
const FORCING: f64 = 3.0;

#[derive(Clone, Copy)]
struct Forced;

impl Model<2> for Forced {
    fn coordinates(&self) -> [&'static str; 2] {
        ["phi0", "y"]
    }
    fn layout(&self) -> [Coordinate; 2] {
        [Coordinate::MOTOR, Coordinate::PLAIN]
    }
    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, 2>,
        qd: &SVector<f64, 2>,
        qdd: &SVector<f64, 2>,
        r: &mut SVector<f64, 2>,
    ) {
        let mut a = SVector::zeros();
        self.acceleration(t, q, qd, &mut a);
        *r = qdd - a;
    }
    fn acceleration(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        qd: &SVector<f64, 2>,
        qdd: &mut SVector<f64, 2>,
    ) {
        qdd[0] = 0.0;
        qdd[1] = FORCING * q[0].cos() - 2.0 * ZETA * OMEGA * qd[1] - OMEGA * OMEGA * q[1];
    }
    fn matrices(&self, _t: f64, q: &SVector<f64, 2>, _qd: &SVector<f64, 2>, out: &mut Matrices<2>) {
        *out = Matrices::zeros();
        out.mj[(0, 0)] = 1.0;
        out.mj[(1, 1)] = 1.0;
        out.mb[(1, 1)] = 2.0 * ZETA * OMEGA;
        out.mc[(1, 1)] = OMEGA * OMEGA;
        out.feq[1] = FORCING * q[0].cos();
    }
    fn jacobians(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        _qdd: &SVector<f64, 2>,
        out: &mut Jacobians<2>,
    ) {
        *out = Jacobians::zeros();
        out.dr_dqdd[(0, 0)] = 1.0;
        out.dr_dqdd[(1, 1)] = 1.0;
        out.dr_dqd[(1, 1)] = 2.0 * ZETA * OMEGA;
        out.dr_dq[(1, 0)] = FORCING * q[0].sin();
        out.dr_dq[(1, 1)] = OMEGA * OMEGA;
    }
    fn energy(&self, q: &SVector<f64, 2>, qd: &SVector<f64, 2>) -> f64 {
        0.5 * (qd[0] * qd[0] + qd[1] * qd[1] + OMEGA * OMEGA * q[1] * q[1])
    }
}

/// The steady response's `(y, ẏ)` at φ0 ≡ 0 for the motor at `speed` (rad/s).
fn closed_form(speed: f64) -> (f64, f64) {
    let (re, im) = (OMEGA * OMEGA - speed * speed, 2.0 * ZETA * OMEGA * speed);
    let norm = re * re + im * im;
    let (x_re, x_im) = (FORCING * re / norm, -FORCING * im / norm);
    (x_re, -speed * x_im)
}

/// Seven samples a revolution in the runs before the section: a crossing read from them rather
/// than located would be up to 26° off.
fn options(duration: Duration, coordinate: usize) -> SweepOptions {
    SweepOptions {
        duration,
        samples_per_revolution: 7,
        rtol: 1e-10,
        threads: Some(2),
        progress: false,
        poincare: Some(PoincareSection {
            coordinate,
            revolutions: 8,
        }),
    }
}

/// Every point at a multiple of 2π to 1e-9 rad, at the time the constant speed reaches it, in
/// consecutive revolutions from `first`.
fn assert_located(points: &[SectionPoint], speed: f64, first: usize) {
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p.revolution, first + k);
        let angle = TAU * p.revolution as f64;
        assert!((p.angle - angle).abs() < 1e-9, "{p:?}");
        assert!((p.t - angle / speed).abs() < 1e-9 / speed, "{p:?}");
    }
}

#[test]
fn the_section_of_a_forced_linear_oscillator_is_its_closed_form_steady_response() {
    // Below, at and above the resonance (1200 rpm). Twelve revolutions take the transient below
    // 0.12¹² ≈ 1e-11 of its start at 1800 rpm (less at the lower speeds), then eight are kept.
    let rpms = [600.0, 1200.0, 1800.0];
    let sweep = speed_sweep(
        &rpms,
        |_| Ok::<_, Infallible>(Forced),
        &options(Duration::Revolutions(12.0), 1),
    )
    .unwrap();
    for row in &sweep.rows {
        let result = row.result.as_ref().unwrap();
        let speed = row.rpm * TAU / 60.0;
        let (y, yd) = closed_form(speed);
        assert_eq!(result.section.len(), 8);
        assert_located(&result.section, speed, 13);
        // Period 1, and the closed form: what is left of the transient is 1e-11 of the
        // amplitude, and DOPRI5 at rtol 1e-10 keeps the global error of 20 revolutions of this
        // damped oscillator well within 1e-8 of it.
        let amplitude = y.hypot(yd / speed);
        for p in &result.section {
            assert!(
                (p.value - y).abs() < 1e-8 * amplitude,
                "{} rpm: {p:?}, y {y}",
                row.rpm
            );
            assert!(
                (p.rate - yd).abs() < 1e-8 * amplitude * speed,
                "{} rpm: {p:?}, y' {yd}",
                row.rpm
            );
        }
    }
    // Not a property of every forced system: the point moves with the speed (the phase lag
    // goes through 90° at the resonance), so agreement is not a constant answer.
    let at = |k: usize| sweep.rows[k].result.as_ref().unwrap().section[0].value;
    assert!(at(0) > 0.0 && at(2) < 0.0, "{} {}", at(0), at(2));

    // The motor as the coordinate: its angle at the section is the crossing, its rate Ω.
    let motor = run_variant(&Forced, 600.0, &options(Duration::Revolutions(1.0), 0)).unwrap();
    assert_located(&motor.section, TAU * 10.0, 2);
    for p in &motor.section {
        assert_eq!(p.value, p.angle);
        assert!((p.rate - TAU * 10.0).abs() < 1e-9);
    }
}

#[test]
fn after_a_steady_state_the_kept_revolutions_follow_it() {
    let speed = 600.0 * TAU / 60.0;
    let result = run_variant(&Forced, 600.0, &options(Duration::steady_state(), 1)).unwrap();
    let nbm_runtime::simulate::Finish::Steady { revolutions, .. } = result.finish else {
        panic!("{:?}", result.finish)
    };
    assert_eq!(result.section.len(), 8);
    assert_located(&result.section, speed, revolutions + 1);
    // The steady-state test's tolerance (1e-3 of the range) bounds what is left of the transient.
    let (y, _) = closed_form(speed);
    for p in &result.section {
        assert!((p.value - y).abs() < 1e-3 * y.abs(), "{p:?}, y {y}");
    }
}

#[test]
fn a_section_it_cannot_record_is_the_variants_error() {
    let invalid = |duration, coordinate, revolutions| {
        let options = SweepOptions {
            poincare: Some(PoincareSection {
                coordinate,
                revolutions,
            }),
            ..options(duration, coordinate)
        };
        match speed_sweep(&[600.0], |_| Ok::<_, Infallible>(Forced), &options)
            .unwrap()
            .rows[0]
            .result
        {
            Err(VariantError::Simulation(SimulationError::InvalidOptions(why))) => why,
            ref other => panic!("{other:?}"),
        }
    };
    let whole = Duration::Revolutions(4.0);
    assert!(invalid(whole, 2, 8).contains("coordinate"));
    assert!(invalid(whole, 1, 0).contains("at least one revolution"));
    assert!(invalid(Duration::Revolutions(4.5), 1, 8).contains("whole revolutions"));
}
