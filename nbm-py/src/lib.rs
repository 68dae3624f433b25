//! `nbm._nbm`, the native part of the Python package `nbm`: models known at run time
//! ([`nbm_runtime::DynamicModel`], compiled by `nbm_jit`), their simulation, modes and Floquet stability, on NumPy
//! arrays. The package's Python modules re-export it (python/nbm/__init__.py).

mod analysis;
mod arrays;
mod errors;
mod model;
mod run;
mod study;

use pyo3::prelude::*;

#[pymodule]
fn _nbm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "SimulationError",
        m.py().get_type::<errors::SimulationError>(),
    )?;
    m.add_class::<model::Model>()?;
    m.add_class::<run::SimulationResult>()?;
    m.add_class::<study::Study>()?;
    m.add_function(wrap_pyfunction!(study::records_table, m)?)?;
    Ok(())
}
