//! `nbm sweep`: one simulation per speed, in parallel; the table as CSV, the resonance curve as
//! SVG, and the speed at which each follower leaves its cam.

use std::fs::{self, File};
use std::io::BufWriter;
use std::path::Path;

use nbm_runtime::simulate::{Duration, Finish};
use nbm_runtime::sweep::{speed_sweep, SweepOptions, SweepRow};

use crate::args::Args;
use crate::{figures, model, Failure};

/// The most speeds one sweep takes.
const MAX_SPEEDS: usize = 100_000;

pub fn run(raw: &[String]) -> Result<(), Failure> {
    let args = Args::parse(raw, &["rpm", "revs", "threads", "out"], &["steady"])?;
    let path = args.single_positional("the model file MODEL.yaml")?;
    let rpms = speeds(args.text("rpm").ok_or("--rpm FROM:TO:STEP is required")?)?;
    let out = args.text("out").ok_or("--out DIR is required")?;
    let duration = args.duration(5.0)?;
    let threads = match args.value::<usize>("threads")? {
        Some(0) => return Err("--threads must be at least 1".into()),
        t => t,
    };
    let model = model::load(path)?;
    fs::create_dir_all(out).map_err(|e| format!("cannot create the output folder {out}: {e}"))?;
    let options = SweepOptions {
        duration,
        threads,
        progress: true,
        ..Default::default()
    };
    let how_long = match duration {
        Duration::Revolutions(1.0) => "1 revolution each".to_string(),
        Duration::Revolutions(k) => format!("{k} revolutions each"),
        _ => "each to its steady state".to_string(),
    };
    println!(
        "{path}: {} coordinates; {} speeds from {} to {} rpm, {how_long}, on {} threads",
        model.dof(),
        rpms.len(),
        rpms[0],
        rpms[rpms.len() - 1],
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    );
    let sweep = speed_sweep(&rpms, |rpm| Ok(model::at_rpm(&model, rpm)), &options)
        .map_err(|e| Failure::Runtime(e.to_string()))?;

    let csv = Path::new(out).join("sweep.csv");
    File::create(&csv)
        .map(BufWriter::new)
        .and_then(|file| sweep.write_csv(file))
        .map_err(|e| Failure::Runtime(format!("cannot write {}: {e}", csv.display())))?;
    let svg = Path::new(out).join("resonance.svg");
    figures::resonance(&sweep, &svg)?;

    println!(
        "{:>10}  {:<10}  {:>12}  {:>22}  {:>22}",
        "rpm", "finish", "fluctuation", "largest peak [lift]", "min contact force [N]"
    );
    for row in &sweep.rows {
        println!("{}", table_row(row));
    }
    let top = rpms[rpms.len() - 1];
    for (branch, speed) in sweep.separation_speeds() {
        match speed {
            Some(rpm) => println!("branch {branch}: the follower leaves its cam from {rpm:.2} rpm"),
            None => println!("branch {branch}: keeps contact up to {top} rpm"),
        }
    }
    println!("wrote {} and {}", csv.display(), svg.display());
    let failed = sweep.rows.iter().filter(|r| r.result.is_err()).count();
    if failed > 0 {
        return Err(Failure::Runtime(format!(
            "{failed} of {} speeds failed (see {})",
            sweep.rows.len(),
            csv.display()
        )));
    }
    Ok(())
}

/// The speeds of `FROM:TO:STEP`, TO included when it is a whole number of steps from FROM
/// within rounding.
fn speeds(text: &str) -> Result<Vec<f64>, Failure> {
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, step] = parts[..] else {
        return Err(format!("--rpm: expected FROM:TO:STEP, not {text:?}").into());
    };
    let number = |what: &str, s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("--rpm: cannot read {what} {s:?} as a number"))
    };
    let (from, to, step) = (
        number("FROM", from)?,
        number("TO", to)?,
        number("STEP", step)?,
    );
    if from <= 0.0 {
        return Err(format!("--rpm: FROM must be positive, not {from}").into());
    }
    if step <= 0.0 {
        return Err(format!("--rpm: STEP must be positive, not {step}").into());
    }
    if from > to {
        return Err(format!("--rpm: FROM ({from}) is above TO ({to})").into());
    }
    let intervals = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
    if intervals >= MAX_SPEEDS as f64 {
        return Err(format!(
            "--rpm: {text} makes more than {MAX_SPEEDS} speeds; take a larger STEP"
        )
        .into());
    }
    let count = intervals as usize + 1;
    Ok((0..count)
        .map(|k| {
            let rpm = from + k as f64 * step;
            // The last speed is TO itself when it is TO within rounding.
            if (rpm - to).abs() <= 1e-9 * step {
                to
            } else {
                rpm
            }
        })
        .collect())
}

/// One line of the short table: the worst branch's peak and contact force.
fn table_row(row: &SweepRow) -> String {
    let result = match &row.result {
        Ok(result) => result,
        Err(e) => return format!("{:>10}  failed: {e}", row.rpm),
    };
    let finish = match result.finish {
        Finish::Completed { .. } => "completed",
        Finish::Steady { .. } => "steady",
        Finish::NotSteady { .. } => "not steady",
        Finish::Stopped { .. } => "stopped",
    };
    let branches = &result.summary.branches;
    let peak = branches
        .iter()
        .filter_map(|b| {
            b.peak_follower
                .map(|p| (b.branch, p.normalized.unwrap_or(p.value).abs()))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or("-".to_string(), |(j, p)| format!("{p:.4e} (branch {j})"));
    let contact = branches
        .iter()
        .filter_map(|b| b.min_contact_force.map(|c| (b.branch, c.value)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        // + 0.0: the unloaded start's −0 prints as 0.
        .map_or("-".to_string(), |(j, f)| {
            format!("{:.2} (branch {j})", f + 0.0)
        });
    format!(
        "{:>10}  {finish:<10}  {:>12.4e}  {peak:>22}  {contact:>22}",
        row.rpm, result.summary.speed.fluctuation
    )
}

#[cfg(test)]
mod tests {
    use super::speeds;

    #[test]
    fn ranges_include_their_end_within_rounding() {
        assert_eq!(
            speeds("200:1000:200").ok().unwrap(),
            [200.0, 400.0, 600.0, 800.0, 1000.0]
        );
        let tenths = speeds("0.1:0.7:0.1").ok().unwrap();
        assert_eq!(tenths.len(), 7);
        assert_eq!(tenths[6], 0.7);
        assert_eq!(speeds("300:300:10").ok().unwrap(), [300.0]);
        assert_eq!(speeds("100:250:100").ok().unwrap(), [100.0, 200.0]);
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
    }
}
