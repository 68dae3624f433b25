//! The no_std crate's stepping functions, run on the host. The crate itself is compiled as it is
//! for firmware (`#![no_std]`, no `cfg(test)`); only this test links std.
//!
//! RK4 and generalized-α step the two-branch model (N = 9, the 16-BM's branch parameters) from the
//! rigid rotation at 600 rpm over one revolution at the 16-BM's real-time tick, h = 2e-5 s, and
//! must agree. Their difference is generalized-α's error: RK4's own error is some thirty times
//! smaller (halving its step moves the contact forces by 2e-4 N), and generalized-α is of second
//! order, so halving the step must divide the difference by about four. The tolerances at h
//! are five to six times the differences measured when the test was written (6.7e-3 N in the
//! contact forces of about 325 N, 1.7e-9 m in deflections of about 1e-4 m, 5e-8 rad in the shaft
//! angles): room for other platforms' rounding, while a lost order or a wrong coefficient in
//! either integrator would exceed them many times over.

use nbm_nostd_check::{
    cam_pair, rigid_rotation, step_generalized_alpha, step_rk4, CamPair, PairState,
};
use nbm_runtime::Model;
use nbm_testkit::alloc::{allocations_during, CountingAllocator};

/// One revolution at 600 rpm at the 16-BM's tick.
const H: f64 = 2e-5;
const TICKS: usize = 5000;
const RHO_INF: f64 = 0.9;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn start() -> PairState {
    rigid_rotation(600.0 * std::f64::consts::TAU / 60.0)
}

/// The largest differences of two states: contact force (N), deflection (m; y, z, w) and shaft
/// angle (rad).
fn differences(model: &CamPair, a: &PairState, b: &PairState) -> (f64, f64, f64) {
    let force = (0..model.cam_branches().len())
        .map(|cam| {
            (model.contact_force(cam, &a.q, &a.qd) - model.contact_force(cam, &b.q, &b.qd)).abs()
        })
        .fold(0.0, f64::max);
    let (mut deflection, mut angle) = (0.0_f64, 0.0_f64);
    for (i, name) in CamPair::COORDINATES.iter().enumerate() {
        let d = (a.q[i] - b.q[i]).abs();
        if name.starts_with("phi") {
            angle = angle.max(d);
        } else {
            deflection = deflection.max(d);
        }
    }
    (force, deflection, angle)
}

#[test]
fn rk4_and_generalized_alpha_agree_after_a_revolution() {
    let model = cam_pair().expect("the descriptor's parameters are valid");
    let rk4 = step_rk4(&model, start(), H, TICKS).expect("RK4 steps");
    let alpha = step_generalized_alpha(&model, start(), H, RHO_INF, TICKS).expect("gen-α steps");
    assert_eq!(rk4.t, alpha.t);
    assert!((rk4.t - 0.1).abs() < 1e-12, "ended at {} s", rk4.t);

    // A sensible motion: the drive holds the speed, both followers press on their cams.
    let rpm = rk4.qd[0] * 60.0 / std::f64::consts::TAU;
    assert!((550.0..700.0).contains(&rpm), "{rpm} rpm");
    for cam in 0..2 {
        let force = model.contact_force(cam, &rk4.q, &rk4.qd);
        assert!((100.0..1000.0).contains(&force), "cam {cam}: {force} N");
    }

    let (force, deflection, angle) = differences(&model, &rk4, &alpha);
    assert!(force < 0.04, "contact forces differ by {force:e} N");
    assert!(deflection < 1e-8, "deflections differ by {deflection:e} m");
    assert!(angle < 3e-7, "shaft angles differ by {angle:e} rad");

    // Half the step, twice the ticks: a quarter of the difference (second order).
    let rk4_half = step_rk4(&model, start(), H / 2.0, 2 * TICKS).expect("RK4 steps");
    let alpha_half =
        step_generalized_alpha(&model, start(), H / 2.0, RHO_INF, 2 * TICKS).expect("gen-α steps");
    let (force_half, deflection_half, _) = differences(&model, &rk4_half, &alpha_half);
    for (what, ratio) in [
        ("contact force", force / force_half),
        ("deflection", deflection / deflection_half),
    ] {
        assert!(
            (3.0..5.5).contains(&ratio),
            "halving the step divides the {what} difference by {ratio}, not about 4"
        );
    }
}

#[test]
fn stepping_allocates_nothing() {
    let model = cam_pair().expect("the descriptor's parameters are valid");
    // Make sure the counter itself works before trusting a zero.
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(Box::new(1.0)))),
        1
    );

    let allocations = allocations_during(|| {
        let rk4 = step_rk4(&model, start(), H, 100);
        let alpha = step_generalized_alpha(&model, start(), H, RHO_INF, 100);
        assert!(rk4.is_ok() && alpha.is_ok());
    });
    assert_eq!(allocations, 0);
}
