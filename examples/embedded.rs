//! A real-time loop on the paper's 16-BM (65 degrees of freedom) at 600 rpm: fixed-step RK4, one
//! step per tick, no allocation in the loop.
//!
//! Everything that may allocate or fail at start-up (the model, the integrator, the start state,
//! the indices of the outputs) is set up before the loop. Each tick then advances the model by
//! one step of `STEP` and reads the contact force of every cam and the bending deflection of
//! every station. A failed step is reported, never a panic. A counting global allocator proves
//! that the loop allocates nothing (the example fails if it did), and `Instant` times each tick.
//!
//! Firmware runs the same code, built against `nbm-runtime` with `default-features = false` (as
//! `nostd-check/` is): a timer interrupt at `1 / STEP` (here 50 kHz) makes one call of
//! `integrator.step(&model, &mut state, t_next)` and reads its outputs; on `Err` it raises a
//! fault and goes to a safe state. The model, the integrator and the state are built once at
//! start-up and kept in a `static` (a `Mutex<RefCell<Option<..>>>` or the resources of an RTIC
//! task) that the interrupt borrows, never rebuilt in it. `Rk4<Const<65>>` holds two step ends,
//! about 3 KB, and a step needs some kilobytes of stack for its stages. An implicit
//! `GeneralizedAlpha<Const<65>>` holds about 135 KB (three 65×65 Jacobians and an LU
//! factorization): on a microcontroller it belongs in a `static`, or a `Box` made at start-up,
//! never on the small stack of an interrupt.
//!
//! `cargo run --release --example embedded`

use std::alloc::{GlobalAlloc, Layout, System};
use std::error::Error;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use nbm_runtime::integrate::{IntegrationError, Integrator, Rk4, State};
use nbm_runtime::nalgebra::Const;
use nbm_runtime::{nbm_model, Model};

nbm_model! { pub struct Camshaft16 = "examples/models/camshaft16.yaml"; }

/// The tick, s. The fastest mode of the 16-BM (|λ| ≈ 2.4e4 rad/s, linearized at rest) gets
/// h |λ| ≈ 0.5, well inside RK4's stability limit of 2.8; halving the step changes the contact
/// forces after two seconds by less than 1e-3 N (of about 1000 N).
const STEP: f64 = 2e-5;
/// Two seconds of motion: twenty revolutions at 600 rpm.
const TICKS: usize = 100_000;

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
    let mut integrator = Rk4::new(Const::<65>, STEP)?;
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
        "16-BM, {} DOF, {cams} cams, {} bending stations; RK4 at h = {STEP:e} s, {TICKS} ticks",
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
    let mut fault: Option<(usize, IntegrationError)> = None;
    let allocations_before = ALLOCATIONS.load(Ordering::Relaxed);
    if allocations_before == 0 {
        return Err("the counting allocator saw none of the start-up's allocations".into());
    }
    let loop_start = Instant::now();

    // --- The real-time loop: what the timer interrupt does, once per tick.
    for tick in 1..=TICKS {
        let tick_start = Instant::now();
        // Aim at the tick's own time, so that rounding never accumulates into a drift.
        if let Err(error) = integrator.step(&model, &mut state, tick as f64 * STEP) {
            fault = Some((tick, error));
            break;
        }
        for cam in 0..cams {
            let force = model.contact_force(cam, &state.q, &state.qd);
            peak_force = peak_force.max(force);
            least_force = least_force.min(force);
        }
        for &i in &bending {
            peak_deflection = peak_deflection.max(state.q[i].abs());
        }
        tick_times.push(tick_start.elapsed());
    }

    // --- Reporting, after the loop.
    let wall = loop_start.elapsed();
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - allocations_before;
    if let Some((tick, error)) = fault {
        return Err(format!("step failed at tick {tick}: {error}").into());
    }
    let ticks = tick_times.len();
    let simulated = state.t;
    let mean = wall / ticks as u32;
    tick_times.sort_unstable();
    let worst = tick_times[ticks - 1];
    // On a desktop OS the worst tick is the scheduler preempting the process, not the step.
    let p999 = tick_times[ticks * 999 / 1000];
    let late = tick_times.iter().filter(|t| t.as_secs_f64() > STEP).count();
    let rpm = state.qd[0] * 60.0 / std::f64::consts::TAU;
    println!(
        "after {simulated:.3} s: motor at {rpm:.2} rpm, contact forces {least_force:.1} .. \
         {peak_force:.1} N, bending deflection up to {:.2} µm",
        peak_deflection * 1e6
    );
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "per tick: worst {:.1} µs, 99.9 % under {:.1} µs, mean {:.2} µs; {late} ticks over the \
         {:.0} µs budget",
        us(worst),
        us(p999),
        us(mean),
        STEP * 1e6
    );
    println!(
        "real-time factor {:.1} (simulated / wall); {} model evaluations",
        simulated / wall.as_secs_f64(),
        integrator.stats().evaluations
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
