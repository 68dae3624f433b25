//! The JIT on the 16-BM (65 DOF): how long compiling takes (`acceleration`, compiled with the
//! model, and all four methods), and `acceleration`, `residual` and
//! `jacobians` of the compiled model against the generated code and `DynamicModel`, measured in
//! the same run at the same state.
//!
//! `cargo bench --bench jit`; BENCHMARKS.md, "The JIT", reports the ratios.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nbm_jit::JitModel;
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{DynamicModel, Jacobians, JacobiansOf, Model, System};
use nbm_testkit::models::Camshaft16;
use rand::SeedableRng;

fn jit(c: &mut Criterion) {
    let descriptor = include_str!("../examples/models/camshaft16.yaml");
    let generated = Camshaft16::new(Default::default()).expect("valid parameters");
    let dynamic = DynamicModel::from_yaml(descriptor).expect("valid descriptor");
    let jit = JitModel::compile(dynamic.clone()).expect("the 16-BM compiles");
    let mut rng = rand::rngs::StdRng::seed_from_u64(16);
    let state = nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT);
    let (q, qd, qdd, t) = (&state.q, &state.qd, &state.qdd, state.t);
    let (fq, fqd, fqdd) = state.fixed::<65>();
    let mut fixed_out = SVector::<f64, 65>::zeros();
    let mut out = q.clone();
    let mut fixed_jacobians = Box::new(Jacobians::<65>::zeros());
    let mut jacobians = JacobiansOf::<nbm_runtime::nalgebra::Dyn>::zeros(65);

    let mut group = c.benchmark_group("jit");
    group.bench_function("compile/camshaft16", |b| {
        b.iter(|| JitModel::compile(black_box(dynamic.clone())).expect("compiles"))
    });
    group.bench_function("compile_all/camshaft16", |b| {
        b.iter(|| {
            let model = JitModel::compile(black_box(dynamic.clone())).expect("compiles");
            model.compile_all().expect("compiles");
            model
        })
    });
    group.bench_function("acceleration/generated", |b| {
        b.iter(|| {
            Model::acceleration(
                &generated,
                black_box(t),
                black_box(&fq),
                black_box(&fqd),
                &mut fixed_out,
            )
        })
    });
    group.bench_function("acceleration/jit", |b| {
        b.iter(|| System::acceleration(&jit, black_box(t), black_box(q), black_box(qd), &mut out))
    });
    group.bench_function("acceleration/dynamic", |b| {
        b.iter(|| dynamic.acceleration(black_box(t), black_box(q), black_box(qd), &mut out))
    });
    group.bench_function("residual/generated", |b| {
        b.iter(|| {
            Model::residual(
                &generated,
                black_box(t),
                black_box(&fq),
                black_box(&fqd),
                black_box(&fqdd),
                &mut fixed_out,
            )
        })
    });
    group.bench_function("residual/jit", |b| {
        b.iter(|| {
            System::residual(
                &jit,
                black_box(t),
                black_box(q),
                black_box(qd),
                black_box(qdd),
                &mut out,
            )
        })
    });
    group.bench_function("residual/dynamic", |b| {
        b.iter(|| {
            dynamic.residual(
                black_box(t),
                black_box(q),
                black_box(qd),
                black_box(qdd),
                &mut out,
            )
        })
    });
    group.bench_function("jacobians/generated", |b| {
        b.iter(|| {
            Model::jacobians(
                &generated,
                black_box(t),
                black_box(&fq),
                black_box(&fqd),
                black_box(&fqdd),
                &mut fixed_jacobians,
            )
        })
    });
    group.bench_function("jacobians/jit", |b| {
        b.iter(|| {
            System::jacobians(
                &jit,
                black_box(t),
                black_box(q),
                black_box(qd),
                black_box(qdd),
                &mut jacobians,
            )
        })
    });
    group.bench_function("jacobians/dynamic", |b| {
        b.iter(|| {
            dynamic.jacobians(
                black_box(t),
                black_box(q),
                black_box(qd),
                black_box(qdd),
                &mut jacobians,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, jit);
criterion_main!(benches);
