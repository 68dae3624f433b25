//! Contact laws and seats (docs/model.md, "Contact").
//!
//! The law of each cam and whether its branch is seated are part of the model's structure
//! ([`crate::Model::contact_laws`], [`crate::Model::switches`]). A bilateral contact transmits
//! its element's whole force. A unilateral element (a unilateral contact, a seat) transmits its
//! spring-damper force `c δ + b δ̇` while that is positive and the compression δ is, and nothing
//! otherwise: generated models and `DynamicModel` evaluate it through [`transmitted`], and gate
//! its terms in the matrices and Jacobians with [`engagement`]. The simulation driver locates
//! each change of engagement and restarts the integrator there.

pub use nbm_core::values::ContactLaw;

/// A unilateral element of a model.
#[cfg_attr(feature = "std", derive(serde::Serialize, serde::Deserialize))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Switch {
    /// The unilateral contact between cam `cam` (an index into the model's cams) and its
    /// follower.
    Contact { cam: usize },
    /// The seat under the last main mass of the branch of cam `cam`.
    Seat { cam: usize },
}

impl Switch {
    /// The index of the element's branch's cam.
    pub fn cam(self) -> usize {
        match self {
            Switch::Contact { cam } | Switch::Seat { cam } => cam,
        }
    }
}

/// A unilateral element's state at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Engagement {
    /// δ (m): the contact's `w − y₁ − L`, the seat's `position − P − y_R`; positive while
    /// compressed.
    pub compression: f64,
    /// δ̇ (m/s): positive while closing in.
    pub rate: f64,
    /// Its spring's force `c δ` (N).
    pub spring: f64,
    /// Its spring-damper force `c δ + b δ̇` (N), before the law.
    pub force: f64,
}

impl Engagement {
    /// What a model reports for an element it does not have.
    pub const NAN: Engagement = Engagement {
        compression: f64::NAN,
        rate: f64::NAN,
        spring: f64::NAN,
        force: f64::NAN,
    };

    /// Whether the element transmits force: compressed and pushing.
    pub fn engaged(&self) -> bool {
        engagement(self.spring, self.force) > 0.0
    }

    /// The force it transmits (N, never negative).
    pub fn transmitted(&self) -> f64 {
        transmitted(self.spring, self.force)
    }

    /// A continuous function of the state, positive exactly while the element is engaged: its
    /// zero crossings are the element's switches.
    pub fn margin(&self) -> f64 {
        self.spring.min(self.force)
    }

    /// The separation (m): how far the element is from touching, 0 while compressed.
    pub fn gap(&self) -> f64 {
        (-self.compression).max(0.0)
    }
}

/// The force a unilateral element with spring force `spring` (`c δ`) and spring-damper force
/// `force` (`c δ + b δ̇`) transmits: `force` while both are positive, else nothing.
#[inline(always)]
pub fn transmitted(spring: f64, force: f64) -> f64 {
    if spring > 0.0 && force > 0.0 {
        force
    } else {
        0.0
    }
}

/// 1 while a unilateral element transmits force (see [`transmitted`]), else 0: the factor of
/// its terms in the matrices and the Jacobians.
#[inline(always)]
pub fn engagement(spring: f64, force: f64) -> f64 {
    if spring > 0.0 && force > 0.0 {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unilateral_element_pushes_only_while_compressed_and_pushing() {
        let state = |compression: f64, force: f64| Engagement {
            compression,
            rate: 0.0,
            spring: 1e6 * compression,
            force,
        };
        // Compressed and pushing: the whole force.
        assert_eq!(state(1e-4, 120.0).transmitted(), 120.0);
        assert!(state(1e-4, 120.0).engaged());
        // Compressed but the damper would pull: clamped.
        assert_eq!(state(1e-4, -30.0).transmitted(), 0.0);
        // Apart, even while the damper pushes as the follower closes in.
        assert_eq!(state(-1e-4, 30.0).transmitted(), 0.0);
        assert_eq!(state(-2e-4, 30.0).gap(), 2e-4);
        assert_eq!(state(1e-4, 30.0).gap(), 0.0);
        for (compression, force) in [(1e-4, 120.0), (1e-4, -30.0), (-1e-4, 30.0), (0.0, 5.0)] {
            let s = state(compression, force);
            assert_eq!(s.margin() > 0.0, s.engaged(), "{s:?}");
            assert_eq!(
                engagement(s.spring, s.force),
                f64::from(u8::from(s.engaged()))
            );
        }
        assert!(Engagement::NAN.transmitted() == 0.0 && !Engagement::NAN.engaged());
    }
}
