//! Measured lift points against docs/model.md, "Position functions": the periodic quintic
//! spline through them or fitted to them, its continuity, derivatives and report, and the
//! rules the points must follow.

use nbm_runtime::{Cam, Law, LiftPoints, PositionLaw, ProfileError, Segment, Smoothing};
use std::f64::consts::TAU;

/// Rise and return of 10 mm by `law`, 120° each, with dwells of 30° and 90°.
fn known(law: Law) -> Cam {
    let segments = vec![
        Segment::Rise {
            law,
            angle: 120f64.to_radians(),
            lift: 0.01,
        },
        Segment::Dwell {
            angle: 30f64.to_radians(),
        },
        Segment::Return {
            law,
            angle: 120f64.to_radians(),
        },
        Segment::Dwell {
            angle: 90f64.to_radians(),
        },
    ];
    Cam::new(&PositionLaw::Profile(segments), 0.0).expect("a valid profile")
}

/// Deterministic numbers in [0, 1) (SplitMix64), so that the tests see the same noise each run.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}

/// `count` angles from 0, spaced by 0.5 to 1.5 times their mean spacing.
fn nonuniform_angles(count: usize) -> Vec<f64> {
    let mut next = uniform(7);
    let gaps: Vec<f64> = (0..count).map(|_| 0.5 + next()).collect();
    let total: f64 = gaps.iter().sum();
    let mut angle = 0.0;
    gaps.iter()
        .map(|gap| {
            let this = angle;
            angle += TAU * gap / total;
            this
        })
        .collect()
}

fn points_of(law: &Cam, angles: &[f64], noise: f64, smoothing: Option<Smoothing>) -> LiftPoints {
    let mut next = uniform(11);
    LiftPoints {
        angles: angles.to_vec(),
        lifts: angles
            .iter()
            .map(|&a| law.eval(a).value + noise * (2.0 * next() - 1.0))
            .collect(),
        smoothing,
    }
}

fn cam(points: LiftPoints) -> Cam {
    Cam::new(&PositionLaw::Points(points), 0.0).expect("valid lift points")
}

fn lift(cam: &Cam, angle: f64) -> [f64; 4] {
    let lift = cam.eval(angle);
    [lift.value, lift.d1, lift.d2, lift.d3]
}

/// The largest |difference| of each of Π..Π‴ between two cams over a fine grid.
fn deviation(a: &Cam, b: &Cam) -> [f64; 4] {
    let mut worst = [0.0f64; 4];
    for k in 0..7200 {
        let angle = TAU * k as f64 / 7200.0;
        let (a, b) = (lift(a, angle), lift(b, angle));
        for d in 0..4 {
            worst[d] = worst[d].max((a[d] - b[d]).abs());
        }
    }
    worst
}

#[test]
fn interpolation_reproduces_a_known_law_from_nonuniform_points() {
    let law = known(Law::Poly4567);
    let fitted = cam(points_of(&law, &nonuniform_angles(720), 0.0, None));
    let [value, velocity, acceleration, _] = deviation(&fitted, &law);
    // Lift 10 mm, peak Π′ 0.0104 m/rad, peak Π″ 0.0359 m/rad².
    assert!(value < 1e-8, "lift off by {value:e} m");
    assert!(velocity < 1e-6, "Π′ off by {velocity:e} m/rad");
    assert!(
        acceleration < 1e-4 * 0.0359,
        "Π″ off by {acceleration:e} m/rad²"
    );
    let report = fitted.fit_report().expect("a fitted law reports");
    assert!(report.max_residual.value < 1e-15, "{report:?}");
    assert_eq!((report.points, report.knots), (720, 720));
    let peak = 7.5132 * 0.01 / 120f64.to_radians().powi(2);
    assert!(
        (report.acceleration.value / peak - 1.0).abs() < 1e-4,
        "{report:?}"
    );
}

#[test]
fn smoothing_recovers_the_peak_acceleration_of_a_noisy_law() {
    // 18,000 points at 0.01° to 0.03° apart, each off by up to ±0.5 % of the 10 mm lift; 30
    // knots, one every 12°. Measured: peak Π″ within 0.1 %, the lift within 3.3 µm.
    let law = known(Law::Poly4567);
    let points = points_of(
        &law,
        &nonuniform_angles(18000),
        0.005 * 0.01,
        Some(Smoothing { knots: 30 }),
    );
    let fitted = cam(points);
    let report = *fitted.fit_report().expect("a fitted law reports");
    let peak = 7.5132 * 0.01 / 120f64.to_radians().powi(2);
    let error = (report.acceleration.value / peak - 1.0).abs();
    assert!(
        error < 0.01,
        "peak Π″ off by {:.3} %: {report:?}",
        100.0 * error
    );
    let [value, ..] = deviation(&fitted, &law);
    assert!(value < 1e-5, "lift off by {value:e} m");
    // The residual is the noise: uniform in ±50 µm has an RMS of 50/√3 = 28.9 µm.
    assert!(
        (report.rms_residual / (0.005 * 0.01 / 3f64.sqrt()) - 1.0).abs() < 0.1,
        "{report:?}"
    );
    assert!(report.max_residual.value < 6e-5, "{report:?}");
}

#[test]
fn the_law_is_periodic_and_its_derivatives_are_those_of_its_values() {
    let law = known(Law::Cycloidal);
    for smoothing in [None, Some(Smoothing { knots: 40 })] {
        let fitted = cam(points_of(&law, &nonuniform_angles(500), 1e-5, smoothing));
        let (start, end) = (lift(&fitted, 0.0), lift(&fitted, TAU - 1e-12));
        let (before, after) = (lift(&fitted, -1e-9), lift(&fitted, 1e-9));
        for d in 0..4 {
            let scale = 1.0 + start[d].abs();
            assert!(
                (start[d] - end[d]).abs() < 1e-9 * scale,
                "{smoothing:?} {d}"
            );
            assert!(
                (before[d] - after[d]).abs() < 1e-6 * scale,
                "{smoothing:?} {d}"
            );
        }
        let delta = 1e-6;
        for k in 0..997 {
            let angle = TAU * k as f64 / 997.0;
            let (minus, plus, at) = (
                lift(&fitted, angle - delta),
                lift(&fitted, angle + delta),
                lift(&fitted, angle),
            );
            for d in 0..3 {
                let difference = (plus[d] - minus[d]) / (2.0 * delta);
                let scale = at[d + 1].abs().max(1e-3 * 10f64.powi(d as i32 + 1) * 0.01);
                assert!(
                    (difference - at[d + 1]).abs() < 1e-5 * scale,
                    "{smoothing:?}: derivative {} at {angle}: {difference} vs {}",
                    d + 1,
                    at[d + 1]
                );
            }
        }
    }
}

#[test]
fn points_that_cannot_make_a_law_are_errors_naming_the_point() {
    let law = known(Law::Cycloidal);
    let mut points = points_of(&law, &nonuniform_angles(100), 0.0, None);
    points.angles.swap(10, 11);
    assert_eq!(
        Cam::new(&PositionLaw::Points(points.clone()), 0.0)
            .unwrap_err()
            .to_string(),
        format!(
            "lift point 12: the angle {}° does not follow the previous one, {}°: angles must \
             increase",
            (points.angles[11].to_degrees() * 1e6).round() / 1e6,
            (points.angles[10].to_degrees() * 1e6).round() / 1e6,
        )
    );
    let few = points_of(&law, &[0.0, 1.0, 2.0, 3.0, 4.0], 0.0, None);
    assert_eq!(
        Cam::new(&PositionLaw::Points(few), 0.0)
            .unwrap_err()
            .to_string(),
        "lift points: 5 point(s); a lift table needs at least 6 (a periodic quintic spline has \
         at least 6 knots)"
    );
    // Every knot interval must have points under it: here 100° to 200° has none.
    let gapped: Vec<f64> = (0..360)
        .filter(|d| !(100..200).contains(d))
        .map(|d| f64::from(d).to_radians())
        .collect();
    let gapped = points_of(&law, &gapped, 0.0, Some(Smoothing { knots: 36 }));
    let error = Cam::new(&PositionLaw::Points(gapped), 0.0).unwrap_err();
    assert!(
        matches!(error, ProfileError::SplineUndetermined { knots: 36, angle } if (100f64.to_radians()..200f64.to_radians()).contains(&angle)),
        "{error:?}"
    );
    assert!(error
        .to_string()
        .starts_with("the lift points do not determine a spline on 36 knots near"));
}

#[test]
fn points_from_any_first_angle_and_up_to_the_cap_are_interpolated() {
    let law = known(Law::Cycloidal);
    // The first point at 0.5°: the interval from the last point round to it closes the
    // revolution.
    let angles: Vec<f64> = (0..360)
        .map(|d| (f64::from(d) + 0.5).to_radians())
        .collect();
    let fitted = cam(points_of(&law, &angles, 0.0, None));
    let [value, velocity, ..] = deviation(&fitted, &law);
    assert!(value < 1e-8 && velocity < 1e-5, "{value:e} {velocity:e}");
    let (start, end) = (lift(&fitted, 0.0), lift(&fitted, TAU));
    for d in 0..4 {
        assert!(
            (start[d] - end[d]).abs() <= 1e-9 * (1.0 + start[d].abs()),
            "{d}"
        );
    }
    let cap = nbm_core::limits::MAX_TABLE_POINTS;
    let angles: Vec<f64> = (0..cap).map(|k| TAU * k as f64 / cap as f64).collect();
    let report = *cam(points_of(&law, &angles, 0.0, None))
        .fit_report()
        .unwrap();
    assert_eq!(report.knots, cap);
    assert!(report.max_residual.value < 1e-15, "{report:?}");
}
