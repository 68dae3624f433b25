//! `DynamicModel`: a descriptor known only at run time, evaluated by interpreting the same IR the
//! macro compiles. It is the fallback for tools that load models, the baseline that shows what the
//! compiler buys, and the oracle that keeps the generated code honest.
//!
//! Every method follows the generated code's arithmetic term for term (the same force and row
//! sums, in the same order), so the two agree to rounding.

use std::format;
use std::string::{String, ToString};
use std::vec;
use std::vec::Vec;

use nalgebra::{DMatrix, DVector, Dyn};
use nbm_core::ir::{ContactStructure, Factor, Force, Inertial, Ir, Param, SwitchKind, Term, Var};
use nbm_core::params::LiftTables;
use nbm_core::values::ResolvedParams;
use nbm_core::yaml::{self, ParamsState};
use nbm_core::Layout;

use crate::contact::{self, ContactLaw, Engagement, Switch};
use crate::coordinate::Coordinate;
use crate::drive::{Drive, Torque};
use crate::load::{count_error, LoadError};
use crate::model::{JacobiansOf, MatricesOf, System};
use crate::params::{self, validate_drive, ParamError};
use crate::position::{Cam, Lift, Order};

/// One force of a row: sign, index into the model's forces, and the cam it acts through.
#[derive(Clone, Copy, Debug)]
struct RowForce {
    negative: bool,
    force: usize,
    through_cam: Option<usize>,
}

/// An n-BM built at run time from a YAML descriptor.
#[derive(Clone, Debug)]
pub struct DynamicModel {
    ir: Ir,
    inertia: Vec<f64>,
    inv_inertia: Vec<f64>,
    shaft: Vec<(f64, f64)>,
    chain: Vec<(f64, f64)>,
    closing: Vec<(f64, f64, f64)>,
    additional: Vec<(f64, f64)>,
    /// Per cam, the lash of its contact.
    lash: Vec<f64>,
    /// Per seat: stiffness, damping coefficient, position.
    seats: Vec<[f64; 3]>,
    bending_stiffness: DMatrix<f64>,
    bending_damping: DMatrix<f64>,
    cams: Vec<Cam>,
    cam_branches: Vec<usize>,
    contact_laws: Vec<ContactLaw>,
    switches: Vec<Switch>,
    drive: Drive,
    tables: ForceTables,
}

/// What every evaluation needs first: each cam's lift at its station, and the drive torque.
struct Kinematics {
    lifts: Vec<Lift>,
    drive: Torque,
}

/// The validated spring elements of every kind: stiffness and damping coefficient, and for the
/// closing springs their constant force.
struct Springs {
    shaft: Vec<(f64, f64)>,
    chain: Vec<(f64, f64)>,
    closing: Vec<(f64, f64, f64)>,
    additional: Vec<(f64, f64)>,
}

/// The IR's forces and rows as the evaluation walks them. The bending forces are not among the
/// terms: their dense blocks are evaluated as blocks ([`DynamicModel::bending_forces`]).
#[derive(Clone, Debug)]
struct ForceTables {
    forces: Vec<Force>,
    /// Per force, its terms (none for a bending force).
    force_terms: Vec<Vec<Term>>,
    /// Per force, the unilateral element (index into `switches`) it is the force of.
    force_switches: Vec<Option<usize>>,
    row_forces: Vec<Vec<RowForce>>,
    /// Per row, its terms but the bending forces'.
    row_terms: Vec<Vec<Term>>,
    /// Each use of a bending force by a row: the row, the bending station, and whether the
    /// force is subtracted. They are the last terms of their rows.
    bending_rows: Vec<(usize, usize, bool)>,
    /// The coordinate of each bending station.
    bending_coords: Vec<usize>,
    /// Per cam, the index in `forces` of its contact element.
    contacts: Vec<usize>,
    switches: Vec<SwitchTable>,
}

/// A unilateral element as the evaluation walks it.
#[derive(Clone, Debug)]
struct SwitchTable {
    /// Index into `forces`.
    force: usize,
    stiffness: Param,
    compression: Vec<Term>,
    rate: Vec<Term>,
}

/// Every chain of parameters as long as the layout's (the bending stations: see [`inertias`]).
fn check_counts(l: &Layout, values: &ResolvedParams) -> Result<(), LoadError> {
    for (what, expected, found) in [
        ("shaft stations", l.stations.len(), values.stations.len()),
        ("cams", l.cams.len(), values.cams.len()),
        ("main masses", l.mains.len(), values.mains.len()),
        (
            "additional masses",
            l.additionals.len(),
            values.additionals.len(),
        ),
    ] {
        if expected != found {
            return Err(count_error(what, expected, found));
        }
    }
    Ok(())
}

/// Every coordinate's inertia, in coordinate order, and the bending stiffness and damping
/// matrices (empty without bending).
struct Inertias {
    inertia: Vec<f64>,
    bending_stiffness: DMatrix<f64>,
    bending_damping: DMatrix<f64>,
}

/// The inertias, positive, and the bending subsystem the parameters must have where the model
/// bends.
fn inertias(l: &Layout, values: &ResolvedParams) -> Result<Inertias, LoadError> {
    let name = |coord: usize| l.coordinates[coord].as_str();
    let mut inertia = vec![params::positive(values.motor.inertia, "phi0", "inertia")?];
    for (station, v) in l.stations.iter().zip(&values.stations) {
        inertia.push(params::positive(v.inertia, name(station.coord), "inertia")?);
    }
    for (main, v) in l.mains.iter().zip(&values.mains) {
        inertia.push(params::positive(v.mass, name(main.coord), "mass")?);
    }
    for (additional, v) in l.additionals.iter().zip(&values.additionals) {
        inertia.push(params::positive(v.mass, name(additional.coord), "mass")?);
    }
    if l.bendings.is_empty() {
        return Ok(Inertias {
            inertia,
            bending_stiffness: DMatrix::zeros(0, 0),
            bending_damping: DMatrix::zeros(0, 0),
        });
    }
    let bending = values.bending.as_ref().ok_or_else(|| {
        LoadError::Structure("the model bends but the parameters have no `bending`".to_string())
    })?;
    if bending.stations.len() != l.bendings.len() {
        return Err(count_error(
            "bending stations",
            l.bendings.len(),
            bending.stations.len(),
        ));
    }
    let names: Vec<&str> = l.bendings.iter().map(|w| name(w.coord)).collect();
    let matrices =
        params::bending_matrices(&bending.stations, &bending.shaft, bending.zeta, &names)?;
    inertia.extend(&matrices.masses);
    Ok(Inertias {
        inertia,
        bending_stiffness: matrices.stiffness,
        bending_damping: matrices.damping,
    })
}

/// The spring elements, each damping from ζ on the inertia of the coordinate it leads to.
fn springs(l: &Layout, values: &ResolvedParams, inertia: &[f64]) -> Result<Springs, ParamError> {
    let name = |coord: usize| l.coordinates[coord].as_str();
    let spring = |stiffness: f64,
                  damping,
                  coord: usize,
                  labels: (&'static str, &'static str)|
     -> Result<(f64, f64), ParamError> {
        let k = params::non_negative(stiffness, name(coord), labels.0)?;
        let b = params::damping_coefficient(damping, k, inertia[coord], name(coord), labels.1)?;
        Ok((k, b))
    };
    let plain = ("stiffness", "damping");
    let mut springs = Springs {
        shaft: Vec::new(),
        chain: Vec::new(),
        closing: Vec::new(),
        additional: Vec::new(),
    };
    for (station, p) in l.stations.iter().zip(&values.stations) {
        springs
            .shaft
            .push(spring(p.stiffness, p.damping, station.coord, plain)?);
    }
    for (main, p) in l.mains.iter().zip(&values.mains) {
        springs
            .chain
            .push(spring(p.stiffness, p.damping, main.coord, plain)?);
        let labels = ("closing.stiffness", "closing.damping");
        let (c, b) = spring(p.closing.stiffness, p.closing.damping, main.coord, labels)?;
        let g = params::finite(p.closing.force, name(main.coord), "closing.force")?;
        springs.closing.push((c, b, g));
    }
    for (a, p) in l.additionals.iter().zip(&values.additionals) {
        springs
            .additional
            .push(spring(p.stiffness, p.damping, a.coord, plain)?);
    }
    Ok(springs)
}

impl ForceTables {
    fn of(ir: &Ir) -> ForceTables {
        let forces = ir.forces();
        let index_of = |force: Force| forces.iter().position(|&f| f == force).unwrap_or(0);
        let is_bending = |term: &Term| {
            matches!(
                term.param,
                Some(Param::BendingStiffness(..) | Param::BendingDamping(..))
            )
        };
        ForceTables {
            force_terms: forces
                .iter()
                .map(|&f| match f {
                    Force::Bending(_) => Vec::new(),
                    _ => ir.force_terms(f),
                })
                .collect(),
            force_switches: forces.iter().map(|&f| ir.switch_of(f)).collect(),
            row_forces: ir
                .rows
                .iter()
                .map(|row| {
                    row.forces
                        .iter()
                        .map(|usage| RowForce {
                            negative: usage.negative,
                            force: index_of(usage.force),
                            through_cam: usage.through_cam,
                        })
                        .collect()
                })
                .collect(),
            row_terms: ir
                .rows
                .iter()
                .map(|row| {
                    let mut terms = ir.row_terms(row);
                    terms.retain(|t| !is_bending(t));
                    terms
                })
                .collect(),
            bending_rows: ir
                .rows
                .iter()
                .enumerate()
                .flat_map(|(i, row)| {
                    row.forces
                        .iter()
                        .filter_map(move |usage| match usage.force {
                            Force::Bending(b) => Some((i, b, usage.negative)),
                            _ => None,
                        })
                })
                .collect(),
            bending_coords: ir.layout.bendings.iter().map(|w| w.coord).collect(),
            contacts: ir
                .contacts
                .iter()
                .map(|contact| index_of(contact.element))
                .collect(),
            switches: ir
                .switches
                .iter()
                .enumerate()
                .map(|(k, switch)| SwitchTable {
                    force: index_of(switch.element),
                    stiffness: ir.spring(switch.element).expect("a switch is elastic").0,
                    compression: ir.compression_terms(k),
                    rate: ir.compression_rate_terms(k),
                })
                .collect(),
            forces,
        }
    }
}

impl DynamicModel {
    /// A model from a whole descriptor whose `params` give every value. Errors are those of the
    /// macro, as values: line and column in the YAML and the rule broken, or the element whose
    /// parameter cannot be used.
    ///
    /// ```
    /// use nbm_runtime::{DynamicModel, System};
    ///
    /// let text = std::fs::read_to_string(concat!(
    ///     env!("CARGO_MANIFEST_DIR"),
    ///     "/../examples/models/camshaft16.yaml"
    /// ))?;
    /// let model = DynamicModel::from_yaml(&text)?;
    /// assert_eq!(model.dof(), 65);
    ///
    /// // A misspelt key is an error at its line and column, listing the keys allowed there.
    /// let typo = text.replace("closing: { stiffness", "closing: { stifness");
    /// let error = DynamicModel::from_yaml(&typo).unwrap_err().to_string();
    /// assert!(error.contains("unknown field `stifness`"), "{error}");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_yaml(source: &str) -> Result<DynamicModel, LoadError> {
        Self::from_yaml_with_law(source, None)
    }

    /// [`DynamicModel::from_yaml`] with every cam's contact under `law` instead of the
    /// descriptor's, when given (a bilateral contact then has no lash).
    pub fn from_yaml_with_law(
        source: &str,
        law: Option<ContactLaw>,
    ) -> Result<DynamicModel, LoadError> {
        Self::from_yaml_in(source, LiftTables::Unavailable, law)
    }

    /// [`DynamicModel::from_yaml_with_law`] with the descriptor's lift table files
    /// (`table: { file }`) read from `tables`: `Some(folder)`, the folder of its file; None for
    /// a descriptor given as text, where naming a lift table file is an error; or
    /// [`LiftTables::Texts`], the tables read before.
    pub fn from_yaml_in<'a>(
        source: &str,
        tables: impl Into<LiftTables<'a>>,
        law: Option<ContactLaw>,
    ) -> Result<DynamicModel, LoadError> {
        let loaded = yaml::load_in(source, tables).map_err(LoadError::Source)?;
        let contacts = law.map_or(loaded.contacts.clone(), |law| loaded.contacts.with_law(law));
        match loaded.params {
            ParamsState::Complete(mut values) => {
                if law == Some(ContactLaw::Bilateral) {
                    values.cams.iter_mut().for_each(|cam| cam.lash = 0.0);
                }
                Self::new(loaded.layout, &contacts, &values)
            }
            ParamsState::Incomplete(missing) => Err(LoadError::Source(missing)),
            ParamsState::Absent => Err(LoadError::Structure(
                "the descriptor has no `params`: a DynamicModel needs every parameter (or use \
                 DynamicModel::with_params)"
                    .to_string(),
            )),
        }
    }

    /// A model from a descriptor (its structure, with its contact laws; any other `params` in it
    /// are ignored) and parameters given apart, as a bare `params` mapping or a whole
    /// descriptor.
    pub fn with_params(descriptor: &str, params: &str) -> Result<DynamicModel, LoadError> {
        let loaded = yaml::load(descriptor).map_err(LoadError::Source)?;
        let values = yaml::load_params(params, &loaded.layout).map_err(LoadError::Source)?;
        Self::new(loaded.layout, &loaded.contacts, &values)
    }

    /// Validates the parameters (naming the element, as the generated `new` does) and prepares
    /// the evaluation; `contacts` has the law of each cam's contact and whether its branch is
    /// seated, in cam order.
    pub fn new(
        layout: Layout,
        contacts: &ContactStructure,
        values: &ResolvedParams,
    ) -> Result<DynamicModel, LoadError> {
        let cams = layout.cams.len();
        if contacts.laws.len() != cams || contacts.seated.len() != cams {
            return Err(LoadError::Structure(format!(
                "{} contact law(s) and {} seat flag(s) for a model with {cams} cam(s)",
                contacts.laws.len(),
                contacts.seated.len(),
            )));
        }
        let seated = contacts.seated.iter().filter(|&&s| s).count();
        if values.seats.len() != seated {
            return Err(count_error("seats", seated, values.seats.len()));
        }
        let ir = Ir::new(layout, contacts);
        let l = &ir.layout;
        check_counts(l, values)?;
        validate_drive(&values.motor.drive, "phi0")?;
        let Inertias {
            inertia,
            bending_stiffness,
            bending_damping,
        } = inertias(l, values)?;
        let Springs {
            shaft,
            chain,
            closing,
            additional,
        } = springs(l, values, &inertia)?;
        let mut cams = Vec::new();
        let mut lash = Vec::new();
        for ((cam, p), contact) in l.cams.iter().zip(&values.cams).zip(&ir.contacts) {
            let element = format!("cam{}", cam.branch);
            cams.push(params::cam(p, &element)?);
            lash.push(params::lash(p, contact.law, &element)?);
        }
        let seats = ir
            .seats
            .iter()
            .zip(&values.seats)
            .map(|(seat, p)| {
                let coord = l.mains[seat.main].coord;
                params::seat(p, inertia[coord], &l.coordinates[coord])
            })
            .collect::<Result<_, _>>()?;
        let switches = ir
            .switches
            .iter()
            .map(|switch| match switch.kind {
                SwitchKind::Contact => Switch::Contact { cam: switch.cam },
                SwitchKind::Seat => Switch::Seat { cam: switch.cam },
            })
            .collect();
        Ok(DynamicModel {
            inv_inertia: inertia.iter().map(|i| 1.0 / i).collect(),
            inertia,
            shaft,
            chain,
            closing,
            additional,
            lash,
            seats,
            bending_stiffness,
            bending_damping,
            cams,
            cam_branches: l.cams.iter().map(|cam| cam.branch).collect(),
            contact_laws: ir.contacts.iter().map(|contact| contact.law).collect(),
            switches,
            drive: values.motor.drive.clone(),
            tables: ForceTables::of(&ir),
            ir,
        })
    }

    /// The IR the model interprets: its rows, forces and terms.
    pub fn ir(&self) -> &Ir {
        &self.ir
    }

    /// The value of a parameter symbol of the IR (a [`Term`]'s `param`, or a `Var::Constant`'s).
    pub fn parameter(&self, param: Param) -> f64 {
        self.param(param)
    }

    /// Degrees of freedom, N.
    pub fn dof(&self) -> usize {
        self.ir.dof()
    }

    /// Coordinate names in order (docs/model.md, "Coordinates").
    pub fn coordinates(&self) -> &[String] {
        &self.ir.layout.coordinates
    }

    /// The structure the model was built from.
    pub fn layout(&self) -> &Layout {
        &self.ir.layout
    }

    /// The position function of each cam, in branch order.
    pub fn cams(&self) -> &[Cam] {
        &self.cams
    }

    /// The motor's torque characteristic.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// The same model driven by `drive`, e.g. `model.drive().at_speed(Ω)` for a speed sweep.
    pub fn with_drive(&self, drive: Drive) -> DynamicModel {
        DynamicModel {
            drive,
            ..self.clone()
        }
    }

    /// The same model run at `rpm`: a linear drive characteristic gets `rpm` as its nominal speed
    /// (its torque and slope kept), so that the motor settles near the speed asked for rather
    /// than the descriptor's; a constant drive torque is kept as it is.
    pub fn at_rpm(&self, rpm: f64) -> DynamicModel {
        self.with_drive(self.drive.at_speed(crate::drive::rad_per_s(rpm)))
    }

    /// The branch (1-based) of each cam, in the order of [`DynamicModel::cams`].
    pub fn cam_branches(&self) -> &[usize] {
        &self.cam_branches
    }

    /// The law of each cam's contact, in the order of [`DynamicModel::cams`].
    pub fn contact_laws(&self) -> &[ContactLaw] {
        &self.contact_laws
    }

    /// The contact force `F_{j,1}` between cam `cam` and its follower (N, positive while the
    /// follower presses on the cam): what its law transmits of the element's force; NaN for an
    /// index out of range.
    pub fn contact_force(&self, cam: usize, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        let Some(&force) = self.tables.contacts.get(cam) else {
            return f64::NAN;
        };
        let k = self.kinematics(0.0, q, qd);
        let element = self.element_force(&k, q, qd, force);
        self.transmitted(&k, q, force, element)
    }

    /// The unilateral elements: each unilateral contact, then its branch's seat, in cam order.
    pub fn switches(&self) -> &[Switch] {
        &self.switches
    }

    /// The state of unilateral element `switch` (an index into [`DynamicModel::switches`]);
    /// [`Engagement::NAN`] out of range.
    pub fn engagement(&self, switch: usize, q: &DVector<f64>, qd: &DVector<f64>) -> Engagement {
        let Some(table) = self.tables.switches.get(switch) else {
            return Engagement::NAN;
        };
        let k = self.kinematics(0.0, q, qd);
        let (compression, spring) = self.compression(&k, q, switch);
        let none = DVector::zeros(0);
        Engagement {
            compression,
            rate: table
                .rate
                .iter()
                .map(|t| self.coefficient(&k, qd, t) * self.variable(t.var, q, qd, &none))
                .sum(),
            spring,
            force: self.element_force(&k, q, qd, table.force),
        }
    }

    /// The compression δ of unilateral element `switch` and its spring's force `c δ`.
    fn compression(&self, k: &Kinematics, q: &DVector<f64>, switch: usize) -> (f64, f64) {
        let table = &self.tables.switches[switch];
        let none = DVector::zeros(0);
        let compression: f64 = table
            .compression
            .iter()
            .map(|t| self.coefficient(k, &none, t) * self.variable(t.var, q, &none, &none))
            .sum();
        (compression, self.param(table.stiffness) * compression)
    }

    /// The element force of `force` (an index into `forces`, not the drive nor a bending force)
    /// before any law.
    fn element_force(
        &self,
        k: &Kinematics,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        force: usize,
    ) -> f64 {
        let none = DVector::zeros(0);
        self.tables.force_terms[force]
            .iter()
            .map(|t| self.coefficient(k, qd, t) * self.variable(t.var, q, qd, &none))
            .sum()
    }

    /// What force `force` (an index into `forces`) transmits of `element`, its element's own
    /// force: a unilateral element's law decides, any other element transmits it all.
    fn transmitted(&self, k: &Kinematics, q: &DVector<f64>, force: usize, element: f64) -> f64 {
        match self.tables.force_switches[force] {
            Some(switch) => contact::transmitted(self.compression(k, q, switch).1, element),
            None => element,
        }
    }

    /// The engagement (1 or 0) of every unilateral element.
    fn gates(&self, k: &Kinematics, q: &DVector<f64>, qd: &DVector<f64>) -> Vec<f64> {
        (0..self.tables.switches.len())
            .map(|switch| {
                let (_, spring) = self.compression(k, q, switch);
                let force = self.element_force(k, q, qd, self.tables.switches[switch].force);
                contact::engagement(spring, force)
            })
            .collect()
    }

    /// `Σ_l K_bl w_l + B_bl ẇ_l` for every bending station b (without the damping where `qd`
    /// is None), as products with the stored matrices, a column of each at a time. Each sum
    /// adds its terms in the order of the bending force's terms in the IR (`K_b0 w_0`,
    /// `B_b0 ẇ_0`, `K_b1 w_1`, …), so that it is theirs to the bit.
    fn bending_forces(&self, q: &DVector<f64>, qd: Option<&DVector<f64>>) -> Vec<f64> {
        let coords = &self.tables.bending_coords;
        let stations = coords.len();
        // −0.0, the neutral element `Iterator::sum` starts from.
        let mut forces = vec![-0.0; stations];
        // The columns are chunks of the stations' count, which must not be 0.
        if stations == 0 {
            return forces;
        }
        let stiffness = self.bending_stiffness.as_slice().chunks_exact(stations);
        let damping = self.bending_damping.as_slice().chunks_exact(stations);
        for ((&coord, k), b) in coords.iter().zip(stiffness).zip(damping) {
            let w = q[coord];
            match qd {
                Some(qd) => {
                    let wd = qd[coord];
                    for ((f, k), b) in forces.iter_mut().zip(k).zip(b) {
                        *f += k * w;
                        *f += b * wd;
                    }
                }
                None => {
                    for (f, k) in forces.iter_mut().zip(k) {
                        *f += k * w;
                    }
                }
            }
        }
        forces
    }

    /// The bending forces' blocks of a row-by-column matrix: `K` into `positions` and `B` into
    /// `rates`, with the sign of each row's use.
    fn add_bending_blocks(&self, positions: &mut DMatrix<f64>, rates: &mut DMatrix<f64>) {
        let coords = &self.tables.bending_coords;
        for &(row, b, negative) in &self.tables.bending_rows {
            let sign = if negative { -1.0 } else { 1.0 };
            for (l, &coord) in coords.iter().enumerate() {
                positions[(row, coord)] += sign * self.bending_stiffness[(b, l)];
                rates[(row, coord)] += sign * self.bending_damping[(b, l)];
            }
        }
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
            Param::Lash(c) => self.lash[c],
            Param::SeatStiffness(s) => self.seats[s][0],
            Param::SeatDamping(s) => self.seats[s][1],
            Param::SeatPosition(s) => self.seats[s][2],
        }
    }

    fn kinematics(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>) -> Kinematics {
        Kinematics {
            lifts: self
                .ir
                .layout
                .cams
                .iter()
                .zip(&self.cams)
                .map(|(site, cam)| cam.eval_to(q[site.station], Order::Jerk))
                .collect(),
            drive: self.drive.torque(t, q[0], qd[0]),
        }
    }

    fn factor(&self, k: &Kinematics, qd: &DVector<f64>, factor: Factor) -> f64 {
        match factor {
            Factor::One => 1.0,
            Factor::Lift(c) => k.lifts[c].value,
            Factor::Slope(c) => k.lifts[c].d1,
            Factor::CurvatureRate(c) => k.lifts[c].d2 * qd[self.ir.cam_coord(c)],
            Factor::Drive => k.drive.value,
        }
    }

    /// A term's coefficient: everything but its variable and its gate, with its sign.
    fn coefficient(&self, k: &Kinematics, qd: &DVector<f64>, term: &Term) -> f64 {
        let value = term.param.map_or(1.0, |p| self.param(p)) * self.factor(k, qd, term.factor);
        if term.negative {
            -value
        } else {
            value
        }
    }

    /// A term's coefficient in the matrices and the Jacobians: gated by its element's
    /// engagement.
    fn gated_coefficient(
        &self,
        k: &Kinematics,
        qd: &DVector<f64>,
        gates: &[f64],
        term: &Term,
    ) -> f64 {
        let c = self.coefficient(k, qd, term);
        term.gate.map_or(c, |g| gates[g] * c)
    }

    fn variable(&self, var: Var, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> f64 {
        match var {
            Var::Acc(i) => qdd[i],
            Var::Vel(i) => qd[i],
            Var::Pos(i) => q[i],
            Var::One => 1.0,
            Var::Constant(param) => self.param(param),
        }
    }

    /// Every element force, in the order of `self.forces`.
    fn force_values(&self, k: &Kinematics, q: &DVector<f64>, qd: &DVector<f64>) -> Vec<f64> {
        let bending = self.bending_forces(q, Some(qd));
        self.tables
            .forces
            .iter()
            .enumerate()
            .map(|(f, force)| match *force {
                Force::Drive => k.drive.value,
                Force::Bending(b) => bending[b],
                _ => self.transmitted(k, q, f, self.element_force(k, q, qd, f)),
            })
            .collect()
    }

    /// `Σ ± force` of a row: the residual without its inertial part.
    fn row_force_sum(&self, k: &Kinematics, forces: &[f64], row: usize) -> f64 {
        self.tables.row_forces[row]
            .iter()
            .map(|u| {
                let value = forces[u.force] * u.through_cam.map_or(1.0, |c| k.lifts[c].d1);
                if u.negative {
                    -value
                } else {
                    value
                }
            })
            .sum()
    }

    fn lift_acceleration(
        &self,
        k: &Kinematics,
        cam: usize,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> f64 {
        let phi = self.ir.cam_coord(cam);
        k.lifts[cam].d1 * qdd[phi] + k.lifts[cam].d2 * qd[phi] * qd[phi]
    }

    /// The residual: each equation of motion as left side minus right side.
    pub fn residual(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        r: &mut DVector<f64>,
    ) {
        let k = self.kinematics(t, q, qd);
        let forces = self.force_values(&k, q, qd);
        for (i, row) in self.ir.rows.iter().enumerate() {
            let acceleration = match row.inertial {
                Inertial::Plain => qdd[i],
                Inertial::Follower { cam } => self.lift_acceleration(&k, cam, qd, qdd) + qdd[i],
            };
            r[i] = self.inertia[i] * acceleration + self.row_force_sum(&k, &forces, i);
        }
    }

    /// The accelerations that make the residual vanish, by forward substitution on the
    /// lower-triangular Mj (shaft and bending rows first, then the followers).
    pub fn acceleration(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &mut DVector<f64>,
    ) {
        let k = self.kinematics(t, q, qd);
        let forces = self.force_values(&k, q, qd);
        for pass in [false, true] {
            for (i, row) in self.ir.rows.iter().enumerate() {
                let rhs = -self.row_force_sum(&k, &forces, i) * self.inv_inertia[i];
                match (pass, row.inertial) {
                    (false, Inertial::Plain) => qdd[i] = rhs,
                    (true, Inertial::Follower { cam }) => {
                        qdd[i] = rhs - self.lift_acceleration(&k, cam, qd, qdd)
                    }
                    _ => {}
                }
            }
        }
    }

    /// `Mj`, `Mb`, `Mc` and `Feq` at a state; every entry of `out` is written.
    pub fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, out: &mut MatricesOf<Dyn>) {
        let k = self.kinematics(t, q, qd);
        let gates = self.gates(&k, q, qd);
        out.mj.fill(0.0);
        out.mb.fill(0.0);
        out.mc.fill(0.0);
        out.feq.fill(0.0);
        for (i, terms) in self.tables.row_terms.iter().enumerate() {
            for term in terms {
                let c = self.gated_coefficient(&k, qd, &gates, term);
                match term.var {
                    Var::Acc(j) => out.mj[(i, j)] += c,
                    Var::Vel(j) => out.mb[(i, j)] += c,
                    Var::Pos(j) => out.mc[(i, j)] += c,
                    Var::One => out.feq[i] -= c,
                    Var::Constant(param) => out.feq[i] -= c * self.param(param),
                }
            }
        }
        self.add_bending_blocks(&mut out.mc, &mut out.mb);
    }

    /// `∂r/∂q`, `∂r/∂q̇`, `∂r/∂q̈` at a state, analytic: through each term's variable and through
    /// its kinematic factor (Π → Π′ → Π″ → Π‴ along the cam angle, Π″ φ̇ along the cam speed,
    /// the drive's partials).
    pub fn jacobians(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut JacobiansOf<Dyn>,
    ) {
        let k = self.kinematics(t, q, qd);
        let gates = self.gates(&k, q, qd);
        out.dr_dq.fill(0.0);
        out.dr_dqd.fill(0.0);
        out.dr_dqdd.fill(0.0);
        for (i, terms) in self.tables.row_terms.iter().enumerate() {
            for term in terms {
                let c = self.gated_coefficient(&k, qd, &gates, term);
                match term.var {
                    Var::Acc(j) => out.dr_dqdd[(i, j)] += c,
                    Var::Vel(j) => out.dr_dqd[(i, j)] += c,
                    Var::Pos(j) => out.dr_dq[(i, j)] += c,
                    Var::One | Var::Constant(_) => {}
                }
                let sign = if term.negative { -1.0 } else { 1.0 };
                let gate = term.gate.map_or(1.0, |g| gates[g]);
                let scale = sign
                    * gate
                    * term.param.map_or(1.0, |p| self.param(p))
                    * self.variable(term.var, q, qd, qdd);
                match term.factor {
                    Factor::One => {}
                    Factor::Lift(cam) => {
                        out.dr_dq[(i, self.ir.cam_coord(cam))] += scale * k.lifts[cam].d1
                    }
                    Factor::Slope(cam) => {
                        out.dr_dq[(i, self.ir.cam_coord(cam))] += scale * k.lifts[cam].d2
                    }
                    Factor::CurvatureRate(cam) => {
                        let phi = self.ir.cam_coord(cam);
                        out.dr_dq[(i, phi)] += scale * k.lifts[cam].d3 * qd[phi];
                        out.dr_dqd[(i, phi)] += scale * k.lifts[cam].d2;
                    }
                    Factor::Drive => {
                        out.dr_dq[(i, 0)] += scale * k.drive.d_angle;
                        out.dr_dqd[(i, 0)] += scale * k.drive.d_speed;
                    }
                }
            }
        }
        self.add_bending_blocks(&mut out.dr_dq, &mut out.dr_dqd);
    }

    /// Total mechanical energy (kinetic plus potential; docs/model.md, "Energy").
    pub fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        let k = self.kinematics(0.0, q, qd);
        let l = &self.ir.layout;
        let kw = self.bending_forces(q, None);
        let mut energy = 0.0;
        for (i, row) in self.ir.rows.iter().enumerate() {
            let v = match row.inertial {
                Inertial::Plain => qd[i],
                Inertial::Follower { cam } => k.lifts[cam].d1 * qd[self.ir.cam_coord(cam)] + qd[i],
            };
            energy += 0.5 * self.inertia[i] * v * v;
        }
        for (f, &force) in self.tables.forces.iter().enumerate() {
            if let Some(switch) = self.tables.force_switches[f] {
                // A unilateral element stores energy only while compressed.
                let (compression, spring) = self.compression(&k, q, switch);
                energy += 0.5 * spring * compression.max(0.0);
                continue;
            }
            match force {
                Force::Drive | Force::Seat(_) => {}
                Force::Shaft(_) | Force::Chain(_) | Force::Additional(_) => {
                    let (Some((stiffness, _)), Some(ends)) =
                        (self.ir.spring(force), self.ir.ends(force))
                    else {
                        continue;
                    };
                    let d = ends.from.map_or(0.0, |from| q[from]) - q[ends.to];
                    energy += 0.5 * self.param(stiffness) * d * d;
                }
                Force::Closing(i) => {
                    let main = &l.mains[i];
                    let x = k.lifts[main.cam].value + q[main.coord];
                    let (c, _, g) = self.closing[i];
                    energy += (0.5 * c * x + g) * x;
                }
                Force::Bending(b) => energy += 0.5 * q[l.bendings[b].coord] * kw[b],
            }
        }
        energy
    }
}

impl System<Dyn> for DynamicModel {
    fn dim(&self) -> Dyn {
        Dyn(self.dof())
    }
    fn coordinate(&self, i: usize) -> &str {
        self.coordinates().get(i).map_or("", String::as_str)
    }
    fn coordinate_layout(&self, i: usize) -> Coordinate {
        let layout = &self.ir.layout.coordinate_layout;
        layout.get(i).copied().unwrap_or(Coordinate::PLAIN)
    }
    fn residual(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        r: &mut DVector<f64>,
    ) {
        DynamicModel::residual(self, t, q, qd, qdd, r)
    }
    fn acceleration(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, qdd: &mut DVector<f64>) {
        DynamicModel::acceleration(self, t, q, qd, qdd)
    }
    fn matrices(&self, t: f64, q: &DVector<f64>, qd: &DVector<f64>, out: &mut MatricesOf<Dyn>) {
        DynamicModel::matrices(self, t, q, qd, out)
    }
    fn jacobians(
        &self,
        t: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut JacobiansOf<Dyn>,
    ) {
        DynamicModel::jacobians(self, t, q, qd, qdd, out)
    }
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        DynamicModel::energy(self, q, qd)
    }
    fn cams(&self) -> &[Cam] {
        DynamicModel::cams(self)
    }
    fn cam_branches(&self) -> &[usize] {
        DynamicModel::cam_branches(self)
    }
    fn contact_laws(&self) -> &[ContactLaw] {
        DynamicModel::contact_laws(self)
    }
    fn contact_force(&self, cam: usize, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        DynamicModel::contact_force(self, cam, q, qd)
    }
    fn switches(&self) -> &[Switch] {
        DynamicModel::switches(self)
    }
    fn engagement(&self, k: usize, q: &DVector<f64>, qd: &DVector<f64>) -> Engagement {
        DynamicModel::engagement(self, k, q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE_BRANCH: &str = "\
de: [[1, 1], [0, 1], [0, 0]]
params:
  motor: { inertia: 0.5, drive: { constant: 1.0 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.3, stiffness: 5.0e6, b: 20.0 }
    contact: bilateral
";

    #[test]
    fn the_contact_laws_come_one_per_cam() {
        let model = DynamicModel::from_yaml(ONE_BRANCH).unwrap();
        assert_eq!(model.contact_laws(), [ContactLaw::Bilateral]);
        // The bilateral contact transmits the element's whole force, pulling too.
        let q = DVector::from_vec(vec![0.0, 0.0, 1e-5]);
        let qd = DVector::from_vec(vec![1.0, 1.0, 2e-3]);
        assert_eq!(model.contact_force(0, &q, &qd), -5.0e6 * 1e-5 - 20.0 * 2e-3);

        let loaded = yaml::load(ONE_BRANCH).unwrap();
        let ParamsState::Complete(values) = loaded.params else {
            panic!("{:?}", loaded.params);
        };
        let error =
            DynamicModel::new(loaded.layout, &ContactStructure::default(), &values).unwrap_err();
        assert_eq!(
            error,
            LoadError::Structure(
                "0 contact law(s) and 0 seat flag(s) for a model with 1 cam(s)".to_string()
            )
        );
    }
}
