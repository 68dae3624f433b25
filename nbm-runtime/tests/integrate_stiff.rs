//! Generalized-α stays stable at a step 20 times RK4's stability limit on a stiff chain, where
//! RK4 blows up.

mod integrate_support;

use integrate_support::Chain;
use nalgebra::SVector;
use nbm_runtime::integrate::{
    AlphaCoefficients, GeneralizedAlpha, GeneralizedAlphaOptions, IntegrationError, Integrator,
    Rk4, State, StepOutcome, Stepping,
};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::Model;

/// RK4's stability interval on the imaginary axis: |h ω| ≤ 2√2.
const RK4_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;
const STEPS: usize = 500;

/// Eight unit masses on unit springs, one of them a million times stiffer; undamped, so the
/// energy is an invariant of the exact motion.
fn stiff_chain() -> (Chain<8>, State<Const<8>>, f64) {
    let chain = Chain::new(
        [1.0; 8],
        [1.0, 1.0, 1.0, 1e6, 1.0, 1.0, 1.0, 1.0],
        (0.0, 0.0),
    );
    let start = State {
        t: 0.0,
        // The stiff spring is stretched too, so its mode carries energy.
        q: SVector::from([0.1, 0.2, 0.0, 0.001, -0.1, 0.05, 0.0, 0.1]),
        qd: SVector::from([0.0, 0.1, 0.0, 0.0, 0.2, 0.0, -0.1, 0.0]),
    };
    let (omegas, _) = chain.modes();
    let low = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let high = chain.omega_max();
    assert!(high / low > 1e3, "stiffness ratio {}", high / low);
    let h = 20.0 * RK4_LIMIT / high;
    (chain, start, h)
}

/// A transient of the first steps, after which a stable method's energy stays bounded.
const TRANSIENT: usize = 20;

/// Energies relative to the start's: the largest within the first `TRANSIENT` steps, the largest
/// after them and the last, after `STEPS` steps.
fn energies<I: Integrator<Const<8>>>(
    mut integrator: I,
    h: f64,
) -> Result<(f64, f64, f64), IntegrationError> {
    let (chain, mut state, _) = stiff_chain();
    let e0 = chain.energy(&state.q, &state.qd);
    let (mut early, mut late): (f64, f64) = (1.0, 0.0);
    for step in 0..STEPS {
        assert_eq!(
            integrator.step(&chain, &mut state, f64::INFINITY)?,
            StepOutcome::Advanced
        );
        let e = chain.energy(&state.q, &state.qd) / e0;
        if step < TRANSIENT {
            early = early.max(e);
        } else {
            late = late.max(e);
        }
    }
    assert!((state.t - STEPS as f64 * h).abs() < 1e-9);
    Ok((early, late, chain.energy(&state.q, &state.qd) / e0))
}

fn fixed(coefficients: AlphaCoefficients, h: f64) -> GeneralizedAlpha<Const<8>> {
    GeneralizedAlpha::new(
        Const,
        coefficients,
        GeneralizedAlphaOptions {
            stepping: Stepping::Fixed(h),
            ..Default::default()
        },
    )
    .expect("valid options")
}

/// Whether a run ended in a non-finite state or with its energy grown by orders of magnitude.
fn blew_up(run: Result<(f64, f64, f64), IntegrationError>) -> bool {
    match run {
        Err(error @ IntegrationError::NonFinite { .. }) => {
            println!("RK4: {error}");
            true
        }
        Ok((_, late, _)) => {
            println!("RK4: energy grew {late:.3e}-fold");
            late > 1e10
        }
        Err(other) => panic!("unexpected {other}"),
    }
}

#[test]
fn rk4_blows_up_at_twenty_times_its_limit() {
    let (_, _, h) = stiff_chain();
    assert!(blew_up(energies(
        Rk4::new(Const, h).expect("valid step"),
        h
    )));
}

#[test]
fn rk4s_limit_is_where_the_theory_puts_it() {
    let (_, _, h) = stiff_chain();
    let limit = h / 20.0;
    let (_, late, _) = energies(
        Rk4::new(Const, 0.95 * limit).expect("valid step"),
        0.95 * limit,
    )
    .expect("stable below the limit");
    assert!(late < 1.01, "{late}");
    let above = energies(
        Rk4::new(Const, 1.05 * limit).expect("valid step"),
        1.05 * limit,
    );
    assert!(blew_up(above));
}

#[test]
fn generalized_alpha_is_stable_at_twenty_times_rk4s_limit() {
    let (_, _, h) = stiff_chain();
    let members = [
        ("ρ∞ = 0", AlphaCoefficients::chung_hulbert(0.0)),
        ("ρ∞ = 0.5", AlphaCoefficients::chung_hulbert(0.5)),
        ("ρ∞ = 0.9", AlphaCoefficients::chung_hulbert(0.9)),
        ("HHT α = 0.3", AlphaCoefficients::hht(0.3)),
    ];
    for (name, coefficients) in members {
        let integrator = fixed(coefficients.expect("valid parameter"), h);
        let (early, late, last) = energies(integrator, h).expect("integrates");
        println!("{name}: energy at most {early} × E0 early, {late} × E0 later, last {last} × E0");
        // The start overshoots: a_0 is the true acceleration, which the method's acceleration
        // variable is not, and the velocity overshoot grows with h ω (200-fold in energy for
        // ρ∞ = 0 at h ω = 57, as the scalar recursion gives too). Then the energy stays bounded
        // and the stiff mode's share (about 90 % at the start) is dissipated.
        assert!(early < 1e3, "{name}: energy grew {early}-fold");
        assert!(late < 1.05, "{name}: energy grew {late}-fold");
        assert!(last < 0.5, "{name}: {last}");
    }
}

#[test]
fn newmark_conserves_the_energy_of_a_stiff_linear_chain() {
    let (_, _, h) = stiff_chain();
    let newmark = fixed(AlphaCoefficients::newmark_average_acceleration(), h);
    let (early, late, last) = energies(newmark, h).expect("integrates");
    println!("Newmark: energy at most {early} × E0 early, {late} × E0 later, last {last} × E0");
    for e in [early, late, last] {
        assert!((e - 1.0).abs() < 1e-9, "{e}");
    }
}
