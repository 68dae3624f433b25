//! The simulation benchmarks on the 16-BM (`examples/models/camshaft16.yaml`, 65 DOF) at
//! 600 rpm, from the rigid rotation.
//!
//! `cargo bench --bench simulate` (BENCHMARKS.md, "Simulation"):
//!
//! 1. Criterion times one revolution (the `Simulation` driver, 360 samples, contact forces and
//!    contact events included) to rtol 1e-6, atol 1e-9 with Dormand–Prince and adaptive
//!    generalized-α (ρ∞ = 0.9), each with the generated model and with `DynamicModel`; one run
//!    of each outside the timing loop prints its `Stats`.
//! 2. The largest RK4 step of the grid 1e-4 s / 2^k whose revolution stays within 1e-4 of the
//!    reference (Dormand–Prince at rtol 1e-10): the largest difference, over the 360 samples, of
//!    every coordinate's perturbation (φ_s − φ0, y, z, w), relative to the range that
//!    perturbation sweeps in the reference run.
//! 3. At that step, a real-time loop: one `Rk4::step` per call (t_end = t + h) of the generated
//!    model over 10 revolutions, every step timed with `Instant`, the first ones included; it
//!    prints the real-time factor and the step-time percentiles, and criterion then times the
//!    mean step.
//!
//! Everything printed goes to stdout before criterion's own output.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::{Duration as WallTime, Instant};

use criterion::Criterion;
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, Rk4, State, Stats, StepOutcome,
};
use nbm_runtime::nalgebra::allocator::Allocator;
use nbm_runtime::nalgebra::{Const, DefaultAllocator, Dim};
use nbm_runtime::simulate::{
    coordinates_of, perturbation, rigid_rotation, Duration, NamedCoordinate, Sample, Simulation,
    SimulationError, SimulationOptions,
};
use nbm_runtime::{DynamicModel, System};
use nbm_testkit::models::Camshaft16;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");
/// 600 rpm (rad/s): a revolution takes about 0.1 s.
const SPEED: f64 = 600.0 * TAU / 60.0;
const SAMPLES_PER_REVOLUTION: usize = 360;
/// The tolerances of the timed revolutions.
const RTOL: f64 = 1e-6;
const ATOL: f64 = 1e-9;
/// The reference run's tolerance.
const REFERENCE_RTOL: f64 = 1e-10;
/// The bound RK4 must keep, and the grid it is searched on: `LARGEST_STEP / 2^k`.
const RK4_BOUND: f64 = 1e-4;
const LARGEST_STEP: f64 = 1e-4;
const GRID: usize = 12;
/// Revolutions of the real-time loop.
const REAL_TIME_REVOLUTIONS: f64 = 10.0;
/// Runs of each contender outside criterion, for its `Stats` and times.
const STATS_RUNS: usize = 15;
/// Repetitions of the real-time loop (each from a cold start).
const REAL_TIME_RUNS: usize = 3;

fn dopri5<D: Dim>(dim: D, rtol: f64, atol: f64) -> Dopri5<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let options = Dopri5Options {
        rtol,
        atol,
        max_steps: usize::MAX,
        ..Default::default()
    };
    Dopri5::new(dim, options).expect("valid options")
}

fn generalized_alpha<D: Dim>(dim: D) -> GeneralizedAlpha<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let options = GeneralizedAlphaOptions {
        rtol: RTOL,
        atol: ATOL,
        max_steps: usize::MAX,
        ..Default::default()
    };
    let rho = AlphaCoefficients::chung_hulbert(0.9).expect("valid ρ∞");
    GeneralizedAlpha::new(dim, rho, options).expect("valid options")
}

/// `revolutions` of the model from the rigid rotation at 600 rpm, sampled 360 times a
/// revolution.
fn simulate<D, M, I>(
    model: &M,
    integrator: I,
    revolutions: f64,
) -> Result<Simulation<'_, D, M, I>, SimulationError>
where
    D: Dim,
    M: System<D> + ?Sized,
    I: Integrator<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let options = SimulationOptions {
        duration: Duration::Revolutions(revolutions),
        samples_per_revolution: SAMPLES_PER_REVOLUTION,
        ..Default::default()
    };
    let mut simulation = Simulation::new(model, integrator, rigid_rotation(model, SPEED), options)?;
    simulation.run()?;
    Ok(simulation)
}

/// The largest difference of a run from the reference, sample by sample, of every coordinate's
/// perturbation (or, with `rates`, of its rate) relative to the range it sweeps in the
/// reference; with the coordinate where it is largest. Infinite when the runs have different
/// numbers of samples.
fn difference<D1: Dim, D2: Dim>(
    coordinates: &[NamedCoordinate],
    reference: &[Sample<D1>],
    run: &[Sample<D2>],
    rates: bool,
) -> (f64, usize)
where
    DefaultAllocator: Allocator<D1> + Allocator<D2>,
{
    if reference.len() != run.len() {
        return (f64::INFINITY, 0);
    }
    let mut worst = (0.0_f64, 0);
    for i in 0..coordinates.len() {
        let of = |q, qd| perturbation(coordinates, i, if rates { qd } else { q });
        let Some(reference) = reference
            .iter()
            .map(|s| of(&s.q, &s.qd))
            .collect::<Option<Vec<f64>>>()
        else {
            continue; // the motor: the reference of the perturbations
        };
        let of = |q, qd| perturbation(coordinates, i, if rates { qd } else { q });
        let range = reference.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - reference.iter().copied().fold(f64::INFINITY, f64::min);
        let largest = reference
            .iter()
            .zip(run)
            .map(|(x, s)| (x - of(&s.q, &s.qd).unwrap_or(f64::INFINITY)).abs())
            .fold(0.0, f64::max);
        let relative = largest / range.max(f64::MIN_POSITIVE);
        if relative > worst.0 || relative.is_nan() {
            worst = (relative, i);
        }
    }
    worst
}

/// This thread's time on a CPU and waiting for one, so far (ns): Linux's
/// `/proc/thread-self/schedstat`, `None` elsewhere. On a shared machine the wall time of a run
/// is its time on the CPU plus its time in the run queue behind other processes.
fn schedstat() -> Option<(u64, u64)> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let mut fields = text.split_whitespace().map(str::parse::<u64>);
    Some((fields.next()?.ok()?, fields.next()?.ok()?))
}

/// Wall time, and time on the CPU and waiting for it, of `run` (s).
fn timed<T>(run: impl FnOnce() -> T) -> (T, f64, Option<(f64, f64)>) {
    let before = schedstat();
    let start = Instant::now();
    let value = run();
    let wall = start.elapsed().as_secs_f64();
    let cpu = before
        .zip(schedstat())
        .map(|((cpu0, wait0), (cpu1, wait1))| {
            ((cpu1 - cpu0) as f64 * 1e-9, (wait1 - wait0) as f64 * 1e-9)
        });
    (black_box(value), wall, cpu)
}

/// Runs of each contender outside criterion: its integrator's `Stats` (the same in every run)
/// and its wall time, best and median of `STATS_RUNS`, with the time on the CPU and waiting for
/// it, per run.
fn print_stats(generated: &Camshaft16, dynamic: &DynamicModel) {
    println!(
        "\n## One revolution at 600 rpm, rtol {RTOL:e}, atol {ATOL:e}: {STATS_RUNS} runs each \
         outside criterion\n"
    );
    println!(
        "| contender | best wall (ms) | median wall (ms) | on CPU (ms/run) | waiting (ms/run) \
         | steps | accepted | rejected | evaluations | Jacobians | LU |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    fn row(name: &str, run: &dyn Fn() -> Stats) {
        let mut walls = Vec::with_capacity(STATS_RUNS);
        let (mut cpu, mut wait) = (0.0, 0.0);
        let mut stats = Stats::default();
        for _ in 0..STATS_RUNS {
            let (s, wall, times) = timed(run);
            stats = s;
            walls.push(wall);
            let (c, w) = times.unwrap_or((f64::NAN, f64::NAN));
            cpu += c / STATS_RUNS as f64;
            wait += w / STATS_RUNS as f64;
        }
        walls.sort_by(f64::total_cmp);
        let ms = |s: f64| s * 1e3;
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {} |",
            ms(walls[0]),
            ms(walls[walls.len() / 2]),
            ms(cpu),
            ms(wait),
            stats.steps,
            stats.accepted,
            stats.rejected,
            stats.evaluations,
            stats.jacobians,
            stats.factorizations,
        );
    }
    row("dopri5/generated", &|| {
        simulate(generated, dopri5(Const, RTOL, ATOL), 1.0)
            .expect("runs")
            .integrator()
            .stats()
    });
    row("dopri5/dynamic", &|| {
        simulate(dynamic, dopri5(dynamic.dim(), RTOL, ATOL), 1.0)
            .expect("runs")
            .integrator()
            .stats()
    });
    row("gen_alpha/generated", &|| {
        simulate(generated, generalized_alpha(Const), 1.0)
            .expect("runs")
            .integrator()
            .stats()
    });
    row("gen_alpha/dynamic", &|| {
        simulate(dynamic, generalized_alpha(dynamic.dim()), 1.0)
            .expect("runs")
            .integrator()
            .stats()
    });
}

/// The RK4 step search: returns the largest step of the grid within the bound, and the grid's
/// `(h, error)` as far as it was searched (an infinite error where the run failed).
fn choose_rk4_step(generated: &Camshaft16) -> (f64, Vec<(f64, f64)>) {
    let coordinates = coordinates_of(generated);
    let start = Instant::now();
    let reference = simulate(
        generated,
        dopri5(Const, REFERENCE_RTOL, REFERENCE_RTOL * 1e-3),
        1.0,
    )
    .expect("the reference runs");
    let reference_stats = reference.integrator().stats();
    println!(
        "\n## RK4 step search: one revolution against Dormand–Prince at rtol {REFERENCE_RTOL:e} \
         ({} steps, {:.0} ms)\n",
        reference_stats.steps,
        start.elapsed().as_secs_f64() * 1e3
    );
    println!(
        "Error: the largest difference over the {} samples of a coordinate's perturbation \
         (φ_s − φ0, y, z, w), relative to the range it sweeps in the reference; the largest \
         over the coordinates. Rates likewise, for information.\n",
        reference.samples().len()
    );
    println!(
        "| method | step h (s) | steps | perturbation error | worst coordinate | rate error |"
    );
    println!("|---|---:|---:|---:|---|---:|");
    let row = |name: &str, h: &str, steps: usize, samples: &[Sample<Const<65>>]| {
        let (error, i) = difference(&coordinates, reference.samples(), samples, false);
        let (rate_error, _) = difference(&coordinates, reference.samples(), samples, true);
        println!(
            "| {name} | {h} | {steps} | {error:.2e} | {} | {rate_error:.2e} |",
            coordinates[i].name
        );
        error
    };
    let adaptive = simulate(generated, dopri5(Const, RTOL, ATOL), 1.0).expect("runs");
    row(
        "dopri5, rtol 1e-6",
        "adaptive",
        adaptive.integrator().stats().steps,
        adaptive.samples(),
    );
    let alpha = simulate(generated, generalized_alpha(Const), 1.0).expect("runs");
    row(
        "gen-α, rtol 1e-6",
        "adaptive",
        alpha.integrator().stats().steps,
        alpha.samples(),
    );
    let mut chosen = None;
    let mut grid = Vec::new();
    for k in 0..GRID {
        let h = LARGEST_STEP / f64::powi(2.0, k as i32);
        let rk4 = Rk4::new(Const, h).expect("a valid step");
        match simulate(generated, rk4, 1.0) {
            Ok(run) => {
                let error = row(
                    "rk4",
                    &format!("{h:.4e}"),
                    run.integrator().stats().steps,
                    run.samples(),
                );
                grid.push((h, error));
                if error <= RK4_BOUND && chosen.is_none() {
                    chosen = Some(h);
                } else if chosen.is_some() {
                    break; // one step past the chosen one, to show the convergence
                }
            }
            Err(error) => {
                grid.push((h, f64::INFINITY));
                println!("| rk4 | {h:.4e} | — | fails: {error} | | |");
            }
        }
    }
    let h = chosen.expect("a step of the grid meets the bound");
    println!("\nChosen RK4 step: h = {h:.4e} s (the largest of the grid within {RK4_BOUND:e}).");

    // The same measure over the real-time loop's revolutions, as a check.
    let reference = simulate(
        generated,
        dopri5(Const, REFERENCE_RTOL, REFERENCE_RTOL * 1e-3),
        REAL_TIME_REVOLUTIONS,
    )
    .expect("the reference runs");
    let run = simulate(
        generated,
        Rk4::new(Const, h).expect("a valid step"),
        REAL_TIME_REVOLUTIONS,
    )
    .expect("runs");
    let (error, i) = difference(&coordinates, reference.samples(), run.samples(), false);
    println!(
        "Over {REAL_TIME_REVOLUTIONS} revolutions ({} samples) at this step: perturbation error \
         {error:.2e} (in {}).",
        run.samples().len(),
        coordinates[i].name
    );
    (h, grid)
}

struct RealTime {
    simulated: f64,
    wall: WallTime,
    /// Time on the CPU and waiting for it (s), where known.
    cpu: Option<(f64, f64)>,
    /// Every step's wall time (ns), in order.
    steps: Vec<u64>,
}

/// The real-time loop: one step per call, each timed, from a cold start.
fn real_time_loop(model: &Camshaft16, h: f64, revolutions: f64) -> RealTime {
    let n = (revolutions * TAU / SPEED / h).round() as usize;
    // Written before the loop, so that the loop does not time the first touch of its pages.
    let mut steps = vec![u64::MAX; n];
    let mut rk4 = Rk4::new(Const, h).expect("a valid step");
    let mut state: State<Const<65>> = rigid_rotation(model, SPEED);
    let before = schedstat();
    let start = Instant::now();
    for step in steps.iter_mut() {
        let tick = Instant::now();
        let t_end = state.t + h;
        rk4.step(model, &mut state, t_end).expect("a step");
        *step = tick.elapsed().as_nanos() as u64;
    }
    let wall = start.elapsed();
    let cpu = before
        .zip(schedstat())
        .map(|((cpu0, wait0), (cpu1, wait1))| {
            ((cpu1 - cpu0) as f64 * 1e-9, (wait1 - wait0) as f64 * 1e-9)
        });
    black_box(&state);
    RealTime {
        simulated: state.t,
        wall,
        cpu,
        steps,
    }
}

fn percentile(sorted: &[u64], p: f64) -> u64 {
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

fn print_real_time(model: &Camshaft16, h: f64, grid: &[(f64, f64)]) {
    println!(
        "\n## RK4 real-time loop: h = {h:.4e} s, {REAL_TIME_REVOLUTIONS} revolutions, one \
         `Rk4::step` per call, each timed (first steps included)\n"
    );
    println!(
        "| run | steps | simulated (s) | wall (ms) | real-time factor | on CPU (ms) | waiting (ms) \
         | factor on CPU | median (µs) | p99 (µs) | p99.9 (µs) | worst (µs) | worst step # \
         | first step (µs) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut best_step = f64::INFINITY;
    for run in 1..=REAL_TIME_RUNS {
        let RealTime {
            simulated,
            wall,
            cpu,
            steps,
        } = real_time_loop(model, h, REAL_TIME_REVOLUTIONS);
        let (worst_index, &worst) = steps
            .iter()
            .enumerate()
            .max_by_key(|&(_, ns)| *ns)
            .expect("steps");
        let mut sorted = steps.clone();
        sorted.sort_unstable();
        let us = |ns: u64| ns as f64 / 1e3;
        best_step = best_step.min(wall.as_secs_f64() / steps.len() as f64);
        let (on_cpu, waiting) = cpu.unwrap_or((f64::NAN, f64::NAN));
        println!(
            "| {run} | {} | {simulated:.4} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} \
             | {:.2} | {:.1} | {} | {:.2} |",
            steps.len(),
            wall.as_secs_f64() * 1e3,
            simulated / wall.as_secs_f64(),
            on_cpu * 1e3,
            waiting * 1e3,
            simulated / on_cpu,
            us(percentile(&sorted, 0.5)),
            us(percentile(&sorted, 0.99)),
            us(percentile(&sorted, 0.999)),
            us(worst),
            worst_index + 1,
            us(steps[0]),
        );
    }
    println!(
        "\nReal-time factor: simulated time over the loop's wall time (timing calls included); \
         on CPU: over the thread's time on a CPU (schedstat), without the time it waited for one \
         behind other processes. A real-time loop needs every step under h = {:.2} µs.",
        h * 1e6
    );
    println!(
        "\nThe cost of a step does not depend on h: at the best run's {:.2} µs a step, the \
         grid's steps would give\n",
        best_step * 1e6
    );
    println!("| step h (s) | perturbation error | real-time factor |");
    println!("|---:|---:|---:|");
    for &(h, error) in grid {
        println!("| {h:.4e} | {error:.2e} | {:.1} |", h / best_step);
    }
}

fn revolutions(c: &mut Criterion, generated: &Camshaft16, dynamic: &DynamicModel) {
    let mut group = c.benchmark_group("revolution_600rpm_rtol1e-6");
    group.sample_size(10);
    group.bench_function("dopri5/generated", |b| {
        b.iter(|| simulate(generated, dopri5(Const, RTOL, ATOL), 1.0).expect("runs"))
    });
    // The integrator alone over the revolution's time, without the driver (no samples, no
    // contact forces or events): what the driver adds.
    let t_end = simulate(generated, dopri5(Const, RTOL, ATOL), 1.0)
        .expect("runs")
        .state()
        .t;
    group.bench_function("dopri5/generated_integrator_only", |b| {
        b.iter(|| {
            let mut integrator = dopri5(Const, RTOL, ATOL);
            let mut state = rigid_rotation(generated, SPEED);
            while integrator
                .step(generated, &mut state, t_end)
                .expect("a step")
                == StepOutcome::Advanced
            {}
            state
        })
    });
    group.bench_function("dopri5/dynamic", |b| {
        b.iter(|| simulate(dynamic, dopri5(dynamic.dim(), RTOL, ATOL), 1.0).expect("runs"))
    });
    group.bench_function("gen_alpha/generated", |b| {
        b.iter(|| simulate(generated, generalized_alpha(Const), 1.0).expect("runs"))
    });
    group.bench_function("gen_alpha/dynamic", |b| {
        b.iter(|| simulate(dynamic, generalized_alpha(dynamic.dim()), 1.0).expect("runs"))
    });
    group.finish();
}

/// The mean RK4 step of the real-time loop; the state runs on, restarting every 10
/// revolutions.
fn rk4_steps(c: &mut Criterion, generated: &Camshaft16, dynamic: &DynamicModel, h: f64) {
    let end = REAL_TIME_REVOLUTIONS * TAU / SPEED;
    let mut group = c.benchmark_group("rk4_step");
    group.bench_function("generated", |b| {
        let start = rigid_rotation(generated, SPEED);
        let mut state = start;
        let mut rk4 = Rk4::new(Const, h).expect("a valid step");
        b.iter(|| {
            if state.t >= end {
                state = start;
            }
            let t_end = state.t + h;
            rk4.step(generated, &mut state, t_end).expect("a step")
        })
    });
    group.bench_function("dynamic", |b| {
        let start = rigid_rotation(dynamic, SPEED);
        let mut state = start.clone();
        let mut rk4 = Rk4::new(dynamic.dim(), h).expect("a valid step");
        b.iter(|| {
            if state.t >= end {
                state = start.clone();
            }
            let t_end = state.t + h;
            rk4.step(dynamic, &mut state, t_end).expect("a step")
        })
    });
    group.finish();
}

fn main() {
    let generated = Camshaft16::from_yaml(CAMSHAFT16).expect("valid descriptor");
    let dynamic = DynamicModel::from_yaml(CAMSHAFT16).expect("valid descriptor");
    let mut criterion = Criterion::default().configure_from_args();
    let listing = std::env::args().any(|argument| argument == "--list");
    let h = if listing {
        LARGEST_STEP
    } else {
        print_stats(&generated, &dynamic);
        let (h, grid) = choose_rk4_step(&generated);
        print_real_time(&generated, h, &grid);
        println!();
        h
    };
    revolutions(&mut criterion, &generated, &dynamic);
    rk4_steps(&mut criterion, &generated, &dynamic, h);
    criterion.final_summary();
}
