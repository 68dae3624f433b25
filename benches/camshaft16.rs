//! The 16-BM (65 DOF): generated code against the dense baseline (assemble `DMatrix` Mj, Mb, Mc,
//! Feq from the model's terms at every call, solve by LU), measured in the same run; and
//! DynamicModel's acceleration, the Rust call under the Python package's `Model.acceleration`
//! (nbm-py/benches/bench_overhead.py).
//!
//! `cargo bench --bench camshaft16`; README.md reports the ratios.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{DynamicModel, Jacobians, Matrices, Model};
use nbm_testkit::baseline::DenseModel;
use nbm_testkit::models::Camshaft16;
use rand::SeedableRng;

fn camshaft16(c: &mut Criterion) {
    let model = Camshaft16::new(Default::default()).expect("valid parameters");
    let descriptor = include_str!("../examples/models/camshaft16.yaml");
    let dense = DenseModel::from_yaml(descriptor).expect("valid descriptor");
    let dynamic = DynamicModel::from_yaml(descriptor).expect("valid descriptor");
    let mut rng = rand::rngs::StdRng::seed_from_u64(16);
    let state = nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT);
    let (q, qd, qdd) = (state.q.clone(), state.qd.clone(), state.qdd.clone());
    let (fq, fqd, fqdd) = state.fixed::<65>();
    let t = state.t;
    let mut out = SVector::<f64, 65>::zeros();
    let mut matrices = Box::new(Matrices::<65>::zeros());
    let mut jacobians = Box::new(Jacobians::<65>::zeros());

    let mut group = c.benchmark_group("camshaft16");
    group.bench_function("acceleration/generated", |b| {
        b.iter(|| model.acceleration(black_box(t), black_box(&fq), black_box(&fqd), &mut out))
    });
    group.bench_function("acceleration/dense_lu", |b| {
        b.iter(|| dense.acceleration(black_box(t), black_box(&q), black_box(&qd)))
    });
    let mut dynamic_out = q.clone();
    group.bench_function("acceleration/dynamic", |b| {
        b.iter(|| {
            dynamic.acceleration(
                black_box(t),
                black_box(&q),
                black_box(&qd),
                &mut dynamic_out,
            )
        })
    });
    group.bench_function("residual/generated", |b| {
        b.iter(|| {
            model.residual(
                black_box(t),
                black_box(&fq),
                black_box(&fqd),
                black_box(&fqdd),
                &mut out,
            )
        })
    });
    group.bench_function("residual/dense", |b| {
        b.iter(|| dense.residual(black_box(t), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    group.bench_function("matrices/generated", |b| {
        b.iter(|| model.matrices(black_box(t), black_box(&fq), black_box(&fqd), &mut matrices))
    });
    group.bench_function("matrices/dense", |b| {
        b.iter(|| dense.matrices(black_box(t), black_box(&q), black_box(&qd)))
    });
    group.bench_function("jacobians/generated", |b| {
        b.iter(|| {
            model.jacobians(
                black_box(t),
                black_box(&fq),
                black_box(&fqd),
                black_box(&fqdd),
                &mut jacobians,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, camshaft16);
criterion_main!(benches);
