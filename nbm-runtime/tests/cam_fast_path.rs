//! The fast cam path (`Cam::eval_to`) against the reference (`Cam::eval`): every derivative
//! within 1e-14 of its peak over the revolution, for every standard law in rises and returns,
//! lift tables, lift points (interpolated and smoothed), Fourier series, linear ratios and user
//! functions; at the segments' and the laws' joints, in dwells, at random angles and turns away
//! from the first revolution. And each order computes what it promises, no more.

use std::f64::consts::TAU;
use std::sync::Arc;

use nbm_runtime::position::Order;
use nbm_runtime::{Cam, Law, Lift, LiftPoints, PositionFunction, PositionLaw, Segment, Smoothing};
use rand::{Rng, SeedableRng};

const PHASE: f64 = 0.7;

/// Where the piecewise laws change formula, as fractions of their segment.
const JOINTS: [f64; 4] = [0.125, 0.375, 0.625, 0.875];

fn values(lift: Lift) -> [f64; 4] {
    [lift.value, lift.d1, lift.d2, lift.d3]
}

/// A profile rising by `law` over 70°, dwelling 30°, returning by `law` over 110° and dwelling
/// the rest, with the angles where its segments and formulas meet.
fn profile(law: Law) -> (PositionLaw, Vec<f64>) {
    let degrees = [70.0, 30.0, 110.0, 150.0].map(|d: f64| d.to_radians());
    let segments = vec![
        Segment::Rise {
            law,
            angle: degrees[0],
            lift: 0.008,
        },
        Segment::Dwell { angle: degrees[1] },
        Segment::Return {
            law,
            angle: degrees[2],
        },
        Segment::Dwell { angle: degrees[3] },
    ];
    let mut joints = vec![0.0];
    let mut start = 0.0;
    for (k, angle) in degrees.into_iter().enumerate() {
        if k % 2 == 0 {
            joints.extend(JOINTS.map(|u| start + u * angle));
        }
        start += angle;
        joints.push(start);
    }
    (PositionLaw::Profile(segments), joints)
}

fn table() -> PositionLaw {
    PositionLaw::Table(
        (0..72)
            .map(|k| {
                let angle = TAU * k as f64 / 72.0;
                0.004 * (1.0 - angle.cos()) + 0.0005 * (3.0 * angle).sin()
            })
            .collect(),
    )
}

/// Lift points at uneven angles, interpolated or smoothed, and their knots.
fn points(smoothing: Option<Smoothing>) -> (PositionLaw, Vec<f64>) {
    let angles: Vec<f64> = (0..90)
        .map(|k| {
            let even = TAU * k as f64 / 90.0;
            even + 0.02 * (5.0 * even).sin()
        })
        .collect();
    let lifts = angles
        .iter()
        .map(|&angle| 0.003 * (1.0 - angle.cos()) + 0.001 * (2.0 * angle).sin().powi(2))
        .collect();
    let knots = match smoothing {
        None => angles.clone(),
        Some(Smoothing { knots }) => (0..knots).map(|k| TAU * k as f64 / knots as f64).collect(),
    };
    let law = PositionLaw::Points(LiftPoints {
        angles,
        lifts,
        smoothing,
    });
    (law, knots)
}

fn fourier(harmonics: usize) -> PositionLaw {
    let a = (1..=harmonics).map(|k| 0.002 / (k * k) as f64).collect();
    let b = (1..=harmonics)
        .map(|k| -0.001 / (k * k * k) as f64)
        .collect();
    PositionLaw::Fourier { a0: 0.003, a, b }
}

struct Wobble;

impl PositionFunction for Wobble {
    fn eval(&self, angle: f64) -> Lift {
        let (s, c) = angle.sin_cos();
        Lift {
            value: 0.001 * s,
            d1: 0.001 * c,
            d2: -0.001 * s,
            d3: -0.001 * c,
        }
    }
}

/// Every kind of law, with the angles (of the law, before its phase) where its pieces meet.
fn laws() -> Vec<(String, PositionLaw, Vec<f64>)> {
    let mut laws: Vec<_> = Law::ALL
        .into_iter()
        .map(|law| {
            let (position, joints) = profile(law);
            (format!("profile {}", law.as_str()), position, joints)
        })
        .collect();
    let knots = (0..=72).map(|k| TAU * k as f64 / 72.0).collect();
    laws.push(("table".into(), table(), knots));
    let (interpolated, knots) = points(None);
    laws.push(("points".into(), interpolated, knots));
    let (smoothed, knots) = points(Some(Smoothing { knots: 24 }));
    laws.push(("smoothed points".into(), smoothed, knots));
    laws.push(("fourier".into(), fourier(3), vec![0.0, TAU]));
    laws.push(("fourier, 40 harmonics".into(), fourier(40), vec![0.0, TAU]));
    laws.push((
        "linear".into(),
        PositionLaw::Linear { ratio: 0.002 },
        vec![0.0],
    ));
    laws.push((
        "user".into(),
        PositionLaw::User(Arc::new(Wobble)),
        vec![0.0],
    ));
    laws
}

/// The angles to compare at: each joint and its neighbours a few ulps and a little away, a
/// dense sweep, random angles within the first turns, and some far from them.
fn angles(joints: &[f64]) -> Vec<f64> {
    let mut angles = Vec::new();
    for &joint in joints {
        let mut above = joint;
        let mut below = joint;
        for _ in 0..4 {
            angles.extend([above, below]);
            above = libm::nextafter(above, f64::INFINITY);
            below = libm::nextafter(below, f64::NEG_INFINITY);
        }
        angles.extend([joint - 1e-9, joint + 1e-9, joint - 1e-6, joint + 1e-6]);
    }
    angles.extend((0..=3600).map(|k| TAU * k as f64 / 3600.0));
    let mut rng = rand::rngs::StdRng::seed_from_u64(15);
    angles.extend((0..20_000).map(|_| rng.gen_range(-2.0 * TAU..3.0 * TAU)));
    angles.extend((0..2_000).map(|_| rng.gen_range(-1e4..1e4)));
    // The law's angles on the cam shaft, a turn or two around the first revolution.
    let shifted: Vec<f64> = angles
        .iter()
        .flat_map(|&w| [w + PHASE, w + PHASE + TAU, w + PHASE - TAU])
        .collect();
    angles.iter().map(|&w| w + PHASE).chain(shifted).collect()
}

/// Per derivative, the largest |value| the reference path takes at `angles`.
fn peaks(cam: &Cam, angles: &[f64]) -> [f64; 4] {
    angles.iter().fold([0.0; 4], |mut peak, &angle| {
        for (p, v) in peak.iter_mut().zip(values(cam.eval(angle))) {
            *p = p.max(v.abs());
        }
        peak
    })
}

#[test]
fn the_fast_path_is_the_reference_path() {
    for (name, law, joints) in laws() {
        let cam = Cam::new(&law, PHASE).expect("a valid law");
        let angles = angles(&joints);
        let peak = peaks(&cam, &angles);
        let mut worst = [0.0_f64; 4];
        for &angle in &angles {
            let reference = values(cam.eval(angle));
            for (order, derivatives) in [
                (Order::Velocity, 2),
                (Order::Acceleration, 3),
                (Order::Jerk, 4),
            ] {
                let fast = values(cam.eval_to(angle, order));
                for d in 0..derivatives {
                    let error = (fast[d] - reference[d]).abs() / peak[d].max(f64::MIN_POSITIVE);
                    assert!(
                        error <= 1e-14,
                        "{name}, {order:?}, derivative {d} at {angle:e}: fast {:e}, reference {:e} \
                         (peak {:e})",
                        fast[d],
                        reference[d],
                        peak[d]
                    );
                    worst[d] = worst[d].max(error);
                }
                for (d, &value) in fast.iter().enumerate().skip(derivatives) {
                    assert!(
                        value.is_nan(),
                        "{name}, {order:?}: derivative {d} is {value}"
                    );
                }
            }
        }
        let worst = worst.map(|error| format!("{error:.1e}"));
        println!("{name}: largest differences over the peaks {worst:?}");
    }
}

#[test]
fn dwells_are_exact() {
    for law in Law::ALL {
        let (position, _) = profile(law);
        let cam = Cam::new(&position, PHASE).expect("a valid law");
        for degrees in [75.0, 90.0, 215.0, 300.0, 359.0] {
            let angle = f64::to_radians(degrees) + PHASE;
            let fast = cam.eval_to(angle, Order::Jerk);
            assert_eq!(fast, cam.eval(angle), "{} at {degrees}°", law.as_str());
            let rest = if degrees < 100.0 { 0.008 } else { 0.0 };
            assert_eq!(values(fast), [rest, 0.0, 0.0, 0.0]);
        }
    }
}

#[test]
fn bad_angles_give_nan_on_both_paths() {
    for (name, law, _) in laws() {
        let cam = Cam::new(&law, PHASE).expect("a valid law");
        for angle in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for order in [Order::Velocity, Order::Acceleration, Order::Jerk] {
                let fast = cam.eval_to(angle, order);
                let reference = cam.eval(angle);
                let user = matches!(law, PositionLaw::User(_));
                // A user function decides for itself what a non-finite angle gives.
                assert!(
                    user || (fast.value.is_nan() && reference.value.is_nan()),
                    "{name} at {angle}: fast {fast:?}, reference {reference:?}"
                );
            }
        }
    }
}
