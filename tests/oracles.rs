//! Every test model against independent truth, at random states nobody chose:
//! the residual equals the matrix form, `acceleration` zeroes the residual, `Mj = ∂r/∂q̈`,
//! every analytic Jacobian equals central finite differences, and an undamped, undriven model
//! conserves energy along its motion. `DynamicModel`, loaded from the same text, passes the same
//! checks and agrees with the generated code. Contact forces and cam branches are checked against
//! the parameters and the DE this file writes itself.

use nbm_runtime::{DynamicModel, LoadError, Model};
use nbm_testkit::descriptors::Structure;
use nbm_testkit::descriptors::{random_params, random_params_on, Regime, SUPPORT_LAYOUTS};
use nbm_testkit::models::*;
use nbm_testkit::oracle::{self, Evaluate, Generated};
use nbm_testkit::random::structure_of;
use rand::rngs::StdRng;
use rand::SeedableRng;

const PARAMETER_SETS: usize = 10;
const STATES_PER_SET: usize = 10;

/// The shaft's supports: any layout, or always three bearings.
#[derive(Clone, Copy)]
enum Bearings {
    Any,
    Three,
}

/// Random parameters (as a whole descriptor's text) for the structure of a compiled model.
fn descriptor(rng: &mut StdRng, structure: &str, regime: Regime, bearings: Bearings) -> String {
    let structure = structure_of(structure);
    let params = match bearings {
        Bearings::Any => random_params(rng, &structure, regime),
        Bearings::Three => random_params_on(rng, &structure, regime, SUPPORT_LAYOUTS[2]),
    };
    format!("{}{params}", structure.yaml())
}

/// The forced (damped, driven) oracles for the generated model and for `DynamicModel` at
/// `PARAMETER_SETS × STATES_PER_SET` random states, and their agreement.
fn check_forced<const N: usize, M: Model<N>>(
    from_yaml: fn(&str) -> Result<M, LoadError>,
    structure: &str,
    bearings: Bearings,
    seed: u64,
) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..PARAMETER_SETS {
        let text = descriptor(&mut rng, structure, Regime::Forced, bearings);
        let generated = from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let dynamic = DynamicModel::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        for _ in 0..STATES_PER_SET {
            let s = nbm_testkit::random::state(&mut rng, &generated.layout());
            let checks = [
                oracle::check_forced(&Generated(&generated), &s),
                oracle::check_forced(&dynamic, &s),
                oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12),
            ];
            for check in checks {
                if let Err(e) = check {
                    panic!("{e}\nat {s:?}\nparameters:\n{text}");
                }
            }
        }
    }
}

/// Energy conservation of the undamped, undriven model at random states. The shaft turns
/// slowly here so that its kinetic energy does not drown the power balance in round-off.
fn check_conservative<const N: usize, M: Model<N>>(
    from_yaml: fn(&str) -> Result<M, LoadError>,
    structure: &str,
    bearings: Bearings,
    seed: u64,
) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..PARAMETER_SETS {
        let text = descriptor(&mut rng, structure, Regime::Conservative, bearings);
        let generated = from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        for _ in 0..STATES_PER_SET {
            let s = nbm_testkit::random::state_at_speed(&mut rng, &generated.layout(), 2.0..10.0);
            if let Err(e) = oracle::energy_is_conserved(&Generated(&generated), &s, 1e-8) {
                panic!("{e}\nat {s:?}\nparameters:\n{text}");
            }
        }
    }
}

macro_rules! oracle_tests {
    ($forced:ident, $conservative:ident, $model:ident, $bearings:expr, $seed:expr) => {
        #[test]
        fn $forced() {
            check_forced($model::from_yaml, $model::DESCRIPTOR, $bearings, $seed);
        }

        #[test]
        fn $conservative() {
            check_conservative($model::from_yaml, $model::DESCRIPTOR, $bearings, $seed);
        }
    };
}

oracle_tests!(table1_a, table1_a_energy, TableA, Bearings::Any, 1);
oracle_tests!(table1_b, table1_b_energy, TableB, Bearings::Any, 2);
oracle_tests!(table1_c, table1_c_energy, TableC, Bearings::Any, 3);
oracle_tests!(table1_d, table1_d_energy, TableD, Bearings::Any, 4);
oracle_tests!(table1_e, table1_e_energy, TableE, Bearings::Any, 5);
oracle_tests!(camshaft16, camshaft16_energy, Camshaft16, Bearings::Any, 6);
oracle_tests!(
    cam_on_motor,
    cam_on_motor_energy,
    CamOnMotor,
    Bearings::Any,
    7
);
oracle_tests!(
    long_branch,
    long_branch_energy,
    LongBranch,
    Bearings::Any,
    8
);
oracle_tests!(no_cam, no_cam_energy, NoCam, Bearings::Any, 9);
oracle_tests!(
    three_supports,
    three_supports_energy,
    ThreeSupports,
    Bearings::Three,
    10
);

#[test]
fn camshaft16_with_its_own_parameters() {
    let text = include_str!("../examples/models/camshaft16.yaml");
    let generated = Camshaft16::new(Camshaft16Params::default()).unwrap();
    let dynamic = DynamicModel::from_yaml(text).unwrap();
    let mut rng = StdRng::seed_from_u64(11);
    for _ in 0..100 {
        let s = nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT);
        oracle::check_forced(&Generated(&generated), &s).unwrap();
        oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12).unwrap();
    }
}

/// The chain element of the first main mass of branch j, as this file writes it: stiffness c,
/// mass m, and either an explicit damping coefficient (odd j) or a damping ratio (even j).
struct Contact {
    mass: f64,
    stiffness: f64,
    /// `b` for odd branches, `zeta` for even ones.
    damping: f64,
}

impl Contact {
    fn of(j: usize) -> Contact {
        let x = j as f64;
        Contact {
            mass: 0.2 + 0.01 * x,
            stiffness: 1.0e6 * (1.0 + 0.5 * x) + 1234.5 * x,
            damping: if j % 2 == 1 { 10.0 + 3.0 * x } else { 0.01 * x },
        }
    }

    /// The damping coefficient b: b = 2ζ√(m c) where a ratio is given (docs/model.md,
    /// "Parameters").
    fn coefficient(&self, j: usize) -> f64 {
        if j % 2 == 1 {
            self.damping
        } else {
            2.0 * self.damping * (self.mass * self.stiffness).sqrt()
        }
    }
}

/// A whole descriptor for `structure`: the first main mass of every branch from
/// [`Contact::of`], every other element alike (and unlike any first main mass).
fn contact_descriptor(structure: &Structure) -> String {
    let mut text = structure.yaml();
    text.push_str(
        "params:
  motor: { inertia: 0.5, drive: { constant: 10.0 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.02 }
    cam:
      profile:
        - { rise: { law: cycloidal, angle_deg: 90, lift: 0.01 } }
        - { dwell: { angle_deg: 90 } }
        - { return: { law: cycloidal, angle_deg: 90 } }
        - { dwell: { angle_deg: 90 } }
    additional: { mass: 0.1, stiffness: 1.0e7, zeta: 0.03 }
  branches:
",
    );
    let closing = "closing: { stiffness: 2.0e4, zeta: 0.02, force: 300.0 }";
    for j in 1..=structure.branches() {
        let mains = structure.de[1][j] as usize;
        if mains == 0 {
            continue;
        }
        let c = Contact::of(j);
        let damping = if j % 2 == 1 { "b" } else { "zeta" };
        let mut entries = vec![format!(
            "{{ mass: {}, stiffness: {}, {damping}: {}, {closing} }}",
            c.mass, c.stiffness, c.damping
        )];
        if mains > 1 {
            // The list's last entry repeats over the rest of the chain.
            entries.push(format!(
                "{{ mass: 0.15, stiffness: 9.5e6, b: 77.0, {closing} }}"
            ));
        }
        text.push_str(&format!("    {j}: {{ main: [{}] }}\n", entries.join(", ")));
    }
    if structure.de.len() == 4 {
        let stations: u32 = structure.de[3].iter().sum();
        let at: Vec<String> = (0..stations)
            .map(|b| format!("{}", 1.5 * (f64::from(b) + 0.5) / f64::from(stations)))
            .collect();
        text.push_str(&format!(
            "  bending:
    zeta: 0.02
    stations: {{ at: [{}], mass: 1.0 }}
    beam: {{ length: 1.5, EI: 8350.0, supports: [{{ at: 0.0, kind: pinned }}, {{ at: 1.5, kind: pinned }}] }}
",
            at.join(", ")
        ));
    }
    text
}

/// The contact force of every cam is `c₁ (w − y₁) + b₁ (ẇ − ẏ₁)` (w = 0 without a bending
/// station under the cam) with the c₁, b₁ written into the descriptor, found by coordinate name;
/// the cams are the branches with a main mass (`DE[1][j] ≥ 1`), in branch order. For the
/// generated model and for `DynamicModel`.
fn check_contact_forces<const N: usize, M: Model<N>>(
    from_yaml: fn(&str) -> Result<M, LoadError>,
    structure: &str,
    seed: u64,
) {
    let structure = structure_of(structure);
    let text = contact_descriptor(&structure);
    let generated = from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let dynamic = DynamicModel::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let names = generated.coordinates();
    let coordinate = |name: &str| names.iter().position(|&n| n == name);
    let branches: Vec<usize> = (1..=structure.branches())
        .filter(|&j| structure.de[1][j] >= 1)
        .collect();
    assert!(!branches.is_empty(), "a model without cams checks nothing");
    let models: [(&str, &dyn Evaluate); 2] =
        [("generated", &Generated(&generated)), ("dynamic", &dynamic)];
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..STATES_PER_SET {
        let s = nbm_testkit::random::state(&mut rng, &generated.layout());
        for (label, model) in models {
            assert_eq!(model.cam_branches(), branches, "{label}: cam branches");
            for (cam, &j) in branches.iter().enumerate() {
                let y = coordinate(&format!("y{j}"))
                    .or_else(|| coordinate(&format!("y{j}.1")))
                    .expect("a cam's branch has a first main mass");
                let w = coordinate(&format!("w{j}"));
                let (w, wd) = w.map_or((0.0, 0.0), |w| (s.q[w], s.qd[w]));
                let c = Contact::of(j);
                let (elastic, viscous) = (
                    c.stiffness * (w - s.q[y]),
                    c.coefficient(j) * (wd - s.qd[y]),
                );
                let expected = elastic + viscous;
                let got = model.contact_force(cam, &s);
                let scale = elastic.abs() + viscous.abs();
                assert!(
                    (got - expected).abs() <= 1e-12 * scale,
                    "{label}: contact force of cam {cam} (branch {j}): {got:e}, expected \
                     {expected:e}\nat {s:?}\n{text}"
                );
            }
            assert!(
                model.contact_force(branches.len(), &s).is_nan(),
                "{label}: out of range"
            );
        }
    }
}

#[test]
fn contact_forces_follow_from_the_parameters() {
    check_contact_forces(TableA::from_yaml, TableA::DESCRIPTOR, 21);
    check_contact_forces(TableB::from_yaml, TableB::DESCRIPTOR, 22);
    check_contact_forces(TableC::from_yaml, TableC::DESCRIPTOR, 23);
    check_contact_forces(TableD::from_yaml, TableD::DESCRIPTOR, 24);
    check_contact_forces(TableE::from_yaml, TableE::DESCRIPTOR, 25);
    check_contact_forces(Camshaft16::from_yaml, Camshaft16::DESCRIPTOR, 26);
    check_contact_forces(CamOnMotor::from_yaml, CamOnMotor::DESCRIPTOR, 27);
    check_contact_forces(LongBranch::from_yaml, LongBranch::DESCRIPTOR, 28);
    check_contact_forces(NoCam::from_yaml, NoCam::DESCRIPTOR, 29);
    check_contact_forces(ThreeSupports::from_yaml, ThreeSupports::DESCRIPTOR, 30);
}

// A model without any cam: two flywheels on the shaft.
nbm_runtime::nbm_model! { struct Flywheels { de: [[1, 2], [0, 0], [0, 0]] } }

/// Without cams, `cams` and `cam_branches` are empty and every contact force is NaN, for the
/// generated model and `DynamicModel` alike; the rest still agrees.
#[test]
fn a_model_without_cams_has_no_contact_force() {
    let mut rng = StdRng::seed_from_u64(31);
    let text = descriptor(
        &mut rng,
        Flywheels::DESCRIPTOR,
        Regime::Forced,
        Bearings::Any,
    );
    let generated = Flywheels::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let dynamic = DynamicModel::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(generated.cams().is_empty() && generated.cam_branches().is_empty());
    assert!(dynamic.cams().is_empty() && dynamic.cam_branches().is_empty());
    for _ in 0..STATES_PER_SET {
        let s = nbm_testkit::random::state(&mut rng, &Flywheels::COORDINATE_LAYOUT);
        let (q, qd, _) = s.fixed::<{ Flywheels::DOF }>();
        assert!(generated.contact_force(0, &q, &qd).is_nan());
        oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12).unwrap();
    }
}
