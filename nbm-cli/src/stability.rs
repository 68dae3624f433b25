//! `nbm stability`: the Floquet multipliers of the steady periodic motion at a speed.

use nbm_runtime::analysis::{floquet, modulus, AnalysisError, FloquetOptions, Stability};
use nbm_runtime::nalgebra::Complex;
use nbm_runtime::simulate::degrees_in_revolution;

use crate::args::Args;
use crate::{model, Failure};

/// How many multipliers are listed.
const LISTED: usize = 6;

pub fn run(raw: &[String]) -> Result<(), Failure> {
    let args = Args::parse(raw, &["rpm", "rtol", "steady-tol", "max-revs"], &[])?;
    let path = args.single_positional("the model file MODEL.yaml")?;
    let rpm = args.positive("rpm")?.ok_or("--rpm R is required")?;
    let defaults = FloquetOptions::default();
    let steady_tolerance = match args.positive("steady-tol")? {
        Some(x) if x >= 1.0 => return Err(format!("--steady-tol must be below 1, not {x}").into()),
        x => x.unwrap_or(defaults.steady_tolerance),
    };
    let max_revolutions = match args.value::<usize>("max-revs")? {
        Some(k) if k < 2 => return Err(format!("--max-revs must be at least 2, not {k}").into()),
        k => k.unwrap_or(defaults.max_revolutions),
    };
    let options = FloquetOptions {
        rtol: args.positive("rtol")?.unwrap_or(defaults.rtol),
        steady_tolerance,
        max_revolutions,
        ..defaults
    };
    let model = model::at_rpm(&model::load(path)?, rpm);
    let result = floquet(&model, model::rad_per_s(rpm), options).map_err(|e| {
        let hint = match &e {
            AnalysisError::NotSteady { .. } => {
                "; where the shaft barely twists, a smaller --rtol resolves the twist better \
                 (--steady-tol and --max-revs relax the test)"
            }
            _ => "",
        };
        Failure::Runtime(format!("no Floquet analysis at {rpm} rpm: {e}{hint}"))
    })?;
    println!(
        "{path}: {} coordinates, steady motion from {rpm} rpm: one revolution from t = {:.6} s, \
         period {:.6} s (mean speed {:.2} rpm), {} RK4 steps of the variational equations",
        model.dof(),
        result.start,
        result.period,
        60.0 / result.period,
        result.steps
    );
    println!(
        "trivial multiplier (free shaft rotation): {} (|μ| = {})",
        complex(result.trivial),
        real(modulus(&result.trivial))
    );
    println!(
        "spectral radius (every other multiplier): {}",
        real(result.spectral_radius)
    );
    let verdict = match result.stability {
        Stability::Stable => "stable".to_string(),
        Stability::Unstable => "unstable".to_string(),
        Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        } => format!(
            "does not apply: the follower of branch {branch} leaves its cam at {:.2}° (its \
             contact force falls to {force:.1} N at {:.2}°)",
            degrees_in_revolution(angle),
            degrees_in_revolution(force_angle)
        ),
    };
    println!("verdict: {verdict}");
    println!(
        "largest multipliers ({} of {}):",
        LISTED.min(result.multipliers.len()),
        result.multipliers.len()
    );
    for (k, mu) in result.multipliers.iter().take(LISTED).enumerate() {
        println!(
            "{:>4}  {:<30}  |μ| = {}",
            k + 1,
            complex(*mu),
            real(modulus(mu))
        );
    }
    Ok(())
}

fn complex(c: Complex<f64>) -> String {
    let sign = if c.im < 0.0 { '-' } else { '+' };
    format!("{} {sign} {}i", real(c.re), real(c.im.abs()))
}

/// Six decimals, or six significant digits where that would show nothing.
fn real(x: f64) -> String {
    if x == 0.0 || x.abs() >= 1e-3 {
        format!("{x:.6}")
    } else {
        format!("{x:.5e}")
    }
}
