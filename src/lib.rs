//! The `nbm` package at the workspace root owns the examples, the integration tests and the
//! benchmarks. Its library holds what they share: the oracles that check a model against
//! independent truth, random states and parameters to check it at, and the dense baseline the
//! benchmarks compare against.

pub mod baseline;
pub mod descriptors;
pub mod handwritten;
pub mod models;
pub mod oracle;
pub mod random;
