//! The motor's drive torque M0(t, φ0, φ̇0) (docs/model.md, "Parameters"): the records are
//! nbm-core's, re-exported here where users look for them.

pub use nbm_core::values::{Drive, DriveLaw, Torque};

/// rpm to rad/s.
pub fn rad_per_s(rpm: f64) -> f64 {
    rpm * core::f64::consts::TAU / 60.0
}
