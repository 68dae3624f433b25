//! `nbm.Model`: a descriptor loaded at run time, evaluated on NumPy arrays.

use std::borrow::Cow;
use std::path::PathBuf;

use nbm_core::file::read_descriptor;
use nbm_core::ir::Ir;
use nbm_core::symbolic::{self, Format};
use nbm_jit::Engine;
use nbm_runtime::nalgebra::{DVector, Dyn};
use nbm_runtime::{ContactLaw, DynamicModel, JacobiansOf, MatricesOf, System};
use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::analysis::{self, StabilityRequest};
use crate::arrays::{matrix_out, vector, vector_out};
use crate::errors::{self, guarded, load_error};
use crate::run::{self, Request, SimulationResult};

/// A model of an n-BM loaded from its descriptor (docs/model.md), every parameter given.
///
/// Build one with `Model.from_yaml(text)` or `Model.load(path)`; `contact="bilateral"` or
/// `"unilateral"` overrides the contact law of every branch with a cam, as `nbm --contact` does.
/// The model is compiled to machine code (a JIT) unless `jit=False` asks for the interpreter, as
/// `nbm --no-jit` does; the results are the same. States are 1-D float64 arrays of length `dof`, in the order of `coordinates`.
#[pyclass(module = "nbm", frozen)]
pub struct Model {
    pub(crate) model: Engine,
    /// The descriptor as YAML, which `with_params` edits and a sweep ships to its workers.
    pub(crate) text: String,
    pub(crate) contact: Option<ContactLaw>,
    /// The folder of the descriptor's file (`Model.load`), from which its lift table files are
    /// read; None for text.
    pub(crate) folder: Option<PathBuf>,
    /// Whether the JIT was asked for (`jit=`), which the models derived from this one keep.
    pub(crate) jit: bool,
}

impl Model {
    /// The model of `text`, compiled when `jit`; a compilation that fails warns
    /// (RuntimeWarning) and leaves it interpreted.
    fn build(
        text: String,
        contact: Option<ContactLaw>,
        origin: Option<&str>,
        folder: Option<PathBuf>,
        jit: bool,
    ) -> PyResult<Model> {
        let dynamic = guarded(|| DynamicModel::from_yaml_in(&text, folder.as_deref(), contact))?
            .map_err(|e| load_error(origin, e))?;
        let (model, notice) = guarded(|| Engine::new(dynamic, jit))?;
        if let Some(notice) = notice {
            let message = std::ffi::CString::new(notice).unwrap_or_default();
            Python::attach(|py| {
                PyErr::warn(py, py.get_type::<PyRuntimeWarning>().as_any(), &message, 1)
            })?;
        }
        Ok(Model {
            model,
            text,
            contact,
            folder,
            jit,
        })
    }

    /// The model under the contact law `contact` (by name) where it differs from this one's.
    pub(crate) fn under_contact(&self, contact: Option<&str>) -> PyResult<Cow<'_, Engine>> {
        let law = errors::contact_law(contact)?;
        if law.is_none() || law == self.contact {
            return Ok(Cow::Borrowed(&self.model));
        }
        Ok(Cow::Owned(
            Model::build(self.text.clone(), law, None, self.folder.clone(), self.jit)?.model,
        ))
    }

    /// A state argument checked against the model's dimension.
    fn state(&self, value: &Bound<'_, PyAny>, name: &str) -> PyResult<DVector<f64>> {
        vector(value, name, self.dof())
    }
}

/// What `Model.from_yaml` takes: the descriptor text and the contact override.
type FromYamlArguments = (String, Option<&'static str>, bool);

#[pymethods]
impl Model {
    /// The model of a descriptor given as YAML text.
    ///
    /// A malformed descriptor raises ValueError listing every error as `line:column: message`.
    #[staticmethod]
    #[pyo3(signature = (text, contact = None, jit = true))]
    fn from_yaml(text: String, contact: Option<&str>, jit: bool) -> PyResult<Model> {
        Model::build(text, errors::contact_law(contact)?, None, None, jit)
    }

    /// The model of the descriptor file at `path`.
    ///
    /// A malformed descriptor raises ValueError with `path:line:column: message` for each error;
    /// a file that cannot be read, OSError.
    #[staticmethod]
    #[pyo3(signature = (path, contact = None, jit = true))]
    fn load(path: PathBuf, contact: Option<&str>, jit: bool) -> PyResult<Model> {
        let shown = path.display().to_string();
        let text = read_descriptor(&path).map_err(|e| PyOSError::new_err(e.to_string()))?;
        let folder = path.parent().map(PathBuf::from);
        Model::build(
            text,
            errors::contact_law(contact)?,
            Some(&shown),
            folder,
            jit,
        )
    }

    /// A new model: this one with parameters set by their paths under `params`, e.g.
    /// `{"branch.main.mass": 0.35, "branches.3.main.closing.force": 250.0}` (the contact
    /// override kept).
    ///
    /// A path that leads nowhere a number can go raises ValueError naming it.
    fn with_params(&self, values: &Bound<'_, PyDict>) -> PyResult<Model> {
        let mut text = self.text.clone();
        for (key, value) in values.iter() {
            let path: String = key
                .extract()
                .map_err(|_| PyValueError::new_err("parameter paths must be strings"))?;
            let value: f64 = value.extract().map_err(|_| {
                PyValueError::new_err(format!("the value of `{path}` must be a number"))
            })?;
            text = guarded(|| nbm_core::yaml::with_param(&text, &path, value))?
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
        }
        Model::build(text, self.contact, None, self.folder.clone(), self.jit)
    }

    /// The descriptor as YAML text (with the overrides of `with_params` written in).
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The contact law override given when the model was built: "bilateral", "unilateral" or
    /// None (each branch as its descriptor says).
    #[getter]
    fn contact(&self) -> Option<&'static str> {
        self.contact.map(ContactLaw::as_str)
    }

    /// Whether the model runs as machine code compiled by the JIT: False with `jit=False`, in a
    /// build without the JIT, or where compiling failed (with a RuntimeWarning).
    #[getter]
    fn jit(&self) -> bool {
        self.model.is_compiled()
    }

    /// The number of coordinates (degrees of freedom).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dynamic().dof()
    }

    /// The coordinates' names in the model's order, as in states.csv: `phi0`, stations
    /// `phi{j}`, main masses `y{j}`, additional masses `z{j}`, bending `w{j}`.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.model.dynamic().coordinates().to_vec()
    }

    /// q̈ at a state: the accelerations that make the residual vanish (docs/model.md).
    fn acceleration<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd) = (self.state(q, "q")?, self.state(qd, "qd")?);
        let mut qdd = DVector::zeros(self.model.dynamic().dof());
        guarded(|| self.model.acceleration(t, &q, &qd, &mut qdd))?;
        Ok(vector_out(py, &qdd))
    }

    /// The residual r(t, q, q̇, q̈): each equation of motion, left side minus right side.
    fn residual<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, qdd) = (
            self.state(q, "q")?,
            self.state(qd, "qd")?,
            self.state(qdd, "qdd")?,
        );
        let mut r = DVector::zeros(self.model.dynamic().dof());
        guarded(|| self.model.residual(t, &q, &qd, &qdd, &mut r))?;
        Ok(vector_out(py, &r))
    }

    /// The matrix form Mj q̈ + Mb q̇ + Mc q = Feq at a state (docs/model.md, "Matrix form"):
    /// a dict with the 2-D arrays "Mj", "Mb", "Mc" and the 1-D array "Feq".
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (q, qd) = (self.state(q, "q")?, self.state(qd, "qd")?);
        let mut out = MatricesOf::<Dyn>::zeros(self.model.dynamic().dof());
        guarded(|| self.model.matrices(t, &q, &qd, &mut out))?;
        let dict = PyDict::new(py);
        dict.set_item("Mj", matrix_out(py, &out.mj))?;
        dict.set_item("Mb", matrix_out(py, &out.mb))?;
        dict.set_item("Mc", matrix_out(py, &out.mc))?;
        dict.set_item("Feq", vector_out(py, &out.feq))?;
        Ok(dict)
    }

    /// The analytic partial derivatives of the residual at a state: a dict with the 2-D arrays
    /// "dr_dq", "dr_dqd" and "dr_dqdd".
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (q, qd, qdd) = (
            self.state(q, "q")?,
            self.state(qd, "qd")?,
            self.state(qdd, "qdd")?,
        );
        let n = self.model.dynamic().dof();
        let mut out = JacobiansOf::<Dyn>::zeros(n);
        guarded(|| self.model.jacobians(t, &q, &qd, &qdd, &mut out))?;
        let dict = PyDict::new(py);
        dict.set_item("dr_dq", matrix_out(py, &out.dr_dq))?;
        dict.set_item("dr_dqd", matrix_out(py, &out.dr_dqd))?;
        dict.set_item("dr_dqdd", matrix_out(py, &out.dr_dqdd))?;
        Ok(dict)
    }

    /// The total mechanical energy, kinetic plus potential (docs/model.md, "Energy").
    fn energy(&self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<f64> {
        let (q, qd) = (self.state(q, "q")?, self.state(qd, "qd")?);
        guarded(|| self.model.energy(&q, &qd))
    }

    /// The symbolic model of the descriptor, as `nbm equations` prints it: element forces, the
    /// residual and Mj, Mb, Mc, Feq entry by entry; `format` is "text", "latex" or
    /// "mathematica". The contact laws are the descriptor's.
    #[pyo3(signature = (format = "text"))]
    fn equations(&self, format: &str) -> PyResult<String> {
        let format = match format {
            "text" => Format::Text,
            "latex" => Format::Latex,
            "mathematica" => Format::Mathematica,
            other => {
                return Err(PyValueError::new_err(format!(
                    "invalid value '{other}' for format: the formats are text, latex, mathematica"
                )))
            }
        };
        let loaded = nbm_core::yaml::load_in(&self.text, self.folder.as_deref())
            .map_err(|errors| load_error(None, nbm_runtime::LoadError::Source(errors)))?;
        guarded(|| symbolic::render(&Ir::new(loaded.layout, &loaded.contacts), format))
    }

    /// Runs the model from the rigid rotation at `rpm` (every shaft station at angle 0 turning
    /// at rpm, every deflection at rest), as `nbm simulate` does, and returns its Result.
    ///
    /// The run lasts `revs` revolutions (fractions allowed; 1 by default) or, with
    /// `steady=True`, until a revolution repeats the previous one. `method` is "dopri5"
    /// (Dormand–Prince 5(4)), "gen-alpha" (generalized-α, implicit, spectral radius `rho_inf`,
    /// 0.9 by default) or "rk4" (needs `step`); dopri5 and gen-alpha adapt their step to `rtol`
    /// and `atol` (rtol/1000 by default) unless `step` (s) fixes it. `samples_per_rev` samples
    /// are recorded per revolution. `contact` overrides the model's contact law for this run.
    /// A linear drive characteristic's nominal speed is moved to `rpm`.
    ///
    /// A fixed `step` above the limit of the model's fastest mode at the start (rk4, dopri5:
    /// the method's stability; gen-alpha: two steps a period of the mode) raises ValueError,
    /// as `nbm simulate` refuses it; with `force=True` the run goes on after a RuntimeWarning.
    ///
    /// The GIL is released during the run, and Ctrl-C (KeyboardInterrupt) is honoured between
    /// revolutions. Bad options raise ValueError; a run that fails on the way raises
    /// nbm.SimulationError (its `result` attribute holds what was recorded): among others a
    /// step that cannot carry the run through a revolution, a stalled or runaway motor.
    #[pyo3(signature = (
        rpm, revs = None, *, steady = false, method = "dopri5", rtol = 1e-6, atol = None,
        step = None, rho_inf = None, samples_per_rev = 360, contact = None, force = false
    ))]
    #[allow(clippy::too_many_arguments)] // Python keyword arguments, as `nbm simulate` has them
    fn simulate(
        &self,
        py: Python<'_>,
        rpm: f64,
        revs: Option<f64>,
        steady: bool,
        method: &str,
        rtol: f64,
        atol: Option<f64>,
        step: Option<f64>,
        rho_inf: Option<f64>,
        samples_per_rev: i64,
        contact: Option<&str>,
        force: bool,
    ) -> PyResult<SimulationResult> {
        let request = Request {
            rpm,
            revs,
            steady,
            method: method.to_string(),
            rtol,
            atol,
            step,
            rho_inf,
            samples_per_rev,
            contact: contact.map(str::to_string),
            force,
        };
        run::simulate(py, self, request)
    }

    /// The modes of the model linearized with every shaft station at `angle_deg` turning at
    /// `rpm`, every deflection 0, as `nbm modes` computes them.
    ///
    /// Returns a dict: "frequency_hz", "damping_ratio" (1-D arrays), "kind" (a list:
    /// "oscillatory", "overdamped", "drive" — a pole of the shaft turning as a whole against
    /// its drive law, decaying in 1/|Re λ| — or "rigid-body", λ = 0), "eigenvalue" (complex),
    /// "shapes" (a complex dof × modes array, each column scaled to a largest entry of 1),
    /// "main_frequency" (Hz, the lowest oscillatory one, or None) and "coordinates".
    /// Oscillatory modes come first, by ascending frequency.
    #[pyo3(signature = (rpm = 0.0, angle_deg = 0.0))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        rpm: f64,
        angle_deg: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        analysis::modes_of(py, self, rpm, angle_deg)
    }

    /// The Floquet multipliers of the steady periodic motion at `rpm`, as `nbm stability`
    /// computes them: DOPRI5 at `rtol` from the rigid rotation until two revolutions agree
    /// within `steady_tol` of each range (in at most `max_revs`), then the monodromy matrix of
    /// one revolution.
    ///
    /// Returns a dict: "multipliers" (complex, by descending modulus), "trivial" (the free
    /// shaft rotation's), "spectral_radius" (of the others), "verdict" ("stable", "unstable",
    /// "not applicable": a follower leaves its cam, or "grazing"), "branch" and "angle_deg"
    /// where it does not apply, "period", "start", "steps", "switches".
    ///
    /// The GIL is released, and Ctrl-C is honoured between the revolutions of the run to the
    /// steady motion. An analysis that fails (no steady state) raises nbm.SimulationError.
    #[pyo3(signature = (rpm, *, rtol = 1e-8, steady_tol = 1e-4, max_revs = 400, contact = None))]
    fn stability<'py>(
        &self,
        py: Python<'py>,
        rpm: f64,
        rtol: f64,
        steady_tol: f64,
        max_revs: i64,
        contact: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let request = StabilityRequest {
            rpm,
            rtol,
            steady_tol,
            max_revs,
            contact: contact.map(str::to_string),
        };
        analysis::stability_of(py, self, request)
    }

    /// Pickles as its descriptor text, contact override and JIT choice, so that a model can be sent to
    /// another process (multiprocessing, a cluster's workers).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, FromYamlArguments)> {
        let model = slf.get();
        Ok((
            slf.get_type().getattr("from_yaml")?,
            (model.text.clone(), model.contact(), model.jit),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "<nbm.Model: {} coordinates, {} cams>",
            self.model.dynamic().dof(),
            self.model.cams().len()
        )
    }
}
