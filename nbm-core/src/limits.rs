//! Every cap on the size of a descriptor and every range its values must lie in, in one place
//! (docs/model.md, "Limits").
//!
//! The caps bound what loading a descriptor may cost: each is checked before what it counts is
//! allocated, so that a hostile file is an error rather than a machine run out of memory or time.
//! The ranges keep every derived quantity (a damping from ζ, a natural frequency, a bending
//! influence coefficient) finite and the equations solvable in floating point. Both sit orders of
//! magnitude beyond any real machine: the paper's study case has 16 branches, 65 degrees of
//! freedom, masses of 0.1 kg to 10 kg and stiffnesses of 10⁴ to 10⁸ N/m.

/// The largest descriptor, in bytes (16 MiB): a 10⁴-branch descriptor with an override for every
/// branch is a few MB.
pub const MAX_DESCRIPTOR_BYTES: usize = 16 << 20;

/// The deepest nesting of YAML collections (lists and mappings). A descriptor needs at most 8
/// (`params`, `branches`, `3`, `main`, a list, an entry, `closing`, a value).
pub const MAX_NESTING_DEPTH: usize = 32;

/// The most elements of one kind one DE entry may count (stations, main or additional masses of
/// one branch). A real branch has a handful.
pub const MAX_ELEMENTS_PER_ENTRY: usize = 1_000;

/// The most branches (DE columns after the motor's). A real machine has tens; 10⁴ still loads.
pub const MAX_BRANCHES: usize = 50_000;

/// The most degrees of freedom a descriptor may give a model (N = 1 + n1 + n2 + n3 + n4).
pub const MAX_DEGREES_OF_FREEDOM: usize = 200_000;

/// The most segments of a cam profile (a real one has 4 to 10).
pub const MAX_PROFILE_SEGMENTS: usize = 1_000;

/// The most lift samples of a cam table (a real one has 360 to 3600).
pub const MAX_TABLE_POINTS: usize = 100_000;

/// The most cosine (or sine) terms of a Fourier cam (a real one has tens).
pub const MAX_FOURIER_TERMS: usize = 10_000;

/// The most supports of a bending beam (a real shaft has 2 to 10 bearings).
pub const MAX_BEAM_SUPPORTS: usize = 1_000;

/// The most errors one load reports: each is located in the text, and nobody reads more.
pub const MAX_REPORTED_ERRORS: usize = 20;

/// A closed range `min..=max` a parameter must lie in, with its unit for messages. `zero` says
/// whether 0 is allowed besides (an element that is absent: no damping, no closing spring).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// What lies in it, for messages ("a mass or inertia").
    pub quantity: &'static str,
    pub min: f64,
    pub max: f64,
    pub zero: bool,
    pub unit: &'static str,
}

impl Range {
    /// Whether `value` is in the range (NaN never is).
    pub fn contains(&self, value: f64) -> bool {
        (self.zero && value == 0.0) || (self.min..=self.max).contains(&value)
    }
}

/// Masses and inertias (kg, kg m²): a gram-scale follower is 10⁻³, a ship's flywheel 10⁵; below
/// 10⁻⁹ the eigenvalue balancing of the mass matrix cannot converge.
pub const MASS: Range = Range {
    quantity: "a mass or inertia",
    min: 1e-9,
    max: 1e6,
    zero: false,
    unit: "kg (kg m² for an inertia)",
};

/// Stiffnesses of springs, contacts, seats, closing springs and shaft segments (N/m, N m/rad);
/// 0 is no spring. Real ones are 10² to 10⁹.
pub const STIFFNESS: Range = Range {
    quantity: "a stiffness",
    min: 1e-6,
    max: 1e12,
    zero: true,
    unit: "N/m (N m/rad for a shaft)",
};

/// Damping coefficients b (N s/m, N m s/rad); 0 is undamped.
pub const DAMPING: Range = Range {
    quantity: "a damping coefficient b",
    min: 1e-9,
    max: 1e9,
    zero: true,
    unit: "N s/m (N m s/rad for a shaft)",
};

/// Damping factors ζ, and the modal ratio ζb; 0 is undamped, 1 critical. Below 10⁻⁹ the
/// damping computed from ζ would underflow.
pub const ZETA: Range = Range {
    quantity: "a damping factor ζ",
    min: 1e-9,
    max: 100.0,
    zero: true,
    unit: "(a ratio)",
};

/// Forces, closing preloads and drive torques, either sign (N, N m).
pub const FORCE: Range = Range {
    quantity: "a force or torque",
    min: -1e9,
    max: 1e9,
    zero: true,
    unit: "N (N m for a torque)",
};

/// Drive speeds (rad/s) and drive slopes (N m s/rad), either sign.
pub const DRIVE: Range = Range {
    quantity: "a drive speed or slope",
    min: -1e9,
    max: 1e9,
    zero: true,
    unit: "rad/s (N m s/rad for a slope)",
};

/// Lengths of a bending beam (m): a shaft is 10⁻² to 10 m long.
pub const LENGTH: Range = Range {
    quantity: "a beam length",
    min: 1e-6,
    max: 1e3,
    zero: false,
    unit: "m",
};

/// Bending stiffness EI of a beam (N m²): a 10 mm steel shaft has 10², a 1 m one 10¹⁰.
pub const BENDING_STIFFNESS: Range = Range {
    quantity: "a bending stiffness EI",
    min: 1e-3,
    max: 1e15,
    zero: false,
    unit: "N m²",
};

/// Positions along a beam and of seats, lifts and table or Fourier lift values (m), either sign.
pub const POSITION: Range = Range {
    quantity: "a position or lift",
    min: -1e3,
    max: 1e3,
    zero: true,
    unit: "m",
};

/// The lash of a unilateral contact (m): 0 (none) to a metre.
pub const LASH: Range = Range {
    quantity: "a lash",
    min: 0.0,
    max: 1.0,
    zero: true,
    unit: "m",
};

/// Angles: cam phases and profile segments (rad), and the same in degrees under `_deg` keys.
pub const ANGLE: Range = Range {
    quantity: "an angle",
    min: -1e4,
    max: 1e4,
    zero: true,
    unit: "rad (degrees under a `_deg` key)",
};

/// The ratio of a linear cam (m/rad), either sign.
pub const RATIO: Range = Range {
    quantity: "a linear cam ratio",
    min: -1e3,
    max: 1e3,
    zero: true,
    unit: "m/rad",
};

/// Entries of a flexibility matrix α (m/N), either sign.
pub const FLEXIBILITY: Range = Range {
    quantity: "a flexibility entry",
    min: -1e6,
    max: 1e6,
    zero: true,
    unit: "m/N",
};

/// The highest natural frequency √(c/m) of one element (rad/s, 10⁷ ≈ 1.6 MHz): a valve train's
/// are a few kHz. Above it no integrator can step a revolution in a bounded number of steps.
pub const MAX_NATURAL_FREQUENCY: f64 = 1e7;
