//! Dormand–Prince on the Arenstorf orbit (Hairer, Nørsett & Wanner, vol. I, §II.0), a periodic
//! orbit of the restricted three-body problem with close approaches to the smaller body.

mod integrate_support;

use integrate_support::{arenstorf_start, run, Arenstorf, ARENSTORF_PERIOD};
use nbm_runtime::integrate::{Dopri5, Dopri5Options, Integrator, Stats, Stepping};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::Model;

/// Hairer's dopri5.f (as driven by its own example, dr_dopri5.f: Arenstorf, RTOL = ATOL = 1e-7,
/// H = 1e-4) ends the period at this state after 238 steps, 217 accepted and 21 rejected (the
/// figures russell's test suite checks its DOPRI5 against).
const DOPRI5_F_END: [f64; 4] = [
    9.940021704030663e-1,
    9.040891036151961e-6,
    1.459758305600828e-3,
    -2.001245515834718,
];

#[test]
fn reproduces_hairers_dopri5_at_1e_7() {
    let mut dopri = Dopri5::new(
        Const,
        Dopri5Options {
            stepping: Stepping::Adaptive {
                initial: Some(1e-4),
            },
            rtol: 1e-7,
            atol: 1e-7,
            ..Default::default()
        },
    )
    .expect("valid options");
    let mut state = arenstorf_start();
    run(&mut dopri, &Arenstorf, &mut state, ARENSTORF_PERIOD).expect("integrates");
    let end = [state.q[0], state.q[1], state.qd[0], state.qd[1]];
    println!("{:?} {end:?}", dopri.stats());
    for (ours, hairer) in end.iter().zip(DOPRI5_F_END) {
        assert!(
            (ours - hairer).abs() <= 1e-10,
            "{end:?} vs {DOPRI5_F_END:?}"
        );
    }
    assert_eq!(
        dopri.stats(),
        Stats {
            steps: 238,
            accepted: 217,
            rejected: 21,
            // The first stage once, then six a step (FSAL).
            evaluations: 1 + 6 * 238,
            jacobians: 0,
            factorizations: 0,
        }
    );
}

fn one_period(tol: f64) -> (f64, f64, Stats) {
    let start = arenstorf_start();
    let mut dopri = Dopri5::new(
        Const,
        Dopri5Options {
            rtol: tol,
            atol: tol,
            ..Default::default()
        },
    )
    .expect("valid options");
    let mut state = start;
    run(&mut dopri, &Arenstorf, &mut state, ARENSTORF_PERIOD).expect("integrates");
    assert_eq!(state.t, ARENSTORF_PERIOD);
    let position = (state.q - start.q).amax();
    let velocity = (state.qd - start.qd).amax();
    let jacobi = Arenstorf.energy(&state.q, &state.qd) - Arenstorf.energy(&start.q, &start.qd);
    println!(
        "tol {tol:e}: {:?}; after one period: position {position:.3e}, velocity {velocity:.3e}, \
         Jacobi integral {:.3e}",
        dopri.stats(),
        jacobi.abs()
    );
    (position, velocity, dopri.stats())
}

#[test]
fn returns_to_its_start_after_one_period_at_1e_10() {
    let (position, velocity, stats) = one_period(1e-10);
    // The orbit's close approaches to the moon amplify errors: the velocity comes back to about
    // 2e4 · tol, the position to 2e2 · tol (measured: 1.5e-8 and 2.4e-6).
    assert!(position < 1e-7 && velocity < 1e-5, "{position} {velocity}");
    // Steps grow like tol^(-1/5) for a fifth-order method: from dopri5.f's 238 at 1e-7, about
    // 950 at 1e-10 (measured: 843 steps, 841 accepted, 5060 evaluations).
    assert!((600..=1200).contains(&stats.steps), "{stats:?}");
    assert_eq!(stats.evaluations, 2 + 6 * stats.steps);
}

#[test]
fn the_error_is_proportional_to_the_tolerance() {
    let errors: Vec<f64> = [1e-9, 1e-10, 1e-11, 1e-12]
        .into_iter()
        .map(|tol| one_period(tol).1)
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((5.0..=20.0).contains(&ratio), "{errors:?}");
    }
}
