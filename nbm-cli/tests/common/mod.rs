//! What the end-to-end tests of the `nbm` command share: the binary, the example models and a
//! scratch folder for each test.
// Each test binary uses a part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

pub const CAMSHAFT16: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/models/camshaft16.yaml"
);
pub const WEAK_SPRING: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/models/weak_spring.yaml"
);
pub const VALVE_BOUNCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/models/valve_bounce.yaml"
);

/// `nbm ARGS`, to be run.
pub fn command(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_nbm"));
    command.args(args);
    command
}

/// `nbm ARGS`, run to its end.
pub fn nbm(args: &[&str]) -> Output {
    command(args).output().expect("the nbm binary runs")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// An empty folder of this test's own, `nbm-<test binary>-<process>-<name>` under the system's
/// temporary one.
pub fn scratch(name: &str) -> PathBuf {
    let folder = std::env::temp_dir().join(format!(
        "nbm-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).expect("a temporary folder");
    folder
}
