//! The motor's drive torque M0(t, φ0, φ̇0) (SPEC §3).

use alloc::sync::Arc;
use core::fmt;

/// Drive torque and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Torque {
    pub value: f64,
    pub d_angle: f64,
    pub d_speed: f64,
}

/// User-supplied drive characteristics.
pub trait DriveLaw {
    fn torque(&self, t: f64, angle: f64, speed: f64) -> Torque;
}

/// The motor's torque characteristic.
#[derive(Clone)]
pub enum Drive {
    /// M = the constant.
    Constant(f64),
    /// M = torque + slope·(speed − φ̇0): the nominal torque at the nominal speed, rising as the
    /// motor is slowed down.
    Linear {
        torque: f64,
        speed: f64,
        slope: f64,
    },
    User(Arc<dyn DriveLaw + Send + Sync>),
}

impl Drive {
    /// The same characteristic run at another nominal speed (rad/s): a linear drive's speed is
    /// replaced, keeping its torque and slope; a constant or user drive is returned as it is.
    pub fn at_speed(&self, speed: f64) -> Drive {
        match self {
            Drive::Linear { torque, slope, .. } => Drive::Linear {
                torque: *torque,
                speed,
                slope: *slope,
            },
            other => other.clone(),
        }
    }

    #[inline]
    pub fn torque(&self, t: f64, angle: f64, speed: f64) -> Torque {
        match self {
            Drive::Constant(value) => Torque {
                value: *value,
                ..Torque::default()
            },
            Drive::Linear {
                torque,
                speed: nominal,
                slope,
            } => Torque {
                value: torque + slope * (nominal - speed),
                d_angle: 0.0,
                d_speed: -slope,
            },
            Drive::User(law) => law.torque(t, angle, speed),
        }
    }
}

impl fmt::Debug for Drive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Drive::Constant(value) => f.debug_tuple("Constant").field(value).finish(),
            Drive::Linear {
                torque,
                speed,
                slope,
            } => f
                .debug_struct("Linear")
                .field("torque", torque)
                .field("speed", speed)
                .field("slope", slope)
                .finish(),
            Drive::User(_) => f.write_str("User(..)"),
        }
    }
}
