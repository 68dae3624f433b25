//! Every test model against independent truth, at random states nobody chose:
//! the residual equals the matrix form, `acceleration` zeroes the residual, `Mj = ∂r/∂q̈`,
//! every analytic Jacobian equals central finite differences, and an undamped, undriven model
//! conserves energy along its motion. `DynamicModel`, loaded from the same text, passes the same
//! checks and agrees with the generated code.

use nbm::descriptors::{random_params, random_params_on, Regime, SUPPORT_LAYOUTS};
use nbm::models::*;
use nbm::oracle::{self, Generated};
use nbm::random::structure_of;
use nbm_runtime::{DynamicModel, LoadError, Model};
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
            let s = nbm::random::state(&mut rng, &generated.coordinates());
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
            let s = nbm::random::state_at_speed(&mut rng, &generated.coordinates(), 2.0..10.0);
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
        let s = nbm::random::state(&mut rng, &Camshaft16::COORDINATES);
        oracle::check_forced(&Generated(&generated), &s).unwrap();
        oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12).unwrap();
    }
}
