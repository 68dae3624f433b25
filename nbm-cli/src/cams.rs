//! `nbm cams`: each cam's position function, its lift and the peaks of its derivatives, and with
//! `--plot` its figure (the paper's Fig. 5.1).

use std::f64::consts::TAU;
use std::path::Path;

use nbm_core::yaml::{self, ParamsState};
use nbm_runtime::plot::cam_law_figure;
use nbm_runtime::{Cam, PositionLaw, Segment};

use crate::files::Folder;
use crate::output::say;
use crate::{figures, model, Failure};

pub const USAGE: &str = "nbm cams MODEL.yaml [--plot --out DIR]";

/// Cam angles over a revolution at which the peaks are sought: every 0.01°.
const ANGLES: usize = 36_000;

/// Prints each cam's position function: its kind, its lift h (the largest |Π|), the peaks of
/// |Π′|, |Π″| and |Π‴| with the cam angles where they occur, and the profile segments where the
/// acceleration jumps (infinite jerk).
///
/// Derivatives are per radian of cam angle, lifts in mm. The peaks are the largest values at
/// 36,000 cam angles, every 0.01° (docs/model.md, "Position functions"): a peak between two of
/// them reads low by less than 1e-6 of itself for a law over 30° or more, and a jump in Π″ or
/// Π‴ gives the larger side.
#[derive(clap::Args)]
#[command(override_usage = USAGE)]
pub struct Args {
    /// The descriptor
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// Also writes the figure of each cam, DIR/cam<j>.svg and DIR/cam<j>.png for the cam of
    /// branch j: Π, Π′, Π″ and Π‴ over the cam angle, 0–360°
    #[arg(long, requires = "out")]
    plot: bool,
    /// The folder of the figures (made if missing)
    #[arg(long, value_name = "DIR", requires = "plot")]
    out: Option<String>,
}

/// The largest |value| of a derivative over the revolution, and where: the cam angle (rad, the
/// phase included), as the cam is turned.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Peak {
    value: f64,
    angle: f64,
}

/// The peaks of |Π′|, |Π″| and |Π‴| of `cam` over [`ANGLES`] cam angles of a revolution.
fn peaks(cam: &Cam) -> [Peak; 3] {
    let mut peaks = [Peak {
        value: 0.0,
        angle: 0.0,
    }; 3];
    for k in 0..ANGLES {
        let angle = TAU * k as f64 / ANGLES as f64;
        let lift = cam.eval(angle);
        for (peak, value) in peaks.iter_mut().zip([lift.d1, lift.d2, lift.d3]) {
            // NaN never wins, so that a peak is one the law has.
            if value.abs() > peak.value {
                *peak = Peak {
                    value: value.abs(),
                    angle,
                };
            }
        }
    }
    peaks
}

pub fn run(args: Args) -> Result<(), Failure> {
    let path = &args.model;
    let model = model::Descriptor::read(path)?.dynamic(None)?;
    // The model has validated the descriptor (and read its lift tables): its laws are there to
    // be described.
    let folder = Path::new(path).parent();
    let laws: Vec<(PositionLaw, f64)> =
        match yaml::load_in(&model::read(path)?, folder).map(|loaded| loaded.params) {
            Ok(ParamsState::Complete(values)) => values
                .cams
                .into_iter()
                .map(|c| (c.position, c.phase))
                .collect(),
            _ => Vec::new(),
        };
    let cams = model.cams();
    if cams.is_empty() {
        return Err(Failure::Usage(format!(
            "{path}: the model has no cam (no branch has a main mass)"
        )));
    }
    let out = match (&args.out, args.plot) {
        (Some(out), true) => Some(Folder::lock(out)?),
        _ => None,
    };
    say!(
        "{path}: {} cam{}; lifts in mm, derivatives per radian of cam angle, peaks over {ANGLES} \
         cam angles (every 0.01°)",
        cams.len(),
        if cams.len() == 1 { "" } else { "s" }
    );
    for (k, (cam, &branch)) in cams.iter().zip(model.cam_branches()).enumerate() {
        let law = laws.get(k).map(|(law, _)| law);
        let described = match laws.get(k) {
            Some((law, phase)) => {
                format!("{}; phase {}°", describe(law), plain(phase.to_degrees()))
            }
            None => String::from("a position function"),
        };
        say!("cam of branch {branch}: {described}");
        say!("  lift h = {} mm", millimetres(cam.max_lift()));
        let names = [("Π′", "mm/rad"), ("Π″", "mm/rad²"), ("Π‴", "mm/rad³")];
        for ((name, unit), peak) in names.into_iter().zip(peaks(cam)) {
            say!(
                "  peak |{name}| = {} {unit} at {:.2}°",
                millimetres(peak.value),
                peak.angle.to_degrees()
            );
        }
        if let Some(fit) = cam.fit_report() {
            say!(
                "  fit to the points: residual {:.3e} mm rms, largest {:.3e} mm at {:.2}° of the \
                 table",
                1e3 * fit.rms_residual,
                1e3 * fit.max_residual.value,
                fit.max_residual.angle.to_degrees()
            );
        }
        say!("  {}", jumps(cam, law));
        if let Some(out) = &out {
            let svg = out.join(format!("cam{branch}.svg"));
            for path in figures::publish_figure(&svg, |part| cam_law_figure(cam, branch, part))? {
                say!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}

/// A length (m) in mm, to six significant digits.
fn millimetres(metres: f64) -> String {
    let mm = 1e3 * metres;
    if mm == 0.0 || !mm.is_finite() {
        return format!("{mm}");
    }
    let decimals = (5 - mm.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{mm:.decimals$}")
}

/// The kind of a cam's law, and its segments for a profile.
fn describe(law: &PositionLaw) -> String {
    match law {
        PositionLaw::Profile(segments) => {
            let segments: Vec<String> = segments.iter().map(segment).collect();
            format!("profile: {}", segments.join(", "))
        }
        PositionLaw::Table(samples) => format!(
            "table of {} lifts joined by a periodic cubic spline",
            samples.len()
        ),
        PositionLaw::Points(points) => match points.smoothing {
            Some(smoothing) => format!(
                "{} measured lift points, fitted by least squares with a periodic quintic spline \
                 on {} knots",
                points.lifts.len(),
                smoothing.knots
            ),
            None => format!(
                "{} measured lift points, through which a periodic quintic spline passes",
                points.lifts.len()
            ),
        },
        PositionLaw::Fourier { a, b, .. } => {
            format!("Fourier series of {} harmonics", a.len().max(b.len()))
        }
        PositionLaw::Linear { ratio } => format!("linear, {} mm/rad", plain(1e3 * ratio)),
        PositionLaw::User(_) => String::from("a user position function"),
    }
}

fn segment(segment: &Segment) -> String {
    match segment {
        Segment::Dwell { angle } => format!("dwell {}°", plain(angle.to_degrees())),
        Segment::Rise { law, angle, lift } => format!(
            "rise {} {}° of {} mm",
            law.as_str(),
            plain(angle.to_degrees()),
            plain(1e3 * lift)
        ),
        Segment::Return { law, angle } => {
            format!("return {} {}°", law.as_str(), plain(angle.to_degrees()))
        }
    }
}

/// A value of the descriptor as it was written there, without the digits a conversion adds
/// (80° is 1.3962634… rad, back to 80.00000000000001°).
fn plain(value: f64) -> String {
    format!("{}", (value * 1e6).round() / 1e6)
}

/// Where the acceleration jumps, each segment by its number (from 1) and what it is.
fn jumps(cam: &Cam, law: Option<&PositionLaw>) -> String {
    let jumps = cam.acceleration_jumps();
    if jumps.is_empty() {
        return String::from("acceleration: continuous (no jump)");
    }
    let named: Vec<String> = jumps
        .iter()
        .map(|&k| match law {
            Some(PositionLaw::Profile(segments)) if k < segments.len() => {
                format!("segment {} ({})", k + 1, segment(&segments[k]))
            }
            _ => format!("segment {}", k + 1),
        })
        .collect();
    format!(
        "acceleration jumps at {}: infinite jerk there",
        named.join(", ")
    )
}
