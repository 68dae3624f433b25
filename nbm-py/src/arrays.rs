//! NumPy arrays in and out: every argument checked for its dtype and shape before it reaches
//! the model, whose nalgebra code would panic on a wrong dimension.

use nbm_runtime::nalgebra::{DMatrix, DVector};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyUntypedArray};
use numpy::{PyArrayDescrMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `value` as a vector of `len` float64 values. A NumPy array must be float64 already (an int or
/// complex array is refused rather than silently converted); anything else (a list, a tuple) is
/// converted to float64 as `numpy.asarray(value, dtype=float)` would.
pub fn vector(value: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<DVector<f64>> {
    let py = value.py();
    let array = match value.cast::<PyUntypedArray>() {
        Ok(array) => array.clone(),
        Err(_) => {
            let numpy = py.import("numpy")?;
            let converted = numpy
                .call_method1("asarray", (value, numpy.getattr("float64")?))
                .map_err(|e| {
                    PyValueError::new_err(format!(
                        "{name} must be a 1-D float64 array of shape ({len},): {e}"
                    ))
                })?;
            converted.cast_into::<PyUntypedArray>()?
        }
    };
    let dtype = array.dtype();
    if !dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
        return Err(PyValueError::new_err(format!(
            "{name} must be a float64 array, got dtype {}",
            dtype.str()?
        )));
    }
    if array.shape() != [len] {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape ({len},), got {}",
            shape_text(array.shape())
        )));
    }
    let readonly: PyReadonlyArray1<'_, f64> = array.extract()?;
    Ok(DVector::from_iterator(
        len,
        readonly.as_array().iter().copied(),
    ))
}

/// A shape as Python writes it: `(3,)`, `(2, 3)`, `()`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

pub fn vector_out<'py>(py: Python<'py>, v: &DVector<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

pub fn matrix_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Rows of equal length as a 2-D array (`columns` wide when there are none).
pub fn rows_out<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    columns: usize,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows.len(), columns), |(i, j)| {
        rows[i].get(j).copied().unwrap_or(f64::NAN)
    })
    .into_pyarray(py)
}
