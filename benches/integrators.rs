//! nbm's Dormand–Prince against the `ode_solvers` crate's `Dopri5` (0.6), side by side on the
//! generated 16-BM (`examples/models/camshaft16.yaml`, 65 DOF) at 600 rpm from the rigid
//! rotation: one revolution's time (0.1 s) at rtol 1e-6, atol 1e-9 with the defaults both take
//! from Hairer (safety 0.9, β 0.04, step ratios 0.2 to 10, Hairer's initial step), nbm's
//! integrator stepping by itself (no dense output, no events), `ode_solvers` on the first-order
//! system `(q, q̇)′ = (q̇, q̈)` with its leanest output (`OutputType::Sparse`: the state after
//! every step).
//!
//! RK4 against `ode_solvers`' `Rk4` likewise, for 1000 steps of 2e-5 s; and, for the exact cost
//! of real time, a revolution of each real-time scheme of `benches/simulate.rs` at the largest
//! step (or rtol) its search finds within 1e-4 of the reference.
//!
//! `cargo bench --bench integrators` prints each contender's steps and evaluations, then
//! criterion times them.
//! `sh benches/callgrind.sh` runs the same binary under callgrind (`-- --count NAME`, below) for
//! the exact instruction counts, which do not depend on the machine's load.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::Criterion;
use nbm_runtime::integrate::{
    default_atol, Dopri5, Dopri5Options, Integrator, Rk4, State, StepOutcome, Stepping,
};
use nbm_runtime::nalgebra::{Const, SVector};
use nbm_runtime::simulate::rigid_rotation;
use nbm_runtime::Model;
use nbm_testkit::models::Camshaft16;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");
/// 600 rpm (rad/s).
const SPEED: f64 = 600.0 * TAU / 60.0;
/// One revolution at 600 rpm (s).
const T_END: f64 = TAU / SPEED;
const RTOL: f64 = 1e-6;
const ATOL: f64 = 1e-9;
const N: usize = 65;
/// The RK4 step of the step comparison (s).
const RK4_STEP: f64 = 2e-5;
/// RK4 steps per counted run: the first costs one evaluation more (the start's acceleration).
const RK4_STEPS: usize = 1000;

type Y = ode_solvers::SVector<f64, { 2 * N }>;

/// The 16-BM as the first-order system `ode_solvers` integrates: `y = (q, q̇)`.
struct FirstOrder<'a>(&'a Camshaft16);

impl ode_solvers::System<f64, Y> for FirstOrder<'_> {
    fn system(&self, t: f64, y: &Y, dy: &mut Y) {
        let (q, qd) = y.as_slice().split_at(N);
        let q = SVector::<f64, N>::from_column_slice(q);
        let qd = SVector::<f64, N>::from_column_slice(qd);
        let mut qdd = SVector::<f64, N>::zeros();
        self.0.acceleration(t, &q, &qd, &mut qdd);
        let (dq, dqd) = dy.as_mut_slice().split_at_mut(N);
        dq.copy_from_slice(qd.as_slice());
        dqd.copy_from_slice(qdd.as_slice());
    }
}

/// What a contender did: steps attempted, rejected, evaluations, and the end state's q̇ of the
/// motor (a checksum that both must agree on).
struct Run {
    steps: usize,
    rejected: usize,
    evaluations: usize,
    motor_speed: f64,
}

#[inline(never)]
fn nbm_dopri5(model: &Camshaft16) -> Run {
    let options = Dopri5Options {
        rtol: RTOL,
        atol: ATOL,
        max_steps: usize::MAX,
        ..Default::default()
    };
    let mut integrator = Dopri5::new(Const, options).expect("valid options");
    let mut state: State<Const<N>> = rigid_rotation(model, SPEED);
    while integrator.step(model, &mut state, T_END).expect("a step") == StepOutcome::Advanced {}
    let stats = integrator.stats();
    Run {
        steps: stats.steps,
        rejected: stats.rejected,
        evaluations: stats.evaluations,
        motor_speed: state.qd[0],
    }
}

#[inline(never)]
fn ode_solvers_dopri5(model: &Camshaft16) -> Run {
    let start: State<Const<N>> = rigid_rotation(model, SPEED);
    let mut y0 = Y::zeros();
    y0.as_mut_slice()[..N].copy_from_slice(start.q.as_slice());
    y0.as_mut_slice()[N..].copy_from_slice(start.qd.as_slice());
    // Hairer's defaults, as nbm's; h = 0 asks for Hairer's initial step, and the largest step
    // is the interval, as nbm clamps it.
    let mut stepper = ode_solvers::Dopri5::from_param(
        FirstOrder(model),
        0.0,
        T_END,
        T_END,
        y0,
        RTOL,
        ATOL,
        0.9,
        0.04,
        0.2,
        10.0,
        T_END,
        0.0,
        u32::MAX,
        1000,
        ode_solvers::OutputType::Sparse,
    );
    let stats = stepper.integrate().expect("integrates");
    let end = stepper.y_out().last().expect("a step");
    Run {
        steps: (stats.accepted_steps + stats.rejected_steps) as usize,
        rejected: stats.rejected_steps as usize,
        evaluations: stats.num_eval as usize,
        motor_speed: end[N],
    }
}

/// `RK4_STEPS` steps of nbm's RK4 from the rigid rotation.
#[inline(never)]
fn nbm_rk4(model: &Camshaft16) -> Run {
    let mut integrator = Rk4::new(Const, RK4_STEP).expect("a valid step");
    let mut state: State<Const<N>> = rigid_rotation(model, SPEED);
    for _ in 0..RK4_STEPS {
        let t_end = state.t + RK4_STEP;
        integrator.step(model, &mut state, t_end).expect("a step");
    }
    let stats = integrator.stats();
    Run {
        steps: stats.steps,
        rejected: stats.rejected,
        evaluations: stats.evaluations,
        motor_speed: state.qd[0],
    }
}

/// `RK4_STEPS` steps of `ode_solvers`' RK4 from the rigid rotation.
#[inline(never)]
fn ode_solvers_rk4(model: &Camshaft16) -> Run {
    let start: State<Const<N>> = rigid_rotation(model, SPEED);
    let mut y0 = Y::zeros();
    y0.as_mut_slice()[..N].copy_from_slice(start.q.as_slice());
    y0.as_mut_slice()[N..].copy_from_slice(start.qd.as_slice());
    let t_end = RK4_STEPS as f64 * RK4_STEP;
    let mut stepper = ode_solvers::Rk4::new(FirstOrder(model), 0.0, y0, t_end, RK4_STEP);
    let stats = stepper.integrate().expect("integrates");
    let end = stepper.y_out().last().expect("a step");
    Run {
        steps: stats.accepted_steps as usize,
        rejected: 0,
        evaluations: stats.num_eval as usize,
        motor_speed: end[N],
    }
}

/// One revolution of `integrator`, one call a step; at a fixed step `tick` each call aims at the
/// next tick, as a real-time loop would.
fn revolution<I: Integrator<Const<N>>>(
    model: &Camshaft16,
    mut integrator: I,
    tick: Option<f64>,
) -> Run {
    let mut state: State<Const<N>> = rigid_rotation(model, SPEED);
    let mut k = 0;
    loop {
        k += 1;
        let t_end = tick.map_or(T_END, |h| (k as f64 * h).min(T_END));
        if integrator.step(model, &mut state, t_end).expect("a step") == StepOutcome::ReachedEnd
            && t_end == T_END
        {
            break;
        }
    }
    let stats = integrator.stats();
    Run {
        steps: stats.steps,
        rejected: stats.rejected,
        evaluations: stats.evaluations,
        motor_speed: state.qd[0],
    }
}

/// The real-time schemes of `benches/simulate.rs` at the largest step (or rtol) it finds within
/// 1e-4 of the reference, over one revolution.
#[inline(never)]
fn realtime_rk4(model: &Camshaft16) -> Run {
    let h = 2.1953e-5;
    revolution(model, Rk4::new(Const, h).expect("a valid step"), Some(h))
}

#[inline(never)]
fn realtime_dopri5_fixed(model: &Camshaft16) -> Run {
    let h = 5.6939e-5;
    let options = Dopri5Options {
        stepping: Stepping::Fixed(h),
        ..Default::default()
    };
    revolution(
        model,
        Dopri5::new(Const, options).expect("valid options"),
        Some(h),
    )
}

#[inline(never)]
fn realtime_dopri5_adaptive(model: &Camshaft16) -> Run {
    let rtol = 2.2606e-5;
    let options = Dopri5Options {
        rtol,
        atol: default_atol(rtol),
        max_steps: usize::MAX,
        ..Default::default()
    };
    revolution(
        model,
        Dopri5::new(Const, options).expect("valid options"),
        None,
    )
}

/// A contender: one run from the rigid rotation.
type Contender = fn(&Camshaft16) -> Run;

const CONTENDERS: [(&str, Contender); 7] = [
    ("nbm_dopri5", nbm_dopri5),
    ("ode_solvers_dopri5", ode_solvers_dopri5),
    ("nbm_rk4", nbm_rk4),
    ("ode_solvers_rk4", ode_solvers_rk4),
    ("realtime_rk4", realtime_rk4),
    ("realtime_dopri5_fixed", realtime_dopri5_fixed),
    ("realtime_dopri5_adaptive", realtime_dopri5_adaptive),
];

fn main() {
    let model = Camshaft16::from_yaml(CAMSHAFT16).expect("valid descriptor");
    let args: Vec<String> = std::env::args().collect();
    // Under callgrind: one contender, once (benches/callgrind.sh); or as often as asked.
    if let Some(at) = args.iter().position(|a| a == "--count") {
        let name = args.get(at + 1).expect("--count NAME");
        let &(_, contender) = CONTENDERS
            .iter()
            .find(|(n, _)| n == name)
            .expect("a contender's name");
        // Repeated, for a time taken with the process's CPU time (`-C target-cpu=native`
        // builds run instructions callgrind does not know).
        let repeats: usize = args.get(at + 2).map_or(1, |r| r.parse().expect("a count"));
        let mut run = contender(black_box(&model));
        for _ in 1..repeats {
            run = contender(black_box(&model));
        }
        println!(
            "{name}: {} steps, {} rejected, {} evaluations, motor at {:.9} rad/s",
            run.steps, run.rejected, run.evaluations, run.motor_speed
        );
        return;
    }
    let listing = args.iter().any(|a| a == "--list");
    if !listing {
        println!(
            "\n## Dormand–Prince on the 16-BM, one revolution at 600 rpm, rtol {RTOL:e}, \
             atol {ATOL:e}; RK4 {RK4_STEPS} steps of {RK4_STEP:e} s\n"
        );
        println!("| contender | steps | rejected | evaluations | motor speed at the end (rad/s) |");
        println!("|---|---:|---:|---:|---:|");
        for (name, run) in CONTENDERS {
            let run = run(&model);
            println!(
                "| {name} | {} | {} | {} | {:.9} |",
                run.steps, run.rejected, run.evaluations, run.motor_speed
            );
        }
        println!();
    }
    let mut criterion = Criterion::default().configure_from_args();
    let mut group = criterion.benchmark_group("peer");
    group.sample_size(20);
    for (name, run) in CONTENDERS {
        group.bench_function(name, |b| b.iter(|| run(black_box(&model))));
    }
    group.finish();
    criterion.final_summary();
}
