//! Cams whose law is a lift table file (`table: { file, angle, lift, smoothing }`,
//! docs/model.md, "Position functions"): read beside the descriptor by every loader with a
//! path, fitted, reported on, and every way the file can be wrong an error naming the cam's key
//! and the file's line.

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nbm_runtime::nalgebra::SVector;
use nbm_runtime::{Cam, DynamicModel, Law, Model, PositionLaw, Segment};

nbm_runtime::nbm_model! { struct MeasuredLift = "examples/models/measured_lift.yaml"; }

const MEASURED_LIFT: &str = include_str!("../examples/models/measured_lift.yaml");

/// A one-branch descriptor whose cam is `cam` (a flow mapping).
fn descriptor(cam: &str) -> String {
    format!(
        "de: [[1, 1], [0, 1], [0, 0]]
params:
  motor: {{ inertia: 5.0, drive: {{ constant: 0.0 }} }}
  branch:
    shaft: {{ inertia: 1.0e-3, stiffness: 1.0e5, zeta: 0.05 }}
    cam: {cam}
    main: {{ mass: 0.3, stiffness: 1.0e7, zeta: 0.1 }}
"
    )
}

/// A fresh folder of this test's own under the system's temporary one.
fn folder(test: &str) -> PathBuf {
    let folder = std::env::temp_dir().join(format!("nbm-lift-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).expect("a temporary folder");
    folder
}

/// The model of the descriptor with `cam`, written beside the lift table `lift.csv` holding
/// `table`.
fn load(test: &str, cam: &str, table: &str) -> Result<DynamicModel, String> {
    let folder = folder(test);
    std::fs::write(folder.join("lift.csv"), table).expect("the lift table is written");
    DynamicModel::from_yaml_in(&descriptor(cam), Some(&folder), None).map_err(|e| e.to_string())
}

fn error(test: &str, cam: &str, table: &str) -> String {
    load(test, cam, table).expect_err("the lift table is wrong")
}

/// Rise and return of 10 mm by poly4567, 120° each, with dwells of 30° and 90°.
fn known() -> Cam {
    let segments = vec![
        Segment::Rise {
            law: Law::Poly4567,
            angle: 120f64.to_radians(),
            lift: 0.01,
        },
        Segment::Dwell {
            angle: 30f64.to_radians(),
        },
        Segment::Return {
            law: Law::Poly4567,
            angle: 120f64.to_radians(),
        },
        Segment::Dwell {
            angle: 90f64.to_radians(),
        },
    ];
    Cam::new(&PositionLaw::Profile(segments), 0.0).expect("a valid profile")
}

/// Deterministic numbers in [0, 1) (SplitMix64).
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

/// `count` points of the known law in degrees and millimetres (every digit), at angles from 0
/// spaced by 0.5 to 1.5 times their mean spacing, each lift off by up to `noise` (m), with a
/// header and a comment.
fn measured(count: usize, noise: f64) -> String {
    let (mut gap, mut error) = (uniform(7), uniform(11));
    let gaps: Vec<f64> = (0..count).map(|_| 0.5 + gap()).collect();
    let total: f64 = gaps.iter().sum();
    let law = known();
    let mut text = String::from("# a poly4567 rise and return\nangle (deg)\tlift (mm)\n");
    let mut angle = 0.0;
    for gap in gaps {
        let lift = law.eval(angle).value + noise * (2.0 * error() - 1.0);
        writeln!(text, "{:?}\t{:?}", angle.to_degrees(), lift * 1000.0).unwrap();
        angle += TAU * gap / total;
    }
    text
}

fn cam(model: &DynamicModel) -> &Cam {
    &model.cams()[0]
}

#[test]
fn a_noisy_measured_law_is_smoothed_to_its_peak_acceleration() {
    // 18,000 points 0.01° to 0.03° apart, each off by up to ±0.5 % of the 10 mm lift, fitted on
    // 30 knots: peak Π″ comes out within 0.1 % of the law's, the lift within 3.3 µm.
    let table = measured(18000, 0.005 * 0.01);
    let cam_spec = "{ table: { file: lift.csv, angle: deg, lift: mm, smoothing: { knots: 30 } } }";
    let model = load("noisy", cam_spec, &table).expect("the lift table loads");
    let report = *cam(&model).fit_report().expect("a fitted law reports");
    let peak = 7.5132 * 0.01 / 120f64.to_radians().powi(2);
    let error = (report.acceleration.value / peak - 1.0).abs();
    assert!(
        error < 0.01,
        "peak Π″ off by {:.3} %: {report:?}",
        100.0 * error
    );
    // |Π″| peaks at u = (5 ∓ √5)/10 of the rise and of the return (which starts at 150°).
    let peaks = [0.2764, 0.7236].map(|u| u * 120.0);
    let at = report.acceleration.angle.to_degrees();
    assert!(
        peaks
            .iter()
            .any(|p| (at - p).abs() < 1.0 || (at - 150.0 - p).abs() < 1.0),
        "{report:?}"
    );
    let law = known();
    let worst = (0..3600)
        .map(|k| TAU * k as f64 / 3600.0)
        .map(|a| (cam(&model).eval(a).value - law.eval(a).value).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "the lift is off by {worst:e} m");
    assert_eq!((report.points, report.knots), (18000, 30));
    assert!(
        report.max_residual.value < 6e-5 && report.rms_residual < 3.2e-5,
        "{report:?}"
    );
}

#[test]
fn without_noise_or_smoothing_the_law_passes_through_the_points() {
    // 720 points, 0.25° to 0.75° apart: the interpolating spline is within 1e-8 m of the law,
    // its Π′ within 1e-6 m/rad and its peak Π″ within 0.01 %.
    let model = load(
        "exact",
        "{ table: { file: lift.csv, lift: mm } }",
        &measured(720, 0.0),
    )
    .expect("the lift table loads");
    let law = known();
    for k in 0..3600 {
        let angle = TAU * k as f64 / 3600.0;
        let (fitted, exact) = (cam(&model).eval(angle), law.eval(angle));
        assert!((fitted.value - exact.value).abs() < 1e-8, "at {angle}");
        assert!((fitted.d1 - exact.d1).abs() < 1e-6, "at {angle}");
    }
    let report = cam(&model).fit_report().expect("a fitted law reports");
    let peak = 7.5132 * 0.01 / 120f64.to_radians().powi(2);
    assert!(
        (report.acceleration.value / peak - 1.0).abs() < 1e-4,
        "{report:?}"
    );
    assert!(report.max_residual.value < 1e-15, "{report:?}");
}

#[test]
fn the_same_points_in_mm_and_degrees_or_m_and_radians_give_the_same_law() {
    let mut metres = String::new();
    let mut millimetres = String::from("angle,lift\n");
    for k in 0..90 {
        let degrees = 4.0 * k as f64;
        let lift = 5.0 * (1.0 - degrees.to_radians().cos());
        writeln!(millimetres, "{degrees}, {lift}").unwrap();
        writeln!(metres, "{:?} {:?}", degrees.to_radians(), lift / 1000.0).unwrap();
    }
    let si = load("si", "{ table: { file: lift.csv, angle: rad } }", &metres).unwrap();
    let written = load(
        "mm",
        "{ table: { file: lift.csv, lift: mm } }",
        &millimetres,
    )
    .unwrap();
    for k in 0..1000 {
        let angle = TAU * k as f64 / 1000.0;
        let (a, b) = (cam(&si).eval(angle), cam(&written).eval(angle));
        for (x, y) in [(a.value, b.value), (a.d1, b.d1), (a.d2, b.d2), (a.d3, b.d3)] {
            assert!(
                (x - y).abs() <= 1e-12 * (1.0 + x.abs()),
                "{x} vs {y} at {angle}"
            );
        }
    }
}

#[test]
fn every_problem_of_a_lift_table_names_the_cam_and_the_line() {
    let cam = "{ table: { file: lift.csv, lift: mm } }";
    let at = "6:21: `branch.cam.table`: lift.csv";
    let table = |rows: &[&str]| rows.join("\n");
    let six = ["0, 0", "60, 1", "120, 2", "180, 3", "240, 2", "300, 1"];
    assert!(load("six", cam, &table(&six)).is_ok());

    let mut unparsable = six;
    unparsable[2] = "120, 2,5";
    assert_eq!(
        error("values", cam, &table(&unparsable)),
        format!("{at}:3:8: more than two values; a line holds two, the angle and the lift, separated by a comma, a tab or spaces")
    );
    unparsable[2] = "120; 2";
    assert_eq!(
        error("number", cam, &table(&unparsable)),
        format!("{at}:3:1: the angle `120;` is not a number")
    );
    unparsable[2] = "120, two";
    assert_eq!(
        error("word", cam, &table(&unparsable)),
        format!("{at}:3:6: the lift `two` is not a number")
    );
    unparsable[2] = "NaN, 2";
    assert_eq!(
        error("nan", cam, &table(&unparsable)),
        format!("{at}:3:1: the angle `NaN` is not finite")
    );
    unparsable[2] = "120 inf";
    assert_eq!(
        error("inf", cam, &table(&unparsable)),
        format!("{at}:3:5: the lift `inf` is not finite")
    );
    let mut back = six;
    back[3] = "100, 3";
    assert_eq!(
        error("back", cam, &table(&back)),
        format!(
            "{at}:4: the angle 100° does not follow the previous one, 120°: angles must increase"
        )
    );
    assert_eq!(
        error("few", cam, &table(&six[..5])),
        format!("{at}: 5 point(s); a lift table needs at least 6 (a periodic quintic spline has at least 6 knots)")
    );
    let half: Vec<String> = (0..=180).map(|d| format!("{d} 1")).collect();
    let half: Vec<&str> = half.iter().map(String::as_str).collect();
    assert!(error("half", cam, &table(&half)).starts_with(&format!(
        "{at}: the points run from 0° to 180°, so 180° of the revolution have no point"
    )),);
    let mut beyond = six.to_vec();
    beyond.push("370, 0");
    assert!(error("beyond", cam, &table(&beyond)).starts_with(&format!(
        "{at}:7: the angle 370° lies outside one revolution"
    )));
    let mut closed = six.to_vec();
    closed.push("360, 0");
    assert!(load("closed", cam, &table(&closed)).is_ok());
    closed[6] = "360, 0.5";
    assert_eq!(
        error("open", cam, &table(&closed)),
        format!("{at}:7: the point at 360° is the one at 0° again, but its lift 0.0005 m differs from that one's, 0 m: give the same lift or leave the point out")
    );
    let mut large = six;
    large[1] = "60, 2000000";
    assert_eq!(
        error("large", "{ table: { file: lift.csv } }", &table(&large)),
        format!("{at}:2: the lift 2e6 m is beyond ±1000 m (docs/model.md, \"Limits\"); if it is in millimetres, say `lift: mm`")
    );

    let keys = |test: &str, cam: &str| error(test, cam, &table(&six));
    assert_eq!(
        keys("unit", "{ table: { file: lift.csv, angle: grad } }"),
        "6:37: `branch.cam.table`: unknown angle unit `grad`; the units are deg, rad"
    );
    assert_eq!(
        keys(
            "knots",
            "{ table: { file: lift.csv, smoothing: { knots: 3 } } }"
        ),
        "6:50: `branch.cam.table`: smoothing with 3 knots: the knots are a count from 6 to 100000"
    );
    assert_eq!(
        keys("many", "{ table: { file: lift.csv, smoothing: { knots: 7 } } }"),
        "6:21: `branch.cam.table`: lift.csv: smoothing with 7 knots needs at least as many points, but there are 6"
    );
    let missing = keys("missing", "{ table: { file: absent.csv } }");
    assert!(
        missing.starts_with("6:21: `branch.cam.table`: cannot read the lift table "),
        "{missing}"
    );
    assert!(
        missing.ends_with("absent.csv: No such file or directory (os error 2)"),
        "{missing}"
    );
    let folder = folder("directory");
    std::fs::create_dir(folder.join("lift.csv")).unwrap();
    let directory = DynamicModel::from_yaml_in(&descriptor(cam), Some(&folder), None).unwrap_err();
    assert!(
        directory
            .to_string()
            .ends_with("lift.csv: it is a directory, not a regular file"),
        "{directory}"
    );
    #[cfg(unix)]
    {
        let device = keys("device", "{ table: { file: /dev/zero } }");
        assert_eq!(device, "6:21: `branch.cam.table`: cannot read the lift table /dev/zero: it is a character device, not a regular file");
    }
}

#[test]
fn a_descriptor_given_as_text_has_no_folder_for_its_lift_table() {
    let error = DynamicModel::from_yaml(&descriptor("{ table: { file: lift.csv } }")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "6:21: `branch.cam.table`: the lift table `lift.csv` is relative to the descriptor's \
         folder, but the descriptor was given as text: load it from its file (a path) instead"
    );
}

#[test]
fn the_compiled_example_is_the_model_loaded_from_its_file() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/models");
    let loaded = DynamicModel::from_yaml_in(MEASURED_LIFT, Some(&folder), None).unwrap();
    let compiled = MeasuredLift::new(MeasuredLiftParams::default()).unwrap();
    let report = cam(&loaded).fit_report().expect("a fitted law reports");
    assert_eq!(compiled.cams()[0].fit_report(), Some(report));
    assert_eq!((report.points, report.knots), (180, 24));
    // Readings to 0.01 mm, each off by up to 0.02 mm.
    assert!(
        report.max_residual.value < 3e-5 && report.rms_residual < 1.5e-5,
        "{report:?}"
    );
    let q = SVector::<f64, 3>::new(0.3, 0.31, 1e-5);
    let qd = SVector::<f64, 3>::new(62.8, 62.9, 1e-3);
    let (mut a, mut b) = (SVector::<f64, 3>::zeros(), SVector::<f64, 3>::zeros());
    compiled.acceleration(0.0, &q, &qd, &mut a);
    let mut dynamic = nbm_runtime::nalgebra::DVector::zeros(3);
    loaded.acceleration(
        0.0,
        &nbm_runtime::nalgebra::DVector::from_column_slice(q.as_slice()),
        &nbm_runtime::nalgebra::DVector::from_column_slice(qd.as_slice()),
        &mut dynamic,
    );
    b.copy_from_slice(dynamic.as_slice());
    assert!((a - b).norm() <= 1e-12 * a.norm(), "{a} vs {b}");
}

/// Cargo rebuilds a crate when a file in its dep-info changes: this test's own, which compiles
/// `MeasuredLift`, must list the lift table file beside the descriptor.
#[test]
fn the_lift_table_file_is_a_build_dependency() {
    let executable = std::env::current_exe().expect("test executable");
    let deps = executable.parent().expect("deps directory");
    let listed = std::fs::read_dir(deps)
        .expect("deps directory")
        .filter_map(Result::ok)
        .filter(|entry| {
            entry
                .file_name()
                .to_string_lossy()
                .starts_with("lift_file-")
        })
        .filter(|entry| entry.path().extension().is_some_and(|e| e == "d"))
        .filter_map(|entry| std::fs::read_to_string(entry.path()).ok())
        .any(|depinfo| {
            depinfo.contains("examples/models/measured_lift.yaml")
                && depinfo.contains("examples/models/measured_lift.csv")
        });
    assert!(
        listed,
        "no dep-info in {} lists the lift table",
        deps.display()
    );
}
