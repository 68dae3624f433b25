//! [`JitModel`]: a [`DynamicModel`] whose equations run as compiled code.

use std::sync::Arc;
use std::time::Duration;

use nalgebra::{DVector, Dyn};
use nbm_runtime::coordinate::Coordinate;
use nbm_runtime::drive::Drive;
use nbm_runtime::position::Cam;
use nbm_runtime::{ContactLaw, DynamicModel, Engagement, JacobiansOf, MatricesOf, Switch, System};

use crate::code::{Code, Faults};
use crate::JitError;

/// A [`DynamicModel`] compiled to machine code: `residual`, `acceleration`, `jacobians` and
/// `energy` run the compiled functions; everything else (names, cams, contact forces, the
/// matrices) is the interpreter's. Cloning shares the compiled code.
#[derive(Clone, Debug)]
pub struct JitModel {
    dynamic: DynamicModel,
    code: Arc<Code>,
    /// The parameter values in the order the code reads them.
    params: Vec<f64>,
}

impl JitModel {
    /// Compiles `dynamic`'s equations.
    pub fn compile(dynamic: DynamicModel) -> Result<JitModel, JitError> {
        Self::compile_with(dynamic, Faults::default())
    }

    pub(crate) fn compile_with(
        dynamic: DynamicModel,
        faults: Faults,
    ) -> Result<JitModel, JitError> {
        let code = Arc::new(Code::compile(dynamic.ir(), faults)?);
        Ok(Self::on(code, dynamic))
    }

    fn on(code: Arc<Code>, dynamic: DynamicModel) -> JitModel {
        JitModel {
            params: code.parameters(&dynamic),
            dynamic,
            code,
        }
    }

    /// `dynamic` on this model's compiled code, without compiling: it must have the same
    /// structure (the same descriptor matrix, contact laws and seats), its parameters may differ.
    pub fn with_model(&self, dynamic: DynamicModel) -> Result<JitModel, JitError> {
        if dynamic.ir() != &self.code.ir {
            return Err(JitError::Structure);
        }
        Ok(Self::on(Arc::clone(&self.code), dynamic))
    }

    /// The interpreted model this one was compiled from.
    pub fn dynamic(&self) -> &DynamicModel {
        &self.dynamic
    }

    /// The same model driven by `drive`, on the same code.
    pub fn with_drive(&self, drive: Drive) -> JitModel {
        Self::on(Arc::clone(&self.code), self.dynamic.with_drive(drive))
    }

    /// The same model run at `rpm` (see [`DynamicModel::at_rpm`]), on the same code.
    pub fn at_rpm(&self, rpm: f64) -> JitModel {
        Self::on(Arc::clone(&self.code), self.dynamic.at_rpm(rpm))
    }

    /// How long compiling took.
    pub fn compile_time(&self) -> Duration {
        self.code.compile_time
    }

    /// Whether `other` runs on the very same compiled code.
    pub fn shares_code_with(&self, other: &JitModel) -> bool {
        Arc::ptr_eq(&self.code, &other.code)
    }
}

impl System<Dyn> for JitModel {
    fn dim(&self) -> Dyn {
        Dyn(self.dynamic.dof())
    }
    fn coordinate(&self, i: usize) -> &str {
        System::coordinate(&self.dynamic, i)
    }
    fn coordinate_layout(&self, i: usize) -> Coordinate {
        System::coordinate_layout(&self.dynamic, i)
    }
    fn residual(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        r: &mut DVector<f64>,
    ) {
        self.code.residual(
            &self.dynamic,
            &self.params,
            t,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            r.as_mut_slice(),
        )
    }
    fn acceleration(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, qdd: &mut DVector<f64>) {
        self.code.acceleration(
            &self.dynamic,
            &self.params,
            t,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_mut_slice(),
        )
    }
    fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, out: &mut MatricesOf<Dyn>) {
        self.dynamic.matrices(t, q, qd, out)
    }
    fn jacobians(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut JacobiansOf<Dyn>,
    ) {
        out.dr_dq.fill(0.0);
        out.dr_dqd.fill(0.0);
        out.dr_dqdd.fill(0.0);
        self.code.jacobians(
            &self.dynamic,
            &self.params,
            t,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            [
                out.dr_dq.as_mut_slice(),
                out.dr_dqd.as_mut_slice(),
                out.dr_dqdd.as_mut_slice(),
            ],
        )
    }
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.code
            .energy(&self.dynamic, &self.params, q.as_slice(), qd.as_slice())
    }
    fn cams(&self) -> &[Cam] {
        self.dynamic.cams()
    }
    fn cam_branches(&self) -> &[usize] {
        self.dynamic.cam_branches()
    }
    fn contact_laws(&self) -> &[ContactLaw] {
        self.dynamic.contact_laws()
    }
    fn contact_force(&self, cam: usize, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.dynamic.contact_force(cam, q, qd)
    }
    fn switches(&self) -> &[Switch] {
        self.dynamic.switches()
    }
    fn engagement(&self, k: usize, q: &DVector<f64>, qd: &DVector<f64>) -> Engagement {
        self.dynamic.engagement(k, q, qd)
    }
}
