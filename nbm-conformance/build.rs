//! Writes seeded random descriptors (the test kit's generator) and a source file that compiles
//! each with `nbm_model!`, so that the tests compare generated code with `DynamicModel` on models
//! nobody chose by hand.
//!
//! `NBM_CONFORMANCE_SEED` (default 0) shifts the seeds; `NBM_CONFORMANCE_MODELS` (default 24)
//! sets how many models are written.

use std::fmt::Write;
use std::path::PathBuf;

use rand::rngs::StdRng;
use rand::SeedableRng;

use nbm_testkit::descriptors::{random_params, Regime, Structure};

/// Most models are small; every eighth is large enough (17 to 24 branches) that the emitter
/// splits its methods into parts.
fn branches(k: u64) -> std::ops::RangeInclusive<usize> {
    if k % 8 == 7 {
        17..=24
    } else {
        1..=8
    }
}

fn main() {
    println!("cargo:rerun-if-env-changed=NBM_CONFORMANCE_SEED");
    println!("cargo:rerun-if-env-changed=NBM_CONFORMANCE_MODELS");
    let number = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let first_seed = number("NBM_CONFORMANCE_SEED", 0);
    let models = number("NBM_CONFORMANCE_MODELS", 24);
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));

    let mut source =
        String::from("// Written by build.rs: one generated model per random descriptor.\n");
    let mut list = String::new();
    for k in 0..models {
        let seed = first_seed + k;
        let mut rng = StdRng::seed_from_u64(seed);
        let structure = Structure::random(&mut rng, branches(k));
        let regime = if k % 4 == 3 {
            Regime::Conservative
        } else {
            Regime::Forced
        };
        let descriptor = format!(
            "{}{}",
            structure.yaml(),
            random_params(&mut rng, &structure, regime)
        );
        let file = format!("random_{seed}.yaml");
        std::fs::write(out.join(&file), &descriptor).expect("OUT_DIR is writable");

        let matrix = |rows: &[Vec<u32>]| {
            let rows: Vec<String> = rows.iter().map(|r| format!("{r:?}")).collect();
            format!("[{}]", rows.join(", "))
        };
        let mve = structure
            .mve
            .as_ref()
            .map(|m| format!(", mve: {}", matrix(m)))
            .unwrap_or_default();
        let _ = writeln!(
            source,
            "nbm_runtime::nbm_model! {{ pub struct Random{seed} {{ de: {}{mve} }} }}",
            matrix(&structure.de)
        );
        let _ = writeln!(list, "    conform!(Random{seed}, {seed}, \"{file}\"),");
    }
    let _ = writeln!(
        source,
        "\n/// Every model: its seed and its comparison with `DynamicModel`.\nconst MODELS: &[(u64, Comparison)] = &[\n{list}];"
    );
    std::fs::write(out.join("models.rs"), source).expect("OUT_DIR is writable");
}
