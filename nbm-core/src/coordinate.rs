//! What a coordinate of an n-BM is: its subsystem, its branch and its place in that branch's
//! chain (docs/model.md, "Coordinates"). Its name is written from this, so that nothing has to
//! read a name back.

use core::fmt;

/// The subsystem a coordinate belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// `phi0`, the motor.
    Motor,
    /// `phi{j}[.i]`, an S1 shaft station.
    Station,
    /// `y{j}[.i]`, an S2 main mass.
    Main,
    /// `z{j}[.i]`, an S3 additional mass.
    Additional,
    /// `w{j}`, an S4 bending station.
    Bending,
}

impl Kind {
    /// The letters the names of this kind start with.
    pub const fn letter(self) -> &'static str {
        match self {
            Kind::Motor | Kind::Station => "phi",
            Kind::Main => "y",
            Kind::Additional => "z",
            Kind::Bending => "w",
        }
    }
}

/// One coordinate: where it sits in the model. Its `Display` is its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Coordinate {
    pub kind: Kind,
    /// The branch, from 1; 0 for the motor.
    pub branch: usize,
    /// The position, from 1, among the branch's coordinates of this kind, from the cam outwards.
    pub index: usize,
    /// How many coordinates of this kind the branch has; the name carries `index` only when
    /// there are several.
    pub count: usize,
}

impl Coordinate {
    /// `phi0`.
    pub const MOTOR: Coordinate = Coordinate {
        kind: Kind::Motor,
        branch: 0,
        index: 1,
        count: 1,
    };

    /// A coordinate of a model that is not an n-BM (a test system): a main mass of no branch
    /// and no chain, whose perturbation is its value and which no cam lifts. Its `Display` is no
    /// name of such a model.
    pub const PLAIN: Coordinate = Coordinate {
        kind: Kind::Main,
        branch: 0,
        index: 0,
        count: 0,
    };

    /// The name without its letters: `0` for `phi0`, `1.2` for `y1.2`, `2` for `z2`.
    pub fn suffix(self) -> impl fmt::Display {
        Suffix(self)
    }
}

struct Suffix(Coordinate);

impl fmt::Display for Suffix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Coordinate {
            branch,
            index,
            count,
            ..
        } = self.0;
        if count > 1 {
            write!(f, "{branch}.{index}")
        } else {
            write!(f, "{branch}")
        }
    }
}

impl fmt::Display for Coordinate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.kind.letter(), self.suffix())
    }
}

/// Coordinates as generated code builds them, through the runtime's re-export of this module.
#[cfg(feature = "tokens")]
mod literals {
    use proc_macro2::{Ident, Literal as Number, Span, TokenStream};
    use quote::quote;

    use super::{Coordinate, Kind};
    use crate::literal::Literal;

    impl Literal for Kind {
        fn literal(&self) -> TokenStream {
            let variant = Ident::new(&alloc::format!("{self:?}"), Span::call_site());
            quote! { ::nbm_runtime::coordinate::Kind::#variant }
        }
    }

    impl Literal for Coordinate {
        fn literal(&self) -> TokenStream {
            let kind = self.kind.literal();
            let [branch, index, count] =
                [self.branch, self.index, self.count].map(Number::usize_unsuffixed);
            quote! {
                ::nbm_runtime::coordinate::Coordinate {
                    kind: #kind,
                    branch: #branch,
                    index: #index,
                    count: #count,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn the_name_carries_the_index_only_in_a_chain_of_several() {
        let main = |index, count| Coordinate {
            kind: Kind::Main,
            branch: 1,
            index,
            count,
        };
        assert_eq!(Coordinate::MOTOR.to_string(), "phi0");
        assert_eq!(main(2, 2).to_string(), "y1.2");
        assert_eq!(main(1, 1).to_string(), "y1");
        assert_eq!(main(2, 2).suffix().to_string(), "1.2");
    }
}
