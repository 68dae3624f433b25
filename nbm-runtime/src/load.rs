//! Parameters from YAML at run time (`std`): the `params` schema, resolved by nbm-core against a
//! model's structure into the parameter records.

use std::string::{String, ToString};
use std::vec::Vec;

use nbm_core::params::ParamsSpec;
use nbm_core::values::{BendingStation, ResolvedParams};
use nbm_core::yaml::{self, SourceError};
use nbm_core::Layout;

use crate::params::{BendingParams, ParamError};

type ResolvedBending = nbm_core::values::BendingParams<Vec<BendingStation>>;

/// Why a model could not be loaded from YAML.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// The YAML is malformed or breaks a descriptor rule; every problem found, with its position,
    /// one a line.
    #[error("{}", lines(.0))]
    Source(Vec<SourceError>),
    /// A parameter value cannot be used.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The parameters do not fit the model's structure.
    #[error("{0}")]
    Structure(String),
}

fn lines(errors: &[SourceError]) -> String {
    let lines: Vec<String> = errors.iter().map(ToString::to_string).collect();
    lines.join("\n")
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

/// A chain's records (`what`: "main masses", "seats", ...) as the fixed-size array of a
/// generated model's parameters.
pub fn array<T: Clone, const K: usize>(values: &[T], what: &str) -> Result<[T; K], LoadError> {
    values
        .to_vec()
        .try_into()
        .map_err(|_| count_error(what, K, values.len()))
}

/// Parameters with `found` elements of a kind for a model with `expected` of them.
pub(crate) fn count_error(what: &str, expected: usize, found: usize) -> LoadError {
    LoadError::Structure(std::format!(
        "the parameters have {found} {what} for a model with {expected}"
    ))
}

/// The bending subsystem with the fixed number of stations of a generated model.
pub fn bending_params<const B: usize>(
    values: Option<&ResolvedBending>,
) -> Result<BendingParams<B>, LoadError> {
    let values = values.ok_or_else(|| {
        LoadError::Structure("the model bends but the parameters have no `bending`".to_string())
    })?;
    Ok(BendingParams {
        zeta: values.zeta,
        stations: array(&values.stations, "bending stations")?,
        shaft: values.shaft.clone(),
    })
}
