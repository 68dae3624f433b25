//! nbm-runtime and the macro work without std: a standalone `#![no_std]` crate builds against
//! them, none of the crates it depends on has its `std` feature turned on, and its stepping
//! functions (RK4 and generalized-α on a generated model) run: its own host test
//! (`nostd-check/tests/stepping.rs`) links the crate as built for firmware and checks that the
//! two integrators agree to generalized-α's second-order error and allocate nothing.

use std::path::Path;
use std::process::Command;

fn cargo(args: &[&str]) -> std::process::Output {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Beside the workspace's own build: in `CARGO_TARGET_DIR` when the caller set one.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), Into::into)
        .join("nostd-check");
    Command::new(env!("CARGO"))
        .args(args)
        .arg("--manifest-path")
        .arg(root.join("nostd-check").join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", target)
        .output()
        .expect("cargo runs")
}

#[test]
fn a_no_std_crate_builds_with_the_macro_and_runtime() {
    let build = cargo(&["build", "--quiet"]);
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );

    let tree = cargo(&[
        "tree",
        "--edges",
        "normal,features,no-proc-macro",
        "--prefix",
        "none",
    ]);
    assert!(
        tree.status.success(),
        "{}",
        String::from_utf8_lossy(&tree.stderr)
    );
    let tree = String::from_utf8_lossy(&tree.stdout);
    let with_std: Vec<&str> = tree
        .lines()
        .filter(|l| l.contains("feature \"std\""))
        .collect();
    assert!(with_std.is_empty(), "std is enabled by: {with_std:?}");
    // nbm-core is linked for its parameter records only: none of its descriptor machinery.
    for std_only in ["serde", "yaml"] {
        assert!(
            !tree.contains(std_only),
            "{std_only} (nbm-core's std part) is linked:\n{tree}"
        );
    }
}

#[test]
fn the_no_std_crate_steps_a_generated_model() {
    let test = cargo(&["test", "--quiet", "--test", "stepping"]);
    assert!(
        test.status.success(),
        "{}{}",
        String::from_utf8_lossy(&test.stdout),
        String::from_utf8_lossy(&test.stderr)
    );
    let stdout = String::from_utf8_lossy(&test.stdout);
    assert!(
        stdout.contains("test result: ok.") && !stdout.contains(" 0 passed"),
        "the stepping tests did not run:\n{stdout}"
    );
}
