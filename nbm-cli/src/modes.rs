//! `nbm modes`: natural frequencies, damping ratios and mode shapes of the model linearized at a
//! frozen cam angle.

use nbm_runtime::analysis::{frozen_state, modes, modulus, Mode, ModeKind};

use crate::args::Args;
use crate::{model, Failure};

pub fn run(raw: &[String]) -> Result<(), Failure> {
    let args = Args::parse(raw, &["rpm", "angle-deg"], &["csv"])?;
    let path = args.single_positional("the model file MODEL.yaml")?;
    let rpm = match args.value::<f64>("rpm")? {
        Some(r) if !(r >= 0.0 && r.is_finite()) => {
            return Err(format!("--rpm must be non-negative and finite, not {r}").into())
        }
        r => r.unwrap_or(0.0),
    };
    let angle_deg = match args.value::<f64>("angle-deg")? {
        Some(a) if !a.is_finite() => {
            return Err(format!("--angle-deg must be finite, not {a}").into())
        }
        a => a.unwrap_or(0.0),
    };
    let csv = args.switch("csv");
    let model = model::at_rpm(&model::load(path)?, rpm);
    let state = frozen_state(&model, angle_deg.to_radians(), model::rad_per_s(rpm));
    let found = modes(&model, 0.0, &state.q, &state.qd)
        .map_err(|e| Failure::Runtime(format!("no modes at this state: {e}")))?;
    if csv {
        println!("f_hz,zeta");
        for mode in found.oscillatory() {
            println!(
                "{},{}",
                csv_number(mode.frequency_hz),
                csv_number(mode.damping_ratio)
            );
        }
        return Ok(());
    }
    let coordinates = model.coordinates();
    println!(
        "{path}: {} coordinates, linearized at {angle_deg}° and {rpm} rpm (shaft stations at the \
         angle, every deflection 0)",
        model.dof()
    );
    println!(
        "{:>4}  {:>14}  {:>8}  {:<20}  {:<8}  eigenvalue [1/s]",
        "rank", "f [Hz]", "zeta", "kind", "largest"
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
        println!(
            "{:>4}  {f:>14}  {zeta:>8}  {kind:<20}  {largest:<8}  {}",
            rank + 1,
            eigenvalue(mode)
        );
    }
    match found.main_frequency() {
        Some(f) => println!("main frequency: {f:.6} Hz"),
        None => println!("main frequency: none (no oscillatory mode)"),
    }
    let rigid = found.rigid_body().count();
    let overdamped = found
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Overdamped)
        .count();
    println!(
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
