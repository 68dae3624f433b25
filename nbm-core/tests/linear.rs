//! Loading is linear in the size of the descriptor, measured by allocations (a count that does
//! not depend on the machine's load): from 1000 to 8000 branches, the allocations per branch of
//! loading, building the IR and writing the equations stay flat.

use nbm_core::ir::Ir;
use nbm_core::limits::MAX_REPORTED_ERRORS;
use nbm_core::symbolic::{render, Format};
use nbm_core::yaml::{load, ParamsState};
use nbm_testkit::alloc::{allocations_during, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// `n` branches (a station, a main mass with a closing spring and a seat, an additional mass),
/// with an override for every branch: every part of the schema grows with `n`.
fn descriptor(n: usize) -> String {
    let row = |first: &str, rest: &str| format!("  - [{first}{}]\n", format!(", {rest}").repeat(n));
    let mut src = format!("de:\n{}{}{}", row("1", "1"), row("0", "1"), row("0", "1"));
    src.push_str(
        "params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.01 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.3, stiffness: 5.0e6, zeta: 0.05,
            closing: { stiffness: 2.0e4, force: 100 }, seat: { stiffness: 1.0e7 } }
    additional: { mass: 0.1, stiffness: 1.0e7 }
    contact: unilateral
  branches:
",
    );
    for j in 1..=n {
        src.push_str(&format!(
            "    {j}: {{ main: {{ mass: 0.{} }}, cam: {{ phase_deg: {} }} }}\n",
            1 + j % 9,
            j % 360
        ));
    }
    src
}

#[test]
fn allocations_per_branch_are_flat_from_one_to_eight_thousand_branches() {
    assert_eq!(
        allocations_during(|| drop(std::hint::black_box(Box::new(1)))),
        1,
        "the counting allocator is installed"
    );
    flat(|n| {
        let src = descriptor(n);
        allocations_during(|| {
            let loaded = load(&src).expect("the descriptor loads");
            assert_eq!(loaded.layout.dof(), 1 + 3 * n);
            let ir = Ir::new(loaded.layout, &loaded.contacts);
            std::hint::black_box(render(&ir, Format::Text));
        })
    });
}

/// With a value missing in every branch, each error is located in the text by reading it again:
/// only the first ones are, or the allocations would grow with the square of the branches.
#[test]
fn allocations_per_branch_are_flat_with_an_error_in_every_branch() {
    flat(|n| {
        let src = descriptor(n).replace("main: { mass: 0.3, stiffness: 5.0e6,", "main: {");
        allocations_during(|| match load(&src).expect("the descriptor loads").params {
            ParamsState::Incomplete(missing) => assert_eq!(missing.len(), MAX_REPORTED_ERRORS + 1),
            other => panic!("{other:?}"),
        })
    });
}

/// Asserts that `allocations(n)` per branch stays within a factor 1.5 from 1000 to 8000
/// branches.
fn flat(allocations: impl Fn(usize) -> usize) {
    let per_branch: Vec<f64> = [1_000, 2_000, 4_000, 8_000]
        .into_iter()
        .map(|n| allocations(n) as f64 / n as f64)
        .collect();
    let (low, high) = per_branch
        .iter()
        .fold((f64::MAX, 0.0_f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    assert!(high <= 1.5 * low, "allocations per branch: {per_branch:?}");
}
