//! The dense baseline: what a user would write without a compiler. Every call assembles dense
//! `DMatrix` Mj, Mb, Mc and Feq from the model's terms (through `DynamicModel::matrices`) and
//! solves `Mj q̈ = Feq − Mb q̇ − Mc q` by LU. Benchmarks measure the generated code against it.

use nbm_runtime::nalgebra::{DVector, Dyn};
use nbm_runtime::{DynamicModel, LoadError, MatricesOf};

pub struct DenseModel {
    model: DynamicModel,
}

impl DenseModel {
    /// A model from a YAML descriptor with complete parameters.
    pub fn from_yaml(source: &str) -> Result<DenseModel, LoadError> {
        DynamicModel::from_yaml(source).map(|model| DenseModel { model })
    }

    /// Assembles the dense matrix form at a state.
    pub fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>) -> MatricesOf<Dyn> {
        let mut m = MatricesOf::<Dyn>::zeros(self.model.dof());
        self.model.matrices(t, q, qd, &mut m);
        m
    }

    /// The residual `Mj q̈ + Mb q̇ + Mc q − Feq`.
    pub fn residual(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64> {
        let m = self.matrices(t, q, qd);
        &m.mj * qdd + &m.mb * qd + &m.mc * q - &m.feq
    }

    /// The accelerations, by LU of the dense Mj (`None` where Mj is singular).
    pub fn acceleration(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
    ) -> Option<DVector<f64>> {
        let m = self.matrices(t, q, qd);
        let rhs = &m.feq - &m.mb * qd - &m.mc * q;
        m.mj.lu().solve(&rhs)
    }
}
