//! The figures of `nbm_runtime::plot` from a short run of a 3-branch camshaft (every subsystem
//! S1–S4 in each branch): each file is an SVG with its title, axis names and legends as text and
//! one line per series; degenerate input gives an error or a valid figure, never a panic.

use std::f64::consts::TAU;
use std::path::PathBuf;

use nbm_runtime::analysis::{modes_over_revolution, track_modes};
use nbm_runtime::integrate::{Dopri5, Dopri5Options};
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::plot::{
    bifurcation_figure, branch_figure, branches_figure, cam_law_figure, frequencies_figure,
    resonance_figure, write_png, PlotError,
};
use nbm_runtime::simulate::{
    coordinates_of, rigid_rotation, Duration, Finish, Simulation, SimulationError,
    SimulationOptions,
};
use nbm_runtime::sweep::{speed_sweep, Sweep, SweepOptions, SweepRow, VariantError};
use nbm_runtime::{Cam, ContactLaw, DynamicModel, Law, PositionLaw, Segment, System};

/// Three typical branches on a shaft on three bearings, firing 120° apart.
const THREE_BRANCHES: &str = "
de:
  - [1, 1, 1, 1]
  - [0, 1, 1, 1]
  - [0, 1, 1, 1]
  - [0, 1, 1, 1]
params:
  motor: { inertia: 0.8, drive: { linear: { torque: 10.0, speed: 62.832, slope: 10.0 } } }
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
    2: { cam: { phase_deg: 120.0 } }
    3: { cam: { phase_deg: 240.0 } }
  bending:
    zeta: 0.02
    stations: { at: [0.075, 0.15, 0.3], mass: 1.1 }
    beam:
      length: 0.45
      EI: 8350.0
      supports: [{ at: 0.0, kind: pinned }, { at: 0.225, kind: pinned }, { at: 0.45, kind: pinned }]
";

const RPM_600: f64 = 600.0 * TAU / 60.0;

fn model() -> DynamicModel {
    DynamicModel::from_yaml(THREE_BRANCHES).unwrap()
}

fn dopri(model: &DynamicModel) -> Dopri5<Dyn> {
    Dopri5::new(
        model.dim(),
        Dopri5Options {
            rtol: 1e-6,
            atol: 1e-9,
            max_steps: usize::MAX,
            ..Default::default()
        },
    )
    .unwrap()
}

fn options(revolutions: f64, samples: usize) -> SimulationOptions {
    SimulationOptions {
        duration: Duration::Revolutions(revolutions),
        samples_per_revolution: samples,
        ..Default::default()
    }
}

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plot");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The file, checked to be a whole SVG document whose every text reads at print size.
fn svg(path: &PathBuf) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.trim_start().starts_with("<svg"), "{}", &text[..100]);
    assert!(text.trim_end().ends_with("</svg>"));
    assert_eq!(
        text.matches("<text").count(),
        text.matches("</text>").count()
    );
    let sizes = font_sizes(&text);
    assert_eq!(
        sizes.len(),
        text.matches("<text").count(),
        "a text without a size"
    );
    for size in sizes {
        assert!(size >= 14.0, "{}: a text of {size} px", path.display());
    }
    text
}

/// Every font size the SVG gives, as `font-size` attributes or in `style`s (px).
fn font_sizes(svg: &str) -> Vec<f64> {
    let document = roxmltree::Document::parse(svg).unwrap();
    document
        .descendants()
        .filter_map(|node| {
            let attribute = node.attribute("font-size").map(String::from);
            let style = node.attribute("style").and_then(|style| {
                style
                    .split(';')
                    .find_map(|d| d.trim().strip_prefix("font-size:").map(String::from))
            });
            attribute.or(style)
        })
        .map(|size| size.trim().trim_end_matches("px").parse::<f64>().unwrap())
        .collect()
}

/// The PNG file's width, height and its share of dark pixels.
fn png_picture(path: &PathBuf) -> (u32, u32, f64) {
    let mut decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    // The palette's colours, not their indices.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().unwrap();
    assert_eq!(
        reader.output_color_type(),
        (png::ColorType::Rgb, png::BitDepth::Eight)
    );
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).unwrap();
    let pixels = &pixels[..frame.buffer_size()];
    let dark = pixels
        .chunks_exact(3)
        .filter(|p| u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]) < 3 * 100)
        .count();
    (
        frame.width,
        frame.height,
        dark as f64 / (pixels.len() / 3) as f64,
    )
}

/// The texts of the figure, as a viewer shows them (entities decoded).
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let body = &t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()];
            body.trim()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&")
        })
        .collect()
}

fn has_text(svg: &str, wanted: &str) -> bool {
    texts(svg).iter().any(|t| t.contains(wanted))
}

/// The polylines drawn in a colour (`#RRGGBB`) at the series' stroke width.
fn lines_in(svg: &str, color: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| {
            let tag = &p[..p.find("/>").unwrap_or(p.len())];
            tag.contains(&format!("stroke=\"{color}\"")) && tag.contains("stroke-width=\"2\"")
        })
        .count()
}

/// The first colours of the palette: series 1, 2, 3 of a chart.
const BLUE: &str = "#1F77B4";
const ORANGE: &str = "#FF7F0E";
const GREEN: &str = "#2CA02C";

#[test]
fn the_branch_figure_shows_every_inertial_point_and_the_contact_force() {
    let model = model();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, dopri(&model), start, options(2.0, 180)).unwrap();
    simulation.run().unwrap();
    let path = out("branch2.svg");
    branch_figure(&simulation, 2, &path).unwrap();
    let svg = svg(&path);
    for wanted in [
        "Branch 2: dynamic perturbations and perturbed speeds over the cam angle",
        "S1 shaft torsion: dynamic perturbation",
        "S1 shaft torsion: perturbed speed",
        "S2 main mass: dynamic perturbation",
        "S3 additional mass: perturbed speed",
        "S4 shaft bending under the cam: dynamic perturbation",
        "Contact force F2 between cam and follower",
        "S2 main mass: absolute lift (cam of branch 2)",
        "S2 main mass: absolute acceleration (cam of branch 2)",
        "y2: P + y",
        "y2: P̈ + ÿ",
        "P = Π(φ): ideal lift",
        "lift (mm)",
        "acceleration (m/s²)",
        "Motor speed",
        // Axis names with units, both scales of the followers.
        "twist φs − φ0 (mrad)",
        "d(φs − φ0)/dt (rad/s)",
        "y (µm)",
        "dy/dt (mm/s)",
        "z (µm)",
        "w (µm)",
        "y/h (% of the lift)",
        "z/h (% of the lift)",
        "contact force F (N)",
        "motor speed (rpm)",
        "cam angle φ0 within the revolution (°)",
        // Legends.
        "φ2 − φ0",
        "d(φ2 − φ0)/dt",
        "y2",
        "dz2/dt",
        "w2",
        "F2",
        "F = 0: contact lost below",
        // The angle axis over the revolution, the subtitle.
        "330",
        "360",
        "revolution 2 of the run, the last complete one",
        "cam lift h = 10.0 mm",
    ] {
        assert!(
            has_text(&svg, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg)
        );
    }
    // Eight panels of one series each (4 subsystems × perturbation and speed), the absolute lift
    // and acceleration, and the contact force: eleven series in the first colour, each a line
    // and its legend swatch; the motor speed in grey.
    assert_eq!(lines_in(&svg, BLUE), 2 * 11, "{}", svg.len());
    assert_eq!(lines_in(&svg, "#3C3C3C"), 2);
}

/// The valve train of examples/models/valve_bounce.yaml: at 2700 rpm its follower jumps off the
/// cam and its valve bounces on the seat.
const VALVE_BOUNCE: &str = include_str!("../../examples/models/valve_bounce.yaml");

fn valve_bounce_figure(law: Option<ContactLaw>, name: &str) -> String {
    let model = DynamicModel::from_yaml_with_law(VALVE_BOUNCE, law).unwrap();
    let start = rigid_rotation(&model, 2700.0 * TAU / 60.0);
    let mut simulation = Simulation::new(&model, dopri(&model), start, options(2.0, 360)).unwrap();
    simulation.run().unwrap();
    let path = out(name);
    branch_figure(&simulation, 1, &path).unwrap();
    svg(&path)
}

#[test]
fn a_figure_renders_as_a_png_of_its_size_that_shows_it() {
    let model = model();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, dopri(&model), start, options(1.0, 72)).unwrap();
    simulation.run().unwrap();
    let path = out("branch1_png.svg");
    branch_figure(&simulation, 1, &path).unwrap();
    let svg = svg(&path);
    let root = roxmltree::Document::parse(&svg).unwrap();
    let size = |name: &str| -> u32 {
        root.root_element()
            .attribute(name)
            .unwrap()
            .parse()
            .unwrap()
    };
    let png = out("branch1.png");
    write_png(&svg, &png).unwrap();
    let (width, height, dark) = png_picture(&png);
    assert_eq!((width, height), (size("width"), size("height")));
    assert_eq!(width, 1500);
    // Text, axes and curves on white: a few per cent of the pixels, neither none nor most.
    assert!(dark > 0.002 && dark < 0.3, "{dark}");
}

#[test]
fn the_branch_figure_of_a_unilateral_contact_shows_its_gaps() {
    let svg = valve_bounce_figure(None, "branch_unilateral.svg");
    for wanted in [
        "Gaps of branch 1: cam to follower, valve to seat (its lift leaves the chart)",
        "gap (mm)",
        "gap cam–y1.1",
        "gap y1.2–seat",
        "y1.2 lands on its seat",
        "leaves the cam",
        "back on the cam",
    ] {
        assert!(
            has_text(&svg, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg)
        );
    }
    // In the first colour the twist, y1.1 (perturbation, speed, absolute lift and
    // acceleration), the contact force and the cam gap, each a line and its legend swatch; in
    // the second y1.2 likewise, and the seat gap in two parts, the valve's lift between them cut
    // off the chart, and its swatch.
    assert_eq!(lines_in(&svg, BLUE), 2 * 8);
    assert_eq!(lines_in(&svg, ORANGE), 2 * 4 + 2 + 1);

    // Held on its cam, the follower has no gap; the seat still has one.
    let held = valve_bounce_figure(Some(ContactLaw::Bilateral), "branch_held.svg");
    assert!(has_text(&held, "Gaps of branch 1: valve to seat"));
    assert!(!has_text(&held, "gap cam–"));
}

#[test]
fn the_branch_figure_of_a_bilateral_branch_has_no_gaps() {
    let model = model();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, dopri(&model), start, options(1.0, 90)).unwrap();
    simulation.run().unwrap();
    let path = out("branch_bilateral.svg");
    branch_figure(&simulation, 1, &path).unwrap();
    let svg = svg(&path);
    assert!(has_text(&svg, "Contact force F1 between cam and follower"));
    assert!(!has_text(&svg, "Gaps of branch"), "{:?}", texts(&svg));
    assert!(!has_text(&svg, "gap (mm)"));
}

#[test]
fn the_branches_figure_gives_each_branch_its_colour() {
    let model = model();
    let start = rigid_rotation(&model, RPM_600);
    let mut simulation = Simulation::new(&model, dopri(&model), start, options(1.0, 180)).unwrap();
    simulation.run().unwrap();
    let path = out("branches.svg");
    branches_figure(&simulation, &[1, 2, 3], &path).unwrap();
    let svg = svg(&path);
    for wanted in [
        "Branches 1, 2, 3 compared: dynamic perturbations and perturbed speeds",
        "S1 shaft torsion at the cams: dynamic perturbation",
        "S2 main mass: perturbed speed",
        "S4 shaft bending under the cams: dynamic perturbation",
        "Contact forces between cams and followers",
        "S2 main mass in proportion to the cam lift",
        "1.00 revolution from the start",
        "branch 1: y1",
        "branch 2: φ2 − φ0",
        "branch 2: d(φ2 − φ0)/dt",
        "branch 3: w3",
        "branch 3: F3",
        "branch 1: y1/h, h = 10.0 mm",
        "y/h (%)",
        "contact force F (N)",
    ] {
        assert!(
            has_text(&svg, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg)
        );
    }
    // Each branch: twist, main mass and bending (perturbation and speed), contact force and
    // normalized main mass: eight series, each a line and a legend swatch.
    for color in [BLUE, ORANGE, GREEN] {
        assert_eq!(lines_in(&svg, color), 2 * 8, "{color}");
    }
    // A branch given twice is plotted once; an unknown one is an error.
    branches_figure(&simulation, &[2, 2], out("branches_twice.svg")).unwrap();
    assert!(matches!(
        branches_figure(&simulation, &[1, 7], out("branches_unknown.svg")),
        Err(PlotError::InvalidInput(_))
    ));
    assert!(matches!(
        branches_figure(&simulation, &[], out("branches_none.svg")),
        Err(PlotError::InvalidInput(_))
    ));
}

#[test]
fn the_frequencies_figure_follows_each_mode_in_a_panel_of_its_own() {
    // One branch: two modes whose frequencies vary with the cam angle, none alike (three alike
    // branches would have near-degenerate modes, whose shapes mix from one angle to the next).
    let weak = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let data = modes_over_revolution(&weak, RPM_600, 24).unwrap();
    // Followed by shape, each mode changes little from one angle to the next.
    let tracks = track_modes(data.iter().map(|(_, m)| m), 2);
    assert_eq!(tracks.len(), 2);
    for track in &tracks {
        assert!(track.modes.iter().all(Option::is_some));
        let lowest = track.mac.iter().copied().fold(1.0, f64::min);
        assert!(lowest > 0.99, "{:?}", track.mac);
    }
    let path = out("frequencies_weak.svg");
    frequencies_figure(&data, 2, &path).unwrap();
    assert!(has_text(
        &svg(&path),
        "lowest MAC between neighbouring angles 0.99"
    ));

    let model = model();
    let data = modes_over_revolution(&model, RPM_600, 24).unwrap();
    let path = out("frequencies.svg");
    frequencies_figure(&data, 3, &path).unwrap();
    let svg = svg(&path);
    for wanted in [
        "Natural frequencies over the cam angle",
        "frequency (Hz)",
        "frozen cam angle φ0 (°)",
        "the lowest 3 of",
        "at 24 frozen cam angles, each followed by its shape",
        "lowest MAC between neighbouring angles",
        "Mode 1: ",
        "Mode 3: ",
    ] {
        assert!(
            has_text(&svg, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg)
        );
    }
    // Each panel in its mode's colour; three alike branches have near-degenerate modes, whose
    // lines break where their shapes mix (a MAC under 0.8).
    assert!(has_text(&svg, "(lines break below 0.8)"));
    for color in [BLUE, ORANGE, GREEN] {
        assert!(lines_in(&svg, color) >= 1, "{color}");
    }
    // More modes than there are: every one there is.
    frequencies_figure(&data, 1000, out("frequencies_all.svg")).unwrap();
    assert!(matches!(
        frequencies_figure(&data, 0, out("frequencies_none.svg")),
        Err(PlotError::InvalidInput(_))
    ));
    assert!(matches!(
        frequencies_figure(&[], 3, out("frequencies_empty.svg")),
        Err(PlotError::NoData(_))
    ));
    // A single cam angle: points, not lines.
    let path = out("frequencies_single.svg");
    frequencies_figure(&data[..1], 3, &path).unwrap();
    assert!(self::svg(&path).contains("<circle"));
}

#[test]
fn modes_that_cross_keep_their_colour_and_their_range() {
    use nbm_runtime::analysis::{Mode, ModeKind, Modes};
    use nbm_runtime::nalgebra::{Complex, DVector};
    let mode = |f: f64, shape: [f64; 2]| Mode {
        eigenvalue: Complex::new(-0.01 * TAU * f, TAU * f),
        kind: ModeKind::Oscillatory,
        frequency_hz: f,
        damping_ratio: 0.01,
        shape: DVector::from_iterator(2, shape.map(|x| Complex::new(x, 0.0))),
    };
    // One mode rises from 10 to 30 Hz, the other falls from 30 to 10 Hz, ranked by frequency
    // at each angle; the rising one has no frequency at one angle.
    let data: Vec<(f64, Modes)> = (0..=20)
        .map(|k| {
            let rising = if k == 7 { f64::NAN } else { 10.0 + k as f64 };
            let mut modes = vec![mode(rising, [1.0, 0.2]), mode(30.0 - k as f64, [0.2, 1.0])];
            modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
            (TAU * k as f64 / 24.0, Modes { modes })
        })
        .collect();
    let path = out("frequencies_crossing.svg");
    frequencies_figure(&data, 2, &path).unwrap();
    let svg = svg(&path);
    // Each mode over its whole range, not the lower and upper halves of both.
    for wanted in ["Mode 1: 10.0 … 30.0 Hz", "Mode 2: 10.0 … 30.0 Hz"] {
        assert!(has_text(&svg, wanted), "{wanted}: {:?}", texts(&svg));
    }
    // The missing frequency breaks the first mode's line in two; the second is whole.
    assert_eq!(lines_in(&svg, BLUE), 2);
    assert_eq!(lines_in(&svg, ORANGE), 1);
}

fn quick_sweep(rpms: &[f64]) -> Sweep {
    let model = model();
    let options = SweepOptions {
        duration: Duration::Revolutions(2.0),
        samples_per_revolution: 72,
        rtol: 1e-5,
        threads: Some(2),
        progress: false,
        poincare: None,
    };
    let at_speed = |rpm: f64| Ok(model.with_drive(model.drive().at_speed(rpm * TAU / 60.0)));
    speed_sweep(rpms, at_speed, &options).unwrap()
}

#[test]
fn the_resonance_figure_marks_separation_speeds_and_failed_variants() {
    let mut sweep = quick_sweep(&[400.0, 600.0, 800.0]);
    assert!(sweep.rows.iter().all(|r| r.result.is_ok()));
    let path = out("resonance.svg");
    resonance_figure(&sweep, &path).unwrap();
    let svg1 = svg(&path);
    for wanted in [
        "Resonance curve: peak perturbations and contact forces over the speed",
        "Peak dynamic perturbation of the followers",
        "peak |y|/h, |z|/h (% of the lift)",
        "Smallest contact force between cam and follower",
        "min contact force F (N)",
        "motor speed (rpm)",
        "F = 0: the follower leaves the cam below",
        "3 of 3 variants ran;",
        "not a steady state: 3 of 3 ran 2 revolutions from the rigid rotation, and their peaks \
         may still be the transient of the start",
        "branch 1",
        "branch 3",
    ] {
        assert!(
            has_text(&svg1, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg1)
        );
    }
    for color in [BLUE, ORANGE, GREEN] {
        assert_eq!(lines_in(&svg1, color), 2 * 2, "{color}");
    }

    // Branch 2 losing contact at 800 rpm, and a variant that failed.
    let row = sweep.rows.last_mut().unwrap();
    let result = row.result.as_mut().unwrap();
    let contact = result.summary.branches[1]
        .min_contact_force
        .as_mut()
        .unwrap();
    contact.value = -50.0;
    sweep.rows.push(SweepRow {
        rpm: 1000.0,
        value: 1000.0,
        result: Err(VariantError::Simulation(SimulationError::Diverged {
            t: 0.1,
            coordinate: String::from("y2"),
            value: 2.0,
        })),
    });
    let separation = sweep.separation_speeds()[1].1.unwrap();
    let path = out("resonance_separation.svg");
    resonance_figure(&sweep, &path).unwrap();
    let svg2 = svg(&path);
    let label = format!("branch 2 leaves the cam at ≈ {separation:.0} rpm");
    for wanted in [
        label.as_str(),
        "failed variant (1)",
        "3 of 4 variants ran",
        "1 failed",
    ] {
        assert!(
            has_text(&svg2, wanted),
            "no text {wanted:?} in {:?}",
            texts(&svg2)
        );
    }
    assert!(
        svg2.contains("1000"),
        "the failed variant's speed is on the axis"
    );
}

/// A follower held by a weak spring, which leaves its cam above about 908 rpm
/// (tests/sweep.rs checks that speed against the quasi-static one).
const WEAK_SPRING: &str = include_str!("../../examples/models/weak_spring.yaml");
const GREY: &str = "#969696";
const HELD_ON_CAM: &str = "non-physical: follower held on its cam (bilateral contact)";

/// The lines of a colour (`#RRGGBB`) at any width: a dashed line is many.
fn any_lines_in(svg: &str, color: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p[..p.find("/>").unwrap_or(p.len())].contains(&format!("stroke=\"{color}\"")))
        .count()
}

/// Two revolutions of `model` (the weak spring) at each of `rpms`, its drive moved there.
fn weak_spring_sweep(model: &DynamicModel, rpms: &[f64]) -> Sweep {
    let at_speed = |rpm: f64| Ok(model.with_drive(model.drive().at_speed(rpm * TAU / 60.0)));
    let options = SweepOptions {
        duration: Duration::Revolutions(2.0),
        samples_per_revolution: 90,
        rtol: 1e-6,
        threads: Some(2),
        progress: false,
        poincare: None,
    };
    speed_sweep(rpms, at_speed, &options).unwrap()
}

#[test]
fn the_resonance_figure_draws_results_held_on_the_cam_grey_and_dashed() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let sweep = weak_spring_sweep(&model, &[700.0, 800.0, 1000.0, 1100.0]);
    let held: Vec<bool> = sweep
        .rows
        .iter()
        .map(|r| r.result.as_ref().unwrap().held_on_cam())
        .collect();
    assert_eq!(held, [false, false, true, true]);
    let path = out("resonance_held.svg");
    resonance_figure(&sweep, &path).unwrap();
    let figure = svg(&path);
    // In both charts: the legend, and the held stretch from 800 rpm on in grey dashes.
    assert_eq!(
        texts(&figure).iter().filter(|t| *t == HELD_ON_CAM).count(),
        2
    );
    assert!(any_lines_in(&figure, GREY) >= 2, "{figure}");
    assert!(has_text(
        &figure,
        "grey dashed: held on the cam past the loss of contact"
    ));

    // Below the separation nothing is held, and nothing is grey.
    let below = weak_spring_sweep(&model, &[700.0, 800.0]);
    assert!(below
        .rows
        .iter()
        .all(|r| !r.result.as_ref().unwrap().lost_contact()));
    let path = out("resonance_kept.svg");
    resonance_figure(&below, &path).unwrap();
    let figure = svg(&path);
    assert!(!has_text(&figure, HELD_ON_CAM));
    assert_eq!(any_lines_in(&figure, GREY), 0);
    // The branch's line and its legend's swatch in each chart.
    assert_eq!(lines_in(&figure, BLUE), 2 * 2);
}

#[test]
fn the_resonance_figure_says_whether_its_variants_reached_a_steady_state() {
    let model = DynamicModel::from_yaml(WEAK_SPRING).unwrap();
    let at_speed = |rpm: f64| Ok(model.with_drive(model.drive().at_speed(rpm * TAU / 60.0)));
    let options = SweepOptions {
        duration: Duration::steady_state(),
        samples_per_revolution: 90,
        rtol: 1e-6,
        threads: Some(2),
        progress: false,
        poincare: None,
    };
    let mut sweep: Sweep = speed_sweep(&[700.0, 750.0], at_speed, &options).unwrap();
    let path = out("resonance_steady.svg");
    resonance_figure(&sweep, &path).unwrap();
    let figure = svg(&path);
    assert!(
        has_text(&figure, "2 of 2 variants ran, each to its steady state"),
        "{:?}",
        texts(&figure)
    );
    assert!(!has_text(&figure, "not a steady state"));
    // One that ran out of revolutions first.
    sweep.rows[1].result.as_mut().unwrap().finish = Finish::NotSteady {
        revolutions: 40,
        deviation: 0.1,
        coordinate: 1,
    };
    resonance_figure(&sweep, &path).unwrap();
    assert!(has_text(
        &svg(&path),
        "1 of 2 reached no steady state in 40 revolutions"
    ));
}

#[test]
fn with_unilateral_contact_the_results_past_separation_are_real_and_drawn_so() {
    let model =
        DynamicModel::from_yaml_with_law(WEAK_SPRING, Some(ContactLaw::Unilateral)).unwrap();
    let sweep = weak_spring_sweep(&model, &[700.0, 800.0, 1000.0, 1100.0]);
    let results: Vec<_> = sweep
        .rows
        .iter()
        .map(|r| r.result.as_ref().unwrap())
        .collect();
    let lost: Vec<bool> = results.iter().map(|r| r.lost_contact()).collect();
    assert_eq!(lost, [false, false, true, true]);
    assert!(results.iter().all(|r| !r.held_on_cam()));
    // The follower flies: its contact force never pulls.
    for r in &results {
        let force = r.summary.branches[0].min_contact_force.unwrap().value;
        assert!(force >= 0.0, "{force}");
    }
    let separation = sweep.separation_speeds();
    assert_eq!(separation, [(1, Some(1000.0))]);
    let path = out("resonance_unilateral.svg");
    resonance_figure(&sweep, &path).unwrap();
    let figure = svg(&path);
    assert!(!has_text(&figure, HELD_ON_CAM));
    assert_eq!(any_lines_in(&figure, GREY), 0);
    // Drawn as any real result, and the separation still marked.
    assert!(
        has_text(&figure, "branch 1 leaves the cam at ≈ 1000 rpm"),
        "{:?}",
        texts(&figure)
    );
}

#[test]
fn degenerate_input_gives_an_error_or_a_valid_figure() {
    let model = model();
    let start = rigid_rotation(&model, RPM_600);
    // Before the run: a single sample.
    let simulation = Simulation::new(&model, dopri(&model), start, options(1.0, 36)).unwrap();
    assert_eq!(simulation.samples().len(), 1);
    let path = out("branch_single.svg");
    branch_figure(&simulation, 1, &path).unwrap();
    let single = svg(&path);
    assert!(single.contains("<circle"));
    branches_figure(&simulation, &[1, 3], out("branches_single.svg")).unwrap();
    assert!(matches!(
        branch_figure(&simulation, 0, out("branch0.svg")),
        Err(PlotError::InvalidInput(_))
    ));
    assert!(matches!(
        branch_figure(&simulation, 4, out("branch4.svg")),
        Err(PlotError::InvalidInput(_))
    ));
    // A file that cannot be written.
    let nowhere = out("no such directory").join("branch.svg");
    match branch_figure(&simulation, 1, &nowhere) {
        Err(PlotError::Drawing(why)) => assert!(!why.is_empty()),
        other => panic!("{other:?}"),
    }

    // Sweeps: empty, all failed, NaN values.
    let empty: Sweep = Sweep {
        parameter: String::from("rpm"),
        rows: Vec::new(),
    };
    assert!(matches!(
        resonance_figure(&empty, out("resonance_empty.svg")),
        Err(PlotError::NoData(_))
    ));
    let y1 = &coordinates_of(&model)[4];
    assert_eq!(y1.name, "y1");
    assert!(matches!(
        bifurcation_figure(&empty, y1, out("bifurcation_empty.svg")),
        Err(PlotError::NoData(_))
    ));
    // A sweep without a Poincaré section has nothing to draw in the diagram.
    assert!(matches!(
        bifurcation_figure(&quick_sweep(&[600.0]), y1, out("bifurcation_none.svg")),
        Err(PlotError::NoData(_))
    ));
    let failed: Sweep = Sweep {
        parameter: String::from("rpm"),
        rows: vec![SweepRow {
            rpm: 600.0,
            value: 600.0,
            result: Err(VariantError::Simulation(SimulationError::TimeLimit {
                t: 1.0,
                angle: 3.0,
                target: TAU,
            })),
        }],
    };
    assert!(matches!(
        resonance_figure(&failed, out("resonance_failed.svg")),
        Err(PlotError::NoData(_))
    ));
    let mut sweep = quick_sweep(&[600.0]);
    let result = sweep.rows[0].result.as_mut().unwrap();
    for b in &mut result.summary.branches {
        b.min_contact_force.as_mut().unwrap().value = f64::NAN;
    }
    result.summary.branches[0].peak_follower = None;
    let path = out("resonance_degenerate.svg");
    resonance_figure(&sweep, &path).unwrap();
    svg(&path);
    // A parameter sweep reads against its parameter.
    sweep.parameter = String::from("stiffness");
    sweep.rows[0].value = 4.0e6;
    let path = out("resonance_parameter.svg");
    resonance_figure(&sweep, &path).unwrap();
    assert!(has_text(&svg(&path), "stiffness (at 600 rpm)"));
}

#[test]
fn the_cam_law_figure_draws_the_lift_and_its_three_derivatives() {
    let model = model();
    let path = out("cam2.svg");
    cam_law_figure(&model.cams()[1], 2, &path).unwrap();
    let figure = svg(&path);
    for wanted in [
        "Position function of the cam of branch 2 and its derivatives",
        "lift h = 10.0 mm; derivatives per radian of cam angle, sampled every 0.1°",
        "no jump in acceleration",
        "Cam of branch 2: ideal lift Π",
        "Cam of branch 2: jerk Π‴ = d³Π/dφ³",
        "Π (mm)",
        "Π′ (mm/rad)",
        "Π″ (mm/rad²)",
        "Π‴ (mm/rad³)",
        "cam angle φ (°)",
    ] {
        assert!(
            has_text(&figure, wanted),
            "no text {wanted:?} in {:?}",
            texts(&figure)
        );
    }
    // One line per panel in its own colour, and its legend swatch.
    for color in [BLUE, ORANGE, GREEN, "#D62728"] {
        assert_eq!(lines_in(&figure, color), 2, "{color}");
    }

    // A harmonic rise next to dwells: the subtitle names the segment.
    let harmonic = PositionLaw::Profile(vec![
        Segment::Rise {
            law: Law::Harmonic,
            angle: 90f64.to_radians(),
            lift: 0.008,
        },
        Segment::Dwell {
            angle: 90f64.to_radians(),
        },
        Segment::Return {
            law: Law::Cycloidal,
            angle: 90f64.to_radians(),
        },
        Segment::Dwell {
            angle: 90f64.to_radians(),
        },
    ]);
    let path = out("cam_harmonic.svg");
    cam_law_figure(&Cam::new(&harmonic, 0.0).unwrap(), 1, &path).unwrap();
    assert!(has_text(
        &svg(&path),
        "the acceleration jumps at segment 1 (infinite jerk)"
    ));

    let nan = Cam::new(&PositionLaw::Linear { ratio: 0.01 }, f64::NAN).unwrap();
    assert!(matches!(
        cam_law_figure(&nan, 1, out("cam_nan.svg")),
        Err(PlotError::NoData(_))
    ));
}
