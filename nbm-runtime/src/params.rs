//! Parameter records (plain data, what users fill in: nbm-core's, re-exported) and their
//! validation (docs/model.md, "Parameters").
//!
//! Validation never panics: every unusable value comes back as a [`ParamError`] naming the
//! element by its coordinate and the parameter. The helpers allocate only to build an error.

use crate::beam::{modal_damping, BeamError};
use crate::drive::Drive;
use crate::position::{Cam, ProfileError};
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use nalgebra::{DMatrix, SMatrix};

pub use nbm_core::values::{
    AdditionalParams, BendingStation, CamParams, ClosingParams, Damping, MainParams, MotorParams,
    SeatParams, Shaft, StationParams,
};

use crate::contact::ContactLaw;

/// The bending subsystem of a model with B bending stations.
pub type BendingParams<const B: usize> = nbm_core::values::BendingParams<[BendingStation; B]>;

/// What is wrong with a parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    NotFinite(f64),
    /// Not positive, or not finite, where a positive finite value is needed.
    NotPositive(f64),
    /// Negative, or not finite, where a non-negative finite value is needed.
    Negative(f64),
    NotSymmetric,
    NotPositiveDefinite,
    WrongSize {
        expected: usize,
        found: usize,
    },
    Profile(ProfileError),
    Beam(BeamError),
    /// A lash given to a contact whose law has none.
    LashWithoutLaw {
        law: ContactLaw,
        lash: f64,
    },
}

/// A parameter that cannot be used, named by the element's coordinate (e.g. "y3", "phi2.1",
/// "w5", "phi0") and the parameter ("mass", "closing.stiffness", "cam", "flexibility", ...).
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub element: String,
    pub parameter: &'static str,
    pub problem: Problem,
}

impl ParamError {
    fn new(element: &str, parameter: &'static str, problem: Problem) -> ParamError {
        ParamError {
            element: element.to_string(),
            parameter,
            problem,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (element, parameter) = (&self.element, self.parameter);
        match &self.problem {
            Problem::NotFinite(value) => {
                write!(f, "{element}: {parameter} must be finite, got {value}")
            }
            Problem::NotPositive(value) => write!(
                f,
                "{element}: {parameter} must be positive and finite, got {value}"
            ),
            Problem::Negative(value) => write!(
                f,
                "{element}: {parameter} must be non-negative and finite, got {value}"
            ),
            Problem::NotSymmetric => write!(f, "{element}: {parameter} is not symmetric"),
            Problem::NotPositiveDefinite => {
                write!(f, "{element}: {parameter} is not positive definite")
            }
            Problem::WrongSize { expected, found } => write!(
                f,
                "{element}: {parameter} must be {expected}×{expected}, found a dimension of {found}"
            ),
            Problem::Profile(error) => write!(f, "{element}: {parameter}: {error}"),
            Problem::Beam(error) => write!(f, "{element}: {parameter}: {error}"),
            Problem::LashWithoutLaw { law, lash } => write!(
                f,
                "{element}: {parameter} is {lash}, but a {} contact has no lash (only a \
                 unilateral one does)",
                law.as_str()
            ),
        }
    }
}

impl core::error::Error for ParamError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match &self.problem {
            Problem::Profile(error) => Some(error),
            Problem::Beam(error) => Some(error),
            _ => None,
        }
    }
}

/// `value` if it is > 0 and finite.
#[inline]
pub fn positive(value: f64, element: &str, parameter: &'static str) -> Result<f64, ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(
            element,
            parameter,
            Problem::NotPositive(value),
        ))
    }
}

/// `value` if it is >= 0 and finite.
#[inline]
pub fn non_negative(value: f64, element: &str, parameter: &'static str) -> Result<f64, ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(
            element,
            parameter,
            Problem::Negative(value),
        ))
    }
}

/// `value` if it is finite.
#[inline]
pub fn finite(value: f64, element: &str, parameter: &'static str) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::new(
            element,
            parameter,
            Problem::NotFinite(value),
        ))
    }
}

/// The damping coefficient b of an element of `stiffness` acting on `inertia`: b itself, or
/// 2ζ√(inertia·stiffness). Both ζ and b must be >= 0 and finite; `stiffness` and `inertia` are
/// expected to be validated already (a product that is not a finite non-negative number is
/// reported against `parameter` as NotFinite of the resulting b).
#[inline]
pub fn damping_coefficient(
    damping: Damping,
    stiffness: f64,
    inertia: f64,
    element: &str,
    parameter: &'static str,
) -> Result<f64, ParamError> {
    match damping {
        Damping::Coefficient(b) => non_negative(b, element, parameter),
        Damping::Zeta(zeta) => {
            let zeta = non_negative(zeta, element, parameter)?;
            if zeta == 0.0 {
                return Ok(0.0);
            }
            finite(
                2.0 * zeta * libm::sqrt(inertia * stiffness),
                element,
                parameter,
            )
        }
    }
}

/// Every number of the drive is finite (user drives are taken as they are).
pub fn validate_drive(drive: &Drive, element: &str) -> Result<(), ParamError> {
    match *drive {
        Drive::Constant(torque) => finite(torque, element, "drive").map(drop),
        Drive::Linear {
            torque,
            speed,
            slope,
        } => {
            finite(torque, element, "drive.torque")?;
            finite(speed, element, "drive.speed")?;
            finite(slope, element, "drive.slope")?;
            Ok(())
        }
        Drive::User(_) => Ok(()),
    }
}

/// The validated cam of a branch: a finite phase ("cam.phase") and a usable position law
/// ("cam", as [`Problem::Profile`]).
pub fn cam(params: &CamParams, element: &str) -> Result<Cam, ParamError> {
    let phase = finite(params.phase, element, "cam.phase")?;
    Cam::new(&params.position, phase)
        .map_err(|error| ParamError::new(element, "cam", Problem::Profile(error)))
}

/// Validated bending data for B stations.
#[derive(Clone, Debug, PartialEq)]
pub struct Bending<const B: usize> {
    pub masses: [f64; B],
    /// K = α⁻¹.
    pub stiffness: SMatrix<f64, B, B>,
    /// B = 2ζ M^½ (M^-½ K M^-½)^½ M^½.
    pub damping: SMatrix<f64, B, B>,
}

/// Validated bending data: masses (> 0), stiffness K = α⁻¹ and damping B (modal_damping), for B
/// stations named by `names` (e.g. ["w1","w2"]). See [`bending_matrices`].
pub fn bending<const B: usize>(
    params: &BendingParams<B>,
    names: [&str; B],
) -> Result<Bending<B>, ParamError> {
    let matrices = bending_matrices(&params.stations, &params.shaft, params.zeta, &names)?;
    let mut masses = [0.0; B];
    masses.copy_from_slice(&matrices.masses);
    Ok(Bending {
        masses,
        stiffness: to_static(&matrices.stiffness),
        damping: to_static(&matrices.damping),
    })
}

/// Validated bending data for any number of stations (see [`bending_matrices`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BendingMatrices {
    pub masses: Vec<f64>,
    /// K = α⁻¹.
    pub stiffness: DMatrix<f64>,
    /// B = 2ζ M^½ (M^-½ K M^-½)^½ M^½.
    pub damping: DMatrix<f64>,
}

/// Masses, stiffness K = α⁻¹ and damping B of any number of bending stations, named by `names`.
///
/// α comes from `Shaft::Flexibility` (must be square of the stations' number, finite, symmetric to
/// 1e-12 relative to its largest entry, positive definite) or `Shaft::Beam` (`Beam::flexibility` at
/// the stations' positions; a station on a support makes it singular). Errors that concern the
/// whole shaft are reported against the first station's name.
pub fn bending_matrices(
    stations: &[BendingStation],
    shaft: &Shaft,
    zeta: f64,
    names: &[&str],
) -> Result<BendingMatrices, ParamError> {
    let b = stations.len();
    let shaft_name = names.first().copied().unwrap_or("bending");
    let mut masses = Vec::with_capacity(b);
    for (station, name) in stations.iter().zip(names) {
        masses.push(positive(station.mass, name, "mass")?);
    }
    let zeta = non_negative(zeta, shaft_name, "zeta")?;

    let (alpha, parameter): (DMatrix<f64>, &str) = match shaft {
        Shaft::Flexibility(alpha) => {
            for found in [alpha.nrows(), alpha.ncols()] {
                if found != b {
                    return Err(ParamError::new(
                        shaft_name,
                        "flexibility",
                        Problem::WrongSize { expected: b, found },
                    ));
                }
            }
            (alpha.clone(), "flexibility")
        }
        Shaft::Beam(beam) => {
            // Checked here because the beam's own error could not say which station it was.
            for (station, name) in stations.iter().zip(names) {
                finite(station.at, name, "at")?;
            }
            let positions: Vec<f64> = stations.iter().map(|station| station.at).collect();
            let alpha = beam.flexibility(&positions).map_err(|error| {
                let name = match error {
                    BeamError::StationOutsideBeam { index, .. } => {
                        names.get(index).copied().unwrap_or(shaft_name)
                    }
                    _ => shaft_name,
                };
                ParamError::new(name, "beam", Problem::Beam(error))
            })?;
            (alpha, "beam flexibility")
        }
    };

    let mut largest = 0.0_f64;
    for (index, value) in alpha.iter().enumerate() {
        if !value.is_finite() {
            let row = index % b.max(1);
            return Err(ParamError::new(
                names.get(row).copied().unwrap_or(shaft_name),
                parameter,
                Problem::NotFinite(*value),
            ));
        }
        largest = largest.max(libm::fabs(*value));
    }
    for (i, name) in names.iter().enumerate().take(b) {
        for j in i + 1..b {
            if libm::fabs(alpha[(i, j)] - alpha[(j, i)]) > 1e-12 * largest {
                return Err(ParamError::new(name, parameter, Problem::NotSymmetric));
            }
        }
    }
    let alpha = (&alpha + alpha.transpose()) * 0.5;
    if let Some(row) = first_bad_pivot(&alpha) {
        let name = names.get(row).copied().unwrap_or(shaft_name);
        return Err(ParamError::new(
            name,
            parameter,
            Problem::NotPositiveDefinite,
        ));
    }
    let not_definite = || ParamError::new(shaft_name, parameter, Problem::NotPositiveDefinite);
    let inverse = alpha.cholesky().ok_or_else(not_definite)?.inverse();
    let stiffness = (&inverse + inverse.transpose()) * 0.5;
    let damping = modal_damping(&stiffness, &masses, zeta);
    Ok(BendingMatrices {
        masses,
        stiffness,
        damping,
    })
}

/// The B×B matrix held in `matrix`; an entry it lacks (a size checked elsewhere) reads as NaN.
fn to_static<const B: usize>(matrix: &DMatrix<f64>) -> SMatrix<f64, B, B> {
    SMatrix::from_fn(|i, j| matrix.get((i, j)).copied().unwrap_or(f64::NAN))
}

/// The row at which the Cholesky factorization of a symmetric matrix meets a pivot that is not
/// positive, or below 1e-12 of the largest diagonal entry (numerically singular: its inverse would
/// be noise). None for a well positive definite matrix.
fn first_bad_pivot(matrix: &DMatrix<f64>) -> Option<usize> {
    let b = matrix.nrows();
    let largest = matrix.diagonal().iter().fold(0.0_f64, |max, d| max.max(*d));
    let mut lower = DMatrix::<f64>::zeros(b, b);
    for j in 0..b {
        let pivot = matrix[(j, j)] - (0..j).map(|k| lower[(j, k)] * lower[(j, k)]).sum::<f64>();
        if pivot <= 1e-12 * largest {
            return Some(j);
        }
        let root = libm::sqrt(pivot);
        lower[(j, j)] = root;
        for i in j + 1..b {
            let dot: f64 = (0..j).map(|k| lower[(i, k)] * lower[(j, k)]).sum();
            lower[(i, j)] = (matrix[(i, j)] - dot) / root;
        }
    }
    None
}

/// The lash of a cam's contact under `law` (m, "cam.lash"): finite and ≥ 0 for a unilateral
/// contact, 0 for a bilateral one.
pub fn lash(params: &CamParams, law: ContactLaw, element: &str) -> Result<f64, ParamError> {
    let lash = non_negative(params.lash, element, "cam.lash")?;
    match law {
        ContactLaw::Unilateral => Ok(lash),
        ContactLaw::Bilateral if lash == 0.0 => Ok(0.0),
        ContactLaw::Bilateral => Err(ParamError::new(
            element,
            "cam.lash",
            Problem::LashWithoutLaw { law, lash },
        )),
    }
}

/// A validated seat: stiffness (≥ 0), damping coefficient (ζ on `mass`, the main mass it
/// stops) and position (finite), for the seat under the main mass `element`.
pub fn seat(params: &SeatParams, mass: f64, element: &str) -> Result<[f64; 3], ParamError> {
    let stiffness = non_negative(params.stiffness, element, "seat.stiffness")?;
    let damping = damping_coefficient(params.damping, stiffness, mass, element, "seat.damping")?;
    let position = finite(params.position, element, "seat.position")?;
    Ok([stiffness, damping, position])
}
