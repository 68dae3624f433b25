//! `nbm simulate`: a run from the rigid rotation, written as CSV, summarized on stdout.

use std::fs::{self, File};
use std::io::BufWriter;
use std::path::Path;

use nbm_runtime::integrate::{
    AlphaCoefficients, Dopri5, Dopri5Options, GeneralizedAlpha, GeneralizedAlphaOptions,
    Integrator, Rk4, Stepping,
};
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::simulate::{
    degrees_in_revolution, rigid_rotation, Crossing, Duration, EventSource, Finish, Simulation,
    SimulationOptions,
};
use nbm_runtime::{DynamicModel, System};

use crate::args::Args;
use crate::{figures, model, Failure};

/// What the user asked for, checked.
struct Request {
    model_path: String,
    rpm: f64,
    duration: Duration,
    method: Method,
    out: String,
    samples_per_revolution: usize,
    plot: bool,
}

enum Method {
    Dopri5(Dopri5Options),
    GeneralizedAlpha(AlphaCoefficients, GeneralizedAlphaOptions),
    Rk4(f64),
}

impl Method {
    fn describe(&self) -> String {
        let stepping = |s: &Stepping, rtol: f64, atol: f64| match s {
            Stepping::Fixed(h) => format!("fixed step {h} s"),
            Stepping::Adaptive { .. } => format!("rtol {rtol:e}, atol {atol:e}"),
        };
        match self {
            Method::Dopri5(o) => format!("dopri5, {}", stepping(&o.stepping, o.rtol, o.atol)),
            Method::GeneralizedAlpha(c, o) => format!(
                "generalized-alpha (alpha_m {:.4}, alpha_f {:.4}), {}",
                c.alpha_m(),
                c.alpha_f(),
                stepping(&o.stepping, o.rtol, o.atol)
            ),
            Method::Rk4(h) => format!("rk4, fixed step {h} s"),
        }
    }
}

pub fn run(raw: &[String]) -> Result<(), Failure> {
    let request = parse(raw)?;
    let model = model::at_rpm(&model::load(&request.model_path)?, request.rpm);
    fs::create_dir_all(&request.out)
        .map_err(|e| format!("cannot create the output folder {}: {e}", request.out))?;
    let dim = model.dim();
    match &request.method {
        Method::Dopri5(options) => {
            let integrator = Dopri5::new(dim, *options).map_err(|e| e.to_string())?;
            simulate(&model, integrator, &request)
        }
        Method::GeneralizedAlpha(coefficients, options) => {
            let integrator =
                GeneralizedAlpha::new(dim, *coefficients, *options).map_err(|e| e.to_string())?;
            simulate(&model, integrator, &request)
        }
        Method::Rk4(step) => {
            let integrator = Rk4::new(dim, *step).map_err(|e| e.to_string())?;
            simulate(&model, integrator, &request)
        }
    }
}

fn parse(raw: &[String]) -> Result<Request, Failure> {
    let args = Args::parse(
        raw,
        &[
            "rpm",
            "revs",
            "method",
            "rtol",
            "atol",
            "step",
            "rho-inf",
            "samples-per-rev",
            "out",
        ],
        &["steady", "plot"],
    )?;
    let model_path = args
        .single_positional("the model file MODEL.yaml")?
        .to_string();
    let rpm = args.positive("rpm")?.ok_or("--rpm R is required")?;
    let out = args.text("out").ok_or("--out DIR is required")?.to_string();
    let duration = args.duration(1.0)?;
    let samples_per_revolution = match args.value::<usize>("samples-per-rev")? {
        Some(0) => return Err("--samples-per-rev must be at least 1".into()),
        Some(s) => s,
        None => 360,
    };
    let rtol = args.positive("rtol")?.unwrap_or(1e-6);
    let atol = args.positive("atol")?.unwrap_or(1e-3 * rtol);
    let step = args.positive("step")?;
    let stepping = step.map_or(Stepping::default(), Stepping::Fixed);
    let method = match args.text("method").unwrap_or("dopri5") {
        "dopri5" => Method::Dopri5(Dopri5Options {
            stepping,
            rtol,
            atol,
            max_steps: usize::MAX,
            ..Default::default()
        }),
        "gen-alpha" => {
            let rho_inf = args.value::<f64>("rho-inf")?.unwrap_or(0.9);
            let coefficients = AlphaCoefficients::chung_hulbert(rho_inf)
                .map_err(|_| format!("--rho-inf must lie in [0, 1], not {rho_inf}"))?;
            Method::GeneralizedAlpha(
                coefficients,
                GeneralizedAlphaOptions {
                    stepping,
                    rtol,
                    atol,
                    max_steps: usize::MAX,
                    ..Default::default()
                },
            )
        }
        "rk4" => Method::Rk4(step.ok_or("--method rk4 needs --step H")?),
        other => {
            return Err(format!("unknown method {other:?}: use dopri5, gen-alpha or rk4").into())
        }
    };
    if args.text("rho-inf").is_some() && !matches!(method, Method::GeneralizedAlpha(..)) {
        return Err("--rho-inf applies to --method gen-alpha only".into());
    }
    Ok(Request {
        model_path,
        rpm,
        duration,
        method,
        out,
        samples_per_revolution,
        plot: args.switch("plot"),
    })
}

fn simulate<I: Integrator<Dyn>>(
    model: &DynamicModel,
    integrator: I,
    request: &Request,
) -> Result<(), Failure> {
    let speed = request.rpm * std::f64::consts::TAU / 60.0;
    let options = SimulationOptions {
        duration: request.duration,
        samples_per_revolution: request.samples_per_revolution,
        ..Default::default()
    };
    let start = rigid_rotation(model, speed);
    let mut simulation =
        Simulation::new(model, integrator, start, options).map_err(|e| e.to_string())?;
    let outcome = simulation.run();
    // What was computed is written whether or not the run got to its end.
    let written = write_csv(&simulation, &request.out);

    println!(
        "{}: {} coordinates, {} cams; from the rigid rotation at {} rpm; {}",
        request.model_path,
        model.dof(),
        model.cams().len(),
        request.rpm,
        request.method.describe()
    );
    let stats = simulation.integrator().stats();
    println!(
        "integrator: {} steps ({} accepted, {} rejected), {} evaluations, {} Jacobians, {} LU factorizations",
        stats.steps, stats.accepted, stats.rejected, stats.evaluations, stats.jacobians,
        stats.factorizations
    );
    match outcome {
        Ok(Finish::Completed { revolutions }) => println!("ran {revolutions} revolutions"),
        Ok(Finish::Steady {
            revolutions,
            deviation,
        }) => println!(
            "steady after {revolutions} revolutions (last two differ by {deviation:.2e} of their range)"
        ),
        Ok(Finish::NotSteady {
            revolutions,
            deviation,
            coordinate,
        }) => println!(
            "NOT steady after {revolutions} revolutions: {} still differs by {deviation:.2e} of its range",
            model.coordinates()[coordinate]
        ),
        Ok(Finish::Stopped { t, .. }) => println!("stopped by an event at t = {t} s"),
        Err(_) => {}
    }
    let summary = simulation.summary();
    println!("{summary}");
    // The first loss of each branch, and how many there are in all.
    let mut losses: Vec<(usize, &Crossing, usize)> = Vec::new();
    for crossing in simulation
        .crossings()
        .iter()
        .filter(|c| c.is_contact_loss())
    {
        let branch = match crossing.source {
            EventSource::Contact { branch } => branch,
            EventSource::User { .. } => 0,
        };
        match losses.iter_mut().find(|(b, _, _)| *b == branch) {
            Some((_, _, count)) => *count += 1,
            None => losses.push((branch, crossing, 1)),
        }
    }
    if losses.is_empty() {
        println!("every follower stays on its cam");
    } else {
        let losses: Vec<String> = losses
            .iter()
            .map(|(branch, first, count)| {
                let times = if *count == 1 {
                    String::new()
                } else {
                    format!(", {count} times in all")
                };
                format!(
                    "branch {branch} at {:.2}° (t = {:.6} s{times})",
                    degrees_in_revolution(first.angle),
                    first.t
                )
            })
            .collect();
        println!("followers leave their cams: {}", losses.join(", "));
    }
    let rows = simulation.samples().len();
    written.map_err(Failure::Runtime)?;
    let out = Path::new(&request.out);
    println!(
        "wrote {rows} samples to {} and {}",
        out.join("states.csv").display(),
        out.join("perturbations.csv").display()
    );
    outcome.map_err(|e| Failure::Runtime(format!("the simulation failed: {e}")))?;
    if request.plot {
        let figures = figures::simulation(&simulation, model, speed, out)?;
        for path in figures {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn write_csv<I: Integrator<Dyn>>(
    simulation: &Simulation<'_, Dyn, DynamicModel, I>,
    out: &str,
) -> Result<(), String> {
    let create = |name: &str| {
        let path = Path::new(out).join(name);
        File::create(&path)
            .map(BufWriter::new)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    };
    simulation
        .write_states_csv(create("states.csv")?)
        .map_err(|e| format!("cannot write states.csv: {e}"))?;
    simulation
        .write_perturbations_csv(create("perturbations.csv")?)
        .map_err(|e| format!("cannot write perturbations.csv: {e}"))
}
