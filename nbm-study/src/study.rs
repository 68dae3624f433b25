//! A study: one descriptor, how each variant runs, and the records its variants give.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use nbm_core::file::read_lift_table;
use nbm_core::yaml::{self, with_param};
use nbm_jit::Engine;
use nbm_runtime::simulate::Duration;
use nbm_runtime::sweep::{parallel, run_variant, PoincareSection, SweepError, SweepOptions};
use nbm_runtime::sweep::{Sweep, SweepRow, VariantError, VariantMetrics, VariantResult};
use nbm_runtime::{ContactLaw, DynamicModel, LiftTables, LoadError};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::db::{Database, DbError, Resumption};
use crate::grid::Variant;

/// The SHA-256, in hex, of a descriptor's text followed by each of its lift tables' (each after a
/// NUL byte, in the order of their paths; [`lift_tables`]): which model a result belongs to,
/// wherever the files lie (the design database's `model_hash`, and that of the command line's
/// summary.json). A descriptor that names no lift table has the hash of its text.
pub fn model_hash(text: &str, lift_tables: &BTreeMap<PathBuf, String>) -> String {
    let mut hash = Sha256::new();
    hash.update(text.as_bytes());
    for table in lift_tables.values() {
        hash.update([0]);
        hash.update(table.as_bytes());
    }
    hash.finalize()
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}

/// How every variant of a study runs: what makes its results, so part of a run's identity in a
/// design database.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyOptions {
    /// Revolutions from the rigid rotation, or to a steady state.
    pub duration: Duration,
    pub samples_per_revolution: usize,
    /// DOPRI5's relative tolerance (atol: `integrate::default_atol`).
    pub rtol: f64,
    /// A Poincaré section to record in every variant, or none.
    pub poincare: Option<PoincareSection>,
}

impl Default for StudyOptions {
    /// A sweep's defaults (`SweepOptions::default`).
    fn default() -> Self {
        let sweep = SweepOptions::default();
        StudyOptions {
            duration: sweep.duration,
            samples_per_revolution: sweep.samples_per_revolution,
            rtol: sweep.rtol,
            poincare: sweep.poincare,
        }
    }
}

/// How a study is run here, which does not change its results. By default on one thread per
/// core, without a progress bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Worker threads; `None` for one per core.
    pub threads: Option<usize>,
    /// Whether to draw a progress bar (only ever on a terminal).
    pub progress: bool,
}

/// A descriptor, with every parameter given, and how its variants run.
#[derive(Clone, Debug)]
pub struct Study {
    text: String,
    /// The descriptor's folder, which the paths of its lift tables start from; None for text.
    folder: Option<PathBuf>,
    /// The lift table files the descriptor names, read once with it, by their paths: every
    /// variant is built from these texts, wherever it runs.
    lift_tables: BTreeMap<PathBuf, String>,
    contact: Option<ContactLaw>,
    options: StudyOptions,
    /// The descriptor's model, interpreted or compiled ([`Study::with_jit`]): every variant's
    /// model runs on it.
    engine: Engine,
}

/// What one variant gave: its result, or why it has none (a bad override, a descriptor the
/// override made invalid, or a failed run), as the message the command line prints.
pub type Outcome = Result<VariantResult, String>;

/// One variant and its outcome; `index` is its place in the grid it came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub index: usize,
    pub variant: Variant,
    pub outcome: Outcome,
}

/// Bytes that are not a record.
#[derive(Debug, thiserror::Error)]
#[error("not a study record: {0}")]
pub struct DecodeError(#[from] postcard::Error);

impl Record {
    /// The record as bytes, every number to the bit: what a worker sends back.
    pub fn to_bytes(&self) -> Vec<u8> {
        postcard::to_stdvec(self).expect("a record has no type postcard cannot write")
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Record, DecodeError> {
        Ok(postcard::from_bytes(bytes)?)
    }

    /// The figures of merit of a variant that ran.
    pub fn metrics(&self) -> Option<VariantMetrics> {
        self.outcome.as_ref().ok().map(VariantResult::metrics)
    }
}

/// Why a study run into a design database stopped short of its variants.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A record could not be kept; the study stopped there.
    #[error("{0}")]
    Database(#[from] DbError),
}

/// What a resumed study gave: every variant's record that exists, in grid order.
#[derive(Clone, Debug, PartialEq)]
pub struct Resumed {
    pub records: Vec<Record>,
    /// Whether every variant has its record: false when the study was stopped.
    pub complete: bool,
}

/// `records` as the rows of a sweep over `parameter` (`rpm` for a sweep over speed, else the
/// path of the records' first override, whose value each row takes), for what a sweep gives:
/// its CSV, figures and separation speeds.
pub fn as_sweep(parameter: &str, records: &[Record]) -> Sweep<String> {
    let rows = records
        .iter()
        .map(|record| SweepRow {
            rpm: record.variant.rpm,
            value: match parameter {
                "rpm" => record.variant.rpm,
                _ => record
                    .variant
                    .overrides
                    .first()
                    .map_or(f64::NAN, |&(_, value)| value),
            },
            result: record.outcome.clone().map_err(VariantError::Build),
        })
        .collect();
    Sweep {
        parameter: parameter.to_string(),
        rows,
    }
}

/// The lift table files that the descriptor `text`, whose file is in `folder`, names, by path,
/// with their texts: what, besides the descriptor, its model is made of.
pub fn lift_tables(text: &str, folder: &Path) -> Result<BTreeMap<PathBuf, String>, LoadError> {
    let files = yaml::load_in(text, Some(folder))
        .map_err(LoadError::Source)?
        .lift_tables;
    let mut tables = BTreeMap::new();
    for path in files {
        // The load above read each file: one that cannot be read now changed meanwhile.
        let table = read_lift_table(&path).map_err(|e| LoadError::Structure(e.to_string()))?;
        tables.insert(path, table);
    }
    Ok(tables)
}

/// Where a study's models read their lift tables: the texts read with the descriptor.
fn tables<'a>(folder: Option<&'a Path>, texts: &'a BTreeMap<PathBuf, String>) -> LiftTables<'a> {
    match folder {
        Some(folder) => LiftTables::Texts { folder, texts },
        None => LiftTables::Unavailable,
    }
}

impl Study {
    /// The study of `text` under `options`, every contact under `contact` when given; the
    /// descriptor's errors as `DynamicModel` gives them.
    pub fn new(
        text: &str,
        contact: Option<ContactLaw>,
        options: StudyOptions,
    ) -> Result<Study, LoadError> {
        Self::with_lift_tables(text, None, BTreeMap::new(), contact, options)
    }

    /// [`Study::new`] for a descriptor whose file is in `folder`, its lift table files
    /// (`table: { file }`) read from there now, once.
    pub fn in_folder(
        text: &str,
        folder: &Path,
        contact: Option<ContactLaw>,
        options: StudyOptions,
    ) -> Result<Study, LoadError> {
        let lift_tables = lift_tables(text, folder)?;
        Self::with_lift_tables(text, Some(folder), lift_tables, contact, options)
    }

    /// [`Study::new`] for a descriptor in `folder` whose lift table files were read before:
    /// the study rebuilt from [`Study::lift_tables`] elsewhere (a worker of a cluster).
    pub fn with_lift_tables(
        text: &str,
        folder: Option<&Path>,
        lift_tables: BTreeMap<PathBuf, String>,
        contact: Option<ContactLaw>,
        options: StudyOptions,
    ) -> Result<Study, LoadError> {
        let model = DynamicModel::from_yaml_in(text, tables(folder, &lift_tables), contact)?;
        Ok(Study {
            text: text.to_string(),
            folder: folder.map(Path::to_path_buf),
            lift_tables,
            contact,
            options,
            engine: Engine::new(model, false).0,
        })
    }

    /// The study with its model compiled by the JIT when `jit` is asked for and built in: every
    /// variant then runs on the one compiled module, on every thread (the results are the
    /// same). A compilation that fails leaves the study interpreted, with the notice returned.
    pub fn with_jit(self, jit: bool) -> (Study, Option<String>) {
        let (engine, notice) = Engine::new(self.engine.dynamic().clone(), jit);
        (Study { engine, ..self }, notice)
    }

    /// Whether the study's models run as compiled code ([`Study::with_jit`]).
    pub fn is_compiled(&self) -> bool {
        self.engine.is_compiled()
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// The descriptor's folder ([`Study::in_folder`]; None for text).
    pub fn folder(&self) -> Option<&Path> {
        self.folder.as_deref()
    }

    /// The lift table files the descriptor names, by path, with their texts.
    pub fn lift_tables(&self) -> &BTreeMap<PathBuf, String> {
        &self.lift_tables
    }

    pub fn contact(&self) -> Option<ContactLaw> {
        self.contact
    }

    pub fn options(&self) -> &StudyOptions {
        &self.options
    }

    /// The descriptor's model, without overrides.
    pub fn model(&self) -> &DynamicModel {
        self.engine.dynamic()
    }

    /// [`model_hash`] of the descriptor and its lift tables.
    pub fn model_hash(&self) -> String {
        model_hash(&self.text, &self.lift_tables)
    }

    /// The contact override and the options as JSON: with the model's hash, what makes a run's
    /// results, so what identifies it.
    pub fn options_json(&self) -> String {
        #[derive(Serialize)]
        struct Identity<'a> {
            contact: Option<ContactLaw>,
            #[serde(flatten)]
            options: &'a StudyOptions,
        }
        serde_json::to_string(&Identity {
            contact: self.contact,
            options: &self.options,
        })
        .expect("the options are plain data")
    }

    /// The variant's model: the descriptor with its overrides, run at its speed, evaluated as
    /// the study's own model is (on its compiled code, when it has some).
    pub fn model_of(&self, variant: &Variant) -> Result<Engine, String> {
        if variant.overrides.is_empty() {
            return Ok(self.engine.at_rpm(variant.rpm));
        }
        let mut text = self.text.clone();
        for (path, value) in &variant.overrides {
            text = with_param(&text, path, *value).map_err(|e| e.to_string())?;
        }
        let tables = tables(self.folder.as_deref(), &self.lift_tables);
        let model = DynamicModel::from_yaml_in(&text, tables, self.contact).map_err(|e| {
            format!(
                "{} makes the descriptor invalid: {e}",
                variant.overrides_json()
            )
        })?;
        Ok(self.engine.with_model(model.at_rpm(variant.rpm)))
    }

    /// Runs one variant from the rigid rotation at its speed, as a sweep runs each.
    pub fn run(&self, index: usize, variant: &Variant) -> Record {
        let options = self.sweep_options(RunOptions::default());
        let outcome = self.model_of(variant).and_then(|model| {
            run_variant(&model, variant.rpm, &options).map_err(|e| e.to_string())
        });
        Record {
            index,
            variant: variant.clone(),
            outcome,
        }
    }

    /// Runs `variants` (each with its index in the grid) in parallel, handing each record to
    /// `done` as soon as it is made, from the worker that made it. Once `stop` is set, no more
    /// variants start: the records of those that ran come back in the order of `variants`.
    pub fn run_all(
        &self,
        variants: &[(usize, Variant)],
        how: &RunOptions,
        stop: &AtomicBool,
        done: impl Fn(&Record) + Sync,
    ) -> Result<Vec<Record>, SweepError> {
        let records = parallel(variants, &self.sweep_options(*how), |(index, variant)| {
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            let record = self.run(*index, variant);
            done(&record);
            Some(record)
        })?;
        Ok(records.into_iter().flatten().collect())
    }

    /// Runs what `resumption` left to run, keeping each record in `database` as it finishes
    /// (a record that cannot be kept stops the study with that error), and gives the records
    /// kept before and made now in grid order. `done` is called with each record once it is
    /// kept. Once `stop` is set no more variants start.
    pub fn run_resumed(
        &self,
        resumption: Resumption,
        how: &RunOptions,
        stop: &AtomicBool,
        database: Database,
        done: impl Fn(&Record) + Sync,
    ) -> Result<Resumed, StudyError> {
        let Resumption { run, kept, todo } = resumption;
        let database = Mutex::new(database);
        let write_error = Mutex::new(None);
        let ran = self.run_all(&todo, how, stop, |record| {
            let mut database = database.lock().unwrap_or_else(|e| e.into_inner());
            match database.insert(run, record) {
                Ok(()) => done(record),
                Err(e) => {
                    let mut first = write_error.lock().unwrap_or_else(|e| e.into_inner());
                    first.get_or_insert(e);
                    stop.store(true, Ordering::SeqCst);
                }
            }
        })?;
        if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(e.into());
        }
        let complete = ran.len() == todo.len();
        let mut records = kept;
        records.extend(ran);
        records.sort_by_key(|record| record.index);
        Ok(Resumed { records, complete })
    }

    fn sweep_options(&self, how: RunOptions) -> SweepOptions {
        SweepOptions {
            duration: self.options.duration,
            samples_per_revolution: self.options.samples_per_revolution,
            rtol: self.options.rtol,
            threads: how.threads,
            progress: how.progress,
            poincare: self.options.poincare,
        }
    }
}
