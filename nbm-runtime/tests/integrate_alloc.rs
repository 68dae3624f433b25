//! No integrator allocates while stepping: a counting global allocator (its own test binary,
//! since it serves the whole binary) sees nothing after construction, over many steps with dense
//! output, rejections, Newton iterations and refactorizations.

mod integrate_support;

use nbm_runtime::nalgebra::Const;

use integrate_support::{test_chain, Chain};
use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, Rk4, Stats, StepOutcome, Stepping,
};
use nbm_testkit::alloc::{allocations_during, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// Steps `integrator` 2000 times (restarting from the start whenever it reaches t = 3), with
/// dense output in every step, and counts the allocations.
fn allocations_stepping<I: Integrator<Const<4>>>(
    mut integrator: I,
    chain: &Chain<4>,
) -> (usize, Stats) {
    let (_, start) = test_chain();
    let mut state = start;
    let mut checksum = 0.0;
    let counted = allocations_during(|| {
        for _ in 0..2000 {
            let t0 = state.t;
            let outcome = integrator.step(chain, &mut state, 3.0).expect("integrates");
            let (q, v) = integrator
                .dense(0.5 * (t0 + state.t))
                .expect("inside the step");
            checksum += q[0] + v[0];
            if outcome == StepOutcome::ReachedEnd {
                state = start;
            }
        }
    });
    assert!(checksum.is_finite() && integrator.stats().accepted >= 2000);
    (counted, integrator.stats())
}

#[test]
fn no_integrator_allocates_while_stepping() {
    // Make sure the counter itself works before trusting a zero.
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(Box::new(1.0)))),
        1
    );
    let (chain, _) = test_chain();
    let alpha = |stepping| {
        GeneralizedAlpha::new(
            Const,
            AlphaCoefficients::chung_hulbert(0.8).expect("valid rho_inf"),
            GeneralizedAlphaOptions {
                stepping,
                ..Default::default()
            },
        )
        .expect("valid options")
    };
    let counts = [
        (
            "RK4",
            allocations_stepping(Rk4::new(Const, 0.01).expect("valid step"), &chain),
        ),
        (
            "DOPRI5",
            allocations_stepping(
                Dopri5::new(Const, Dopri5Options::default()).expect("valid options"),
                &chain,
            ),
        ),
        (
            "DOPRI5 fixed",
            allocations_stepping(
                Dopri5::new(
                    Const,
                    Dopri5Options {
                        stepping: Stepping::Fixed(0.01),
                        ..Default::default()
                    },
                )
                .expect("valid options"),
                &chain,
            ),
        ),
        (
            "generalized-α",
            allocations_stepping(alpha(Stepping::default()), &chain),
        ),
        (
            "generalized-α fixed",
            allocations_stepping(alpha(Stepping::Fixed(0.01)), &chain),
        ),
    ];
    for (name, (count, stats)) in counts {
        println!("{name}: {stats:?}");
        assert_eq!(count, 0, "{name} allocated {count} times");
        if !name.ends_with("fixed") && name != "RK4" {
            assert!(stats.rejected > 0, "{name}: the rejection path ran too");
        }
    }
}
