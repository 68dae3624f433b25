//! Linear analysis of a model at a state: the state matrix, natural frequencies, damping ratios
//! and mode shapes.
//!
//! The state matrix is built from the analytic Jacobians at the actual acceleration: with
//! `x = (q, q̇)` and `q̈ = a(t, q, q̇)` defined by `r(t, q, q̇, q̈) = 0`,
//!
//! ```text
//! A = ∂f/∂x = | 0                      I                    |
//!             | −(∂r/∂q̈)⁻¹ ∂r/∂q      −(∂r/∂q̈)⁻¹ ∂r/∂q̇    |
//! ```
//!
//! Its eigenvalues come from nalgebra's real Schur decomposition of the matrix scaled and
//! balanced by powers of two, every iteration bounded ([`eigenvalues`]), and the mode shapes
//! from the same decomposition: the eigenvectors of its quasi-triangular factor by back
//! substitution, through its Schur vectors. For the lowest modes of a large model,
//! [`lowest_modes_shift_invert`] finds them without the whole decomposition.

mod eigen;
mod floquet;
mod lowest;
mod step_limit;
mod tracking;

use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{Complex, DMatrix, DVector, DefaultAllocator, Dim, OVector, U1};

use crate::integrate::State;
use crate::model::{JacobiansOf, System};
use crate::simulate::{coordinates_of, rigid_rotation, Finish, SimulationError};

use eigen::Decomposition;
pub use eigen::SCHUR_ITERATIONS_PER_ROW;
pub use floquet::{
    floquet, floquet_of_steady, monodromy, steady_run, steady_simulation, Floquet, FloquetOptions,
    Monodromy, Stability,
};
pub use lowest::lowest_modes_shift_invert;
pub use step_limit::{fixed_step_limit, StepBound, StepLimit, StepTooLarge};
pub use tracking::{mac, track_modes, Track};

/// Why an analysis could not be done.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The model gave a non-finite value at the state (the coordinate names where).
    #[error("the model is not finite at this state (coordinate {coordinate})")]
    NonFinite { coordinate: usize },
    /// `∂r/∂q̈` is singular (an inertia of zero).
    #[error("the inertia matrix ∂r/∂q̈ is singular")]
    SingularInertia,
    /// The eigenvalue iteration (the real Schur form) did not converge in `iterations`.
    #[error("the eigenvalues did not converge in {iterations} iterations")]
    NoConvergence { iterations: usize },
    /// The simulation the analysis needs failed.
    #[error("the simulation failed: {0}")]
    Simulation(#[from] SimulationError),
    /// The run to the steady state gave up: after `revolutions` revolutions the last two still
    /// differed by `deviation` of their range.
    #[error(
        "the simulation failed: no steady state after {revolutions} revolutions (the last two \
         differ by {deviation:.2e} of their range)"
    )]
    NotSteady { revolutions: usize, deviation: f64 },
    /// The simulation to analyse ended otherwise than in a steady state, as its finish says
    /// (`None`: it has not run).
    #[error("the simulation failed: the run has not reached a steady state ({0:?})")]
    UnsteadyFinish(Option<Finish>),
    /// The simulation to analyse has recorded no revolution.
    #[error("the simulation failed: no revolution recorded")]
    NoRevolution,
    #[error("invalid options: {0}")]
    InvalidOptions(&'static str),
}

/// The state matrix `A = ∂f/∂x` (2N × 2N) of `x′ = f(t, x)`, `x = (q, q̇)`, at a state.
pub fn state_matrix<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
) -> Result<DMatrix<f64>, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let dim = model.dim();
    let n = dim.value();
    let mut qdd = q.clone();
    model.acceleration(t, q, qd, &mut qdd);
    if let Some(coordinate) = qdd.iter().position(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite { coordinate });
    }
    let mut jacobians = JacobiansOf::zeros_in(dim);
    model.jacobians(t, q, qd, &qdd, &mut jacobians);
    let to_dense = |m: &nalgebra::OMatrix<f64, D, D>| DMatrix::from_fn(n, n, |i, j| m[(i, j)]);
    let inertia = to_dense(&jacobians.dr_dqdd);
    let mut rhs = DMatrix::zeros(n, 2 * n);
    rhs.columns_mut(0, n).copy_from(&to_dense(&jacobians.dr_dq));
    rhs.columns_mut(n, n)
        .copy_from(&to_dense(&jacobians.dr_dqd));
    if let Some(k) = rhs.iter().position(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite { coordinate: k % n });
    }
    let lower = inertia
        .lu()
        .solve(&rhs)
        .ok_or(AnalysisError::SingularInertia)?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    a.view_mut((n, 0), (n, 2 * n)).copy_from(&(-lower));
    Ok(a)
}

/// What kind of motion a mode is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// A vibration: a complex pair, reported once with `Im λ > 0`.
    Oscillatory,
    /// A real eigenvalue whose motion is not mostly a rigid rotation: an overdamped motion.
    Overdamped,
    /// A nonzero eigenvalue (real, or a slow pair) whose kinetic energy is mostly the shaft
    /// turning as a whole: the motor's speed relaxing against its drive law (the slope of a
    /// linear drive over the shaft's inertia), and at a frozen cam angle the cams' torque on
    /// the shaft's angle. It decays (Re λ < 0) or grows with the time constant `1/|Re λ|`
    /// ([`Mode::time_constant`]); it is no vibration of the mechanism, nor a free rotation.
    Drive,
    /// The free rotation of the whole shaft: eigenvalue 0 (within [`RIGID_BODY_EIGENVALUE`] of
    /// the largest |λ|).
    RigidBody,
}

/// How small an eigenvalue is, relative to the largest |λ|, to count as 0 (a rigid-body
/// rotation) rather than as one of the drive's poles: a free shaft's double zero is split by
/// about √ε of the scale, 1e-8, and the slowest drive in the examples lies at 6e-5.
pub const RIGID_BODY_EIGENVALUE: f64 = 1e-6;

/// One eigenvalue of the state matrix and its motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    pub eigenvalue: Complex<f64>,
    pub kind: ModeKind,
    /// The undamped natural frequency `|λ| / 2π` (Hz).
    pub frequency_hz: f64,
    /// `−Re λ / |λ|` (0 for `λ = 0`).
    pub damping_ratio: f64,
    /// The coordinates' part of the eigenvector, scaled so that its largest component is 1.
    pub shape: DVector<Complex<f64>>,
}

impl Mode {
    /// `1/|Re λ|` (s): the time in which the mode's amplitude decays (or grows) by the factor
    /// e; `None` where Re λ = 0.
    pub fn time_constant(&self) -> Option<f64> {
        (self.eigenvalue.re != 0.0).then(|| 1.0 / self.eigenvalue.re.abs())
    }
}

/// Every mode at one state: oscillatory modes by ascending frequency, then overdamped ones, the
/// drive's poles and the rigid-body rotations.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    pub modes: Vec<Mode>,
}

impl Modes {
    pub fn oscillatory(&self) -> impl Iterator<Item = &Mode> {
        self.modes
            .iter()
            .filter(|m| m.kind == ModeKind::Oscillatory)
    }

    pub fn rigid_body(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| m.kind == ModeKind::RigidBody)
    }

    /// The drive's poles ([`ModeKind::Drive`]).
    pub fn drive_poles(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| m.kind == ModeKind::Drive)
    }

    /// The main frequency (Hz): the lowest of the oscillatory modes.
    pub fn main_frequency(&self) -> Option<f64> {
        self.oscillatory().next().map(|m| m.frequency_hz)
    }
}

/// The modes of `model` linearized at a state.
///
/// A mode is rigid-body when its eigenvalue vanishes; a real one is the drive's when most of its
/// kinetic energy (by the model's own energy function, the mass-weighted measure) is a uniform
/// rotation of the shaft; the rest are oscillatory (complex pairs) or overdamped (real).
pub fn modes<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
) -> Result<Modes, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    modes_up_to(model, t, q, qd, None)
}

/// The `count` lowest oscillatory modes (with the rigid-body and overdamped ones below them):
/// [`modes`] without the cost of the fast modes' shapes.
pub fn lowest_modes<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
    count: usize,
) -> Result<Modes, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    modes_up_to(model, t, q, qd, Some(count))
}

fn modes_up_to<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    t: f64,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
    count: Option<usize>,
) -> Result<Modes, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let a = state_matrix(model, t, q, qd)?;
    let n = model.dim().value();
    let decomposition = Decomposition::new(&a)?;
    let eigenvalues = decomposition.eigenvalues();
    let scale = eigenvalues.iter().map(modulus).fold(0.0, f64::max);
    let classify = classifier(model, q, scale);
    // One of each complex pair and every real eigenvalue, from the slowest.
    let mut candidates: Vec<usize> = (0..eigenvalues.len())
        .filter(|&i| one_of_pair(&eigenvalues[i], scale))
        .collect();
    candidates.sort_by(|&x, &y| modulus(&eigenvalues[x]).total_cmp(&modulus(&eigenvalues[y])));
    let mut modes: Vec<Mode> = Vec::new();
    let mut done = 0;
    // With a count, the shapes are found in batches from the slowest mode on, each at least
    // twice the count, so that the fast modes' shapes are not looked for.
    while done < candidates.len() && !enough(&modes, count) {
        let batch = count
            .map_or(candidates.len(), |count| (2 * count + 8).max(done))
            .min(candidates.len() - done);
        let indices = &candidates[done..done + batch];
        for (&i, shape) in indices.iter().zip(decomposition.eigenvectors(indices, n)) {
            if enough(&modes, count) {
                break;
            }
            modes.push(classify(eigenvalues[i], shape));
        }
        done += batch;
    }
    Ok(Modes::ranked(modes))
}

/// Whether `modes` holds `count` oscillatory modes (never, without a count).
fn enough(modes: &[Mode], count: Option<usize>) -> bool {
    count.is_some_and(|count| {
        modes
            .iter()
            .filter(|m| m.kind == ModeKind::Oscillatory)
            .count()
            >= count
    })
}

/// Whether `eigenvalue` is reported as a mode: every real one (its imaginary part within 1e-9
/// of `scale`, the largest |λ|) and the `+i` one of each complex pair.
fn one_of_pair(eigenvalue: &Complex<f64>, scale: f64) -> bool {
    let tiny = 1e-9 * scale.max(f64::MIN_POSITIVE);
    eigenvalue.im > tiny || eigenvalue.im.abs() <= tiny
}

/// The mode of an eigenvalue and its shape at the state `q`, of the kind [`modes`] says, `scale`
/// being the largest |λ|.
fn classifier<'a, D: Dim, M: System<D> + ?Sized>(
    model: &'a M,
    q: &'a OVector<f64, D>,
    scale: f64,
) -> impl Fn(Complex<f64>, DVector<Complex<f64>>) -> Mode + 'a
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let coordinates = coordinates_of(model);
    let n = coordinates.len();
    let dim = model.dim();
    let at_rest = model.energy(q, &OVector::zeros_generic(dim, U1));
    let kinetic = move |v: &DVector<f64>| {
        let rates = OVector::from_iterator_generic(dim, U1, v.iter().copied());
        model.energy(q, &rates) - at_rest
    };
    let rigid = DVector::from_fn(n, |i, _| {
        if coordinates[i].is_shaft_angle() {
            1.0
        } else {
            0.0
        }
    });
    let rigid_share = move |shape: &DVector<Complex<f64>>| {
        let (re, im) = (shape.map(|c| c.re), shape.map(|c| c.im));
        let total = kinetic(&re) + kinetic(&im);
        let norm = kinetic(&rigid);
        // Polarization: ⟨v, r⟩ / ⟨r, r⟩ in the kinetic-energy inner product.
        let along =
            |v: &DVector<f64>| (kinetic(&(v + &rigid)) - kinetic(&(v - &rigid))) / (4.0 * norm);
        let (a_re, a_im) = (along(&re), along(&im));
        if total > 0.0 && norm > 0.0 {
            (a_re * a_re + a_im * a_im) * norm / total
        } else {
            0.0
        }
    };
    let tiny = 1e-9 * scale.max(f64::MIN_POSITIVE);
    // A free shaft's zero eigenvalue is double (its angle and its speed) and defective, so the
    // eigen solver splits it by about √ε of the scale: below this it cannot be told from 0.
    let zero = RIGID_BODY_EIGENVALUE * scale.max(f64::MIN_POSITIVE);
    move |eigenvalue, shape| {
        let norm = modulus(&eigenvalue);
        let real = eigenvalue.im.abs() <= tiny;
        let kind = if norm <= zero {
            ModeKind::RigidBody
        } else if rigid_share(&shape) > 0.5 {
            ModeKind::Drive
        } else if real {
            ModeKind::Overdamped
        } else {
            ModeKind::Oscillatory
        };
        Mode {
            eigenvalue,
            kind,
            frequency_hz: norm / core::f64::consts::TAU,
            damping_ratio: if norm > 0.0 {
                -eigenvalue.re / norm
            } else {
                0.0
            },
            shape,
        }
    }
}

impl Modes {
    /// Oscillatory modes by ascending frequency, then overdamped ones, the drive's poles and the
    /// rigid-body rotations.
    fn ranked(mut modes: Vec<Mode>) -> Modes {
        let rank = |m: &Mode| match m.kind {
            ModeKind::Oscillatory => 0,
            ModeKind::Overdamped => 1,
            ModeKind::Drive => 2,
            ModeKind::RigidBody => 3,
        };
        modes.sort_by(|x, y| {
            rank(x)
                .cmp(&rank(y))
                .then(x.frequency_hz.total_cmp(&y.frequency_hz))
        });
        Modes { modes }
    }
}

/// How many of the lowest oscillatory modes [`modes_over_revolution`] follows.
pub const MODES_OVER_REVOLUTION: usize = 12;

/// The state of a frozen cam angle: every shaft station (and the motor) at `angle` (rad)
/// turning at `speed` (rad/s), every deflection and its rate 0.
pub fn frozen_state<D: Dim, M: System<D> + ?Sized>(model: &M, angle: f64, speed: f64) -> State<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut state = rigid_rotation(model, speed);
    for (i, coordinate) in coordinates_of(model).iter().enumerate() {
        if coordinate.is_shaft_angle() {
            state.q[i] = angle;
        }
    }
    state
}

/// The lowest [`MODES_OVER_REVOLUTION`] oscillatory modes at `samples` frozen cam angles over one
/// revolution (`2π k / samples`), turning at `speed`: how the frequencies vary with the cams'
/// positions.
pub fn modes_over_revolution<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    speed: f64,
    samples: usize,
) -> Result<Vec<(f64, Modes)>, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if samples == 0 {
        return Err(AnalysisError::InvalidOptions(
            "at least one angle is needed",
        ));
    }
    (0..samples)
        .map(|k| {
            let angle = core::f64::consts::TAU * k as f64 / samples as f64;
            let state = frozen_state(model, angle, speed);
            lowest_modes(model, 0.0, &state.q, &state.qd, MODES_OVER_REVOLUTION).map(|m| (angle, m))
        })
        .collect()
}

/// `|c|`, without the std-only `Complex::norm`.
pub fn modulus(c: &Complex<f64>) -> f64 {
    libm::hypot(c.re, c.im)
}

/// The eigenvalues of a real matrix, by the real Schur form of its balanced version, in a
/// bounded number of iterations: at most [`SCHUR_ITERATIONS_PER_ROW`] a row, else
/// [`AnalysisError::NoConvergence`].
///
/// The matrix is first scaled by a power of two to a largest entry of order one (badly scaled
/// models, a mass of 1e-300, give entries of 1e300), then balanced (rows and columns scaled by
/// powers of two, a bounded number of sweeps). Both are exact similarities up to underflow, and
/// the eigenvalues are scaled back.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, AnalysisError> {
    Decomposition::new(a).map(|d| d.eigenvalues())
}
