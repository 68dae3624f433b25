//! `nbm cams`: the peaks it prints against the closed forms of docs/model.md, "Position
//! functions", and the figures it writes.

use std::f64::consts::PI;
use std::path::Path;

mod common;
use common::{nbm, scratch};

/// One branch: a cycloidal rise of 8 mm over 90°, a harmonic return over 120° (next to the
/// dwells: its acceleration jumps), phase 30°.
const ONE_CAM: &str = "
de: [[1, 1], [0, 1], [0, 0]]
params:
  motor: { inertia: 0.8, drive: { linear: { torque: 10.0, speed: 62.832, slope: 10.0 } } }
  branch:
    shaft: { inertia: 1.8e-3, stiffness: 6.0e4, zeta: 0.02 }
    cam:
      phase_deg: 30.0
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.008 } }
        - { dwell: { angle_deg: 60 } }
        - { return: { law: harmonic, angle_deg: 120 } }
        - { dwell: { angle_deg: 90 } }
    main: { mass: 0.35, stiffness: 4.0e6, zeta: 0.05, closing: { stiffness: 2.5e4, zeta: 0.02, force: 280.0 } }
";

fn model(dir: &Path) -> String {
    let path = dir.join("one_cam.yaml");
    std::fs::write(&path, ONE_CAM).unwrap();
    path.to_str().unwrap().to_string()
}

/// The number and the angle (°) of the printed line `peak |name| = V unit at A°`.
fn peak_of(text: &str, name: &str) -> (f64, f64) {
    let prefix = format!("peak |{name}| = ");
    let line = text
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix(prefix.as_str()))
        .unwrap_or_else(|| panic!("no {prefix:?} in {text}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let value = words[0].parse().unwrap();
    let angle = words[3].trim_end_matches('°').parse().unwrap();
    (value, angle)
}

#[test]
fn the_peaks_of_a_known_law_match_its_closed_form() {
    let dir = scratch("peaks");
    let output = nbm(&["cams", &model(&dir)]);
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{text}");
    assert!(text.contains("1 cam; lifts in mm, derivatives per radian of cam angle, peaks over 36000 cam angles (every 0.01°)"), "{text}");
    assert!(text.contains(
        "cam of branch 1: profile: rise cycloidal 90° of 8 mm, dwell 60°, return harmonic 120°, dwell 90°; phase 30°"
    ), "{text}");
    assert!(text.contains("lift h = 8.00000 mm"), "{text}");
    // The cycloidal rise (h = 8 mm, β = 90°) is faster than the harmonic return (β = 120°) in
    // every derivative: 2h/β at mid-rise, 2πh/β² at a quarter of it, 4π²h/β³ at its ends.
    let (h, rise) = (8.0, PI / 2.0);
    let close = |(got, _): (f64, f64), want: f64| {
        assert!((got - want).abs() < 1e-5 * want, "{got} against {want}")
    };
    close(peak_of(&text, "Π′"), 2.0 * h / rise);
    close(peak_of(&text, "Π″"), 2.0 * PI * h / (rise * rise));
    close(peak_of(&text, "Π‴"), 4.0 * PI * PI * h / rise.powi(3));
    // Where: the phase (30°) plus 45° and 22.5° into the rise.
    assert_eq!(peak_of(&text, "Π′").1, 75.0);
    assert_eq!(peak_of(&text, "Π″").1, 52.5);
    assert!(
        text.contains(
            "acceleration jumps at segment 3 (return harmonic 120°): infinite jerk there"
        ),
        "{text}"
    );
}

#[test]
fn with_plot_the_figures_are_written_as_svg_and_png() {
    let dir = scratch("plot");
    let out = dir.join("figures");
    let output = nbm(&[
        "cams",
        &model(&dir),
        "--plot",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{text}");
    for name in ["cam1.svg", "cam1.png"] {
        let path = out.join(name);
        assert!(
            text.contains(&format!("wrote {}", path.display())),
            "{text}"
        );
        assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{name}");
    }
    let svg = std::fs::read_to_string(out.join("cam1.svg")).unwrap();
    assert!(svg.contains("Position function of the cam of branch 1"));
    assert!(svg.contains("the acceleration jumps at segment 3 (infinite jerk)"));
    let png = std::fs::read(out.join("cam1.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The width, from the header: the page's 1500 px.
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1500);
}

#[test]
fn bad_arguments_are_one_line_errors() {
    let dir = scratch("errors");
    for (args, wanted) in [
        (vec!["cams", "/no/such/model.yaml"], "/no/such/model.yaml"),
        (vec!["cams", "MODEL", "--plot"], "--out"),
    ] {
        let output = nbm(&args);
        let error = String::from_utf8_lossy(&output.stderr).into_owned();
        assert_eq!(output.status.code(), Some(2), "{args:?}: {error}");
        assert_eq!(error.lines().count(), 1, "{error}");
        assert!(error.contains(wanted), "{error}");
    }
    let no_cam = dir.join("no_cam.yaml");
    let shaft_only = ONE_CAM
        .replace(
            "de: [[1, 1], [0, 1], [0, 0]]",
            "de: [[1, 1], [0, 0], [0, 0]]",
        )
        .lines()
        .take(6)
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&no_cam, shaft_only).unwrap();
    let output = nbm(&["cams", no_cam.to_str().unwrap()]);
    let error = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(2), "{error}");
    assert!(
        error.ends_with("no_cam.yaml: the model has no cam (no branch has a main mass)\n"),
        "{error}"
    );
}

#[test]
fn a_measured_lift_gives_its_fit_and_the_peaks_of_its_report() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/models/measured_lift.yaml"
    );
    let output = nbm(&["cams", path]);
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{text}");
    assert!(text.contains("180 measured lift points, fitted by least squares with a periodic quintic spline on 24 knots"), "{text}");
    assert!(text.contains("fit to the points: residual "), "{text}");
    // The same peaks as the fit's own report, found its own way.
    let folder = std::path::Path::new(path).parent();
    let model = nbm_runtime::DynamicModel::from_yaml_in(
        &std::fs::read_to_string(path).unwrap(),
        folder,
        None,
    )
    .unwrap();
    let report = model.cams()[0].fit_report().unwrap();
    for (name, peak) in [
        ("Π′", report.velocity),
        ("Π″", report.acceleration),
        ("Π‴", report.jerk),
    ] {
        let (value, _) = peak_of(&text, name);
        let want = 1e3 * peak.value;
        assert!(
            (value - want).abs() < 1e-4 * want,
            "{name}: {value} against {want}"
        );
    }
}
