//! Every method of every generated model of `build.rs`'s random descriptors agrees with
//! `DynamicModel` loaded from the same text, at random states, to 1e-12 relative: the contact
//! force of every cam among them, and NaN on both for a cam out of range (`oracle::agree`).

use nbm_runtime::{DynamicModel, LoadError, Model};
use nbm_testkit::oracle::{self, Generated};
use rand::rngs::StdRng;
use rand::SeedableRng;

const STATES: usize = 20;

/// Compares one generated model with `DynamicModel` and counts its cams, or says where they
/// differ.
type Comparison = fn() -> Result<usize, String>;

/// One entry of `MODELS`: the model compiled from `file` (in OUT_DIR), checked by `compare`.
macro_rules! conform {
    ($model:ident, $seed:expr, $file:expr) => {
        ($seed, || {
            compare::<{ $model::DOF }, $model>(
                $model::from_yaml,
                include_str!(concat!(env!("OUT_DIR"), "/", $file)),
                $seed,
            )
        })
    };
}

include!(concat!(env!("OUT_DIR"), "/models.rs"));

fn compare<const N: usize, M: Model<N>>(
    from_yaml: fn(&str) -> Result<M, LoadError>,
    descriptor: &str,
    seed: u64,
) -> Result<usize, String> {
    let generated = from_yaml(descriptor).map_err(|e| format!("generated: {e}"))?;
    let dynamic = DynamicModel::from_yaml(descriptor).map_err(|e| format!("dynamic: {e}"))?;
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..STATES {
        let s = nbm_testkit::random::state(&mut rng, &dynamic.layout().coordinate_layout);
        oracle::agree(&Generated(&generated), &dynamic, &s, 1e-12)
            .map_err(|e| format!("{e}\nat {s:?}"))?;
    }
    Ok(generated.cams().len())
}

#[test]
fn generated_models_agree_with_dynamic_model() {
    assert!(MODELS.len() >= 20, "only {} models", MODELS.len());
    let mut cams = 0;
    let mut failures = Vec::new();
    for (seed, compare) in MODELS {
        match compare() {
            Ok(count) => cams += count,
            Err(e) => failures.push(format!("seed {seed}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // The contact forces were compared: the models have cams, most of them several.
    assert!(
        cams >= 2 * MODELS.len(),
        "only {cams} cams in {} models",
        MODELS.len()
    );
}
