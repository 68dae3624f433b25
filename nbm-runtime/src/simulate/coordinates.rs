//! What each coordinate is, read from its name (the names are fixed by docs/model.md,
//! "Coordinates"), and the outputs of docs/model.md, "Outputs", derived from it.

use alloc::string::String;
use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use crate::model::System;

/// The subsystem a coordinate belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `phi0`, the motor.
    Motor,
    /// `phi{j}[.i]`, an S1 shaft station.
    Station,
    /// `y{j}[.i]`, an S2 main mass.
    Main,
    /// `z{j}[.i]`, an S3 additional mass.
    Additional,
    /// `w{j}`, an S4 bending station.
    Bending,
}

/// One coordinate: its name, subsystem, branch (0 for the motor) and the lift `h` of its branch's
/// cam, which normalizes the perturbations of followers.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    pub name: String,
    pub kind: Kind,
    pub branch: usize,
    /// The largest lift of the branch's cam (m); `None` for shaft coordinates and branches
    /// without a cam.
    pub lift: Option<f64>,
}

impl Coordinate {
    /// Reads a name of docs/model.md, "Coordinates"; `None` for a name that follows no rule (a
    /// model that is not an n-BM, such as a test system).
    pub fn parse(name: &str) -> Option<(Kind, usize)> {
        let (kind, rest) = if let Some(rest) = name.strip_prefix("phi") {
            (Kind::Station, rest)
        } else if let Some(rest) = name.strip_prefix('y') {
            (Kind::Main, rest)
        } else if let Some(rest) = name.strip_prefix('z') {
            (Kind::Additional, rest)
        } else if let Some(rest) = name.strip_prefix('w') {
            (Kind::Bending, rest)
        } else {
            return None;
        };
        let branch = rest.split('.').next()?.parse().ok()?;
        match (kind, branch) {
            (Kind::Station, 0) if rest == "0" => Some((Kind::Motor, 0)),
            (_, 0) => None,
            _ => Some((kind, branch)),
        }
    }

    /// Whether the coordinate is an absolute shaft angle (the motor or a station).
    pub fn is_shaft_angle(&self) -> bool {
        matches!(self.kind, Kind::Motor | Kind::Station)
    }
}

/// Every coordinate of a model. Names that follow no rule are taken as plain coordinates of
/// branch 0 (kind `Main`, no lift): their perturbation is their value.
pub fn coordinates_of<D: Dim, M: System<D> + ?Sized>(model: &M) -> Vec<Coordinate>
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
            let name = String::from(model.coordinate(i));
            let (kind, branch) = Coordinate::parse(&name).unwrap_or((Kind::Main, 0));
            let lift = match kind {
                Kind::Main | Kind::Additional => lift_of(branch),
                _ => None,
            };
            Coordinate {
                name,
                kind,
                branch,
                lift,
            }
        })
        .collect()
}

/// The dynamic perturbation of coordinate `i` (docs/model.md, "Outputs"): `φ_s − φ0` for a
/// station, the value itself for y, z and w; `None` for the motor, whose angle is the reference.
/// Given `q̇` instead of `q`, the rate of the perturbation.
pub fn perturbation<D: Dim>(
    coordinates: &[Coordinate],
    i: usize,
    q: &OVector<f64, D>,
) -> Option<f64>
where
    DefaultAllocator: Allocator<D>,
{
    match coordinates.get(i)?.kind {
        Kind::Motor => None,
        Kind::Station => Some(q[i] - q[0]),
        Kind::Main | Kind::Additional | Kind::Bending => Some(q[i]),
    }
}

/// The perturbation of a follower coordinate (y or z) divided by its cam's lift `h`.
pub fn normalized_perturbation<D: Dim>(
    coordinates: &[Coordinate],
    i: usize,
    q: &OVector<f64, D>,
) -> Option<f64>
where
    DefaultAllocator: Allocator<D>,
{
    let h = coordinates.get(i)?.lift?;
    Some(q[i] / h)
}
