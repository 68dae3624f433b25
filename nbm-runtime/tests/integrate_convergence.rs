//! Convergence orders on a damped linear chain against its exact modal solution: the slope of
//! log(error) against log(h), each within ±0.3 of the method's order.

mod integrate_support;

use integrate_support::{max_diff, run, slope, test_chain};
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, Rk4, Stepping,
};
use nbm_runtime::nalgebra::Const;

const T_END: f64 = 2.0;

/// The error at `T_END` for each number of steps, as `(h, error)` pairs.
fn errors<I: Integrator<Const<4>>>(steps: &[usize], build: impl Fn(f64) -> I) -> Vec<(f64, f64)> {
    let (chain, start) = test_chain();
    let (q_exact, v_exact) = chain.exact(&start.q, &start.qd, T_END);
    steps
        .iter()
        .map(|&n| {
            let h = T_END / n as f64;
            let mut integrator = build(h);
            let mut state = start;
            let calls = run(&mut integrator, &chain, &mut state, T_END).expect("integrates");
            assert_eq!(calls, n, "fixed steps land on t_end");
            assert_eq!(state.t, T_END);
            (h, max_diff((&state.q, &state.qd), (&q_exact, &v_exact)))
        })
        .collect()
}

fn assert_order(name: &str, points: &[(f64, f64)], order: f64) {
    let measured = slope(points);
    println!("{name}: order {measured:.3} from {points:?}");
    assert!(
        (measured - order).abs() <= 0.3,
        "{name}: measured order {measured}, expected {order}"
    );
}

#[test]
fn rk4_is_fourth_order() {
    let points = errors(&[20, 40, 80, 160], |h| {
        Rk4::new(Const, h).expect("valid step")
    });
    assert_order("RK4", &points, 4.0);
}

#[test]
fn dormand_prince_is_fifth_order() {
    let points = errors(&[64, 128, 256, 512], |h| {
        Dopri5::new(
            Const,
            Dopri5Options {
                stepping: Stepping::Fixed(h),
                ..Default::default()
            },
        )
        .expect("valid options")
    });
    assert_order("DOPRI5", &points, 5.0);
}

fn generalized_alpha(coefficients: AlphaCoefficients) -> Vec<(f64, f64)> {
    errors(&[50, 100, 200, 400], |h| {
        let options = GeneralizedAlphaOptions {
            stepping: Stepping::Fixed(h),
            // Newton's error far below the discretization error (exact for a linear model anyway).
            rtol: 1e-12,
            atol: 1e-14,
            ..Default::default()
        };
        GeneralizedAlpha::new(Const, coefficients, options).expect("valid options")
    })
}

#[test]
fn generalized_alpha_is_second_order() {
    for rho_inf in [0.0, 0.5, 0.8, 1.0] {
        let coefficients = AlphaCoefficients::chung_hulbert(rho_inf).expect("valid rho_inf");
        let points = generalized_alpha(coefficients);
        assert_order(&format!("generalized-α ρ∞ = {rho_inf}"), &points, 2.0);
    }
}

#[test]
fn newmark_and_hht_are_second_order() {
    let newmark = generalized_alpha(AlphaCoefficients::newmark_average_acceleration());
    assert_order("Newmark average acceleration", &newmark, 2.0);
    let hht = generalized_alpha(AlphaCoefficients::hht(0.1).expect("valid alpha"));
    assert_order("HHT α = 0.1", &hht, 2.0);
}
