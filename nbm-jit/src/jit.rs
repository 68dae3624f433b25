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

/// A [`DynamicModel`] compiled to machine code: `residual`, `acceleration`, `jacobians`,
/// `energy`, the contact forces and the engagements run compiled functions; the rest (names,
/// cams, the matrices) is the interpreter's. Cloning shares the compiled code.
///
/// `acceleration` is compiled with the model, each other method the first time it is called.
/// Should one of them fail to compile (never seen: the same lowering compiled `acceleration`),
/// that method is interpreted.
#[derive(Clone, Debug)]
pub struct JitModel {
    dynamic: DynamicModel,
    code: Arc<Code>,
    /// The parameter values in the order the code reads them.
    params: Vec<f64>,
}

impl JitModel {
    /// Compiles `dynamic`'s equations (`acceleration` now, the others on first use).
    pub fn compile(dynamic: DynamicModel) -> Result<JitModel, JitError> {
        Self::compile_with(dynamic, Faults::default())
    }

    pub(crate) fn compile_with(
        dynamic: DynamicModel,
        faults: Faults,
    ) -> Result<JitModel, JitError> {
        let code = Arc::new(Code::new(dynamic.ir(), faults)?);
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

    /// Compiles every method not compiled yet, rather than on first use.
    pub fn compile_all(&self) -> Result<(), JitError> {
        self.code.compile_all()
    }

    /// How long compiling has taken so far, every method compiled together (shared by all the
    /// models on this code).
    pub fn compile_time(&self) -> Duration {
        self.code.compile_time()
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
        let (vq, vqd, vqdd) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
        let model = &self.dynamic;
        if !self
            .code
            .residual(model, &self.params, t, vq, vqd, vqdd, r.as_mut_slice())
        {
            model.residual(t, q, qd, qdd, r)
        }
    }
    fn acceleration(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, qdd: &mut DVector<f64>) {
        let (vq, vqd) = (q.as_slice(), qd.as_slice());
        let model = &self.dynamic;
        if !self
            .code
            .acceleration(model, &self.params, t, vq, vqd, qdd.as_mut_slice())
        {
            model.acceleration(t, q, qd, qdd)
        }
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
        let outputs = [
            out.dr_dq.as_mut_slice(),
            out.dr_dqd.as_mut_slice(),
            out.dr_dqdd.as_mut_slice(),
        ];
        let (vq, vqd, vqdd) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
        let model = &self.dynamic;
        if !self
            .code
            .jacobians(model, &self.params, t, vq, vqd, vqdd, outputs)
        {
            model.jacobians(t, q, qd, qdd, out)
        }
    }
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        let model = &self.dynamic;
        self.code
            .energy(model, &self.params, q.as_slice(), qd.as_slice())
            .unwrap_or_else(|| model.energy(q, qd))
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
        let model = &self.dynamic;
        self.code
            .contact_force(model, &self.params, cam, q.as_slice(), qd.as_slice())
            .unwrap_or_else(|| model.contact_force(cam, q, qd))
    }
    fn switches(&self) -> &[Switch] {
        self.dynamic.switches()
    }
    fn engagement(&self, k: usize, q: &DVector<f64>, qd: &DVector<f64>) -> Engagement {
        let model = &self.dynamic;
        self.code
            .engagement(model, &self.params, k, q.as_slice(), qd.as_slice())
            .unwrap_or_else(|| model.engagement(k, q, qd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_is_compiled_up_to_a_number_of_terms() {
        let text = include_str!("../../examples/models/camshaft16.yaml");
        let ir = DynamicModel::from_yaml(text).unwrap().ir().clone();
        let terms: usize = ir.rows.iter().map(|row| ir.row_terms(row).len()).sum();
        assert!(crate::code::within(&ir, terms).is_ok());
        let error = crate::code::within(&ir, terms - 1).unwrap_err();
        assert_eq!(
            error,
            JitError::TooLarge {
                terms,
                limit: terms - 1
            }
        );
        assert!(error
            .to_string()
            .starts_with(&format!("the model has {terms} terms")));
        println!("the 16-BM has {terms} terms");
    }

    #[test]
    fn a_method_that_fails_to_compile_on_first_use_is_interpreted() {
        let text = include_str!("../../examples/models/valve_bounce.yaml");
        let dynamic = DynamicModel::from_yaml(text).unwrap();
        let faults = Faults {
            fail_on_first_use: true,
            ..Faults::default()
        };
        let jit = JitModel::compile_with(dynamic.clone(), faults).unwrap();
        assert!(jit.compile_all().is_err());
        let n = dynamic.dof();
        let q = DVector::from_fn(n, |i, _| if i < n - 2 { 0.3 } else { -1e-4 });
        let qd = DVector::from_element(n, 50.0);
        let qdd = DVector::from_element(n, 10.0);
        let (mut a, mut b) = (DVector::zeros(n), DVector::zeros(n));
        System::residual(&jit, 0.0, &q, &qd, &qdd, &mut a);
        dynamic.residual(0.0, &q, &qd, &qdd, &mut b);
        assert_eq!(a, b);
        let (mut ja, mut jb) = (JacobiansOf::<Dyn>::zeros(n), JacobiansOf::<Dyn>::zeros(n));
        System::jacobians(&jit, 0.0, &q, &qd, &qdd, &mut ja);
        dynamic.jacobians(0.0, &q, &qd, &qdd, &mut jb);
        assert_eq!(ja, jb);
        assert_eq!(System::energy(&jit, &q, &qd), dynamic.energy(&q, &qd));
        assert_eq!(
            System::contact_force(&jit, 0, &q, &qd),
            dynamic.contact_force(0, &q, &qd)
        );
        assert_eq!(
            System::engagement(&jit, 0, &q, &qd),
            dynamic.engagement(0, &q, &qd)
        );
    }
}
