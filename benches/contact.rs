//! Unilateral contact on the 16-BM: one revolution at 1600 rpm, where every follower lifts off
//! its cam once a revolution, with unilateral contact against the same revolution with bilateral
//! contact (BENCHMARKS.md, "Unilateral contact").
//!
//! The bilateral model is the study case `examples/models/camshaft16.yaml`, the unilateral one
//! its copy `benches/models/camshaft16_unilateral.yaml` with `contact: unilateral` on every
//! branch, each compiled by `nbm_model!` and loaded as a `DynamicModel`; the drive's nominal
//! speed is moved to 1600 rpm, as `nbm simulate --rpm 1600` does. Every run starts from the
//! same state, the steady bilateral revolution at that speed at its sample where the smallest
//! contact force is largest (every follower pressing on its cam), and runs one revolution
//! through the `Simulation` driver (360 samples, contact forces and events) with Dormand–Prince
//! at rtol 1e-6, atol 1e-9.
//!
//! `cargo bench --bench contact`:
//!
//! 1. Outside criterion, each contender's integrator `Stats` and events (lift-offs, landings,
//!    chattering switches), and where the unilateral run's steps go: the steps taken forward, the
//!    steps that ran across a switch and were thrown away, and the steps taken again up to the
//!    switch.
//! 2. Paired rounds: a bilateral and a unilateral revolution back to back (alternating which
//!    goes first), the ratio of each round; the median ratio.
//! 3. Criterion times each revolution.
//!
//! Everything printed goes to stdout before criterion's own output.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Instant;

use criterion::Criterion;
use nbm_runtime::integrate::{
    Dopri5, Dopri5Options, IntegrationError, Integrator, State, Stats, StepOutcome,
};
use nbm_runtime::nalgebra::allocator::Allocator;
use nbm_runtime::nalgebra::{Const, DVector, DefaultAllocator, Dim, Dyn, OVector};
use nbm_runtime::simulate::{
    rigid_rotation, Direction, Duration, EventSource, Finish, Simulation, SimulationError,
    SimulationOptions,
};
use nbm_runtime::{nbm_model, DynamicModel, System};
use nbm_testkit::models::{Camshaft16, Camshaft16Params};

nbm_model! { struct Camshaft16Unilateral = "benches/models/camshaft16_unilateral.yaml"; }

const BILATERAL: &str = include_str!("../examples/models/camshaft16.yaml");
const UNILATERAL: &str = include_str!("models/camshaft16_unilateral.yaml");
/// The speed (rpm): the lowest of a 50 rpm grid from 600 rpm at which every follower lifts off
/// in the steady revolution (BENCHMARKS.md).
const RPM: f64 = 1600.0;
const SPEED: f64 = RPM * TAU / 60.0;
const RTOL: f64 = 1e-6;
const ATOL: f64 = 1e-9;
/// Paired rounds outside criterion.
const ROUNDS: usize = 15;

fn dopri5<D: Dim>(dim: D) -> Dopri5<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let options = Dopri5Options {
        rtol: RTOL,
        atol: ATOL,
        max_steps: usize::MAX,
        ..Default::default()
    };
    Dopri5::new(dim, options).expect("valid options")
}

/// The model runs for `duration` from `start`, sampled 360 times a revolution.
fn simulate<D, M, I>(
    model: &M,
    integrator: I,
    start: State<D>,
    duration: Duration,
) -> Result<Simulation<'_, D, M, I>, SimulationError>
where
    D: Dim,
    M: System<D> + ?Sized,
    I: Integrator<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let options = SimulationOptions {
        duration,
        ..Default::default()
    };
    let mut simulation = Simulation::new(model, integrator, start, options)?;
    simulation.run()?;
    Ok(simulation)
}

/// One revolution from `start`.
fn revolution<D, M, I>(model: &M, integrator: I, start: State<D>) -> Simulation<'_, D, M, I>
where
    D: Dim,
    M: System<D> + ?Sized,
    I: Integrator<D>,
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    simulate(model, integrator, start, Duration::Revolutions(1.0)).expect("runs")
}

/// The contenders, every one at 1600 rpm.
struct Models {
    bilateral: Camshaft16,
    unilateral: Camshaft16Unilateral,
    dynamic_bilateral: DynamicModel,
    dynamic_unilateral: DynamicModel,
}

impl Models {
    fn new() -> Models {
        let mut params = Camshaft16Params::from_yaml(BILATERAL).expect("valid descriptor");
        params.motor.drive = params.motor.drive.at_speed(SPEED);
        let bilateral = Camshaft16::new(params).expect("valid parameters");
        let mut params =
            Camshaft16UnilateralParams::from_yaml(UNILATERAL).expect("valid descriptor");
        params.motor.drive = params.motor.drive.at_speed(SPEED);
        let unilateral = Camshaft16Unilateral::new(params).expect("valid parameters");
        let at_speed = |text| {
            let model = DynamicModel::from_yaml(text).expect("valid descriptor");
            model.with_drive(model.drive().at_speed(SPEED))
        };
        Models {
            bilateral,
            unilateral,
            dynamic_bilateral: at_speed(BILATERAL),
            dynamic_unilateral: at_speed(UNILATERAL),
        }
    }
}

/// The common start: the bilateral model from the rigid rotation until a revolution repeats the
/// one before (0.1 %); then, of that revolution's samples, the one whose smallest contact force
/// is largest, so that every follower presses on its cam at the start.
fn steady_start(model: &Camshaft16) -> State<Const<65>> {
    let run = simulate(
        model,
        dopri5(Const),
        rigid_rotation(model, SPEED),
        Duration::steady_state(),
    )
    .expect("runs");
    let finish = run.finish();
    assert!(
        matches!(finish, Some(Finish::Steady { .. })),
        "the bilateral run is steady"
    );
    let smallest = |forces: &[f64]| forces.iter().copied().fold(f64::INFINITY, f64::min);
    let sample = run
        .window()
        .iter()
        .max_by(|a, b| smallest(&a.contact_forces).total_cmp(&smallest(&b.contact_forces)))
        .expect("samples");
    println!(
        "Start: the steady bilateral revolution at {RPM} rpm ({finish:?}), at its sample where \
         the smallest contact force is largest: t = {:.4} s, φ0 = {:.0}° of the revolution, \
         motor at {:.1} rpm, smallest contact force {:.1} N.",
        sample.t,
        nbm_runtime::simulate::degrees_in_revolution(sample.angle),
        sample.qd[0] * 60.0 / TAU,
        smallest(&sample.contact_forces),
    );
    State {
        t: sample.t,
        q: sample.q,
        qd: sample.qd,
    }
}

fn dynamic_state(state: &State<Const<65>>) -> State<Dyn> {
    State {
        t: state.t,
        q: DVector::from_column_slice(state.q.as_slice()),
        qd: DVector::from_column_slice(state.qd.as_slice()),
    }
}

/// One call of `Integrator::step`: where it started, the end it was given and where it got,
/// and the work it did.
#[derive(Clone, Copy)]
struct Call {
    t_end: f64,
    t1: f64,
    steps: usize,
    evaluations: usize,
}

/// An integrator that records every call of `step`.
struct Logged<I> {
    inner: I,
    calls: Vec<Call>,
}

impl<D: Dim, I: Integrator<D>> Integrator<D> for Logged<I>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn step<M: System<D> + ?Sized>(
        &mut self,
        model: &M,
        state: &mut State<D>,
        t_end: f64,
    ) -> Result<StepOutcome, IntegrationError> {
        let before = self.inner.stats();
        let outcome = self.inner.step(model, state, t_end);
        let after = self.inner.stats();
        self.calls.push(Call {
            t_end,
            t1: state.t,
            steps: after.steps - before.steps,
            evaluations: after.evaluations - before.evaluations,
        });
        outcome
    }

    fn dense(&self, t: f64) -> Option<(OVector<f64, D>, OVector<f64, D>)> {
        self.inner.dense(t)
    }

    fn stats(&self) -> Stats {
        self.inner.stats()
    }

    fn fixed_step(&self) -> Option<f64> {
        self.inner.fixed_step()
    }

    fn limiting_coordinate(&self) -> Option<usize> {
        self.inner.limiting_coordinate()
    }
}

/// Where a run's steps go: `(steps, evaluations)` of the calls that went forward, of those that
/// ran across a switch (thrown away and taken again), and of those that took them again up to
/// the switch. The driver gives every forward call the run's time limit as its end, and a call
/// taking a step again the switch.
fn steps_by_kind(calls: &[Call]) -> [(usize, usize); 3] {
    let limit = calls.iter().map(|c| c.t_end).fold(0.0, f64::max);
    let mut kinds = [(0, 0); 3];
    for (i, call) in calls.iter().enumerate() {
        let again = call.t_end < limit;
        let crossed = !again && calls.get(i + 1).is_some_and(|next| next.t_end < call.t1);
        let kind = if again {
            2
        } else if crossed {
            1
        } else {
            0
        };
        kinds[kind].0 += call.steps;
        kinds[kind].1 += call.evaluations;
    }
    kinds
}

/// A run's events: lift-offs (falling), landings (rising) and chattering switches of the
/// unilateral elements, and the bilateral contact forces' zero crossings (falling, rising).
fn events(crossings: &[nbm_runtime::simulate::Crossing]) -> [usize; 5] {
    let mut counts = [0; 5];
    for crossing in crossings {
        let falling = crossing.direction == Direction::Falling;
        match crossing.source {
            EventSource::Unilateral { .. } => {
                counts[if falling { 0 } else { 1 }] += 1;
                counts[2] += usize::from(crossing.chatter);
            }
            EventSource::Contact { .. } => counts[if falling { 3 } else { 4 }] += 1,
            EventSource::User { .. } => {}
        }
    }
    counts
}

/// What one logged revolution gives: the integrator's stats, its calls and the crossings.
struct Logged1 {
    stats: Stats,
    calls: Vec<Call>,
    crossings: Vec<nbm_runtime::simulate::Crossing>,
}

fn logged<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    integrator: Dopri5<D>,
    start: State<D>,
) -> Logged1
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let logged = Logged {
        inner: integrator,
        calls: Vec::new(),
    };
    let run = revolution(model, logged, start);
    Logged1 {
        stats: run.integrator().stats(),
        calls: run.integrator().calls.clone(),
        crossings: run.crossings().to_vec(),
    }
}

/// The contact's period on the follower, 2π √(m / c) (s): how long a landing rings.
fn contact_period() -> f64 {
    TAU * (0.35_f64 / 4.0e6).sqrt()
}

/// Accepted forward steps (by the calls' ends) inside and outside `windows`.
fn steps_in(calls: &[Call], windows: &[(f64, f64)]) -> (usize, usize) {
    let limit = calls.iter().map(|c| c.t_end).fold(0.0, f64::max);
    let (mut inside, mut outside) = (0, 0);
    for call in calls.iter().filter(|c| c.t_end == limit) {
        if windows.iter().any(|&(a, b)| a < call.t1 && call.t1 <= b) {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (inside, outside)
}

/// Total length of the union of `windows` (s).
fn covered(windows: &[(f64, f64)]) -> f64 {
    let mut sorted = windows.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut total, mut reach) = (0.0, f64::NEG_INFINITY);
    for (a, b) in sorted {
        let a = a.max(reach);
        if b > a {
            total += b - a;
            reach = b;
        }
    }
    total
}

fn print_stats(models: &Models, start: State<Const<65>>) {
    println!(
        "\n## One revolution at {RPM} rpm from the steady bilateral state, Dormand–Prince rtol \
         {RTOL:e}, atol {ATOL:e}\n"
    );
    println!(
        "| contender | steps | accepted | rejected | evaluations | lift-offs | landings \
         | chattering | bilateral losses | bilateral returns | forward steps (evals) \
         | crossing steps (evals) | steps again (evals) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let row = |name: &str, run: &Logged1| {
        let stats = run.stats;
        let [lift_offs, landings, chattering, losses, returns] = events(&run.crossings);
        let kinds = steps_by_kind(&run.calls);
        let [forward, crossing, again] = kinds.map(|(s, e)| format!("{s} ({e})"));
        println!(
            "| {name} | {} | {} | {} | {} | {lift_offs} | {landings} | {chattering} | {losses} \
             | {returns} | {forward} | {crossing} | {again} |",
            stats.steps, stats.accepted, stats.rejected, stats.evaluations,
        );
    };
    let dynamic = dynamic_state(&start);
    let (b, u) = (&models.dynamic_bilateral, &models.dynamic_unilateral);
    let bilateral = logged(&models.bilateral, dopri5(Const), start);
    let unilateral = logged(&models.unilateral, dopri5(Const), start);
    row("bilateral/generated", &bilateral);
    row("unilateral/generated", &unilateral);
    row(
        "bilateral/dynamic",
        &logged(b, dopri5(b.dim()), dynamic.clone()),
    );
    row("unilateral/dynamic", &logged(u, dopri5(u.dim()), dynamic));

    // Where the unilateral run's extra forward steps are, on the common time axis: in the
    // quarter contact period after each landing (the force rising to its peak), in the flights (lift-off to landing of any follower),
    // and elsewhere.
    let period = contact_period();
    let mut landings = Vec::new();
    let mut flights = Vec::new();
    let mut lifted: Vec<Option<f64>> = vec![None; 17]; // by branch, 1 to 16
    for crossing in &unilateral.crossings {
        let EventSource::Unilateral { branch, .. } = crossing.source else {
            continue;
        };
        match crossing.direction {
            Direction::Falling => lifted[branch] = Some(crossing.t),
            _ => {
                landings.push((crossing.t, crossing.t + period / 4.0));
                if let Some(t) = lifted[branch].take() {
                    flights.push((t, crossing.t));
                }
            }
        }
    }
    let span = unilateral.calls.last().map_or(0.0, |c| c.t1) - start.t;
    println!(
        "\nThe generated runs' accepted forward steps by where they end, on the common time axis \
         (revolution {:.2} ms; contact period 2π√(m/c) = {:.2} ms):\n",
        span * 1e3,
        period * 1e3
    );
    println!("| where | share of the revolution | bilateral steps | unilateral steps | extra |");
    println!("|---|---:|---:|---:|---:|");
    for (name, windows) in [
        (
            "a quarter contact period after each landing (the impact)",
            &landings,
        ),
        ("in a flight (lift-off to landing, any follower)", &flights),
    ] {
        let (b_in, b_out) = steps_in(&bilateral.calls, windows);
        let (u_in, u_out) = steps_in(&unilateral.calls, windows);
        let share = covered(windows) / span;
        println!(
            "| {name} | {:.0} % | {b_in} | {u_in} | {} |",
            share * 100.0,
            u_in as i64 - b_in as i64
        );
        println!(
            "| … elsewhere | {:.0} % | {b_out} | {u_out} | {} |",
            (1.0 - share) * 100.0,
            u_out as i64 - b_out as i64
        );
    }
}

/// Wall time of `run` (s).
fn timed(run: impl FnOnce()) -> f64 {
    let start = Instant::now();
    run();
    start.elapsed().as_secs_f64()
}

/// Paired rounds: each round times a bilateral and a unilateral revolution back to back,
/// alternating which goes first; prints the best and median times and the rounds' ratios.
fn print_paired(models: &Models, start: State<Const<65>>) {
    println!(
        "\n## Paired rounds: {ROUNDS} rounds of one bilateral and one unilateral revolution \
         back to back\n"
    );
    println!(
        "| model | bilateral best (ms) | bilateral median (ms) | unilateral best (ms) \
         | unilateral median (ms) | ratio: median of rounds | smallest | largest |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    fn rounds(name: &str, bilateral: &dyn Fn(), unilateral: &dyn Fn()) {
        let (mut b, mut u, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for round in 0..ROUNDS {
            let (tb, tu) = if round % 2 == 0 {
                let tb = timed(bilateral);
                (tb, timed(unilateral))
            } else {
                let tu = timed(unilateral);
                (timed(bilateral), tu)
            };
            b.push(tb);
            u.push(tu);
            ratios.push(tu / tb);
        }
        for list in [&mut b, &mut u, &mut ratios] {
            list.sort_by(f64::total_cmp);
        }
        let ms = |s: f64| s * 1e3;
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            ms(b[0]),
            ms(b[ROUNDS / 2]),
            ms(u[0]),
            ms(u[ROUNDS / 2]),
            ratios[ROUNDS / 2],
            ratios[0],
            ratios[ROUNDS - 1],
        );
    }
    rounds(
        "generated",
        &|| {
            black_box(revolution(&models.bilateral, dopri5(Const), start));
        },
        &|| {
            black_box(revolution(&models.unilateral, dopri5(Const), start));
        },
    );
    let dynamic = dynamic_state(&start);
    let (bm, um) = (&models.dynamic_bilateral, &models.dynamic_unilateral);
    rounds(
        "DynamicModel",
        &|| {
            black_box(revolution(bm, dopri5(bm.dim()), dynamic.clone()));
        },
        &|| {
            black_box(revolution(um, dopri5(um.dim()), dynamic.clone()));
        },
    );
}

fn revolutions(c: &mut Criterion, models: &Models, start: State<Const<65>>) {
    let mut group = c.benchmark_group("contact_1600rpm_rtol1e-6");
    group.sample_size(10);
    group.bench_function("bilateral/generated", |b| {
        b.iter(|| revolution(&models.bilateral, dopri5(Const), start))
    });
    group.bench_function("unilateral/generated", |b| {
        b.iter(|| revolution(&models.unilateral, dopri5(Const), start))
    });
    let dynamic = dynamic_state(&start);
    let model = &models.dynamic_bilateral;
    group.bench_function("bilateral/dynamic", |b| {
        b.iter(|| revolution(model, dopri5(model.dim()), dynamic.clone()))
    });
    let model = &models.dynamic_unilateral;
    group.bench_function("unilateral/dynamic", |b| {
        b.iter(|| revolution(model, dopri5(model.dim()), dynamic.clone()))
    });
    group.finish();
}

fn main() {
    let models = Models::new();
    let mut criterion = Criterion::default().configure_from_args();
    let listing = std::env::args().any(|argument| argument == "--list");
    let start = if listing {
        rigid_rotation(&models.bilateral, SPEED)
    } else {
        let start = steady_start(&models.bilateral);
        print_stats(&models, start);
        // Criterion's test mode (`cargo test --benches`) runs every benchmark once: no rounds.
        if std::env::args().any(|argument| argument == "--bench") {
            print_paired(&models, start);
        }
        println!();
        start
    };
    revolutions(&mut criterion, &models, start);
    criterion.final_summary();
}
