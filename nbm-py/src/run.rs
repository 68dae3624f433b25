//! `Model.simulate` and its `nbm.Result`: a run from the rigid rotation as `nbm simulate` does
//! it, with the GIL released and Ctrl-C honoured between revolutions.

use std::ffi::CString;

use nbm_jit::Engine;
use nbm_runtime::analysis::fixed_step_limit;
use nbm_runtime::integrate::{AnyIntegrator, Integrator, Method, MethodError, MethodName, Stats};
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::simulate::{
    degrees_in_revolution, rigid_rotation, Crossing, Direction, Duration, EventSource, Extreme,
    Finish, Impact, SampleTable, Simulation, SimulationOptions, Summary,
    MAX_SAMPLES_PER_REVOLUTION,
};
use nbm_runtime::{drive, Switch, System};
use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyRuntimeError, PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::rows_out;
use crate::errors::{self, guarded, SimulationError};
use crate::model::Model;

/// What `simulate` was asked for, checked as `nbm simulate` checks its options.
pub struct Request {
    pub rpm: f64,
    pub revs: Option<f64>,
    pub steady: bool,
    pub method: String,
    pub rtol: f64,
    pub atol: Option<f64>,
    pub step: Option<f64>,
    pub rho_inf: Option<f64>,
    pub samples_per_rev: i64,
    pub contact: Option<String>,
    /// Runs a fixed step above the model's limit, with a warning.
    pub force: bool,
}

struct Checked {
    rpm: f64,
    method: Method,
    options: SimulationOptions,
}

fn check(request: &Request) -> PyResult<Checked> {
    let rpm = errors::positive("rpm", request.rpm)?;
    let duration = match (request.revs, request.steady) {
        (Some(_), true) => {
            return Err(PyValueError::new_err(
                "revs and steady exclude each other: a run lasts revs revolutions or until a \
                 steady state",
            ))
        }
        (_, true) => Duration::steady_state(),
        (revs, false) => Duration::Revolutions(errors::positive("revs", revs.unwrap_or(1.0))?),
    };
    let name = MethodName::ALL
        .into_iter()
        .find(|name| name.as_str() == request.method)
        .ok_or_else(|| {
            let names: Vec<&str> = MethodName::ALL.iter().map(|n| n.as_str()).collect();
            PyValueError::new_err(format!(
                "invalid value '{}' for method: the methods are {}",
                request.method,
                names.join(", ")
            ))
        })?;
    let rtol = errors::positive("rtol", request.rtol)?;
    let atol = request
        .atol
        .map(|x| errors::positive("atol", x))
        .transpose()?;
    let step = request
        .step
        .map(|x| errors::positive("step", x))
        .transpose()?;
    let rho_inf = request
        .rho_inf
        .map(|x| errors::finite("rho_inf", x))
        .transpose()?;
    let method = Method::new(name, rtol, atol, step, rho_inf).map_err(|e| {
        PyValueError::new_err(match e {
            MethodError::RhoInfWithoutGenAlpha => {
                "rho_inf applies to method=\"gen-alpha\" only".to_string()
            }
            MethodError::RhoInfOutOfRange(rho_inf) => {
                format!("rho_inf must lie in [0, 1], not {rho_inf}")
            }
            MethodError::Rk4WithoutStep => "method=\"rk4\" needs a step".to_string(),
        })
    })?;
    if !(1..=MAX_SAMPLES_PER_REVOLUTION as i64).contains(&request.samples_per_rev) {
        return Err(PyValueError::new_err(format!(
            "invalid value '{}' for samples_per_rev: must be from 1 to {MAX_SAMPLES_PER_REVOLUTION}",
            request.samples_per_rev
        )));
    }
    let options = SimulationOptions {
        duration,
        samples_per_revolution: request.samples_per_rev as usize,
        ..Default::default()
    };
    Ok(Checked {
        rpm,
        method,
        options,
    })
}

/// What a run recorded, as plain data (built without the GIL).
struct Recorded {
    states: SampleTable,
    perturbations: SampleTable,
    summary: Summary,
    crossings: Vec<Crossing>,
    impacts: Vec<Impact>,
    stats: Stats,
    switches: Vec<(usize, Switch)>,
}

/// Why a run stopped before its end.
pub enum Stop {
    Failed(nbm_runtime::simulate::SimulationError),
    /// Ctrl-C (or another signal handler's exception), to be raised as it is.
    Interrupted(PyErr),
}

/// Runs `simulation` to its end a revolution at a time, between revolutions taking the GIL
/// for a moment to run the signal handlers, so that Ctrl-C stops a long run.
pub fn run_to_end<I: Integrator<Dyn>>(
    simulation: &mut Simulation<'_, Dyn, Engine, I>,
) -> Result<Finish, Stop> {
    loop {
        match simulation.run_revolutions(1) {
            Ok(Some(finish)) => return Ok(finish),
            Ok(None) => Python::attach(|py| py.check_signals()).map_err(Stop::Interrupted)?,
            Err(error) => return Err(Stop::Failed(error)),
        }
    }
}

pub fn simulate(py: Python<'_>, model: &Model, request: Request) -> PyResult<SimulationResult> {
    let checked = check(&request)?;
    let base = model.under_contact(request.contact.as_deref())?;
    let engine = base.at_rpm(checked.rpm);
    let integrator = checked
        .method
        .integrator(engine.dim())
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    let start = rigid_rotation(&engine, drive::rad_per_s(checked.rpm));
    check_fixed_step(py, &engine, &start, &checked.method, request.force)?;
    let options = checked.options;
    let ran = py.detach(|| guarded(|| run(&engine, integrator, start, options)))?;
    let (recorded, finish) = match ran {
        Ok(ran) => ran,
        Err(e) => return Err(SimulationError::new_err(e.to_string())),
    };
    let result = SimulationResult {
        coordinates: engine.dynamic().coordinates().to_vec(),
        recorded,
        finish: finish.as_ref().ok().copied(),
    };
    match finish {
        Ok(_) => Ok(result),
        Err(Stop::Interrupted(error)) => Err(error),
        Err(Stop::Failed(error)) => {
            let exception = SimulationError::new_err(format!("the simulation failed: {error}"));
            exception
                .value(py)
                .setattr("result", Bound::new(py, result)?)?;
            Err(exception)
        }
    }
}

/// A fixed step above the model's limit at the start (`fixed_step_limit`, as `nbm simulate`
/// checks it): ValueError, or with `force` a RuntimeWarning.
fn check_fixed_step(
    py: Python<'_>,
    model: &Engine,
    start: &nbm_runtime::integrate::State<Dyn>,
    method: &Method,
    force: bool,
) -> PyResult<()> {
    let Some(step) = method.fixed_step() else {
        return Ok(());
    };
    let limit = guarded(|| fixed_step_limit(model, start, method.name()))?
        .map_err(|e| SimulationError::new_err(format!("no step limit at the start: {e}")))?;
    let Some(Err(too_large)) = limit.map(|limit| limit.check(step)) else {
        return Ok(());
    };
    if force {
        let message = CString::new(format!("{too_large}; running it as force=True asks"))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        PyErr::warn(py, py.get_type::<PyRuntimeWarning>().as_any(), &message, 1)
    } else {
        Err(PyValueError::new_err(format!(
            "{too_large}; give a smaller step, or force=True to run it anyway"
        )))
    }
}

type Ran = (Recorded, Result<Finish, Stop>);

fn run(
    model: &Engine,
    integrator: AnyIntegrator<Dyn>,
    start: nbm_runtime::integrate::State<Dyn>,
    options: SimulationOptions,
) -> Result<Ran, nbm_runtime::simulate::SimulationError> {
    let mut simulation = Simulation::new(model, integrator, start, options)?;
    let finish = run_to_end(&mut simulation);
    let branches = model.cam_branches();
    let recorded = Recorded {
        states: simulation.states_table(),
        perturbations: simulation.perturbations_table(),
        summary: simulation.summary(),
        crossings: simulation.crossings().to_vec(),
        impacts: simulation.impacts().to_vec(),
        stats: simulation.integrator().stats(),
        switches: model
            .switches()
            .iter()
            .map(|&switch| (branches.get(switch.cam()).copied().unwrap_or(0), switch))
            .collect(),
    };
    Ok((recorded, finish))
}

/// The results of `Model.simulate`.
///
/// `states` and `perturbations` hold what `nbm simulate` writes to states.csv and
/// perturbations.csv (same columns, same values): pandas DataFrames when pandas is installed,
/// else dicts of 1-D arrays by column name. `summary` is what it prints, as a dict; `events`
/// every located crossing (contact losses, landings, lift-offs); `impacts` every landing of a
/// unilateral element with its peak force.
#[pyclass(module = "nbm", name = "Result", frozen)]
pub struct SimulationResult {
    coordinates: Vec<String>,
    recorded: Recorded,
    finish: Option<Finish>,
}

#[pymethods]
impl SimulationResult {
    /// One row per sample, each column named with its unit (docs/model.md, "Outputs"): rev,
    /// angle_deg (within the revolution), t_s, every coordinate (<name>_rad or <name>_m), every
    /// rate (<name>_dot_rad_s, <name>_dot_m_s), every acceleration (<name>_ddot_rad_s2,
    /// <name>_ddot_m_s2), F<j>_N (the force each branch's cam transmits), gap<j>_m and
    /// seat_gap<j>_m of unilateral elements, and lift<j>_m, lift<j>_dot_m_s, lift<j>_ddot_m_s2
    /// (the absolute motion of each branch's valve). Built at each access: keep it in a variable.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        table(py, &self.recorded.states)
    }

    /// One row per sample: rev, angle_deg, t_s, phi0_dot_rad_s, then d_<name>_<unit> and
    /// d_<name>_dot_<unit>_s for every coordinate but the motor (a station's twist φ_s − φ0 in
    /// rad, a deflection itself in m) and <name>_of_lift, a follower's perturbation divided by
    /// its cam's lift. Built at each access.
    #[getter]
    fn perturbations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        table(py, &self.recorded.perturbations)
    }

    /// The summary over the last complete revolution (the whole run while fewer than two are
    /// complete): "window" (from, to: s), "branches" (per branch: peak_follower, peak_twist,
    /// peak_bending, min_contact_force, each with value, normalized, coordinate, t, angle (rad)
    /// and angle_deg (within the revolution); contact_loss, an event; contact and seat for
    /// unilateral elements; leaves_cam: a located loss or a negative contact force), "speed"
    /// (min, max, mean: rad/s, mean_rpm, fluctuation), "withheld" (why the summary gives no
    /// verdict on contact: too few steps or samples a revolution, or a failed run; None when it
    /// gives one) and "finish".
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let summary = &self.recorded.summary;
        let dict = PyDict::new(py);
        let window = PyDict::new(py);
        window.set_item("from", summary.from)?;
        window.set_item("to", summary.to)?;
        dict.set_item("window", window)?;
        let branches = PyList::empty(py);
        for b in &summary.branches {
            let branch = PyDict::new(py);
            branch.set_item("branch", b.branch)?;
            branch.set_item("leaves_cam", b.leaves_cam())?;
            branch.set_item("peak_follower", self.extreme(py, b.peak_follower)?)?;
            branch.set_item("peak_twist", self.extreme(py, b.peak_twist)?)?;
            branch.set_item("peak_bending", self.extreme(py, b.peak_bending)?)?;
            branch.set_item("min_contact_force", self.extreme(py, b.min_contact_force)?)?;
            let loss = b.contact_loss.map(|c| self.event(py, &c)).transpose()?;
            branch.set_item("contact_loss", loss)?;
            let contact = match &b.contact {
                Some(c) => {
                    let d = PyDict::new(py);
                    let separations = PyList::empty(py);
                    for s in &c.separations {
                        let sd = PyDict::new(py);
                        sd.set_item("lift_off", self.event(py, &s.lift_off)?)?;
                        let landing = s.landing.map(|l| self.event(py, &l)).transpose()?;
                        sd.set_item("landing", landing)?;
                        sd.set_item("largest_gap", s.largest_gap)?;
                        sd.set_item("seated", s.seated)?;
                        separations.append(sd)?;
                    }
                    d.set_item("separations", separations)?;
                    d.set_item("impacts_per_revolution", c.impacts_per_revolution)?;
                    d.set_item("peak_impact_force", c.peak_impact_force)?;
                    d.set_item("landing_velocity", c.landing_velocity)?;
                    d.set_item("chattering", c.chattering)?;
                    Some(d)
                }
                None => None,
            };
            branch.set_item("contact", contact)?;
            let seat = match &b.seat {
                Some(s) => {
                    let d = PyDict::new(py);
                    d.set_item("landings_per_revolution", s.landings_per_revolution)?;
                    d.set_item("bounces_per_revolution", s.bounces_per_revolution)?;
                    d.set_item("seating_velocity", s.seating_velocity)?;
                    d.set_item("chattering", s.chattering)?;
                    Some(d)
                }
                None => None,
            };
            branch.set_item("seat", seat)?;
            branches.append(branch)?;
        }
        dict.set_item("branches", branches)?;
        let s = &summary.speed;
        let speed = PyDict::new(py);
        speed.set_item("min", s.min)?;
        speed.set_item("max", s.max)?;
        speed.set_item("mean", s.mean)?;
        speed.set_item("mean_rpm", s.mean * 60.0 / std::f64::consts::TAU)?;
        speed.set_item("fluctuation", s.fluctuation)?;
        dict.set_item("speed", speed)?;
        dict.set_item("withheld", summary.withheld.map(|why| why.to_string()))?;
        dict.set_item("finish", self.finish(py)?)?;
        Ok(dict)
    }

    /// How the run ended: a dict with "kind" ("completed", "steady", "not steady" or
    /// "stopped") and "revolutions" ("deviation" and "coordinate" for a steady-state test);
    /// None for a run that failed.
    #[getter]
    fn finish<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(finish) = self.finish else {
            return Ok(None);
        };
        let dict = PyDict::new(py);
        match finish {
            Finish::Completed { revolutions } => {
                dict.set_item("kind", "completed")?;
                dict.set_item("revolutions", revolutions)?;
            }
            Finish::Steady {
                revolutions,
                deviation,
            } => {
                dict.set_item("kind", "steady")?;
                dict.set_item("revolutions", revolutions)?;
                dict.set_item("deviation", deviation)?;
            }
            Finish::NotSteady {
                revolutions,
                deviation,
                coordinate,
            } => {
                dict.set_item("kind", "not steady")?;
                dict.set_item("revolutions", revolutions)?;
                dict.set_item("deviation", deviation)?;
                dict.set_item("coordinate", self.name(coordinate))?;
            }
            Finish::Stopped { event, t } => {
                dict.set_item("kind", "stopped")?;
                dict.set_item("event", event)?;
                dict.set_item("t", t)?;
            }
        }
        Ok(Some(dict))
    }

    /// Every located crossing, in time order: dicts with "kind" ("contact": a bilateral cam's
    /// contact force; "unilateral": a unilateral element engaging or releasing; "user"),
    /// "branch", "element" ("contact" or "seat" for unilateral ones), "direction" ("rising" or
    /// "falling"), "t", "angle" (rad), "angle_deg" (within the revolution), "rate" (m/s, for
    /// unilateral elements), "chatter" and "contact_loss".
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for crossing in &self.recorded.crossings {
            list.append(self.event(py, crossing)?)?;
        }
        Ok(list)
    }

    /// Every landing of a unilateral element: dicts with "branch", "element" ("contact" or
    /// "seat"), "landing" (its event) and "peak_force" (N, until it released).
    #[getter]
    fn impacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for impact in &self.recorded.impacts {
            let dict = PyDict::new(py);
            if let Some(&(branch, switch)) = self.recorded.switches.get(impact.switch) {
                dict.set_item("branch", branch)?;
                dict.set_item("element", element(switch))?;
            }
            dict.set_item("landing", self.event(py, &impact.landing)?)?;
            dict.set_item("peak_force", impact.peak_force)?;
            list.append(dict)?;
        }
        Ok(list)
    }

    /// The integrator's work: steps, accepted, rejected, evaluations, jacobians,
    /// factorizations.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.recorded.stats;
        let dict = PyDict::new(py);
        dict.set_item("steps", s.steps)?;
        dict.set_item("accepted", s.accepted)?;
        dict.set_item("rejected", s.rejected)?;
        dict.set_item("evaluations", s.evaluations)?;
        dict.set_item("jacobians", s.jacobians)?;
        dict.set_item("factorizations", s.factorizations)?;
        Ok(dict)
    }

    /// The model's coordinate names.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.coordinates.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "<nbm.Result: {} samples, {} events>",
            self.recorded.states.rows.len(),
            self.recorded.crossings.len()
        )
    }
}

impl SimulationResult {
    fn name(&self, coordinate: usize) -> Option<&str> {
        self.coordinates.get(coordinate).map(String::as_str)
    }

    fn extreme<'py>(
        &self,
        py: Python<'py>,
        extreme: Option<Extreme>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(e) = extreme else {
            return Ok(None);
        };
        let dict = PyDict::new(py);
        dict.set_item("value", e.value)?;
        dict.set_item("normalized", e.normalized)?;
        dict.set_item("coordinate", self.name(e.coordinate))?;
        dict.set_item("t", e.t)?;
        dict.set_item("angle", e.angle)?;
        dict.set_item("angle_deg", degrees_in_revolution(e.angle))?;
        Ok(Some(dict))
    }

    fn event<'py>(&self, py: Python<'py>, crossing: &Crossing) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        let (kind, branch, element_name, index) = match crossing.source {
            EventSource::Contact { branch } => ("contact", Some(branch), None, None),
            EventSource::Unilateral { branch, element: e } => {
                ("unilateral", Some(branch), Some(element(e)), None)
            }
            EventSource::User { index } => ("user", None, None, Some(index)),
        };
        dict.set_item("kind", kind)?;
        dict.set_item("branch", branch)?;
        dict.set_item("element", element_name)?;
        if let Some(index) = index {
            dict.set_item("index", index)?;
        }
        let direction = match crossing.direction {
            Direction::Rising => "rising",
            Direction::Falling => "falling",
            Direction::Either => "either",
        };
        dict.set_item("direction", direction)?;
        dict.set_item("t", crossing.t)?;
        dict.set_item("angle", crossing.angle)?;
        dict.set_item("angle_deg", degrees_in_revolution(crossing.angle))?;
        dict.set_item("rate", crossing.rate)?;
        dict.set_item("chatter", crossing.chatter)?;
        dict.set_item("contact_loss", crossing.is_contact_loss())?;
        Ok(dict)
    }
}

fn element(switch: Switch) -> &'static str {
    match switch {
        Switch::Contact { .. } => "contact",
        Switch::Seat { .. } => "seat",
    }
}

/// A table as a pandas DataFrame, or as a dict of columns where pandas is not installed.
fn table<'py>(py: Python<'py>, table: &SampleTable) -> PyResult<Bound<'py, PyAny>> {
    match py.import("pandas") {
        Ok(pandas) => {
            let array = rows_out(py, &table.rows, table.header.len());
            let kwargs = PyDict::new(py);
            kwargs.set_item("columns", table.header.clone())?;
            pandas.getattr("DataFrame")?.call((array,), Some(&kwargs))
        }
        Err(error) if error.is_instance_of::<PyImportError>(py) => {
            let dict = PyDict::new(py);
            for (k, name) in table.header.iter().enumerate() {
                let column: Vec<f64> = table
                    .rows
                    .iter()
                    .map(|row| row.get(k).copied().unwrap_or(f64::NAN))
                    .collect();
                dict.set_item(name, PyArray1::from_vec(py, column))?;
            }
            Ok(dict.into_any())
        }
        Err(error) => Err(error),
    }
}
