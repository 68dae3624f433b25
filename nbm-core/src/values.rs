//! Resolved parameter values: one record per element, in [`crate::Layout`] order, SI units,
//! angles in radians. This is what the `params` schema means once defaults, per-branch overrides
//! and the "a short list repeats its last entry" rule have been applied.

/// Damping of an elastic element: a damping factor ζ, or the coefficient b itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DampingValue {
    Zeta(f64),
    Coefficient(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub enum DriveValue {
    /// A constant torque M [N m].
    Constant(f64),
    /// `M = torque + slope (speed − φ̇0)`.
    Linear { torque: f64, speed: f64, slope: f64 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct MotorValues {
    pub inertia: f64,
    pub drive: DriveValue,
}

/// An S1 station and the shaft segment leading into it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationValues {
    pub inertia: f64,
    pub stiffness: f64,
    pub damping: DampingValue,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawName {
    Cycloidal,
    Harmonic,
    Poly345,
    Poly4567,
    ModifiedSine,
    ModifiedTrapezoid,
}

impl LawName {
    pub const ALL: [LawName; 6] = [
        LawName::Cycloidal,
        LawName::Harmonic,
        LawName::Poly345,
        LawName::Poly4567,
        LawName::ModifiedSine,
        LawName::ModifiedTrapezoid,
    ];

    /// The name used in descriptors.
    pub fn as_str(self) -> &'static str {
        match self {
            LawName::Cycloidal => "cycloidal",
            LawName::Harmonic => "harmonic",
            LawName::Poly345 => "poly345",
            LawName::Poly4567 => "poly4567",
            LawName::ModifiedSine => "modified_sine",
            LawName::ModifiedTrapezoid => "modified_trapezoid",
        }
    }
}

/// One segment of a cam profile; angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentValue {
    Dwell {
        angle: f64,
    },
    Rise {
        law: LawName,
        angle: f64,
        lift: f64,
    },
    /// Back to zero lift from the lift reached so far.
    Return {
        law: LawName,
        angle: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub enum PositionValue {
    Profile(Vec<SegmentValue>),
    /// Lift samples at uniform angles over one revolution, starting at angle 0.
    Table(Vec<f64>),
    Fourier {
        a0: f64,
        a: Vec<f64>,
        b: Vec<f64>,
    },
    /// `Π = ratio · φ`.
    Linear {
        ratio: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct CamValues {
    pub position: PositionValue,
    /// Phase in radians: `Π_j(φ) = profile(φ − phase)`.
    pub phase: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosingValues {
    pub stiffness: f64,
    pub damping: DampingValue,
    /// Constant force g [N] (preload plus weight), acting against the lift.
    pub force: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MainValues {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: DampingValue,
    pub closing: ClosingValues,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdditionalValues {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: DampingValue,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportKindValue {
    Pinned,
    Clamped,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportValue {
    pub at: f64,
    pub kind: SupportKindValue,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ShaftValue {
    /// The flexibility matrix α [m/N], n4 × n4, row by row.
    Flexibility(Vec<Vec<f64>>),
    Beam {
        length: f64,
        ei: f64,
        supports: Vec<SupportValue>,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BendingStationValues {
    pub mass: f64,
    /// Axial position x [m].
    pub at: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct BendingValues {
    /// Modal damping ratio ζb of every bending mode.
    pub zeta: f64,
    /// One per bending station, in [`crate::Layout::bendings`] order.
    pub stations: Vec<BendingStationValues>,
    pub shaft: ShaftValue,
}

/// Every parameter of a model, in layout order.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedParams {
    pub motor: MotorValues,
    pub stations: Vec<StationValues>,
    pub cams: Vec<CamValues>,
    pub mains: Vec<MainValues>,
    pub additionals: Vec<AdditionalValues>,
    /// Present exactly when DE has four rows.
    pub bending: Option<BendingValues>,
}
