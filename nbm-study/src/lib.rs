//! Design studies: a grid of variants of one descriptor (speeds × parameter overrides), each run
//! from the rigid rotation as a sweep runs it, in parallel on every core or on any distributed
//! engine, and kept in a SQLite design database that a rerun resumes.
//!
//! A variant is plain data (a speed and overrides by parameter path), and so is its result (a
//! [`Record`], which encodes to bytes): a study can be shipped to another process or machine as
//! the descriptor's text, its options and the variants, and its records come back as bytes. Each
//! variant's run is deterministic, so the same grid gives the same records, to the bit, whoever
//! runs it and in whatever order.
//!
//! ```no_run
//! use nbm_study::{grid, Database, Study, StudyOptions};
//! use std::sync::atomic::AtomicBool;
//!
//! let text = std::fs::read_to_string("examples/models/camshaft16.yaml")?;
//! let study = Study::new(&text, None, StudyOptions::default())?;
//! let variants = grid(&[600.0, 800.0], &[("branch.main.mass".into(), vec![0.3, 0.35])])?;
//! // Run the variants the database does not hold yet, keeping each as it finishes.
//! let mut db = Database::open("study.sqlite")?;
//! let resumption = db.resume(&study, &variants)?;
//! let resumed = study.run_resumed(resumption, &Default::default(), &AtomicBool::new(false), db, |_| {})?;
//! assert!(resumed.complete && resumed.records.len() == variants.len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod db;
mod grid;
mod study;
mod table;

pub use db::{Database, DbError, Query, QueryRow, Resumption, RunId, METRICS};
pub use grid::{grid, GridError, Variant, MAX_VARIANTS};
pub use study::{
    as_sweep, lift_tables, model_hash, DecodeError, Outcome, Record, Resumed, RunOptions, Study,
    StudyError, StudyOptions,
};
pub use table::{table, Cells, Column};

/// The version of nbm that ran a study, recorded with its results.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
