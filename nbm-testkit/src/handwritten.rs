//! The study case's 16-BM with bending written by hand in nalgebra, as an expert would without
//! nbm: plain arrays of coefficients, the equations of docs/model.md, "Equations of motion",
//! derived on paper for this one structure (16 typical branches: a cam station, a follower, a
//! valve, bending under the cam), and loops over the branches. It is the fourth contender of the
//! benchmarks (the generated code should be no slower) and, derived without the IR, one more
//! check of the generated code (`tests/handwritten.rs`).
//!
//! Coordinates in the order of docs/model.md, "Coordinates": `phi0`, `phi1..16`, `y1..16`,
//! `z1..16`, `w1..16`. The shaft stations are in series, motor first; cam j sits on station j.

use nbm_runtime::coordinate::{Coordinate, Kind};
use nbm_runtime::drive::Drive;
use nbm_runtime::nalgebra::{SMatrix, SVector};
use nbm_runtime::params::{self, Damping, ParamError};
use nbm_runtime::position::{Cam, Lift};
use nbm_runtime::{Jacobians, Matrices, Model};

use crate::models::Camshaft16Params;

/// Branches.
const B: usize = 16;
/// Degrees of freedom.
const N: usize = 1 + 4 * B;
// The first coordinate of each block: stations, followers (main masses), valves (additional
// masses), bending stations.
const PHI: usize = 1;
const Y: usize = PHI + B;
const Z: usize = Y + B;
const W: usize = Z + B;

const COORDINATES: [&str; N] = [
    "phi0", "phi1", "phi2", "phi3", "phi4", "phi5", "phi6", "phi7", "phi8", "phi9", "phi10",
    "phi11", "phi12", "phi13", "phi14", "phi15", "phi16", "y1", "y2", "y3", "y4", "y5", "y6", "y7",
    "y8", "y9", "y10", "y11", "y12", "y13", "y14", "y15", "y16", "z1", "z2", "z3", "z4", "z5",
    "z6", "z7", "z8", "z9", "z10", "z11", "z12", "z13", "z14", "z15", "z16", "w1", "w2", "w3",
    "w4", "w5", "w6", "w7", "w8", "w9", "w10", "w11", "w12", "w13", "w14", "w15", "w16",
];

/// Every branch has a cam, cam j on branch j + 1.
const CAM_BRANCHES: [usize; B] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16];

/// The 16-BM with bending, by hand. Arrays are indexed by branch, 0-based: entry j belongs to
/// branch j + 1.
#[derive(Clone, Debug)]
pub struct Handwritten16 {
    motor_inertia: f64,
    inv_motor_inertia: f64,
    drive: Drive,
    /// Station j and the shaft segment into it, from station j − 1 (the motor for j = 0).
    station_inertia: [f64; B],
    inv_station_inertia: [f64; B],
    shaft_stiffness: [f64; B],
    shaft_damping: [f64; B],
    cams: [Cam; B],
    /// The follower, its contact with the cam (c, b) and its closing spring (c′, b′, g).
    follower_mass: [f64; B],
    inv_follower_mass: [f64; B],
    contact_stiffness: [f64; B],
    contact_damping: [f64; B],
    closing_stiffness: [f64; B],
    closing_damping: [f64; B],
    closing_force: [f64; B],
    /// The valve and the stem joining it to the follower.
    valve_mass: [f64; B],
    inv_valve_mass: [f64; B],
    valve_stiffness: [f64; B],
    valve_damping: [f64; B],
    bending_mass: [f64; B],
    inv_bending_mass: [f64; B],
    /// K = α⁻¹ and the modal damping B of the shaft in bending.
    bending_stiffness: SMatrix<f64, B, B>,
    bending_damping: SMatrix<f64, B, B>,
}

/// The damping coefficient of an element of `stiffness` on `inertia`: b = 2ζ√(m c)
/// (docs/model.md, "Parameters").
fn coefficient(damping: Damping, stiffness: f64, inertia: f64) -> f64 {
    match damping {
        Damping::Coefficient(b) => b,
        Damping::Zeta(zeta) => 2.0 * zeta * (inertia * stiffness).sqrt(),
    }
}

/// The element forces of docs/model.md, "Equations of motion", positive in compression, with the
/// bending restoring force.
struct Forces {
    /// T_j of the segment into station j; `shaft[B]` = 0 ends the series.
    shaft: [f64; B + 1],
    /// F_j = c (w − y) + b (ẇ − ẏ): the contact force.
    contact: [f64; B],
    /// H_j = c′ (P + y) + b′ (Ṗ + ẏ) + g.
    closing: [f64; B],
    /// G_j = ca (y − z) + ba (ẏ − ż).
    valve: [f64; B],
    /// (K w + B ẇ)_j.
    bending: SVector<f64, B>,
}

impl Handwritten16 {
    /// The model from the study case's parameters. Cams and bending go through the runtime's
    /// constructors, which validate them (a cam is precomputed, K and B derived); the other values
    /// are taken as they are.
    pub fn new(p: &Camshaft16Params) -> Result<Handwritten16, ParamError> {
        let bending = params::bending(&p.bending, core::array::from_fn(|j| COORDINATES[W + j]))?;
        let mut cams = Vec::with_capacity(B);
        for (j, cam) in p.cams.iter().enumerate() {
            cams.push(params::cam(cam, &format!("cam{}", j + 1))?);
        }
        let cams: [Cam; B] = cams.try_into().expect("one cam per branch");
        let station_inertia = p.stations.map(|s| s.inertia);
        let follower_mass = p.mains.map(|m| m.mass);
        let valve_mass = p.additionals.map(|a| a.mass);
        Ok(Handwritten16 {
            motor_inertia: p.motor.inertia,
            inv_motor_inertia: 1.0 / p.motor.inertia,
            drive: p.motor.drive.clone(),
            station_inertia,
            inv_station_inertia: station_inertia.map(|inertia| 1.0 / inertia),
            shaft_stiffness: p.stations.map(|s| s.stiffness),
            shaft_damping: p
                .stations
                .map(|s| coefficient(s.damping, s.stiffness, s.inertia)),
            cams,
            follower_mass,
            inv_follower_mass: follower_mass.map(|m| 1.0 / m),
            contact_stiffness: p.mains.map(|m| m.stiffness),
            contact_damping: p.mains.map(|m| coefficient(m.damping, m.stiffness, m.mass)),
            closing_stiffness: p.mains.map(|m| m.closing.stiffness),
            closing_damping: p
                .mains
                .map(|m| coefficient(m.closing.damping, m.closing.stiffness, m.mass)),
            closing_force: p.mains.map(|m| m.closing.force),
            valve_mass,
            inv_valve_mass: valve_mass.map(|m| 1.0 / m),
            valve_stiffness: p.additionals.map(|a| a.stiffness),
            valve_damping: p
                .additionals
                .map(|a| coefficient(a.damping, a.stiffness, a.mass)),
            bending_mass: bending.masses,
            inv_bending_mass: bending.masses.map(|m| 1.0 / m),
            bending_stiffness: bending.stiffness,
            bending_damping: bending.damping,
        })
    }

    /// Π and its derivatives of every cam, each evaluated once.
    fn lifts(&self, q: &SVector<f64, N>) -> [Lift; B] {
        core::array::from_fn(|j| self.cams[j].eval(q[PHI + j]))
    }

    /// The contact force of branch j + 1: F = c (w − y) + b (ẇ − ẏ).
    #[inline]
    fn contact(&self, j: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        let (y, w) = (Y + j, W + j);
        self.contact_stiffness[j] * (q[w] - q[y]) + self.contact_damping[j] * (qd[w] - qd[y])
    }

    fn forces(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, lifts: &[Lift; B]) -> Forces {
        let mut f = Forces {
            shaft: [0.0; B + 1],
            contact: [0.0; B],
            closing: [0.0; B],
            valve: [0.0; B],
            bending: self.bending_stiffness * q.fixed_rows::<B>(W)
                + self.bending_damping * qd.fixed_rows::<B>(W),
        };
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z) = (PHI + j, Y + j, Z + j);
            f.shaft[j] = self.shaft_stiffness[j] * (q[s - 1] - q[s])
                + self.shaft_damping[j] * (qd[s - 1] - qd[s]);
            f.contact[j] = self.contact(j, q, qd);
            f.closing[j] = self.closing_stiffness[j] * (p.value + q[y])
                + self.closing_damping[j] * (p.d1 * qd[s] + qd[y])
                + self.closing_force[j];
            f.valve[j] =
                self.valve_stiffness[j] * (q[y] - q[z]) + self.valve_damping[j] * (qd[y] - qd[z]);
        }
        f
    }
}

impl Model<N> for Handwritten16 {
    fn coordinates(&self) -> [&'static str; N] {
        COORDINATES
    }

    /// After the motor, one block of B per kind, in branch order; each branch has one element
    /// of every kind.
    fn layout(&self) -> [Coordinate; N] {
        let kinds = [Kind::Station, Kind::Main, Kind::Additional, Kind::Bending];
        core::array::from_fn(|i| match i {
            0 => Coordinate::MOTOR,
            _ => Coordinate {
                kind: kinds[(i - PHI) / B],
                branch: (i - PHI) % B + 1,
                index: 1,
                count: 1,
            },
        })
    }

    fn residual(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        r: &mut SVector<f64, N>,
    ) {
        let lifts = self.lifts(q);
        let f = self.forces(q, qd, &lifts);
        let drive = self.drive.torque(t, q[0], qd[0]).value;
        r[0] = self.motor_inertia * qdd[0] - drive + f.shaft[0];
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z, w) = (PHI + j, Y + j, Z + j, W + j);
            let lift_acc = p.d1 * qdd[s] + p.d2 * qd[s] * qd[s];
            r[s] = self.station_inertia[j] * qdd[s] - f.shaft[j]
                + f.shaft[j + 1]
                + f.contact[j] * p.d1;
            r[y] = self.follower_mass[j] * (lift_acc + qdd[y]) - f.contact[j]
                + f.closing[j]
                + f.valve[j];
            r[z] = self.valve_mass[j] * (lift_acc + qdd[z]) - f.valve[j];
            r[w] = self.bending_mass[j] * qdd[w] + f.contact[j] + f.bending[j];
        }
    }

    /// Forward substitution: a station's acceleration needs only forces, and the follower and
    /// valve of its branch then need only the station's acceleration.
    fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &mut SVector<f64, N>,
    ) {
        let lifts = self.lifts(q);
        let f = self.forces(q, qd, &lifts);
        let drive = self.drive.torque(t, q[0], qd[0]).value;
        qdd[0] = (drive - f.shaft[0]) * self.inv_motor_inertia;
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z, w) = (PHI + j, Y + j, Z + j, W + j);
            let station_acc =
                (f.shaft[j] - f.shaft[j + 1] - f.contact[j] * p.d1) * self.inv_station_inertia[j];
            let lift_acc = p.d1 * station_acc + p.d2 * qd[s] * qd[s];
            qdd[s] = station_acc;
            qdd[y] =
                (f.contact[j] - f.closing[j] - f.valve[j]) * self.inv_follower_mass[j] - lift_acc;
            qdd[z] = f.valve[j] * self.inv_valve_mass[j] - lift_acc;
            qdd[w] = -(f.contact[j] + f.bending[j]) * self.inv_bending_mass[j];
        }
    }

    /// The canonical split of docs/model.md, "Matrix form": Mb holds the quadratic term as
    /// (m P″ φ̇)·φ̇, Mc the terms linear in q with coefficients through P′, Feq the drive, lift and
    /// preload of the closing springs.
    fn matrices(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, out: &mut Matrices<N>) {
        let lifts = self.lifts(q);
        let (mj, mb, mc, feq) = (&mut out.mj, &mut out.mb, &mut out.mc, &mut out.feq);
        // Assigned rather than `fill`ed, as in `jacobians`.
        *mj = SMatrix::zeros();
        *mb = SMatrix::zeros();
        *mc = SMatrix::zeros();
        *feq = SVector::zeros();
        mb.fixed_view_mut::<B, B>(W, W)
            .copy_from(&self.bending_damping);
        mc.fixed_view_mut::<B, B>(W, W)
            .copy_from(&self.bending_stiffness);
        mj[(0, 0)] = self.motor_inertia;
        feq[0] = self.drive.torque(t, q[0], qd[0]).value;
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z, w) = (PHI + j, Y + j, Z + j, W + j);
            let (k, b) = (self.shaft_stiffness[j], self.shaft_damping[j]);
            let (c, bc) = (self.contact_stiffness[j], self.contact_damping[j]);
            let (cc, bcc) = (self.closing_stiffness[j], self.closing_damping[j]);
            let (ca, ba) = (self.valve_stiffness[j], self.valve_damping[j]);
            let (m, ma) = (self.follower_mass[j], self.valve_mass[j]);
            // The segment into station j pulls on both of its ends.
            mc[(s - 1, s - 1)] += k;
            mc[(s - 1, s)] -= k;
            mc[(s, s - 1)] -= k;
            mc[(s, s)] += k;
            mb[(s - 1, s - 1)] += b;
            mb[(s - 1, s)] -= b;
            mb[(s, s - 1)] -= b;
            mb[(s, s)] += b;
            mj[(s, s)] = self.station_inertia[j];
            mc[(s, w)] = c * p.d1;
            mc[(s, y)] = -c * p.d1;
            mb[(s, w)] = bc * p.d1;
            mb[(s, y)] = -bc * p.d1;

            mj[(y, s)] = m * p.d1;
            mj[(y, y)] = m;
            mb[(y, s)] = m * p.d2 * qd[s] + bcc * p.d1;
            mb[(y, y)] = bc + bcc + ba;
            mb[(y, z)] = -ba;
            mb[(y, w)] = -bc;
            mc[(y, y)] = c + cc + ca;
            mc[(y, z)] = -ca;
            mc[(y, w)] = -c;
            feq[y] = -(cc * p.value + self.closing_force[j]);

            mj[(z, s)] = ma * p.d1;
            mj[(z, z)] = ma;
            mb[(z, s)] = ma * p.d2 * qd[s];
            mb[(z, y)] = -ba;
            mb[(z, z)] = ba;
            mc[(z, y)] = -ca;
            mc[(z, z)] = ca;

            mj[(w, w)] = self.bending_mass[j];
            mb[(w, w)] += bc;
            mb[(w, y)] = -bc;
            mc[(w, w)] += c;
            mc[(w, y)] = -c;
        }
    }

    /// The matrices of the matrix form plus the derivatives of its coefficients: P′ → P″ along
    /// the cam angle in the contact torque and the closing damper, P̈ = P′ φ̈ + P″ φ̇² along the
    /// cam angle and speed, the drive's partials.
    fn jacobians(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut Jacobians<N>,
    ) {
        let lifts = self.lifts(q);
        let drive = self.drive.torque(t, q[0], qd[0]);
        let (dq, dqd, dqdd) = (&mut out.dr_dq, &mut out.dr_dqd, &mut out.dr_dqdd);
        // Assigned rather than `fill`ed: nalgebra's `fill` writes element by element, ten times
        // slower than the memset this becomes.
        *dq = SMatrix::zeros();
        *dqd = SMatrix::zeros();
        *dqdd = SMatrix::zeros();
        dq.fixed_view_mut::<B, B>(W, W)
            .copy_from(&self.bending_stiffness);
        dqd.fixed_view_mut::<B, B>(W, W)
            .copy_from(&self.bending_damping);
        dq[(0, 0)] = -drive.d_angle;
        dqd[(0, 0)] = -drive.d_speed;
        dqdd[(0, 0)] = self.motor_inertia;
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z, w) = (PHI + j, Y + j, Z + j, W + j);
            let (k, b) = (self.shaft_stiffness[j], self.shaft_damping[j]);
            let (c, bc) = (self.contact_stiffness[j], self.contact_damping[j]);
            let (cc, bcc) = (self.closing_stiffness[j], self.closing_damping[j]);
            let (ca, ba) = (self.valve_stiffness[j], self.valve_damping[j]);
            let (m, ma) = (self.follower_mass[j], self.valve_mass[j]);
            let (speed, acc) = (qd[s], qdd[s]);
            let contact = self.contact(j, q, qd);
            // ∂P̈/∂φ and ∂P̈/∂φ̇.
            let lift_acc_angle = p.d2 * acc + p.d3 * speed * speed;
            let lift_acc_speed = 2.0 * p.d2 * speed;

            dq[(s - 1, s - 1)] += k;
            dq[(s - 1, s)] -= k;
            dq[(s, s - 1)] -= k;
            dq[(s, s)] += k + contact * p.d2;
            dqd[(s - 1, s - 1)] += b;
            dqd[(s - 1, s)] -= b;
            dqd[(s, s - 1)] -= b;
            dqd[(s, s)] += b;
            dqdd[(s, s)] = self.station_inertia[j];
            dq[(s, w)] = c * p.d1;
            dq[(s, y)] = -c * p.d1;
            dqd[(s, w)] = bc * p.d1;
            dqd[(s, y)] = -bc * p.d1;

            dq[(y, s)] = m * lift_acc_angle + cc * p.d1 + bcc * p.d2 * speed;
            dq[(y, y)] = c + cc + ca;
            dq[(y, z)] = -ca;
            dq[(y, w)] = -c;
            dqd[(y, s)] = m * lift_acc_speed + bcc * p.d1;
            dqd[(y, y)] = bc + bcc + ba;
            dqd[(y, z)] = -ba;
            dqd[(y, w)] = -bc;
            dqdd[(y, s)] = m * p.d1;
            dqdd[(y, y)] = m;

            dq[(z, s)] = ma * lift_acc_angle;
            dq[(z, y)] = -ca;
            dq[(z, z)] = ca;
            dqd[(z, s)] = ma * lift_acc_speed;
            dqd[(z, y)] = -ba;
            dqd[(z, z)] = ba;
            dqdd[(z, s)] = ma * p.d1;
            dqdd[(z, z)] = ma;

            dq[(w, w)] += c;
            dq[(w, y)] = -c;
            dqd[(w, w)] += bc;
            dqd[(w, y)] = -bc;
            dqdd[(w, w)] = self.bending_mass[j];
        }
    }

    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        let lifts = self.lifts(q);
        let w = q.fixed_rows::<B>(W);
        let mut energy =
            0.5 * self.motor_inertia * qd[0] * qd[0] + 0.5 * w.dot(&(self.bending_stiffness * w));
        for (j, p) in lifts.iter().enumerate() {
            let (s, y, z, wj) = (PHI + j, Y + j, Z + j, W + j);
            let lift_rate = p.d1 * qd[s];
            let (twist, contact, stem) = (q[s - 1] - q[s], q[wj] - q[y], q[y] - q[z]);
            let closing = p.value + q[y];
            energy += 0.5 * self.station_inertia[j] * qd[s] * qd[s]
                + 0.5 * self.follower_mass[j] * (lift_rate + qd[y]).powi(2)
                + 0.5 * self.valve_mass[j] * (lift_rate + qd[z]).powi(2)
                + 0.5 * self.bending_mass[j] * qd[wj] * qd[wj]
                + 0.5 * self.shaft_stiffness[j] * twist * twist
                + 0.5 * self.contact_stiffness[j] * contact * contact
                + 0.5 * self.valve_stiffness[j] * stem * stem
                + (0.5 * self.closing_stiffness[j] * closing + self.closing_force[j]) * closing;
        }
        energy
    }

    fn cams(&self) -> &[Cam] {
        &self.cams
    }

    fn cam_branches(&self) -> &[usize] {
        &CAM_BRANCHES
    }

    fn contact_force(&self, cam: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        if cam < B {
            self.contact(cam, q, qd)
        } else {
            f64::NAN
        }
    }
}
