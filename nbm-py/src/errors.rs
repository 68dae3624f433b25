//! Errors as Python exceptions, worded as the `nbm` tool words them.

use std::panic::{catch_unwind, AssertUnwindSafe};

use nbm_runtime::{ContactLaw, LoadError};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    nbm,
    SimulationError,
    PyRuntimeError,
    "A run or an analysis that failed on the way: the message says when and which coordinate \
     (as `nbm simulate` prints it). A failed simulation's partial results are in the \
     exception's `result` attribute."
);

/// A descriptor's errors, one after the other (every one found, each `line:column: message`),
/// with `origin` (the file) in front of each position when there is one.
pub fn load_error(origin: Option<&str>, error: LoadError) -> PyErr {
    let message = match (error, origin) {
        (LoadError::Source(errors), _) => errors
            .iter()
            .map(|e| match origin {
                Some(path) => format!("{path}:{e}"),
                None => e.to_string(),
            })
            .collect::<Vec<_>>()
            .join("; "),
        (other, Some(path)) => format!("{path}: {}", one_line(&other.to_string())),
        (other, None) => one_line(&other.to_string()),
    };
    PyValueError::new_err(message)
}

/// Messages with several lines joined into one, as the `nbm` tool prints them.
pub fn one_line(message: &str) -> String {
    message.lines().collect::<Vec<_>>().join("; ")
}

/// A contact law by its name, `None` for none.
pub fn contact_law(name: Option<&str>) -> PyResult<Option<ContactLaw>> {
    let Some(name) = name else {
        return Ok(None);
    };
    ContactLaw::ALL
        .into_iter()
        .find(|law| law.as_str() == name)
        .map(Some)
        .ok_or_else(|| {
            let names: Vec<&str> = ContactLaw::ALL.iter().map(|law| law.as_str()).collect();
            PyValueError::new_err(format!(
                "invalid value '{name}' for contact: not a contact law (the laws are: {})",
                names.join(", ")
            ))
        })
}

/// `value` when it is positive and finite.
pub fn positive(name: &str, value: f64) -> PyResult<f64> {
    check(
        name,
        value,
        value > 0.0 && value.is_finite(),
        "must be positive and finite",
    )
}

pub fn non_negative(name: &str, value: f64) -> PyResult<f64> {
    check(
        name,
        value,
        value >= 0.0 && value.is_finite(),
        "must be non-negative and finite",
    )
}

pub fn finite(name: &str, value: f64) -> PyResult<f64> {
    check(name, value, value.is_finite(), "must be finite")
}

/// A tolerance relative to a range: above 0, below 1.
pub fn fraction(name: &str, value: f64) -> PyResult<f64> {
    check(
        name,
        value,
        value > 0.0 && value < 1.0,
        "must be positive and below 1",
    )
}

fn check(name: &str, value: f64, holds: bool, rule: &str) -> PyResult<f64> {
    if holds {
        Ok(value)
    } else {
        Err(PyValueError::new_err(format!(
            "invalid value '{value}' for {name}: {rule}"
        )))
    }
}

/// `f()`, a panic in it turned into a `RuntimeError`. Inputs are checked before they reach the
/// model, so a panic here is a bug; it must still not take the interpreter down.
pub fn guarded<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        PyRuntimeError::new_err(format!("internal error in nbm (please report it): {what}"))
    })
}
