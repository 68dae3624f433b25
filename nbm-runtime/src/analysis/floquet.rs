//! Floquet analysis of the steady periodic motion: the monodromy matrix from the variational
//! equations over one revolution, with the analytic Jacobians, and its multipliers. A motion
//! whose unilateral elements switch (a follower that lifts off and lands, a valve on its seat)
//! is linearized between the switches and across each by its saltation matrix.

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
    /// A unilateral element of `branch` switches at motor angle `angle` with no rate across its
    /// switching surface (grazing): the motion cannot be linearized there.
    Grazing {
        branch: usize,
        angle: f64,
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
    /// Switches of unilateral elements in the revolution, each crossed with its saltation
    /// matrix.
    pub switches: usize,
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
    let mut simulation = steady_simulation(model, speed, options)?;
    simulation.run()?;
    Ok(simulation)
}

/// [`steady_run`] before it runs, for a caller that runs it in parts
/// ([`Simulation::run_revolutions`]).
pub fn steady_simulation<'a, D: Dim, M: System<D> + ?Sized>(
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
    Ok(Simulation::new(model, integrator, start, run)?)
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
    // Where a unilateral element engages, the motion is stiffer than at the start: every
    // sample bounds the step.
    let along: Vec<State<D>> = if model.switches().is_empty() {
        Vec::new()
    } else {
        simulation
            .window()
            .iter()
            .map(|s| State {
                t: s.t,
                q: s.q.clone(),
                qd: s.qd.clone(),
            })
            .collect()
    };
    let Monodromy {
        matrix,
        steps,
        switches,
        grazing,
    } = monodromy(model, &x0, period, options.min_steps, &along)?;
    let mut multipliers = eigenvalues(&matrix)?;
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
    let stability = match (open_contact, grazing) {
        (Some((branch, angle, force, force_angle)), _) => Stability::NotApplicable {
            branch,
            angle,
            force,
            force_angle,
        },
        (None, Some((switch, t))) => Stability::Grazing {
            branch: model
                .cam_branches()
                .get(model.switches()[switch].cam())
                .copied()
                .unwrap_or(0),
            angle: simulation
                .window()
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .map_or(0.0, |s| s.angle),
        },
        (None, None) if spectral_radius <= 1.0 + options.margin => Stability::Stable,
        (None, None) => Stability::Unstable,
    };
    Ok(Floquet {
        multipliers,
        trivial,
        spectral_radius,
        period,
        start: t0,
        steps,
        switches,
        stability,
    })
}

/// The monodromy matrix of a revolution and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Monodromy {
    /// `Φ(T)`, 2N × 2N.
    pub matrix: DMatrix<f64>,
    /// RK4 steps of the regular grid.
    pub steps: usize,
    /// Switches of unilateral elements crossed, each with its saltation matrix.
    pub switches: usize,
    /// The first switch crossed with no rate across its surface (its index in
    /// `System::switches` and its time): there the motion has no linearization, and no
    /// saltation was applied.
    pub grazing: Option<(usize, f64)>,
}

/// Below this, relative to `|∇h| |f|`, the rate `∇h · f` across a switching surface counts as
/// zero: the switch grazes its surface.
const GRAZING: f64 = 1e-9;

/// The monodromy matrix `Φ(T)` of `δx′ = A(t) δx` along the motion from `start` over `period`,
/// `Φ(0) = I`, by classic RK4 on the motion and its variations together; the step keeps
/// `h |λ|max ≤ 2` for the stiffest mode at the start and at the states `along` (and takes at
/// least `min_steps`).
///
/// Where a unilateral element switches (docs/model.md, "Contact"), the march stops at the switch,
/// located on the motion's own RK4 step, and maps the variations across it with the saltation
/// matrix `S = I + (f⁺ − f⁻) ∇hᵀ / (∇hᵀ f⁻)`: f⁻ and f⁺ the state's rates just before and just
/// after, h the element's margin.
pub fn monodromy<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    start: &State<D>,
    period: f64,
    min_steps: usize,
    along: &[State<D>],
) -> Result<Monodromy, AnalysisError>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if !(period > 0.0 && period.is_finite()) {
        return Err(AnalysisError::InvalidOptions(
            "the period must be positive and finite",
        ));
    }
    let n = model.dim().value();
    let mut stiffest = 0.0_f64;
    for state in core::iter::once(start).chain(along) {
        let matrix = state_matrix(model, state.t, &state.q, &state.qd)?;
        stiffest = eigenvalues(&matrix)?
            .iter()
            .map(modulus)
            .fold(stiffest, f64::max);
    }
    let steps = min_steps.max(libm::ceil(0.5 * period * stiffest) as usize);
    let h = period / steps as f64;
    let mut variations = Variations {
        model,
        n,
        switches: 0,
        grazing: None,
    };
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
        x = variations.advance(t, x, t + h)?;
        t += h;
    }
    let mut matrix = DMatrix::zeros(2 * n, 2 * n);
    matrix
        .view_mut((0, 0), (n, 2 * n))
        .copy_from(&x.phi_q.transpose());
    matrix
        .view_mut((n, 0), (n, 2 * n))
        .copy_from(&x.phi_v.transpose());
    Ok(Monodromy {
        matrix,
        steps,
        switches: variations.switches,
        grazing: variations.grazing,
    })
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

/// A point of the motion alone: `(q, q̇)`.
type Motion<D> = (OVector<f64, D>, OVector<f64, D>);

struct Variations<'a, M: ?Sized> {
    model: &'a M,
    n: usize,
    /// Switches crossed so far.
    switches: usize,
    /// The first switch that grazed its surface: its index and time.
    grazing: Option<(usize, f64)>,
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

    /// The point at `target` from `x` at `t`: one RK4 step, or, where a unilateral element
    /// switches inside it, a step up to the switch, the saltation there, and on to `target`.
    fn advance<D: Dim>(
        &mut self,
        mut t: f64,
        mut x: Point<D>,
        target: f64,
    ) -> Result<Point<D>, AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        let switches = self.model.switches().len();
        if switches == 0 {
            return self.rk4(t, &x, target - t);
        }
        loop {
            let h = target - t;
            if h <= 0.0 {
                return Ok(x);
            }
            let before = margins(self.model, &x.q, &x.qd);
            let (q, qd) = self.rk4_motion(t, &x.q, &x.qd, h)?;
            let after = margins(self.model, &q, &qd);
            let first = (0..switches)
                .filter(|&k| (before[k] > 0.0) != (after[k] > 0.0))
                .map(|k| Ok((k, self.bracket(t, &x, h, k, before[k] > 0.0)?)))
                .collect::<Result<Vec<_>, AnalysisError>>()?
                .into_iter()
                .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0));
            let Some((k, (lo, hi))) = first else {
                return self.rk4(t, &x, h);
            };
            let pre = self.rk4(t, &x, lo)?;
            let (q_post, qd_post) = self.rk4_motion(t, &x.q, &x.qd, hi)?;
            x = self.saltation(t + lo, pre, q_post, qd_post, k)?;
            t += hi;
        }
    }

    /// Where the margin of switch `k` changes sign along the motion's RK4 step from `x` at `t`:
    /// step lengths `(lo, hi)` a few ulps apart, `lo` still on the side `engaged`.
    fn bracket<D: Dim>(
        &self,
        t: f64,
        x: &Point<D>,
        h: f64,
        k: usize,
        engaged: bool,
    ) -> Result<(f64, f64), AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        let (mut lo, mut hi) = (0.0, h);
        while hi - lo > 4.0 * f64::EPSILON * (t.abs() + h) {
            let mid = 0.5 * (lo + hi);
            let (q, qd) = self.rk4_motion(t, &x.q, &x.qd, mid)?;
            if (self.model.engagement(k, &q, &qd).margin() > 0.0) == engaged {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok((lo, hi))
    }

    /// The point just after switch `k` at time `t`: the motion from `(q_post, q̇_post)`, a few
    /// ulps past the switch, and the variations of `pre`, just before it, mapped by the
    /// saltation matrix. A grazing switch is recorded and crossed without one.
    fn saltation<D: Dim>(
        &mut self,
        t: f64,
        pre: Point<D>,
        q_post: OVector<f64, D>,
        qd_post: OVector<f64, D>,
        k: usize,
    ) -> Result<Point<D>, AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        let n = self.n;
        self.switches += 1;
        let acceleration = |q: &OVector<f64, D>, qd: &OVector<f64, D>| {
            let mut a = OVector::zeros_generic(self.model.dim(), U1);
            self.model.acceleration(t, q, qd, &mut a);
            match a.iter().position(|v| !v.is_finite()) {
                Some(coordinate) => Err(AnalysisError::NonFinite { coordinate }),
                None => Ok(a),
            }
        };
        let (a_pre, a_post) = (
            acceleration(&pre.q, &pre.qd)?,
            acceleration(&q_post, &qd_post)?,
        );
        let gradient = margin_gradient(self.model, k, &pre.q, &pre.qd);
        // ∇h · f⁻, with f = (q̇, q̈).
        let rate: f64 = (0..n)
            .map(|i| gradient[i] * pre.qd[i] + gradient[n + i] * a_pre[i])
            .sum();
        let size = gradient.norm() * libm::sqrt(pre.qd.norm_squared() + a_pre.norm_squared());
        let mut post = Point {
            q: q_post,
            qd: qd_post,
            phi_q: pre.phi_q,
            phi_v: pre.phi_v,
        };
        // NaN counts as grazing: there is no saltation to apply.
        if rate.is_nan() || rate.abs() <= GRAZING * size {
            self.grazing.get_or_insert((k, t));
            return Ok(post);
        }
        // Φ⁺ = Φ⁻ + (f⁺ − f⁻) (∇hᵀ Φ⁻) / (∇h · f⁻), in the transposed storage: column i of
        // φq and φv gains (Φ⁻ᵀ ∇h) times the jump in the rate of q_i and of q̇_i.
        let mut projected = nalgebra::DVector::zeros(2 * n);
        for i in 0..n {
            projected.axpy(gradient[i], &post.phi_q.column(i), 1.0);
            projected.axpy(gradient[n + i], &post.phi_v.column(i), 1.0);
        }
        for i in 0..n {
            let jump_q = (post.qd[i] - pre.qd[i]) / rate;
            let jump_v = (a_post[i] - a_pre[i]) / rate;
            post.phi_q.column_mut(i).axpy(jump_q, &projected, 1.0);
            post.phi_v.column_mut(i).axpy(jump_v, &projected, 1.0);
        }
        Ok(post)
    }

    /// One RK4 step of the motion alone, by the same stages as [`Self::rk4`].
    fn rk4_motion<D: Dim>(
        &self,
        t: f64,
        q: &OVector<f64, D>,
        qd: &OVector<f64, D>,
        h: f64,
    ) -> Result<Motion<D>, AnalysisError>
    where
        M: System<D>,
        DefaultAllocator: Allocator<D> + Allocator<D, D>,
    {
        let acceleration = |q: &OVector<f64, D>, qd: &OVector<f64, D>, ts: f64| {
            let mut a = OVector::zeros_generic(self.model.dim(), U1);
            self.model.acceleration(ts, q, qd, &mut a);
            match a.iter().position(|v| !v.is_finite()) {
                Some(coordinate) => Err(AnalysisError::NonFinite { coordinate }),
                None => Ok(a),
            }
        };
        let k1 = (qd.clone(), acceleration(q, qd, t)?);
        let (q2, qd2) = (q + &k1.0 * (0.5 * h), qd + &k1.1 * (0.5 * h));
        let k2 = (qd2.clone(), acceleration(&q2, &qd2, t + 0.5 * h)?);
        let (q3, qd3) = (q + &k2.0 * (0.5 * h), qd + &k2.1 * (0.5 * h));
        let k3 = (qd3.clone(), acceleration(&q3, &qd3, t + 0.5 * h)?);
        let (q4, qd4) = (q + &k3.0 * h, qd + &k3.1 * h);
        let k4 = (qd4.clone(), acceleration(&q4, &qd4, t + h)?);
        let sixth = h / 6.0;
        let mut next = (q + &k1.0 * sixth, qd + &k1.1 * sixth);
        for (k, c) in [(&k2, 2.0 * sixth), (&k3, 2.0 * sixth), (&k4, sixth)] {
            next = (&next.0 + &k.0 * c, &next.1 + &k.1 * c);
        }
        Ok(next)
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

/// The margin of every unilateral element at `(q, q̇)`.
fn margins<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
) -> Vec<f64>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    (0..model.switches().len())
        .map(|k| model.engagement(k, q, qd).margin())
        .collect()
}

/// `∇h` of switch `k`'s margin at `(q, q̇)`, over `(q, q̇)`, by central differences of the branch
/// of the margin that is switching (the spring force where it is the smaller, else the
/// spring-damper force): each is smooth, the margin is their minimum.
fn margin_gradient<D: Dim, M: System<D> + ?Sized>(
    model: &M,
    k: usize,
    q: &OVector<f64, D>,
    qd: &OVector<f64, D>,
) -> nalgebra::DVector<f64>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let at = model.engagement(k, q, qd);
    let spring_switches = at.spring.abs() <= at.force.abs();
    let branch = |q: &OVector<f64, D>, qd: &OVector<f64, D>| {
        let e = model.engagement(k, q, qd);
        if spring_switches {
            e.spring
        } else {
            e.force
        }
    };
    let n = q.len();
    nalgebra::DVector::from_fn(2 * n, |i, _| {
        let (mut qp, mut qdp) = (q.clone(), qd.clone());
        let (mut qm, mut qdm) = (q.clone(), qd.clone());
        let (value, plus, minus) = if i < n {
            (q[i], &mut qp[i], &mut qm[i])
        } else {
            (qd[i - n], &mut qdp[i - n], &mut qdm[i - n])
        };
        let step = 1e-7 * value.abs().max(1e-6);
        *plus = value + step;
        *minus = value - step;
        (branch(&qp, &qdp) - branch(&qm, &qdm)) / (2.0 * step)
    })
}
