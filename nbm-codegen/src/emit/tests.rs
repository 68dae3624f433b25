//! The shapes the emitter relies on for compile time: the bending loop and the split.

use nbm_core::ir::{ContactStructure, Ir, Param};

use super::bending::{BendingLoop, BENDING_LOOP_MIN};
use super::Emitter;

/// A typical n-BM: every branch a station, a main mass, an additional mass and bending.
fn typical(n: usize, bending: bool) -> Ir {
    let row = |first: i64| {
        let mut row = vec![1; n + 1];
        row[0] = first;
        row
    };
    let mut de = vec![row(1), row(0), row(0)];
    if bending {
        de.push(row(0));
    }
    let layout = nbm_core::validate::validate(&de, None).expect("valid descriptor");
    let contacts = ContactStructure::bilateral(layout.cams.len());
    Ir::new(layout, &contacts)
}

#[test]
fn the_bending_block_of_many_stations_is_a_loop_over_the_last_coordinates() {
    let ir = typical(16, true);
    let block = BendingLoop::of(&ir, BENDING_LOOP_MIN).expect("the IR has the loop's shape");
    assert_eq!((block.first, block.count), (49, 16));
    assert!(BendingLoop::of(&typical(4, true), BENDING_LOOP_MIN).is_none());
    assert!(BendingLoop::of(&typical(16, false), BENDING_LOOP_MIN).is_none());
    // The loop form leaves no bending term to the unrolled code.
    let emitter = Emitter::new(&ir);
    let unrolled = ir.rows.iter().flat_map(|row| emitter.row_terms(row));
    assert!(!unrolled.into_iter().any(|t| matches!(
        t.param,
        Some(Param::BendingStiffness(..) | Param::BendingDamping(..))
    )));
}

#[test]
fn large_models_split_by_branch_and_small_ones_do_not() {
    assert_eq!(Emitter::new(&typical(16, true)).parts().len(), 1);
    let ir = typical(64, true);
    let emitter = Emitter::new(&ir);
    let parts = emitter.parts();
    assert_eq!(parts.len(), 4);
    // Every row in exactly one part, the motor in the first, and branch j's rows together.
    let mut coords: Vec<usize> = parts.iter().flatten().map(|row| row.coord).collect();
    coords.sort_unstable();
    assert_eq!(coords, (0..ir.dof()).collect::<Vec<_>>());
    assert!(parts[0].iter().any(|row| row.coord == 0));
    let first_of_branch_17 = [17, 65 + 16, 129 + 16, 193 + 16];
    assert!(first_of_branch_17
        .iter()
        .all(|&c| parts[1].iter().any(|row| row.coord == c)));
    let sizes: Vec<usize> = parts.iter().map(Vec::len).collect();
    assert_eq!(sizes, [65, 64, 64, 64]);
}
