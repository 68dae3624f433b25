//! What the cams cost: one `Cam` evaluation of each kind of position function, by the reference
//! path (`eval`, every derivative) and by the fast path at each order (`eval_to`), and the
//! 16-BM's `acceleration` they dominate.
//!
//! `cargo bench --bench cams` times them with criterion. With `NBM_CALLS=n` in the environment
//! the binary instead calls the 16-BM's `acceleration` n times, cycling through 64 random states
//! (every angle of the revolution), and exits: run under `valgrind --tool=callgrind` with two
//! values of n, the difference of the totals over the difference of n is the instructions of
//! one call (BENCHMARKS.md, "Cams at their cost").

use std::hint::black_box;

use criterion::{criterion_group, Criterion};
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::position::Order;
use nbm_runtime::{Cam, Law, Model, PositionLaw, Segment};
use nbm_testkit::models::Camshaft16;
use rand::SeedableRng;

type Vector = SVector<f64, 65>;

/// 64 random states of the 16-BM, their shaft angles spread over the revolution.
fn states() -> Vec<(f64, Vector, Vector)> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(16);
    (0..64)
        .map(|_| {
            let state = nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT);
            let (q, qd, _) = state.fixed::<65>();
            (state.t, q, qd)
        })
        .collect()
}

fn model() -> Camshaft16 {
    Camshaft16::new(Default::default()).expect("valid parameters")
}

/// The 16-BM's cam: cycloidal rise and return of 80° with a dwell of 40° between them.
fn profile() -> PositionLaw {
    let degrees = |d: f64| d.to_radians();
    PositionLaw::Profile(vec![
        Segment::Rise {
            law: Law::Cycloidal,
            angle: degrees(80.0),
            lift: 0.010,
        },
        Segment::Dwell {
            angle: degrees(40.0),
        },
        Segment::Return {
            law: Law::Cycloidal,
            angle: degrees(80.0),
        },
        Segment::Dwell {
            angle: degrees(160.0),
        },
    ])
}

fn cams(c: &mut Criterion) {
    let table: Vec<f64> = (0..360)
        .map(|k| 0.005 * (1.0 - (k as f64).to_radians().cos()))
        .collect();
    let laws = [
        ("profile_rise", profile(), 40f64.to_radians()),
        ("profile_dwell", profile(), 300f64.to_radians()),
        ("table", PositionLaw::Table(table), 1.0),
        (
            "fourier",
            PositionLaw::Fourier {
                a0: 0.005,
                a: vec![-0.004, -0.001, 0.0005],
                b: vec![0.0, 0.0002, 0.0],
            },
            1.0,
        ),
    ];
    let mut group = c.benchmark_group("cams");
    for (name, law, angle) in laws {
        let cam = Cam::new(&law, 0.0).expect("valid law");
        group.bench_function(format!("{name}/eval"), |b| {
            b.iter(|| cam.eval(black_box(angle)))
        });
        for order in [Order::Velocity, Order::Acceleration, Order::Jerk] {
            group.bench_function(format!("{name}/eval_to_{order:?}"), |b| {
                b.iter(|| cam.eval_to(black_box(angle), order))
            });
        }
    }
    group.finish();

    let model = model();
    let states = states();
    let mut out = Vector::zeros();
    let mut group = c.benchmark_group("camshaft16");
    group.bench_function("acceleration", |b| {
        let mut next = states.iter().cycle();
        b.iter(|| {
            let (t, q, qd) = next.next().expect("a cycle never ends");
            model.acceleration(black_box(*t), black_box(q), black_box(qd), &mut out)
        })
    });
    group.finish();
}

/// `acceleration` `calls` times, for callgrind.
fn count(calls: usize) {
    let model = model();
    let states = states();
    let mut out = Vector::zeros();
    for (t, q, qd) in states.iter().cycle().take(calls) {
        model.acceleration(black_box(*t), black_box(q), black_box(qd), &mut out);
        black_box(&out);
    }
}

criterion_group!(benches, cams);

fn main() {
    match std::env::var("NBM_CALLS") {
        Ok(calls) => count(calls.parse().expect("NBM_CALLS is a number of calls")),
        Err(_) => {
            benches();
            Criterion::default().configure_from_args().final_summary();
        }
    }
}
