//! `nbm._nbm.Study`: a design study (nbm-study) for `nbm.sweep`: its grid, its variants run
//! here on every core or anywhere as plain data, the records as bytes, the design database and
//! the table.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use nbm_runtime::simulate::{Duration, MAX_SAMPLES_PER_REVOLUTION};
use nbm_runtime::sweep::SweepError;
use nbm_study::{
    grid, table, Cells, Database, Record, Resumed, RunOptions, StudyError, StudyOptions, Variant,
};
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::errors::{self, guarded, load_error};
use crate::model::Model;

/// A variant as Python ships it: its index in the grid, its speed (rpm) and its overrides.
type PlainVariant = (usize, f64, Vec<(String, f64)>);

/// A record (as bytes) with its index in the grid.
type IndexedRecord<'py> = (usize, Bound<'py, PyBytes>);

/// Everything a worker needs to rebuild a study: the descriptor's text, the contact override,
/// how each variant runs (revolutions, steady, samples per revolution, rtol), and the
/// descriptor's folder with the texts of the lift table files it names, by path (so that a
/// worker needs none of the files), and whether its models are compiled by the JIT.
type Spec = (
    String,
    Option<String>,
    f64,
    bool,
    usize,
    f64,
    Option<PathBuf>,
    Vec<(PathBuf, String)>,
    bool,
);

/// A design study: one descriptor, how each of its variants runs, and the grid's variants.
#[pyclass(module = "nbm._nbm", frozen)]
pub struct Study {
    study: nbm_study::Study,
    spec: Spec,
}

fn database_error(path: &str, e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("design database {path}: {e}"))
}

fn plain(index: usize, variant: &Variant) -> PlainVariant {
    (index, variant.rpm, variant.overrides.clone())
}

fn variant((index, rpm, overrides): PlainVariant) -> (usize, Variant) {
    (index, Variant { rpm, overrides })
}

fn records(encoded: &[Vec<u8>]) -> PyResult<Vec<Record>> {
    encoded
        .iter()
        .map(|bytes| Record::from_bytes(bytes).map_err(|e| PyValueError::new_err(e.to_string())))
        .collect()
}

fn encoded<'py>(py: Python<'py>, records: &[Record]) -> Vec<Bound<'py, PyBytes>> {
    records
        .iter()
        .map(|record| PyBytes::new(py, &record.to_bytes()))
        .collect()
}

impl Study {
    fn build(spec: Spec) -> PyResult<Study> {
        let (text, contact, revs, steady, samples_per_rev, rtol, folder, lift_tables, jit) = &spec;
        let duration = if *steady {
            Duration::steady_state()
        } else {
            Duration::Revolutions(errors::positive("revs", *revs)?)
        };
        if !(1..=MAX_SAMPLES_PER_REVOLUTION).contains(samples_per_rev) {
            return Err(PyValueError::new_err(format!(
                "invalid value '{samples_per_rev}' for samples_per_rev: must be from 1 to \
                 {MAX_SAMPLES_PER_REVOLUTION}"
            )));
        }
        let options = StudyOptions {
            duration,
            samples_per_revolution: *samples_per_rev,
            rtol: errors::fraction("rtol", *rtol)?,
            poincare: None,
        };
        let contact = errors::contact_law(contact.as_deref())?;
        let lift_tables = lift_tables.iter().cloned().collect();
        let study = guarded(|| {
            nbm_study::Study::with_lift_tables(
                text,
                folder.as_deref(),
                lift_tables,
                contact,
                options,
            )
        })?
        .map_err(|e| load_error(None, e))?;
        // A model that failed to compile warned when it was built; its study runs interpreted.
        let (study, _) = guarded(|| study.with_jit(*jit))?;
        Ok(Study { study, spec })
    }
}

#[pymethods]
impl Study {
    /// The study of `model`'s descriptor, each variant run from the rigid rotation for `revs`
    /// revolutions or, with `steady`, to a steady state.
    #[new]
    #[pyo3(signature = (model, revs, steady, samples_per_rev, rtol, contact = None))]
    fn new(
        model: &Model,
        revs: f64,
        steady: bool,
        samples_per_rev: usize,
        rtol: f64,
        contact: Option<String>,
    ) -> PyResult<Study> {
        let contact = contact.or_else(|| model.contact.map(|law| law.as_str().to_string()));
        let lift_tables = match &model.folder {
            Some(folder) => guarded(|| nbm_study::lift_tables(&model.text, folder))?
                .map_err(|e| load_error(None, e))?
                .into_iter()
                .collect(),
            None => Vec::new(),
        };
        Study::build((
            model.text.clone(),
            contact,
            revs,
            steady,
            samples_per_rev,
            rtol,
            model.folder.clone(),
            lift_tables,
            model.model.is_compiled(),
        ))
    }

    /// The study a worker rebuilds from `spec` (`Study.spec`).
    #[staticmethod]
    fn from_spec(spec: Spec) -> PyResult<Study> {
        Study::build(spec)
    }

    /// What a worker needs to rebuild the study: plain data.
    #[getter]
    fn spec(&self) -> Spec {
        self.spec.clone()
    }

    /// The SHA-256 of the descriptor's text and its lift tables'.
    #[getter]
    fn model_hash(&self) -> String {
        self.study.model_hash()
    }

    /// Every combination of the speeds and the parameters' values, the first parameter varying
    /// slowest and the speed fastest: `(index, rpm, [(path, value), ...])` each.
    fn grid(&self, rpm: Vec<f64>, params: Vec<(String, Vec<f64>)>) -> PyResult<Vec<PlainVariant>> {
        let variants = grid(&rpm, &params).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(variants
            .iter()
            .enumerate()
            .map(|(index, v)| plain(index, v))
            .collect())
    }

    /// Runs `variants` one after the other, here: a worker's share of a sweep. Each record
    /// comes back as bytes (`table` reads them).
    fn run<'py>(
        &self,
        py: Python<'py>,
        variants: Vec<PlainVariant>,
    ) -> PyResult<Vec<Bound<'py, PyBytes>>> {
        let variants: Vec<(usize, Variant)> = variants.into_iter().map(variant).collect();
        let ran = py.detach(|| {
            guarded(|| {
                variants
                    .iter()
                    .map(|(index, v)| self.study.run(*index, v))
                    .collect::<Vec<_>>()
            })
        })?;
        Ok(encoded(py, &ran))
    }

    /// Runs the grid `variants` on `threads` threads (every core by default) and gives every
    /// variant's record in grid order. With a design database at `db`, the variants it holds
    /// for this study are taken from it, and each one run is kept in it as it finishes. Ctrl-C
    /// stops the sweep once the variants under way are done (and kept), raising
    /// KeyboardInterrupt.
    #[pyo3(signature = (variants, threads = None, db = None))]
    fn run_local<'py>(
        &self,
        py: Python<'py>,
        variants: Vec<PlainVariant>,
        threads: Option<usize>,
        db: Option<String>,
    ) -> PyResult<Vec<Bound<'py, PyBytes>>> {
        let variants: Vec<(usize, Variant)> = variants.into_iter().map(variant).collect();
        let resumable = match &db {
            Some(path) => {
                let grid: Vec<Variant> = variants.iter().map(|(_, v)| v.clone()).collect();
                let mut database = Database::open(path).map_err(|e| database_error(path, e))?;
                let resumption = database
                    .resume(&self.study, &grid)
                    .map_err(|e| database_error(path, e))?;
                Some((database, resumption))
            }
            None => None,
        };
        let (study, stop) = (&self.study, &AtomicBool::new(false));
        let how = RunOptions {
            threads,
            progress: false,
        };
        let mut interrupt = None;
        let resumed = py
            .detach(|| {
                std::thread::scope(|scope| {
                    let sweep = scope.spawn(move || {
                        guarded(|| match resumable {
                            Some((database, resumption)) => {
                                study.run_resumed(resumption, &how, stop, database, |_| {})
                            }
                            None => study
                                .run_all(&variants, &how, stop, |_| {})
                                .map(|records| Resumed {
                                    complete: records.len() == variants.len(),
                                    records,
                                })
                                .map_err(StudyError::from),
                        })
                    });
                    // Signal handlers run on the main thread only: the calling thread watches for
                    // them while the sweep's threads work.
                    while !sweep.is_finished() {
                        if interrupt.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupt = Some(e);
                                stop.store(true, Ordering::SeqCst);
                            }
                        }
                        std::thread::sleep(std::time::Duration::from_millis(20));
                    }
                    sweep.join().unwrap_or_else(|_| {
                        Err(PyRuntimeError::new_err("the sweep's thread failed"))
                    })
                })
            })?
            .map_err(|e| match e {
                StudyError::Sweep(SweepError::NoThreads | SweepError::TooManyThreads { .. }) => {
                    PyValueError::new_err(format!("invalid value for threads: {e}"))
                }
                StudyError::Sweep(SweepError::Threads(_)) => PyRuntimeError::new_err(e.to_string()),
                StudyError::Database(e) => database_error(db.as_deref().unwrap_or_default(), e),
            })?;
        if let Some(interrupt) = interrupt {
            return Err(interrupt);
        }
        Ok(encoded(py, &resumed.records))
    }

    /// What the design database at `db` holds of this study for the grid `variants`: the
    /// records it has, each with its index in the grid (bytes), and the variants left to run.
    fn pending<'py>(
        &self,
        py: Python<'py>,
        db: &str,
        variants: Vec<PlainVariant>,
    ) -> PyResult<(Vec<IndexedRecord<'py>>, Vec<PlainVariant>)> {
        let grid: Vec<Variant> = variants.into_iter().map(|v| variant(v).1).collect();
        let mut database = Database::open(db).map_err(|e| database_error(db, e))?;
        let resumption = database
            .resume(&self.study, &grid)
            .map_err(|e| database_error(db, e))?;
        let kept = resumption
            .kept
            .iter()
            .map(|record| (record.index, PyBytes::new(py, &record.to_bytes())))
            .collect();
        let todo = resumption
            .todo
            .iter()
            .map(|(index, v)| plain(*index, v))
            .collect();
        Ok((kept, todo))
    }

    /// Keeps `records` (bytes, as `run` gives them) in the design database at `db`.
    fn keep(&self, py: Python<'_>, db: &str, records: Vec<Vec<u8>>) -> PyResult<()> {
        let records = self::records(&records)?;
        py.detach(|| {
            let mut database = Database::open(db)?;
            let run = database.run(&self.study)?;
            records
                .iter()
                .try_for_each(|record| database.insert(run, record))
        })
        .map_err(|e| database_error(db, e))
    }
}

/// The table of `records` (bytes, as `Study.run` gives them), in their order: a dict of column
/// name to a NumPy array (numbers, flags) or a list (text, `None` where a row has none).
#[pyfunction]
pub fn records_table<'py>(py: Python<'py>, records: Vec<Vec<u8>>) -> PyResult<Bound<'py, PyDict>> {
    let records = self::records(&records)?;
    let dict = PyDict::new(py);
    for column in table(&records) {
        match column.cells {
            Cells::Number(values) => dict.set_item(column.name, PyArray1::from_vec(py, values))?,
            Cells::Integer(values) => dict.set_item(column.name, PyArray1::from_vec(py, values))?,
            Cells::Flag(values) => dict.set_item(column.name, PyArray1::from_vec(py, values))?,
            Cells::Text(values) => dict.set_item(column.name, values)?,
        }
    }
    Ok(dict)
}
