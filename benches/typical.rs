//! The run-time benchmark suite: `acceleration`, `residual` and `jacobians` of typical n-BMs
//! (`benches/models/typical_{n}[_bending].yaml`, n = 1 … 64), each against up to four contenders:
//!
//! - `generated`: the model `nbm_model!` compiles from the file;
//! - `dynamic`: `DynamicModel::from_yaml` of the same file, with preallocated outputs;
//! - `dense_lu`: `nbm_testkit::baseline::DenseModel` (dense Mj, Mb, Mc, Feq at every call, then LU); it
//!   has no Jacobians;
//! - `handwritten`: `nbm_testkit::handwritten::Handwritten16`, the 16-BM with bending only.
//!
//! Benchmark ids are `{method}_{bending|no_bending}/{contender}/{n}`, so that
//! `cargo bench --bench typical -- acceleration_bending/` runs one group. BENCHMARKS.md has the
//! results and how to rerun them; `benches/table.sh` turns criterion's estimates into its tables.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Bencher, BenchmarkId, Criterion, Throughput};
use nbm_runtime::nalgebra::{DVector, Dyn, SVector};
use nbm_runtime::{nbm_model, DynamicModel, Jacobians, JacobiansOf, Model};
use nbm_testkit::baseline::DenseModel;
use nbm_testkit::handwritten::Handwritten16;
use nbm_testkit::models::Camshaft16Params;

mod common;

nbm_model! { struct Typical1 = "benches/models/typical_1.yaml"; }
nbm_model! { struct Typical2 = "benches/models/typical_2.yaml"; }
nbm_model! { struct Typical4 = "benches/models/typical_4.yaml"; }
nbm_model! { struct Typical8 = "benches/models/typical_8.yaml"; }
nbm_model! { struct Typical16 = "benches/models/typical_16.yaml"; }
nbm_model! { struct Typical32 = "benches/models/typical_32.yaml"; }
nbm_model! { struct Typical64 = "benches/models/typical_64.yaml"; }
nbm_model! { struct Typical1Bending = "benches/models/typical_1_bending.yaml"; }
nbm_model! { struct Typical2Bending = "benches/models/typical_2_bending.yaml"; }
nbm_model! { struct Typical4Bending = "benches/models/typical_4_bending.yaml"; }
nbm_model! { struct Typical8Bending = "benches/models/typical_8_bending.yaml"; }
nbm_model! { struct Typical16Bending = "benches/models/typical_16_bending.yaml"; }
nbm_model! { struct Typical32Bending = "benches/models/typical_32_bending.yaml"; }
nbm_model! { struct Typical64Bending = "benches/models/typical_64_bending.yaml"; }

#[derive(Clone, Copy, PartialEq, Eq)]
enum Method {
    Acceleration,
    Residual,
    Jacobians,
}

impl Method {
    const ALL: [Method; 3] = [Method::Acceleration, Method::Residual, Method::Jacobians];

    fn name(self) -> &'static str {
        match self {
            Method::Acceleration => "acceleration",
            Method::Residual => "residual",
            Method::Jacobians => "jacobians",
        }
    }
}

/// One contender on one model, holding its inputs and preallocated outputs. `run` is called
/// through a trait object, but only to hand criterion a timing loop that is monomorphic inside.
trait Contender {
    /// Whether the contender has `method` at all (the dense baseline has no Jacobians).
    fn has(&self, _method: Method) -> bool {
        true
    }
    fn run(&mut self, method: Method, b: &mut Bencher);
}

/// The random state every contender of a model is timed at.
struct Inputs<V> {
    t: f64,
    q: V,
    qd: V,
    qdd: V,
}

/// A model implementing `Model<N>`: generated, or the hand-written one.
struct Static<M, const N: usize> {
    model: M,
    at: Inputs<SVector<f64, N>>,
    out: SVector<f64, N>,
    jacobians: Box<Jacobians<N>>,
}

impl<M: Model<N>, const N: usize> Static<M, N> {
    fn new(model: M) -> Self {
        let state = common::state(&model.layout());
        let (q, qd, qdd) = state.fixed::<N>();
        Static {
            model,
            at: Inputs {
                t: state.t,
                q,
                qd,
                qdd,
            },
            out: SVector::zeros(),
            jacobians: Box::default(),
        }
    }
}

impl<M: Model<N>, const N: usize> Contender for Static<M, N> {
    fn run(&mut self, method: Method, b: &mut Bencher) {
        let Static {
            model,
            at,
            out,
            jacobians,
        } = self;
        match method {
            Method::Acceleration => b.iter(|| {
                model.acceleration(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&mut *out),
                )
            }),
            Method::Residual => b.iter(|| {
                model.residual(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&at.qdd),
                    black_box(&mut *out),
                )
            }),
            Method::Jacobians => b.iter(|| {
                model.jacobians(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&at.qdd),
                    black_box(&mut **jacobians),
                )
            }),
        }
    }
}

fn dynamic_inputs(model: &DynamicModel) -> Inputs<DVector<f64>> {
    let state = common::state(&model.layout().coordinate_layout);
    Inputs {
        t: state.t,
        q: state.q,
        qd: state.qd,
        qdd: state.qdd,
    }
}

/// `DynamicModel` through its in-place methods: what it allocates is its own doing.
struct Dynamic {
    model: DynamicModel,
    at: Inputs<DVector<f64>>,
    out: DVector<f64>,
    jacobians: JacobiansOf<Dyn>,
}

impl Contender for Dynamic {
    fn run(&mut self, method: Method, b: &mut Bencher) {
        let Dynamic {
            model,
            at,
            out,
            jacobians,
        } = self;
        match method {
            Method::Acceleration => b.iter(|| {
                model.acceleration(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&mut *out),
                )
            }),
            Method::Residual => b.iter(|| {
                model.residual(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&at.qdd),
                    black_box(&mut *out),
                )
            }),
            Method::Jacobians => b.iter(|| {
                model.jacobians(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&at.qdd),
                    black_box(&mut *jacobians),
                )
            }),
        }
    }
}

/// The dense-LU baseline; it returns new vectors, as written.
struct Dense {
    model: DenseModel,
    at: Inputs<DVector<f64>>,
}

impl Contender for Dense {
    fn has(&self, method: Method) -> bool {
        method != Method::Jacobians
    }

    fn run(&mut self, method: Method, b: &mut Bencher) {
        let Dense { model, at } = self;
        match method {
            Method::Acceleration => {
                b.iter(|| model.acceleration(black_box(at.t), black_box(&at.q), black_box(&at.qd)))
            }
            Method::Residual => b.iter(|| {
                model.residual(
                    black_box(at.t),
                    black_box(&at.q),
                    black_box(&at.qd),
                    black_box(&at.qdd),
                )
            }),
            Method::Jacobians => unreachable!("the dense baseline has no Jacobians"),
        }
    }
}

/// Every contender on one typical n-BM.
struct Case {
    n: usize,
    bending: bool,
    dof: usize,
    contenders: Vec<(&'static str, Box<dyn Contender>)>,
}

fn case<M: Model<N> + 'static, const N: usize>(
    n: usize,
    bending: bool,
    model: M,
    descriptor: &str,
) -> Case {
    let dynamic = DynamicModel::from_yaml(descriptor).expect("valid descriptor");
    assert_eq!(dynamic.dof(), N, "the same descriptor");
    let dense = Dense {
        at: dynamic_inputs(&dynamic),
        model: DenseModel::from_yaml(descriptor).expect("valid descriptor"),
    };
    let dynamic = Dynamic {
        at: dynamic_inputs(&dynamic),
        out: DVector::zeros(N),
        jacobians: JacobiansOf::<Dyn>::zeros(N),
        model: dynamic,
    };
    Case {
        n,
        bending,
        dof: N,
        contenders: vec![
            ("generated", Box::new(Static::new(model))),
            ("dynamic", Box::new(dynamic)),
            ("dense_lu", Box::new(dense)),
        ],
    }
}

/// A case from its model and the file it was compiled from, read again for the others.
macro_rules! case {
    ($n:literal, $bending:literal, $model:ident, $file:literal) => {
        case(
            $n,
            $bending,
            $model::from_yaml(include_str!($file)).expect("valid parameters"),
            include_str!($file),
        )
    };
}

fn cases() -> Vec<Case> {
    let mut cases = vec![
        case!(1, false, Typical1, "models/typical_1.yaml"),
        case!(2, false, Typical2, "models/typical_2.yaml"),
        case!(4, false, Typical4, "models/typical_4.yaml"),
        case!(8, false, Typical8, "models/typical_8.yaml"),
        case!(16, false, Typical16, "models/typical_16.yaml"),
        case!(32, false, Typical32, "models/typical_32.yaml"),
        case!(64, false, Typical64, "models/typical_64.yaml"),
        case!(1, true, Typical1Bending, "models/typical_1_bending.yaml"),
        case!(2, true, Typical2Bending, "models/typical_2_bending.yaml"),
        case!(4, true, Typical4Bending, "models/typical_4_bending.yaml"),
        case!(8, true, Typical8Bending, "models/typical_8_bending.yaml"),
        case!(16, true, Typical16Bending, "models/typical_16_bending.yaml"),
        case!(32, true, Typical32Bending, "models/typical_32_bending.yaml"),
        case!(64, true, Typical64Bending, "models/typical_64_bending.yaml"),
    ];
    // The hand-written 16-BM from the same file's parameters (tests/handwritten.rs checks that it
    // is the same model as the generated one).
    let params = Camshaft16Params::from_yaml(include_str!("models/typical_16_bending.yaml"))
        .expect("the study case's structure");
    let hand = Handwritten16::new(&params).expect("valid parameters");
    let study = cases
        .iter_mut()
        .find(|c| c.n == 16 && c.bending)
        .expect("the 16-BM with bending is a case");
    study
        .contenders
        .push(("handwritten", Box::new(Static::new(hand))));
    cases
}

fn typical(c: &mut Criterion) {
    let mut cases = cases();
    for method in Method::ALL {
        for bending in [false, true] {
            let shaft = if bending { "bending" } else { "no_bending" };
            let mut group = c.benchmark_group(format!("{}_{shaft}", method.name()));
            for case in cases.iter_mut().filter(|c| c.bending == bending) {
                // Elements are degrees of freedom: criterion's throughput is then DOF per second.
                group.throughput(Throughput::Elements(case.dof as u64));
                for (name, contender) in &mut case.contenders {
                    if contender.has(method) {
                        group.bench_function(BenchmarkId::new(*name, case.n), |b| {
                            contender.run(method, b)
                        });
                    }
                }
            }
            group.finish();
        }
    }
}

criterion_group! {
    name = benches;
    // Short by default, so that the 115 benchmarks take a few minutes; command-line flags
    // (`--warm-up-time`, `--measurement-time`, `--sample-size`) override these.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500))
        .nresamples(20_000);
    targets = typical
}
criterion_main!(benches);
