//! nbm-core: everything about an n-BM descriptor that does not need a compiler.
//!
//! The pipeline is one module per stage:
//! `yaml` (text → [`Descriptor`]) → `validate` (DE/MVE rules → [`Layout`]) →
//! `params` (the `params` schema → [`ResolvedParams`]) → `ir` (the equations as sparse terms) →
//! `symbolic` (plain text and LaTeX). The macro and the runtime's `DynamicModel` both start from
//! here, so the rules and the equations exist once.

pub mod descriptor;
pub mod ir;
pub mod layout;
pub mod params;
pub mod symbolic;
pub mod validate;
pub mod values;
pub mod yaml;

pub use descriptor::{Descriptor, DescriptorError, Site};
pub use layout::{BranchLayout, Layout};
pub use values::ResolvedParams;
