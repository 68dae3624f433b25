//! Checks of a model against independent truth. Each returns the worst violation found, so that
//! a failing test says which entry, by how much and against what scale.
//!
//! The checks run on [`Evaluate`], which generated models (through [`Generated`]) and
//! `DynamicModel` both implement, so one set of oracles keeps both honest.

use nbm_runtime::nalgebra::{DMatrix, DVector, Dyn, SVector};
use nbm_runtime::simulate::Sample;
use nbm_runtime::{
    Coordinate, DynamicModel, Jacobians, JacobiansOf, Matrices, MatricesOf, Model, System,
};

/// A state `(t, q, q̇, q̈)`.
#[derive(Clone, Debug)]
pub struct State {
    pub t: f64,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
}

impl State {
    /// The state as fixed-size vectors `(q, q̇, q̈)` for a generated model.
    pub fn fixed<const N: usize>(&self) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        (fixed(&self.q), fixed(&self.qd), fixed(&self.qdd))
    }
}

/// A model's methods on dynamic vectors.
pub trait Evaluate {
    fn names(&self) -> Vec<String>;
    /// What each coordinate is.
    fn coordinate_layout(&self) -> Vec<Coordinate>;
    fn residual(&self, s: &State) -> DVector<f64>;
    fn acceleration(&self, s: &State) -> DVector<f64>;
    fn matrices(&self, s: &State) -> MatricesOf<Dyn>;
    fn jacobians(&self, s: &State) -> JacobiansOf<Dyn>;
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64;
    /// The branch (1-based) of each cam.
    fn cam_branches(&self) -> Vec<usize>;
    /// The contact force of cam `cam` at the state's `(q, q̇)` (NaN out of range).
    fn contact_force(&self, cam: usize, s: &State) -> f64;
}

/// A generated model seen through [`Evaluate`].
pub struct Generated<'a, M, const N: usize>(pub &'a M);

fn fixed<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_column_slice(v.as_slice())
}

fn dynamic<const R: usize, const C: usize>(
    m: &nbm_runtime::nalgebra::SMatrix<f64, R, C>,
) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

impl<const N: usize, M: Model<N>> Evaluate for Generated<'_, M, N> {
    fn names(&self) -> Vec<String> {
        self.0.coordinates().iter().map(|s| s.to_string()).collect()
    }

    fn coordinate_layout(&self) -> Vec<Coordinate> {
        self.0.layout().to_vec()
    }

    fn residual(&self, s: &State) -> DVector<f64> {
        let mut r = SVector::<f64, N>::zeros();
        self.0
            .residual(s.t, &fixed(&s.q), &fixed(&s.qd), &fixed(&s.qdd), &mut r);
        DVector::from_column_slice(r.as_slice())
    }

    fn acceleration(&self, s: &State) -> DVector<f64> {
        let mut qdd = SVector::<f64, N>::zeros();
        self.0
            .acceleration(s.t, &fixed(&s.q), &fixed(&s.qd), &mut qdd);
        DVector::from_column_slice(qdd.as_slice())
    }

    fn matrices(&self, s: &State) -> MatricesOf<Dyn> {
        let mut m = Box::new(Matrices::<N>::zeros());
        self.0.matrices(s.t, &fixed(&s.q), &fixed(&s.qd), &mut m);
        MatricesOf {
            mj: dynamic(&m.mj),
            mb: dynamic(&m.mb),
            mc: dynamic(&m.mc),
            feq: DVector::from_column_slice(m.feq.as_slice()),
        }
    }

    fn jacobians(&self, s: &State) -> JacobiansOf<Dyn> {
        let mut j = Box::new(Jacobians::<N>::zeros());
        self.0
            .jacobians(s.t, &fixed(&s.q), &fixed(&s.qd), &fixed(&s.qdd), &mut j);
        JacobiansOf {
            dr_dq: dynamic(&j.dr_dq),
            dr_dqd: dynamic(&j.dr_dqd),
            dr_dqdd: dynamic(&j.dr_dqdd),
        }
    }

    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.0.energy(&fixed(q), &fixed(qd))
    }

    fn cam_branches(&self) -> Vec<usize> {
        self.0.cam_branches().to_vec()
    }

    fn contact_force(&self, cam: usize, s: &State) -> f64 {
        self.0.contact_force(cam, &fixed(&s.q), &fixed(&s.qd))
    }
}

impl Evaluate for DynamicModel {
    fn names(&self) -> Vec<String> {
        self.coordinates().to_vec()
    }

    fn coordinate_layout(&self) -> Vec<Coordinate> {
        (0..self.dof())
            .map(|i| System::coordinate_layout(self, i))
            .collect()
    }

    fn residual(&self, s: &State) -> DVector<f64> {
        let mut r = DVector::zeros(self.dof());
        DynamicModel::residual(self, s.t, &s.q, &s.qd, &s.qdd, &mut r);
        r
    }

    fn acceleration(&self, s: &State) -> DVector<f64> {
        let mut qdd = DVector::zeros(self.dof());
        DynamicModel::acceleration(self, s.t, &s.q, &s.qd, &mut qdd);
        qdd
    }

    fn matrices(&self, s: &State) -> MatricesOf<Dyn> {
        let mut m = MatricesOf::<Dyn>::zeros(self.dof());
        DynamicModel::matrices(self, s.t, &s.q, &s.qd, &mut m);
        m
    }

    fn jacobians(&self, s: &State) -> JacobiansOf<Dyn> {
        let mut j = JacobiansOf::<Dyn>::zeros(self.dof());
        DynamicModel::jacobians(self, s.t, &s.q, &s.qd, &s.qdd, &mut j);
        j
    }

    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        DynamicModel::energy(self, q, qd)
    }

    fn cam_branches(&self) -> Vec<usize> {
        DynamicModel::cam_branches(self).to_vec()
    }

    fn contact_force(&self, cam: usize, s: &State) -> f64 {
        DynamicModel::contact_force(self, cam, &s.q, &s.qd)
    }
}

/// The size of the terms of each row of the matrix form, `|Mj||q̈| + |Mb||q̇| + |Mc||q| + |Feq|`:
/// the scale against which round-off in that row is judged.
pub fn row_scales(m: &MatricesOf<Dyn>, s: &State) -> DVector<f64> {
    m.mj.abs() * s.qdd.abs() + m.mb.abs() * s.qd.abs() + m.mc.abs() * s.q.abs() + m.feq.abs()
}

fn compare_rows(
    names: &[String],
    a: &DVector<f64>,
    b: &DVector<f64>,
    scale: &DVector<f64>,
    tolerance: f64,
    what: &str,
) -> Result<(), String> {
    for i in 0..a.len() {
        let error = (a[i] - b[i]).abs();
        if error.is_nan() || error > tolerance * scale[i].max(f64::MIN_POSITIVE) {
            return Err(format!(
                "{what}: row {} differs by {error:e} (values {:e} and {:e}, row scale {:e})",
                names[i], a[i], b[i], scale[i]
            ));
        }
    }
    Ok(())
}

/// `Mj q̈ + Mb q̇ + Mc q − Feq = r`, to `tolerance` relative to each row's scale.
pub fn matrix_form(model: &impl Evaluate, s: &State, tolerance: f64) -> Result<(), String> {
    let m = model.matrices(s);
    let r = model.residual(s);
    let form = &m.mj * &s.qdd + &m.mb * &s.qd + &m.mc * &s.q - &m.feq;
    let scale = row_scales(&m, s);
    compare_rows(
        &model.names(),
        &r,
        &form,
        &scale,
        tolerance,
        "residual vs matrix form",
    )
}

/// The accelerations from `acceleration` make the residual vanish, to `tolerance` relative to
/// the largest force of the model at that state.
pub fn acceleration_solves(model: &impl Evaluate, s: &State, tolerance: f64) -> Result<(), String> {
    let solved = State {
        qdd: model.acceleration(s),
        ..s.clone()
    };
    let r = model.residual(&solved);
    let largest = row_scales(&model.matrices(&solved), &solved).max();
    let worst = r.amax();
    if worst <= tolerance * largest && solved.qdd.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!(
            "residual at the computed accelerations is {worst:e}, largest force {largest:e}"
        ))
    }
}

/// `Mj` equals `∂r/∂q̈` of the Jacobians.
pub fn mass_matrix_is_jacobian(model: &impl Evaluate, s: &State) -> Result<(), String> {
    let m = model.matrices(s);
    let j = model.jacobians(s);
    let difference = (&m.mj - &j.dr_dqdd).amax();
    let scale = m.mj.amax();
    if difference <= 1e-14 * scale {
        Ok(())
    } else {
        Err(format!(
            "Mj and dr/dq'' differ by {difference:e} (scale {scale:e})"
        ))
    }
}

/// Which argument of the residual a derivative is taken along.
#[derive(Clone, Copy)]
enum Argument {
    Q,
    Qd,
    Qdd,
}

fn component(s: &mut State, argument: Argument, k: usize) -> &mut f64 {
    match argument {
        Argument::Q => &mut s.q[k],
        Argument::Qd => &mut s.qd[k],
        Argument::Qdd => &mut s.qdd[k],
    }
}

/// Central finite differences of the residual along each coordinate of one argument.
fn finite_difference(model: &impl Evaluate, s: &State, argument: Argument) -> DMatrix<f64> {
    let n = s.q.len();
    let mut fd = DMatrix::zeros(n, n);
    for k in 0..n {
        let mut plus = s.clone();
        let mut minus = s.clone();
        // The residual is linear in q̈, quadratic in q̇ (so central differences are exact there and
        // the step only needs to beat round-off), and nonlinear in q only through cam angles.
        let h = match argument {
            Argument::Q => 1e-5,
            Argument::Qd => 1e-2,
            Argument::Qdd => 1.0,
        } * component(&mut plus, argument, k).abs().max(1.0);
        *component(&mut plus, argument, k) += h;
        *component(&mut minus, argument, k) -= h;
        fd.set_column(
            k,
            &((model.residual(&plus) - model.residual(&minus)) / (2.0 * h)),
        );
    }
    fd
}

/// Every analytic Jacobian matches central finite differences of the residual: each entry to
/// `tolerance` relative to the largest entry of its row.
pub fn jacobians_match_finite_differences(
    model: &impl Evaluate,
    s: &State,
    tolerance: f64,
) -> Result<(), String> {
    let j = model.jacobians(s);
    let names = model.names();
    for (argument, analytic, label) in [
        (Argument::Q, &j.dr_dq, "dr/dq"),
        (Argument::Qd, &j.dr_dqd, "dr/dq'"),
        (Argument::Qdd, &j.dr_dqdd, "dr/dq''"),
    ] {
        let fd = finite_difference(model, s, argument);
        for i in 0..fd.nrows() {
            let scale = analytic.row(i).amax().max(fd.row(i).amax());
            for k in 0..fd.ncols() {
                let error = (analytic[(i, k)] - fd[(i, k)]).abs();
                if error.is_nan() || error > tolerance * scale {
                    return Err(format!(
                        "{label}[{}, {}]: analytic {:e}, finite difference {:e} (row scale {scale:e})",
                        names[i],
                        names[k],
                        analytic[(i, k)],
                        fd[(i, k)]
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Along the motion `(q̇, q̈)` with q̈ from `acceleration`, `dE/dt` vanishes (the model must be
/// undamped and undriven): `∂E/∂q · q̇` and `∂E/∂q̇ · q̈` cancel to `tolerance` relative to the
/// larger of the two, or to the resolution of the difference quotients (the round-off of E over
/// the step), whichever is larger.
pub fn energy_is_conserved(model: &impl Evaluate, s: &State, tolerance: f64) -> Result<(), String> {
    let qdd = model.acceleration(s);
    // Central differences with two levels of Richardson extrapolation (error O(h⁶)): the step must
    // be large against the round-off of E, which holds the kinetic energy of the whole shaft and
    // the closing springs' preload, and the position functions smooth over it (the conservative
    // test models use Fourier cams).
    let h = 1e-3;
    let along = |dq: &DVector<f64>, dqd: &DVector<f64>| {
        let central = |h: f64| {
            (model.energy(&(&s.q + dq * h), &(&s.qd + dqd * h))
                - model.energy(&(&s.q - dq * h), &(&s.qd - dqd * h)))
                / (2.0 * h)
        };
        let (d1, d2, d4) = (central(h), central(h / 2.0), central(h / 4.0));
        let (e1, e2) = ((4.0 * d2 - d1) / 3.0, (4.0 * d4 - d2) / 3.0);
        (16.0 * e2 - e1) / 15.0
    };
    let zero = DVector::zeros(s.q.len());
    let position_part = along(&s.qd, &zero);
    let velocity_part = along(&zero, &qdd);
    let scale = position_part.abs().max(velocity_part.abs());
    // Below the round-off of E over the smallest step, no difference quotient can tell.
    let energy = model.energy(&s.q, &s.qd).abs();
    let resolution = 64.0 * f64::EPSILON * energy / (h / 4.0);
    let rate = position_part + velocity_part;
    if rate.abs() <= tolerance * scale + resolution && scale > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "dE/dt = {rate:e}: dE/dq q' = {position_part:e}, dE/dq' q'' = {velocity_part:e} \
             (E = {energy:e}, resolution {resolution:e})"
        ))
    }
}

/// Every oracle of a forced (damped, driven) model at one state.
pub fn check_forced(model: &impl Evaluate, s: &State) -> Result<(), String> {
    matrix_form(model, s, 1e-12)?;
    acceleration_solves(model, s, 1e-10)?;
    mass_matrix_is_jacobian(model, s)?;
    jacobians_match_finite_differences(model, s, 1e-6)
}

/// Two models have the same coordinates (names and layout) and give the same residual,
/// accelerations, matrices, Jacobians, energy and contact forces at a state, each to `tolerance`
/// relative to its own scale; they have the same cams (by branch), and both give NaN for the
/// contact force of a cam out of range.
pub fn agree(
    a: &impl Evaluate,
    b: &impl Evaluate,
    s: &State,
    tolerance: f64,
) -> Result<(), String> {
    let close = |x: &[f64], y: &[f64], what: &str| -> Result<(), String> {
        let scale = x.iter().chain(y).fold(0.0_f64, |m, v| m.max(v.abs()));
        for (i, (u, v)) in x.iter().zip(y).enumerate() {
            if (u - v).abs() > tolerance * scale || u.is_nan() != v.is_nan() {
                return Err(format!("{what}[{i}]: {u:e} vs {v:e} (scale {scale:e})"));
            }
        }
        Ok(())
    };
    let names = a.names();
    if names != b.names() {
        return Err(format!("coordinates differ: {names:?} vs {:?}", b.names()));
    }
    let layout = a.coordinate_layout();
    if layout != b.coordinate_layout() {
        return Err(format!(
            "coordinate layouts differ: {layout:?} vs {:?}",
            b.coordinate_layout()
        ));
    }
    let scale = row_scales(&a.matrices(s), s);
    compare_rows(
        &names,
        &a.residual(s),
        &b.residual(s),
        &scale,
        tolerance,
        "residual",
    )?;
    close(
        a.acceleration(s).as_slice(),
        b.acceleration(s).as_slice(),
        "acceleration",
    )?;
    let (ma, mb) = (a.matrices(s), b.matrices(s));
    close(ma.mj.as_slice(), mb.mj.as_slice(), "Mj")?;
    close(ma.mb.as_slice(), mb.mb.as_slice(), "Mb")?;
    close(ma.mc.as_slice(), mb.mc.as_slice(), "Mc")?;
    close(ma.feq.as_slice(), mb.feq.as_slice(), "Feq")?;
    let (ja, jb) = (a.jacobians(s), b.jacobians(s));
    close(ja.dr_dq.as_slice(), jb.dr_dq.as_slice(), "dr/dq")?;
    close(ja.dr_dqd.as_slice(), jb.dr_dqd.as_slice(), "dr/dq'")?;
    close(ja.dr_dqdd.as_slice(), jb.dr_dqdd.as_slice(), "dr/dq''")?;
    close(&[a.energy(&s.q, &s.qd)], &[b.energy(&s.q, &s.qd)], "energy")?;
    let branches = a.cam_branches();
    if branches != b.cam_branches() {
        return Err(format!(
            "cam branches differ: {branches:?} vs {:?}",
            b.cam_branches()
        ));
    }
    let cams = 0..branches.len();
    let (fa, fb): (Vec<f64>, Vec<f64>) = cams
        .map(|cam| (a.contact_force(cam, s), b.contact_force(cam, s)))
        .unzip();
    if let Some(cam) = fa.iter().chain(&fb).position(|f| !f.is_finite()) {
        return Err(format!(
            "contact force of cam {} is not finite: {fa:?} vs {fb:?}",
            cam % branches.len()
        ));
    }
    close(&fa, &fb, "contact force")?;
    for cam in [branches.len(), branches.len() + 1, usize::MAX] {
        let (u, v) = (a.contact_force(cam, s), b.contact_force(cam, s));
        if !(u.is_nan() && v.is_nan()) {
            return Err(format!(
                "contact force of cam {cam}, out of range: {u:e} vs {v:e}, NaN expected"
            ));
        }
    }
    Ok(())
}

/// The largest difference between two runs' samples, per coordinate relative to the range the
/// first run sweeps, over positions and rates.
pub fn largest_sample_difference<D1, D2>(a: &[Sample<D1>], b: &[Sample<D2>]) -> f64
where
    D1: nbm_runtime::nalgebra::Dim,
    D2: nbm_runtime::nalgebra::Dim,
    nbm_runtime::nalgebra::DefaultAllocator: nbm_runtime::nalgebra::allocator::Allocator<D1>
        + nbm_runtime::nalgebra::allocator::Allocator<D2>,
{
    assert_eq!(a.len(), b.len());
    let n = a[0].q.len();
    let mut worst = 0.0_f64;
    for i in 0..n {
        for rate in [false, true] {
            let pick = |q: f64, qd: f64| if rate { qd } else { q };
            let xs: Vec<f64> = a.iter().map(|s| pick(s.q[i], s.qd[i])).collect();
            let ys: Vec<f64> = b.iter().map(|s| pick(s.q[i], s.qd[i])).collect();
            let range = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - xs.iter().cloned().fold(f64::INFINITY, f64::min);
            let difference = xs
                .iter()
                .zip(&ys)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            worst = worst.max(difference / range.max(1e-300));
        }
    }
    worst
}
