//! `nbm query`: the best variants kept in a design database, by one metric, subject to
//! conditions on others.

use std::path::Path;

use nbm_study::{Database, DbError, Query};

use crate::output::say;
use crate::{values, Failure};

pub const USAGE: &str = "\
nbm query FILE.sqlite [--by METRIC] [--largest] [--where \"METRIC OP NUMBER\" ...] [--top N]
                 [--run ID]";

/// Lists the best variants of a sweep kept in a design database (`nbm sweep --db`).
///
/// Ranks the variants of the latest run (or of --run) by a metric, smallest first, keeping
/// those that meet every --where condition: for example the smallest peak perturbation with a
/// contact force of at least 50 N is `--by largest_peak --where "min_contact >= 50"`. The
/// metrics are largest_peak (relative to the lift where there is one), min_contact (N),
/// speed_fluctuation, revolutions, rpm, steps, lost_contact and held_on_cam (0 or 1). For any
/// other question, the database is plain SQLite (README, "Design database").
#[derive(clap::Args)]
#[command(override_usage = USAGE)]
pub struct Args {
    /// The design database
    #[arg(value_name = "FILE.sqlite")]
    database: String,
    /// The metric to rank by
    #[arg(long, value_name = "METRIC", default_value = "largest_peak")]
    by: String,
    /// Ranks the largest first
    #[arg(long)]
    largest: bool,
    /// A condition every variant listed meets, METRIC OP NUMBER with OP one of <, <=, >, >=, =;
    /// may be repeated
    #[arg(long = "where", value_name = "CONDITION")]
    conditions: Vec<String>,
    /// How many variants to list
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = values::at_least(1),
          allow_negative_numbers = true)]
    top: usize,
    /// The run (its id in the `runs` table) [default: the latest]
    #[arg(long, value_name = "ID")]
    run: Option<i64>,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let path = &args.database;
    if !Path::new(path).is_file() {
        return Err(Failure::Usage(format!("{path}: no such design database")));
    }
    let database = Database::open(path).map_err(|e| Failure::Runtime(format!("{path}: {e}")))?;
    let query = Query {
        run: args.run,
        by: args.by,
        largest: args.largest,
        conditions: args.conditions,
        limit: args.top,
    };
    let rows = database.best(&query).map_err(|e| match e {
        DbError::Sqlite(_) | DbError::Decode(_) => Failure::Runtime(format!("{path}: {e}")),
        _ => Failure::Usage(format!("{path}: {e}")),
    })?;
    if rows.is_empty() {
        say!("no variant meets the conditions");
        return Ok(());
    }
    say!(
        "{:>4}  {:>7}  {:>10}  {:>14}  {:>14}  {:>14}  {:>14}  overrides",
        "run",
        "variant",
        "rpm",
        query.by,
        "largest_peak",
        "min_contact",
        "fluctuation"
    );
    for row in rows {
        say!(
            "{:>4}  {:>7}  {:>10}  {:>14.6e}  {:>14.6e}  {:>14.3}  {:>14.6e}  {}",
            row.run,
            row.index,
            row.rpm,
            row.value,
            row.largest_peak,
            row.min_contact,
            row.speed_fluctuation,
            row.overrides
        );
    }
    Ok(())
}
