//! Generated code allocates nothing: a counting global allocator sees no allocation while the
//! 16-BM evaluates its residual, accelerations, matrices, Jacobians, energy and contact forces.

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{Jacobians, Matrices, Model};
use nbm_testkit::alloc::{allocations_during, CountingAllocator};
use nbm_testkit::models::Camshaft16;
use rand::SeedableRng;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn evaluating_the_16bm_allocates_nothing() {
    let model = Camshaft16::new(Default::default()).expect("the example's parameters are valid");
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let states: Vec<_> = (0..50)
        .map(|_| {
            let s = nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT);
            (s.t, s.fixed::<65>())
        })
        .collect();
    let mut r = SVector::zeros();
    let mut qdd = SVector::zeros();
    let mut matrices = Box::new(Matrices::zeros());
    let mut jacobians = Box::new(Jacobians::zeros());
    let mut energy = 0.0;
    let mut contact = 0.0;
    // Make sure the counter itself works before trusting a zero.
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(Box::new(1.0)))),
        1
    );

    let counted = allocations_during(|| {
        for (t, (q, qd, qdd_in)) in &states {
            model.residual(*t, q, qd, qdd_in, &mut r);
            model.acceleration(*t, q, qd, &mut qdd);
            model.matrices(*t, q, qd, &mut matrices);
            model.jacobians(*t, q, qd, qdd_in, &mut jacobians);
            energy += model.energy(q, qd);
            for cam in 0..model.cam_branches().len() {
                contact += model.contact_force(cam, q, qd);
            }
        }
    });
    assert_eq!(counted, 0);
    assert!(
        energy.is_finite()
            && contact.is_finite()
            && r.iter().chain(qdd.iter()).all(|x| x.is_finite())
    );
}
