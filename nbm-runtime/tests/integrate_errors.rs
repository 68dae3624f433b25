//! Errors, never panics: non-finite values with their coordinate, steps that cannot shrink,
//! Newton failures, spent step budgets and invalid options.

mod integrate_support;

use integrate_support::{run, test_chain, Chain};
use nalgebra::SVector;
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    IntegrationError, Integrator, Rk4, State, StepOutcome, Stepping,
};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::{Jacobians, Matrices, Model};

/// The test chain, except that one acceleration (and residual row) turns NaN after `after`.
struct NanAfter {
    chain: Chain<4>,
    after: f64,
    coordinate: usize,
}

impl Model<4> for NanAfter {
    fn coordinates(&self) -> [&'static str; 4] {
        self.chain.coordinates()
    }

    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &SVector<f64, 4>,
        r: &mut SVector<f64, 4>,
    ) {
        self.chain.residual(t, q, qd, qdd, r);
        if t > self.after {
            r[self.coordinate] = f64::NAN;
        }
    }

    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &mut SVector<f64, 4>,
    ) {
        self.chain.acceleration(t, q, qd, qdd);
        if t > self.after {
            qdd[self.coordinate] = f64::NAN;
        }
    }

    fn matrices(&self, t: f64, q: &SVector<f64, 4>, qd: &SVector<f64, 4>, out: &mut Matrices<4>) {
        self.chain.matrices(t, q, qd, out);
    }

    fn jacobians(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &SVector<f64, 4>,
        out: &mut Jacobians<4>,
    ) {
        self.chain.jacobians(t, q, qd, qdd, out);
    }

    fn energy(&self, q: &SVector<f64, 4>, qd: &SVector<f64, 4>) -> f64 {
        self.chain.energy(q, qd)
    }
}

type D4 = Const<4>;
/// Every integrator in every stepping mode.
type AllIntegrators = (
    Rk4<D4>,
    Dopri5<D4>,
    Dopri5<D4>,
    GeneralizedAlpha<D4>,
    GeneralizedAlpha<D4>,
);

fn nan_after(after: f64, coordinate: usize) -> (NanAfter, State<Const<4>>) {
    let (chain, start) = test_chain();
    let model = NanAfter {
        chain,
        after,
        coordinate,
    };
    (model, start)
}

/// `q̈ = q̇²` from `q̇ = 1`: `q̇ = 1 / (1 − t)` has a pole at `t = 1`, which no step can pass.
struct Blowup;

impl Model<1> for Blowup {
    fn coordinates(&self) -> [&'static str; 1] {
        ["x"]
    }

    fn residual(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        qd: &SVector<f64, 1>,
        qdd: &SVector<f64, 1>,
        r: &mut SVector<f64, 1>,
    ) {
        r[0] = qdd[0] - qd[0] * qd[0];
    }

    fn acceleration(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        qd: &SVector<f64, 1>,
        qdd: &mut SVector<f64, 1>,
    ) {
        qdd[0] = qd[0] * qd[0];
    }

    fn matrices(&self, _t: f64, _q: &SVector<f64, 1>, qd: &SVector<f64, 1>, out: &mut Matrices<1>) {
        out.mj[0] = 1.0;
        out.mb[0] = -qd[0];
        out.mc[0] = 0.0;
        out.feq[0] = 0.0;
    }

    fn jacobians(
        &self,
        _t: f64,
        _q: &SVector<f64, 1>,
        qd: &SVector<f64, 1>,
        _qdd: &SVector<f64, 1>,
        out: &mut Jacobians<1>,
    ) {
        out.dr_dq[0] = 0.0;
        out.dr_dqd[0] = -2.0 * qd[0];
        out.dr_dqdd[0] = 1.0;
    }

    fn energy(&self, _q: &SVector<f64, 1>, qd: &SVector<f64, 1>) -> f64 {
        0.5 * qd[0] * qd[0]
    }
}

fn blowup_start() -> State<Const<1>> {
    State {
        t: 0.0,
        q: SVector::zeros(),
        qd: SVector::from([1.0]),
    }
}

/// The test chain with Jacobians of the wrong sign: Newton's corrections point away from the
/// solution.
struct WrongJacobians(Chain<4>);

impl Model<4> for WrongJacobians {
    fn coordinates(&self) -> [&'static str; 4] {
        self.0.coordinates()
    }

    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &SVector<f64, 4>,
        r: &mut SVector<f64, 4>,
    ) {
        self.0.residual(t, q, qd, qdd, r);
    }

    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &mut SVector<f64, 4>,
    ) {
        self.0.acceleration(t, q, qd, qdd);
    }

    fn matrices(&self, t: f64, q: &SVector<f64, 4>, qd: &SVector<f64, 4>, out: &mut Matrices<4>) {
        self.0.matrices(t, q, qd, out);
    }

    fn jacobians(
        &self,
        t: f64,
        q: &SVector<f64, 4>,
        qd: &SVector<f64, 4>,
        qdd: &SVector<f64, 4>,
        out: &mut Jacobians<4>,
    ) {
        self.0.jacobians(t, q, qd, qdd, out);
        out.dr_dq *= -1.0;
        out.dr_dqd *= -1.0;
        out.dr_dqdd *= -1.0;
    }

    fn energy(&self, q: &SVector<f64, 4>, qd: &SVector<f64, 4>) -> f64 {
        self.0.energy(q, qd)
    }
}

fn adaptive_dopri(rtol: f64) -> Dopri5<Const<4>> {
    Dopri5::new(
        Const,
        Dopri5Options {
            rtol,
            atol: rtol,
            ..Default::default()
        },
    )
    .expect("valid options")
}

fn alpha(stepping: Stepping) -> GeneralizedAlpha<Const<4>> {
    let coefficients = AlphaCoefficients::chung_hulbert(0.8).expect("valid rho_inf");
    GeneralizedAlpha::new(
        Const,
        coefficients,
        GeneralizedAlphaOptions {
            stepping,
            ..Default::default()
        },
    )
    .expect("valid options")
}

/// Runs to t = 1 and expects a NaN in coordinate 2 within `within` after t = 0.3; returns the
/// time reported and the state left behind.
fn nan_reported<I: Integrator<Const<4>>>(mut integrator: I, within: f64) -> (f64, State<Const<4>>) {
    let (model, mut state) = nan_after(0.3, 2);
    match run(&mut integrator, &model, &mut state, 1.0) {
        Err(IntegrationError::NonFinite { t, coordinate }) => {
            assert_eq!(coordinate, 2);
            assert!(t > 0.3 && t <= 0.3 + within, "reported at {t}");
            assert!(state.t <= t && state.q.iter().all(|x| x.is_finite()));
            (t, state)
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

#[test]
fn rk4_names_the_coordinate_that_turns_nan() {
    let (_, state) = nan_reported(Rk4::new(Const, 0.01).expect("valid step"), 0.01);
    assert!(state.t > 0.29 && state.t <= 0.3);
}

#[test]
fn dopri5_names_the_coordinate_that_turns_nan() {
    // Adaptive: the step shrinks onto t = 0.3 before the value is reported.
    let (t, state) = nan_reported(adaptive_dopri(1e-8), 1e-12);
    assert!(state.t <= 0.3 && t - state.t < 1e-12, "{t} {}", state.t);
    // Fixed: reported by the first step that meets it.
    let fixed = Dopri5::new(
        Const,
        Dopri5Options {
            stepping: Stepping::Fixed(0.01),
            ..Default::default()
        },
    )
    .expect("valid options");
    nan_reported(fixed, 0.01);
}

#[test]
fn generalized_alpha_names_the_coordinate_that_turns_nan() {
    // The residual is evaluated at t_{n+1−αf}, before the step's end: a step may end beyond
    // t = 0.3 unharmed, and the next one meets the NaN at once. Adaptive: the step shrinks
    // until it cannot, then the value is reported.
    let (t, state) = nan_reported(alpha(Stepping::Adaptive { initial: None }), 0.01);
    assert!(t - state.t < 1e-12, "{t} {}", state.t);
    nan_reported(alpha(Stepping::Fixed(0.01)), 0.01);
}

#[test]
fn a_non_finite_start_is_reported() {
    let (chain, mut start) = test_chain();
    start.qd[1] = f64::INFINITY;
    let expected = Err(IntegrationError::NonFinite {
        t: 0.0,
        coordinate: 1,
    });
    let mut rk4 = Rk4::new(Const, 0.01).expect("valid step");
    assert_eq!(rk4.step(&chain, &mut start.clone(), 1.0), expected);
    assert_eq!(
        adaptive_dopri(1e-6).step(&chain, &mut start.clone(), 1.0),
        expected
    );
    let mut gen_alpha = alpha(Stepping::Fixed(0.01));
    assert_eq!(gen_alpha.step(&chain, &mut start.clone(), 1.0), expected);

    start.qd[1] = 0.0;
    start.t = f64::NAN;
    assert!(matches!(
        rk4.step(&chain, &mut start, 1.0),
        Err(IntegrationError::InvalidOptions(_))
    ));
}

#[test]
fn a_pole_makes_the_step_too_small() {
    let mut dopri = Dopri5::new(Const, Dopri5Options::default()).expect("valid options");
    let mut state = blowup_start();
    let result = run(&mut dopri, &Blowup, &mut state, 2.0);
    println!("DOPRI5: {result:?} at {state:?} after {:?}", dopri.stats());
    match result {
        Err(IntegrationError::StepTooSmall {
            t,
            step,
            coordinate,
        }) => {
            assert_eq!(coordinate, 0);
            // The numerical solution's own pole lies a global error away from t = 1.
            assert!((t - 1.0).abs() < 1e-5 && step < 1e-14, "{t} {step}");
        }
        other => panic!("expected StepTooSmall, got {other:?}"),
    }

    let mut gen_alpha = GeneralizedAlpha::new(
        Const,
        AlphaCoefficients::chung_hulbert(0.8).expect("valid rho_inf"),
        GeneralizedAlphaOptions::default(),
    )
    .expect("valid options");
    let mut state = blowup_start();
    let result = run(&mut gen_alpha, &Blowup, &mut state, 2.0);
    println!(
        "generalized-α: {result:?} at {state:?} after {:?}",
        gen_alpha.stats()
    );
    match result {
        Err(IntegrationError::StepTooSmall { t, coordinate, .. })
        | Err(IntegrationError::NewtonDiverged { t, coordinate, .. }) => {
            assert_eq!(coordinate, 0);
            assert!((t - 1.0).abs() < 1e-3, "{t}");
        }
        other => panic!("expected StepTooSmall or NewtonDiverged, got {other:?}"),
    }
}

#[test]
fn wrong_jacobians_make_newton_diverge() {
    let (chain, mut state) = test_chain();
    let start = state;
    let mut gen_alpha = alpha(Stepping::Fixed(0.01));
    let result = gen_alpha.step(&WrongJacobians(chain), &mut state, 1.0);
    // Each correction doubles the error of a linear problem: growth shows at the second one.
    match result {
        Err(IntegrationError::NewtonDiverged { t, iterations, .. }) => {
            assert_eq!((t, iterations), (0.01, 2));
        }
        other => panic!("expected NewtonDiverged, got {other:?}"),
    }
    assert_eq!(state, start, "a failed step leaves the state alone");
    assert_eq!(gen_alpha.dense(0.0), None);
}

#[test]
fn the_step_budget_is_enforced() {
    let (chain, mut state) = test_chain();
    let mut dopri = Dopri5::new(
        Const,
        Dopri5Options {
            max_steps: 5,
            ..Default::default()
        },
    )
    .expect("valid options");
    let result = run(&mut dopri, &chain, &mut state, 100.0);
    assert!(matches!(
        result,
        Err(IntegrationError::TooManySteps { steps: 5, .. })
    ));
    assert_eq!(dopri.stats().steps, 5);
}

#[test]
fn invalid_options_are_rejected() {
    let invalid = |result: Result<(), IntegrationError>, why: &str| match result {
        Err(IntegrationError::InvalidOptions(text)) => assert_eq!(text, why),
        other => panic!("expected InvalidOptions({why:?}), got {other:?}"),
    };
    for step in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        invalid(
            Rk4::new(Const::<4>, step).map(drop),
            "the RK4 step must be positive and finite",
        );
    }
    let dopri = |options: Dopri5Options| Dopri5::new(Const::<4>, options).map(drop);
    let d = Dopri5Options::default();
    invalid(
        dopri(Dopri5Options { rtol: -1e-6, ..d }),
        "rtol must be non-negative and finite",
    );
    invalid(
        dopri(Dopri5Options {
            rtol: f64::NAN,
            ..d
        }),
        "rtol must be non-negative and finite",
    );
    invalid(
        dopri(Dopri5Options { atol: 0.0, ..d }),
        "atol must be positive and finite",
    );
    invalid(
        dopri(Dopri5Options { hmax: 0.0, ..d }),
        "hmax must be positive",
    );
    invalid(
        dopri(Dopri5Options { max_steps: 0, ..d }),
        "max_steps must be positive",
    );
    invalid(
        dopri(Dopri5Options { safety: 1.5, ..d }),
        "safety must lie in (1e-4, 1)",
    );
    invalid(
        dopri(Dopri5Options { beta: 0.3, ..d }),
        "beta must lie in [0, 0.2]",
    );
    invalid(
        dopri(Dopri5Options { facmin: 2.0, ..d }),
        "facmin must lie in (0, 1]",
    );
    invalid(
        dopri(Dopri5Options { facmax: 0.5, ..d }),
        "facmax must be at least 1 and finite",
    );
    invalid(
        dopri(Dopri5Options {
            stepping: Stepping::Fixed(-0.1),
            ..d
        }),
        "the fixed step must be positive and finite",
    );
    invalid(
        dopri(Dopri5Options {
            stepping: Stepping::Adaptive {
                initial: Some(f64::NAN),
            },
            ..d
        }),
        "the initial step must be positive and finite",
    );

    invalid(
        AlphaCoefficients::chung_hulbert(1.5).map(drop),
        "rho_inf must lie in [0, 1]",
    );
    invalid(
        AlphaCoefficients::chung_hulbert(f64::NAN).map(drop),
        "rho_inf must lie in [0, 1]",
    );
    invalid(
        AlphaCoefficients::hht(0.5).map(drop),
        "the HHT alpha must lie in [0, 1/3]",
    );
    let newmark = AlphaCoefficients::newmark_average_acceleration();
    let alpha = |options| GeneralizedAlpha::new(Const::<4>, newmark, options).map(drop);
    let g = GeneralizedAlphaOptions::default();
    invalid(
        alpha(GeneralizedAlphaOptions {
            newton_tolerance: 0.0,
            ..g
        }),
        "newton_tolerance must be positive and finite",
    );
    invalid(
        alpha(GeneralizedAlphaOptions {
            max_newton_iterations: 0,
            ..g
        }),
        "max_newton_iterations must be positive",
    );
    invalid(
        alpha(GeneralizedAlphaOptions { facmax: 1.0, ..g }),
        "facmax must be greater than 1 and finite",
    );
    invalid(
        alpha(GeneralizedAlphaOptions { atol: -1.0, ..g }),
        "atol must be positive and finite",
    );

    let (chain, mut state) = test_chain();
    let mut rk4 = Rk4::new(Const, 0.1).expect("valid step");
    invalid(
        rk4.step(&chain, &mut state, f64::NAN).map(drop),
        "t_end must not be NaN",
    );
}

#[test]
fn errors_read_as_english() {
    let cases = [
        (
            IntegrationError::NonFinite {
                t: 0.0123,
                coordinate: 17,
            },
            "non-finite value of coordinate 17 at t = 0.0123 s",
        ),
        (
            IntegrationError::StepTooSmall {
                t: 0.5,
                step: 1e-17,
                coordinate: 3,
            },
            "step size 0.00000000000000001 s too small at t = 0.5 s \
             (largest error in coordinate 3)",
        ),
        (
            IntegrationError::NewtonDiverged {
                t: 2.0,
                iterations: 7,
                coordinate: 4,
            },
            "Newton iteration did not converge in 7 iterations at t = 2 s \
             (largest residual in coordinate 4)",
        ),
        (
            IntegrationError::TooManySteps { t: 1.5, steps: 10 },
            "all 10 allowed steps taken at t = 1.5 s",
        ),
        (
            IntegrationError::InvalidOptions("rtol must be non-negative and finite"),
            "invalid options: rtol must be non-negative and finite",
        ),
    ];
    for (error, text) in cases {
        assert_eq!(error.to_string(), text);
    }
}

#[test]
fn extreme_inputs_give_results_not_panics() {
    let (chain, start) = test_chain();
    let extremes = [
        State {
            t: 0.0,
            q: SVector::from_element(1e300),
            qd: SVector::from_element(-1e300),
        },
        State { t: 1e300, ..start },
        State { t: -1e300, ..start },
        State {
            t: 0.0,
            q: SVector::from_element(f64::MIN_POSITIVE),
            qd: SVector::zeros(),
        },
    ];
    let steps = [1e-300, 1e-6, 1.0, 1e300];
    let ends = [f64::INFINITY, f64::MAX, 1.0, 0.0, -1.0];
    for state in extremes {
        for h in steps {
            for t_end in ends {
                let mut integrators: AllIntegrators = (
                    Rk4::new(Const, h).expect("valid step"),
                    Dopri5::new(
                        Const,
                        Dopri5Options {
                            stepping: Stepping::Adaptive { initial: Some(h) },
                            max_steps: 200,
                            ..Default::default()
                        },
                    )
                    .expect("valid options"),
                    Dopri5::new(
                        Const,
                        Dopri5Options {
                            stepping: Stepping::Fixed(h),
                            ..Default::default()
                        },
                    )
                    .expect("valid options"),
                    GeneralizedAlpha::new(
                        Const,
                        AlphaCoefficients::chung_hulbert(0.5).expect("valid"),
                        GeneralizedAlphaOptions {
                            stepping: Stepping::Adaptive { initial: Some(h) },
                            max_steps: 200,
                            ..Default::default()
                        },
                    )
                    .expect("valid options"),
                    GeneralizedAlpha::new(
                        Const,
                        AlphaCoefficients::chung_hulbert(0.5).expect("valid"),
                        GeneralizedAlphaOptions {
                            stepping: Stepping::Fixed(h),
                            ..Default::default()
                        },
                    )
                    .expect("valid options"),
                );
                for _ in 0..3 {
                    let mut s = state;
                    let _ = integrators.0.step(&chain, &mut s, t_end);
                    let mut s = state;
                    let _ = integrators.1.step(&chain, &mut s, t_end);
                    let mut s = state;
                    let _ = integrators.2.step(&chain, &mut s, t_end);
                    let mut s = state;
                    let _ = integrators.3.step(&chain, &mut s, t_end);
                    let mut s = state;
                    let _ = integrators.4.step(&chain, &mut s, t_end);
                }
                let _ = integrators.1.dense(t_end);
                let _ = integrators.3.dense(t_end);
            }
        }
    }
    // No coordinates at all.
    let empty = Chain::<0>::new([], [], (0.0, 0.0));
    let nothing = State {
        t: 0.0,
        q: SVector::zeros(),
        qd: SVector::zeros(),
    };
    let newmark = AlphaCoefficients::newmark_average_acceleration();
    let mut gen_alpha = GeneralizedAlpha::new(Const, newmark, Default::default()).expect("valid");
    let mut dopri = Dopri5::new(Const, Default::default()).expect("valid");
    let mut rk4 = Rk4::new(Const, 0.1).expect("valid step");
    for _ in 0..3 {
        assert!(run(&mut rk4, &empty, &mut nothing.clone(), 1.0).is_ok());
        assert!(run(&mut dopri, &empty, &mut nothing.clone(), 1.0).is_ok());
        assert!(run(&mut gen_alpha, &empty, &mut nothing.clone(), 1.0).is_ok());
    }

    // Nothing to do when the end is behind.
    let mut state = start;
    let mut rk4 = Rk4::new(Const, 0.1).expect("valid step");
    assert_eq!(
        rk4.step(&chain, &mut state, -1.0),
        Ok(StepOutcome::ReachedEnd)
    );
    assert_eq!((state, rk4.stats().steps), (start, 0));
}
