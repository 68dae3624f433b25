//! Parameter validation (docs/model.md, "Parameters"): every bad value is an error naming the
//! element, never a panic; bending data and modal damping.

use nbm_runtime::beam::modal_damping;
use nbm_runtime::nalgebra::{DMatrix, SMatrix, SymmetricEigen};
use nbm_runtime::params::{
    bending, cam, damping_coefficient, finite, non_negative, positive, validate_drive,
};
use nbm_runtime::{
    Beam, BeamError, BendingParams, BendingStation, CamParams, Damping, Drive, Law, ParamError,
    PositionLaw, Problem, ProfileError, Segment, Shaft, Support, SupportKind,
};
use rand::{rngs::StdRng, Rng, SeedableRng};

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn positive_rejects_zero_negative_and_non_finite() {
    assert_eq!(positive(0.3, "y3", "mass"), Ok(0.3));
    let error = positive(-0.3, "y3", "mass").unwrap_err();
    assert_eq!(
        error.to_string(),
        "y3: mass must be positive and finite, got -0.3"
    );
    assert_eq!(error.problem, Problem::NotPositive(-0.3));
    for value in BAD.into_iter().chain([0.0, -0.0, -1e-300]) {
        let error = positive(value, "phi2.1", "inertia").unwrap_err();
        assert_eq!(
            (error.element.as_str(), error.parameter),
            ("phi2.1", "inertia")
        );
        assert!(error
            .to_string()
            .starts_with("phi2.1: inertia must be positive"));
    }
}

#[test]
fn non_negative_accepts_zero() {
    assert_eq!(non_negative(0.0, "y1", "closing.stiffness"), Ok(0.0));
    assert_eq!(non_negative(2.0e4, "y1", "closing.stiffness"), Ok(2.0e4));
    for value in BAD.into_iter().chain([-1e-300, -5.0]) {
        let error = non_negative(value, "z2", "stiffness").unwrap_err();
        // Compared bit for bit, since NaN ≠ NaN.
        assert!(matches!(error.problem, Problem::Negative(v) if v.to_bits() == value.to_bits()));
        assert!(error
            .to_string()
            .starts_with("z2: stiffness must be non-negative and finite, got"));
    }
}

#[test]
fn finite_accepts_any_number() {
    for value in [-300.0, 0.0, 1e300] {
        assert_eq!(finite(value, "y1", "closing.force"), Ok(value));
    }
    for value in BAD {
        let error = finite(value, "y1", "closing.force").unwrap_err();
        assert!(error
            .to_string()
            .starts_with("y1: closing.force must be finite, got"));
        assert!(matches!(error.problem, Problem::NotFinite(_)));
    }
    assert_eq!(
        finite(f64::INFINITY, "phi0", "drive")
            .unwrap_err()
            .to_string(),
        "phi0: drive must be finite, got inf"
    );
}

#[test]
fn damping_coefficient_from_zeta_or_given() {
    let (c, m) = (5.0e6, 0.3);
    let b = damping_coefficient(Damping::Zeta(0.05), c, m, "y1", "zeta").unwrap();
    assert!((b - 2.0 * 0.05 * (m * c).sqrt()).abs() < 1e-12 * b);
    assert_eq!(
        damping_coefficient(Damping::Coefficient(12.5), c, m, "y1", "b"),
        Ok(12.5)
    );
    assert_eq!(
        damping_coefficient(Damping::Zeta(0.0), 0.0, m, "y1", "zeta"),
        Ok(0.0)
    );
    for damping in [
        Damping::Zeta(-0.1),
        Damping::Zeta(f64::NAN),
        Damping::Zeta(f64::INFINITY),
        Damping::Coefficient(-1.0),
        Damping::Coefficient(f64::NAN),
    ] {
        let error = damping_coefficient(damping, c, m, "z1", "damping").unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("z1: damping must be non-negative"),
            "{error}"
        );
    }
}

#[test]
fn drive_validation_names_the_number() {
    assert!(validate_drive(&Drive::Constant(10.0), "phi0").is_ok());
    let error = validate_drive(&Drive::Constant(f64::NAN), "phi0").unwrap_err();
    assert_eq!((error.element.as_str(), error.parameter), ("phi0", "drive"));
    let linear = |torque, speed, slope| Drive::Linear {
        torque,
        speed,
        slope,
    };
    assert!(validate_drive(&linear(40.0, 62.832, 5.0), "phi0").is_ok());
    for (drive, parameter) in [
        (linear(f64::NAN, 62.8, 5.0), "drive.torque"),
        (linear(40.0, f64::INFINITY, 5.0), "drive.speed"),
        (linear(40.0, 62.8, f64::NAN), "drive.slope"),
    ] {
        let error = validate_drive(&drive, "phi0").unwrap_err();
        assert_eq!(error.parameter, parameter);
        assert!(error
            .to_string()
            .starts_with(&format!("phi0: {parameter} must be finite")));
    }
}

fn degrees(segments: &[(char, f64)]) -> PositionLaw {
    PositionLaw::Profile(
        segments
            .iter()
            .map(|&(kind, angle)| {
                let angle = angle.to_radians();
                match kind {
                    'r' => Segment::Rise {
                        law: Law::Cycloidal,
                        angle,
                        lift: 0.01,
                    },
                    'b' => Segment::Return {
                        law: Law::Cycloidal,
                        angle,
                    },
                    _ => Segment::Dwell { angle },
                }
            })
            .collect(),
    )
}

#[test]
fn cam_validation() {
    let good = CamParams {
        position: degrees(&[('r', 90.0), ('d', 90.0), ('b', 90.0), ('d', 90.0)]),
        phase: 1.0,
        lash: 0.0,
    };
    let built = cam(&good, "y1").unwrap();
    assert!((built.eval(1.0 + 90f64.to_radians()).value - 0.01).abs() < 1e-17);

    let short = CamParams {
        position: degrees(&[('r', 90.0), ('d', 80.0), ('b', 90.0), ('d', 90.0)]),
        phase: 0.0,
        lash: 0.0,
    };
    let error = cam(&short, "y1").unwrap_err();
    assert_eq!(
        error.to_string(),
        "y1: cam: the profile's angles add up to 350° instead of 360°"
    );
    assert!(matches!(
        error.problem,
        Problem::Profile(ProfileError::AnglesDoNotCloseRevolution { .. })
    ));
    let source = std::error::Error::source(&error).expect("the profile error is the source");
    assert!(source.to_string().contains("350°"));

    let phased = CamParams {
        phase: f64::NAN,
        ..good.clone()
    };
    let error = cam(&phased, "y2.1").unwrap_err();
    assert_eq!(
        (error.element.as_str(), error.parameter),
        ("y2.1", "cam.phase")
    );

    let table = CamParams {
        position: PositionLaw::Table(vec![0.0, 1.0]),
        phase: 0.0,
        lash: 0.0,
    };
    assert_eq!(
        cam(&table, "y4").unwrap_err().problem,
        Problem::Profile(ProfileError::TableTooShort { len: 2 })
    );
}

fn stations<const B: usize>(positions: [f64; B]) -> [BendingStation; B] {
    positions.map(|at| BendingStation { mass: 1.0, at })
}

fn flexibility<const B: usize>(rows: [[f64; B]; B]) -> Shaft {
    Shaft::Flexibility(DMatrix::from_fn(B, B, |i, j| rows[i][j]))
}

#[test]
fn bending_rejects_bad_flexibility() {
    let params = |shaft| BendingParams {
        zeta: 0.02,
        stations: stations([0.5, 1.0, 1.2]),
        shaft,
    };
    let names = ["w1", "w2", "w3"];

    let asymmetric = flexibility([[2.0, 0.5, 0.1], [0.5, 2.0, 0.3], [0.1, 0.31, 2.0]]);
    let error = bending(&params(asymmetric), names).unwrap_err();
    assert_eq!(error.to_string(), "w2: flexibility is not symmetric");

    let indefinite = flexibility([[1.0, 0.0, 0.0], [0.0, 1.0, 2.0], [0.0, 2.0, 1.0]]);
    let error = bending(&params(indefinite), names).unwrap_err();
    assert_eq!(error.problem, Problem::NotPositiveDefinite);
    assert_eq!(
        error.to_string(),
        "w3: flexibility is not positive definite"
    );

    let singular = flexibility([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let error = bending(&params(singular), names).unwrap_err();
    assert_eq!(
        (error.element.as_str(), error.problem),
        ("w2", Problem::NotPositiveDefinite)
    );

    let negative = flexibility([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(bending(&params(negative), names).unwrap_err().element, "w1");

    let wrong = Shaft::Flexibility(DMatrix::identity(2, 2));
    let error = bending(&params(wrong), names).unwrap_err();
    assert_eq!(
        error.problem,
        Problem::WrongSize {
            expected: 3,
            found: 2
        }
    );
    assert_eq!(error.parameter, "flexibility");
    let wrong = Shaft::Flexibility(DMatrix::identity(3, 4));
    assert!(matches!(
        bending(&params(wrong), names).unwrap_err().problem,
        Problem::WrongSize {
            expected: 3,
            found: 4
        }
    ));

    let infinite = flexibility([[1.0, 0.0, 0.0], [0.0, f64::INFINITY, 0.0], [0.0, 0.0, 1.0]]);
    let error = bending(&params(infinite), names).unwrap_err();
    assert_eq!(error.element, "w2");
    assert!(matches!(error.problem, Problem::NotFinite(_)));

    let mut heavy = params(flexibility([
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ]));
    heavy.stations[2].mass = -1.0;
    assert_eq!(
        bending(&heavy, names).unwrap_err().to_string(),
        "w3: mass must be positive and finite, got -1"
    );
    heavy.stations[2].mass = 1.0;
    heavy.zeta = -0.01;
    let error = bending(&heavy, names).unwrap_err();
    assert_eq!((error.element.as_str(), error.parameter), ("w1", "zeta"));
}

fn simply_supported(length: f64) -> Beam {
    Beam {
        length,
        ei: 8350.0,
        supports: vec![
            Support {
                at: 0.0,
                kind: SupportKind::Pinned,
            },
            Support {
                at: length,
                kind: SupportKind::Pinned,
            },
        ],
    }
}

#[test]
fn bending_from_a_beam() {
    let beam = simply_supported(1.5);
    let params = BendingParams {
        zeta: 0.02,
        stations: [
            BendingStation { mass: 1.0, at: 0.5 },
            BendingStation { mass: 2.5, at: 1.0 },
        ],
        shaft: Shaft::Beam(beam.clone()),
    };
    let data = bending(&params, ["w1", "w2"]).unwrap();
    assert_eq!(data.masses, [1.0, 2.5]);
    let alpha = beam.flexibility(&[0.5, 1.0]).unwrap();
    let alpha = SMatrix::<f64, 2, 2>::from_fn(|i, j| alpha[(i, j)]);
    let identity = data.stiffness * alpha;
    assert!((identity - SMatrix::<f64, 2, 2>::identity()).abs().max() < 1e-12);
    assert_eq!(data.stiffness, data.stiffness.transpose());
    check_modal_damping(
        &DMatrix::from_fn(2, 2, |i, j| data.stiffness[(i, j)]),
        &data.masses,
        0.02,
        &DMatrix::from_fn(2, 2, |i, j| data.damping[(i, j)]),
    );

    let mut outside = params.clone();
    outside.stations[1].at = 1.7;
    let error = bending(&outside, ["w1", "w2"]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "w2: beam: station 2 at 1.7 m lies outside the beam"
    );

    let mut unsupported = params.clone();
    unsupported.shaft = Shaft::Beam(Beam {
        supports: vec![],
        ..beam.clone()
    });
    let error = bending(&unsupported, ["w1", "w2"]).unwrap_err();
    assert_eq!(error.problem, Problem::Beam(BeamError::Mechanism));
    assert_eq!(error.element, "w1");

    let mut on_support = params.clone();
    on_support.stations[1].at = 1.5;
    let error = bending(&on_support, ["w1", "w2"]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "w2: beam flexibility is not positive definite"
    );

    let mut nowhere = params;
    nowhere.stations[0].at = f64::NAN;
    let error = bending(&nowhere, ["w1", "w2"]).unwrap_err();
    assert_eq!((error.element.as_str(), error.parameter), ("w1", "at"));
}

/// Φᵀ B Φ = diag(2ζω) with Φ the mass-normalized modes of (K, M); and B M⁻¹ B = 4ζ²K, which
/// needs no eigenvectors at all.
fn check_modal_damping(k: &DMatrix<f64>, masses: &[f64], zeta: f64, b: &DMatrix<f64>) {
    let n = masses.len();
    let inverse_root = DMatrix::from_fn(
        n,
        n,
        |i, j| if i == j { 1.0 / masses[i].sqrt() } else { 0.0 },
    );
    let eigen = SymmetricEigen::new(&inverse_root * k * &inverse_root);
    let modes = &inverse_root * &eigen.eigenvectors;
    let mass = DMatrix::from_diagonal(&nbm_runtime::nalgebra::DVector::from_column_slice(masses));
    let unit = modes.transpose() * &mass * &modes;
    assert!((unit - DMatrix::<f64>::identity(n, n)).abs().max() < 1e-10);
    let modal = modes.transpose() * b * &modes;
    let scale = b.abs().max();
    for i in 0..n {
        for j in 0..n {
            let expected = if i == j {
                2.0 * zeta * eigen.eigenvalues[i].sqrt()
            } else {
                0.0
            };
            assert!(
                (modal[(i, j)] - expected).abs() <= 1e-10 * scale.max(expected.abs()),
                "modal damping ({i}, {j}) = {}, expected {expected}",
                modal[(i, j)]
            );
        }
    }
    assert_eq!(b, &b.transpose());
    let inverse_mass = &inverse_root * &inverse_root;
    let square = b * inverse_mass * b;
    let k_scale = k.abs().max();
    assert!((square - k * (4.0 * zeta * zeta)).abs().max() <= 1e-10 * 4.0 * zeta * zeta * k_scale);
}

#[test]
fn modal_damping_gives_every_mode_the_ratio() {
    let mut rng = StdRng::seed_from_u64(7);
    for n in [1, 2, 3, 5, 8] {
        let a = DMatrix::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0));
        let k = (&a * a.transpose() + DMatrix::<f64>::identity(n, n) * 0.1) * 1.0e5;
        let masses: Vec<f64> = (0..n).map(|_| rng.gen_range(0.2..5.0)).collect();
        for zeta in [0.0, 0.02, 0.3] {
            let b = modal_damping(&k, &masses, zeta);
            check_modal_damping(&k, &masses, zeta, &b);
        }
    }
}

#[test]
fn modal_damping_of_unusable_input_is_nan() {
    let k = DMatrix::<f64>::identity(2, 2);
    assert!(modal_damping(&k, &[1.0, 2.0, 3.0], 0.1)
        .iter()
        .all(|b| b.is_nan()));
    assert!(modal_damping(&k, &[1.0, -2.0], 0.1)
        .iter()
        .all(|b| b.is_nan()));
    let nan = DMatrix::from_element(2, 2, f64::NAN);
    assert!(modal_damping(&nan, &[1.0, 2.0], 0.1)
        .iter()
        .all(|b| b.is_nan()));
}

#[test]
fn param_error_is_an_error() {
    let error: Box<dyn std::error::Error> = Box::new(ParamError {
        element: "w2".into(),
        parameter: "flexibility",
        problem: Problem::NotSymmetric,
    });
    assert_eq!(error.to_string(), "w2: flexibility is not symmetric");
    assert!(error.source().is_none());
}
