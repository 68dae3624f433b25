//! Parameters at run time: `from_yaml` (a whole descriptor or a bare `params` mapping), serde,
//! and errors that name the element.

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::params::Problem;
use nbm_runtime::{LoadError, Model};
use nbm_testkit::models::{Camshaft16, Camshaft16Params, TableA, TableAParams};
use rand::SeedableRng;

const CAMSHAFT16: &str = include_str!("../examples/models/camshaft16.yaml");

const TABLE_A_PARAMS: &str = "
motor: { inertia: 0.5, drive: { constant: 10.0 } }
branch:
  shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.02 }
  cam:
    profile:
      - { rise: { law: poly345, angle_deg: 120, lift: 0.008 } }
      - { return: { law: cycloidal, angle_deg: 120 } }
      - { dwell: { angle_deg: 120 } }
  main: { mass: 0.3, stiffness: 5.0e6, b: 40.0, closing: { stiffness: 2.0e4, force: 300 } }
branches:
  2: { cam: { phase_deg: 180 }, main: { mass: 0.25 } }
";

fn residuals_agree<const N: usize, M: Model<N>>(a: &M, b: &M) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(9);
    for _ in 0..20 {
        let s = nbm_testkit::random::state(&mut rng, &a.layout());
        let (q, qd, qdd) = s.fixed::<N>();
        let (mut ra, mut rb) = (SVector::zeros(), SVector::zeros());
        a.residual(s.t, &q, &qd, &qdd, &mut ra);
        b.residual(s.t, &q, &qd, &qdd, &mut rb);
        assert_eq!(ra, rb);
    }
}

#[test]
fn a_whole_descriptor_loads_the_same_model_as_its_compiled_defaults() {
    let loaded = Camshaft16::from_yaml(CAMSHAFT16).unwrap();
    let compiled = Camshaft16::new(Camshaft16Params::default()).unwrap();
    residuals_agree(&loaded, &compiled);
}

#[test]
fn a_bare_params_mapping_loads_and_overrides_per_branch() {
    let params = TableAParams::from_yaml(TABLE_A_PARAMS).unwrap();
    assert_eq!(params.mains[0].mass, 0.3);
    assert_eq!(params.mains[1].mass, 0.25);
    assert_eq!(params.cams[1].phase, std::f64::consts::PI);
    let model = TableA::new(params).unwrap();
    // The same parameters through serde.
    let deserialized: TableAParams = yaml_serde::from_str(TABLE_A_PARAMS).unwrap();
    residuals_agree(&model, &TableA::new(deserialized).unwrap());
}

#[test]
fn parameters_for_another_structure_are_refused() {
    let error = TableA::from_yaml(CAMSHAFT16).unwrap_err();
    let LoadError::Source(errors) = &error else {
        panic!("{error:?}")
    };
    assert!(error.to_string().contains("DE"), "{error}");
    assert!(errors.iter().all(|e| e.line > 0), "{errors:?}");
}

#[test]
fn a_missing_value_names_the_element_and_its_position() {
    let source = TABLE_A_PARAMS.replace("mass: 0.3, ", "");
    let error = TableA::from_yaml(&source).unwrap_err();
    let text = error.to_string();
    assert!(text.contains("y1") && text.contains("`mass`"), "{text}");
}

#[test]
fn a_bad_value_is_an_error_naming_the_element() {
    // Out of its range, a value is refused as it is read, at its key and by its path.
    let source = TABLE_A_PARAMS.replace("mass: 0.25", "mass: -0.25");
    let Err(LoadError::Source(errors)) = TableA::from_yaml(&source) else {
        panic!("a negative mass must be refused")
    };
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0]
            .to_string()
            .starts_with("12:41: `branches.2.main.mass` is -0.25: a mass or inertia must lie"),
        "{}",
        errors[0]
    );

    // Built in code, the records are validated by the model, naming the element.
    let mut params = TableAParams::from_yaml(TABLE_A_PARAMS).unwrap();
    params.mains[1].mass = -0.25;
    let error = TableA::new(params).unwrap_err();
    assert_eq!((error.element.as_str(), error.parameter), ("y2", "mass"));
    assert_eq!(error.problem, Problem::NotPositive(-0.25));

    let mut params = TableAParams::from_yaml(TABLE_A_PARAMS).unwrap();
    params.stations[1].stiffness = f64::NAN;
    let error = TableA::new(params).unwrap_err();
    assert_eq!(
        (error.element.as_str(), error.parameter),
        ("phi2", "stiffness")
    );
    assert!(error.to_string().starts_with("phi2: stiffness"), "{error}");
}

#[test]
fn a_profile_that_does_not_close_is_an_error_naming_the_cam() {
    let source = TABLE_A_PARAMS.replace("dwell: { angle_deg: 120 }", "dwell: { angle_deg: 110 }");
    let Err(LoadError::Param(error)) = TableA::from_yaml(&source) else {
        panic!("a profile of 350° must be refused")
    };
    assert_eq!(error.element, "cam1");
    assert!(error.to_string().contains("350"), "{error}");
}
