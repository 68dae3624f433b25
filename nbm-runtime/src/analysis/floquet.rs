//! Floquet analysis of the steady periodic motion: the monodromy matrix from the variational
//! equations over one revolution, with the analytic Jacobians, and its multipliers.

use alloc::vec::Vec;

use nalgebra::allocator::Allocator;
use nalgebra::{Complex, DMatrix, DefaultAllocator, Dim, OVector, U1};

use super::{eigenvalues, modulus, state_matrix, AnalysisError};
use crate::integrate::{default_atol, Dopri5, Dopri5Options, Integrator, State};
use crate::model::{JacobiansOf, System};
use crate::simulate::{
    rigid_rotation, Duration, Finish, Simulation, SimulationError, SimulationOptions,
};

/// Options of [`floquet`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloquetOptions {
    /// Relative tolerance of the run to the steady state (DOPRI5).
    pub rtol: f64,
    /// How close to periodic that run must come (see [`Duration::SteadyState`]).
    pub steady_tolerance: f64,
    pub max_revolutions: usize,
    /// Fixed RK4 steps over the revolution for the variational equations: at least this many,
    /// and enough to keep `h |λ|max ≤ 2` for the stiffest mode at the start of the revolution.
    pub min_steps: usize,
    /// A multiplier counts as outside the unit circle beyond `1 + margin`.
    pub margin: f64,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        FloquetOptions {
            rtol: 1e-8,
            steady_tolerance: 1e-4,
            max_revolutions: 400,
            min_steps: 400,
            margin: 1e-6,
        }
    }
}

/// The verdict on the periodic motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stability {
    /// Every multiplier but the trivial one lies inside the unit circle (up to the margin).
    Stable,
    Unstable,
    /// A follower leaves its cam during the revolution, at motor angle `angle` (where its
    /// contact force first crosses zero; the sample of the smallest force when the crossing lies
    /// outside the revolution), its contact force falling to `force` at `force_angle`: the
    /// model's contact is bilateral, so the linear analysis of its motion says nothing about the
    /// real mechanism.
    NotApplicable {
        branch: usize,
        angle: f64,
        force: f64,
        force_angle: f64,
    },
}

/// The Floquet multipliers of one revolution of the steady motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Floquet {
    /// Every multiplier, by descending modulus.
    pub multipliers: Vec<Complex<f64>>,
    /// The multiplier of the free shaft rotation (the one closest to 1): a shift along the
    /// periodic orbit neither grows nor decays.
    pub trivial: Complex<f64>,
    /// The largest modulus among the others.
    pub spectral_radius: f64,
    /// The period of the revolution (s) and the time it starts at.
    pub period: f64,
    pub start: f64,
    /// RK4 steps taken over the revolution.
    pub steps: usize,
    pub stability: Stability,
}

/// Runs `model` from the rigid rotation at `speed` (rad/s) to its steady state, then computes the
/// monodromy matrix of the last revolution and its multipliers ([`floquet_of_steady`]).
pub fn floquet<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    speed: f64,
    options: FloquetOptions,
) -> Result<Floquet, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if options.min_steps == 0 || options.margin.is_nan() || options.margin < 0.0 {
        return Err(AnalysisError::InvalidOptions(
            "min_steps must be positive and margin non-negative",
        ));
    }
    let simulation = steady_run(model, speed, &options)?;
    floquet_of_steady(&simulation, options)
}

/// The run [`floquet`] analyses: DOPRI5 at the options' rtol from the rigid rotation at `speed`
/// (rad/s) to the steady state.
pub fn steady_run<'a, D: Dim, M: System<D> + ?Sized>(
    model: &'a M,
    speed: f64,
    options: &FloquetOptions,
) -> Result<Simulation<'a, D, M, Dopri5<D>>, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let dopri = Dopri5Options {
        rtol: options.rtol,
        atol: default_atol(options.rtol),
        max_steps: usize::MAX,
        ..Default::default()
    };
    let integrator = Dopri5::new(model.dim(), dopri).map_err(SimulationError::from)?;
    let run = SimulationOptions {
        duration: Duration::SteadyState {
            tolerance: options.steady_tolerance,
            max_revolutions: options.max_revolutions,
        },
        samples_per_revolution: 90,
        ..Default::default()
    };
    let start = rigid_rotation(model, speed);
    let mut simulation = Simulation::new(model, integrator, start, run)?;
    simulation.run()?;
    Ok(simulation)
}

/// The Floquet multipliers of the last revolution of a simulation that has reached its steady
/// state (`Finish::Steady`), e.g. the one whose results are being reported.
pub fn floquet_of_steady<D: Dim, M: System<D> + ?Sized, I: Integrator<D>>(
    simulation: &Simulation<'_, D, M, I>,
    options: FloquetOptions,
) -> Result<Floquet, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    match simulation.finish() {
        Some(Finish::Steady { .. }) => {}
        Some(Finish::NotSteady {
            revolutions,
            deviation,
            ..
        }) => {
            return Err(AnalysisError::NotSteady {
                revolutions,
                deviation,
            })
        }
        other => return Err(AnalysisError::UnsteadyFinish(other)),
    }
    let model = simulation.model();
    let first = simulation
        .window()
        .first()
        .ok_or(AnalysisError::NoRevolution)?;
    let (t0, t1) = simulation.window_span();
    let period = t1 - t0;
    let open_contact = simulation.summary().branches.iter().find_map(|b| {
        b.min_contact_force.filter(|f| f.value < 0.0).map(|f| {
            let angle = b.contact_loss.map_or(f.angle, |loss| loss.angle);
            (b.branch, angle, f.value, f.angle)
        })
    });
    let x0 = State {
        t: t0,
        q: first.q.clone(),
        qd: first.qd.clone(),
    };
    let (monodromy, steps) = monodromy(model, &x0, period, options.min_steps)?;
    let mut multipliers = eigenvalues(&monodromy)?;
    multipliers.sort_by(|a, b| modulus(b).total_cmp(&modulus(a)));
    let trivial_index = multipliers
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| modulus(&(*a - 1.0)).total_cmp(&modulus(&(*b - 1.0))))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let trivial = multipliers[trivial_index];
    let spectral_radius = multipliers
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != trivial_index)
        .map(|(_, m)| modulus(m))
        .fold(0.0, f64::max);
    let stability = match open_contact {
        Some((branch, angle, force, force_angle)) => Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        },
        None if spectral_radius <= 1.0 + options.margin => Stability::Stable,
        None => Stability::Unstable,
    };
    Ok(Floquet {
        multipliers,
        trivial,
        spectral_radius,
        period,
        start: t0,
        steps,
        stability,
    })
}

/// The monodromy matrix `Φ(T)` of `δx′ = A(t) δx` along the motion from `start` over `period`,
/// `Φ(0) = I`, by classic RK4 on the motion and its variations together. Returns it with the
/// number of steps.
pub fn monodromy<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    start: &State<D>,
    period: f64,
    min_steps: usize,
) -> Result<(DMatrix<f64>, usize), AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if !(period > 0.0 && period.is_finite()) {
        return Err(AnalysisError::InvalidOptions(
            "the period must be positive and finite",
        ));
    }
    let n = model.dim().value();
    let stiffest = eigenvalues(&state_matrix(model, start.t, &start.q, &start.qd)?)?
        .iter()
        .map(modulus)
        .fold(0.0, f64::max);
    let steps = min_steps.max(libm::ceil(0.5 * period * stiffest) as usize);
    let h = period / steps as f64;
    let variations = Variations { model, n };
    // Φ(0) = I: the first n variations perturb q, the last n perturb q̇.
    let mut x = Point {
        q: start.q.clone(),
        qd: start.qd.clone(),
        phi_q: DMatrix::identity(2 * n, n),
        phi_v: DMatrix::zeros(2 * n, n),
    };
    for i in 0..n {
        x.phi_v[(n + i, i)] = 1.0;
    }
    let mut t = start.t;
    for _ in 0..steps {
        x = variations.rk4(t, &x, h)?;
        t += h;
    }
    let mut result = DMatrix::zeros(2 * n, 2 * n);
    result
        .view_mut((0, 0), (n, 2 * n))
        .copy_from(&x.phi_q.transpose());
    result
        .view_mut((n, 0), (n, 2 * n))
        .copy_from(&x.phi_v.transpose());
    Ok((result, steps))
}

/// A point of the motion with its variations, stored transposed: column `k` of `phi_q` holds
/// the 2N variations of coordinate `k` (a row of `Φq`), so that the sparse row operations of the
/// variational equations run down contiguous columns.
#[derive(Clone)]
struct Point<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    q: OVector<f64, D>,
    qd: OVector<f64, D>,
    phi_q: DMatrix<f64>,
    phi_v: DMatrix<f64>,
}

struct Variations<'a, M: ?Sized> {
    model: &'a M,
    n: usize,
}

impl<M: ?Sized> Variations<'_, M> {
    /// The accelerations of the motion and of its variations,
    /// `δq̈ = −(∂r/∂q̈)⁻¹ (∂r/∂q δq + ∂r/∂q̇ δq̇)`, using the Jacobians' sparsity and, where
    /// `∂r/∂q̈` is lower triangular (every n-BM), forward substitution.
    fn accelerations<D: Dim>(
        &self,
        t: f64,
        x: &Point<D>,
    ) -> Result<(OVector<f64, D>, DMatrix<f64>), AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        let n = self.n;
        let dim = self.model.dim();
        let mut a = OVector::zeros_generic(dim, U1);
        self.model.acceleration(t, &x.q, &x.qd, &mut a);
        if let Some(coordinate) = a.iter().position(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite { coordinate });
        }
        let mut j = JacobiansOf::zeros_in(dim);
        self.model.jacobians(t, &x.q, &x.qd, &a, &mut j);
        let rows = 2 * n;
        let mut rhs = DMatrix::zeros(rows, n);
        for i in 0..n {
            for k in 0..n {
                for (coefficient, phi) in
                    [(j.dr_dq[(i, k)], &x.phi_q), (j.dr_dqd[(i, k)], &x.phi_v)]
                {
                    if coefficient != 0.0 {
                        rhs.column_mut(i).axpy(coefficient, &phi.column(k), 1.0);
                    }
                }
            }
        }
        let lower = (0..n).all(|i| (i + 1..n).all(|k| j.dr_dqdd[(i, k)] == 0.0));
        let solved = if lower {
            let data = rhs.as_mut_slice();
            for i in 0..n {
                let (done, rest) = data.split_at_mut(i * rows);
                let column = &mut rest[..rows];
                for k in 0..i {
                    let coefficient = j.dr_dqdd[(i, k)];
                    if coefficient != 0.0 {
                        let source = &done[k * rows..(k + 1) * rows];
                        for (x, s) in column.iter_mut().zip(source) {
                            *x -= coefficient * s;
                        }
                    }
                }
                let diagonal = j.dr_dqdd[(i, i)];
                if diagonal == 0.0 {
                    return Err(AnalysisError::SingularInertia);
                }
                column.iter_mut().for_each(|x| *x /= diagonal);
            }
            rhs
        } else {
            let inertia = DMatrix::from_fn(n, n, |r, c| j.dr_dqdd[(r, c)]);
            inertia
                .lu()
                .solve(&rhs.transpose())
                .ok_or(AnalysisError::SingularInertia)?
                .transpose()
        };
        Ok((a, -solved))
    }

    fn rk4<D: Dim>(&self, t: f64, x: &Point<D>, h: f64) -> Result<Point<D>, AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        // A stage's derivative of (q, q̇, Φq, Φv) is (q̇, q̈, Φv, Φa).
        let stage = |y: &Point<D>, ts: f64| -> Result<Point<D>, AnalysisError> {
            let (a, phi_a) = self.accelerations(ts, y)?;
            Ok(Point {
                q: y.qd.clone(),
                qd: a,
                phi_q: y.phi_v.clone(),
                phi_v: phi_a,
            })
        };
        let advance = |base: &Point<D>, k: &Point<D>, c: f64| Point {
            q: &base.q + &k.q * c,
            qd: &base.qd + &k.qd * c,
            phi_q: &base.phi_q + &k.phi_q * c,
            phi_v: &base.phi_v + &k.phi_v * c,
        };
        let k1 = stage(x, t)?;
        let k2 = stage(&advance(x, &k1, 0.5 * h), t + 0.5 * h)?;
        let k3 = stage(&advance(x, &k2, 0.5 * h), t + 0.5 * h)?;
        let k4 = stage(&advance(x, &k3, h), t + h)?;
        let sixth = h / 6.0;
        let mut next = advance(x, &k1, sixth);
        for (k, c) in [(&k2, 2.0 * sixth), (&k3, 2.0 * sixth), (&k4, sixth)] {
            next = advance(&next, k, c);
        }
        Ok(next)
    }
}
