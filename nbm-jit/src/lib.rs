//! Models known only at run time, at compiled speed.
//!
//! [`JitModel`] lowers the IR of a [`DynamicModel`](nbm_runtime::DynamicModel) to machine code
//! with Cranelift: the same IR that `nbm_model!` lowers to Rust, compiled in milliseconds while
//! the program runs. It implements [`System<Dyn>`](nbm_runtime::System), so every integrator,
//! the simulation driver, the analyses and the sweeps take it as they take `DynamicModel`,
//! which stays the portable reference and the oracle the tests hold it to.
//!
//! The code is produced only from the validated IR, never from user text. Its memory accesses are
//! all at offsets fixed when it is compiled, into vectors whose lengths every call checks first.
//! The parameter values are not compiled in: they are read at each call, so that one compiled
//! module serves every model of the same structure (each variant of a sweep, each thread).
//!
//! [`Engine`] is what tools hold: the JIT where it is built and compiles, else the interpreter
//! (`--no-jit`, a build without the `cranelift` feature, or a compilation failure, which it
//! reports in one line).
//!
//! ```
//! use nbm_jit::JitModel;
//! use nbm_runtime::nalgebra::DVector;
//! use nbm_runtime::{DynamicModel, System};
//!
//! let text = std::fs::read_to_string(concat!(
//!     env!("CARGO_MANIFEST_DIR"),
//!     "/../examples/models/camshaft16.yaml"
//! ))?;
//! let dynamic = DynamicModel::from_yaml(&text)?;
//! let jit = JitModel::compile(dynamic.clone())?;
//!
//! let q = DVector::from_fn(65, |i, _| 1e-6 * i as f64);
//! let qd = DVector::from_element(65, 60.0);
//! let (mut a, mut b) = (DVector::zeros(65), DVector::zeros(65));
//! System::acceleration(&jit, 0.0, &q, &qd, &mut a);
//! dynamic.acceleration(0.0, &q, &qd, &mut b);
//! assert!((&a - &b).amax() <= 1e-12 * b.amax());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#[cfg(feature = "cranelift")]
mod code;
mod engine;
#[cfg(feature = "cranelift")]
mod jit;
#[cfg(feature = "cranelift")]
mod lower;

pub use engine::Engine;
#[cfg(feature = "cranelift")]
pub use jit::JitModel;

/// Why a model could not be compiled.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum JitError {
    /// Cranelift could not compile the model on this machine.
    #[error("the JIT could not compile the model: {0}")]
    Compile(String),
    /// The model has more terms than straight-line code serves well: compiling would take
    /// longer than interpreting saves (a dense bending block of many stations).
    #[error(
        "the model has {terms} terms, more than the JIT compiles ({limit}): a dense bending \
         block of many stations"
    )]
    TooLarge { terms: usize, limit: usize },
    /// The model given to [`JitModel::with_model`] has another structure than the compiled one.
    #[error("the model's structure differs from the compiled one")]
    Structure,
}
