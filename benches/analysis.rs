//! The analyses on the 16-BM (`examples/models/camshaft16.yaml`, generated model):
//!
//! - a sweep of 100 speeds (300 to 1290 rpm, the drive's nominal speed moved along) × 5
//!   revolutions from the rigid rotation, on one thread and on two, measured in the same run
//!   (the ratio is the parallel speed-up);
//! - Floquet analysis at 600 rpm: the monodromy of a steady revolution (`floquet_of_steady`, the
//!   steady run done once outside the timing), and the whole of it from the rigid rotation
//!   (`floquet`: the run to the steady state included).
//!
//! `cargo bench --bench analysis`; BENCHMARKS.md reports the results.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration as Time;

use criterion::{criterion_group, criterion_main, Criterion};
use nbm_runtime::analysis::{floquet, floquet_of_steady, steady_run, FloquetOptions};
use nbm_runtime::simulate::Duration;
use nbm_runtime::sweep::{speed_sweep, SweepOptions};
use nbm_testkit::models::{Camshaft16, Camshaft16Params};

fn model() -> Camshaft16 {
    Camshaft16::new(Default::default()).expect("valid parameters")
}

/// The 16-BM with its drive characteristic moved to `rpm`, built from its parameters as a user's
/// sweep would.
fn at_speed(rpm: f64) -> Result<Camshaft16, String> {
    let mut params = Camshaft16Params::default();
    params.motor.drive = params.motor.drive.at_speed(rpm * TAU / 60.0);
    Camshaft16::new(params).map_err(|e| e.to_string())
}

fn sweep(c: &mut Criterion) {
    let rpms: Vec<f64> = (0..100).map(|k| 300.0 + 10.0 * k as f64).collect();
    let mut group = c.benchmark_group("sweep_100x5");
    group.sample_size(10);
    group.measurement_time(Time::from_secs(30));
    for threads in [1, 2] {
        let options = SweepOptions {
            duration: Duration::Revolutions(5.0),
            samples_per_revolution: 360,
            rtol: 1e-6,
            threads: Some(threads),
            progress: false,
            poincare: None,
        };
        group.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| speed_sweep(black_box(&rpms), at_speed, &options).expect("the sweep runs"))
        });
    }
    group.finish();
}

fn stability(c: &mut Criterion) {
    let model = model();
    let speed = 600.0 * TAU / 60.0;
    let options = FloquetOptions::default();
    let steady = steady_run(&model, speed, &options).expect("a steady state");
    let mut group = c.benchmark_group("floquet_600rpm");
    group.sample_size(10);
    group.bench_function("of_steady_revolution", |b| {
        b.iter(|| floquet_of_steady(black_box(&steady), options).expect("multipliers"))
    });
    group.bench_function("from_rigid_rotation", |b| {
        b.iter(|| floquet(black_box(&model), speed, options).expect("multipliers"))
    });
    group.finish();
}

criterion_group!(benches, sweep, stability);
criterion_main!(benches);
