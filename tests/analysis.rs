//! Linearization, modes and Floquet multipliers against closed forms: a free–free torsional chain,
//! a follower chain on a rigid shaft, a model with constant coefficients (multipliers exp(λT))
//! and the Mathieu equation's first instability tongue.

use std::f64::consts::{PI, TAU};

use nbm_runtime::analysis::{
    eigenvalues, floquet, modes, monodromy, state_matrix, FloquetOptions, ModeKind, Stability,
};
use nbm_runtime::coordinate::{Coordinate, Kind};
use nbm_runtime::integrate::State;
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::simulate::rigid_rotation;
use nbm_runtime::{DynamicModel, Jacobians, Matrices, Model};
use nbm_testkit::models::Camshaft16;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn a_free_free_torsional_chain_has_its_closed_form_frequencies() {
    // Motor and four stations of equal inertia on equal shaft segments, no drive torque:
    // ω_m = 2 √(k/J) sin(m π / 10), m = 1 … 4, and one rigid-body rotation.
    let (j, k): (f64, f64) = (2.0e-3, 5.0e4);
    let yaml = format!(
        "de: [[1, 4], [0, 0], [0, 0]]\nparams:\n  motor: {{ inertia: {j}, drive: {{ constant: 0.0 }} }}\n  branch:\n    shaft: {{ inertia: {j}, stiffness: {k}, zeta: 0.0 }}\n"
    );
    let model = DynamicModel::from_yaml(&yaml).unwrap();
    let start = rigid_rotation(&model, 0.0);
    let found = modes(&model, 0.0, &start.q, &start.qd).unwrap();
    let frequencies: Vec<f64> = found.oscillatory().map(|m| m.frequency_hz).collect();
    assert_eq!(frequencies.len(), 4, "{found:?}");
    for (m, f) in frequencies.iter().enumerate() {
        let exact = 2.0 * (k / j).sqrt() * ((m + 1) as f64 * PI / 10.0).sin() / TAU;
        assert!(relative(*f, exact) < 1e-9, "mode {m}: {f} vs {exact}");
    }
    assert!(found.oscillatory().all(|m| m.damping_ratio.abs() < 1e-9));
    assert!(found.rigid_body().count() >= 1, "{found:?}");
    assert_eq!(found.main_frequency(), Some(frequencies[0]));
    // The first mode is the chain's first: the ends move against each other.
    let shape = &found.oscillatory().next().unwrap().shape;
    assert!((shape[0].re * shape[4].re) < 0.0, "{shape}");
}

#[test]
fn a_follower_chain_on_a_rigid_shaft_has_its_closed_form_frequencies() {
    // Three equal main masses in series from a cam that does not move (Π = 0), each on a
    // closing spring: K = c T + c′ I with T the fixed–free chain matrix, so
    // ω_k² = 4 c/m sin²((2k − 1) π / 14) + c′/m.
    let (m, c, closing) = (0.3, 4.0e6, 2.0e4);
    let yaml = format!(
        "de: [[1, 0], [0, 3], [0, 0]]\nparams:\n  motor: {{ inertia: 0.5, drive: {{ constant: 0.0 }} }}\n  branch:\n    cam: {{ linear: {{ ratio: 0.0 }} }}\n    main: {{ mass: {m}, stiffness: {c}, zeta: 0.0, closing: {{ stiffness: {closing}, zeta: 0.0, force: 0.0 }} }}\n"
    );
    let model = DynamicModel::from_yaml(&yaml).unwrap();
    let start = rigid_rotation(&model, 10.0);
    let found = modes(&model, 0.0, &start.q, &start.qd).unwrap();
    let frequencies: Vec<f64> = found.oscillatory().map(|mode| mode.frequency_hz).collect();
    assert_eq!(frequencies.len(), 3, "{found:?}");
    for (i, f) in frequencies.iter().enumerate() {
        let s = ((2 * i + 1) as f64 * PI / 14.0).sin();
        let exact = (4.0 * c / m * s * s + closing / m).sqrt() / TAU;
        assert!(relative(*f, exact) < 1e-9, "mode {i}: {f} vs {exact}");
    }
    assert_eq!(found.rigid_body().count(), 2, "{found:?}");
}

#[test]
fn the_state_matrix_matches_finite_differences_of_the_acceleration() {
    let model = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let mut state = rigid_rotation(&model, 62.8);
    for (i, x) in state.q.iter_mut().enumerate() {
        *x += 1e-4 * ((i * 7 % 11) as f64 - 5.0) + if i <= 16 { 0.7 } else { 0.0 };
    }
    let a = state_matrix(&model, 0.1, &state.q, &state.qd).unwrap();
    let n = 65;
    let acceleration = |q: &SVector<f64, 65>, qd: &SVector<f64, 65>| {
        let mut qdd = SVector::zeros();
        Model::acceleration(&model, 0.1, q, qd, &mut qdd);
        qdd
    };
    for column in 0..2 * n {
        let scale = if column < n { 1e-7 } else { 1e-5 };
        let (mut plus, mut minus) = (state, state);
        if column < n {
            plus.q[column] += scale;
            minus.q[column] -= scale;
        } else {
            plus.qd[column - n] += scale;
            minus.qd[column - n] -= scale;
        }
        let derivative =
            (acceleration(&plus.q, &plus.qd) - acceleration(&minus.q, &minus.qd)) / (2.0 * scale);
        for row in 0..n {
            let analytic = a[(n + row, column)];
            let tolerance = 1e-5 * (1.0 + a.row(n + row).amax());
            assert!(
                (analytic - derivative[row]).abs() < tolerance,
                "∂q̈{row}/∂x{column}: {analytic} vs {}",
                derivative[row]
            );
        }
        // The upper half is (0, I).
        for row in 0..n {
            let expected = if column == n + row { 1.0 } else { 0.0 };
            assert_eq!(a[(row, column)], expected);
        }
    }
}

/// A motor turning at constant speed (no dynamics) beside `x″ + 2ζ x′ + (δ + ε cos φ0) x = 0`:
/// the damped Mathieu equation in the motor angle.
struct Mathieu {
    delta: f64,
    epsilon: f64,
    zeta: f64,
}

impl Model<2> for Mathieu {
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
        qd: &SVector<f64, 2>,
        qdd: &SVector<f64, 2>,
        r: &mut SVector<f64, 2>,
    ) {
        r[0] = qdd[0];
        r[1] = qdd[1] + 2.0 * self.zeta * qd[1] + (self.delta + self.epsilon * q[0].cos()) * q[1];
    }
    fn acceleration(
        &self,
        _t: f64,
        q: &SVector<f64, 2>,
        qd: &SVector<f64, 2>,
        qdd: &mut SVector<f64, 2>,
    ) {
        qdd[0] = 0.0;
        qdd[1] = -2.0 * self.zeta * qd[1] - (self.delta + self.epsilon * q[0].cos()) * q[1];
    }
    fn matrices(
        &self,
        _t: f64,
        _q: &SVector<f64, 2>,
        _qd: &SVector<f64, 2>,
        out: &mut Matrices<2>,
    ) {
        *out = Matrices::zeros();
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
        out.dr_dqd[(1, 1)] = 2.0 * self.zeta;
        out.dr_dq[(1, 1)] = self.delta + self.epsilon * q[0].cos();
        out.dr_dq[(1, 0)] = -self.epsilon * q[0].sin() * q[1];
    }
    fn energy(&self, q: &SVector<f64, 2>, qd: &SVector<f64, 2>) -> f64 {
        0.5 * (qd[0] * qd[0] + qd[1] * qd[1] + self.delta * q[1] * q[1])
    }
}

/// Whether the Mathieu oscillator is unstable at `delta`: the largest Floquet multiplier of its
/// 2 × 2 block lies outside the unit circle.
fn mathieu_unstable(delta: f64, epsilon: f64) -> bool {
    let model = Mathieu {
        delta,
        epsilon,
        zeta: 0.0,
    };
    let start = State {
        t: 0.0,
        q: SVector::from([0.0, 0.0]),
        qd: SVector::from([1.0, 0.0]),
    };
    let m = monodromy(&model, &start, TAU, 400, &[]).unwrap().matrix;
    // The oscillator's own block (the motor's block is the identity with a shear).
    let block = m.select_rows(&[1, 3]).select_columns(&[1, 3]);
    eigenvalues(&block)
        .unwrap()
        .iter()
        .any(|mu| mu.norm() > 1.0 + 1e-6)
}

#[test]
fn the_mathieu_instability_tongue_is_where_theory_puts_it() {
    // x″ + (δ + ε cos t) x = 0: the first tongue is bounded by
    // δ = 1/4 ± ε/2 − ε²/8 ∓ ε³/32 + O(ε⁴) (Nayfeh & Mook, eq. 5.3.19).
    let epsilon: f64 = 0.1;
    for sign in [-1.0, 1.0] {
        let theory =
            0.25 + sign * epsilon / 2.0 - epsilon * epsilon / 8.0 - sign * epsilon.powi(3) / 32.0;
        // Bisect between a stable point outside the tongue and its centre.
        let (mut inside, mut outside) = (0.25 - epsilon * epsilon / 8.0, theory + sign * 0.02);
        assert!(mathieu_unstable(inside, epsilon) && !mathieu_unstable(outside, epsilon));
        for _ in 0..40 {
            let mid = 0.5 * (inside + outside);
            if mathieu_unstable(mid, epsilon) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        let boundary = 0.5 * (inside + outside);
        assert!(
            (boundary - theory).abs() < 2e-5,
            "boundary {boundary} vs {theory} (sign {sign})"
        );
    }
}

#[test]
fn multipliers_of_a_constant_coefficient_model_are_exp_lambda_t() {
    // Linear position functions and a closing force without spring: every coefficient of the
    // equations is
    // constant, so the monodromy over one period is exp(A T) and its multipliers exp(λ T).
    let yaml = "de: [[1, 1], [0, 2], [0, 1]]\nparams:\n  motor: { inertia: 0.5, drive: { linear: { torque: 2.0, speed: 20.0, slope: 5.0 } } }\n  branch:\n    shaft: { inertia: 2.0e-3, stiffness: 3.0e4, zeta: 0.05 }\n    cam: { linear: { ratio: 0.004 } }\n    main: { mass: 0.3, stiffness: 2.0e5, zeta: 0.1, closing: { stiffness: 0.0, force: 50.0 } }\n    additional: { mass: 0.1, stiffness: 1.0e5, zeta: 0.08 }\n";
    let model = DynamicModel::from_yaml(yaml).unwrap();
    // Enough RK4 steps over the period for 1e-6 on every multiplier (the error goes as h⁴).
    let options = FloquetOptions {
        min_steps: 2000,
        ..Default::default()
    };
    let result = floquet(&model, 20.0, options).unwrap();
    let at = rigid_rotation(&model, 20.0);
    let lambdas = eigenvalues(&state_matrix(&model, 0.0, &at.q, &at.qd).unwrap()).unwrap();
    let expected: Vec<_> = lambdas.iter().map(|l| (l * result.period).exp()).collect();
    assert_eq!(result.multipliers.len(), expected.len());
    for e in &expected {
        let nearest = result
            .multipliers
            .iter()
            .map(|mu| (mu - e).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6 * (1.0 + e.norm()),
            "exp(λT) = {e} not among {:?}",
            result.multipliers
        );
    }
    assert!((result.trivial - 1.0).norm() < 1e-6, "{}", result.trivial);
    assert_eq!(result.stability, Stability::Stable);
    // The steady speed balances the drive characteristic 2 + 5 (20 − Ω) against the closing
    // forces' torque through the cam: two main masses, 50 N each, at 0.004 m/rad.
    let speed = 20.0 + (2.0 - 2.0 * 50.0 * 0.004) / 5.0;
    assert!(
        (result.period - TAU / speed).abs() < 1e-9 * result.period,
        "{} vs {}",
        result.period,
        TAU / speed
    );
}

#[test]
fn the_16bm_at_600_rpm_has_one_rigid_rotation_and_damped_vibrations() {
    let model = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let start = rigid_rotation(&model, 62.8);
    let found = modes(&model, 0.0, &start.q, &start.qd).unwrap();
    // The shaft's rotation is a second-order motion of its own: with the drive characteristic's
    // damping and the cams' torque at the frozen angle, two real eigenvalues, the drive's
    // poles, decaying; no free rotation is left.
    assert_eq!(found.rigid_body().count(), 0, "{found:?}");
    let drive: Vec<_> = found.drive_poles().collect();
    assert_eq!(drive.len(), 2, "{drive:?}");
    assert!(drive
        .iter()
        .all(|m| m.eigenvalue.im == 0.0 && m.eigenvalue.re < 0.0));
    // Their sum is the drive's slope over the inertia the rigid rotation moves (the motor, the
    // 16 stations and, through the cams' P′ at the frozen angle, part of the followers).
    let sum: f64 = drive.iter().map(|m| m.eigenvalue.re).sum();
    assert!(
        sum < -10.0 / (0.8 + 16.0 * 1.8e-3) * 0.9 && sum > -10.0 / 0.8,
        "{sum}"
    );
    assert!(drive
        .iter()
        .all(|m| m.time_constant() == Some(-1.0 / m.eigenvalue.re)));
    // Every eigenvalue is accounted for: a complex pair per vibration, one per real mode.
    let real = found
        .modes
        .iter()
        .filter(|m| m.kind != ModeKind::Oscillatory)
        .count();
    assert_eq!(2 * found.oscillatory().count() + real, 130);
    // The element dampings are 2-5 %: every vibration is lightly damped and decays.
    for mode in found.oscillatory() {
        assert!(
            mode.damping_ratio > 0.0 && mode.damping_ratio < 0.2,
            "{mode:?}"
        );
    }
    let main = found.main_frequency().unwrap();
    println!("16-BM main frequency at 0°, 600 rpm: {main:.2} Hz");
    assert!(main > 1.0 && main < 1e4, "{main}");
}
