//! `nbm modes`: natural frequencies, damping ratios and mode shapes of the model linearized at a
//! frozen cam angle.

use nbm_runtime::analysis::{
    frozen_state, lowest_modes_shift_invert, modes, modulus, Mode, ModeKind,
};
use nbm_runtime::simulate::{coordinates_of, NamedCoordinate};
use serde_json::json;

use crate::output::say;
use crate::{model, summary_json, values, Failure};

pub const USAGE: &str =
    "nbm modes MODEL.yaml [--rpm R] [--angle-deg A] [--lowest K] [--csv | --json] [--no-jit]";

/// Prints the modes of the model linearized at a frozen cam angle.
///
/// Linearizes the model with every shaft station at angle A turning at R rpm, every deflection
/// 0, and prints its modes: frequency, damping ratio, kind and the coordinates that move most.
/// Besides the vibrations, the shaft turning as a whole gives the drive's poles (a real
/// eigenvalue: the motor's speed relaxing against its drive law, and at a frozen angle the cams'
/// torque, with its time constant τ = 1/|λ|) and, where nothing holds the shaft's angle or speed, a
/// rigid-body rotation (eigenvalue 0). A mode shape mixes metres (y, z, w) and radians (φ),
/// which do not compare: `largest [m]` names the translational coordinate with the largest
/// entry, `largest [rad]` the rotational one. With `--lowest K`, only the K lowest vibrations
/// and the slower modes of the other kinds are found, by shift-invert, without the whole
/// eigen-decomposition: the way to the lowest modes of a large model.
#[derive(clap::Args)]
#[command(override_usage = USAGE, after_help = model::AT_RPM)]
pub struct Args {
    /// The descriptor, every parameter given
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// Speed of every shaft station, rpm
    #[arg(long, value_name = "R", default_value_t = 0.0, value_parser = values::non_negative,
          allow_negative_numbers = true)]
    rpm: f64,
    /// Angle of every shaft station, degrees
    #[arg(long, value_name = "A", default_value_t = 0.0,
          value_parser = values::finite, allow_negative_numbers = true)]
    angle_deg: f64,
    /// Only the K lowest oscillatory modes (with the slower rigid-body, overdamped and drive
    /// modes), by shift-invert: the same modes as without it (to about 1e-7), faster for a
    /// large model and a few well-separated modes. K is 1 to the number of coordinates
    #[arg(long, value_name = "K", value_parser = values::at_least(1))]
    lowest: Option<usize>,
    /// Prints only `f_Hz,zeta_of_critical` (the frequency and the damping ratio, a fraction of
    /// critical damping) and one row per oscillatory mode, ascending
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Prints the modes as JSON instead (docs/model.md, "summary.json"): every mode with its
    /// kind, frequency, damping ratio, eigenvalue, time constant and largest entries
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    evaluation: model::Evaluation,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let Args {
        model: path,
        rpm,
        angle_deg,
        lowest,
        csv,
        json,
        evaluation,
    } = args;
    let descriptor = model::Descriptor::read(&path)?;
    let model = descriptor.model(None, evaluation)?.at_rpm(rpm);
    let state = frozen_state(&model, angle_deg.to_radians(), model::rad_per_s(rpm));
    let found = match lowest {
        Some(count) if count > model.dynamic().dof() => {
            return Err(Failure::Usage(format!(
                "--lowest {count}: the model has only {} coordinates, so at most as many \
                 oscillatory modes",
                model.dynamic().dof()
            )))
        }
        Some(count) => lowest_modes_shift_invert(&model, 0.0, &state.q, &state.qd, count),
        None => modes(&model, 0.0, &state.q, &state.qd),
    }
    .map_err(|e| Failure::Runtime(format!("no modes at this state: {e}")))?;
    let coordinates = coordinates_of(&model);
    if csv {
        say!("f_Hz,zeta_of_critical");
        for mode in found.oscillatory() {
            say!(
                "{},{}",
                csv_number(mode.frequency_hz),
                csv_number(mode.damping_ratio)
            );
        }
        return Ok(());
    }
    if json {
        let names: Vec<String> = coordinates.iter().map(|c| c.name.clone()).collect();
        let mut document = summary_json::head("modes", &descriptor, &names);
        document.insert(
            "options".to_string(),
            json!({ "rpm": rpm, "angle_deg": angle_deg, "lowest": lowest }),
        );
        document.insert(
            "main_frequency_Hz".to_string(),
            json!(found.main_frequency()),
        );
        let listed: Vec<_> = found
            .modes
            .iter()
            .enumerate()
            .map(|(rank, mode)| {
                let largest = |unit| {
                    largest_entry(mode, &coordinates, unit).map(|i| coordinates[i].name.clone())
                };
                json!({
                    "rank": rank + 1,
                    "kind": kind_name(mode.kind),
                    "frequency_Hz": (mode.kind == ModeKind::Oscillatory).then_some(mode.frequency_hz),
                    "zeta_of_critical": (mode.kind == ModeKind::Oscillatory).then_some(mode.damping_ratio),
                    "eigenvalue_per_s": { "re": mode.eigenvalue.re, "im": mode.eigenvalue.im },
                    "time_constant_s": mode.time_constant(),
                    "largest_m": largest("m"),
                    "largest_rad": largest("rad"),
                })
            })
            .collect();
        document.insert("modes".to_string(), json!(listed));
        say!("{}", summary_json::text(&document));
        return Ok(());
    }
    say!(
        "{path}: {} coordinates, linearized at {angle_deg}° and {rpm} rpm (shaft stations at the \
         angle, every deflection 0)",
        model.dynamic().dof()
    );
    say!(
        "{:>4}  {:>14}  {:>8}  {:<23}  {:<13}  {:<13}  eigenvalue [1/s]",
        "rank",
        "f [Hz]",
        "zeta",
        "kind",
        "largest [m]",
        "largest [rad]"
    );
    for (rank, mode) in found.modes.iter().enumerate() {
        let largest = |unit| {
            largest_entry(mode, &coordinates, unit).map_or("-", |i| coordinates[i].name.as_str())
        };
        let (f, zeta) = match mode.kind {
            ModeKind::Oscillatory => (
                format!("{:.6}", mode.frequency_hz),
                // A ratio that is 0 up to rounding prints as 0, not −0.0000.
                format!("{:.4}", mode.damping_ratio + 0.0).replace("-0.0000", "0.0000"),
            ),
            _ => ("-".to_string(), "-".to_string()),
        };
        let kind = match (mode.kind, mode.time_constant()) {
            (ModeKind::Drive, Some(tau)) if mode.eigenvalue.re < 0.0 => {
                format!("drive pole τ {tau:.3e} s")
            }
            (ModeKind::Drive, Some(tau)) => format!("drive GROWS τ {tau:.3e} s"),
            (ModeKind::RigidBody, _) => "rigid-body rotation".to_string(),
            (kind, _) => kind_name(kind).to_string(),
        };
        say!(
            "{:>4}  {f:>14}  {zeta:>8}  {kind:<23}  {:<13}  {:<13}  {}",
            rank + 1,
            largest("m"),
            largest("rad"),
            eigenvalue(mode)
        );
    }
    match found.main_frequency() {
        Some(f) => say!("main frequency: {f:.6} Hz"),
        None => say!("main frequency: none (no oscillatory mode)"),
    }
    let count = |kind| found.modes.iter().filter(|m| m.kind == kind).count();
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    say!(
        "{}, {}, {} (the shaft turning as a whole against its drive law and the cams' torque, \
         with its time constant), {}",
        plural(count(ModeKind::Oscillatory), "oscillatory", "oscillatory"),
        plural(count(ModeKind::Overdamped), "overdamped", "overdamped"),
        plural(count(ModeKind::Drive), "drive pole", "drive poles"),
        plural(
            count(ModeKind::RigidBody),
            "rigid-body rotation",
            "rigid-body rotations"
        ),
    );
    Ok(())
}

/// How the kind of a mode is written: `oscillatory`, `overdamped`, `drive`, `rigid-body`.
fn kind_name(kind: ModeKind) -> &'static str {
    match kind {
        ModeKind::Oscillatory => "oscillatory",
        ModeKind::Overdamped => "overdamped",
        ModeKind::Drive => "drive",
        ModeKind::RigidBody => "rigid-body",
    }
}

/// The coordinate in `unit` (`m` or `rad`) with the largest entry of the mode shape: entries of
/// different units do not compare.
fn largest_entry(mode: &Mode, coordinates: &[NamedCoordinate], unit: &str) -> Option<usize> {
    mode.shape
        .iter()
        .enumerate()
        .filter(|&(i, _)| coordinates[i].unit() == unit)
        .max_by(|(_, a), (_, b)| modulus(a).total_cmp(&modulus(b)))
        .map(|(i, _)| i)
}

fn eigenvalue(mode: &Mode) -> String {
    let l = mode.eigenvalue;
    if l.im == 0.0 {
        format!("{:.6e}", l.re)
    } else {
        format!("{:.6e} ± {:.6e}i", l.re, l.im.abs())
    }
}

/// Every digit (the shortest text that reads back the same), in exponent form where the plain
/// form would be long.
fn csv_number(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}
