//! The design database: every variant of every study run against it, in SQLite (bundled, no
//! server), readable by `sqlite3`, pandas and DuckDB. The schema is the README's "Design
//! database".
//!
//! Each record is committed on its own as it arrives, in WAL mode, so a study killed at any
//! point loses no finished variant; a rerun of the same study (same descriptor text, contact
//! override and options, by the same version of nbm) finds its run and skips the variants
//! already there.

use std::collections::HashMap;
use std::path::Path;

use rusqlite::{params, Connection, OptionalExtension};

use crate::grid::Variant;
use crate::study::{DecodeError, Record, Study};
use crate::VERSION;

/// A run's id in the `runs` table.
pub type RunId = i64;

/// Why the design database cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum DbError {
    #[error("{0}")]
    Sqlite(#[from] rusqlite::Error),
    #[error("{0}")]
    Decode(#[from] DecodeError),
    #[error("the database has no run {0}")]
    NoRun(RunId),
    #[error("the database has no runs yet")]
    Empty,
    #[error("cannot rank or filter by `{0}`: a metric is one of {list}", list = METRICS.join(", "))]
    Metric(String),
    #[error(
        "cannot read the condition {0:?}: expected METRIC OP NUMBER, OP one of <, <=, >, >=, ="
    )]
    Condition(String),
}

const SCHEMA: &str = "
PRAGMA journal_mode = WAL;
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY,
    model_hash TEXT NOT NULL,
    options TEXT NOT NULL,
    model_text TEXT NOT NULL,
    version TEXT NOT NULL,
    started_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    UNIQUE (model_hash, options, version)
);
CREATE TABLE IF NOT EXISTS variants (
    id INTEGER PRIMARY KEY,
    run_id INTEGER NOT NULL REFERENCES runs (id),
    key TEXT NOT NULL,
    variant_index INTEGER NOT NULL,
    rpm REAL NOT NULL,
    overrides TEXT NOT NULL,
    finish TEXT NOT NULL,
    revolutions REAL,
    speed_fluctuation REAL,
    lost_contact INTEGER NOT NULL,
    held_on_cam INTEGER NOT NULL,
    largest_peak REAL,
    largest_peak_branch INTEGER,
    min_contact REAL,
    min_contact_branch INTEGER,
    steps INTEGER NOT NULL,
    record BLOB NOT NULL,
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    UNIQUE (run_id, key)
);
CREATE TABLE IF NOT EXISTS branches (
    variant_id INTEGER NOT NULL REFERENCES variants (id),
    branch INTEGER NOT NULL,
    peak REAL,
    peak_m REAL,
    min_contact REAL,
    min_contact_deg REAL,
    leaves_deg REAL,
    PRIMARY KEY (variant_id, branch)
);
CREATE TABLE IF NOT EXISTS errors (
    id INTEGER PRIMARY KEY,
    run_id INTEGER NOT NULL REFERENCES runs (id),
    key TEXT NOT NULL,
    variant_index INTEGER NOT NULL,
    rpm REAL NOT NULL,
    overrides TEXT NOT NULL,
    message TEXT NOT NULL,
    record BLOB NOT NULL,
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    UNIQUE (run_id, key)
);
";

/// The metrics of the `variants` table a query can rank and filter by.
pub const METRICS: [&str; 8] = [
    "largest_peak",
    "min_contact",
    "speed_fluctuation",
    "revolutions",
    "rpm",
    "steps",
    "lost_contact",
    "held_on_cam",
];

/// A study's variants against what a design database holds of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Resumption {
    /// The study's run.
    pub run: RunId,
    /// The records of the variants the run holds, each with its index in the grid asked about.
    pub kept: Vec<Record>,
    /// The variants left to run, each with its index in the grid.
    pub todo: Vec<(usize, Variant)>,
}

/// An open design database.
pub struct Database {
    connection: Connection,
}

/// The usual question: the best variants of a run by one metric, subject to conditions on
/// others (each `METRIC OP NUMBER`, such as `min_contact >= 50`).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The run asked about; `None` for the latest.
    pub run: Option<RunId>,
    /// The metric ranked by, smallest first unless `largest`.
    pub by: String,
    pub largest: bool,
    pub conditions: Vec<String>,
    pub limit: usize,
}

/// A variant a query found.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryRow {
    pub run: RunId,
    pub index: i64,
    pub rpm: f64,
    /// JSON, as [`crate::Variant::overrides_json`].
    pub overrides: String,
    /// The ranked metric (NaN where the variant has none).
    pub value: f64,
    pub largest_peak: f64,
    pub min_contact: f64,
    pub speed_fluctuation: f64,
}

impl Database {
    /// Opens the database at `path`, made with its tables if missing.
    pub fn open(path: impl AsRef<Path>) -> Result<Database, DbError> {
        let connection = Connection::open(path)?;
        // Several writers (a sweep's workers, or a second sweep) wait for each other.
        connection.busy_timeout(std::time::Duration::from_secs(30))?;
        connection.execute_batch(SCHEMA)?;
        Ok(Database { connection })
    }

    /// The run of `study`: the one an earlier run of the same study by this version of nbm
    /// made, or a new one.
    pub fn run(&mut self, study: &Study) -> Result<RunId, DbError> {
        let (hash, options) = (study.model_hash(), study.options_json());
        self.connection.execute(
            "INSERT OR IGNORE INTO runs (model_hash, options, model_text, version) \
             VALUES (?1, ?2, ?3, ?4)",
            params![hash, options, study.text(), VERSION],
        )?;
        Ok(self.connection.query_row(
            "SELECT id FROM runs WHERE model_hash = ?1 AND options = ?2 AND version = ?3",
            params![hash, options, VERSION],
            |row| row.get(0),
        )?)
    }

    /// The records the run already holds, by variant key: what a rerun skips.
    pub fn done(&self, run: RunId) -> Result<HashMap<String, Record>, DbError> {
        let mut done = HashMap::new();
        for table in ["variants", "errors"] {
            let mut statement = self.connection.prepare(&format!(
                "SELECT key, record FROM {table} WHERE run_id = ?1"
            ))?;
            let rows = statement.query_map(params![run], |row| {
                Ok((row.get::<_, String>(0)?, row.get::<_, Vec<u8>>(1)?))
            })?;
            for row in rows {
                let (key, bytes) = row?;
                done.insert(key, Record::from_bytes(&bytes)?);
            }
        }
        Ok(done)
    }

    /// What the database holds of `study` for `variants` (its grid), and what is left to run.
    pub fn resume(&mut self, study: &Study, variants: &[Variant]) -> Result<Resumption, DbError> {
        let run = self.run(study)?;
        let mut done = self.done(run)?;
        let (mut kept, mut todo) = (Vec::new(), Vec::new());
        for (index, variant) in variants.iter().enumerate() {
            match done.remove(&variant.key()) {
                Some(record) => kept.push(Record { index, ..record }),
                None => todo.push((index, variant.clone())),
            }
        }
        Ok(Resumption { run, kept, todo })
    }

    /// Keeps `record` in `run`, committed before this returns. A variant already there is kept
    /// as it was.
    pub fn insert(&mut self, run: RunId, record: &Record) -> Result<(), DbError> {
        let key = record.variant.key();
        let overrides = record.variant.overrides_json();
        let bytes = record.to_bytes();
        let index = record.index as i64;
        let transaction = self.connection.transaction()?;
        match (&record.outcome, record.metrics()) {
            (Ok(result), Some(metrics)) => {
                let peak = metrics.largest_peak();
                let contact = metrics.smallest_contact();
                let inserted = transaction.execute(
                    "INSERT OR IGNORE INTO variants (run_id, key, variant_index, rpm, overrides, \
                     finish, revolutions, speed_fluctuation, lost_contact, held_on_cam, \
                     largest_peak, largest_peak_branch, min_contact, min_contact_branch, steps, \
                     record) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, \
                     ?14, ?15, ?16)",
                    params![
                        run,
                        key,
                        index,
                        record.variant.rpm,
                        overrides,
                        metrics.finish,
                        finite(metrics.revolutions),
                        finite(metrics.speed_fluctuation),
                        metrics.lost_contact,
                        metrics.held_on_cam,
                        peak.map(|p| p.1),
                        peak.map(|p| p.0 as i64),
                        contact.map(|c| c.1),
                        contact.map(|c| c.0 as i64),
                        result.stats.steps as i64,
                        bytes,
                    ],
                )?;
                if inserted == 1 {
                    let id = transaction.last_insert_rowid();
                    for b in &metrics.branches {
                        transaction.execute(
                            "INSERT INTO branches (variant_id, branch, peak, peak_m, \
                             min_contact, min_contact_deg, leaves_deg) \
                             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                            params![
                                id,
                                b.branch as i64,
                                b.peak,
                                b.peak_m,
                                b.min_contact,
                                b.min_contact_deg,
                                b.leaves_deg
                            ],
                        )?;
                    }
                }
            }
            (outcome, _) => {
                let message = outcome.as_ref().err().cloned().unwrap_or_default();
                transaction.execute(
                    "INSERT OR IGNORE INTO errors (run_id, key, variant_index, rpm, overrides, \
                     message, record) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                    params![
                        run,
                        key,
                        index,
                        record.variant.rpm,
                        overrides,
                        message,
                        bytes
                    ],
                )?;
            }
        }
        transaction.commit()?;
        Ok(())
    }

    /// The variants that answer `query`, best first.
    pub fn best(&self, query: &Query) -> Result<Vec<QueryRow>, DbError> {
        let run = match query.run {
            Some(run) => self
                .connection
                .query_row("SELECT id FROM runs WHERE id = ?1", params![run], |r| {
                    r.get(0)
                })
                .optional()?
                .ok_or(DbError::NoRun(run))?,
            None => self
                .connection
                .query_row("SELECT max(id) FROM runs", [], |r| {
                    r.get::<_, Option<i64>>(0)
                })?
                .ok_or(DbError::Empty)?,
        };
        let by = metric(&query.by)?;
        let mut filters = String::new();
        let mut bounds = Vec::new();
        for condition in &query.conditions {
            let (name, op, bound) = parse_condition(condition)?;
            filters += &format!(" AND {name} {op} ?{}", bounds.len() + 2);
            bounds.push(bound);
        }
        let order = if query.largest { "DESC" } else { "ASC" };
        let sql = format!(
            "SELECT run_id, variant_index, rpm, overrides, {by}, largest_peak, min_contact, \
             speed_fluctuation FROM variants WHERE run_id = ?1 AND {by} IS NOT NULL{filters} \
             ORDER BY {by} {order}, variant_index LIMIT {}",
            query.limit
        );
        let mut statement = self.connection.prepare(&sql)?;
        let mut values: Vec<&dyn rusqlite::ToSql> = vec![&run];
        values.extend(bounds.iter().map(|b| b as &dyn rusqlite::ToSql));
        let rows = statement.query_map(values.as_slice(), |row| {
            let number = |k: usize| row.get::<_, Option<f64>>(k).map(|x| x.unwrap_or(f64::NAN));
            Ok(QueryRow {
                run: row.get(0)?,
                index: row.get(1)?,
                rpm: row.get(2)?,
                overrides: row.get(3)?,
                value: number(4)?,
                largest_peak: number(5)?,
                min_contact: number(6)?,
                speed_fluctuation: number(7)?,
            })
        })?;
        Ok(rows.collect::<Result<_, _>>()?)
    }
}

/// SQLite keeps no NaN (it reads back as NULL): a number that is not finite is stored as NULL.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// `name` when it is one of [`METRICS`]: only those reach the SQL text.
fn metric(name: &str) -> Result<&'static str, DbError> {
    METRICS
        .iter()
        .find(|m| **m == name.trim())
        .copied()
        .ok_or_else(|| DbError::Metric(name.to_string()))
}

/// `METRIC OP NUMBER`.
fn parse_condition(text: &str) -> Result<(&'static str, &'static str, f64), DbError> {
    let bad = || DbError::Condition(text.to_string());
    // Two-character operators first, so that `<=` is not read as `<`.
    let (at, op) = ["<=", ">=", "<", ">", "="]
        .iter()
        .find_map(|op| text.find(op).map(|at| (at, *op)))
        .ok_or_else(bad)?;
    let name = metric(&text[..at])?;
    let bound: f64 = text[at + op.len()..].trim().parse().map_err(|_| bad())?;
    if !bound.is_finite() {
        return Err(bad());
    }
    Ok((name, op, bound))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions_name_a_metric_an_operator_and_a_number() {
        assert_eq!(
            parse_condition("min_contact >= 50").unwrap(),
            ("min_contact", ">=", 50.0)
        );
        assert_eq!(
            parse_condition("largest_peak<0.02").unwrap(),
            ("largest_peak", "<", 0.02)
        );
        for bad in [
            "min_contact",
            "min_contact >= fifty",
            "x >= 1",
            "min_contact >= inf",
        ] {
            assert!(parse_condition(bad).is_err(), "{bad}");
        }
        assert!(matches!(
            parse_condition("1; DROP TABLE runs >= 1"),
            Err(DbError::Metric(_))
        ));
    }
}
