//! Position functions against docs/model.md, "Position functions": the laws' formulas and
//! peaks, profiles, tables, Fourier series, linear ratios and user functions.

use nbm_runtime::{Cam, Law, Lift, PositionFunction, PositionLaw, ProfileError, Segment};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

const LAWS: [Law; 6] = [
    Law::Cycloidal,
    Law::Harmonic,
    Law::Poly345,
    Law::Poly4567,
    Law::ModifiedSine,
    Law::ModifiedTrapezoid,
];

/// Where the piecewise laws change formula.
const JOINTS: [f64; 4] = [0.125, 0.375, 0.625, 0.875];

fn lift_of(lift: Lift) -> [f64; 4] {
    [lift.value, lift.d1, lift.d2, lift.d3]
}

fn rad(degrees: f64) -> f64 {
    degrees.to_radians()
}

fn dwell(degrees: f64) -> Segment {
    Segment::Dwell {
        angle: rad(degrees),
    }
}

fn rise(law: Law, degrees: f64, lift: f64) -> Segment {
    Segment::Rise {
        law,
        angle: rad(degrees),
        lift,
    }
}

fn ret(law: Law, degrees: f64) -> Segment {
    Segment::Return {
        law,
        angle: rad(degrees),
    }
}

fn profile(segments: Vec<Segment>, phase: f64) -> Cam {
    Cam::new(&PositionLaw::Profile(segments), phase).expect("valid profile")
}

/// Checks each derivative of `f` against the central difference of the one below it.
fn check_derivatives(f: impl Fn(f64) -> [f64; 4], points: &[f64], delta: f64, tolerance: f64) {
    for &x in points {
        let (minus, plus, at) = (f(x - delta), f(x + delta), f(x));
        for order in 0..3 {
            let difference = (plus[order] - minus[order]) / (2.0 * delta);
            let exact = at[order + 1];
            assert!(
                (difference - exact).abs() <= tolerance * (1.0 + exact.abs()),
                "x = {x}: derivative {} is {exact}, finite difference {difference}",
                order + 1
            );
        }
    }
}

#[test]
fn every_law_rises_from_zero_to_one() {
    for law in LAWS {
        let [s0, ..] = law.eval(0.0);
        let [s1, ..] = law.eval(1.0);
        assert!(s0.abs() <= 1e-15, "{law:?}: s(0) = {s0}");
        assert!((s1 - 1.0).abs() <= 1e-15, "{law:?}: s(1) = {s1}");
    }
}

#[test]
fn law_derivatives_match_finite_differences() {
    let points: Vec<f64> = (1..200)
        .map(|k| k as f64 / 200.0 + 0.0013)
        .filter(|u| *u < 1.0 && JOINTS.iter().all(|joint| (u - joint).abs() > 1e-3))
        .collect();
    for law in LAWS {
        check_derivatives(|u| law.eval(u), &points, 1e-5, 1e-7);
    }
}

#[test]
fn law_peaks_match_the_model_reference() {
    // (law, [(peak, tolerance) for |s'|, |s''|, |s'''|]): the digits of docs/model.md, "Position
    // functions", or exact values.
    let table: [(Law, [(f64, f64); 3]); 5] = [
        (
            Law::Cycloidal,
            [(2.0, 1e-12), (TAU, 1e-12), (TAU * TAU, 1e-9)],
        ),
        (
            Law::Poly345,
            [(1.875, 1e-12), (5.7735, 5e-5), (60.0, 1e-12)],
        ),
        (
            Law::Poly4567,
            [(2.1875, 1e-12), (7.5132, 5e-5), (52.5, 1e-9)],
        ),
        (
            Law::ModifiedSine,
            [(1.7596, 5e-5), (5.5280, 5e-5), (69.466, 5e-4)],
        ),
        (
            Law::ModifiedTrapezoid,
            [(2.0, 1e-12), (4.8881, 5e-5), (61.426, 5e-4)],
        ),
    ];
    let samples = 400_000;
    for (law, expected) in table {
        let mut peaks = [0.0_f64; 3];
        for k in 0..=samples {
            let s = law.eval(k as f64 / samples as f64);
            for (peak, value) in peaks.iter_mut().zip(&s[1..]) {
                *peak = peak.max(value.abs());
            }
        }
        for (order, (peak, (value, tolerance))) in peaks.iter().zip(expected).enumerate() {
            assert!(
                (peak - value).abs() <= tolerance,
                "{law:?}: peak |s^({})| is {peak}, docs/model.md says {value}",
                order + 1
            );
        }
    }
}

#[test]
fn harmonic_law_closed_form() {
    for k in 0..=20 {
        let u = k as f64 / 20.0;
        let s = Law::Harmonic.eval(u);
        assert!((s[0] - (1.0 - (PI * u).cos()) / 2.0).abs() < 1e-15);
        assert!((s[1] - PI / 2.0 * (PI * u).sin()).abs() < 1e-14);
    }
    assert!(!Law::Harmonic.joins_dwell_smoothly());
    for law in LAWS.into_iter().filter(|law| *law != Law::Harmonic) {
        assert!(law.joins_dwell_smoothly());
        let [_, _, start, _] = law.eval(0.0);
        let [_, _, end, _] = law.eval(1.0);
        assert!(start.abs() < 1e-12 && end.abs() < 1e-12, "{law:?}");
    }
}

#[test]
fn piecewise_laws_are_c2_at_their_joints() {
    let epsilon = 1e-9;
    for law in [Law::ModifiedSine, Law::ModifiedTrapezoid] {
        for joint in JOINTS {
            let (before, after) = (law.eval(joint - epsilon), law.eval(joint + epsilon));
            // Each level may change by at most 2ε times the next derivative's peak (< 70).
            for order in 0..3 {
                assert!(
                    (before[order] - after[order]).abs() <= 2.0 * epsilon * 80.0,
                    "{law:?} at u = {joint}: s^({order}) jumps from {} to {}",
                    before[order],
                    after[order]
                );
            }
        }
    }
}

#[test]
fn modified_sine_and_trapezoid_follow_the_reference_formulas() {
    // Spot values straight from the table of docs/model.md, "Position functions", one point per
    // piece.
    let k = 1.0 / (4.0 + PI);
    let sine = |u: f64| -> f64 {
        if u <= 0.125 {
            k * (PI * u - 0.25 * (4.0 * PI * u).sin())
        } else if u <= 0.875 {
            k * (2.0 + PI * u - 2.25 * (4.0 * PI * u / 3.0 + PI / 3.0).sin())
        } else {
            k * (4.0 + PI * u - 0.25 * (4.0 * PI * u).sin())
        }
    };
    let kt = 1.0 / (2.0 + PI);
    let trapezoid = |u: f64| -> f64 {
        if u <= 0.125 {
            kt * (2.0 * u - (4.0 * PI * u).sin() / TAU)
        } else if u <= 0.375 {
            kt * (4.0 * PI * u * u + (2.0 - PI) * u + (PI * PI - 8.0) / (16.0 * PI))
        } else if u <= 0.625 {
            kt * ((2.0 + TAU) * u + (4.0 * PI * u).sin() / TAU - PI / 2.0)
        } else if u <= 0.875 {
            kt * (-4.0 * PI * u * u + (2.0 + 7.0 * PI) * u - (33.0 * PI * PI - 8.0) / (16.0 * PI))
        } else {
            kt * (2.0 * u - (4.0 * PI * u).sin() / TAU + PI)
        }
    };
    for u in [0.05, 0.2, 0.5, 0.7, 0.95] {
        assert!((Law::ModifiedSine.eval(u)[0] - sine(u)).abs() < 1e-15);
        assert!((Law::ModifiedTrapezoid.eval(u)[0] - trapezoid(u)).abs() < 1e-15);
    }
}

fn cycloidal_profile(phase: f64) -> Cam {
    profile(
        vec![
            rise(Law::Cycloidal, 90.0, 0.01),
            dwell(90.0),
            ret(Law::Cycloidal, 90.0),
            dwell(90.0),
        ],
        phase,
    )
}

/// Asserts Π^(order) is continuous at `angle` for every order in `orders`, allowing the change
/// a bounded next derivative can make over ±ε.
fn assert_continuous(cam: &Cam, angle: f64, orders: &[usize], next_bound: [f64; 3]) {
    let epsilon = 1e-9;
    let before = lift_of(cam.eval(angle - epsilon));
    let after = lift_of(cam.eval(angle + epsilon));
    for &order in orders {
        let allowed = 2.0 * epsilon * next_bound[order] + 1e-15;
        assert!(
            (before[order] - after[order]).abs() <= allowed,
            "Π^({order}) at {}° jumps from {} to {}",
            angle.to_degrees(),
            before[order],
            after[order]
        );
    }
}

#[test]
fn cycloidal_profile_is_c2_at_every_joint() {
    let cam = cycloidal_profile(0.0);
    let beta = rad(90.0);
    let h = 0.01;
    let bounds = [
        2.0 * h / beta,
        TAU * h / (beta * beta),
        TAU * TAU * h / (beta * beta * beta),
    ];
    for joint in [0.0, 90.0, 180.0, 270.0, 360.0] {
        assert_continuous(&cam, rad(joint), &[0, 1, 2], bounds);
    }
    assert!(cam.eval(rad(90.0)).value - h == 0.0);
    assert!((cam.eval(rad(180.0)).value - h).abs() < 1e-18);
    assert!(cam.eval(rad(270.0)).value.abs() < 1e-18);
    assert!((cam.eval(rad(45.0)).value - h / 2.0).abs() < 1e-15);
    assert!((cam.eval(rad(225.0)).value - h / 2.0).abs() < 1e-15);
    assert!(cam.acceleration_jumps().is_empty());
    assert_eq!(cam.max_lift(), h);
}

#[test]
fn profile_derivatives_are_scaled_by_the_segment_angle() {
    let cam = cycloidal_profile(0.0);
    let points: Vec<f64> = (0..72).map(|k| rad(5.0 * k as f64 + 1.3)).collect();
    check_derivatives(|angle| lift_of(cam.eval(angle)), &points, 1e-6, 1e-6);
    // Mid-rise of a cycloid: Π' = 2h/β, the law's peak.
    let mid = cam.eval(rad(45.0));
    assert!((mid.d1 - 2.0 * 0.01 / rad(90.0)).abs() < 1e-15);
    // Mid-return: the same speed downwards.
    let back = cam.eval(rad(225.0));
    assert!((back.d1 + 2.0 * 0.01 / rad(90.0)).abs() < 1e-15);
}

#[test]
fn harmonic_next_to_a_dwell_jumps_in_acceleration_only() {
    let h = 0.008;
    let beta = rad(120.0);
    let cam = profile(
        vec![
            rise(Law::Harmonic, 120.0, h),
            dwell(60.0),
            ret(Law::Cycloidal, 120.0),
            dwell(60.0),
        ],
        0.0,
    );
    let harmonic_bounds = [
        PI / 2.0 * h / beta,
        PI * PI / 2.0 * h / (beta * beta),
        PI * PI * PI / 2.0 * h / (beta * beta * beta),
    ];
    for joint in [0.0, 120.0] {
        assert_continuous(&cam, rad(joint), &[0, 1], harmonic_bounds);
        let epsilon = 1e-9;
        let jump = cam.eval(rad(joint) + epsilon).d2 - cam.eval(rad(joint) - epsilon).d2;
        let expected = PI * PI / 2.0 * h / (beta * beta);
        assert!(
            (jump.abs() - expected).abs() < 1e-6 * expected,
            "jump at {joint}°: {jump}"
        );
    }
    let cycloid_bounds = [1.0, 1.0, TAU * TAU * h / (beta * beta * beta)];
    for joint in [180.0, 300.0] {
        assert_continuous(&cam, rad(joint), &[0, 1, 2], cycloid_bounds);
    }
    assert_eq!(cam.acceleration_jumps(), vec![0]);
}

#[test]
fn harmonic_rise_into_an_equal_harmonic_return_has_no_jump() {
    let cam = profile(
        vec![rise(Law::Harmonic, 180.0, 0.01), ret(Law::Harmonic, 180.0)],
        0.0,
    );
    assert!(cam.acceleration_jumps().is_empty());
    let cam = profile(
        vec![rise(Law::Harmonic, 150.0, 0.01), ret(Law::Harmonic, 210.0)],
        0.0,
    );
    assert_eq!(cam.acceleration_jumps(), vec![0, 1]);
}

#[test]
fn profiles_are_periodic() {
    let cam = profile(
        vec![
            rise(Law::ModifiedSine, 100.0, 0.012),
            dwell(30.0),
            rise(Law::Poly345, 40.0, 0.003),
            ret(Law::Poly4567, 110.0),
            dwell(80.0),
        ],
        0.0,
    );
    assert_eq!(cam.max_lift(), 0.015);
    for k in 0..100 {
        let angle = -7.0 + 0.137 * k as f64;
        let here = lift_of(cam.eval(angle));
        for turns in [1.0, -1.0, 3.0] {
            let there = lift_of(cam.eval(angle + turns * TAU));
            for (a, b) in here.iter().zip(&there) {
                assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
                    "{angle}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn phase_shifts_the_profile() {
    let phase = rad(137.0);
    let shifted = cycloidal_profile(phase);
    let plain = cycloidal_profile(0.0);
    for k in 0..50 {
        let angle = 0.2 * k as f64;
        assert_eq!(shifted.eval(angle), plain.eval(angle - phase));
    }
    assert!((shifted.eval(phase + rad(90.0)).value - 0.01).abs() < 1e-17);
}

#[test]
fn non_finite_angles_give_nan_not_panics() {
    let laws = [
        PositionLaw::Profile(vec![
            dwell(180.0),
            rise(Law::Cycloidal, 90.0, 1.0),
            ret(Law::Harmonic, 90.0),
        ]),
        PositionLaw::Table(vec![0.0, 1.0, 0.5, 0.2]),
        PositionLaw::Fourier {
            a0: 1.0,
            a: vec![0.5],
            b: vec![0.1],
        },
        PositionLaw::Linear { ratio: 2.0 },
    ];
    for law in &laws {
        let cam = Cam::new(law, 0.0).unwrap();
        for angle in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let lift = cam.eval(angle);
            assert!(lift.value.is_nan(), "{law:?} at {angle}");
        }
        // Huge but finite angles still evaluate to numbers.
        assert!(cam.eval(1e300).value.is_finite(), "{law:?}");
    }
}

#[test]
fn profile_errors() {
    let short = PositionLaw::Profile(vec![
        rise(Law::Cycloidal, 90.0, 0.01),
        dwell(80.0),
        ret(Law::Cycloidal, 90.0),
        dwell(90.0),
    ]);
    match Cam::new(&short, 0.0) {
        Err(error @ ProfileError::AnglesDoNotCloseRevolution { total }) => {
            assert!((total - rad(350.0)).abs() < 1e-12);
            assert_eq!(
                error.to_string(),
                "the profile's angles add up to 350° instead of 360°"
            );
        }
        other => panic!("{other:?}"),
    }
    let open = PositionLaw::Profile(vec![rise(Law::Cycloidal, 90.0, 0.01), dwell(270.0)]);
    assert_eq!(
        Cam::new(&open, 0.0).unwrap_err(),
        ProfileError::LiftDoesNotReturn { final_lift: 0.01 }
    );
    assert_eq!(
        Cam::new(&PositionLaw::Profile(vec![]), 0.0).unwrap_err(),
        ProfileError::Empty
    );
    let zero = PositionLaw::Profile(vec![dwell(0.0), dwell(360.0)]);
    assert_eq!(
        Cam::new(&zero, 0.0).unwrap_err(),
        ProfileError::NonPositiveAngle { segment: 0 }
    );
    let nan = PositionLaw::Profile(vec![dwell(360.0), Segment::Dwell { angle: f64::NAN }]);
    assert_eq!(
        Cam::new(&nan, 0.0).unwrap_err(),
        ProfileError::NonFiniteAngle { segment: 1 }
    );
    let bad_lift = PositionLaw::Profile(vec![
        rise(Law::Poly345, 180.0, f64::INFINITY),
        ret(Law::Poly345, 180.0),
    ]);
    assert_eq!(
        Cam::new(&bad_lift, 0.0).unwrap_err(),
        ProfileError::NonFiniteLift { segment: 0 }
    );
    // Two rises and one return do come back to 0; two rises and no return do not.
    let ok = PositionLaw::Profile(vec![
        rise(Law::Poly345, 90.0, 0.01),
        rise(Law::Poly345, 90.0, 0.01),
        ret(Law::Poly345, 180.0),
    ]);
    assert!(Cam::new(&ok, 0.0).is_ok());
    // A dwell-only profile is a zero lift.
    let flat = Cam::new(&PositionLaw::Profile(vec![dwell(360.0)]), 0.0).unwrap();
    assert_eq!(flat.eval(1.0), Lift::default());
    assert_eq!(flat.max_lift(), 0.0);
}

#[test]
fn profile_error_messages_are_english() {
    let messages = [
        (ProfileError::Empty, "the profile has no segments"),
        (
            ProfileError::NonPositiveAngle { segment: 2 },
            "segment 3: the angle must be positive",
        ),
        (
            ProfileError::TableTooShort { len: 2 },
            "a lift table needs at least 3 samples, got 2",
        ),
    ];
    for (error, message) in messages {
        assert_eq!(error.to_string(), message);
    }
    let error: Box<dyn std::error::Error> = Box::new(ProfileError::NonFiniteCoefficient);
    assert!(error.to_string().contains("not finite"));
}

fn smooth(angle: f64) -> [f64; 4] {
    // 1 + 0.5 cos φ + 0.2 sin 2φ + 0.1 cos 3φ and its derivatives.
    let (s1, c1) = angle.sin_cos();
    let (s2, c2) = (2.0 * angle).sin_cos();
    let (s3, c3) = (3.0 * angle).sin_cos();
    [
        1.0 + 0.5 * c1 + 0.2 * s2 + 0.1 * c3,
        -0.5 * s1 + 0.4 * c2 - 0.3 * s3,
        -0.5 * c1 - 0.8 * s2 - 0.9 * c3,
        0.5 * s1 - 1.6 * c2 + 2.7 * s3,
    ]
}

/// The peak of `smooth`: the best of a dense sampling, polished by ternary search.
fn peak_of_smooth() -> f64 {
    let samples = 10_000;
    let spacing = TAU / samples as f64;
    let best = (0..samples)
        .max_by(|&i, &j| smooth(i as f64 * spacing)[0].total_cmp(&smooth(j as f64 * spacing)[0]))
        .unwrap();
    let (mut low, mut high) = ((best as f64 - 1.0) * spacing, (best as f64 + 1.0) * spacing);
    for _ in 0..200 {
        let (a, b) = (low + (high - low) / 3.0, high - (high - low) / 3.0);
        if smooth(a)[0] < smooth(b)[0] {
            low = a;
        } else {
            high = b;
        }
    }
    smooth(0.5 * (low + high))[0]
}

fn table_cam(samples: &[f64]) -> Cam {
    Cam::new(&PositionLaw::Table(samples.to_vec()), 0.0).expect("valid table")
}

fn pseudo_random(count: usize) -> Vec<f64> {
    // A fixed, rough sequence: the spline must interpolate it whatever its shape.
    (0..count)
        .map(|k| ((k as f64 * 12.9898).sin() * 43758.5453).fract())
        .collect()
}

#[test]
fn table_reproduces_its_samples_and_is_periodic() {
    for samples in [
        pseudo_random(3),
        pseudo_random(4),
        pseudo_random(17),
        pseudo_random(360),
    ] {
        let n = samples.len();
        let cam = table_cam(&samples);
        for (k, sample) in samples.iter().enumerate() {
            let angle = TAU * k as f64 / n as f64;
            for turns in [0.0, 1.0, -2.0] {
                let value = cam.eval(angle + turns * TAU).value;
                assert!(
                    (value - sample).abs() <= 1e-12,
                    "n = {n}, k = {k}: {value} vs {sample}"
                );
            }
        }
        for k in 0..37 {
            let angle = 0.171 * k as f64;
            let (a, b) = (lift_of(cam.eval(angle)), lift_of(cam.eval(angle + TAU)));
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()));
            }
        }
    }
}

#[test]
fn table_spline_is_c2_with_piecewise_constant_third_derivative() {
    let samples = pseudo_random(17);
    let n = samples.len();
    let cam = table_cam(&samples);
    let h = TAU / n as f64;
    let bound = (0..n)
        .map(|k| cam.eval((k as f64 + 0.5) * h).d3.abs())
        .fold(0.0, f64::max);
    for k in 0..=n {
        let knot = k as f64 * h;
        assert_continuous(&cam, knot, &[0, 1, 2], [1e3, 1e3, bound]);
    }
    for k in 0..n {
        // Third derivative constant inside the interval.
        let inside: Vec<f64> = [0.1, 0.5, 0.9]
            .iter()
            .map(|t| cam.eval((k as f64 + t) * h).d3)
            .collect();
        assert!((inside[0] - inside[2]).abs() <= 1e-9 * (1.0 + inside[0].abs()));
        let points: Vec<f64> = [0.2, 0.5, 0.8].iter().map(|t| (k as f64 + t) * h).collect();
        check_derivatives(|angle| lift_of(cam.eval(angle)), &points, 1e-6, 1e-6);
    }
}

#[test]
fn table_spline_interpolates_a_smooth_function() {
    let n = 360;
    let samples: Vec<f64> = (0..n)
        .map(|k| smooth(TAU * k as f64 / n as f64)[0])
        .collect();
    let cam = table_cam(&samples);
    let mut worst = [0.0_f64; 3];
    for k in 0..(4 * n) {
        let angle = TAU * (k as f64 + 0.37) / (4 * n) as f64;
        let exact = smooth(angle);
        let got = lift_of(cam.eval(angle));
        for order in 0..3 {
            worst[order] = worst[order].max((got[order] - exact[order]).abs());
        }
    }
    assert!(worst[0] < 1e-8, "value error {}", worst[0]);
    assert!(worst[1] < 1e-5, "slope error {}", worst[1]);
    assert!(worst[2] < 1e-2, "curvature error {}", worst[2]);
    // The peak lies between samples; the spline's own peak is found exactly, so it is as close
    // to the function's as the interpolation is.
    let samples_peak = samples.iter().fold(0.0, |max: f64, y| max.max(*y));
    assert!(cam.max_lift() > samples_peak);
    assert!((cam.max_lift() - peak_of_smooth()).abs() < 1e-8);
}

#[test]
fn table_errors() {
    assert_eq!(
        Cam::new(&PositionLaw::Table(vec![0.0, 1.0]), 0.0).unwrap_err(),
        ProfileError::TableTooShort { len: 2 }
    );
    assert_eq!(
        Cam::new(&PositionLaw::Table(vec![0.0, f64::NAN, 1.0]), 0.0).unwrap_err(),
        ProfileError::NonFiniteSample { index: 1 }
    );
}

#[test]
fn fourier_series_and_its_derivatives() {
    let law = PositionLaw::Fourier {
        a0: 1.0,
        a: vec![0.5, 0.0, 0.1],
        b: vec![0.0, 0.2],
    };
    let cam = Cam::new(&law, 0.0).unwrap();
    for k in 0..60 {
        let angle = -4.0 + 0.21 * k as f64;
        let got = lift_of(cam.eval(angle));
        let exact = smooth(angle);
        for (g, e) in got.iter().zip(&exact) {
            assert!((g - e).abs() < 1e-13, "{angle}: {g} vs {e}");
        }
    }
    let points: Vec<f64> = (0..40).map(|k| 0.17 * k as f64 - 1.0).collect();
    check_derivatives(|angle| lift_of(cam.eval(angle)), &points, 1e-5, 1e-8);
    assert!((cam.max_lift() - peak_of_smooth()).abs() < 1e-13);

    let phased = Cam::new(&law, 0.4).unwrap();
    assert!((phased.eval(1.0).value - smooth(0.6)[0]).abs() < 1e-14);

    for bad in [
        PositionLaw::Fourier {
            a0: f64::NAN,
            a: vec![],
            b: vec![],
        },
        PositionLaw::Fourier {
            a0: 0.0,
            a: vec![1.0],
            b: vec![f64::INFINITY],
        },
        PositionLaw::Linear { ratio: f64::NAN },
    ] {
        assert_eq!(
            Cam::new(&bad, 0.0).unwrap_err(),
            ProfileError::NonFiniteCoefficient
        );
    }
}

#[test]
fn linear_ratio() {
    let cam = Cam::new(&PositionLaw::Linear { ratio: -2.5 }, 0.3).unwrap();
    for angle in [-10.0, 0.0, 0.3, 7.0, 100.0] {
        let lift = cam.eval(angle);
        assert!((lift.value - -2.5 * (angle - 0.3)).abs() < 1e-12);
        assert_eq!((lift.d1, lift.d2, lift.d3), (-2.5, 0.0, 0.0));
    }
    let points: Vec<f64> = (0..10).map(|k| k as f64).collect();
    check_derivatives(|angle| lift_of(cam.eval(angle)), &points, 1e-4, 1e-9);
    assert!((cam.max_lift() - 2.5 * TAU).abs() < 1e-14);
    assert!(cam.acceleration_jumps().is_empty());
}

struct Square;

impl PositionFunction for Square {
    fn eval(&self, angle: f64) -> Lift {
        Lift {
            value: angle * angle,
            d1: 2.0 * angle,
            d2: 2.0,
            d3: 0.0,
        }
    }
}

#[test]
fn user_functions_get_the_angle_minus_the_phase() {
    let law = PositionLaw::User(Arc::new(Square));
    assert_eq!(format!("{law:?}"), "User(..)");
    let cam = Cam::new(&law, 1.0).unwrap();
    assert_eq!(cam.eval(4.0).value, 9.0);
    assert_eq!(cam.eval(-5.0).d1, -12.0);
    let peak = (TAU - TAU / 4096.0).powi(2);
    assert!((cam.max_lift() - peak).abs() < 1e-12);
    assert!(format!("{cam:?}").contains("User(..)"));
}
