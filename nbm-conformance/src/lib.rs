//! Conformance of generated code to `DynamicModel` on descriptors nobody chose by hand.
//!
//! `build.rs` writes seeded random descriptors and a source file that compiles each with
//! `nbm_model!`; `tests/conformance.rs` includes it and compares every method of every model with
//! `DynamicModel` loaded from the same text. The crate has no library code of its own.
