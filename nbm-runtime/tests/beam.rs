//! Beam influence coefficients against closed forms and an independent compatibility solution
//! (docs/model.md, "Bending").

use nbm_runtime::nalgebra::DMatrix;
use nbm_runtime::{Beam, BeamError, Support, SupportKind};
use rand::{rngs::StdRng, Rng, SeedableRng};

const L: f64 = 1.5;
const EI: f64 = 8350.0;

fn pinned(at: f64) -> Support {
    Support {
        at,
        kind: SupportKind::Pinned,
    }
}

fn clamped(at: f64) -> Support {
    Support {
        at,
        kind: SupportKind::Clamped,
    }
}

fn beam(supports: Vec<Support>) -> Beam {
    Beam {
        length: L,
        ei: EI,
        supports,
    }
}

/// Deflection at x under a unit force at a, with the closed form given for x ≤ a.
fn symmetric(closed_form: impl Fn(f64, f64) -> f64) -> impl Fn(f64, f64) -> f64 {
    move |x, a| {
        if x <= a {
            closed_form(x, a)
        } else {
            closed_form(a, x)
        }
    }
}

fn simply_supported(x: f64, a: f64) -> f64 {
    symmetric(|x, a| {
        let b = L - a;
        b * x * (L * L - b * b - x * x) / (6.0 * EI * L)
    })(x, a)
}

fn cantilever(x: f64, a: f64) -> f64 {
    symmetric(|x, a| x * x * (3.0 * a - x) / (6.0 * EI))(x, a)
}

fn clamped_clamped(x: f64, a: f64) -> f64 {
    symmetric(|x, a| {
        let b = L - a;
        b * b * x * x * (3.0 * a * L - (3.0 * a + b) * x) / (6.0 * EI * L * L * L)
    })(x, a)
}

/// Pinned at 0, `middle` and L: the simply supported beam plus the middle reaction R, found from
/// zero deflection at `middle` (compatibility).
fn three_supports(middle: f64) -> impl Fn(f64, f64) -> f64 {
    move |x, a| {
        let reaction = simply_supported(middle, a) / simply_supported(middle, middle);
        simply_supported(x, a) - reaction * simply_supported(x, middle)
    }
}

fn assert_matches(
    alpha: &DMatrix<f64>,
    stations: &[f64],
    expected: impl Fn(f64, f64) -> f64,
    tolerance: f64,
) {
    assert_eq!(alpha.shape(), (stations.len(), stations.len()));
    for (i, &x) in stations.iter().enumerate() {
        for (j, &a) in stations.iter().enumerate() {
            let exact = expected(x, a);
            let got = alpha[(i, j)];
            assert!(
                (got - exact).abs() <= tolerance * exact.abs(),
                "α({x}, {a}) = {got}, expected {exact}"
            );
        }
    }
}

#[test]
fn simply_supported_beam() {
    let shaft = beam(vec![pinned(0.0), pinned(L)]);
    for stations in [
        vec![0.5, 1.0],
        vec![0.75],
        vec![0.1, 0.75, 1.4],
        vec![1.4, 0.02, 0.9, 0.3, 1.1, 0.6],
    ] {
        let alpha = shaft.flexibility(&stations).unwrap();
        assert_matches(&alpha, &stations, simply_supported, 1e-12);
    }
    // Support order and listing an end twice change nothing.
    let reordered = beam(vec![pinned(L), pinned(0.0), pinned(0.0)]);
    let stations = [0.5, 1.0];
    assert_matches(
        &reordered.flexibility(&stations).unwrap(),
        &stations,
        simply_supported,
        1e-12,
    );
}

#[test]
fn cantilever_clamped_at_zero() {
    let shaft = beam(vec![clamped(0.0)]);
    for stations in [vec![L], vec![0.5, 1.0, L], vec![1.2, 0.05, 0.7]] {
        let alpha = shaft.flexibility(&stations).unwrap();
        assert_matches(&alpha, &stations, cantilever, 1e-12);
    }
    // The tip deflection L³/(3EI).
    let tip = shaft.flexibility(&[L]).unwrap()[(0, 0)];
    assert!((tip - L * L * L / (3.0 * EI)).abs() < 1e-15 * tip.abs().max(1.0));
}

#[test]
fn clamped_clamped_beam() {
    let shaft = beam(vec![clamped(0.0), clamped(L)]);
    let stations = [0.2, 0.75, 1.1, 1.45];
    let alpha = shaft.flexibility(&stations).unwrap();
    assert_matches(&alpha, &stations, clamped_clamped, 1e-12);
    let mid = alpha[(1, 1)];
    assert!((mid - L * L * L / (192.0 * EI)).abs() < 1e-12 * mid);
}

#[test]
fn three_pinned_supports_by_compatibility() {
    for middle in [0.5 * L, 0.4 * L] {
        let shaft = beam(vec![pinned(0.0), pinned(middle), pinned(L)]);
        let stations = [0.15, 0.3, 0.55, 0.8, 1.0, 1.3];
        let alpha = shaft.flexibility(&stations).unwrap();
        assert_matches(&alpha, &stations, three_supports(middle), 1e-12);
    }
}

#[test]
fn nearby_stations_stay_exact() {
    let shaft = beam(vec![pinned(0.0), pinned(L)]);
    for gap in [1e-3, 1e-6, 1e-9, 1e-11] {
        let stations = [0.5, 0.5 + gap, 1.2];
        let alpha = shaft.flexibility(&stations).unwrap();
        assert_matches(&alpha, &stations, simply_supported, 1e-12);
    }
}

#[test]
fn overhanging_end() {
    // Pinned at s and s + span, a free end c beyond: the tip deflects by c²(span + c)/(3EI) under
    // a unit tip force, and a span point under a tip force as the simply supported span under
    // the end moment c: x(span² − x²)·c/(6 EI span) upwards.
    let (s, span) = (0.3, 0.9);
    let c = L - s - span;
    let shaft = beam(vec![pinned(s), pinned(s + span)]);
    let stations = [L, s + 0.4];
    let alpha = shaft.flexibility(&stations).unwrap();
    let tip = c * c * (span + c) / (3.0 * EI);
    assert!((alpha[(0, 0)] - tip).abs() <= 1e-12 * tip);
    let x = 0.4;
    let in_span = -x * (span * span - x * x) * c / (6.0 * EI * span);
    assert!((alpha[(1, 0)] - in_span).abs() <= 1e-12 * in_span.abs());
    assert_eq!(alpha[(0, 1)], alpha[(1, 0)]);
}

#[test]
fn station_on_a_support_does_not_move() {
    let shaft = beam(vec![pinned(0.0), pinned(0.6), pinned(L)]);
    let stations = [0.3, 0.6, 1.0];
    let alpha = shaft.flexibility(&stations).unwrap();
    for k in 0..3 {
        assert_eq!(alpha[(1, k)], 0.0);
        assert_eq!(alpha[(k, 1)], 0.0);
    }
    // Coincident stations are one node: identical rows.
    let twice = beam(vec![pinned(0.0), pinned(L)])
        .flexibility(&[0.4, 0.4])
        .unwrap();
    assert_eq!(twice[(0, 0)], twice[(1, 1)]);
    assert_eq!(twice[(0, 0)], twice[(0, 1)]);
}

fn random_layout(rng: &mut StdRng) -> Beam {
    let count = rng.gen_range(1..=4);
    let mut supports: Vec<Support> = (0..count)
        .map(|_| {
            let at = rng.gen_range(0.0..=L);
            if rng.gen_bool(0.3) {
                clamped(at)
            } else {
                pinned(at)
            }
        })
        .collect();
    if supports.iter().all(|s| s.kind == SupportKind::Pinned) && supports.len() < 2 {
        supports.push(pinned(rng.gen_range(0.0..=L)));
    }
    beam(supports)
}

#[test]
fn maxwell_symmetry_and_consistency_on_random_layouts() {
    let mut rng = StdRng::seed_from_u64(0x5eed);
    for _ in 0..200 {
        let shaft = random_layout(&mut rng);
        let stations: Vec<f64> = (0..rng.gen_range(1..=7))
            .map(|_| rng.gen_range(0.0..=L))
            .collect();
        let alpha = shaft.flexibility(&stations).unwrap();
        let largest = alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        for i in 0..stations.len() {
            assert!(alpha[(i, i)] >= 0.0);
            for j in 0..stations.len() {
                assert!((alpha[(i, j)] - alpha[(j, i)]).abs() <= 1e-12 * largest);
            }
        }
        // The coefficient of two stations does not depend on which other stations are listed.
        let pair = [stations[0], *stations.last().unwrap()];
        let alone = shaft.flexibility(&pair).unwrap();
        let n = stations.len() - 1;
        for (a, b) in [(0, 0), (0, n), (n, n)] {
            let (x, y) = (
                alpha[(a, b)],
                alone[(if a == 0 { 0 } else { 1 }, if b == 0 { 0 } else { 1 })],
            );
            assert!(
                (x - y).abs() <= 1e-12 * largest,
                "{x} vs {y}: {shaft:?} {stations:?}"
            );
        }
        // Scaling: α ∝ 1/EI.
        let stiffer = Beam {
            ei: 2.0 * EI,
            ..shaft.clone()
        };
        let half = stiffer.flexibility(&stations).unwrap();
        assert!((alpha - 2.0 * half).abs().max() <= 1e-12 * largest);
    }
}

#[test]
fn mechanisms_are_errors() {
    let stations = [0.5, 1.0];
    for supports in [
        vec![],
        vec![pinned(0.0)],
        vec![pinned(0.7)],
        vec![pinned(0.3), pinned(0.3)],
    ] {
        assert_eq!(
            beam(supports.clone()).flexibility(&stations),
            Err(BeamError::Mechanism),
            "{supports:?}"
        );
    }
    // A single clamp anywhere, or two pins anywhere, carries load.
    assert!(beam(vec![clamped(0.7)]).flexibility(&stations).is_ok());
    assert!(beam(vec![pinned(0.1), pinned(0.2)])
        .flexibility(&stations)
        .is_ok());
}

#[test]
fn bad_inputs_are_errors() {
    let stations = [0.5, 1.0];
    let ok = beam(vec![pinned(0.0), pinned(L)]);
    assert_eq!(
        ok.flexibility(&[0.5, -0.1]),
        Err(BeamError::StationOutsideBeam { index: 1, at: -0.1 })
    );
    assert_eq!(
        ok.flexibility(&[L + 0.01]),
        Err(BeamError::StationOutsideBeam {
            index: 0,
            at: L + 0.01
        })
    );
    assert_eq!(ok.flexibility(&[f64::NAN]), Err(BeamError::NonFinite));
    assert_eq!(
        beam(vec![pinned(0.0), pinned(1.6)]).flexibility(&stations),
        Err(BeamError::SupportOutsideBeam { index: 1, at: 1.6 })
    );
    assert_eq!(
        beam(vec![pinned(f64::INFINITY), pinned(0.0)]).flexibility(&stations),
        Err(BeamError::NonFinite)
    );
    for length in [0.0, -1.0] {
        let shaft = Beam {
            length,
            ..ok.clone()
        };
        assert_eq!(
            shaft.flexibility(&stations),
            Err(BeamError::NonPositiveLength)
        );
    }
    let soft = Beam {
        ei: 0.0,
        ..ok.clone()
    };
    assert_eq!(
        soft.flexibility(&stations),
        Err(BeamError::NonPositiveStiffness)
    );
    let nan = Beam {
        ei: f64::NAN,
        ..ok.clone()
    };
    assert_eq!(nan.flexibility(&stations), Err(BeamError::NonFinite));
    // No stations: nothing to compute, but the layout is still checked.
    assert_eq!(ok.flexibility(&[]).unwrap().shape(), (0, 0));
    assert_eq!(beam(vec![]).flexibility(&[]), Err(BeamError::Mechanism));
}

#[test]
fn beam_error_messages() {
    assert_eq!(
        BeamError::StationOutsideBeam { index: 1, at: 1.7 }.to_string(),
        "station 2 at 1.7 m lies outside the beam"
    );
    assert!(BeamError::Mechanism
        .to_string()
        .contains("cannot carry load"));
    let error: Box<dyn std::error::Error> = Box::new(BeamError::NonPositiveLength);
    assert_eq!(error.to_string(), "the beam's length must be positive");
}
