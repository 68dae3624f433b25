//! A bifurcation sweep of the weak-spring follower on a unilateral contact
//! (`benches/models/weak_spring_unilateral.yaml`, `examples/models/weak_spring.yaml` with
//! `contact: unilateral`; generated model), so that past its separation near 908 rpm it flies,
//! lands and bounces: 200 speeds from 600 to 1197 rpm, each run 16 revolutions from the rigid rotation past
//! its transient, then 64 kept revolutions whose Poincaré section φ0 ≡ 0 (mod 2π) of `y1` is
//! recorded, on 2 threads. The baseline is the same 80 revolutions a speed without the section,
//! measured in the same run: their ratio is what the section costs.
//!
//! `cargo bench --bench bifurcation`; BENCHMARKS.md reports the results.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration as Time;

use criterion::{criterion_group, criterion_main, Criterion};
use nbm_runtime::nbm_model;
use nbm_runtime::simulate::{coordinates_of, Duration};
use nbm_runtime::sweep::{speed_sweep, PoincareSection, Sweep, SweepOptions};

// The model swept, and with it its contact law (a branch's `contact` in the descriptor): point
// this at another descriptor to time another follower.
nbm_model! { struct Follower = "benches/models/weak_spring_unilateral.yaml"; }

const SPEEDS: usize = 200;
const TRANSIENT_REVOLUTIONS: f64 = 16.0;
const KEPT_REVOLUTIONS: usize = 64;
const THREADS: usize = 2;
const COORDINATE: &str = "y1";

/// The model with its drive characteristic moved to `rpm`, built from its parameters as a
/// user's sweep would.
fn at_speed(rpm: f64) -> Result<Follower, String> {
    let mut params = FollowerParams::default();
    params.motor.drive = params.motor.drive.at_speed(rpm * TAU / 60.0);
    Follower::new(params).map_err(|e| e.to_string())
}

fn options(poincare: Option<PoincareSection>, duration: f64) -> SweepOptions {
    SweepOptions {
        duration: Duration::Revolutions(duration),
        threads: Some(THREADS),
        progress: false,
        poincare,
        ..Default::default()
    }
}

fn bifurcation(c: &mut Criterion) {
    let rpms: Vec<f64> = (0..SPEEDS).map(|k| 600.0 + 3.0 * k as f64).collect();
    let model = at_speed(600.0).expect("valid parameters");
    let coordinate = coordinates_of(&model)
        .iter()
        .position(|c| c.name == COORDINATE)
        .expect("the model has the coordinate");
    let section = PoincareSection {
        coordinate,
        revolutions: KEPT_REVOLUTIONS,
    };
    let with_section = options(Some(section), TRANSIENT_REVOLUTIONS);
    let without = options(None, TRANSIENT_REVOLUTIONS + KEPT_REVOLUTIONS as f64);

    let sweep: Sweep<String> = speed_sweep(&rpms, at_speed, &with_section).expect("the sweep");
    let results: Vec<_> = sweep
        .rows
        .iter()
        .filter_map(|r| r.result.as_ref().ok())
        .collect();
    let points: usize = results.iter().map(|r| r.section.len()).sum();
    let held = results.iter().filter(|r| r.held_on_cam()).count();
    let steps: usize = results.iter().map(|r| r.stats.accepted).sum();
    let revolutions = results.len() as f64 * (TRANSIENT_REVOLUTIONS + KEPT_REVOLUTIONS as f64);
    println!(
        "{} of {SPEEDS} speeds ran, {points} section points, {:.0} steps a revolution; {held} \
         speeds hold their follower on its cam past a loss of contact",
        results.len(),
        steps as f64 / revolutions
    );

    let mut group = c.benchmark_group(format!("bifurcation_{SPEEDS}x{KEPT_REVOLUTIONS}"));
    group.sample_size(10);
    group.measurement_time(Time::from_secs(60));
    group.bench_function(format!("section_threads_{THREADS}"), |b| {
        b.iter(|| speed_sweep(black_box(&rpms), at_speed, &with_section).expect("the sweep"))
    });
    group.bench_function(format!("no_section_threads_{THREADS}"), |b| {
        b.iter(|| speed_sweep(black_box(&rpms), at_speed, &without).expect("the sweep"))
    });
    group.finish();
}

criterion_group!(benches, bifurcation);
criterion_main!(benches);
