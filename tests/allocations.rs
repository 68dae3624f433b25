//! Generated code allocates nothing: a counting global allocator sees no allocation while a
//! generated model evaluates its residual, accelerations, matrices, Jacobians, energy, contact
//! forces and the state of its unilateral elements — the 16-BM, and a valve train whose contacts
//! are unilateral, with lash and seats.

use nbm_runtime::coordinate::Coordinate;
use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{Jacobians, Matrices, Model};
use nbm_testkit::alloc::{allocations_during, CountingAllocator};
use nbm_testkit::models::Camshaft16;
use rand::SeedableRng;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

nbm_runtime::nbm_model! { struct ValveTrain = "examples/models/valve_train.yaml"; }

/// Allocations while `model` evaluates everything at 50 random states.
fn allocations_of<M: Model<N>, const N: usize>(model: &M, layout: &[Coordinate]) -> usize {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let states: Vec<_> = (0..50)
        .map(|_| {
            let s = nbm_testkit::random::state(&mut rng, layout);
            (s.t, s.fixed::<N>())
        })
        .collect();
    let mut r = SVector::zeros();
    let mut qdd = SVector::zeros();
    let mut matrices = Box::new(Matrices::zeros());
    let mut jacobians = Box::new(Jacobians::zeros());
    let mut sum = 0.0;
    let counted = allocations_during(|| {
        for (t, (q, qd, qdd_in)) in &states {
            model.residual(*t, q, qd, qdd_in, &mut r);
            model.acceleration(*t, q, qd, &mut qdd);
            model.matrices(*t, q, qd, &mut matrices);
            model.jacobians(*t, q, qd, qdd_in, &mut jacobians);
            sum += model.energy(q, qd);
            for cam in 0..model.cam_branches().len() {
                sum += model.contact_force(cam, q, qd);
            }
            for k in 0..model.switches().len() {
                sum += model.engagement(k, q, qd).transmitted();
            }
        }
    });
    assert!(sum.is_finite() && r.iter().chain(qdd.iter()).all(|x| x.is_finite()));
    counted
}

#[test]
fn the_counter_counts() {
    // Make sure the counter itself works before trusting a zero.
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(Box::new(1.0)))),
        1
    );
}

#[test]
fn evaluating_the_16bm_allocates_nothing() {
    let model = Camshaft16::new(Default::default()).expect("the example's parameters are valid");
    assert_eq!(allocations_of(&model, &Camshaft16::COORDINATE_LAYOUT), 0);
}

#[test]
fn evaluating_unilateral_contacts_and_seats_allocates_nothing() {
    let model = ValveTrain::new(Default::default()).expect("the fixture's parameters are valid");
    assert!(!model.switches().is_empty());
    assert_eq!(allocations_of(&model, &ValveTrain::COORDINATE_LAYOUT), 0);
}
