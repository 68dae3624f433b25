//! The `params` schema as written (docs/model.md, "YAML schema"): serde types in which every
//! value is optional and every mapping denies unknown keys.

use std::collections::BTreeMap;
use std::fmt;
use std::marker::PhantomData;

use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{self, Deserialize, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};

/// The `params` mapping as written.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `params` mapping (keys `motor`, `branch`, `branches`, `bending`)"
)]
pub struct ParamsSpec {
    pub motor: Option<MotorSpec>,
    /// Defaults for every branch.
    pub branch: Option<BranchSpec>,
    /// Per-branch overrides by branch number (1..=n). Kept signed so that a key out of range is
    /// reported by [`resolve`](super::resolve()) with the range, rather than as a type error.
    #[serde(default)]
    pub branches: BTreeMap<i64, BranchSpec>,
    /// Only with a 4-row DE.
    pub bending: Option<BendingSpec>,
}

/// A value for every element of a chain, or a list with entry i for element i (a list shorter
/// than the chain repeats its last entry).
#[derive(Clone, Debug, PartialEq)]
pub enum OneOrList<T> {
    One(T),
    List(Vec<T>),
}

impl<T> OneOrList<T> {
    /// The entry for chain element `i` (0-based) and, for a list, its index in the list.
    pub(super) fn entry(&self, i: usize) -> Option<(&T, Option<usize>)> {
        match self {
            OneOrList::One(value) => Some((value, None)),
            OneOrList::List(list) => {
                let k = i.min(list.len().checked_sub(1)?);
                list.get(k).map(|value| (value, Some(k)))
            }
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrList<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OneOrListVisitor<T>(PhantomData<T>);

        // The node's own kind decides: a sequence is the list, anything else is the one value
        // (handed to `T` so that a wrong kind is reported by what `T` expects).
        impl<'de, T: Deserialize<'de>> Visitor<'de> for OneOrListVisitor<T> {
            type Value = OneOrList<T>;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a value for every element, or a list of values (one per element)")
            }

            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::deserialize(SeqAccessDeserializer::new(seq)).map(OneOrList::List)
            }

            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(OneOrList::One)
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrList::One)
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrList::One)
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrList::One)
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrList::One)
            }
        }

        deserializer.deserialize_any(OneOrListVisitor(PhantomData))
    }
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `motor` mapping (keys `inertia`, `drive`)"
)]
pub struct MotorSpec {
    pub inertia: Option<f64>,
    pub drive: Option<DriveSpec>,
}

/// `{ constant: M }` or `{ linear: { torque, speed, slope } }`.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `drive` mapping: `{ constant: M }` or `{ linear: { torque, speed, slope } }`"
)]
pub struct DriveSpec {
    pub constant: Option<f64>,
    pub linear: Option<LinearDriveSpec>,
}

/// `M = torque + slope (speed − φ̇0)`.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `linear` drive mapping (keys `torque`, `speed`, `slope`)"
)]
pub struct LinearDriveSpec {
    pub torque: Option<f64>,
    pub speed: Option<f64>,
    pub slope: Option<f64>,
}

/// The defaults of every branch (`branch`) or one branch's overrides (`branches.<j>`).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a branch mapping (keys `shaft`, `cam`, `main`, `additional`, `contact`)"
)]
pub struct BranchSpec {
    pub shaft: Option<OneOrList<ShaftSpec>>,
    pub cam: Option<CamSpec>,
    pub main: Option<OneOrList<MainSpec>>,
    pub additional: Option<OneOrList<AdditionalSpec>>,
    /// The contact law of the branch's cam (bilateral when not given).
    pub contact: Option<ContactSpec>,
}

/// A contact law: its name ([`ContactLaw::as_str`]), or `{ unilateral: { lash: L } }`.
///
/// [`ContactLaw::as_str`]: crate::values::ContactLaw::as_str
#[derive(Clone, Debug, PartialEq)]
pub enum ContactSpec {
    Name(String),
    Unilateral(UnilateralSpec),
}

impl<'de> Deserialize<'de> for ContactSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ContactVisitor;

        // By hand rather than untagged, so that a wrong value is reported at itself, with
        // what was expected.
        impl<'de> Visitor<'de> for ContactVisitor {
            type Value = ContactSpec;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a contact law: `bilateral`, `unilateral` or `{ unilateral: { lash: L } }`",
                )
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(ContactSpec::Name(v.to_string()))
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                match map.next_key::<String>()?.as_deref() {
                    Some("unilateral") => {}
                    Some(other) => return Err(de::Error::unknown_field(other, &["unilateral"])),
                    None => return Err(de::Error::invalid_length(0, &self)),
                }
                let spec = map.next_value::<UnilateralSpec>()?;
                match map.next_key::<String>()? {
                    None => Ok(ContactSpec::Unilateral(spec)),
                    Some(_) => Err(de::Error::invalid_length(2, &self)),
                }
            }
        }

        deserializer.deserialize_any(ContactVisitor)
    }
}

/// The unilateral law's values.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, expecting = "a `unilateral` mapping (key `lash`)")]
pub struct UnilateralSpec {
    /// Defaults to 0 (m).
    pub lash: Option<f64>,
}

/// The seat of a branch's last main mass.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `seat` mapping (keys `stiffness`, `zeta` or `b`, `position`)"
)]
pub struct SeatSpec {
    pub stiffness: Option<f64>,
    pub zeta: Option<f64>,
    pub b: Option<f64>,
    /// Defaults to 0 (m).
    pub position: Option<f64>,
}

/// An S1 station and the shaft segment leading into it.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `shaft` mapping (keys `inertia`, `stiffness`, `zeta` or `b`)"
)]
pub struct ShaftSpec {
    pub inertia: Option<f64>,
    pub stiffness: Option<f64>,
    pub zeta: Option<f64>,
    pub b: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `main` mapping (keys `mass`, `stiffness`, `zeta` or `b`, `closing`, `seat`)"
)]
pub struct MainSpec {
    pub mass: Option<f64>,
    pub stiffness: Option<f64>,
    pub zeta: Option<f64>,
    pub b: Option<f64>,
    /// Omitted everywhere: no closing spring (stiffness, damping and force 0).
    pub closing: Option<ClosingSpec>,
    /// Only for the branch's last main mass; omitted: no seat.
    pub seat: Option<SeatSpec>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `closing` mapping (keys `stiffness`, `zeta` or `b`, `force`)"
)]
pub struct ClosingSpec {
    pub stiffness: Option<f64>,
    pub zeta: Option<f64>,
    pub b: Option<f64>,
    /// Defaults to 0.
    pub force: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an `additional` mapping (keys `mass`, `stiffness`, `zeta` or `b`)"
)]
pub struct AdditionalSpec {
    pub mass: Option<f64>,
    pub stiffness: Option<f64>,
    pub zeta: Option<f64>,
    pub b: Option<f64>,
}

/// A cam: exactly one position function (`profile`, `table`, `fourier`, `linear`) and a phase
/// (`phase` in radians or `phase_deg`; 0 when neither is given).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `cam` mapping (one of `profile`, `table`, `fourier`, `linear`, and `phase` or \
                 `phase_deg`)"
)]
pub struct CamSpec {
    pub profile: Option<Vec<SegmentSpec>>,
    /// Lift samples at uniform angles over one revolution, starting at angle 0, written as a
    /// plain list (`table: [0.0, 0.001, …]`), or a lift table file.
    pub table: Option<TableSpec>,
    pub fourier: Option<FourierSpec>,
    pub linear: Option<LinearCamSpec>,
    pub phase: Option<f64>,
    pub phase_deg: Option<f64>,
}

/// A `table`: lift samples at uniform angles, or a file of measured points.
#[derive(Clone, Debug, PartialEq)]
pub enum TableSpec {
    Samples(Vec<f64>),
    File(TableFileSpec),
}

impl<'de> Deserialize<'de> for TableSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TableVisitor;

        // The node's own kind decides, so that an error inside either form is reported there.
        impl<'de> Visitor<'de> for TableVisitor {
            type Value = TableSpec;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a `table`: a list of lift samples, or `{ file, angle, lift, smoothing }`",
                )
            }

            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::deserialize(SeqAccessDeserializer::new(seq)).map(TableSpec::Samples)
            }

            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                TableFileSpec::deserialize(MapAccessDeserializer::new(map)).map(TableSpec::File)
            }
        }

        deserializer.deserialize_any(TableVisitor)
    }
}

/// A lift table file: two columns, angle and lift, in the units `angle` (`deg`, the default, or
/// `rad`) and `lift` (`m`, the default, or `mm`); the path is relative to the descriptor's
/// folder. Without `smoothing` the law passes through every point.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a lift table file mapping (keys `file`, `angle`, `lift`, `smoothing`)"
)]
pub struct TableFileSpec {
    pub file: Option<String>,
    pub angle: Option<String>,
    pub lift: Option<String>,
    pub smoothing: Option<SmoothingSpec>,
}

/// A least-squares fit on `knots` uniformly spaced knots instead of interpolation.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, expecting = "a `smoothing` mapping (key `knots`)")]
pub struct SmoothingSpec {
    /// Signed, so that a negative count is reported by the rule rather than as a type error.
    pub knots: Option<i64>,
}

/// One segment of a profile: exactly one of `dwell`, `rise`, `return`.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a profile segment: `{ dwell: { angle_deg } }`, `{ rise: { law, angle_deg, lift } }` \
                 or `{ return: { law, angle_deg } }`"
)]
pub struct SegmentSpec {
    pub dwell: Option<DwellSpec>,
    pub rise: Option<RiseSpec>,
    pub r#return: Option<ReturnSpec>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `dwell` mapping (key `angle` or `angle_deg`)"
)]
pub struct DwellSpec {
    pub angle: Option<f64>,
    pub angle_deg: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `rise` mapping (keys `law`, `angle` or `angle_deg`, `lift`)"
)]
pub struct RiseSpec {
    /// A name of [`Law::as_str`](crate::values::Law::as_str).
    pub law: Option<String>,
    pub angle: Option<f64>,
    pub angle_deg: Option<f64>,
    pub lift: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `return` mapping (keys `law`, `angle` or `angle_deg`)"
)]
pub struct ReturnSpec {
    pub law: Option<String>,
    pub angle: Option<f64>,
    pub angle_deg: Option<f64>,
}

/// `a0 + Σ a[k−1] cos kφ + b[k−1] sin kφ`; every key defaults to zero (no terms).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `fourier` mapping (keys `a0`, `a`, `b`)"
)]
pub struct FourierSpec {
    pub a0: Option<f64>,
    #[serde(default)]
    pub a: Vec<f64>,
    #[serde(default)]
    pub b: Vec<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `linear` cam mapping (key `ratio`)"
)]
pub struct LinearCamSpec {
    pub ratio: Option<f64>,
}

/// Bending (S4): the stations, the shaft (exactly one of `beam`, `flexibility`) and the modal
/// damping ratio `zeta` (0 when not given).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `bending` mapping (keys `zeta`, `stations`, and `beam` or `flexibility`)"
)]
pub struct BendingSpec {
    pub zeta: Option<f64>,
    pub stations: Option<BendingStationsSpec>,
    pub beam: Option<BeamSpec>,
    /// n4 × n4, row by row [m/N].
    pub flexibility: Option<Vec<Vec<f64>>>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `stations` mapping (keys `at`, `mass`)"
)]
pub struct BendingStationsSpec {
    /// One axial position per bending station, in branch order.
    pub at: Option<Vec<f64>>,
    pub mass: Option<OneOrList<f64>>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a `beam` mapping (keys `length`, `EI`, `supports`)"
)]
pub struct BeamSpec {
    pub length: Option<f64>,
    #[serde(rename = "EI")]
    pub ei: Option<f64>,
    pub supports: Option<Vec<SupportSpec>>,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a support mapping (keys `at`, `kind`)"
)]
pub struct SupportSpec {
    pub at: Option<f64>,
    /// `pinned` or `clamped`.
    pub kind: Option<String>,
}
