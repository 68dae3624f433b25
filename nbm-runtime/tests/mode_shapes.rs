//! The mode shapes from the Schur decomposition against inverse iteration on the state matrix
//! (an LU per mode, as the shapes were found before), and the lowest modes by shift-invert
//! against the whole decomposition.

use nbm_runtime::analysis::{
    frozen_state, lowest_modes, lowest_modes_shift_invert, mac, modes, modulus, state_matrix,
    AnalysisError, Mode, ModeKind, Modes,
};
use nbm_runtime::nalgebra::{Complex, DMatrix, DVector};
use nbm_runtime::DynamicModel;

const CAMSHAFT16: &str = include_str!("../../examples/models/camshaft16.yaml");

fn camshaft16() -> DynamicModel {
    DynamicModel::from_yaml(CAMSHAFT16).unwrap()
}

/// The modes of the 16-BM at 600 rpm frozen at `angle_deg`, and its state matrix there.
fn at(model: &DynamicModel, angle_deg: f64) -> (Modes, DMatrix<f64>) {
    let state = frozen_state(model, angle_deg.to_radians(), 62.832);
    let found = modes(model, 0.0, &state.q, &state.qd).unwrap();
    let a = state_matrix(model, 0.0, &state.q, &state.qd).unwrap();
    (found, a)
}

/// The eigenvector for `eigenvalue` by two steps of inverse iteration with a shift just off
/// it, first `n` components, largest 1.
fn inverse_iteration(
    a: &DMatrix<f64>,
    eigenvalue: Complex<f64>,
    n: usize,
) -> DVector<Complex<f64>> {
    let size = a.nrows();
    let offset = 1e-9 * modulus(&eigenvalue).max(1e-6);
    let sigma = eigenvalue + Complex::new(offset, offset);
    let shifted = DMatrix::from_fn(size, size, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                sigma
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = shifted.lu();
    let mut v = DVector::from_fn(size, |i, _| Complex::new(1.0 + i as f64 * 1e-3, 0.0));
    for _ in 0..2 {
        let next = lu.solve(&v).unwrap();
        let largest = next.iter().map(modulus).fold(0.0, f64::max);
        v = next.unscale(largest);
    }
    let q = v.rows(0, n).into_owned();
    let pivot = *q
        .iter()
        .max_by(|x, y| modulus(x).total_cmp(&modulus(y)))
        .unwrap();
    q.map(|c| c / pivot)
}

/// `‖L₁ u + λ L₂ u − λ² u‖` over its terms' size: the residual of `A (u, λu) = λ (u, λu)`, the
/// state matrix being `[0 I; L₁ L₂]`.
fn residual(a: &DMatrix<f64>, mode: &Mode) -> f64 {
    let n = mode.shape.len();
    let to_complex = |m: DMatrix<f64>| m.map(|x| Complex::new(x, 0.0));
    let (l1, l2) = (
        to_complex(a.view((n, 0), (n, n)).into_owned()),
        to_complex(a.view((n, n), (n, n)).into_owned()),
    );
    let (u, l) = (&mode.shape, mode.eigenvalue);
    let r = &l1 * u + (&l2 * u) * l - u * (l * l);
    let size = (l1.norm() + modulus(&l) * l2.norm() + modulus(&l).powi(2)) * u.norm();
    r.norm() / size
}

/// The gap from `mode`'s eigenvalue to the nearest other mode's, over its modulus.
fn gap(found: &Modes, mode: &Mode) -> f64 {
    found
        .modes
        .iter()
        .filter(|other| !std::ptr::eq(*other, mode))
        .map(|other| modulus(&(other.eigenvalue - mode.eigenvalue)))
        .fold(f64::INFINITY, f64::min)
        / modulus(&mode.eigenvalue)
}

#[test]
fn the_shapes_are_eigenvectors_and_those_of_inverse_iteration_on_the_16bm() {
    let model = camshaft16();
    let mut compared = 0;
    for angle in [0.0, 30.0, 137.0] {
        let (found, a) = at(&model, angle);
        assert_eq!(found.modes.len(), 66, "{angle}°");
        for mode in &found.modes {
            let r = residual(&a, mode);
            assert!(
                r < 1e-12,
                "{angle}°, {:.3} Hz: residual {r:e}",
                mode.frequency_hz
            );
            let largest = mode.shape.iter().map(modulus).fold(0.0, f64::max);
            assert!((largest - 1.0).abs() < 1e-15, "{largest}");
            // A repeated eigenvalue (the followers of identical branches in a dwell) has a
            // space of shapes, in which each method picks its own.
            if gap(&found, mode) < 1e-4 {
                continue;
            }
            let old = inverse_iteration(&a, mode.eigenvalue, mode.shape.len());
            let difference = (&mode.shape - &old).norm();
            // Normalized alike, the two are one vector unless two components tie for the
            // largest; then they differ by a phase only.
            assert!(
                difference < 1e-7 || mac(&mode.shape, &old) > 1.0 - 1e-12,
                "{angle}°, {:.3} Hz: {difference:e}",
                mode.frequency_hz
            );
            compared += 1;
        }
    }
    assert!(compared > 60, "{compared}");
}

/// The lowest `count` modes by shift-invert are those of the whole decomposition.
fn agree(model: &DynamicModel, angle_deg: f64, speed: f64, count: usize) {
    let state = frozen_state(model, angle_deg.to_radians(), speed);
    let whole = lowest_modes(model, 0.0, &state.q, &state.qd, count).unwrap();
    let fast = lowest_modes_shift_invert(model, 0.0, &state.q, &state.qd, count).unwrap();
    let context = format!("{angle_deg}°, {count} modes");
    assert_eq!(fast.modes.len(), whole.modes.len(), "{context}: {fast:?}");
    for (f, w) in fast.modes.iter().zip(&whole.modes) {
        assert_eq!(f.kind, w.kind, "{context}");
        // A free shaft's double zero is split by rounding, differently by each method.
        if f.kind == ModeKind::RigidBody {
            continue;
        }
        assert!(
            (f.frequency_hz - w.frequency_hz).abs() < 1e-7 * w.frequency_hz.max(1e-3),
            "{context}: {} vs {} Hz",
            f.frequency_hz,
            w.frequency_hz
        );
        assert!(
            (f.damping_ratio - w.damping_ratio).abs() < 1e-6,
            "{context}: ζ {} vs {}",
            f.damping_ratio,
            w.damping_ratio
        );
        // A shape's error grows as the inverse square of the gap to its neighbour: at 30°, the
        // 1532 Hz mode, 1.8e-4 from the next, agrees to a MAC of 1 − 1.05e-9.
        if gap(&whole, w) > 1e-4 {
            assert!(
                mac(&f.shape, &w.shape) > 1.0 - 1e-8,
                "{context}, {} Hz: MAC {}, gap {}",
                w.frequency_hz,
                mac(&f.shape, &w.shape),
                gap(&whole, w)
            );
        }
    }
}

#[test]
fn the_lowest_modes_by_shift_invert_are_those_of_the_whole_decomposition() {
    let model = camshaft16();
    for (angle, count) in [(0.0, 1), (0.0, 12), (30.0, 5), (30.0, 40), (137.0, 64)] {
        agree(&model, angle, 62.832, count);
    }
    // A free shaft: the rigid-body rotation below the vibrations.
    let chain = DynamicModel::from_yaml(
        "de: [[1, 4], [0, 0], [0, 0]]\nparams:\n  motor: { inertia: 2.0e-3, drive: { constant: 0.0 } }\n  branch:\n    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.01 }\n",
    )
    .unwrap();
    agree(&chain, 0.0, 0.0, 2);
    agree(&chain, 0.0, 0.0, 4);
}

#[test]
fn a_count_of_none_or_of_more_than_the_coordinates_is_refused() {
    let model = camshaft16();
    let state = frozen_state(&model, 0.0, 62.832);
    for count in [0, 66] {
        let error = lowest_modes_shift_invert(&model, 0.0, &state.q, &state.qd, count).unwrap_err();
        assert!(
            matches!(error, AnalysisError::InvalidOptions(_)),
            "{count}: {error}"
        );
    }
    // As many as there are coordinates: every vibration there is.
    let all = lowest_modes_shift_invert(&model, 0.0, &state.q, &state.qd, 65).unwrap();
    assert_eq!(
        all.modes.len(),
        modes(&model, 0.0, &state.q, &state.qd).unwrap().modes.len()
    );
}
