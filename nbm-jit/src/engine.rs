//! [`Engine`]: the compiled model where there is one, else the interpreter.

use nalgebra::{DVector, Dyn};
use nbm_runtime::coordinate::Coordinate;
use nbm_runtime::drive::Drive;
use nbm_runtime::position::Cam;
use nbm_runtime::{ContactLaw, DynamicModel, Engagement, JacobiansOf, MatricesOf, Switch, System};

#[cfg(feature = "cranelift")]
use crate::JitModel;

/// Set to any value, makes every compilation fail: how the tests see the fallback at work.
const INJECT_FAILURE: &str = "NBM_JIT_INJECT_FAILURE";

/// How a tool evaluates a model known at run time.
#[derive(Clone, Debug)]
pub enum Engine {
    /// Compiled by Cranelift.
    #[cfg(feature = "cranelift")]
    Jit(JitModel),
    /// Interpreted: asked for, or the JIT is not built in or failed.
    Interpreter(DynamicModel),
}

impl Engine {
    /// The JIT when `jit` is asked for and built in, else the interpreter. A compilation that
    /// fails falls back to the interpreter, with a one-line notice saying why.
    pub fn new(dynamic: DynamicModel, jit: bool) -> (Engine, Option<String>) {
        #[cfg(feature = "cranelift")]
        if jit {
            let faults = crate::code::Faults {
                fail_to_compile: std::env::var_os(INJECT_FAILURE).is_some(),
                ..Default::default()
            };
            return match JitModel::compile_with(dynamic.clone(), faults) {
                Ok(model) => (Engine::Jit(model), None),
                Err(e) => (
                    Engine::Interpreter(dynamic),
                    Some(format!(
                        "{e}; running the interpreter (the same results, slower)"
                    )),
                ),
            };
        }
        let _ = jit;
        (Engine::Interpreter(dynamic), None)
    }

    /// The interpreted model: the parameters, the structure and the drive.
    pub fn dynamic(&self) -> &DynamicModel {
        match self {
            #[cfg(feature = "cranelift")]
            Engine::Jit(model) => model.dynamic(),
            Engine::Interpreter(model) => model,
        }
    }

    /// Whether the model runs as compiled code.
    pub fn is_compiled(&self) -> bool {
        !matches!(self, Engine::Interpreter(_))
    }

    /// `dynamic` evaluated the same way: on this engine's compiled code when it has the same
    /// structure (a variant of a sweep, another speed), compiled anew when not.
    pub fn with_model(&self, dynamic: DynamicModel) -> Engine {
        match self {
            #[cfg(feature = "cranelift")]
            Engine::Jit(model) => match model.with_model(dynamic.clone()) {
                Ok(model) => Engine::Jit(model),
                Err(_) => Engine::new(dynamic, true).0,
            },
            Engine::Interpreter(_) => Engine::Interpreter(dynamic),
        }
    }

    /// The same model driven by `drive`.
    pub fn with_drive(&self, drive: Drive) -> Engine {
        self.with_model(self.dynamic().with_drive(drive))
    }

    /// The same model run at `rpm` (see [`DynamicModel::at_rpm`]).
    pub fn at_rpm(&self, rpm: f64) -> Engine {
        self.with_model(self.dynamic().at_rpm(rpm))
    }

    fn system(&self) -> &dyn System<Dyn> {
        match self {
            #[cfg(feature = "cranelift")]
            Engine::Jit(model) => model,
            Engine::Interpreter(model) => model,
        }
    }
}

impl System<Dyn> for Engine {
    fn dim(&self) -> Dyn {
        self.system().dim()
    }
    fn coordinate(&self, i: usize) -> &str {
        self.system().coordinate(i)
    }
    fn coordinate_layout(&self, i: usize) -> Coordinate {
        self.system().coordinate_layout(i)
    }
    fn residual(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        r: &mut DVector<f64>,
    ) {
        self.system().residual(t, q, qd, qdd, r)
    }
    fn acceleration(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, qdd: &mut DVector<f64>) {
        self.system().acceleration(t, q, qd, qdd)
    }
    fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, out: &mut MatricesOf<Dyn>) {
        self.system().matrices(t, q, qd, out)
    }
    fn jacobians(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut JacobiansOf<Dyn>,
    ) {
        self.system().jacobians(t, q, qd, qdd, out)
    }
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.system().energy(q, qd)
    }
    fn cams(&self) -> &[Cam] {
        self.system().cams()
    }
    fn cam_branches(&self) -> &[usize] {
        self.system().cam_branches()
    }
    fn contact_laws(&self) -> &[ContactLaw] {
        self.system().contact_laws()
    }
    fn contact_force(&self, cam: usize, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.system().contact_force(cam, q, qd)
    }
    fn switches(&self) -> &[Switch] {
        self.system().switches()
    }
    fn engagement(&self, k: usize, q: &DVector<f64>, qd: &DVector<f64>) -> Engagement {
        self.system().engagement(k, q, qd)
    }
}
