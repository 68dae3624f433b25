//! What generated code reaches the runtime through. Not a public API: it changes with the macro.

pub use alloc::vec::Vec;
pub use nbm_core::values;

pub use crate::contact;

pub use crate::params::{
    bending, cam, damping_coefficient, finite, lash, non_negative, positive, seat, validate_drive,
    Bending,
};

#[cfg(feature = "std")]
pub use crate::load::{array, bending_params, load_params, resolve_params};
#[cfg(feature = "std")]
pub use nbm_core::{params::ParamsSpec, values::ResolvedParams};
#[cfg(feature = "std")]
pub use serde;

/// Items that exist only with `std` (YAML loading), so that the macro need not know the
/// runtime's features.
#[cfg(feature = "std")]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_std {
    ($($item:item)*) => { $($item)* };
}

#[cfg(not(feature = "std"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_std {
    ($($item:item)*) => {};
}

pub use crate::__with_std as with_std;
