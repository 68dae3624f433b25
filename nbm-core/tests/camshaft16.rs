//! The paper's study case as a user loads it: the 16-branch camshaft descriptor file.

use std::f64::consts::PI;

use nbm_core::values::{Beam, Damping, Drive, Law, PositionLaw, Segment, Shaft};
use nbm_core::yaml::{load, load_params, ParamsState};

/// The 16-BM as first specified, a fixed fixture whose line numbers the tests rely on (the
/// example's own `examples/models/camshaft16.yaml` is free to evolve).
const CAMSHAFT16: &str = r#"# A 16-branch camshaft (the paper's study case shape): every branch typical, shaft bending on two
# bearings. Values are plausible for a 30 mm steel camshaft driving 16 spring-closed followers.
de:
  - [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  - [0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
params:
  motor: { inertia: 0.8, drive: { linear: { torque: 45.0, speed: 62.832, slope: 10.0 } } }
  branch:
    shaft: { inertia: 1.8e-3, stiffness: 6.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 80, lift: 0.010 } }
        - { dwell: { angle_deg: 40 } }
        - { return: { law: cycloidal, angle_deg: 80 } }
        - { dwell: { angle_deg: 160 } }
    main: { mass: 0.35, stiffness: 4.0e6, zeta: 0.05, closing: { stiffness: 2.5e4, zeta: 0.02, force: 280.0 } }
    additional: { mass: 0.12, stiffness: 8.0e6, zeta: 0.03 }
  branches:
    1: { cam: { phase_deg: 0.0 } }
    2: { cam: { phase_deg: 180.0 } }
    3: { cam: { phase_deg: 90.0 } }
    4: { cam: { phase_deg: 270.0 } }
    5: { cam: { phase_deg: 45.0 } }
    6: { cam: { phase_deg: 225.0 } }
    7: { cam: { phase_deg: 135.0 } }
    8: { cam: { phase_deg: 315.0 } }
    9: { cam: { phase_deg: 22.5 } }
    10: { cam: { phase_deg: 202.5 } }
    11: { cam: { phase_deg: 112.5 } }
    12: { cam: { phase_deg: 292.5 } }
    13: { cam: { phase_deg: 67.5 } }
    14: { cam: { phase_deg: 247.5 } }
    15: { cam: { phase_deg: 157.5 } }
    16: { cam: { phase_deg: 337.5 } }
  bending:
    zeta: 0.02
    stations: { at: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6], mass: 1.1 }
    beam: { length: 1.8, EI: 8350.0, supports: [{ at: 0.0, kind: pinned }, { at: 1.8, kind: pinned }] }
"#;

#[test]
fn camshaft16_has_65_dof_and_complete_params() {
    let loaded = load(CAMSHAFT16).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(loaded.layout.dof(), 65);
    assert_eq!(loaded.layout.branch_count(), 16);
    let ParamsState::Complete(params) = loaded.params else {
        panic!("{:?}", loaded.params);
    };
    assert_eq!(params.motor.inertia, 0.8);
    assert_eq!(
        params.motor.drive,
        Drive::Linear {
            torque: 45.0,
            speed: 62.832,
            slope: 10.0
        }
    );
    assert_eq!(params.stations.len(), 16);
    assert_eq!(params.cams.len(), 16);
    assert_eq!(params.mains.len(), 16);
    assert_eq!(params.additionals.len(), 16);
    assert!((params.cams[1].phase - PI).abs() < 1e-15);
    assert!((params.cams[15].phase - 337.5f64.to_radians()).abs() < 1e-15);
    assert_eq!(
        params.cams[0].position,
        PositionLaw::Profile(vec![
            Segment::Rise {
                law: Law::Cycloidal,
                angle: 80f64.to_radians(),
                lift: 0.010
            },
            Segment::Dwell {
                angle: 40f64.to_radians()
            },
            Segment::Return {
                law: Law::Cycloidal,
                angle: 80f64.to_radians()
            },
            Segment::Dwell {
                angle: 160f64.to_radians()
            },
        ])
    );
    let main = params.mains[7];
    assert_eq!(main.mass, 0.35);
    assert_eq!(main.damping, Damping::Zeta(0.05));
    assert_eq!(main.closing.force, 280.0);
    assert_eq!(main.closing.stiffness, 2.5e4);
    assert_eq!(params.additionals[3].mass, 0.12);

    let bending = params.bending.as_ref().unwrap();
    assert_eq!(bending.zeta, 0.02);
    assert_eq!(bending.stations.len(), 16);
    assert!(bending.stations.iter().all(|s| s.mass == 1.1));
    assert_eq!(bending.stations[15].at, 1.6);
    let Shaft::Beam(Beam {
        length,
        ei,
        supports,
    }) = &bending.shaft
    else {
        panic!("{:?}", bending.shaft);
    };
    assert_eq!((*length, *ei, supports.len()), (1.8, 8350.0, 2));

    // The same file gives the same values when read for a known layout.
    assert_eq!(load_params(CAMSHAFT16, &loaded.layout), Ok(*params));
}

#[test]
fn a_bending_station_count_that_does_not_match_is_an_error_at_the_list() {
    let src = CAMSHAFT16.replace("at: [0.1, 0.2,", "at: [0.2,");
    let errors = load(&src).unwrap_err();
    assert_eq!(errors.len(), 1);
    assert_eq!((errors[0].line, errors[0].column), (39, 17));
    assert!(errors[0]
        .message
        .contains("`stations.at` lists 15 position(s) but DE has 16 bending station(s)"));
}
