//! Contact laws (docs/model.md, "Contact"): what the contact element between a cam and its
//! follower transmits of its own spring-damper force, and where that changes.
//!
//! The law of each cam is part of the model's structure ([`crate::Model::contact_laws`]).
//! Generated models and `DynamicModel` route every use of a contact element's force through
//! [`transmitted`]; the simulation driver turns each law's [`surfaces`] into events at which it
//! restarts the integrator.

pub use nbm_core::values::ContactLaw;

/// The force a contact element governed by `law` transmits when its spring-damper force is
/// `element_force` (N, positive in compression).
#[inline(always)]
pub fn transmitted(law: ContactLaw, element_force: f64) -> f64 {
    match law {
        ContactLaw::Bilateral => element_force,
    }
}

/// A switching surface of a contact law: a function of the contact element's state whose sign
/// changes are where the law moves from one branch of its force to another (the motion is not
/// smooth there, so the integrator restarts).
///
/// The only law so far, the bilateral one, never switches, so there is no surface yet: every
/// place that handles one is a `match surface {}`, which the compiler points at when a law
/// brings its first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {}

/// The switching surfaces of `law`. The bilateral law has none: a follower that would pull on
/// its cam is reported (the contact force crossing zero), not switched.
pub fn surfaces(law: ContactLaw) -> &'static [Surface] {
    match law {
        ContactLaw::Bilateral => &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bilateral_law_transmits_the_whole_force_and_never_switches() {
        for force in [-250.0, -0.0, 0.0, 1e-300, 3.5e3, f64::INFINITY] {
            let transmitted = transmitted(ContactLaw::Bilateral, force);
            assert_eq!(transmitted.to_bits(), force.to_bits(), "{force}");
        }
        assert!(transmitted(ContactLaw::Bilateral, f64::NAN).is_nan());
        assert!(surfaces(ContactLaw::Bilateral).is_empty());
    }
}
