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

    /// The SI unit of the coordinate as the CSV headers write it (docs/model.md, "Outputs"):
    /// `rad` for the motor and the stations, `m` for the deviations y, z and w. Its rate is in
    /// `<unit>_s`, its acceleration in `<unit>_s2`.
    pub fn unit(&self) -> &'static str {
        if self.is_shaft_angle() {
            "rad"
        } else {
            "m"
        }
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

/// Where a branch's cam and its valve sit among the coordinates: what its absolute valve lift
/// is computed from (docs/model.md, "Outputs").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Valve {
    /// The index of the cam in the order of `System::cams`.
    pub cam: usize,
    /// The branch, from 1.
    pub branch: usize,
    /// The coordinate the cam turns with: the branch's last station, or the last station
    /// before it in the series, or the motor (docs/model.md, "Descriptor").
    pub station: usize,
    /// The branch's outermost follower mass: the last additional mass where the branch has
    /// additional masses, else its last main mass.
    pub mass: usize,
}

/// The valve of every cam of a model, in cam order; a cam whose branch has no follower mass in
/// the coordinates (a model that is no n-BM) has none.
pub fn valves<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    coordinates: &[NamedCoordinate],
) -> Vec<Valve>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let last = |kind: Kind, branch: usize| {
        coordinates
            .iter()
            .rposition(|c| c.layout.kind == kind && c.layout.branch == branch)
    };
    model
        .cam_branches()
        .iter()
        .enumerate()
        .filter_map(|(cam, &branch)| {
            let station = cam_station(coordinates, branch);
            let mass = last(Kind::Additional, branch).or_else(|| last(Kind::Main, branch))?;
            Some(Valve {
                cam,
                branch,
                station,
                mass,
            })
        })
        .collect()
}

/// The absolute motion of a valve along its follower axis: the ideal lift `Π` of its cam plus
/// the mass's deviation from it (docs/model.md, "Equations of motion").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValveLift {
    /// `Π(φc) + q_v` (m).
    pub position: f64,
    /// `Π′ φ̇c + q̇_v` (m/s).
    pub velocity: f64,
    /// `Π′ φ̈c + Π″ φ̇c² + q̈_v` (m/s²).
    pub acceleration: f64,
}

impl Valve {
    /// The valve's absolute motion at the state `(q, q̇, q̈)`, with `cam` its cam's position
    /// function.
    pub fn lift<D: Dim>(
        &self,
        cam: &Cam,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
        qdd: &OVector<f64, D>,
    ) -> ValveLift
    where
        DefaultAllocator: Allocator<D>,
    {
        let (c, v) = (self.station, self.mass);
        let [position, velocity, acceleration] = ideal_motion(cam, q[c], qd[c], qdd[c]);
        ValveLift {
            position: position + q[v],
            velocity: velocity + qd[v],
            acceleration: acceleration + qdd[v],
        }
    }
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
