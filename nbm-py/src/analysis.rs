//! `Model.modes` and `Model.stability`: what `nbm modes` and `nbm stability` compute.

use nbm_runtime::analysis::{
    floquet_of_steady, frozen_state, modes, modulus, steady_simulation, AnalysisError, Floquet,
    FloquetOptions, ModeKind, Stability,
};
use nbm_runtime::drive;
use nbm_runtime::nalgebra::Complex;
use nbm_runtime::simulate::degrees_in_revolution;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{self, guarded, SimulationError};
use crate::model::Model;
use crate::run::{run_to_end, Stop};

/// The modes of the model linearized with every shaft station at `angle_deg` turning at `rpm`,
/// every deflection 0 (the drive at `rpm`, as `nbm modes` runs it).
pub fn modes_of<'py>(
    py: Python<'py>,
    model: &Model,
    rpm: f64,
    angle_deg: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let rpm = errors::non_negative("rpm", rpm)?;
    let angle_deg = errors::finite("angle_deg", angle_deg)?;
    let engine = model.model.at_rpm(rpm);
    let found = py
        .detach(|| {
            guarded(|| {
                let state = frozen_state(&engine, angle_deg.to_radians(), drive::rad_per_s(rpm));
                modes(&engine, 0.0, &state.q, &state.qd)
            })
        })?
        .map_err(|e| SimulationError::new_err(format!("no modes at this state: {e}")))?;
    let n = engine.dynamic().dof();
    let dict = PyDict::new(py);
    let frequencies: Vec<f64> = found.modes.iter().map(|m| m.frequency_hz).collect();
    let damping: Vec<f64> = found.modes.iter().map(|m| m.damping_ratio).collect();
    let kinds: Vec<&str> = found
        .modes
        .iter()
        .map(|m| match m.kind {
            ModeKind::Oscillatory => "oscillatory",
            ModeKind::Overdamped => "overdamped",
            ModeKind::Drive => "drive",
            ModeKind::RigidBody => "rigid-body",
        })
        .collect();
    let eigenvalues: Vec<Complex<f64>> = found.modes.iter().map(|m| m.eigenvalue).collect();
    let shapes = Array2::from_shape_fn((n, found.modes.len()), |(i, k)| {
        found.modes[k].shape.get(i).copied().unwrap_or_default()
    });
    dict.set_item("frequency_hz", PyArray1::from_vec(py, frequencies))?;
    dict.set_item("damping_ratio", PyArray1::from_vec(py, damping))?;
    dict.set_item("kind", kinds)?;
    dict.set_item("eigenvalue", PyArray1::from_vec(py, eigenvalues))?;
    dict.set_item("shapes", shapes.into_pyarray(py))?;
    dict.set_item("main_frequency", found.main_frequency())?;
    dict.set_item("coordinates", engine.dynamic().coordinates().to_vec())?;
    Ok(dict)
}

/// Why `stability` has no result.
enum Analysis {
    Failed(AnalysisError),
    Interrupted(PyErr),
}

impl From<AnalysisError> for Analysis {
    fn from(error: AnalysisError) -> Self {
        Analysis::Failed(error)
    }
}

impl From<Stop> for Analysis {
    fn from(stop: Stop) -> Self {
        match stop {
            Stop::Failed(error) => Analysis::Failed(error.into()),
            Stop::Interrupted(interrupt) => Analysis::Interrupted(interrupt),
        }
    }
}

pub struct StabilityRequest {
    pub rpm: f64,
    pub rtol: f64,
    pub steady_tol: f64,
    pub max_revs: i64,
    pub contact: Option<String>,
}

/// The Floquet multipliers of the steady motion at `rpm`, as `nbm stability` computes them.
pub fn stability_of<'py>(
    py: Python<'py>,
    model: &Model,
    request: StabilityRequest,
) -> PyResult<Bound<'py, PyDict>> {
    let rpm = errors::positive("rpm", request.rpm)?;
    let rtol = errors::positive("rtol", request.rtol)?;
    let steady_tolerance = errors::fraction("steady_tol", request.steady_tol)?;
    if request.max_revs < 2 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "invalid value '{}' for max_revs: must be at least 2",
            request.max_revs
        )));
    }
    let options = FloquetOptions {
        rtol,
        steady_tolerance,
        max_revolutions: request.max_revs as usize,
        ..Default::default()
    };
    let base = model.under_contact(request.contact.as_deref())?;
    let engine = base.at_rpm(rpm);
    // floquet(), with its run to the steady motion interruptible by Ctrl-C.
    let analysed = py.detach(|| {
        guarded(|| -> Result<Floquet, Analysis> {
            let mut simulation = steady_simulation(&engine, drive::rad_per_s(rpm), &options)?;
            run_to_end(&mut simulation)?;
            Ok(floquet_of_steady(&simulation, options)?)
        })
    })?;
    let result = analysed.map_err(|e| match e {
        Analysis::Failed(e) => {
            SimulationError::new_err(format!("no Floquet analysis at {rpm} rpm: {e}"))
        }
        Analysis::Interrupted(interrupt) => interrupt,
    })?;
    let dict = PyDict::new(py);
    dict.set_item(
        "multipliers",
        PyArray1::from_vec(py, result.multipliers.clone()),
    )?;
    dict.set_item("trivial", result.trivial)?;
    dict.set_item("spectral_radius", result.spectral_radius)?;
    dict.set_item("period", result.period)?;
    dict.set_item("start", result.start)?;
    dict.set_item("steps", result.steps)?;
    dict.set_item("switches", result.switches)?;
    dict.set_item("trivial_modulus", modulus(&result.trivial))?;
    let (verdict, branch, angle) = match result.stability {
        Stability::Stable => ("stable", None, None),
        Stability::Unstable => ("unstable", None, None),
        Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        } => {
            dict.set_item("min_contact_force", force)?;
            dict.set_item(
                "min_contact_force_angle_deg",
                degrees_in_revolution(force_angle),
            )?;
            ("not applicable", Some(branch), Some(angle))
        }
        Stability::Grazing { branch, angle } => ("grazing", Some(branch), Some(angle)),
    };
    dict.set_item("verdict", verdict)?;
    dict.set_item("branch", branch)?;
    dict.set_item("angle_deg", angle.map(degrees_in_revolution))?;
    Ok(dict)
}
