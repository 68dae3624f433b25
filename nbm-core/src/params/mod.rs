//! The `params` schema of docs/model.md, "YAML schema" (serde types) and its resolution into
//! [`ResolvedParams`](crate::values::ResolvedParams).
//!
//! The schema types mirror the YAML as written: every value is optional, so that a value left
//! unset is reported by [`resolve()`] as *missing* (naming the element) rather than failing to parse,
//! and every mapping denies unknown keys. Alternatives that exclude each other (`zeta` | `b`,
//! `angle` | `angle_deg`, the cam's position functions, …) are separate optional keys, checked by
//! [`resolve()`], so that each is reported at its own key.
//!
//! Defaults and overrides: `branch` applies to every branch and `branches.<j>` to branch j. For a
//! chain (`shaft`, `main`, `additional`), both are expanded to the chain's length (a mapping is
//! every element's entry; a list gives entry i to element i and repeats its last entry), then
//! merged entry by entry and key by key, the override winning. Keys that only make sense together
//! merge as a group: `zeta`/`b`, `angle`/`angle_deg`, `phase`/`phase_deg`, and a cam's position
//! function (an override naming a law replaces the default's law, one naming only a phase keeps it).
//!
//! [`spec`] is the schema, [`resolve()`] applies the rules above to it, and the bending subsystem's
//! part of the resolution is in its own file. The contact structure ([`contact_structure`]: the
//! contact laws, the seats) is resolved apart: it shapes the equations, so a model is built with
//! it even when its values are to be given at run time. A cam's lift table file is read and
//! checked where its cam is resolved (`table`), from the descriptor's folder ([`resolve_in`]).

mod bending;
mod contact;
mod ranges;
pub mod resolve;
pub mod spec;
mod table;

pub use contact::contact_structure;
pub use resolve::{resolve, resolve_in, ResolveError};
pub use spec::*;
pub use table::lift_table_files;
