//! DynamicModel and the modal analysis on typical n-BMs with bending far past the run-time
//! suite's n = 64: the descriptors of `benches/typical_model.sh` (n = 64 is
//! `benches/models/typical_64_bending.yaml`), N = 4n + 1.
//!
//! - `dynamic_acceleration/{n}` and `dynamic_residual/{n}`: one call of DynamicModel's in-place
//!   method at the run-time suite's random state, n = 16 … 1024; criterion's throughput is per
//!   DOF, so that the cost per DOF reads off its report;
//! - `modes/{n}` and `lowest_modes_shift_invert_12/{n}`: every mode of the model frozen at 0° at
//!   600 rpm, and the 12 lowest by shift-invert, n = 16, 64, 128 (N = 65, 257, 513).
//!
//! `cargo bench --bench scale`; BENCHMARKS.md reports the results.

use std::hint::black_box;
use std::process::Command;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nbm_runtime::analysis::{frozen_state, lowest_modes_shift_invert, modes};
use nbm_runtime::nalgebra::DVector;
use nbm_runtime::simulate::coordinates_of;
use nbm_runtime::DynamicModel;

mod common;

/// The typical n-BM with bending, written by `benches/typical_model.sh`, at 600 rpm.
fn typical(n: usize) -> DynamicModel {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/typical_model.sh");
    let output = Command::new("sh")
        .arg(script)
        .arg(n.to_string())
        .output()
        .expect("sh runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).expect("UTF-8");
    DynamicModel::from_yaml(&text)
        .expect("a valid descriptor")
        .at_rpm(600.0)
}

fn dynamic(c: &mut Criterion) {
    for method in ["acceleration", "residual"] {
        let mut group = c.benchmark_group(format!("dynamic_{method}"));
        group.warm_up_time(Duration::from_millis(500));
        group.measurement_time(Duration::from_secs(2));
        for n in [16, 32, 64, 128, 256, 512, 1024] {
            let model = typical(n);
            let layout: Vec<_> = coordinates_of(&model).iter().map(|c| c.layout).collect();
            let at = common::state(&layout);
            let mut out = DVector::zeros(model.dof());
            group.throughput(Throughput::Elements(model.dof() as u64));
            group.bench_function(BenchmarkId::from_parameter(n), |b| match method {
                "acceleration" => b.iter(|| {
                    model.acceleration(
                        black_box(at.t),
                        black_box(&at.q),
                        black_box(&at.qd),
                        black_box(&mut out),
                    )
                }),
                _ => b.iter(|| {
                    model.residual(
                        black_box(at.t),
                        black_box(&at.q),
                        black_box(&at.qd),
                        black_box(&at.qdd),
                        black_box(&mut out),
                    )
                }),
            });
        }
        group.finish();
    }
}

fn analysis(c: &mut Criterion) {
    let mut group = c.benchmark_group("modes");
    group.sample_size(10);
    for n in [16, 64, 128] {
        let model = typical(n);
        let state = frozen_state(&model, 0.0, 62.832);
        group.bench_function(BenchmarkId::new("all", n), |b| {
            b.iter(|| modes(black_box(&model), 0.0, &state.q, &state.qd).expect("modes"))
        });
        group.bench_function(BenchmarkId::new("lowest_shift_invert_12", n), |b| {
            b.iter(|| {
                lowest_modes_shift_invert(black_box(&model), 0.0, &state.q, &state.qd, 12)
                    .expect("modes")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, dynamic, analysis);
criterion_main!(benches);
