//! `nbm stability`: the Floquet multipliers of the steady periodic motion at a speed.

use std::sync::atomic::Ordering;

use nbm_runtime::analysis::{
    floquet_of_steady, modulus, steady_simulation, AnalysisError, Floquet, FloquetOptions,
    Stability,
};
use nbm_runtime::nalgebra::Complex;
use nbm_runtime::simulate::{degrees_in_revolution, MAX_REVOLUTIONS};
use nbm_runtime::ContactLaw;
use serde_json::json;

use crate::files::stop_flag;
use crate::output::say;
use crate::progress::Revolutions;
use crate::{model, summary_json, values, Failure};

/// How many multipliers are listed.
const LISTED: usize = 6;

pub const USAGE: &str = "nbm stability MODEL.yaml --rpm R [--rtol X] [--steady-tol X] [--max-revs K] [--contact LAW] [--json] [--no-jit]";

/// Prints the Floquet multipliers of the steady motion at a speed.
///
/// Runs from the rigid rotation at R rpm to the steady motion (DOPRI5 at --rtol, until two
/// revolutions agree within --steady-tol of each range, in at most --max-revs revolutions) and
/// prints the Floquet multipliers of one revolution: the trivial one of the free shaft
/// rotation, the spectral radius of the others and the verdict, which applies only while every
/// follower stays on its cam. SIGINT or SIGTERM stops the run to the steady motion at the end of
/// a revolution, saying where (exit status 130).
#[derive(clap::Args)]
#[command(override_usage = USAGE, after_help = model::AT_RPM)]
pub struct Args {
    /// The descriptor, every parameter given
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// Speed of the rigid rotation the run starts from, rpm
    #[arg(long, value_name = "R", value_parser = values::positive, allow_negative_numbers = true)]
    rpm: f64,
    /// Relative tolerance of the run to the steady motion
    #[arg(long, value_name = "X", value_parser = values::positive, allow_negative_numbers = true,
          default_value = exponent(FloquetOptions::default().rtol))]
    rtol: f64,
    /// Steady once two revolutions agree within this fraction of each coordinate's range
    #[arg(long = "steady-tol", value_name = "X", value_parser = values::fraction,
          allow_negative_numbers = true,
          default_value = exponent(FloquetOptions::default().steady_tolerance))]
    steady_tolerance: f64,
    /// Revolutions at most on the way to the steady motion
    #[arg(long = "max-revs", value_name = "K", value_parser = values::count_in(2, MAX_REVOLUTIONS),
          allow_negative_numbers = true,
          default_value_t = FloquetOptions::default().max_revolutions)]
    max_revolutions: usize,
    #[arg(long, value_name = "LAW", value_parser = values::contact_law, help = model::CONTACT_DOC)]
    contact: Option<ContactLaw>,
    /// Prints the result as JSON instead (docs/model.md, "summary.json"): the options, the
    /// period, every multiplier, the spectral radius and the verdict
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    evaluation: model::Evaluation,
}

/// A tolerance as the help shows its default: `1e-8`, not `0.00000001`.
fn exponent(x: f64) -> String {
    format!("{x:e}")
}

pub fn run(args: Args) -> Result<(), Failure> {
    let Args {
        model: path,
        rpm,
        rtol,
        steady_tolerance,
        max_revolutions,
        contact,
        json,
        evaluation,
    } = args;
    let options = FloquetOptions {
        rtol,
        steady_tolerance,
        max_revolutions,
        ..Default::default()
    };
    let descriptor = model::Descriptor::read(&path)?;
    let model = descriptor.model(contact, evaluation)?.at_rpm(rpm);
    let failed = |e: AnalysisError| {
        let hint = match &e {
            AnalysisError::NotSteady { .. } => {
                "; where the shaft barely twists, a smaller --rtol resolves the twist better \
                 (--steady-tol and --max-revs relax the test)"
            }
            _ => "",
        };
        Failure::Runtime(format!("no Floquet analysis at {rpm} rpm: {e}{hint}"))
    };
    let mut simulation =
        steady_simulation(&model, model::rad_per_s(rpm), &options).map_err(failed)?;
    let stop = stop_flag()?;
    {
        let progress = Revolutions::to_steady(max_revolutions, steady_tolerance);
        let s = simulation.options().samples_per_revolution;
        while simulation
            .run_revolutions(1)
            .map_err(|e| failed(e.into()))?
            .is_none()
        {
            progress.update(simulation.sample_count() / s, simulation.steady_deviation());
            if stop.load(Ordering::SeqCst) {
                let residual = simulation.steady_deviation().map_or_else(
                    || "before two could be compared".to_string(),
                    |d| format!("the last two differing by {d:.2e} of their range"),
                );
                return Err(Failure::Interrupted(format!(
                    "stopped by a signal after {} revolutions on the way to the steady motion \
                     ({residual}): no Floquet analysis",
                    simulation.sample_count() / s
                )));
            }
        }
    }
    let result = floquet_of_steady(&simulation, options).map_err(failed)?;
    if json {
        let names: Vec<String> = simulation
            .coordinates()
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let mut document = summary_json::head("stability", &descriptor, &names);
        document.insert(
            "options".to_string(),
            json!({
                "rpm": rpm,
                "rtol": rtol,
                "steady_tol": steady_tolerance,
                "max_revs": max_revolutions,
                "contact": contact.map(|law| law.as_str()),
            }),
        );
        for (name, value) in result_fields(&result) {
            document.insert(name.to_string(), value);
        }
        say!("{}", summary_json::text(&document));
        return Ok(());
    }
    say!(
        "{path}: {} coordinates, steady motion from {rpm} rpm: one revolution from t = {:.6} s, \
         period {:.6} s (mean speed {:.2} rpm), {} RK4 steps of the variational equations",
        model.dynamic().dof(),
        result.start,
        result.period,
        60.0 / result.period,
        result.steps
    );
    say!(
        "trivial multiplier (free shaft rotation): {} (|μ| = {})",
        complex(result.trivial),
        real(modulus(&result.trivial))
    );
    say!(
        "spectral radius (every other multiplier): {}",
        real(result.spectral_radius)
    );
    if result.switches > 0 {
        say!(
            "{} switches of unilateral elements in the revolution, each crossed with its \
             saltation matrix",
            result.switches
        );
    }
    say!("verdict: {}", verdict(&result.stability));
    say!(
        "largest multipliers ({} of {}):",
        LISTED.min(result.multipliers.len()),
        result.multipliers.len()
    );
    for (k, mu) in result.multipliers.iter().take(LISTED).enumerate() {
        say!(
            "{:>4}  {:<30}  |μ| = {}",
            k + 1,
            complex(*mu),
            real(modulus(mu))
        );
    }
    Ok(())
}

/// The verdict as the text prints it.
fn verdict(stability: &Stability) -> String {
    match *stability {
        Stability::Stable => "stable".to_string(),
        Stability::Unstable => "unstable".to_string(),
        Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        } => format!(
            "does not apply: the follower of branch {branch} leaves its cam at {:.2}° (its \
             contact force falls to {force:.1} N at {:.2}°); with --contact unilateral it \
             lifts off and lands, and the analysis applies",
            degrees_in_revolution(angle),
            degrees_in_revolution(force_angle)
        ),
        Stability::Grazing { branch, angle } => format!(
            "does not apply: a unilateral element of branch {branch} grazes its switching surface \
             at {:.2}° (it switches with no rate across it), where the motion has no \
             linearization",
            degrees_in_revolution(angle)
        ),
    }
}

/// The fields of `stability --json` that hold the result.
fn result_fields(result: &Floquet) -> Vec<(&'static str, serde_json::Value)> {
    let multiplier =
        |mu: &Complex<f64>| json!({ "re": mu.re, "im": mu.im, "modulus": modulus(mu) });
    let (kind, detail) = match result.stability {
        Stability::Stable => ("stable", serde_json::Value::Null),
        Stability::Unstable => ("unstable", serde_json::Value::Null),
        Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        } => (
            "not_applicable",
            json!({
                "branch": branch,
                "leaves_deg": degrees_in_revolution(angle),
                "min_contact_N": force,
                "min_contact_deg": degrees_in_revolution(force_angle),
            }),
        ),
        Stability::Grazing { branch, angle } => (
            "grazing",
            json!({ "branch": branch, "grazes_deg": degrees_in_revolution(angle) }),
        ),
    };
    vec![
        ("start_s", json!(result.start)),
        ("period_s", json!(result.period)),
        ("mean_speed_rpm", json!(60.0 / result.period)),
        ("rk4_steps", json!(result.steps)),
        ("switches", json!(result.switches)),
        ("trivial_multiplier", multiplier(&result.trivial)),
        ("spectral_radius", json!(result.spectral_radius)),
        ("verdict", json!(kind)),
        ("verdict_detail", detail),
        ("verdict_text", json!(verdict(&result.stability))),
        (
            "multipliers",
            json!(result
                .multipliers
                .iter()
                .map(multiplier)
                .collect::<Vec<_>>()),
        ),
    ]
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
