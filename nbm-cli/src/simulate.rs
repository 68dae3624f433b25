//! `nbm simulate`: a run from the rigid rotation, written as CSV, summarized on stdout.

use std::sync::atomic::{AtomicBool, Ordering};

use nbm_runtime::integrate::{self, Integrator, Method, MethodError, Stepping};
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::simulate::{
    degrees_in_revolution, rigid_rotation, Crossing, Duration, EventSource, Finish, Simulation,
    SimulationError, SimulationOptions, MAX_SAMPLES_PER_REVOLUTION,
};
use nbm_runtime::{ContactLaw, DynamicModel, System};

use crate::files::{stop_flag, Folder, PartFile};
use crate::output::say;
use crate::{figures, fixed_step, model, values, Failure};

pub const USAGE: &str = "\
nbm simulate MODEL.yaml --rpm R [--revs K | --steady] [--method dopri5|gen-alpha|rk4]
                    [--rtol X] [--atol X] [--step H [--force]] [--rho-inf P] [--samples-per-rev S]
                    [--plot] [--contact bilateral|unilateral] --out DIR";

/// Runs the model from the rigid rotation at R rpm and writes the states and perturbations.
///
/// The run lasts K revolutions or until a steady state; it writes DIR/states.csv and
/// DIR/perturbations.csv and prints a summary. dopri5 and gen-alpha adapt their step to --rtol
/// and --atol unless --step fixes it; rk4 needs --step. A fixed step above the limit of the
/// model's fastest mode at the start (rk4, dopri5: its stability; gen-alpha: two steps a period)
/// is refused unless --force. The CSVs are written as the run goes, a revolution at a time, as
/// NAME.part until complete; SIGINT or SIGTERM stops the run at the end of a revolution with
/// every whole revolution written (exit status 130).
#[derive(clap::Args)]
#[command(override_usage = USAGE, after_help = model::AT_RPM)]
pub struct Args {
    /// The descriptor, every parameter given
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// Speed of the rigid rotation the run starts from, rpm
    #[arg(long, value_name = "R", value_parser = values::positive, allow_negative_numbers = true)]
    rpm: f64,
    /// Revolutions, fractions allowed
    #[arg(long, value_name = "K", default_value_t = 1.0, value_parser = values::revolutions,
          allow_negative_numbers = true, conflicts_with = "steady")]
    revs: f64,
    /// Runs to a steady state instead
    #[arg(long)]
    steady: bool,
    /// The integrator
    #[arg(long, value_enum, default_value_t = MethodName::Dopri5)]
    method: MethodName,
    /// Relative tolerance of an adaptive step
    #[arg(long, value_name = "X", default_value = "1e-6", value_parser = values::positive,
          allow_negative_numbers = true)]
    rtol: f64,
    /// Absolute tolerance of an adaptive step [default: rtol/1000]
    #[arg(long, value_name = "X", value_parser = values::positive, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// A fixed step, s; rk4 needs one
    #[arg(long, value_name = "H", value_parser = values::positive, allow_negative_numbers = true,
          required_if_eq("method", "rk4"))]
    step: Option<f64>,
    /// Runs a --step above the limit of the model's fastest mode, with a warning on stderr
    #[arg(long, requires = "step")]
    force: bool,
    /// Generalized-α's spectral radius at infinite frequency, in [0, 1] [default: 0.9]
    #[arg(long, value_name = "P", value_parser = values::finite,
          allow_negative_numbers = true)]
    rho_inf: Option<f64>,
    /// Samples written per revolution, at most 100000
    #[arg(long = "samples-per-rev", value_name = "S", default_value_t = 360,
          value_parser = values::count_in(1, MAX_SAMPLES_PER_REVOLUTION),
          allow_negative_numbers = true)]
    samples_per_revolution: usize,
    /// Also writes the figures: DIR/branch<j>.svg for every branch, DIR/branches.svg (the three
    /// branches with the largest peaks) and DIR/frequencies.svg (the frequencies against the cam
    /// angle)
    #[arg(long)]
    plot: bool,
    #[arg(long, value_name = "LAW", value_parser = values::contact_law, help = model::CONTACT_DOC)]
    contact: Option<ContactLaw>,
    /// The folder for states.csv, perturbations.csv and the figures, made if missing
    #[arg(long, value_name = "DIR", value_parser = values::folder)]
    out: String,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum MethodName {
    /// Dormand–Prince 5(4), explicit
    Dopri5,
    /// Generalized-α (Chung–Hulbert), implicit
    GenAlpha,
    /// Classical Runge–Kutta 4, explicit, at a fixed step only
    Rk4,
}

/// What the user asked for, checked.
struct Request {
    model_path: String,
    contact: Option<ContactLaw>,
    rpm: f64,
    duration: Duration,
    method: Method,
    out: String,
    samples_per_revolution: usize,
    plot: bool,
    force: bool,
}

fn describe(method: &Method) -> String {
    let stepping = |s: &Stepping, rtol: f64, atol: f64| match s {
        Stepping::Fixed(h) => format!("fixed step {h} s"),
        Stepping::Adaptive { .. } => format!("rtol {rtol:e}, atol {atol:e}"),
    };
    match method {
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

pub fn run(args: Args) -> Result<(), Failure> {
    let request = request(args)?;
    let model = model::load(&request.model_path, request.contact)?.at_rpm(request.rpm);
    let start = rigid_rotation(&model, model::rad_per_s(request.rpm));
    fixed_step::check(&model, &start, &request.method, request.force)?;
    let integrator = request
        .method
        .integrator(model.dim())
        .map_err(|e| e.to_string())?;
    let folder = Folder::lock(&request.out)?;
    simulate(&model, integrator, &request, &folder)
}

/// The checks that span several options.
fn request(args: Args) -> Result<Request, Failure> {
    let name = match args.method {
        MethodName::Dopri5 => integrate::MethodName::Dopri5,
        MethodName::GenAlpha => integrate::MethodName::GenAlpha,
        MethodName::Rk4 => integrate::MethodName::Rk4,
    };
    let method =
        Method::new(name, args.rtol, args.atol, args.step, args.rho_inf).map_err(|e| match e {
            MethodError::RhoInfWithoutGenAlpha => {
                "--rho-inf applies to --method gen-alpha only".to_string()
            }
            MethodError::RhoInfOutOfRange(rho_inf) => {
                format!("--rho-inf must lie in [0, 1], not {rho_inf}")
            }
            MethodError::Rk4WithoutStep => "--method rk4 needs --step H".to_string(),
        })?;
    Ok(Request {
        model_path: args.model,
        contact: args.contact,
        rpm: args.rpm,
        duration: model::duration(args.revs, args.steady),
        method,
        out: args.out,
        samples_per_revolution: args.samples_per_revolution,
        plot: args.plot,
        force: args.force,
    })
}

fn simulate<I: Integrator<Dyn>>(
    model: &DynamicModel,
    integrator: I,
    request: &Request,
    folder: &Folder,
) -> Result<(), Failure> {
    let speed = model::rad_per_s(request.rpm);
    let options = SimulationOptions {
        duration: request.duration,
        samples_per_revolution: request.samples_per_revolution,
        ..Default::default()
    };
    let start = rigid_rotation(model, speed);
    let mut simulation =
        Simulation::new(model, integrator, start, options).map_err(|e| e.to_string())?;
    let mut csv = Csv::create(folder)?;
    // What was computed is written whether or not the run gets to its end.
    let outcome = run_written(&mut simulation, &mut csv, stop_flag()?)?;

    say!(
        "{}: {} coordinates, {} cams; from the rigid rotation at {} rpm; {}",
        request.model_path,
        model.dof(),
        model.cams().len(),
        request.rpm,
        describe(&request.method)
    );
    let stats = simulation.integrator().stats();
    say!(
        "integrator: {} steps ({} accepted, {} rejected), {} evaluations, {} Jacobians, {} LU factorizations",
        stats.steps, stats.accepted, stats.rejected, stats.evaluations, stats.jacobians,
        stats.factorizations
    );
    match outcome {
        Ok(Some(Finish::Completed { revolutions })) => say!("ran {revolutions} revolutions"),
        Ok(Some(Finish::Steady {
            revolutions,
            deviation,
        })) => say!(
            "steady after {revolutions} revolutions (last two differ by {deviation:.2e} of their range)"
        ),
        Ok(Some(Finish::NotSteady {
            revolutions,
            deviation,
            coordinate,
        })) => say!(
            "NOT steady after {revolutions} revolutions: {} still differs by {deviation:.2e} of its range",
            model.coordinates()[coordinate]
        ),
        Ok(Some(Finish::Stopped { t, .. })) => say!("stopped by an event at t = {t} s"),
        Ok(None) | Err(_) => {}
    }
    let summary = simulation.summary();
    say!("{summary}");
    if simulation.window().len() == simulation.sample_count() {
        say!(
            "note: the summary covers the whole run, from the rigid rotation, whose followers start \
             unloaded (a contact force of 0 N at the start is that); with --revs 2 or more it \
             covers the last revolution, with --steady the steady one"
        );
    }
    // The first loss of each branch, and how many there are in all.
    let mut losses: Vec<(usize, &Crossing, usize)> = Vec::new();
    for crossing in simulation.contact_losses() {
        let branch = match crossing.source {
            EventSource::Contact { branch } | EventSource::Unilateral { branch, .. } => branch,
            EventSource::User { .. } => 0,
        };
        match losses.iter_mut().find(|(b, _, _)| *b == branch) {
            Some((_, _, count)) => *count += 1,
            None => losses.push((branch, crossing, 1)),
        }
    }
    let mut left: Vec<String> = losses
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
    // A negative contact force in the window without a located loss: the loss hid inside a step.
    left.extend(
        summary
            .branches
            .iter()
            .filter(|b| b.leaves_cam() && !losses.iter().any(|(branch, ..)| *branch == b.branch))
            .filter_map(|b| b.min_contact_force.map(|f| (b.branch, f)))
            .map(|(branch, f)| {
                format!(
                    "branch {branch} (its contact force falls to {:.1} N at {:.2}°)",
                    f.value,
                    degrees_in_revolution(f.angle)
                )
            }),
    );
    if !left.is_empty() {
        say!("followers leave their cams: {}", left.join(", "));
    }
    match summary.withheld {
        Some(why) => say!("the summary gives no verdict on contact: {why}"),
        None if left.is_empty() => say!("every follower stays on its cam"),
        None => {}
    }
    let rows = simulation.sample_count();
    let (states, perturbations) = csv.finish()?;
    say!(
        "wrote {rows} samples to {} and {}",
        states.display(),
        perturbations.display()
    );
    let outcome = outcome.map_err(|e| Failure::Runtime(format!("the simulation failed: {e}")))?;
    if outcome.is_none() {
        let state = simulation.state();
        return Err(Failure::Interrupted(format!(
            "stopped by a signal at t = {} s, {:.3} revolutions in: the files hold every sample \
             up to there",
            state.t,
            (state.q[0] - simulation.start_angle()) / std::f64::consts::TAU
        )));
    }
    if request.plot {
        let figures = figures::simulation(&simulation, model, speed, folder)?;
        for path in figures {
            say!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Runs `simulation` a revolution at a time, appending each revolution's samples to the CSVs
/// and then letting them go, so that memory stays flat and a killed run leaves every whole
/// revolution on disk. `Ok(None)`: SIGINT or SIGTERM stopped the run at a revolution's end.
fn run_written<I: Integrator<Dyn>>(
    simulation: &mut Simulation<'_, Dyn, DynamicModel, I>,
    csv: &mut Csv,
    stop: &AtomicBool,
) -> Result<Result<Option<Finish>, SimulationError>, Failure> {
    loop {
        let outcome = simulation.run_revolutions(1);
        csv.append(simulation)?;
        simulation.forget_samples_before(csv.rows);
        match outcome {
            Ok(None) if !stop.load(Ordering::SeqCst) => {}
            Ok(None) => return Ok(Ok(None)),
            Ok(Some(finish)) => return Ok(Ok(Some(finish))),
            Err(error) => return Ok(Err(error)),
        }
    }
}

/// states.csv and perturbations.csv, written as the run goes.
struct Csv {
    states: PartFile,
    perturbations: PartFile,
    /// The samples written so far.
    rows: usize,
}

impl Csv {
    fn create(folder: &Folder) -> Result<Self, Failure> {
        Ok(Csv {
            states: PartFile::create(folder.join("states.csv"))?,
            perturbations: PartFile::create(folder.join("perturbations.csv"))?,
            rows: 0,
        })
    }

    /// The samples taken since the last call (the header first).
    fn append<I: Integrator<Dyn>>(
        &mut self,
        simulation: &Simulation<'_, Dyn, DynamicModel, I>,
    ) -> Result<(), Failure> {
        let first = self.rows == 0;
        for (file, table) in [
            (&mut self.states, simulation.states_table_from(self.rows)),
            (
                &mut self.perturbations,
                simulation.perturbations_table_from(self.rows),
            ),
        ] {
            file.append(|out| {
                if first {
                    table.write_header(&mut *out)?;
                }
                table.write_rows(out)
            })?;
        }
        self.rows = simulation.sample_count();
        Ok(())
    }

    fn finish(self) -> Result<(std::path::PathBuf, std::path::PathBuf), Failure> {
        Ok((self.states.finish()?, self.perturbations.finish()?))
    }
}
