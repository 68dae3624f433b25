//! nbm-runtime and the macro work without std: a standalone `#![no_std]` crate builds against
//! them, and none of the crates it depends on has its `std` feature turned on.

use std::path::Path;
use std::process::Command;

fn cargo(args: &[&str]) -> std::process::Output {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = root.join("target").join("nostd-check");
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
    assert!(
        !tree.contains("nbm-core"),
        "nbm-core (std only) is linked:\n{tree}"
    );
}
