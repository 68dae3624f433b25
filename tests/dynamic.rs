//! `DynamicModel` on its own: the dense LU baseline agrees with forward substitution, and bad
//! descriptors and parameters are errors with positions or element names, as from the macro.

use nbm_runtime::nalgebra::DVector;
use nbm_runtime::{DynamicModel, LoadError};
use nbm_testkit::baseline::DenseModel;
use rand::SeedableRng;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");

#[test]
fn dense_lu_agrees_with_forward_substitution() {
    let model = DynamicModel::from_yaml(CAMSHAFT16).unwrap();
    let dense = DenseModel::from_yaml(CAMSHAFT16).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for _ in 0..20 {
        let s = nbm_testkit::random::state(&mut rng, &model.layout().coordinate_layout);
        let mut qdd = DVector::zeros(model.dof());
        model.acceleration(s.t, &s.q, &s.qd, &mut qdd);
        let by_lu = dense.acceleration(s.t, &s.q, &s.qd).expect("Mj is regular");
        assert!(
            (&qdd - &by_lu).amax() <= 1e-9 * qdd.amax(),
            "{qdd} vs {by_lu}"
        );
    }
}

#[test]
fn descriptor_errors_come_back_with_line_and_column() {
    let broken = CAMSHAFT16.replacen("- [0, 1, 1, 1,", "- [0, 1, 2, 1,", 1);
    let Err(LoadError::Source(errors)) = DynamicModel::from_yaml(&broken.replacen(
        "  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\nparams",
        "  - [0, 1, 2, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\nparams",
        1,
    )) else {
        panic!("a bending count of 2 must be refused")
    };
    let error = &errors[0];
    assert!(error.message.contains("S4"), "{error}");
    assert!(error.line > 0 && error.column > 0, "{error}");
}

#[test]
fn parameter_errors_name_the_element() {
    // A value out of its range is refused at load, at its key and by its path.
    let broken = CAMSHAFT16.replace("mass: 0.12", "mass: 0.0");
    let Err(LoadError::Source(errors)) = DynamicModel::from_yaml(&broken) else {
        panic!("a zero mass must be refused")
    };
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].line, errors[0].column), (30, 19));
    assert!(
        errors[0]
            .message
            .starts_with("`branch.additional.mass` is 0: a mass or inertia must lie from"),
        "{}",
        errors[0]
    );
    // A value in range that the model cannot use is refused when it is built, by coordinate.
    let broken = CAMSHAFT16.replace(
        "{ dwell: { angle_deg: 160 } }",
        "{ dwell: { angle_deg: 150 } }",
    );
    let Err(LoadError::Param(error)) = DynamicModel::from_yaml(&broken) else {
        panic!("a profile of 350° must be refused")
    };
    assert_eq!((error.element.as_str(), error.parameter), ("cam1", "cam"));
}

#[test]
fn a_descriptor_without_parameters_needs_them_apart() {
    let structure = "de: [[1, 1], [0, 1], [0, 0]]\n";
    assert!(matches!(
        DynamicModel::from_yaml(structure),
        Err(LoadError::Structure(_))
    ));
    let params = "motor: { inertia: 0.5, drive: { constant: 1.0 } }\nbranch:\n  shaft: { inertia: 1.0e-3, stiffness: 1.0e4 }\n  cam: { linear: { ratio: 0.001 } }\n  main: { mass: 0.2, stiffness: 1.0e6 }\n";
    let model = DynamicModel::with_params(structure, params).unwrap();
    assert_eq!(model.coordinates(), ["phi0", "phi1", "y1"]);
}
