//! The fused passes of RK4 and DOPRI5 compute the schemes as written in the textbook, to the
//! last bit: each is compared, step by step, with a plain transcription of its formulas in the
//! same order of operations (RK4 as a sum of vectors, DOPRI5 as Hairer's dopri5.f sums its
//! Butcher tableau), on the damped test chain.

mod integrate_support;

use integrate_support::{test_chain, Chain};
use nbm_runtime::integrate::{Dopri5, Dopri5Options, Integrator, Rk4, State, Stepping};
use nbm_runtime::nalgebra::{Const, SVector};
use nbm_runtime::Model;

type V = SVector<f64, 4>;

const STEPS: usize = 300;
const H: f64 = 0.01;

fn acceleration(chain: &Chain<4>, t: f64, q: &V, v: &V) -> V {
    let mut a = V::zeros();
    chain.acceleration(t, q, v, &mut a);
    a
}

/// One classic RK4 step.
fn rk4_step(chain: &Chain<4>, s: &State<Const<4>>, h: f64) -> State<Const<4>> {
    let (t0, q0, v0) = (s.t, s.q, s.qd);
    let half = 0.5 * h;
    let a0 = acceleration(chain, t0, &q0, &v0);
    let (q2, v2) = (q0 + v0 * half, v0 + a0 * half);
    let a2 = acceleration(chain, t0 + half, &q2, &v2);
    let (q3, v3) = (q0 + v2 * half, v0 + a2 * half);
    let a3 = acceleration(chain, t0 + half, &q3, &v3);
    let (q4, v4) = (q0 + v3 * h, v0 + a3 * h);
    let a4 = acceleration(chain, t0 + h, &q4, &v4);
    State {
        t: t0 + h,
        q: q0 + (v0 + (v2 + v3) * 2.0 + v4) * (h / 6.0),
        qd: v0 + (a0 + (a2 + a3) * 2.0 + a4) * (h / 6.0),
    }
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// One Dormand–Prince step on `y = (q, q̇)`: `y_s = y0 + h (a_s0 k_0 + a_s1 k_1 + …)`, the
/// solution being stage 6.
fn dopri5_step(chain: &Chain<4>, s: &State<Const<4>>, h: f64) -> State<Const<4>> {
    let (mut kq, mut kv) = ([V::zeros(); 7], [V::zeros(); 7]);
    kq[0] = s.qd;
    kv[0] = acceleration(chain, s.t, &s.q, &s.qd);
    let (mut q, mut v) = (s.q, s.qd);
    for stage in 1..7 {
        for i in 0..4 {
            let (mut sq, mut sv) = (0.0, 0.0);
            for j in 0..stage {
                // The tableau's zeros weigh nothing in dopri5.f's sums.
                if A[stage][j] != 0.0 {
                    sq += A[stage][j] * kq[j][i];
                    sv += A[stage][j] * kv[j][i];
                }
            }
            q[i] = s.q[i] + h * sq;
            v[i] = s.qd[i] + h * sv;
        }
        kq[stage] = v;
        kv[stage] = acceleration(chain, s.t + C[stage] * h, &q, &v);
    }
    State {
        t: s.t + h,
        q,
        qd: v,
    }
}

/// `integrator` against `textbook`, step by step from the test chain's start.
fn compare<I: Integrator<Const<4>>>(
    name: &str,
    mut integrator: I,
    textbook: fn(&Chain<4>, &State<Const<4>>, f64) -> State<Const<4>>,
) {
    let (chain, start) = test_chain();
    let (mut ours, mut theirs) = (start, start);
    for step in 0..STEPS {
        integrator
            .step(&chain, &mut ours, f64::INFINITY)
            .expect("integrates");
        theirs = textbook(&chain, &theirs, H);
        assert_eq!(ours, theirs, "{name}, step {step}");
    }
    // The comparison covers a motion, not a state at rest.
    assert!((ours.q - start.q).norm() > 1e-2, "{ours:?}");
}

#[test]
fn rk4_is_the_textbook_scheme_to_the_bit() {
    compare("RK4", Rk4::new(Const, H).expect("valid step"), rk4_step);
}

#[test]
fn dopri5_is_the_textbook_scheme_to_the_bit() {
    let fixed = Dopri5Options {
        stepping: Stepping::Fixed(H),
        ..Default::default()
    };
    compare(
        "DOPRI5",
        Dopri5::new(Const, fixed).expect("valid options"),
        dopri5_step,
    );
}
