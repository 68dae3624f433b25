//! Property tests over descriptors nobody wrote by hand.
//!
//! Random valid descriptors (1 to 8 branches, 0 to 3 elements of S1, S2 and S3 per branch,
//! bending on or off, random MVE, random parameters and cam laws) give a `DynamicModel` that
//! passes every oracle. Random invalid descriptors and random bytes give an error, never a panic.

use nbm_runtime::DynamicModel;
use nbm_testkit::descriptors::{random_descriptor, random_params, Regime, Structure};
use nbm_testkit::oracle;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const BRANCHES: std::ops::RangeInclusive<usize> = 1..=8;

/// A fixed seed keeps CI reproducible; `PROPTEST_RNG_SEED=<n>` explores other cases. A failing
/// case prints its seed, which reproduces it.
fn config(cases: u32) -> ProptestConfig {
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2026);
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn random_valid_descriptors_pass_the_oracles(seed in any::<u64>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let text = random_descriptor(&mut rng, BRANCHES, Regime::Forced);
        let model = DynamicModel::from_yaml(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        for _ in 0..3 {
            let s = nbm_testkit::random::state(&mut rng, &model.layout().coordinate_layout);
            oracle::check_forced(&model, &s).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        }
    }

    #[test]
    fn random_undamped_descriptors_conserve_energy(seed in any::<u64>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let text = random_descriptor(&mut rng, BRANCHES, Regime::Conservative);
        let model = DynamicModel::from_yaml(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        for _ in 0..3 {
            let s = nbm_testkit::random::state_at_speed(&mut rng, &model.layout().coordinate_layout, 2.0..10.0);
            oracle::energy_is_conserved(&model, &s, 1e-8)
                .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        }
    }
}

/// One way of breaking a valid descriptor, each against a different rule.
#[derive(Clone, Copy, Debug)]
enum Breakage {
    NegativeEntry,
    MotorColumn,
    RaggedRow,
    TwoBendingStations,
    AdditionalWithoutMain,
    EmptyBranch,
    MvePastChain,
    TooFewRows,
    UnknownKey,
    NegativeInertia,
    NonClosingProfile,
}

const BREAKAGES: [Breakage; 11] = [
    Breakage::NegativeEntry,
    Breakage::MotorColumn,
    Breakage::RaggedRow,
    Breakage::TwoBendingStations,
    Breakage::AdditionalWithoutMain,
    Breakage::EmptyBranch,
    Breakage::MvePastChain,
    Breakage::TooFewRows,
    Breakage::UnknownKey,
    Breakage::NegativeInertia,
    Breakage::NonClosingProfile,
];

/// A random descriptor, broken in one way or (`None`) left valid. The structure is written from
/// its rows as text, so that any shape can be written.
fn descriptor(rng: &mut StdRng, breakage: Option<Breakage>) -> String {
    let mut structure = Structure::random(rng, BRANCHES);
    // Parameters for the valid structure: they are irrelevant to structural breakages, which the
    // loader reports before looking at parameters.
    let mut params = random_params(rng, &structure, Regime::Forced);
    let n = structure.branches();
    let j = rng.gen_range(1..=n);
    let mut rows: Vec<Vec<i64>> = structure
        .de
        .iter()
        .map(|r| r.iter().map(|&v| v as i64).collect())
        .collect();
    match breakage {
        None => {}
        Some(breakage) => breakage.apply(rng, j, &mut rows, &mut structure, &mut params),
    }
    let mut text = String::from("de:\n");
    for row in &rows {
        text.push_str(&format!("  - {row:?}\n"));
    }
    if let Some(mve) = &structure.mve {
        text.push_str("mve:\n");
        for row in mve {
            text.push_str(&format!("  - {row:?}\n"));
        }
    }
    text + &params
}

impl Breakage {
    fn apply(
        self,
        rng: &mut StdRng,
        j: usize,
        rows: &mut Vec<Vec<i64>>,
        structure: &mut Structure,
        params: &mut String,
    ) {
        let n = rows[0].len() - 1;
        match self {
            Breakage::NegativeEntry => rows[rng.gen_range(0..3)][j] = -rng.gen_range(1..5),
            Breakage::MotorColumn => rows[rng.gen_range(0..3)][0] += 1,
            Breakage::RaggedRow => {
                let r = rng.gen_range(0..rows.len());
                rows[r].pop();
            }
            Breakage::TwoBendingStations => {
                if rows.len() == 3 {
                    rows.push(vec![0; n + 1]);
                }
                rows[1][j] = rows[1][j].max(1);
                rows[3][j] = rng.gen_range(2..5);
            }
            Breakage::AdditionalWithoutMain => {
                rows[0][j] = rows[0][j].max(1);
                rows[1][j] = 0;
                rows[2][j] = rng.gen_range(1..4);
            }
            Breakage::EmptyBranch => rows.iter_mut().for_each(|r| r[j] = 0),
            Breakage::MvePastChain => {
                rows[1][j] = rows[1][j].max(1);
                rows[2][j] = rows[2][j].max(1);
                let mut mve = vec![vec![0; n + 1]; rows.len()];
                mve[2][j] = rows[1][j] + rng.gen_range(1..3);
                structure.mve = Some(
                    mve.iter()
                        .map(|r| r.iter().map(|&v| v as u32).collect())
                        .collect(),
                );
            }
            Breakage::TooFewRows => rows.truncate(rng.gen_range(1..3)),
            Breakage::UnknownKey => *params = params.replacen("  motor:", "  motors:", 1),
            Breakage::NegativeInertia => *params = params.replacen("inertia: ", "inertia: -", 1),
            Breakage::NonClosingProfile => {
                // Only profiles have angles to add up: make every cam a profile short by 10°.
                structure.de = rows
                    .iter()
                    .map(|r| r.iter().map(|&v| v as u32).collect())
                    .collect();
                if !structure.de[1].iter().any(|&m| m > 0) {
                    structure.de[1][j] = 1;
                    rows[1][j] = 1;
                }
                *params = random_params(rng, structure, Regime::Forced);
                *params = params
                .lines()
                .map(|line| match line.find("cam: ") {
                    Some(at) => format!(
                        "{}cam: {{ profile: [{{ rise: {{ law: cycloidal, angle_deg: 100, lift: 0.01 }} }}, \
                         {{ return: {{ law: cycloidal, angle_deg: 100 }} }}, {{ dwell: {{ angle_deg: 150 }} }}] }}",
                        &line[..at]
                    ),
                    None => line.to_string(),
                })
                .collect::<Vec<_>>()
                .join("\n");
                params.push('\n');
            }
        }
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn broken_descriptors_are_errors(seed in any::<u64>(), which in 0..BREAKAGES.len()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let text = descriptor(&mut rng, Some(BREAKAGES[which]));
        prop_assert!(
            DynamicModel::from_yaml(&text).is_err(),
            "{:?} was accepted:\n{text}", BREAKAGES[which]
        );
    }

    /// The control of `broken_descriptors_are_errors`: the same writer, nothing broken.
    #[test]
    fn unbroken_descriptors_load(seed in any::<u64>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let text = descriptor(&mut rng, None);
        prop_assert!(DynamicModel::from_yaml(&text).is_ok(), "{text}");
    }

    #[test]
    fn random_bytes_are_errors_not_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        prop_assert!(DynamicModel::from_yaml(&text).is_err());
    }

    /// Text made of the descriptor's own tokens reaches deeper into the loader than random bytes.
    #[test]
    fn token_soup_never_panics(tokens in proptest::collection::vec(0..TOKENS.len(), 0..120)) {
        let text: String = tokens.iter().map(|&t| TOKENS[t]).collect();
        let _ = DynamicModel::from_yaml(&text);
    }
}

const TOKENS: [&str; 24] = [
    "de:",
    "mve:",
    "params:",
    "\n",
    "  ",
    "- ",
    "[",
    "]",
    ", ",
    "0",
    "1",
    "2",
    "-1",
    "1.5",
    "{",
    "}",
    "motor: ",
    "inertia: ",
    "branch:",
    "main: ",
    "mass: ",
    "bending:",
    "~",
    ": ",
];
