//! Each coordinate as the simulation reports it: its name, what it is (from the model's
//! layout, docs/model.md, "Coordinates") and its cam's lift; and the outputs of docs/model.md,
//! "Outputs", derived from them.

use alloc::string::String;
use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use crate::coordinate::{Coordinate, Kind};
use crate::model::System;
use crate::position::Cam;

/// One coordinate with its name and the lift `h` of its branch's cam, which normalizes the
/// perturbations of followers.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedCoordinate {
    pub name: String,
    pub layout: Coordinate,
    /// The largest lift of the branch's cam (m); `None` for shaft coordinates and branches
    /// without a cam.
    pub lift: Option<f64>,
}

impl NamedCoordinate {
    /// Whether the coordinate is an absolute shaft angle (the motor or a station).
    pub fn is_shaft_angle(&self) -> bool {
        matches!(self.layout.kind, Kind::Motor | Kind::Station)
    }
}

/// Every coordinate of a model. Those of [`Coordinate::PLAIN`] layout (a model that is no n-BM)
/// are main masses of no branch: their perturbation is their value, and no cam lifts them.
pub fn coordinates_of<D: Dim, M: System<D> + ?Sized>(model: &M) -> Vec<NamedCoordinate>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let n = model.dim().value();
    let lift_of = |branch: usize| {
        model
            .cam_branches()
            .iter()
            .position(|&b| b == branch)
            .and_then(|cam| model.cams().get(cam))
            .map(|cam| cam.max_lift())
            .filter(|&h| h > 0.0)
    };
    (0..n)
        .map(|i| {
            let layout = model.coordinate_layout(i);
            let lift = match layout.kind {
                Kind::Main | Kind::Additional => lift_of(layout.branch),
                _ => None,
            };
            NamedCoordinate {
                name: String::from(model.coordinate(i)),
                layout,
                lift,
            }
        })
        .collect()
}

/// The coordinate of the shaft station that carries the cam of `branch` (docs/model.md,
/// "Equations of motion"): the branch's last station, else the last one before it along the
/// shaft, else the motor (0).
pub fn cam_station(coordinates: &[NamedCoordinate], branch: usize) -> usize {
    coordinates
        .iter()
        .rposition(|c| c.layout.kind == Kind::Station && c.layout.branch <= branch)
        .unwrap_or(0)
}

/// The motion a rigid mechanism would give the follower of `cam` (docs/model.md, "Equations of
/// motion"): `[P, Ṗ, P̈]` with `P = Π(φc)`, `Ṗ = Π′ φ̇c`, `P̈ = Π′ φ̈c + Π″ φ̇c²`, from the cam
/// station's angle, speed and acceleration. A follower's absolute lift, speed and acceleration
/// are these plus its deviation y (or z, w) and its rates.
pub fn ideal_motion(cam: &Cam, angle: f64, speed: f64, acceleration: f64) -> [f64; 3] {
    let lift = cam.eval(angle);
    [
        lift.value,
        lift.d1 * speed,
        lift.d1 * acceleration + lift.d2 * speed * speed,
    ]
}

/// The dynamic perturbation of coordinate `i` (docs/model.md, "Outputs"): `φ_s − φ0` for a
/// station, the value itself for y, z and w; `None` for the motor, whose angle is the reference.
/// Given `q̇` instead of `q`, the rate of the perturbation.
pub fn perturbation<D: Dim>(
    coordinates: &[NamedCoordinate],
    i: usize,
    q: &OVector<f64, D>,
) -> Option<f64>
where
    DefaultAllocator: Allocator<D>,
{
    match coordinates.get(i)?.layout.kind {
        Kind::Motor => None,
        Kind::Station => Some(q[i] - q[0]),
        Kind::Main | Kind::Additional | Kind::Bending => Some(q[i]),
    }
}

/// The perturbation of a follower coordinate (y or z) divided by its cam's lift `h`.
pub fn normalized_perturbation<D: Dim>(
    coordinates: &[NamedCoordinate],
    i: usize,
    q: &OVector<f64, D>,
) -> Option<f64>
where
    DefaultAllocator: Allocator<D>,
{
    let h = coordinates.get(i)?.lift?;
    Some(q[i] / h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::position::PositionLaw;

    fn coordinate(kind: Kind, branch: usize) -> NamedCoordinate {
        NamedCoordinate {
            name: String::new(),
            layout: Coordinate {
                kind,
                branch,
                index: 1,
                count: 1,
            },
            lift: None,
        }
    }

    #[test]
    fn a_cam_sits_on_the_last_station_up_to_its_branch() {
        // phi0, phi1 (branch 1), phi3 (branch 3), y1, y2, y3: branch 2 has no station of its own.
        let coordinates = [
            coordinate(Kind::Motor, 0),
            coordinate(Kind::Station, 1),
            coordinate(Kind::Station, 3),
            coordinate(Kind::Main, 1),
            coordinate(Kind::Main, 2),
            coordinate(Kind::Main, 3),
        ];
        assert_eq!(cam_station(&coordinates, 1), 1);
        assert_eq!(cam_station(&coordinates, 2), 1);
        assert_eq!(cam_station(&coordinates, 3), 2);
        assert_eq!(cam_station(&coordinates[..1], 1), 0);
    }

    #[test]
    fn the_ideal_motion_follows_the_chain_rule() {
        let cam = Cam::new(&PositionLaw::Linear { ratio: 0.01 }, 0.0).unwrap();
        assert_eq!(ideal_motion(&cam, 2.0, 30.0, 5.0), [0.02, 0.3, 0.05]);
        let fourier = PositionLaw::Fourier {
            a0: 0.0,
            a: vec![0.002],
            b: vec![],
        };
        let cam = Cam::new(&fourier, 0.0).unwrap();
        let (angle, speed, acceleration) = (0.7_f64, 60.0, -40.0);
        let [lift, rate, second] = ideal_motion(&cam, angle, speed, acceleration);
        assert!((lift - 0.002 * angle.cos()).abs() < 1e-15);
        assert!((rate + 0.002 * angle.sin() * speed).abs() < 1e-12);
        let expected = -0.002 * angle.sin() * acceleration - 0.002 * angle.cos() * speed * speed;
        assert!((second - expected).abs() < 1e-12, "{second} {expected}");
    }
}
