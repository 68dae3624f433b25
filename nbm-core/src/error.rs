//! Where a descriptor is wrong, and how: what every stage of the pipeline reports, and what the
//! front ends turn into a token span (the macro) or a line and column (YAML).

/// Where in a descriptor a problem is. Each front end maps a site to its own notion of location:
/// the macro to a token span, the YAML loader to a line and column.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Site {
    /// The descriptor as a whole (e.g. a missing `de`).
    Descriptor,
    /// The whole DE matrix.
    De,
    /// Row `row` (0-based) of DE.
    DeRow(usize),
    /// Entry `DE[row][col]` (0-based; column 0 is the motor).
    DeEntry { row: usize, col: usize },
    /// The whole MVE matrix.
    Mve,
    /// Row `row` of MVE.
    MveRow(usize),
    /// Entry `MVE[row][col]`.
    MveEntry { row: usize, col: usize },
    /// A node of the `params` mapping, by its path of keys and list indices from `params`
    /// (e.g. `["branches", "2", "cam", "phase_deg"]`). An empty path is `params` itself.
    Params(Vec<String>),
}

/// A broken descriptor rule: where, and what is wrong in words a user can act on.
#[derive(Clone, Debug, PartialEq, Eq, Hash, thiserror::Error)]
#[error("{message}")]
pub struct DescriptorError {
    pub site: Site,
    pub message: String,
}

impl DescriptorError {
    pub fn new(site: Site, message: impl Into<String>) -> Self {
        DescriptorError {
            site,
            message: message.into(),
        }
    }
}
