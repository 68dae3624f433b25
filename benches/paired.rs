//! The generated 16-BM with bending (`nbm_testkit::models::Camshaft16`) against the hand-written one
//! (`nbm_testkit::handwritten::Handwritten16`), timed in pairs: on a shared machine the load changes
//! faster than criterion's benchmarks follow one another, and the two are within a few percent,
//! so their ratio is only meaningful between bursts of calls taken back to back. Each round times
//! a burst of calls of one and then of the other (alternating which goes first); the ratio of a
//! round is then free of any load that lasts longer than the round (a few milliseconds).
//!
//! `cargo bench --bench paired`; both models come from the crate's library, so they are also
//! compiled alike. BENCHMARKS.md reports the result.

use std::hint::black_box;
use std::time::Instant;

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{Jacobians, Model};
use nbm_testkit::handwritten::Handwritten16;
use nbm_testkit::models::{Camshaft16, Camshaft16Params};

mod common;

const ROUNDS: usize = 400;

type Vector = SVector<f64, 65>;

struct Inputs {
    t: f64,
    q: Vector,
    qd: Vector,
    qdd: Vector,
}

#[derive(Clone, Copy)]
enum Method {
    Acceleration,
    Residual,
    Jacobians,
}

/// Mean ns per call over a burst of `calls` calls.
fn burst<M: Model<65>>(
    model: &M,
    method: Method,
    at: &Inputs,
    calls: usize,
    out: &mut Vector,
    jacobians: &mut Jacobians<65>,
) -> f64 {
    let start = Instant::now();
    for _ in 0..calls {
        match method {
            Method::Acceleration => model.acceleration(
                black_box(at.t),
                black_box(&at.q),
                black_box(&at.qd),
                black_box(&mut *out),
            ),
            Method::Residual => model.residual(
                black_box(at.t),
                black_box(&at.q),
                black_box(&at.qd),
                black_box(&at.qdd),
                black_box(&mut *out),
            ),
            Method::Jacobians => model.jacobians(
                black_box(at.t),
                black_box(&at.q),
                black_box(&at.qd),
                black_box(&at.qdd),
                black_box(&mut *jacobians),
            ),
        }
    }
    start.elapsed().as_nanos() as f64 / calls as f64
}

fn main() {
    let params = Camshaft16Params::default();
    let generated = Camshaft16::new(params.clone()).expect("valid parameters");
    let hand = Handwritten16::new(&params).expect("valid parameters");
    let state = common::state(&Camshaft16::COORDINATE_LAYOUT);
    let (q, qd, qdd) = state.fixed::<65>();
    let at = Inputs {
        t: state.t,
        q,
        qd,
        qdd,
    };
    let mut out = Vector::zeros();
    let mut jacobians = Box::<Jacobians<65>>::default();

    println!("| method | generated (ns) | hand-written (ns) | generated / hand-written: median of rounds [quartiles] |");
    println!("|---|---:|---:|---:|");
    // Bursts of about a millisecond: long against the timer, short against the load's changes.
    for (method, name, calls) in [
        (Method::Acceleration, "acceleration", 2000),
        (Method::Residual, "residual", 2000),
        (Method::Jacobians, "jacobians", 500),
    ] {
        let mut time = |first: bool| {
            if first {
                burst(&generated, method, &at, calls, &mut out, &mut jacobians)
            } else {
                burst(&hand, method, &at, calls, &mut out, &mut jacobians)
            }
        };
        // Warm-up: caches, branch predictors, the CPU's clock.
        for _ in 0..ROUNDS / 10 {
            time(true);
            time(false);
        }
        let mut rounds: Vec<(f64, f64)> = (0..ROUNDS)
            .map(|round| {
                if round % 2 == 0 {
                    let g = time(true);
                    (g, time(false))
                } else {
                    let h = time(false);
                    (time(true), h)
                }
            })
            .collect();
        let median = |values: &mut Vec<f64>, at: f64| {
            values.sort_by(f64::total_cmp);
            values[((values.len() - 1) as f64 * at).round() as usize]
        };
        let mut ratios: Vec<f64> = rounds.iter().map(|(g, h)| g / h).collect();
        let (low, mid, high) = (
            median(&mut ratios, 0.25),
            median(&mut ratios, 0.5),
            median(&mut ratios, 0.75),
        );
        let mut g: Vec<f64> = rounds.iter().map(|r| r.0).collect();
        let mut h: Vec<f64> = rounds.drain(..).map(|r| r.1).collect();
        println!(
            "| `{name}` | {:.0} | {:.0} | {mid:.3} [{low:.3}, {high:.3}] |",
            median(&mut g, 0.5),
            median(&mut h, 0.5)
        );
    }
}
