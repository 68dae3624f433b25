//! Every test model against independent truth, at random states nobody chose:
//! the residual equals the matrix form, `acceleration` zeroes the residual, `Mj = ∂r/∂q̈`,
//! every analytic Jacobian equals central finite differences, and an undamped, undriven model
//! conserves energy along its motion.

use nbm::models::*;
use nbm::oracle::{self, State};
use nbm::random::Kind;
use nbm::random_params;
use nbm_runtime::beam::SupportKind;
use nbm_runtime::Model;
use rand::rngs::StdRng;
use rand::SeedableRng;

const THREE_SUPPORTS: &[(f64, SupportKind)] = &[
    (0.0, SupportKind::Pinned),
    (0.5, SupportKind::Pinned),
    (1.0, SupportKind::Pinned),
];
const TWO_BEARINGS: &[(f64, SupportKind)] =
    &[(0.0, SupportKind::Pinned), (1.0, SupportKind::Pinned)];
const CANTILEVER: &[(f64, SupportKind)] = &[(0.0, SupportKind::Clamped)];

const PARAMETER_SETS: usize = 10;
const STATES_PER_SET: usize = 10;

/// The damped, driven oracles at `PARAMETER_SETS × STATES_PER_SET` random states.
fn check_forced<const N: usize, M: Model<N>>(models: impl Fn(&mut StdRng) -> M, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..PARAMETER_SETS {
        let model = models(&mut rng);
        for _ in 0..STATES_PER_SET {
            let s: State<N> = nbm::random::state(&mut rng, &model.coordinates());
            let checks = [
                oracle::matrix_form(&model, &s, 1e-12),
                oracle::acceleration_solves(&model, &s, 1e-10),
                oracle::mass_matrix_is_jacobian(&model, &s),
                oracle::jacobians_match_finite_differences(&model, &s, 1e-6),
            ];
            for check in checks {
                if let Err(e) = check {
                    panic!("{e}\nat {s:?}");
                }
            }
        }
    }
}

/// Energy conservation of the undamped, undriven model at random states. The shaft turns
/// slowly here so that its kinetic energy does not drown the power balance in round-off.
fn check_conservative<const N: usize, M: Model<N>>(models: impl Fn(&mut StdRng) -> M, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..PARAMETER_SETS {
        let model = models(&mut rng);
        for _ in 0..STATES_PER_SET {
            let s: State<N> =
                nbm::random::state_at_speed(&mut rng, &model.coordinates(), 2.0..10.0);
            if let Err(e) = oracle::energy_is_conserved(&model, &s, 1e-8) {
                panic!("{e}\nat {s:?}");
            }
        }
    }
}

macro_rules! oracle_tests {
    ($forced:ident, $conservative:ident, $model:ident, $params:ident, $seed:expr $(, bending: $supports:expr)?) => {
        #[test]
        fn $forced() {
            check_forced(|rng| $model::new(random_params!($params, rng, Kind::Forced $(, bending: $supports)?)).unwrap(), $seed);
        }

        #[test]
        fn $conservative() {
            check_conservative(|rng| $model::new(random_params!($params, rng, Kind::Conservative $(, bending: $supports)?)).unwrap(), $seed);
        }
    };
}

oracle_tests!(table1_a, table1_a_energy, TableA, TableAParams, 1);
oracle_tests!(table1_b, table1_b_energy, TableB, TableBParams, 2, bending: TWO_BEARINGS);
oracle_tests!(table1_c, table1_c_energy, TableC, TableCParams, 3);
oracle_tests!(table1_d, table1_d_energy, TableD, TableDParams, 4, bending: CANTILEVER);
oracle_tests!(table1_e, table1_e_energy, TableE, TableEParams, 5);
oracle_tests!(camshaft16, camshaft16_energy, Camshaft16, Camshaft16Params, 6, bending: TWO_BEARINGS);
oracle_tests!(
    cam_on_motor,
    cam_on_motor_energy,
    CamOnMotor,
    CamOnMotorParams,
    7
);
oracle_tests!(
    long_branch,
    long_branch_energy,
    LongBranch,
    LongBranchParams,
    8
);
oracle_tests!(no_cam, no_cam_energy, NoCam, NoCamParams, 9);
oracle_tests!(three_supports, three_supports_energy, ThreeSupports, ThreeSupportsParams, 10, bending: THREE_SUPPORTS);

#[test]
fn camshaft16_with_its_own_parameters() {
    check_forced(
        |_| Camshaft16::new(Camshaft16Params::default()).unwrap(),
        11,
    );
}
