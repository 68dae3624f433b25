//! `nbm modes`: natural frequencies, damping ratios and mode shapes of the model linearized at a
//! frozen cam angle.

use nbm_runtime::analysis::{frozen_state, modes, modulus, Mode, ModeKind};

use crate::output::say;
use crate::{model, values, Failure};

pub const USAGE: &str = "nbm modes MODEL.yaml [--rpm R] [--angle-deg A] [--csv]";

/// Prints the modes of the model linearized at a frozen cam angle.
///
/// Linearizes the model with every shaft station at angle A turning at R rpm, every deflection
/// 0, and prints its modes: frequency, damping ratio, kind and the coordinate that moves most;
/// rigid-body rotations are listed as such.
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
    /// Prints only `f_Hz,zeta_of_critical` (the frequency and the damping ratio, a fraction of
    /// critical damping) and one row per oscillatory mode, ascending
    #[arg(long)]
    csv: bool,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let Args {
        model: path,
        rpm,
        angle_deg,
        csv,
    } = args;
    let model = model::load(&path, None)?.at_rpm(rpm);
    let state = frozen_state(&model, angle_deg.to_radians(), model::rad_per_s(rpm));
    let found = modes(&model, 0.0, &state.q, &state.qd)
        .map_err(|e| Failure::Runtime(format!("no modes at this state: {e}")))?;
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
    let coordinates = model.coordinates();
    say!(
        "{path}: {} coordinates, linearized at {angle_deg}° and {rpm} rpm (shaft stations at the \
         angle, every deflection 0)",
        model.dof()
    );
    say!(
        "{:>4}  {:>14}  {:>8}  {:<20}  {:<8}  eigenvalue [1/s]",
        "rank",
        "f [Hz]",
        "zeta",
        "kind",
        "largest"
    );
    for (rank, mode) in found.modes.iter().enumerate() {
        let largest = largest_entry(mode).map_or("-", |i| coordinates[i].as_str());
        let (f, zeta, kind) = match mode.kind {
            ModeKind::Oscillatory => (
                format!("{:.6}", mode.frequency_hz),
                // A ratio that is 0 up to rounding prints as 0, not −0.0000.
                format!("{:.4}", mode.damping_ratio + 0.0).replace("-0.0000", "0.0000"),
                "oscillatory",
            ),
            ModeKind::Overdamped => ("-".to_string(), "-".to_string(), "overdamped"),
            ModeKind::RigidBody => ("-".to_string(), "-".to_string(), "rigid-body rotation"),
        };
        say!(
            "{:>4}  {f:>14}  {zeta:>8}  {kind:<20}  {largest:<8}  {}",
            rank + 1,
            eigenvalue(mode)
        );
    }
    match found.main_frequency() {
        Some(f) => say!("main frequency: {f:.6} Hz"),
        None => say!("main frequency: none (no oscillatory mode)"),
    }
    let rigid = found.rigid_body().count();
    let overdamped = found
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Overdamped)
        .count();
    say!(
        "{} oscillatory, {overdamped} overdamped, {rigid} rigid-body rotation{}",
        found.oscillatory().count(),
        if rigid == 1 { "" } else { "s" }
    );
    Ok(())
}

/// The coordinate of the largest entry of the mode shape.
fn largest_entry(mode: &Mode) -> Option<usize> {
    mode.shape
        .iter()
        .enumerate()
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
