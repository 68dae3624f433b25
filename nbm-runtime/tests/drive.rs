//! Drive torques and their partial derivatives.

use nbm_runtime::params::validate_drive;
use nbm_runtime::{Drive, DriveLaw, Torque};
use std::sync::Arc;

#[test]
fn constant_drive() {
    let drive = Drive::Constant(10.0);
    assert_eq!(
        drive.torque(3.0, 1.0, 60.0),
        Torque {
            value: 10.0,
            d_angle: 0.0,
            d_speed: 0.0
        }
    );
    assert_eq!(format!("{drive:?}"), "Constant(10.0)");
}

#[test]
fn linear_characteristic_and_its_derivatives() {
    let drive = Drive::Linear {
        torque: 40.0,
        speed: 62.832,
        slope: 5.0,
    };
    // The nominal torque at the nominal speed, more below it, less above it.
    assert_eq!(drive.torque(0.0, 0.0, 62.832).value, 40.0);
    assert!((drive.torque(0.0, 0.0, 60.832).value - 50.0).abs() < 1e-12);
    assert!((drive.torque(0.0, 0.0, 64.832).value - 30.0).abs() < 1e-12);
    let delta = 1e-4;
    for speed in [0.0, 30.0, 62.832, 100.0] {
        for angle in [-1.0, 0.0, 7.0] {
            let here = drive.torque(0.5, angle, speed);
            let d_speed = (drive.torque(0.5, angle, speed + delta).value
                - drive.torque(0.5, angle, speed - delta).value)
                / (2.0 * delta);
            let d_angle = (drive.torque(0.5, angle + delta, speed).value
                - drive.torque(0.5, angle - delta, speed).value)
                / (2.0 * delta);
            assert!((here.d_speed - d_speed).abs() < 1e-8);
            assert!((here.d_angle - d_angle).abs() < 1e-8);
            assert_eq!(here.d_speed, -5.0);
        }
    }
}

struct Ramp;

impl DriveLaw for Ramp {
    fn torque(&self, t: f64, angle: f64, speed: f64) -> Torque {
        Torque {
            value: t + 2.0 * angle - speed,
            d_angle: 2.0,
            d_speed: -1.0,
        }
    }
}

#[test]
fn user_drive_gets_time_angle_and_speed() {
    let drive = Drive::User(Arc::new(Ramp));
    assert_eq!(drive.torque(1.0, 2.0, 3.0).value, 2.0);
    assert_eq!(drive.torque(1.0, 2.0, 3.0).d_angle, 2.0);
    assert_eq!(format!("{drive:?}"), "User(..)");
    assert!(validate_drive(&drive, "phi0").is_ok());
}
