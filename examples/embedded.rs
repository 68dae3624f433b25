//! A real-time loop on the paper's 16-BM (65 degrees of freedom) at 600 rpm: Dormand–Prince
//! running ahead of a fixed 10 kHz tick, a bounded number of adaptive steps per tick, the state
//! at each tick read from its dense output; no allocation in the loop.
//!
//! The scheme is the fastest that `benches/simulate.rs` finds within 1e-4 of the reference
//! (BENCHMARKS.md, "Lean integrators and real time"): adaptive DOPRI5 at rtol 2e-5 needs fewer
//! model evaluations per simulated second than DOPRI5 at its largest fixed step within the
//! bound (5.7e-5 s) and than RK4 (2.2e-5 s). Its steps are limited by the stability of the
//! shaft's fastest bending mode, some 7e-5 s, shorter than the tick: about one step a tick.
//!
//! Everything that may allocate or fail at start-up (the model, the integrator, the start state,
//! the indices of the outputs) is set up before the loop. Each tick then lets the integrator
//! step (towards the end of the run, so that no step is cut short to land on a tick) until its
//! last step covers the tick's time, and reads there the contact force of every cam and the
//! bending deflection of every station. A tick that would need more than `STEPS_PER_TICK`
//! attempts, accepted or rejected, misses its deadline: like a failed step, it is reported as a
//! fault, never a panic. So a tick's work is bounded by `STEPS_PER_TICK` steps of six
//! evaluations each. A counting global allocator proves that the loop allocates nothing (the
//! example fails if it did), and `Instant` times each tick.
//!
//! Firmware runs the same code, built against `nbm-runtime` with `default-features = false` (as
//! `nostd-check/` is): a timer interrupt at `1 / TICK` makes the calls of `integrator.step` and
//! `integrator.dense` one tick needs; on a fault it goes to a safe state. The model, the
//! integrator and the state are built once at start-up and kept in a `static` (a
//! `Mutex<RefCell<Option<..>>>` or the resources of an RTIC task) that the interrupt borrows,
//! never rebuilt in it. `Dopri5<Const<65>>` holds its stages and the last step, about 10 KB;
//! an implicit `GeneralizedAlpha<Const<65>>` about 135 KB (three 65×65 Jacobians and an LU
//! factorization): on a microcontroller they belong in a `static`, or a `Box` made at start-up,
//! never on the small stack of an interrupt.
//!
//! `cargo run --release --example embedded`

use std::alloc::{GlobalAlloc, Layout, System};
use std::error::Error;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use nbm_runtime::integrate::{
    default_atol, Dopri5, Dopri5Options, IntegrationError, Integrator, State, Stepping,
};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::{nbm_model, Model};

nbm_model! { pub struct Camshaft16 = "examples/models/camshaft16.yaml"; }

/// The tick, s: 10 kHz.
const TICK: f64 = 1e-4;
/// Two seconds of motion: twenty revolutions at 600 rpm.
const TICKS: usize = 20_000;
/// DOPRI5's relative tolerance: within 1e-4 of the reference at up to 2.26e-5 (the bench's
/// search), with some margin.
const RTOL: f64 = 2e-5;
/// The deadline: step attempts one tick may take. The steps are about as long as the tick, but
/// at the stability limit about one attempt in five is rejected and retried shorter; the
/// busiest tick of the run takes 7.
const STEPS_PER_TICK: usize = 8;
/// The first step to try: about the stable step, where the controller soon settles.
const FIRST_STEP: f64 = 5e-5;

/// Why the loop stopped early.
#[derive(Debug)]
enum Fault {
    Step(IntegrationError),
    Deadline {
        attempts: usize,
    },
    /// The last step does not cover the tick (the integrator's contract says it does).
    Uncovered,
}

/// Counts every allocation of the process.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn main() -> Result<(), Box<dyn Error>> {
    // --- Start-up: everything that allocates or can fail.
    let model = Camshaft16::new(Camshaft16Params::default())?;
    let options = Dopri5Options {
        stepping: Stepping::Adaptive {
            initial: Some(FIRST_STEP),
        },
        rtol: RTOL,
        atol: default_atol(RTOL),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let mut integrator = Dopri5::new(Const::<65>, options)?;
    let end = TICKS as f64 * TICK;
    // The rigid rotation at 600 rpm: every shaft angle turning at the speed, nothing deflected.
    let speed = 600.0 * std::f64::consts::TAU / 60.0;
    let mut state = State::zeros(Const::<65>);
    for (rate, name) in state.qd.iter_mut().zip(Camshaft16::COORDINATES) {
        if name.starts_with("phi") {
            *rate = speed;
        }
    }
    let bending: Vec<usize> = (0..Camshaft16::DOF)
        .filter(|&i| Camshaft16::COORDINATES[i].starts_with('w'))
        .collect();
    let cams = model.cam_branches().len();
    println!(
        "16-BM, {} DOF, {cams} cams, {} bending stations; DOPRI5 at rtol {RTOL:e}, at most \
         {STEPS_PER_TICK} steps a tick of {TICK:e} s, {TICKS} ticks",
        Camshaft16::DOF,
        bending.len()
    );
    println!(
        "memory: model {} B, integrator {} B, state {} B",
        size_of_val(&model),
        size_of_val(&integrator),
        size_of_val(&state)
    );

    let mut peak_force = f64::NEG_INFINITY; // N, over every cam
    let mut least_force = f64::INFINITY; // N; negative: the follower would pull on the cam
    let mut peak_deflection = 0.0_f64; // m, over every station
                                       // Per-tick times, in storage reserved before the loop: pushing within the capacity does not
                                       // allocate.
    let mut tick_times: Vec<Duration> = Vec::with_capacity(TICKS);
    let mut fault: Option<(usize, Fault)> = None;
    let mut most_attempts = 0;
    let allocations_before = ALLOCATIONS.load(Ordering::Relaxed);
    if allocations_before == 0 {
        return Err("the counting allocator saw none of the start-up's allocations".into());
    }
    let loop_start = Instant::now();

    // --- The real-time loop: what the timer interrupt does, once per tick.
    'ticks: for tick in 1..=TICKS {
        let tick_start = Instant::now();
        // The tick's own time, so that rounding never accumulates into a drift.
        let t = tick as f64 * TICK;
        let before = integrator.stats().steps;
        while state.t < t {
            let attempts = integrator.stats().steps - before;
            if attempts >= STEPS_PER_TICK {
                fault = Some((tick, Fault::Deadline { attempts }));
                break 'ticks;
            }
            if let Err(error) = integrator.step(&model, &mut state, end) {
                fault = Some((tick, Fault::Step(error)));
                break 'ticks;
            }
        }
        most_attempts = most_attempts.max(integrator.stats().steps - before);
        // The last step covers the tick: it ends there or beyond.
        let Some((q, qd)) = integrator.dense(t) else {
            fault = Some((tick, Fault::Uncovered));
            break;
        };
        for cam in 0..cams {
            let force = model.contact_force(cam, &q, &qd);
            peak_force = peak_force.max(force);
            least_force = least_force.min(force);
        }
        for &i in &bending {
            peak_deflection = peak_deflection.max(q[i].abs());
        }
        tick_times.push(tick_start.elapsed());
    }

    // --- Reporting, after the loop.
    let wall = loop_start.elapsed();
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - allocations_before;
    match fault {
        Some((tick, Fault::Step(error))) => {
            return Err(format!("step failed at tick {tick}: {error}").into())
        }
        Some((tick, Fault::Deadline { attempts })) => {
            return Err(format!("tick {tick} missed its deadline after {attempts} steps").into())
        }
        Some((tick, Fault::Uncovered)) => {
            return Err(format!("no dense output at tick {tick}").into())
        }
        None => {}
    }
    let ticks = tick_times.len();
    let simulated = TICKS as f64 * TICK;
    let mean = wall / ticks as u32;
    tick_times.sort_unstable();
    let worst = tick_times[ticks - 1];
    // On a desktop OS the worst tick is the scheduler preempting the process, not the step.
    let p999 = tick_times[ticks * 999 / 1000];
    let late = tick_times.iter().filter(|t| t.as_secs_f64() > TICK).count();
    let rpm = state.qd[0] * 60.0 / std::f64::consts::TAU;
    println!(
        "after {simulated:.3} s: motor at {rpm:.2} rpm, contact forces {least_force:.1} .. \
         {peak_force:.1} N, bending deflection up to {:.2} µm",
        peak_deflection * 1e6
    );
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "per tick: worst {:.1} µs, 99.9 % under {:.1} µs, mean {:.2} µs; {late} ticks over the \
         {:.0} µs budget; at most {most_attempts} steps in a tick",
        us(worst),
        us(p999),
        us(mean),
        TICK * 1e6
    );
    let stats = integrator.stats();
    println!(
        "real-time factor {:.1} (simulated / wall); {} steps ({} rejected), {} model evaluations",
        simulated / wall.as_secs_f64(),
        stats.steps,
        stats.rejected,
        stats.evaluations
    );
    println!("allocations in the loop: {allocations}");

    if allocations != 0 {
        return Err(format!("the loop allocated {allocations} times").into());
    }
    // The drive settles near 640 rpm, the contact forces stay within a few times the springs'
    // 280 N preload and the shaft bends by micrometres: far outside that, the step diverged.
    let sensible = ticks == TICKS
        && (500.0..800.0).contains(&rpm)
        && least_force.abs().max(peak_force.abs()) < 1e4
        && peak_deflection < 1e-3;
    if !sensible {
        return Err("the motion is not sensible: is the step too large for this model?".into());
    }
    Ok(())
}
