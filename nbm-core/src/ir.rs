//! The model IR: every equation of motion in Newton–Euler form (inertia plus element forces), and
//! its expansion into sparse terms `sign × parameter × kinematic factor × variable`.
//!
//! Everything downstream reads this one description: the generated residual and acceleration use
//! the force form, the matrices and Jacobians use the terms, and the symbolic printer shows both.

use crate::layout::Layout;
use crate::values::ContactLaw;

/// A parameter symbol. Each is one runtime value of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    /// Inertia of a coordinate: J0, J of a station, m, ma or mb.
    Inertia(usize),
    /// Shaft segment s (index into `Layout::stations`), leading into station s.
    ShaftStiffness(usize),
    ShaftDamping(usize),
    /// Chain element of main mass i (index into `Layout::mains`), from the previous point.
    ChainStiffness(usize),
    ChainDamping(usize),
    ClosingStiffness(usize),
    ClosingDamping(usize),
    ClosingForce(usize),
    /// Chain element of additional mass a (index into `Layout::additionals`).
    AdditionalStiffness(usize),
    AdditionalDamping(usize),
    /// Entry (a, b) of the bending stiffness K = α⁻¹ (indices into `Layout::bendings`).
    BendingStiffness(usize, usize),
    BendingDamping(usize, usize),
    /// The lash of cam c's unilateral contact.
    Lash(usize),
    /// Seat s (index into `Ir::seats`): its stiffness, damping and position.
    SeatStiffness(usize),
    SeatDamping(usize),
    SeatPosition(usize),
}

/// A kinematic factor: a function of the state through a cam's position function or the drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Factor {
    One,
    /// Π of cam c.
    Lift(usize),
    /// Π′ of cam c.
    Slope(usize),
    /// Π″ φ̇ of cam c, the coefficient of φ̇ in the centripetal term `m Π″ φ̇²`.
    CurvatureRate(usize),
    /// The drive torque M0(t, φ0, φ̇0).
    Drive,
}

/// What a term multiplies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    Acc(usize),
    Vel(usize),
    Pos(usize),
    /// A forcing term (goes to `Feq` with its sign flipped).
    One,
    /// A forcing term proportional to a second parameter: the lash L in the contact force's
    /// `c₁ L`, the seat's position in `k_s · position`.
    Constant(Param),
}

/// `sign × param × factor × var` (a missing param is 1), times the engagement (1 or 0) of the
/// unilateral element `gate` when it is one's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Term {
    pub negative: bool,
    pub param: Option<Param>,
    pub factor: Factor,
    pub var: Var,
    /// Index into `Ir::switches`.
    pub gate: Option<usize>,
}

/// Which of the matrices `Mj q̈ + Mb q̇ + Mc q = Feq` a term belongs to (the canonical split of
/// docs/model.md, "Matrix form").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Block {
    Mj,
    Mb,
    Mc,
    Feq,
}

impl Term {
    /// The matrix and column this term contributes to (`None` column for `Feq`).
    pub fn block(&self) -> (Block, Option<usize>) {
        match self.var {
            Var::Acc(k) => (Block::Mj, Some(k)),
            Var::Vel(k) => (Block::Mb, Some(k)),
            Var::Pos(k) => (Block::Mc, Some(k)),
            Var::One | Var::Constant(_) => (Block::Feq, None),
        }
    }
}

/// An element force, positive in compression (docs/model.md, "Equations of motion").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Force {
    /// M0, acting on the motor.
    Drive,
    /// T_s of the shaft segment leading into station s.
    Shaft(usize),
    /// F_i of main mass i's chain element; F of the first main mass is the contact force.
    Chain(usize),
    /// H_i, the closing spring of main mass i.
    Closing(usize),
    /// G_a of additional mass a's chain element.
    Additional(usize),
    /// Σ_l K_bl w_l + B_bl ẇ_l, the shaft's elastic and damping force on bending station b.
    Bending(usize),
    /// S_s, seat s (index into `Ir::seats`) pushing its main mass up.
    Seat(usize),
}

/// How a row's inertia enters: `I q̈` or, for a follower mass, `I (P̈ + q̈)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inertial {
    Plain,
    Follower { cam: usize },
}

/// One force in a row: `± force`, times Π′ of a cam where the force acts through that cam.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForceUse {
    pub negative: bool,
    pub force: Force,
    pub through_cam: Option<usize>,
}

/// One equation of motion: `inertia − Σ right-hand forces = r`, written as the inertial part
/// plus the signed forces of the residual.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Row {
    pub coord: usize,
    pub inertial: Inertial,
    pub forces: Vec<ForceUse>,
}

/// The two endpoints of an elastic element: the displacement coordinates whose difference
/// `from − to` it resists (`None` is a fixed point, e.g. the contact point without bending).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ends {
    pub from: Option<usize>,
    pub to: usize,
}

/// A cam's contact with its follower: the element between them and the law by which that
/// element transmits force (docs/model.md, "Contact").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Contact {
    /// Index into `Layout::cams`.
    pub cam: usize,
    /// The chain element of the cam's first main mass, whose force `F_{j,1}` is the contact
    /// force.
    pub element: Force,
    pub law: ContactLaw,
}

/// A seat: a unilateral stop under the last main mass of a branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Seat {
    /// Index into `Layout::cams`: the seated branch's cam.
    pub cam: usize,
    /// Index into `Layout::mains`: the mass it stops.
    pub main: usize,
}

/// What a unilateral element is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SwitchKind {
    /// A cam's contact under the unilateral law.
    Contact,
    Seat,
}

/// A unilateral element (docs/model.md, "Contact"): it transmits its spring-damper force
/// `c δ + b δ̇` while that is positive and the compression δ is, and nothing otherwise. The
/// equations switch where that changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Switch {
    pub kind: SwitchKind,
    /// Index into `Layout::cams`: the branch's cam.
    pub cam: usize,
    pub element: Force,
}

/// The structure of a model's contacts, one entry per cam in cam order: its contact law, and
/// whether its branch's last main mass sits on a seat.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct ContactStructure {
    pub laws: Vec<ContactLaw>,
    pub seated: Vec<bool>,
}

impl ContactStructure {
    /// Every one of `cams` cams bilateral, none seated: the paper's model.
    pub fn bilateral(cams: usize) -> ContactStructure {
        ContactStructure {
            laws: vec![ContactLaw::Bilateral; cams],
            seated: vec![false; cams],
        }
    }

    /// The same structure with every contact under `law`.
    pub fn with_law(&self, law: ContactLaw) -> ContactStructure {
        ContactStructure {
            laws: vec![law; self.laws.len()],
            seated: self.seated.clone(),
        }
    }
}

/// The model IR.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ir {
    pub layout: Layout,
    /// One row per coordinate, in coordinate order.
    pub rows: Vec<Row>,
    /// One per cam, in cam order.
    pub contacts: Vec<Contact>,
    /// In cam order.
    pub seats: Vec<Seat>,
    /// The unilateral elements: the unilateral contacts and the seats, in cam order, a branch's
    /// contact before its seat.
    pub switches: Vec<Switch>,
}

impl Ir {
    /// The IR of `layout` whose cams' contacts and seats are `structure`'s.
    pub fn new(layout: Layout, structure: &ContactStructure) -> Ir {
        let cams = layout.cams.len();
        assert!(
            structure.laws.len() == cams && structure.seated.len() == cams,
            "nbm-core: an IR needs one contact law and one seat flag per cam"
        );
        let n = layout.dof();
        let mut rows: Vec<Row> = (0..n)
            .map(|coord| Row {
                coord,
                inertial: Inertial::Plain,
                forces: Vec::new(),
            })
            .collect();
        let mut add = |coord: usize, negative: bool, force: Force, through_cam: Option<usize>| {
            rows[coord].forces.push(ForceUse {
                negative,
                force,
                through_cam,
            })
        };

        add(0, true, Force::Drive, None);
        // Shaft segment s joins station s−1 (the motor for s = 0) and station s, in series.
        for (s, station) in layout.stations.iter().enumerate() {
            add(station.coord - 1, false, Force::Shaft(s), None);
            add(station.coord, true, Force::Shaft(s), None);
        }
        for (i, main) in layout.mains.iter().enumerate() {
            let cam = &layout.cams[main.cam];
            if main.index == 1 {
                add(cam.station, false, Force::Chain(i), Some(main.cam));
                if let Some(w) = cam.bending {
                    add(w, false, Force::Chain(i), None);
                }
            } else {
                add(layout.mains[i - 1].coord, false, Force::Chain(i), None);
            }
            add(main.coord, true, Force::Chain(i), None);
            add(main.coord, false, Force::Closing(i), None);
        }
        for (a, additional) in layout.additionals.iter().enumerate() {
            let from = if additional.index == 1 {
                layout.mains[additional.anchor].coord
            } else {
                layout.additionals[a - 1].coord
            };
            add(from, false, Force::Additional(a), None);
            add(additional.coord, true, Force::Additional(a), None);
        }
        for (b, bending) in layout.bendings.iter().enumerate() {
            add(bending.coord, false, Force::Bending(b), None);
        }
        for main in &layout.mains {
            rows[main.coord].inertial = Inertial::Follower { cam: main.cam };
        }
        for additional in &layout.additionals {
            rows[additional.coord].inertial = Inertial::Follower {
                cam: additional.cam,
            };
        }
        // A branch has a cam exactly when it has main masses, so every cam has a first and a
        // last one; found in one pass (a search per cam would be quadratic in the branches).
        let mut mains_of: Vec<Option<(usize, usize)>> = vec![None; cams];
        for (i, main) in layout.mains.iter().enumerate() {
            let span = &mut mains_of[main.cam];
            *span = Some(span.map_or((i, i), |(first, _)| (first, i)));
        }
        let mut contacts = Vec::new();
        let mut seats = Vec::new();
        let mut switches = Vec::new();
        for (cam, (&law, &seated)) in structure.laws.iter().zip(&structure.seated).enumerate() {
            let Some((first, last)) = mains_of[cam] else {
                continue;
            };
            let element = Force::Chain(first);
            contacts.push(Contact { cam, element, law });
            if law == ContactLaw::Unilateral {
                switches.push(Switch {
                    kind: SwitchKind::Contact,
                    cam,
                    element,
                });
            }
            if seated {
                let s = seats.len();
                seats.push(Seat { cam, main: last });
                rows[layout.mains[last].coord].forces.push(ForceUse {
                    negative: true,
                    force: Force::Seat(s),
                    through_cam: None,
                });
                switches.push(Switch {
                    kind: SwitchKind::Seat,
                    cam,
                    element: Force::Seat(s),
                });
            }
        }
        Ir {
            layout,
            rows,
            contacts,
            seats,
            switches,
        }
    }

    pub fn dof(&self) -> usize {
        self.layout.dof()
    }

    /// Every force of the model once, in the order the rows first use it.
    pub fn forces(&self) -> Vec<Force> {
        let mut seen = std::collections::HashSet::new();
        let mut forces = Vec::new();
        for usage in self.rows.iter().flat_map(|row| &row.forces) {
            if seen.insert(usage.force) {
                forces.push(usage.force);
            }
        }
        forces
    }

    /// The coordinate of the shaft station carrying cam c.
    pub fn cam_coord(&self, cam: usize) -> usize {
        self.layout.cams[cam].station
    }

    /// The rate δ̇ of unilateral element `k`'s compression as terms (m/s): `ẇ − ẏ₁` for a
    /// contact, `−P′ φ̇c − ẏ_R` for a seat.
    pub fn compression_rate_terms(&self, k: usize) -> Vec<Term> {
        let phi = self.cam_coord(self.switches[k].cam);
        self.compression_terms(k)
            .into_iter()
            .filter_map(|t| match (t.factor, t.var) {
                (Factor::One, Var::Pos(i)) => Some(Term {
                    var: Var::Vel(i),
                    ..t
                }),
                (Factor::Lift(c), Var::One) => Some(Term {
                    factor: Factor::Slope(c),
                    var: Var::Vel(phi),
                    ..t
                }),
                _ => None,
            })
            .collect()
    }

    /// The index in `switches` of the unilateral element whose force `force` is, if it is one.
    pub fn switch_of(&self, force: Force) -> Option<usize> {
        self.switches.iter().position(|s| s.element == force)
    }

    /// The compression δ of unilateral element `k` as terms (m, no parameter but the lash or
    /// the seat's position): `w − y₁ − L` for a contact, `position − P − y_R` for a seat.
    pub fn compression_terms(&self, k: usize) -> Vec<Term> {
        let switch = self.switches[k];
        let term = |negative, param, factor, var| Term {
            negative,
            param,
            factor,
            var,
            gate: None,
        };
        match switch.element {
            Force::Seat(s) => {
                let y = self.layout.mains[self.seats[s].main].coord;
                vec![
                    term(
                        false,
                        None,
                        Factor::One,
                        Var::Constant(Param::SeatPosition(s)),
                    ),
                    term(true, None, Factor::Lift(switch.cam), Var::One),
                    term(true, None, Factor::One, Var::Pos(y)),
                ]
            }
            element => {
                let ends = self.ends(element).expect("a contact is elastic");
                let mut terms: Vec<Term> = ends
                    .from
                    .map(|w| term(false, None, Factor::One, Var::Pos(w)))
                    .into_iter()
                    .collect();
                terms.push(term(true, None, Factor::One, Var::Pos(ends.to)));
                terms.push(term(
                    true,
                    None,
                    Factor::One,
                    Var::Constant(Param::Lash(switch.cam)),
                ));
                terms
            }
        }
    }

    /// The endpoints of an elastic force element (not of `Drive`, `Closing` or `Bending`).
    pub fn ends(&self, force: Force) -> Option<Ends> {
        let l = &self.layout;
        match force {
            Force::Shaft(s) => Some(Ends {
                from: Some(l.stations[s].coord - 1),
                to: l.stations[s].coord,
            }),
            Force::Chain(i) => {
                let main = &l.mains[i];
                let from = if main.index == 1 {
                    l.cams[main.cam].bending
                } else {
                    Some(l.mains[i - 1].coord)
                };
                Some(Ends {
                    from,
                    to: main.coord,
                })
            }
            Force::Additional(a) => {
                let additional = &l.additionals[a];
                let from = if additional.index == 1 {
                    l.mains[additional.anchor].coord
                } else {
                    l.additionals[a - 1].coord
                };
                Some(Ends {
                    from: Some(from),
                    to: additional.coord,
                })
            }
            Force::Drive | Force::Closing(_) | Force::Bending(_) | Force::Seat(_) => None,
        }
    }

    /// The stiffness and damping symbols of an elastic element.
    pub fn spring(&self, force: Force) -> Option<(Param, Param)> {
        match force {
            Force::Shaft(s) => Some((Param::ShaftStiffness(s), Param::ShaftDamping(s))),
            Force::Chain(i) => Some((Param::ChainStiffness(i), Param::ChainDamping(i))),
            Force::Closing(i) => Some((Param::ClosingStiffness(i), Param::ClosingDamping(i))),
            Force::Additional(a) => {
                Some((Param::AdditionalStiffness(a), Param::AdditionalDamping(a)))
            }
            Force::Seat(s) => Some((Param::SeatStiffness(s), Param::SeatDamping(s))),
            Force::Drive | Force::Bending(_) => None,
        }
    }

    /// An element force as terms; for a unilateral element, its spring-damper force before the
    /// law, each term gated by the element's engagement.
    pub fn force_terms(&self, force: Force) -> Vec<Term> {
        let gate = self.switch_of(force);
        let term = |negative, param, factor, var| Term {
            negative,
            param,
            factor,
            var,
            gate,
        };
        let mut terms = Vec::new();
        match force {
            Force::Drive => terms.push(term(false, None, Factor::Drive, Var::One)),
            Force::Closing(i) => {
                let y = self.layout.mains[i].coord;
                let cam = self.layout.mains[i].cam;
                let c = Some(Param::ClosingStiffness(i));
                let b = Some(Param::ClosingDamping(i));
                terms.push(term(false, c, Factor::Lift(cam), Var::One));
                terms.push(term(false, c, Factor::One, Var::Pos(y)));
                terms.push(term(
                    false,
                    b,
                    Factor::Slope(cam),
                    Var::Vel(self.cam_coord(cam)),
                ));
                terms.push(term(false, b, Factor::One, Var::Vel(y)));
                terms.push(term(
                    false,
                    Some(Param::ClosingForce(i)),
                    Factor::One,
                    Var::One,
                ));
            }
            Force::Bending(b) => {
                for (l, other) in self.layout.bendings.iter().enumerate() {
                    let k = Some(Param::BendingStiffness(b, l));
                    let d = Some(Param::BendingDamping(b, l));
                    terms.push(term(false, k, Factor::One, Var::Pos(other.coord)));
                    terms.push(term(false, d, Factor::One, Var::Vel(other.coord)));
                }
            }
            Force::Seat(s) => {
                // S = k (position − P − y) − b (Ṗ + ẏ)
                let (seat, y) = (self.seats[s], self.layout.mains[self.seats[s].main].coord);
                let k = Some(Param::SeatStiffness(s));
                let b = Some(Param::SeatDamping(s));
                let phi = self.cam_coord(seat.cam);
                let position = Var::Constant(Param::SeatPosition(s));
                terms.push(term(false, k, Factor::One, position));
                terms.push(term(true, k, Factor::Lift(seat.cam), Var::One));
                terms.push(term(true, k, Factor::One, Var::Pos(y)));
                terms.push(term(true, b, Factor::Slope(seat.cam), Var::Vel(phi)));
                terms.push(term(true, b, Factor::One, Var::Vel(y)));
            }
            Force::Shaft(_) | Force::Chain(_) | Force::Additional(_) => {
                let ends = self.ends(force).expect("elastic element");
                let (c, b) = self.spring(force).expect("elastic element");
                for (param, var) in [(c, Var::Pos as fn(usize) -> Var), (b, Var::Vel)] {
                    if let Some(from) = ends.from {
                        terms.push(term(false, Some(param), Factor::One, var(from)));
                    }
                    terms.push(term(true, Some(param), Factor::One, var(ends.to)));
                }
                if let Some(k) = gate {
                    // c₁ (w − y₁ − L): the lash of a unilateral contact.
                    let lash = Var::Constant(Param::Lash(self.switches[k].cam));
                    terms.push(term(true, Some(c), Factor::One, lash));
                }
            }
        }
        terms
    }

    /// The terms of the inertial part of a row.
    pub fn inertial_terms(&self, row: &Row) -> Vec<Term> {
        let inertia = Some(Param::Inertia(row.coord));
        let own = Term {
            negative: false,
            param: inertia,
            factor: Factor::One,
            var: Var::Acc(row.coord),
            gate: None,
        };
        match row.inertial {
            Inertial::Plain => vec![own],
            Inertial::Follower { cam } => {
                let phi = self.cam_coord(cam);
                vec![
                    own,
                    Term {
                        factor: Factor::Slope(cam),
                        var: Var::Acc(phi),
                        ..own
                    },
                    Term {
                        factor: Factor::CurvatureRate(cam),
                        var: Var::Vel(phi),
                        ..own
                    },
                ]
            }
        }
    }

    /// Every term of a row of the residual.
    pub fn row_terms(&self, row: &Row) -> Vec<Term> {
        let mut terms = self.inertial_terms(row);
        for usage in &row.forces {
            for mut t in self.force_terms(usage.force) {
                t.negative ^= usage.negative;
                if let Some(cam) = usage.through_cam {
                    debug_assert_eq!(
                        t.factor,
                        Factor::One,
                        "a force through a cam has plain terms"
                    );
                    t.factor = Factor::Slope(cam);
                }
                terms.push(t);
            }
        }
        terms
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::validate;

    #[test]
    fn each_cam_touches_its_follower_through_the_first_main_chain_element() {
        // Branch 1: two main masses; branch 2: a station without a cam; branch 3: one main mass
        // on a bending station.
        let de = [
            vec![1, 1, 1, 1],
            vec![0, 2, 0, 1],
            vec![0, 0, 0, 0],
            vec![0, 0, 0, 1],
        ];
        let ir = Ir::new(
            validate(&de, None).unwrap(),
            &ContactStructure::bilateral(2),
        );
        let contact = |cam, element| Contact {
            cam,
            element,
            law: ContactLaw::Bilateral,
        };
        assert_eq!(
            ir.contacts,
            [contact(0, Force::Chain(0)), contact(1, Force::Chain(2))]
        );
        assert!(ir.switches.is_empty() && ir.seats.is_empty());
    }

    #[test]
    fn unilateral_contacts_and_seats_are_switches_whose_terms_they_gate() {
        // Branch 1: two main masses, unilateral and seated; branch 2: one bilateral main mass,
        // seated.
        let de = [vec![1, 1, 1], vec![0, 2, 1], vec![0, 0, 0]];
        let structure = ContactStructure {
            laws: vec![ContactLaw::Unilateral, ContactLaw::Bilateral],
            seated: vec![true, true],
        };
        let ir = Ir::new(validate(&de, None).unwrap(), &structure);
        let switch = |kind, cam, element| Switch { kind, cam, element };
        assert_eq!(
            ir.switches,
            [
                switch(SwitchKind::Contact, 0, Force::Chain(0)),
                switch(SwitchKind::Seat, 0, Force::Seat(0)),
                switch(SwitchKind::Seat, 1, Force::Seat(1)),
            ]
        );
        // Each seat stops its branch's last main mass, pushing it up.
        assert_eq!(
            ir.seats,
            [Seat { cam: 0, main: 1 }, Seat { cam: 1, main: 2 }]
        );
        let y = ir.layout.mains[1].coord;
        assert!(ir.rows[y].forces.contains(&ForceUse {
            negative: true,
            force: Force::Seat(0),
            through_cam: None,
        }));
        // A switch's terms carry its gate, a bilateral contact's none; the lash enters the
        // unilateral contact's force and compression.
        for (force, gate) in [
            (Force::Chain(0), Some(0)),
            (Force::Seat(1), Some(2)),
            (Force::Chain(2), None),
            (Force::Chain(1), None),
        ] {
            assert_eq!(ir.switch_of(force), gate, "{force:?}");
            assert!(
                ir.force_terms(force).iter().all(|t| t.gate == gate),
                "{force:?}"
            );
        }
        let lash = Var::Constant(Param::Lash(0));
        assert!(ir
            .force_terms(Force::Chain(0))
            .iter()
            .any(|t| t.var == lash));
        assert!(ir
            .compression_terms(0)
            .iter()
            .any(|t| t.var == lash && t.negative));
        assert!(!ir
            .force_terms(Force::Chain(2))
            .iter()
            .any(|t| t.var == lash));
    }
}
