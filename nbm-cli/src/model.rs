//! Reading a descriptor file: the model for the numeric commands, the structure alone for the
//! symbolic one; every error with the file in front of its position.

use std::path::Path;

use nbm_core::file::read_descriptor;

use nbm_core::yaml::SourceError;
use nbm_runtime::simulate::Duration;
use nbm_runtime::{ContactLaw, DynamicModel, LoadError};

use crate::Failure;

/// The text of the descriptor at `path` (a regular file of bounded size).
pub fn read(path: &str) -> Result<String, Failure> {
    read_descriptor(Path::new(path)).map_err(|e| Failure::Usage(e.to_string()))
}

/// The whole model (every parameter given) of the descriptor at `path`, every contact under
/// `contact` when given (`--contact`).
pub fn load(path: &str, contact: Option<ContactLaw>) -> Result<DynamicModel, Failure> {
    DynamicModel::from_yaml_in(&read(path)?, Path::new(path).parent(), contact)
        .map_err(|e| load_error(path, e))
}

/// The help of `--contact`, the same for every command that runs a model.
pub const CONTACT_DOC: &str =
    "Overrides the contact law of every branch with a cam: bilateral (the \
                           follower is held on its cam) or unilateral (it lifts off, flies and \
                           lands; docs/model.md, \"Contact\")";

/// A descriptor's errors with the file in front of each position.
pub fn load_error(path: &str, error: LoadError) -> Failure {
    match error {
        LoadError::Source(errors) => source_errors(path, &errors),
        other => Failure::Usage(format!("{path}: {other}")),
    }
}

pub fn source_errors(path: &str, errors: &[SourceError]) -> Failure {
    Failure::Usage(
        errors
            .iter()
            .map(|e| format!("{path}:{e}"))
            .collect::<Vec<_>>()
            .join("; "),
    )
}

/// What `DynamicModel::at_rpm` means for the user, in the help of every command that runs at a
/// speed.
pub const AT_RPM: &str = "A command that runs the model at R rpm moves a linear drive \
                          characteristic's nominal speed to R (its torque and slope kept); a \
                          constant drive torque is kept as it is.";

pub use nbm_runtime::drive::rad_per_s;

/// `--revs K`, or `--steady` (which clap keeps from coming with an explicit `--revs`).
pub fn duration(revolutions: f64, steady: bool) -> Duration {
    if steady {
        Duration::steady_state()
    } else {
        Duration::Revolutions(revolutions)
    }
}
