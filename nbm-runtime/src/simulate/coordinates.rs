//! Each coordinate as the simulation reports it: its name, what it is (from the model's
//! layout, docs/model.md, "Coordinates") and its cam's lift; and the outputs of docs/model.md,
//! "Outputs", derived from them.

use alloc::string::String;
use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use crate::coordinate::{Coordinate, Kind};
use crate::model::System;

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
