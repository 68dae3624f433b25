//! What the workspace's tests, benchmarks and build scripts share. Nothing here is published: it
//! checks and measures nbm, it is not part of it.
//!
//! - [`alloc`]: a counting global allocator, to prove that code allocates nothing (always there,
//!   with no dependency, so that any test crate can install it).
//! - [`descriptors`] (feature `descriptors`): whole descriptors as YAML text, random valid ones
//!   and the benchmarks' typical n-BM; it needs only `rand`, so build scripts can use it.
//! - The feature `models` adds what needs nbm-runtime: [`models`], the test models compiled once
//!   for every test and benchmark; [`oracle`], checks of a model against independent truth;
//!   [`random`], random states to check it at; [`baseline`], the dense model the benchmarks
//!   compare against; [`handwritten`], the 16-BM written by hand, as an expert would without nbm.

pub mod alloc;
#[cfg(feature = "models")]
pub mod baseline;
#[cfg(feature = "descriptors")]
pub mod descriptors;
#[cfg(feature = "models")]
pub mod handwritten;
#[cfg(feature = "models")]
pub mod models;
#[cfg(feature = "models")]
pub mod oracle;
#[cfg(feature = "models")]
pub mod random;
