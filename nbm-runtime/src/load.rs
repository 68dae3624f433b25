//! Parameters from YAML at run time (`std`): the `params` schema, resolved by nbm-core against a
//! model's structure, turned into the runtime's parameter records.

use std::fmt;
use std::string::{String, ToString};
use std::vec::Vec;

use nalgebra::DMatrix;
use nbm_core::params::ParamsSpec;
use nbm_core::values::{
    AdditionalValues, BendingStationValues, BendingValues, CamValues, DampingValue, DriveValue,
    LawName, MainValues, MotorValues, PositionValue, ResolvedParams, SegmentValue, ShaftValue,
    StationValues, SupportKindValue,
};
use nbm_core::yaml::{self, SourceError};
use nbm_core::Layout;

use crate::beam::{Beam, Support, SupportKind};
use crate::drive::Drive;
use crate::params::{
    AdditionalParams, BendingParams, BendingStation, CamParams, ClosingParams, Damping, MainParams,
    MotorParams, ParamError, Shaft, StationParams,
};
use crate::position::{Law, PositionLaw, Segment};

/// Why a model could not be loaded from YAML.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// The YAML is malformed or breaks a descriptor rule; every problem found, with its position.
    Source(Vec<SourceError>),
    /// A parameter value cannot be used.
    Param(ParamError),
    /// The parameters do not fit the model's structure.
    Structure(String),
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::Source(errors) => {
                for (k, e) in errors.iter().enumerate() {
                    if k > 0 {
                        f.write_str("\n")?;
                    }
                    write!(f, "{e}")?;
                }
                Ok(())
            }
            LoadError::Param(e) => write!(f, "{e}"),
            LoadError::Structure(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for LoadError {}

impl From<ParamError> for LoadError {
    fn from(e: ParamError) -> Self {
        LoadError::Param(e)
    }
}

fn layout_of(descriptor: &str) -> Result<Layout, LoadError> {
    yaml::load(descriptor)
        .map(|loaded| loaded.layout)
        .map_err(LoadError::Source)
}

/// Every parameter, from a bare `params` mapping or a whole descriptor, for the model whose
/// structure `descriptor` (its DE and MVE as YAML) gives.
pub fn load_params(source: &str, descriptor: &str) -> Result<ResolvedParams, LoadError> {
    let layout = layout_of(descriptor)?;
    yaml::load_params(source, &layout).map_err(LoadError::Source)
}

/// Resolves an already deserialized `params` mapping against a model's structure.
pub fn resolve_params(spec: &ParamsSpec, descriptor: &str) -> Result<ResolvedParams, LoadError> {
    let layout = layout_of(descriptor)?;
    nbm_core::params::resolve(spec, &layout).map_err(|e| {
        let messages: Vec<String> = e
            .invalid
            .iter()
            .chain(&e.missing)
            .map(|d| d.message.clone())
            .collect();
        LoadError::Structure(messages.join("; "))
    })
}

/// A fixed-size array of records converted from resolved values.
pub fn array<'a, T, U: From<&'a T>, const K: usize>(values: &'a [T]) -> Result<[U; K], LoadError> {
    let found = values.len();
    values
        .iter()
        .map(U::from)
        .collect::<Vec<U>>()
        .try_into()
        .map_err(|_| LoadError::Structure(std::format!("expected {K} elements, found {found}")))
}

fn damping(value: DampingValue) -> Damping {
    match value {
        DampingValue::Zeta(z) => Damping::Zeta(z),
        DampingValue::Coefficient(b) => Damping::Coefficient(b),
    }
}

impl From<&MotorValues> for MotorParams {
    fn from(values: &MotorValues) -> Self {
        MotorParams {
            inertia: values.inertia,
            drive: match values.drive {
                DriveValue::Constant(m) => Drive::Constant(m),
                DriveValue::Linear {
                    torque,
                    speed,
                    slope,
                } => Drive::Linear {
                    torque,
                    speed,
                    slope,
                },
            },
        }
    }
}

impl From<&StationValues> for StationParams {
    fn from(values: &StationValues) -> Self {
        StationParams {
            inertia: values.inertia,
            stiffness: values.stiffness,
            damping: damping(values.damping),
        }
    }
}

impl From<&BendingStationValues> for BendingStation {
    fn from(values: &BendingStationValues) -> Self {
        BendingStation {
            mass: values.mass,
            at: values.at,
        }
    }
}

fn law(name: LawName) -> Law {
    match name {
        LawName::Cycloidal => Law::Cycloidal,
        LawName::Harmonic => Law::Harmonic,
        LawName::Poly345 => Law::Poly345,
        LawName::Poly4567 => Law::Poly4567,
        LawName::ModifiedSine => Law::ModifiedSine,
        LawName::ModifiedTrapezoid => Law::ModifiedTrapezoid,
    }
}

impl From<&CamValues> for CamParams {
    fn from(values: &CamValues) -> Self {
        let position = match &values.position {
            PositionValue::Profile(segments) => PositionLaw::Profile(
                segments
                    .iter()
                    .map(|s| match *s {
                        SegmentValue::Dwell { angle } => Segment::Dwell { angle },
                        SegmentValue::Rise {
                            law: name,
                            angle,
                            lift,
                        } => Segment::Rise {
                            law: law(name),
                            angle,
                            lift,
                        },
                        SegmentValue::Return { law: name, angle } => Segment::Return {
                            law: law(name),
                            angle,
                        },
                    })
                    .collect(),
            ),
            PositionValue::Table(samples) => PositionLaw::Table(samples.clone()),
            PositionValue::Fourier { a0, a, b } => PositionLaw::Fourier {
                a0: *a0,
                a: a.clone(),
                b: b.clone(),
            },
            PositionValue::Linear { ratio } => PositionLaw::Linear { ratio: *ratio },
        };
        CamParams {
            position,
            phase: values.phase,
        }
    }
}

impl From<&MainValues> for MainParams {
    fn from(values: &MainValues) -> Self {
        MainParams {
            mass: values.mass,
            stiffness: values.stiffness,
            damping: damping(values.damping),
            closing: ClosingParams {
                stiffness: values.closing.stiffness,
                damping: damping(values.closing.damping),
                force: values.closing.force,
            },
        }
    }
}

impl From<&AdditionalValues> for AdditionalParams {
    fn from(values: &AdditionalValues) -> Self {
        AdditionalParams {
            mass: values.mass,
            stiffness: values.stiffness,
            damping: damping(values.damping),
        }
    }
}

impl TryFrom<&ShaftValue> for Shaft {
    type Error = LoadError;

    fn try_from(value: &ShaftValue) -> Result<Self, LoadError> {
        Ok(match value {
            ShaftValue::Flexibility(rows) => {
                let size = rows.len();
                if rows.iter().any(|row| row.len() != size) {
                    return Err(LoadError::Structure(
                        "the bending flexibility matrix is not square".to_string(),
                    ));
                }
                Shaft::Flexibility(DMatrix::from_row_slice(size, size, &rows.concat()))
            }
            ShaftValue::Beam {
                length,
                ei,
                supports,
            } => Shaft::Beam(Beam {
                length: *length,
                ei: *ei,
                supports: supports
                    .iter()
                    .map(|s| Support {
                        at: s.at,
                        kind: match s.kind {
                            SupportKindValue::Pinned => SupportKind::Pinned,
                            SupportKindValue::Clamped => SupportKind::Clamped,
                        },
                    })
                    .collect(),
            }),
        })
    }
}

pub fn bending_params<const B: usize>(
    values: Option<&BendingValues>,
) -> Result<BendingParams<B>, LoadError> {
    let values = values.ok_or_else(|| {
        LoadError::Structure("the model bends but the parameters have no `bending`".to_string())
    })?;
    let stations = array(&values.stations)?;
    let shaft = Shaft::try_from(&values.shaft)?;
    Ok(BendingParams {
        zeta: values.zeta,
        stations,
        shaft,
    })
}
