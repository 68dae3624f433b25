//! The simulation benchmarks on the 16-BM (`examples/models/camshaft16.yaml`, 65 DOF) at
//! 600 rpm, from the rigid rotation.
//!
//! `cargo bench --bench simulate` (BENCHMARKS.md, "Simulation"):
//!
//! 1. Criterion times one revolution (the `Simulation` driver, 360 samples, contact forces and
//!    contact events included) to rtol 1e-6, atol 1e-9 with Dormand–Prince and adaptive
//!    generalized-α (ρ∞ = 0.9), each with the generated model and with `DynamicModel`; one run
//!    of each outside the timing loop prints its `Stats`.
//! 2. Every built-in scheme (RK4, DOPRI5 at a fixed step and adaptive, generalized-α at a fixed
//!    step and adaptive) at the largest step, or relative tolerance, whose revolution stays
//!    within 1e-4 of the reference (Dormand–Prince at rtol 1e-10): the largest difference, over
//!    the 360 samples, of every coordinate's perturbation (φ_s − φ0, y, z, w), relative to the
//!    range that perturbation sweeps in the reference run. Each is searched down its range by
//!    halves, then bisected to 1 %.
//! 3. At what the search found, a real-time loop of each scheme over 10 revolutions from a cold
//!    start: at a fixed step one `step` per call (t_end the next tick), adaptive one call per
//!    step; every call timed with `Instant`, the first ones included. It prints the real-time
//!    factor and the call-time percentiles; criterion then times the mean RK4 step.
//!
//! Everything printed goes to stdout before criterion's own output.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::{Duration as WallTime, Instant};

use criterion::Criterion;
use nbm_runtime::integrate::{
    AlphaCoefficients, AnyIntegrator, Dopri5, Dopri5Options, GeneralizedAlpha,
    GeneralizedAlphaOptions, Integrator, Method, MethodName, Rk4, State, Stats, StepOutcome,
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
/// The bound every scheme is held to.
const BOUND: f64 = 1e-4;
/// RK4's step where the search finds none (and when listing).
const RK4_STEP_GUESS: f64 = 2e-5;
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

/// The built-in schemes, each with the parameter the search varies: a fixed step (s) or a
/// relative tolerance (with `atol = default_atol(rtol)`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scheme {
    Rk4,
    Dopri5Fixed,
    Dopri5Adaptive,
    GenAlphaFixed,
    GenAlphaAdaptive,
}

impl Scheme {
    const ALL: [Scheme; 5] = [
        Scheme::Rk4,
        Scheme::Dopri5Fixed,
        Scheme::Dopri5Adaptive,
        Scheme::GenAlphaFixed,
        Scheme::GenAlphaAdaptive,
    ];

    fn name(self) -> &'static str {
        match self {
            Scheme::Rk4 => "RK4, fixed step",
            Scheme::Dopri5Fixed => "DOPRI5, fixed step",
            Scheme::Dopri5Adaptive => "DOPRI5, adaptive",
            Scheme::GenAlphaFixed => "gen-α (ρ∞ 0.9), fixed step",
            Scheme::GenAlphaAdaptive => "gen-α (ρ∞ 0.9), adaptive",
        }
    }

    fn fixed(self) -> bool {
        matches!(
            self,
            Scheme::Rk4 | Scheme::Dopri5Fixed | Scheme::GenAlphaFixed
        )
    }

    /// The range searched, largest first: steps from 2e-4 s down to the driver's floor of
    /// 1e-6 s at 600 rpm (100 000 steps a revolution), tolerances from 1e-2 to 1e-11.
    fn range(self) -> (f64, f64) {
        if self.fixed() {
            (2e-4, 1e-6)
        } else {
            (1e-2, 1e-11)
        }
    }

    fn method(self, parameter: f64) -> Method {
        let (name, step) = match self {
            Scheme::Rk4 => (MethodName::Rk4, Some(parameter)),
            Scheme::Dopri5Fixed => (MethodName::Dopri5, Some(parameter)),
            Scheme::Dopri5Adaptive => (MethodName::Dopri5, None),
            Scheme::GenAlphaFixed => (MethodName::GenAlpha, Some(parameter)),
            Scheme::GenAlphaAdaptive => (MethodName::GenAlpha, None),
        };
        let rtol = if self.fixed() { RTOL } else { parameter };
        let rho = (name == MethodName::GenAlpha).then_some(0.9);
        Method::new(name, rtol, None, step, rho).expect("valid options")
    }

    fn integrator(self, parameter: f64) -> AnyIntegrator<Const<65>> {
        self.method(parameter)
            .integrator(Const)
            .expect("valid options")
    }
}

/// One run of the search: a scheme's parameter, its error against the reference (infinite if
/// the run failed) with the coordinate where it is largest, and its work.
#[derive(Clone, Copy)]
struct Trial {
    parameter: f64,
    error: f64,
    worst: usize,
    stats: Stats,
}

/// The search's end: the scheme, the largest parameter within the bound (if any in the range)
/// and the smallest beyond it, and how many revolutions it took.
struct Found {
    scheme: Scheme,
    within: Option<Trial>,
    beyond: Option<Trial>,
    trials: usize,
}

/// Relative width the bisection narrows the bracket to.
const SEARCH_WIDTH: f64 = 1.01;

/// The largest parameter of `scheme` whose revolution stays within `BOUND` of the
/// reference: down its range by halves to the first within the bound, then bisecting (on a
/// log scale) between that and the one above to 1 %. The error grows with the step and the
/// tolerance, not always monotonically; the bracket found is what is reported.
fn search(
    generated: &Camshaft16,
    coordinates: &[NamedCoordinate],
    reference: &[Sample<Const<65>>],
    scheme: Scheme,
) -> Found {
    let trials = std::cell::Cell::new(0);
    let trial = |parameter: f64| {
        trials.set(trials.get() + 1);
        let (error, worst, stats) = match simulate(generated, scheme.integrator(parameter), 1.0) {
            Ok(run) => {
                let (error, worst) = difference(coordinates, reference, run.samples(), false);
                (error, worst, run.integrator().stats())
            }
            Err(_) => (f64::INFINITY, 0, Stats::default()),
        };
        Trial {
            parameter,
            error,
            worst,
            stats,
        }
    };
    let (largest, smallest) = scheme.range();
    let (mut within, mut beyond) = (None, None);
    let mut parameter = largest;
    loop {
        let t = trial(parameter);
        if t.error <= BOUND {
            within = Some(t);
            break;
        }
        beyond = Some(t);
        if parameter <= smallest {
            break;
        }
        // Halves, and the range's end itself last.
        parameter = (0.5 * parameter).max(smallest);
    }
    if let Some(mut inside) = within {
        while let Some(outside) = beyond.filter(|o| o.parameter > SEARCH_WIDTH * inside.parameter) {
            let t = trial((inside.parameter * outside.parameter).sqrt());
            if t.error <= BOUND {
                inside = t;
            } else {
                beyond = Some(t);
            }
        }
        within = Some(inside);
    }
    Found {
        scheme,
        within,
        beyond,
        trials: trials.get(),
    }
}

/// The search for every scheme, printed; returns what it found.
fn search_schemes(generated: &Camshaft16) -> Vec<Found> {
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
        "\n## Every scheme at the {BOUND:e} bound: one revolution against Dormand–Prince at \
         rtol {REFERENCE_RTOL:e} ({} steps, {:.0} ms)\n",
        reference_stats.steps,
        start.elapsed().as_secs_f64() * 1e3
    );
    println!(
        "Error: the largest difference over the {} samples of a coordinate's perturbation \
         (φ_s − φ0, y, z, w), relative to the range it sweeps in the reference; the largest \
         over the coordinates. Each scheme's step (or rtol, with atol = rtol / 1000) is searched \
         down its range by halves, then bisected to {:.0} %.\n",
        reference.samples().len(),
        (SEARCH_WIDTH - 1.0) * 100.0
    );
    println!(
        "| scheme | largest within | error | worst coordinate | steps | evaluations | LU \
         | smallest beyond | its error | revolutions searched |"
    );
    println!("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|");
    let mut found = Vec::new();
    for scheme in Scheme::ALL {
        let f = search(generated, &coordinates, reference.samples(), scheme);
        let cell =
            |t: Option<Trial>| t.map_or("—".to_string(), |t| format!("{:.4e}", t.parameter));
        let error = |t: Option<Trial>| t.map_or("—".to_string(), |t| format!("{:.2e}", t.error));
        let (worst, steps, evaluations, lu) = f.within.map_or(("—".to_string(), 0, 0, 0), |t| {
            (
                coordinates[t.worst].name.clone(),
                t.stats.steps,
                t.stats.evaluations,
                t.stats.factorizations,
            )
        });
        println!(
            "| {} | {} | {} | {worst} | {steps} | {evaluations} | {lu} | {} | {} | {} |",
            scheme.name(),
            cell(f.within),
            error(f.within),
            cell(f.beyond),
            error(f.beyond),
            f.trials
        );
        found.push(f);
    }

    // The same measure over the real-time loop's revolutions, as a check.
    let reference = simulate(
        generated,
        dopri5(Const, REFERENCE_RTOL, REFERENCE_RTOL * 1e-3),
        REAL_TIME_REVOLUTIONS,
    )
    .expect("the reference runs");
    println!("\nOver {REAL_TIME_REVOLUTIONS} revolutions at the parameter found:\n");
    println!("| scheme | parameter | error | worst coordinate |");
    println!("|---|---:|---:|---|");
    for f in &found {
        let Some(within) = f.within else { continue };
        let run = simulate(
            generated,
            f.scheme.integrator(within.parameter),
            REAL_TIME_REVOLUTIONS,
        );
        let (error, i) = run.map_or((f64::INFINITY, 0), |run| {
            difference(&coordinates, reference.samples(), run.samples(), false)
        });
        println!(
            "| {} | {:.4e} | {error:.2e} | {} |",
            f.scheme.name(),
            within.parameter,
            coordinates[i].name
        );
    }
    found
}

struct RealTime {
    simulated: f64,
    wall: WallTime,
    /// Time on the CPU and waiting for it (s), where known.
    cpu: Option<(f64, f64)>,
    /// Every call's wall time (ns), in order.
    steps: Vec<u64>,
}

/// The real-time loop from a cold start: at a fixed step, one step per call (a tick); adaptive,
/// one call per step to the end. Every call is timed.
fn real_time_loop(
    model: &Camshaft16,
    scheme: Scheme,
    parameter: f64,
    revolutions: f64,
) -> RealTime {
    let end = revolutions * TAU / SPEED;
    let calls = if scheme.fixed() {
        (end / parameter).round() as usize
    } else {
        MAX_ADAPTIVE_CALLS
    };
    // Written before the loop, so that the loop does not time the first touch of its pages.
    let mut steps = vec![u64::MAX; calls];
    let mut integrator = scheme.integrator(parameter);
    let mut state: State<Const<65>> = rigid_rotation(model, SPEED);
    let before = schedstat();
    let start = Instant::now();
    let mut taken = 0;
    for (k, step) in steps.iter_mut().enumerate() {
        let tick = Instant::now();
        let t_end = if scheme.fixed() {
            (k + 1) as f64 * parameter
        } else {
            end
        };
        let outcome = integrator.step(model, &mut state, t_end).expect("a step");
        *step = tick.elapsed().as_nanos() as u64;
        taken += 1;
        if !scheme.fixed() && outcome == StepOutcome::ReachedEnd {
            break;
        }
    }
    let wall = start.elapsed();
    let cpu = before
        .zip(schedstat())
        .map(|((cpu0, wait0), (cpu1, wait1))| {
            ((cpu1 - cpu0) as f64 * 1e-9, (wait1 - wait0) as f64 * 1e-9)
        });
    black_box(&state);
    steps.truncate(taken);
    RealTime {
        simulated: state.t,
        wall,
        cpu,
        steps,
    }
}

/// More calls than any adaptive run of the real-time loop's revolutions takes.
const MAX_ADAPTIVE_CALLS: usize = 1_000_000;

fn percentile(sorted: &[u64], p: f64) -> u64 {
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// The real-time loop of every scheme at the parameter the search found, `REAL_TIME_RUNS` times
/// each.
fn print_real_time(model: &Camshaft16, found: &[Found]) {
    println!(
        "\n## Real-time loops at the {BOUND:e} bound: {REAL_TIME_REVOLUTIONS} revolutions \
         (1 s) from a cold start, every call timed; fixed steps one step per call (the tick), \
         adaptive one call per step. Best of {REAL_TIME_RUNS} runs by wall time\n"
    );
    println!(
        "| scheme | parameter | calls | wall (ms) | real-time factor | on CPU (ms) | waiting (ms) \
         | factor on CPU | median call (µs) | p99 (µs) | p99.9 (µs) | worst (µs) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for f in found {
        let Some(within) = f.within else {
            println!(
                "| {} | none within the bound | | | | | | | | | | |",
                f.scheme.name()
            );
            continue;
        };
        let best = (0..REAL_TIME_RUNS)
            .map(|_| real_time_loop(model, f.scheme, within.parameter, REAL_TIME_REVOLUTIONS))
            .min_by_key(|run| run.wall)
            .expect("runs");
        let mut sorted = best.steps.clone();
        sorted.sort_unstable();
        let us = |ns: u64| ns as f64 / 1e3;
        let (on_cpu, waiting) = best.cpu.unwrap_or((f64::NAN, f64::NAN));
        let wall = best.wall.as_secs_f64();
        println!(
            "| {} | {:.4e} | {} | {:.1} | **{:.1}** | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | {:.2} \
             | {:.1} |",
            f.scheme.name(),
            within.parameter,
            best.steps.len(),
            wall * 1e3,
            best.simulated / wall,
            on_cpu * 1e3,
            waiting * 1e3,
            best.simulated / on_cpu,
            us(percentile(&sorted, 0.5)),
            us(percentile(&sorted, 0.99)),
            us(percentile(&sorted, 0.999)),
            us(sorted[sorted.len() - 1]),
        );
    }
    println!(
        "\nReal-time factor: simulated time over the loop's wall time (timing calls included); \
         on CPU: over the thread's time on a CPU (schedstat), without the time it waited for one \
         behind other processes."
    );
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
    // Criterion times the RK4 step the search chose (with `--list`, which runs nothing, any).
    let h = if listing {
        RK4_STEP_GUESS
    } else {
        print_stats(&generated, &dynamic);
        let found = search_schemes(&generated);
        print_real_time(&generated, &found);
        println!();
        found
            .iter()
            .find(|f| f.scheme == Scheme::Rk4)
            .and_then(|f| f.within)
            .map_or(RK4_STEP_GUESS, |t| t.parameter)
    };
    revolutions(&mut criterion, &generated, &dynamic);
    rk4_steps(&mut criterion, &generated, &dynamic, h);
    criterion.final_summary();
}
