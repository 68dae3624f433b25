//! `nbm simulate`: a run from the rigid rotation, written as CSV, summarized on stdout.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use nbm_jit::Engine;
use nbm_runtime::integrate::{self, Integrator, Method, MethodError, Stepping};
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::simulate::{
    degrees_in_revolution, rigid_rotation, Crossing, Duration, EventSource, Finish, Simulation,
    SimulationError, SimulationOptions, Summary, MAX_SAMPLES_PER_REVOLUTION,
};
use nbm_runtime::{ContactLaw, System};

use crate::files::{stop_flag, Folder, PartFile};
use crate::output::say;
use crate::progress::Revolutions;
use crate::{figures, fixed_step, model, summary_json, values, Failure};

pub const USAGE: &str = "\
nbm simulate MODEL.yaml --rpm R [--revs K | --steady] [--method dopri5|gen-alpha|rk4]
                    [--rtol X] [--atol X] [--step H [--force]] [--rho-inf P] [--samples-per-rev S]
                    [--keep all|steady|last:K] [--plot] [--contact bilateral|unilateral] [--no-jit]
                    --out DIR";

/// Runs the model from the rigid rotation at R rpm and writes the states and perturbations.
///
/// The run lasts K revolutions or until a steady state; it writes DIR/states.csv and
/// DIR/perturbations.csv (the revolutions --keep says, every column named with its unit),
/// prints a summary and writes it to DIR/summary.json with the options, every event and
/// impact, the model's hash and the version (docs/model.md, "Outputs"). dopri5 and gen-alpha adapt their step to --rtol
/// and --atol unless --step fixes it; rk4 needs --step. A fixed step above the limit of the
/// model's fastest mode at the start (rk4, dopri5: its stability; gen-alpha: two steps a period)
/// is refused unless --force. With --keep all the CSVs are written as the run goes, a revolution
/// at a time; otherwise the revolutions kept are written at the end, holding no more than them
/// in memory; either way as NAME.part until complete. SIGINT or SIGTERM stops the run at the end
/// of a revolution and writes what is kept (exit status 130).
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
    /// The revolutions written to the CSVs: all of them; steady, the steady revolution (the
    /// last, with --steady); or last:K, the last K whole revolutions [default: steady with
    /// --steady, else all]
    #[arg(long, value_name = "WHICH", value_parser = keep)]
    keep: Option<Keep>,
    /// Also writes the figures, each as SVG with a PNG beside it: DIR/branch<j>.svg for every
    /// branch, DIR/branches.svg (the three branches with the largest peaks) and
    /// DIR/frequencies.svg (each mode's frequency against the cam angle, followed by its shape)
    #[arg(long)]
    plot: bool,
    #[arg(long, value_name = "LAW", value_parser = values::contact_law, help = model::CONTACT_DOC)]
    contact: Option<ContactLaw>,
    /// The folder for states.csv, perturbations.csv, summary.json and the figures, made if
    /// missing
    #[arg(long, value_name = "DIR", value_parser = values::folder)]
    out: String,
    #[command(flatten)]
    evaluation: model::Evaluation,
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
    /// The command line's values, as summary.json records them.
    options: serde_json::Value,
    contact: Option<ContactLaw>,
    evaluation: model::Evaluation,
    rpm: f64,
    duration: Duration,
    method: Method,
    out: String,
    samples_per_revolution: usize,
    keep: Keep,
    plot: bool,
    force: bool,
}

/// Which revolutions the CSVs hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Keep {
    /// Every sample, written as the run goes.
    All,
    /// The steady revolution: the last one of a run to a steady state.
    Steady,
    /// The last K whole revolutions.
    Last(usize),
}

impl std::fmt::Display for Keep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Keep::All => write!(f, "all"),
            Keep::Steady => write!(f, "steady"),
            Keep::Last(k) => write!(f, "last:{k}"),
        }
    }
}

impl Keep {
    /// How many whole revolutions are kept; `None`: all of them.
    fn revolutions(self) -> Option<usize> {
        match self {
            Keep::All => None,
            Keep::Steady => Some(1),
            Keep::Last(k) => Some(k),
        }
    }
}

/// `all`, `steady` or `last:K`.
fn keep(text: &str) -> Result<Keep, String> {
    match text {
        "all" => Ok(Keep::All),
        "steady" => Ok(Keep::Steady),
        _ => {
            let count = text
                .strip_prefix("last:")
                .ok_or_else(|| "expected all, steady or last:K".to_string())?;
            match count.parse::<usize>() {
                Ok(0) => Err("last:K keeps K whole revolutions, at least 1, not 0".to_string()),
                Ok(k) => Ok(Keep::Last(k)),
                Err(_) => Err(format!(
                    "last:K takes a whole number of revolutions, not {count:?}"
                )),
            }
        }
    }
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
    let descriptor = model::Descriptor::read(&request.model_path)?;
    let model = descriptor
        .model(request.contact, request.evaluation)?
        .at_rpm(request.rpm);
    let start = rigid_rotation(&model, model::rad_per_s(request.rpm));
    fixed_step::check(&model, &start, &request.method, request.force)?;
    let integrator = request
        .method
        .integrator(model.dim())
        .map_err(|e| e.to_string())?;
    let folder = Folder::lock(&request.out)?;
    simulate(&model, &descriptor, integrator, &request, &folder)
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
    let keep =
        match (args.keep, args.steady) {
            (None, true) => Keep::Steady,
            (None, false) => Keep::All,
            (Some(Keep::Steady), false) => return Err(
                "--keep steady keeps the steady revolution of a run with --steady; --keep last:1 \
                 keeps the last revolution"
                    .into(),
            ),
            (Some(Keep::Last(k)), false) if (k as f64) > args.revs => {
                return Err(format!(
                    "--keep last:{k} needs at least {k} whole revolutions, and --revs is {}",
                    args.revs
                )
                .into())
            }
            (Some(keep), _) => keep,
        };
    let options = serde_json::json!({
        "rpm": args.rpm,
        "revs": if args.steady { None } else { Some(args.revs) },
        "steady": args.steady,
        "method": clap::ValueEnum::to_possible_value(&args.method).map(|v| v.get_name().to_string()),
        "rtol": args.rtol,
        "atol": args.atol.unwrap_or_else(|| integrate::default_atol(args.rtol)),
        "step_s": args.step,
        "rho_inf": args.rho_inf,
        "samples_per_rev": args.samples_per_revolution,
        "keep": keep.to_string(),
        "contact": args.contact.map(|law| law.as_str()),
        "force": args.force,
    });
    Ok(Request {
        model_path: args.model,
        options,
        contact: args.contact,
        evaluation: args.evaluation,
        rpm: args.rpm,
        duration: model::duration(args.revs, args.steady),
        method,
        out: args.out,
        samples_per_revolution: args.samples_per_revolution,
        keep,
        plot: args.plot,
        force: args.force,
    })
}

fn simulate<I: Integrator<Dyn>>(
    model: &Engine,
    descriptor: &model::Descriptor,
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
    let outcome = run_written(&mut simulation, &mut csv, request.keep, stop_flag()?)?;

    let cams = match model.cams().len() {
        1 => "1 cam".to_string(),
        n => format!("{n} cams"),
    };
    say!(
        "{}: {} coordinates, {cams}; from the rigid rotation at {} rpm; {}",
        request.model_path,
        model.dynamic().dof(),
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
            model.dynamic().coordinates()[coordinate]
        ),
        Ok(Some(Finish::Stopped { t, .. })) => say!("stopped by an event at t = {t:.6} s"),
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
    let written = csv.written.clone();
    let (states, perturbations) = csv.finish()?;
    let json = summary_json::write(
        folder,
        &summary_document(&simulation, descriptor, request, &outcome, &summary),
    )?;
    say!(
        "wrote {} to {} and {}, and {}",
        written_samples(&written, request.samples_per_revolution),
        states.display(),
        perturbations.display(),
        json.display()
    );
    let outcome = outcome.map_err(|e| Failure::Runtime(format!("the simulation failed: {e}")))?;
    if outcome.is_none() {
        let state = simulation.state();
        let held = match request.keep {
            Keep::All => "every sample up to there".to_string(),
            _ => written_samples(&written, request.samples_per_revolution),
        };
        return Err(Failure::Interrupted(format!(
            "stopped by a signal at t = {:.6} s, {:.3} revolutions in: the files hold {held}",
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

/// summary.json of a run (docs/model.md, "summary.json"): the head, the options, how the run
/// ended, the summary, every event and impact and the integrator's counts.
fn summary_document<I: Integrator<Dyn>>(
    simulation: &Simulation<'_, Dyn, Engine, I>,
    descriptor: &model::Descriptor,
    request: &Request,
    outcome: &Result<Option<Finish>, SimulationError>,
    summary: &Summary,
) -> serde_json::Map<String, serde_json::Value> {
    let coordinates: Vec<String> = simulation
        .coordinates()
        .iter()
        .map(|c| c.name.clone())
        .collect();
    let mut document = summary_json::head("simulate", descriptor, &coordinates);
    let (finish, error) = match outcome {
        Ok(finish) => (summary_json::value(finish), None),
        Err(error) => (serde_json::Value::Null, Some(error.to_string())),
    };
    let fields = [
        ("options", request.options.clone()),
        ("finish", finish),
        ("error", serde_json::json!(error)),
        (
            "stopped_by_signal",
            serde_json::json!(matches!(outcome, Ok(None))),
        ),
        ("summary", summary_json::value(summary)),
        ("events", summary_json::value(&simulation.crossings())),
        ("impacts", summary_json::value(&simulation.impacts())),
        (
            "integrator",
            summary_json::value(&simulation.integrator().stats()),
        ),
    ];
    for (name, value) in fields {
        document.insert(name.to_string(), value);
    }
    document
}

/// What `samples` of a run of `s` samples a revolution are: "360 samples (revolution 7)".
fn written_samples(samples: &Range<usize>, s: usize) -> String {
    let count = samples.len();
    if count == 0 {
        return "no samples (no whole revolution)".to_string();
    }
    let (first, last) = (samples.start / s, (samples.end - 1) / s);
    let revolutions = if first == last {
        format!("revolution {first}")
    } else {
        format!("revolutions {first} to {last}")
    };
    format!("{count} samples ({revolutions})")
}

/// Runs `simulation` a revolution at a time and writes the samples `keep` asks for: with
/// [`Keep::All`] it appends each revolution's samples to the CSVs and lets them go, so that a
/// killed run leaves every whole revolution on disk; otherwise it lets go of all but the last
/// revolutions it keeps, and writes those once the run has ended. Either way memory stays flat.
/// `Ok(None)`: SIGINT or SIGTERM stopped the run at a revolution's end.
fn run_written<I: Integrator<Dyn>>(
    simulation: &mut Simulation<'_, Dyn, Engine, I>,
    csv: &mut Csv,
    keep: Keep,
    stop: &AtomicBool,
) -> Result<Result<Option<Finish>, SimulationError>, Failure> {
    let s = simulation.options().samples_per_revolution;
    let progress = match simulation.options().duration {
        Duration::Revolutions(k) => Revolutions::of(k),
        Duration::SteadyState {
            tolerance,
            max_revolutions,
        } => Revolutions::to_steady(max_revolutions, tolerance),
    };
    let outcome = loop {
        let outcome = simulation.run_revolutions(1);
        progress.update(simulation.sample_count() / s, simulation.steady_deviation());
        match keep.revolutions() {
            None => {
                csv.append(simulation, csv.next..simulation.sample_count())?;
                simulation.forget_samples_before(csv.next);
            }
            Some(k) => {
                let kept = kept_samples(simulation, k, false);
                simulation.forget_samples_before(kept.start);
            }
        }
        match outcome {
            Ok(None) if !stop.load(Ordering::SeqCst) => {}
            Ok(None) => break Ok(None),
            Ok(Some(finish)) => break Ok(Some(finish)),
            Err(error) => break Err(error),
        }
    };
    if let Some(k) = keep.revolutions() {
        csv.append(simulation, kept_samples(simulation, k, outcome.is_err()))?;
    }
    Ok(outcome)
}

/// The run's samples of its last `k` whole revolutions, and after a failure (`failed`) those of
/// the revolution it failed in as well.
fn kept_samples<I: Integrator<Dyn>>(
    simulation: &Simulation<'_, Dyn, Engine, I>,
    k: usize,
    failed: bool,
) -> Range<usize> {
    let s = simulation.options().samples_per_revolution;
    let complete = simulation.sample_count() / s;
    let end = if failed {
        simulation.sample_count()
    } else {
        complete * s
    };
    complete.saturating_sub(k) * s..end
}

/// states.csv and perturbations.csv, written as the run goes or once at its end.
struct Csv {
    states: PartFile,
    perturbations: PartFile,
    /// The run's samples written so far.
    written: Range<usize>,
    /// The run's sample the next [`Csv::append`] of a run written as it goes starts from.
    next: usize,
}

impl Csv {
    fn create(folder: &Folder) -> Result<Self, Failure> {
        Ok(Csv {
            states: PartFile::create(folder.join("states.csv"))?,
            perturbations: PartFile::create(folder.join("perturbations.csv"))?,
            written: 0..0,
            next: 0,
        })
    }

    /// The run's samples `samples`, which follow those written before (the header first).
    fn append<I: Integrator<Dyn>>(
        &mut self,
        simulation: &Simulation<'_, Dyn, Engine, I>,
        samples: Range<usize>,
    ) -> Result<(), Failure> {
        let first = self.next == 0 && self.written.is_empty();
        for (file, mut table) in [
            (
                &mut self.states,
                simulation.states_table_from(samples.start),
            ),
            (
                &mut self.perturbations,
                simulation.perturbations_table_from(samples.start),
            ),
        ] {
            table.rows.truncate(samples.len());
            file.append(|out| {
                if first {
                    table.write_header(&mut *out)?;
                }
                table.write_rows(out)
            })?;
        }
        if self.written.is_empty() {
            self.written = samples.clone();
        } else {
            self.written.end = samples.end;
        }
        self.next = samples.end;
        Ok(())
    }

    fn finish(self) -> Result<(std::path::PathBuf, std::path::PathBuf), Failure> {
        Ok((self.states.finish()?, self.perturbations.finish()?))
    }
}
