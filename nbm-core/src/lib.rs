//! nbm-core: everything about an n-BM descriptor that does not need a compiler.
//!
//! The pipeline is one module per stage:
//! `yaml` (text → DE, MVE and the `params` schema) → `validate` (DE/MVE rules → [`Layout`]) →
//! `params` (the `params` schema → [`ResolvedParams`]) → `ir` (the equations as sparse terms) →
//! `symbolic` (plain text and LaTeX). The macro and the runtime's `DynamicModel` both start from
//! here, so the rules and the equations exist once.
//!
//! ```
//! use nbm_core::ir::Ir;
//! use nbm_core::symbolic::{render, Format};
//! use nbm_core::yaml::{self, ParamsState};
//!
//! // The paper's Table 1 (a): two branches, each a shaft station and one follower.
//! let loaded = yaml::load("de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]").expect("a valid descriptor");
//! assert_eq!(loaded.layout.coordinates, ["phi0", "phi1", "phi2", "y1", "y2"]);
//! assert_eq!(loaded.params, ParamsState::Absent); // values come at run time
//!
//! let ir = Ir::new(loaded.layout, &loaded.contacts);
//! assert_eq!(ir.dof(), 5);
//! let text = render(&ir, Format::Text);
//! assert!(text.contains("y1"));
//!
//! // A broken rule is reported at its line and column, naming the entry and what is allowed.
//! let errors = yaml::load("de: [[1, 1], [0, 0], [0, 1]]").unwrap_err();
//! assert!(errors[0].to_string().starts_with("1:"), "{}", errors[0]);
//! ```
//!
//! [`limits`] holds every cap on a descriptor's size and every range of its values, and
//! [`file`](mod@file) the one reader of descriptor files (a regular file of bounded size).
//!
//! [`values`] holds the parameter records, the one definition of every element's parameters, and
//! [`coordinate`] what each coordinate is; without the `std` feature they are all there is (with
//! the cam laws and the beam the records name), for the no_std runtime.
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod beam;
pub mod coordinate;
pub mod law;
pub mod lift;
pub mod limits;
#[cfg(feature = "tokens")]
pub mod literal;
pub mod values;

#[cfg(feature = "std")]
pub mod error;
#[cfg(feature = "std")]
pub mod file;
#[cfg(feature = "std")]
pub mod ir;
#[cfg(feature = "std")]
pub mod layout;
#[cfg(feature = "std")]
pub mod params;
#[cfg(feature = "std")]
mod prescan;
#[cfg(feature = "std")]
pub mod symbolic;
#[cfg(feature = "std")]
pub mod validate;
#[cfg(feature = "std")]
pub mod yaml;

#[cfg(feature = "std")]
pub use error::{DescriptorError, Site};
#[cfg(feature = "std")]
pub use layout::{BranchLayout, Layout};
pub use values::ResolvedParams;
