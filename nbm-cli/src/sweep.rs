//! `nbm sweep`: one simulation per speed, or per value of a parameter, in parallel; the table as
//! CSV, the resonance curve as SVG, over speeds where each follower leaves its cam, and with
//! `--poincare` a Poincaré section of every variant and its bifurcation diagram.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use nbm_runtime::simulate::{coordinates_of, Duration, NamedCoordinate, MAX_REVOLUTIONS};
use nbm_runtime::sweep::{PoincareSection, Sweep, SweepRow};
use nbm_runtime::{ContactLaw, DynamicModel};
use nbm_study::{
    as_sweep, grid, Database, Record, RunOptions, Study, StudyError, StudyOptions, Variant,
};

use crate::files::{publish_with, stop_flag, Folder, PartFile};
use crate::output::{say, tell};
use crate::{figures, model, summary_json, values, Failure};

/// Revolutions of each variant when neither --revs nor --steady says.
const DEFAULT_REVOLUTIONS: f64 = 5.0;

/// The most variants one sweep takes.
const MAX_VARIANTS: usize = 100_000;

pub const USAGE: &str = "\
nbm sweep MODEL.yaml --rpm FROM:TO:STEP | --rpm R --param PATH=FROM:TO:STEP
                 [--revs K | --steady] [--poincare COORD [--keep-revs K]] [--threads T]
                 [--contact bilateral|unilateral] [--db FILE.sqlite] [--no-jit]
                 --out DIR";

/// Runs the model at every speed of a range, or at one speed for every value of a parameter, in
/// parallel.
///
/// Each run starts from the rigid rotation and lasts K revolutions or until a steady state. The
/// sweep writes DIR/sweep.csv (one row per variant), DIR/summary.json (every variant's results,
/// the options, the model's hash and the version) and DIR/resonance.svg with a PNG beside it
/// (peaks and smallest contact forces against the speed or the parameter); over speeds it prints the speed at which
/// each follower leaves its cam. Where the contact is bilateral, results past a loss of contact
/// hold the follower on its cam, which a real one would leave: the figure draws them grey and
/// dashed. With --poincare, DIR/poincare.csv and DIR/bifurcation.svg (and .png) as well. Each variant's
/// row is written as it finishes (DIR/sweep.csv.part until the sweep ends); SIGINT or SIGTERM
/// stops the sweep once the variants under way are done, with sweep.csv of those (exit status
/// 130).
#[derive(clap::Args)]
#[command(override_usage = USAGE, after_help = model::AT_RPM)]
pub struct Args {
    /// The descriptor, every parameter given
    #[arg(value_name = "MODEL.yaml")]
    model: String,
    /// The speeds, rpm: FROM to TO (included) by STEP, at most 100000 of them; one speed R with
    /// --param
    #[arg(long, value_name = "FROM:TO:STEP", value_parser = speeds, allow_hyphen_values = true)]
    rpm: Speeds,
    /// Sweeps a parameter instead, named by its keys under `params` (e.g. branch.main.mass,
    /// branches.3.main.closing.force; a number picks a branch or a list entry), from FROM to TO
    /// (included) by STEP
    #[arg(long, value_name = "PATH=FROM:TO:STEP", value_parser = parameter,
          allow_hyphen_values = true)]
    param: Option<Parameter>,
    /// Revolutions at each speed, fractions allowed; unless given (or --steady), a note on
    /// stderr, the table and summary.json say that 5 may not have settled the motion [default: 5]
    #[arg(long, value_name = "K", value_parser = values::revolutions,
          allow_negative_numbers = true, conflicts_with = "steady")]
    revs: Option<f64>,
    /// Runs each speed to a steady state instead
    #[arg(long)]
    steady: bool,
    /// Records the coordinate COORD (a coordinate's name: phi0, phi1, y1, ...) and its rate
    /// where the motor angle crosses each multiple of 2π, on --keep-revs revolutions run after
    /// the --revs (whole revolutions) or the steady state; writes DIR/poincare.csv and the
    /// bifurcation diagram DIR/bifurcation.svg
    #[arg(long, value_name = "COORD")]
    poincare: Option<String>,
    /// Revolutions kept for --poincare, one point each
    #[arg(long, value_name = "K", default_value_t = PoincareSection::DEFAULT_REVOLUTIONS,
          value_parser = values::count_in(1, MAX_REVOLUTIONS), allow_negative_numbers = true,
          requires = "poincare")]
    keep_revs: usize,
    /// Threads, at most 4 a core [default: one per core]
    #[arg(long, value_name = "T", value_parser = values::threads, allow_negative_numbers = true)]
    threads: Option<usize>,
    #[arg(long, value_name = "LAW", value_parser = values::contact_law, help = model::CONTACT_DOC)]
    contact: Option<ContactLaw>,
    /// Also keeps every variant in the SQLite design database FILE (made if missing) as it
    /// finishes; the same sweep run again against it skips the variants already there, so a
    /// sweep stopped by SIGINT, SIGTERM or even SIGKILL loses no finished variant (README,
    /// "Design database")
    #[arg(long, value_name = "FILE.sqlite")]
    db: Option<String>,
    /// The folder for sweep.csv, summary.json, resonance.svg/.png and with --poincare
    /// poincare.csv and bifurcation.svg/.png, made if missing
    #[arg(long, value_name = "DIR", value_parser = values::folder)]
    out: String,
    #[command(flatten)]
    evaluation: model::Evaluation,
}

/// The speeds of a sweep, in rpm, ascending.
#[derive(Clone)]
struct Speeds(Vec<f64>);

/// A parameter to sweep: its path under `params` and its values, ascending.
#[derive(Clone)]
struct Parameter {
    path: String,
    values: Vec<f64>,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let Args {
        model: path,
        rpm: Speeds(rpms),
        param,
        revs,
        steady,
        poincare,
        keep_revs,
        threads,
        contact,
        db,
        out,
        evaluation,
    } = args;
    let duration = model::duration(revs.unwrap_or(DEFAULT_REVOLUTIONS), steady);
    let descriptor = model::Descriptor::read(&path)?;
    let base = descriptor.dynamic(contact)?;
    let section = poincare
        .map(|name| section(&base, &path, &name, keep_revs, duration))
        .transpose()?;
    let options = StudyOptions {
        duration,
        poincare: section.as_ref().map(|s| s.section),
        ..StudyOptions::default()
    };
    let study = descriptor.study(contact, options, evaluation)?;
    let model = study.model();
    let (parameter, params) = match (param, &rpms[..]) {
        (Some(Parameter { path, values }), &[_]) => (path.clone(), vec![(path, values)]),
        (Some(_), _) => {
            return Err(Failure::Usage(
                "with --param, --rpm is the one speed of every variant (--rpm R)".to_string(),
            ))
        }
        (None, _) => ("rpm".to_string(), Vec::new()),
    };
    let variants = grid(&rpms, &params).map_err(|e| Failure::Usage(e.to_string()))?;
    let folder = Folder::lock(&out)?;
    let mut how_long = match duration {
        Duration::Revolutions(1.0) => "1 revolution each".to_string(),
        Duration::Revolutions(k) => format!("{k} revolutions each"),
        _ => "each to its steady state".to_string(),
    };
    if let Some(section) = &section {
        how_long += &format!(
            ", then {keep_revs} more for the Poincaré section of {}",
            section.coordinate.name
        );
    }
    let how = RunOptions {
        threads,
        progress: true,
    };
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    match &params[..] {
        [(key, values)] => say!(
            "{path}: {} coordinates; {key} from {} to {} in {} values at {} rpm, {how_long}, on \
             {threads} threads",
            model.dof(),
            shown(values[0]),
            shown(values[values.len() - 1]),
            values.len(),
            shown(rpms[0]),
        ),
        _ if rpms.len() == 1 => say!(
            "{path}: {} coordinates; at {} rpm, {how_long}, on {threads} threads",
            model.dof(),
            shown(rpms[0]),
        ),
        _ => say!(
            "{path}: {} coordinates; {} speeds from {} to {} rpm, {how_long}, on {threads} threads",
            model.dof(),
            rpms.len(),
            shown(rpms[0]),
            shown(rpms[rpms.len() - 1]),
        ),
    }
    let stop = stop_flag()?;
    let finished = Finished::create(&folder, &parameter, model.layout().branch_count())?;
    let unsettled = (revs.is_none() && !steady)
        .then(|| format!("not steady: {DEFAULT_REVOLUTIONS} revolutions from the rigid rotation"));
    if unsettled.is_some() {
        tell!(
            "note: each variant runs {DEFAULT_REVOLUTIONS} revolutions from the rigid rotation, \
             which may not have settled (a transient's peaks can differ from the steady ones by \
             tens of per cent): --steady runs each to its steady state, --revs K says how long"
        );
    }
    let records = match &db {
        Some(db) => run_into(&study, &variants, &how, db, stop, &finished)?,
        None => study
            .run_all(&indexed(&variants), &how, stop, |record| {
                finished.add(record, stop)
            })
            .map_err(|e| Failure::Runtime(e.to_string()))?,
    };
    let sweep = as_sweep(&parameter, &records);
    print_table(&sweep, unsettled.as_deref());
    finished.check()?;

    let csv = folder.join("sweep.csv");
    let svg = folder.join("resonance.svg");
    publish_with(&csv, |out| sweep.write_csv(out))?;
    let options = serde_json::json!({
        "rpm": rpms,
        "param": params.first().map(|(path, values)| serde_json::json!({
            "path": path,
            "values": values,
        })),
        "revs": if steady { None } else { Some(revs.unwrap_or(DEFAULT_REVOLUTIONS)) },
        "revs_given": revs.is_some(),
        "steady": steady,
        "poincare": section.as_ref().map(|s| serde_json::json!({
            "coordinate": s.coordinate.name,
            "keep_revs": s.section.revolutions,
        })),
        "threads": threads,
        "contact": contact.map(|law| law.as_str()),
        "db": db,
    });
    let head = summary_json::head("sweep", &descriptor, &coordinate_names(model));
    let document = sweep_document(head, options, &sweep, variants.len(), unsettled.as_deref());
    let json = summary_json::write(&folder, &document)?;
    if records.len() < variants.len() {
        let kept = db.map_or_else(String::new, |db| {
            format!(", each also kept in {db}: the same command again runs the rest")
        });
        return Err(Failure::Interrupted(format!(
            "stopped by a signal with {} of {} variants done: {} holds them{kept}",
            records.len(),
            variants.len(),
            csv.display()
        )));
    }
    if sweep.rows.iter().all(|row| row.result.is_err()) {
        // Nothing to draw: the failures are what to report.
        return all_rows_ran(&sweep, &csv);
    }
    let resonance = figures::resonance(&sweep, &svg)?;
    if params.is_empty() {
        let top = rpms[rpms.len() - 1];
        for (branch, speed) in sweep.separation_speeds() {
            match speed {
                Some(rpm) => {
                    say!("branch {branch}: the follower leaves its cam from {rpm:.2} rpm")
                }
                None => say!("branch {branch}: keeps contact up to {top} rpm"),
            }
        }
    }
    let mut written = vec![csv.clone(), json];
    written.extend(resonance);
    if let Some(db) = db {
        written.push(PathBuf::from(db));
    }
    write_section_and_notes(&sweep, section.as_ref(), &folder, written)?;
    all_rows_ran(&sweep, &csv)
}

/// Each variant with its index in the grid.
fn indexed(variants: &[Variant]) -> Vec<(usize, Variant)> {
    variants.iter().cloned().enumerate().collect()
}

/// The rows of the variants as they finish, in DIR/sweep.csv.part: what a sweep killed outright
/// leaves (one stopped by a signal writes sweep.csv of what it did).
struct Finished {
    file: Mutex<PartFile>,
    /// The sweep's shape (no rows), which formats each row.
    table: Sweep<String>,
    branches: Vec<usize>,
    /// The first failed write, which stops the sweep.
    failure: Mutex<Option<Failure>>,
}

impl Finished {
    fn create(folder: &Folder, parameter: &str, branches: usize) -> Result<Self, Failure> {
        let table = as_sweep(parameter, &[]);
        let branches: Vec<usize> = (1..=branches).collect();
        let mut file = PartFile::create(folder.join("sweep.csv"))?;
        file.append(|out| writeln!(out, "{}", table.csv_header(&branches)))?;
        Ok(Finished {
            file: Mutex::new(file),
            table,
            branches,
            failure: Mutex::new(None),
        })
    }

    /// Appends the row of `record`; a failure to write stops the sweep (`stop`).
    fn add(&self, record: &Record, stop: &AtomicBool) {
        let row = as_sweep(&self.table.parameter, std::slice::from_ref(record));
        let line = self.table.csv_line(&row.rows[0], &self.branches);
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(failure) = file.append(|out| writeln!(out, "{line}")) {
            let mut first = self.failure.lock().unwrap_or_else(|e| e.into_inner());
            first.get_or_insert(failure);
            stop.store(true, Ordering::SeqCst);
        }
    }

    /// The first failed write, if any.
    fn check(&self) -> Result<(), Failure> {
        match self
            .failure
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
        {
            Some(failure) => Err(failure),
            None => Ok(()),
        }
    }
}

/// Runs the variants the design database at `db` does not hold yet, keeping each as it
/// finishes, and gives every variant's record from the run and the database. SIGINT or SIGTERM
/// (`stop`) stops the sweep once the variants under way are done and kept: a rerun finishes it.
fn run_into(
    study: &Study,
    variants: &[Variant],
    how: &RunOptions,
    db: &str,
    stop: &AtomicBool,
    finished: &Finished,
) -> Result<Vec<Record>, Failure> {
    let failed = |e: &dyn std::fmt::Display| Failure::Runtime(format!("design database {db}: {e}"));
    let mut database = Database::open(db).map_err(|e| failed(&e))?;
    let resumption = database.resume(study, variants).map_err(|e| failed(&e))?;
    say!(
        "{db}: run {}, {} of {} variants already there",
        resumption.run,
        resumption.kept.len(),
        variants.len()
    );
    let done = |record: &Record| finished.add(record, stop);
    match study.run_resumed(resumption, how, stop, database, done) {
        Ok(resumed) => Ok(resumed.records),
        Err(StudyError::Database(e)) => Err(failed(&e)),
        Err(e) => Err(Failure::Runtime(e.to_string())),
    }
}

/// The Poincaré section asked for, with its coordinate.
struct Section {
    section: PoincareSection,
    coordinate: NamedCoordinate,
}

/// `--poincare NAME --keep-revs K` on `model`.
fn section(
    model: &DynamicModel,
    path: &str,
    name: &str,
    revolutions: usize,
    duration: Duration,
) -> Result<Section, Failure> {
    if matches!(duration, Duration::Revolutions(k) if k.fract() != 0.0) {
        return Err(Failure::Usage(
            "with --poincare, --revs must be whole revolutions: the section is at whole \
             revolutions of the motor"
                .to_string(),
        ));
    }
    let coordinates = coordinates_of(model);
    let Some(index) = coordinates.iter().position(|c| c.name == name) else {
        let names: Vec<&str> = coordinates.iter().map(|c| c.name.as_str()).collect();
        return Err(Failure::Usage(format!(
            "--poincare: {path} has no coordinate {name:?}; its coordinates are {}",
            names.join(", ")
        )));
    };
    Ok(Section {
        section: PoincareSection {
            coordinate: index,
            revolutions,
        },
        coordinate: coordinates[index].clone(),
    })
}

/// What every sweep does last: the Poincaré section's files, what the loss of contact means for
/// the results, and the files written.
fn write_section_and_notes<E>(
    sweep: &Sweep<E>,
    section: Option<&Section>,
    folder: &Folder,
    mut written: Vec<PathBuf>,
) -> Result<(), Failure> {
    if let Some(section) = section {
        let csv = folder.join("poincare.csv");
        publish_with(&csv, |out| {
            sweep.write_poincare_csv(&section.coordinate, out)
        })?;
        let svg = folder.join("bifurcation.svg");
        let figure = figures::bifurcation(sweep, &section.coordinate, &svg)?;
        written.push(csv);
        written.extend(figure);
    }
    if let Some(note) = contact_note(sweep) {
        say!("{note}");
    }
    let written: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    say!("wrote {}", written.join(", "));
    Ok(())
}

/// What the variants that lost contact stand for, if any did.
fn contact_note<E>(sweep: &Sweep<E>) -> Option<String> {
    let results = sweep.rows.iter().filter_map(|r| r.result.as_ref().ok());
    let lost = results.clone().filter(|r| r.lost_contact()).count();
    let held = results.filter(|r| r.held_on_cam()).count();
    let of = sweep.rows.len();
    if held > 0 {
        Some(format!(
            "{held} of {of} variants lose contact and are non-physical past it: the bilateral \
             contact holds each follower on its cam, where the real one would lift off (grey in \
             the figures)"
        ))
    } else if lost > 0 {
        Some(format!(
            "{lost} of {of} variants lose contact: their followers lift off and land again, as \
             their contact laws let them"
        ))
    } else {
        None
    }
}

/// The names of `model`'s coordinates.
fn coordinate_names(model: &DynamicModel) -> Vec<String> {
    coordinates_of(model).into_iter().map(|c| c.name).collect()
}

/// summary.json of a sweep (docs/model.md, "summary.json"): `head`, the options, whether the
/// variants may not have settled, how many were asked for and done, each variant's result (its
/// finish, summary, integrator counts and Poincaré points, or its error) and over speeds each
/// branch's separation speed.
fn sweep_document(
    mut document: serde_json::Map<String, serde_json::Value>,
    options: serde_json::Value,
    sweep: &Sweep<String>,
    asked: usize,
    unsettled: Option<&str>,
) -> serde_json::Map<String, serde_json::Value> {
    let variants: Vec<serde_json::Value> = sweep
        .rows
        .iter()
        .map(|row| {
            let (result, error) = match &row.result {
                Ok(result) => (summary_json::value(result), None),
                Err(e) => (serde_json::Value::Null, Some(e.to_string())),
            };
            serde_json::json!({
                "rpm": row.rpm,
                "value": row.value,
                "lost_contact": row.result.as_ref().ok().map(|r| r.lost_contact()),
                "held_on_cam": row.result.as_ref().ok().map(|r| r.held_on_cam()),
                "result": result,
                "error": error,
            })
        })
        .collect();
    let separations: Option<Vec<serde_json::Value>> = (sweep.parameter == "rpm").then(|| {
        sweep
            .separation_speeds()
            .into_iter()
            .map(|(branch, rpm)| serde_json::json!({ "branch": branch, "rpm": rpm }))
            .collect()
    });
    let fields = [
        ("options", options),
        ("parameter", serde_json::json!(sweep.parameter)),
        (
            "may_not_have_settled",
            serde_json::json!(unsettled.is_some()),
        ),
        ("note", serde_json::json!(unsettled)),
        ("variants_asked", serde_json::json!(asked)),
        ("variants_done", serde_json::json!(sweep.rows.len())),
        ("variants", serde_json::json!(variants)),
        ("separation_speeds", serde_json::json!(separations)),
    ];
    for (name, value) in fields {
        document.insert(name.to_string(), value);
    }
    document
}

/// Prints the short table, a row per variant, under the note `unsettled` when the variants may
/// not have settled.
fn print_table<E: std::fmt::Display>(sweep: &Sweep<E>, unsettled: Option<&str>) {
    if let Some(note) = unsettled {
        say!("{note}");
    }
    say!(
        "{:>10}  {:<10}  {:>12}  {:>22}  {:>22}",
        sweep.parameter,
        "finish",
        "fluctuation",
        "largest peak [lift]",
        "min contact force [N]"
    );
    for row in &sweep.rows {
        say!("{}", table_row(row));
    }
}

/// The sweep's failure when any variant failed (their errors are in the CSV).
fn all_rows_ran<E>(sweep: &Sweep<E>, csv: &Path) -> Result<(), Failure> {
    let failed = sweep.rows.iter().filter(|r| r.result.is_err()).count();
    if failed > 0 {
        return Err(Failure::Runtime(format!(
            "{failed} of {} variants failed (see {})",
            sweep.rows.len(),
            csv.display()
        )));
    }
    Ok(())
}

/// `PATH=FROM:TO:STEP`.
fn parameter(text: &str) -> Result<Parameter, String> {
    let (path, range) = text
        .split_once('=')
        .ok_or_else(|| "expected PATH=FROM:TO:STEP".to_string())?;
    if path.trim().is_empty() {
        return Err("the parameter's PATH is empty".to_string());
    }
    Ok(Parameter {
        path: path.trim().to_string(),
        values: values(range)?,
    })
}

/// The speeds of `FROM:TO:STEP` (see [`values()`]), or the one speed `R`; every one positive.
fn speeds(text: &str) -> Result<Speeds, String> {
    let (speeds, first) = match text.trim().parse::<f64>() {
        Ok(rpm) => (vec![rpm], "R"),
        Err(_) => (values(text)?, "FROM"),
    };
    match speeds[0] {
        rpm if rpm > 0.0 && rpm.is_finite() => Ok(Speeds(speeds)),
        rpm => Err(format!("{first} must be positive, not {rpm}")),
    }
}

/// The values of `FROM:TO:STEP`, TO included when it is a whole number of steps from FROM
/// within rounding.
fn values(text: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, step] = parts[..] else {
        return Err("expected FROM:TO:STEP".to_string());
    };
    let number = |what: &str, s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("cannot read {what} {s:?} as a number"))
    };
    let (from, to, step) = (
        number("FROM", from)?,
        number("TO", to)?,
        number("STEP", step)?,
    );
    if step <= 0.0 {
        return Err(format!("STEP must be positive, not {step}"));
    }
    if from > to {
        return Err(format!("FROM ({from}) is above TO ({to})"));
    }
    let intervals = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
    if intervals >= MAX_VARIANTS as f64 {
        return Err(format!(
            "makes more than {MAX_VARIANTS} values; take a larger STEP"
        ));
    }
    let count = intervals as usize + 1;
    Ok((0..count)
        .map(|k| {
            let value = from + k as f64 * step;
            // The last value is TO itself when it is TO within rounding.
            if (value - to).abs() <= 1e-9 * step {
                to
            } else {
                value
            }
        })
        .collect())
}

/// One line of the short table: the worst branch's peak and contact force.
fn table_row<E: std::fmt::Display>(row: &SweepRow<E>) -> String {
    let result = match &row.result {
        Ok(result) => result,
        Err(e) => return format!("{:>10}  failed: {e}", shown(row.value)),
    };
    let metrics = result.metrics();
    let peak = metrics
        .largest_peak()
        .map_or("-".to_string(), |(j, p)| format!("{p:.4e} (branch {j})"));
    let contact = metrics
        .smallest_contact()
        // + 0.0: the unloaded start's −0 prints as 0.
        .map_or("-".to_string(), |(j, f)| {
            format!("{:.2} (branch {j})", f + 0.0)
        });
    let finish = metrics.finish.replace('_', " ");
    format!(
        "{:>10}  {finish:<10}  {:>12.4e}  {peak:>22}  {contact:>22}",
        shown(row.value),
        metrics.speed_fluctuation
    )
}

/// A value as written in the grid, or in exponent form where its digits would run on.
fn shown(x: f64) -> String {
    if x == 0.0 || (1e-4..1e9).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::{parameter, speeds};

    #[test]
    fn ranges_include_their_end_within_rounding() {
        assert_eq!(
            speeds("200:1000:200").ok().unwrap().0,
            [200.0, 400.0, 600.0, 800.0, 1000.0]
        );
        let tenths = speeds("0.1:0.7:0.1").ok().unwrap().0;
        assert_eq!(tenths.len(), 7);
        assert_eq!(tenths[6], 0.7);
        assert_eq!(speeds("300:300:10").ok().unwrap().0, [300.0]);
        assert_eq!(speeds("100:250:100").ok().unwrap().0, [100.0, 200.0]);
        for bad in [
            "1:2",
            "1:2:3:4",
            "a:2:1",
            "100:200:0",
            "100:200:-5",
            "300:200:10",
            "0:100:10",
            "1:1e9:1",
        ] {
            assert!(speeds(bad).is_err(), "{bad}");
        }
        assert_eq!(speeds("600").ok().unwrap().0, [600.0]);
        assert!(speeds("-600").is_err());
    }

    #[test]
    fn a_parameter_is_a_path_and_a_range_of_any_sign() {
        let phase = parameter("branches.2.cam.phase_deg=-90:90:90")
            .ok()
            .unwrap();
        assert_eq!(phase.path, "branches.2.cam.phase_deg");
        assert_eq!(phase.values, [-90.0, 0.0, 90.0]);
        for bad in [
            "branch.main.mass",
            "=1:2:1",
            "branch.main.mass=1:2",
            "x=2:1:1",
        ] {
            assert!(parameter(bad).is_err(), "{bad}");
        }
    }
}
