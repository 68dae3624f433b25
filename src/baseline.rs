//! The dense baseline: what a user would write without a compiler. It walks the model's terms
//! at every call, assembles dense `DMatrix` Mj, Mb, Mc and Feq, and solves `Mj q̈ = Feq − Mb q̇ − Mc q`
//! by LU. Benchmarks measure the generated code against it.

use nbm_core::ir::{Factor, Ir, Param, Var};
use nbm_core::yaml::{self, ParamsState};
use nbm_runtime::drive::{Drive, Torque};
use nbm_runtime::nalgebra::{DMatrix, DVector};
use nbm_runtime::params::{
    self, AdditionalParams, BendingStation, CamParams, MainParams, MotorParams, Shaft,
    StationParams,
};
use nbm_runtime::position::{Cam, Lift};

/// A model evaluated densely from its IR.
pub struct DenseModel {
    ir: Ir,
    inertia: Vec<f64>,
    shaft: Vec<(f64, f64)>,
    chain: Vec<(f64, f64)>,
    closing: Vec<(f64, f64, f64)>,
    additional: Vec<(f64, f64)>,
    bending_stiffness: DMatrix<f64>,
    bending_damping: DMatrix<f64>,
    cams: Vec<Cam>,
    drive: Drive,
}

/// The dense matrix form at one state.
pub struct DenseMatrices {
    pub mj: DMatrix<f64>,
    pub mb: DMatrix<f64>,
    pub mc: DMatrix<f64>,
    pub feq: DVector<f64>,
}

impl DenseModel {
    /// A model from a YAML descriptor with complete parameters.
    pub fn from_yaml(source: &str) -> Result<DenseModel, String> {
        let loaded = yaml::load(source).map_err(|e| format!("{e:?}"))?;
        let ParamsState::Complete(values) = loaded.params else {
            return Err("the descriptor's parameters are incomplete".to_string());
        };
        let ir = Ir::new(loaded.layout);
        let l = &ir.layout;
        let name = |coord: usize| l.coordinates[coord].as_str();
        let err = |e: nbm_runtime::ParamError| e.to_string();

        let motor = MotorParams::from(&values.motor);
        let mut inertia = vec![motor.inertia];
        inertia.extend(values.stations.iter().map(|s| s.inertia));
        inertia.extend(values.mains.iter().map(|m| m.mass));
        inertia.extend(values.additionals.iter().map(|a| a.mass));
        let mut bending_masses = Vec::new();
        let (mut bending_stiffness, mut bending_damping) =
            (DMatrix::zeros(0, 0), DMatrix::zeros(0, 0));
        if let Some(b) = &values.bending {
            let stations: Vec<BendingStation> =
                b.stations.iter().map(BendingStation::from).collect();
            let shaft = Shaft::try_from(&b.shaft).map_err(|e| e.to_string())?;
            let names: Vec<&str> = l.bendings.iter().map(|w| name(w.coord)).collect();
            let matrices =
                params::bending_matrices(&stations, &shaft, b.zeta, &names).map_err(err)?;
            (bending_masses, bending_stiffness, bending_damping) =
                (matrices.masses, matrices.stiffness, matrices.damping);
        }
        inertia.extend(&bending_masses);
        for (coord, &i) in inertia.iter().enumerate() {
            params::positive(i, name(coord), "inertia").map_err(err)?;
        }

        let spring = |stiffness: f64, damping, coord: usize, what| -> Result<(f64, f64), String> {
            let k = params::non_negative(stiffness, name(coord), what).map_err(err)?;
            let b = params::damping_coefficient(damping, k, inertia[coord], name(coord), what)
                .map_err(err)?;
            Ok((k, b))
        };
        let mut shaft = Vec::new();
        for (s, v) in l.stations.iter().zip(&values.stations) {
            let p = StationParams::from(v);
            shaft.push(spring(p.stiffness, p.damping, s.coord, "stiffness")?);
        }
        let (mut chain, mut closing) = (Vec::new(), Vec::new());
        for (m, v) in l.mains.iter().zip(&values.mains) {
            let p = MainParams::from(v);
            chain.push(spring(p.stiffness, p.damping, m.coord, "stiffness")?);
            let (c, b) = spring(
                p.closing.stiffness,
                p.closing.damping,
                m.coord,
                "closing.stiffness",
            )?;
            closing.push((c, b, p.closing.force));
        }
        let mut additional = Vec::new();
        for (a, v) in l.additionals.iter().zip(&values.additionals) {
            let p = AdditionalParams::from(v);
            additional.push(spring(p.stiffness, p.damping, a.coord, "stiffness")?);
        }
        let cams = values
            .cams
            .iter()
            .map(|c| params::cam(&CamParams::from(c), "cam").map_err(err))
            .collect::<Result<_, _>>()?;
        Ok(DenseModel {
            ir,
            inertia,
            shaft,
            chain,
            closing,
            additional,
            bending_stiffness,
            bending_damping,
            cams,
            drive: motor.drive,
        })
    }

    pub fn dof(&self) -> usize {
        self.ir.dof()
    }

    fn param(&self, param: Param) -> f64 {
        match param {
            Param::Inertia(k) => self.inertia[k],
            Param::ShaftStiffness(s) => self.shaft[s].0,
            Param::ShaftDamping(s) => self.shaft[s].1,
            Param::ChainStiffness(i) => self.chain[i].0,
            Param::ChainDamping(i) => self.chain[i].1,
            Param::ClosingStiffness(i) => self.closing[i].0,
            Param::ClosingDamping(i) => self.closing[i].1,
            Param::ClosingForce(i) => self.closing[i].2,
            Param::AdditionalStiffness(a) => self.additional[a].0,
            Param::AdditionalDamping(a) => self.additional[a].1,
            Param::BendingStiffness(a, b) => self.bending_stiffness[(a, b)],
            Param::BendingDamping(a, b) => self.bending_damping[(a, b)],
        }
    }

    /// Assembles the dense matrix form at a state.
    pub fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>) -> DenseMatrices {
        let n = self.dof();
        let lifts: Vec<Lift> = self
            .ir
            .layout
            .cams
            .iter()
            .zip(&self.cams)
            .map(|(site, cam)| cam.eval(q[site.station]))
            .collect();
        let drive: Torque = self.drive.torque(t, q[0], qd[0]);
        let mut m = DenseMatrices {
            mj: DMatrix::zeros(n, n),
            mb: DMatrix::zeros(n, n),
            mc: DMatrix::zeros(n, n),
            feq: DVector::zeros(n),
        };
        for row in &self.ir.rows {
            for term in self.ir.row_terms(row) {
                let factor = match term.factor {
                    Factor::One => 1.0,
                    Factor::Lift(c) => lifts[c].value,
                    Factor::Slope(c) => lifts[c].d1,
                    Factor::CurvatureRate(c) => lifts[c].d2 * qd[self.ir.cam_coord(c)],
                    Factor::Drive => drive.value,
                };
                let sign = if term.negative { -1.0 } else { 1.0 };
                let value = sign * term.param.map_or(1.0, |p| self.param(p)) * factor;
                let i = row.coord;
                match term.var {
                    Var::Acc(k) => m.mj[(i, k)] += value,
                    Var::Vel(k) => m.mb[(i, k)] += value,
                    Var::Pos(k) => m.mc[(i, k)] += value,
                    Var::One => m.feq[i] -= value,
                }
            }
        }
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

    /// The accelerations, by LU of the dense Mj.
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
