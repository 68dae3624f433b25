//! How the integrators behave step by step: dense output, landing on `t_end`, restarting after
//! the caller changes the state, Newton's reuse of its factorization, row exchanges in the LU,
//! and statistics locked where they are deterministic.

mod integrate_support;

use integrate_support::{max_diff, run, test_chain, Chain};
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, Rk4, State, Stats, StepOutcome, Stepping,
};
use nbm_runtime::nalgebra::Const;

fn dopri(rtol: f64) -> Dopri5<Const<4>> {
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

fn alpha(stepping: Stepping, rtol: f64) -> GeneralizedAlpha<Const<4>> {
    GeneralizedAlpha::new(
        Const,
        AlphaCoefficients::chung_hulbert(0.8).expect("valid rho_inf"),
        GeneralizedAlphaOptions {
            stepping,
            rtol,
            atol: rtol,
            ..Default::default()
        },
    )
    .expect("valid options")
}

/// Runs to `t_end` checking the dense output of every step against the exact solution at eleven
/// points, its ends against the step's ends, and `None` outside; returns the largest dense and
/// end-of-step errors.
fn dense_errors<I: Integrator<Const<4>>>(mut integrator: I, t_end: f64) -> (f64, f64) {
    let (chain, start) = test_chain();
    assert_eq!(integrator.dense(0.0), None, "no step yet");
    let mut state = start;
    let (mut dense, mut ends): (f64, f64) = (0.0, 0.0);
    loop {
        let before = state;
        let outcome = integrator
            .step(&chain, &mut state, t_end)
            .expect("integrates");
        let (t0, t1) = (before.t, state.t);
        let (q0, v0) = integrator.dense(t0).expect("the step's start");
        assert!(max_diff((&q0, &v0), (&before.q, &before.qd)) < 1e-14);
        let (q1, v1) = integrator.dense(t1).expect("the step's end");
        assert!(max_diff((&q1, &v1), (&state.q, &state.qd)) < 1e-14);
        assert_eq!(integrator.dense(t0 - 1e-3 * (t1 - t0)), None);
        assert_eq!(integrator.dense(t1 + 1e-3 * (t1 - t0)), None);
        for k in 0..=10 {
            let t = t0 + (t1 - t0) * k as f64 / 10.0;
            let (q, v) = integrator.dense(t).expect("inside the step");
            let (qe, ve) = chain.exact(&start.q, &start.qd, t);
            dense = dense.max(max_diff((&q, &v), (&qe, &ve)));
        }
        let (qe, ve) = chain.exact(&start.q, &start.qd, t1);
        ends = ends.max(max_diff((&state.q, &state.qd), (&qe, &ve)));
        if outcome == StepOutcome::ReachedEnd {
            return (dense, ends);
        }
    }
}

#[test]
fn dense_output_is_as_accurate_as_the_steps() {
    let cases: [(&str, (f64, f64)); 4] = [
        ("DOPRI5 1e-8", dense_errors(dopri(1e-8), 10.0)),
        (
            "RK4 0.01",
            dense_errors(Rk4::new(Const, 0.01).expect("valid"), 10.0),
        ),
        (
            "generalized-α 0.01",
            dense_errors(alpha(Stepping::Fixed(0.01), 1e-6), 10.0),
        ),
        (
            "generalized-α 1e-6",
            dense_errors(alpha(Stepping::default(), 1e-6), 10.0),
        ),
    ];
    for (name, (dense, ends)) in cases {
        println!("{name}: dense error {dense:.3e}, end-of-step error {ends:.3e}");
        // Between the steps the error is no larger than at them (measured: within 1 %).
        assert!(dense <= 1.1 * ends, "{name}: {dense} vs {ends}");
    }
}

#[test]
fn the_last_step_lands_on_t_end_and_the_next_goes_on_at_full_length() {
    let (chain, mut state) = test_chain();
    let mut rk4 = Rk4::new(Const, 0.3).expect("valid step");
    let outcomes: Vec<StepOutcome> = (0..4)
        .map(|_| rk4.step(&chain, &mut state, 1.0).expect("steps"))
        .collect();
    assert_eq!(
        outcomes,
        [
            StepOutcome::Advanced,
            StepOutcome::Advanced,
            StepOutcome::Advanced,
            StepOutcome::ReachedEnd
        ]
    );
    assert_eq!(state.t, 1.0);
    // At the end already: nothing happens.
    let stats = rk4.stats();
    assert_eq!(
        rk4.step(&chain, &mut state, 1.0),
        Ok(StepOutcome::ReachedEnd)
    );
    assert_eq!((rk4.stats(), state.t), (stats, 1.0));
    rk4.step(&chain, &mut state, 2.0).expect("steps");
    assert!((state.t - 1.3).abs() < 1e-15);

    // The adaptive step shortened onto t_end does not shorten the next one.
    let (_, mut state) = test_chain();
    let mut dopri = dopri(1e-6);
    run(&mut dopri, &chain, &mut state, 1.0).expect("integrates");
    let proposal = dopri.next_step_size().expect("estimated");
    assert!(proposal > 0.05, "{proposal}");
    let before = state.t;
    dopri.step(&chain, &mut state, 2.0).expect("steps");
    assert!(state.t - before >= proposal * 0.999);
}

#[test]
fn a_state_changed_between_steps_is_a_new_start() {
    let (chain, start) = test_chain();
    let mut rk4 = Rk4::new(Const, 0.01).expect("valid step");
    let mut state = start;
    run(&mut rk4, &chain, &mut state, 0.5).expect("integrates");
    // One evaluation at the start, then four a step: the end acceleration is the next first stage.
    assert_eq!(rk4.stats().evaluations, 1 + 4 * 50);
    // An impulse: the integrator must not reuse the acceleration it had for the old state.
    state.qd[1] += 0.5;
    let kicked = state;
    run(&mut rk4, &chain, &mut state, 1.0).expect("integrates");
    assert_eq!(rk4.stats().evaluations, 2 + 4 * 100);
    let mut fresh = Rk4::new(Const, 0.01).expect("valid step");
    let mut again = kicked;
    run(&mut fresh, &chain, &mut again, 1.0).expect("integrates");
    assert_eq!(
        state, again,
        "the same steps as a fresh integrator from the kicked state"
    );

    // DOPRI5 reuses its last stage (FSAL) unless the state changed.
    let mut dopri = dopri(1e-8);
    let mut state = start;
    run(&mut dopri, &chain, &mut state, 0.5).expect("integrates");
    let Stats {
        steps, evaluations, ..
    } = dopri.stats();
    assert_eq!(
        evaluations,
        2 + 6 * steps,
        "hinit, the first stage, six a step"
    );
    state.qd[1] += 0.5;
    dopri.step(&chain, &mut state, 1.0).expect("steps");
    let after = dopri.stats();
    assert_eq!(
        after.evaluations,
        evaluations + 1 + 6 * (after.steps - steps)
    );
    // And the result is right.
    run(&mut dopri, &chain, &mut state, 1.0).expect("integrates");
    let mut kicked_at_half = start;
    run(
        &mut Rk4::new(Const, 1e-3).expect("valid"),
        &chain,
        &mut kicked_at_half,
        0.5,
    )
    .expect("runs");
    kicked_at_half.qd[1] += 0.5;
    let mut reference = kicked_at_half;
    run(
        &mut Rk4::new(Const, 1e-3).expect("valid"),
        &chain,
        &mut reference,
        1.0,
    )
    .expect("runs");
    assert!(max_diff((&state.q, &state.qd), (&reference.q, &reference.qd)) < 1e-7);
}

#[test]
fn newton_reuses_one_factorization_on_a_linear_model() {
    let (chain, mut state) = test_chain();
    let mut gen_alpha = alpha(Stepping::Fixed(0.01), 1e-6);
    // 1000 steps; the last, clamped onto t_end, differs by rounding only.
    run(&mut gen_alpha, &chain, &mut state, 10.0).expect("integrates");
    assert_eq!(
        gen_alpha.stats(),
        Stats {
            steps: 1000,
            accepted: 1000,
            rejected: 0,
            // The start's acceleration, then two residuals a step: the exact correction, and the
            // one that shows it converged.
            evaluations: 1 + 2 * 1000,
            jacobians: 1,
            factorizations: 1,
        }
    );
}

#[test]
fn row_exchanges_in_the_factorization_change_nothing() {
    // Reversing the residual's rows leaves zeros on the iteration matrix's diagonal (it is
    // tridiagonal): only a pivoting LU factors it.
    let (chain, start) = test_chain();
    let mut reversed: Chain<4> = chain.clone();
    reversed.reversed = true;
    let ends: Vec<State<Const<4>>> = [&chain, &reversed]
        .into_iter()
        .map(|model| {
            let mut state = start;
            let mut gen_alpha = alpha(Stepping::Fixed(0.01), 1e-6);
            run(&mut gen_alpha, model, &mut state, 2.0).expect("integrates");
            state
        })
        .collect();
    assert!(max_diff((&ends[0].q, &ends[0].qd), (&ends[1].q, &ends[1].qd)) < 1e-12);
}

/// The runs below are sequences of IEEE-754 double operations in a fixed order: no threads, no
/// clocks, no randomness, no fused multiply-adds (Rust does not contract `a * b + c`), and
/// `libm`'s `sqrt`/`pow` are the same pure-Rust code on every target. The step counts are
/// therefore the same on every run and machine, and are locked here as observed.
#[test]
fn statistics_are_deterministic() {
    let (chain, start) = test_chain();
    let lock = |run_once: &dyn Fn() -> (State<Const<4>>, Stats), expected: Stats| {
        let (first, stats) = run_once();
        let (second, again) = run_once();
        assert_eq!((first, stats), (second, again), "bit-identical runs");
        assert_eq!(stats, expected);
    };
    lock(
        &|| {
            let mut dopri = dopri(1e-8);
            let mut state = start;
            run(&mut dopri, &chain, &mut state, 10.0).expect("integrates");
            (state, dopri.stats())
        },
        Stats {
            steps: 252,
            accepted: 252,
            rejected: 0,
            evaluations: 2 + 6 * 252,
            jacobians: 0,
            factorizations: 0,
        },
    );
    lock(
        &|| {
            let mut gen_alpha = alpha(Stepping::default(), 1e-6);
            let mut state = start;
            run(&mut gen_alpha, &chain, &mut state, 10.0).expect("integrates");
            (state, gen_alpha.stats())
        },
        Stats {
            steps: 801,
            accepted: 787,
            rejected: 14,
            // The start's acceleration, hinit's probe and Newton's residuals (two an attempt but
            // for one that converged at once).
            evaluations: 1603,
            jacobians: 1,
            factorizations: 408,
        },
    );
}
