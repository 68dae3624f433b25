//! Checks of a model against independent truth. Each returns the worst violation found, so that
//! a failing test says which entry, by how much and against what scale.

use nbm_runtime::nalgebra::{SMatrix, SVector};
use nbm_runtime::{Jacobians, Matrices, Model};

/// A state `(t, q, q̇, q̈)`.
#[derive(Clone, Debug)]
pub struct State<const N: usize> {
    pub t: f64,
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
    pub qdd: SVector<f64, N>,
}

fn residual<const N: usize, M: Model<N>>(
    model: &M,
    t: f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    let mut r = SVector::zeros();
    model.residual(t, q, qd, qdd, &mut r);
    r
}

/// The size of the terms of each row of the matrix form, `|Mj||q̈| + |Mb||q̇| + |Mc||q| + |Feq|`:
/// the scale against which round-off in that row is judged.
pub fn row_scales<const N: usize>(m: &Matrices<N>, s: &State<N>) -> SVector<f64, N> {
    m.mj.abs() * s.qdd.abs() + m.mb.abs() * s.qd.abs() + m.mc.abs() * s.q.abs() + m.feq.abs()
}

fn accelerations<const N: usize, M: Model<N>>(model: &M, s: &State<N>) -> SVector<f64, N> {
    let mut qdd = SVector::zeros();
    model.acceleration(s.t, &s.q, &s.qd, &mut qdd);
    qdd
}

fn matrices<const N: usize, M: Model<N>>(model: &M, s: &State<N>) -> Box<Matrices<N>> {
    let mut m = Box::new(Matrices::zeros());
    model.matrices(s.t, &s.q, &s.qd, &mut m);
    m
}

/// `Mj q̈ + Mb q̇ + Mc q − Feq = r`, to `tolerance` relative to each row's scale.
pub fn matrix_form<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
    tolerance: f64,
) -> Result<(), String> {
    let m = matrices(model, s);
    let r = residual(model, s.t, &s.q, &s.qd, &s.qdd);
    let form = m.mj * s.qdd + m.mb * s.qd + m.mc * s.q - m.feq;
    let scale = row_scales(&m, s);
    compare_rows(
        model,
        &r,
        &form,
        &scale,
        tolerance,
        "residual vs matrix form",
    )
}

fn compare_rows<const N: usize, M: Model<N>>(
    model: &M,
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
    scale: &SVector<f64, N>,
    tolerance: f64,
    what: &str,
) -> Result<(), String> {
    let names = model.coordinates();
    for i in 0..N {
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

/// The accelerations from `acceleration` make the residual vanish, to `tolerance` relative to
/// the largest force of the model at that state.
pub fn acceleration_solves<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
    tolerance: f64,
) -> Result<(), String> {
    let qdd = accelerations(model, s);
    let r = residual(model, s.t, &s.q, &s.qd, &qdd);
    let solved = State { qdd, ..s.clone() };
    let largest = row_scales(&matrices(model, &solved), &solved).max();
    let worst = r.amax();
    if worst <= tolerance * largest && qdd.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!(
            "residual at the computed accelerations is {worst:e}, largest force {largest:e}"
        ))
    }
}

fn jacobians<const N: usize, M: Model<N>>(model: &M, s: &State<N>) -> Box<Jacobians<N>> {
    let mut j = Box::new(Jacobians::zeros());
    model.jacobians(s.t, &s.q, &s.qd, &s.qdd, &mut j);
    j
}

/// `Mj` equals `∂r/∂q̈` of the Jacobians.
pub fn mass_matrix_is_jacobian<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
) -> Result<(), String> {
    let m = matrices(model, s);
    let j = jacobians(model, s);
    let difference = (m.mj - j.dr_dqdd).amax();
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

fn component<const N: usize>(s: &mut State<N>, argument: Argument, k: usize) -> &mut f64 {
    match argument {
        Argument::Q => &mut s.q[k],
        Argument::Qd => &mut s.qd[k],
        Argument::Qdd => &mut s.qdd[k],
    }
}

/// Central finite differences of the residual along each coordinate of one argument.
fn finite_difference<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
    argument: Argument,
) -> SMatrix<f64, N, N> {
    let mut fd = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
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
        let rp = residual(model, s.t, &plus.q, &plus.qd, &plus.qdd);
        let rm = residual(model, s.t, &minus.q, &minus.qd, &minus.qdd);
        fd.set_column(k, &((rp - rm) / (2.0 * h)));
    }
    fd
}

/// Every analytic Jacobian matches central finite differences of the residual: each entry to
/// `tolerance` relative to the largest entry of its row.
pub fn jacobians_match_finite_differences<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
    tolerance: f64,
) -> Result<(), String> {
    let j = jacobians(model, s);
    let names = model.coordinates();
    for (argument, analytic, label) in [
        (Argument::Q, &j.dr_dq, "dr/dq"),
        (Argument::Qd, &j.dr_dqd, "dr/dq'"),
        (Argument::Qdd, &j.dr_dqdd, "dr/dq''"),
    ] {
        let fd = finite_difference(model, s, argument);
        for i in 0..N {
            let scale = analytic.row(i).amax().max(fd.row(i).amax());
            for k in 0..N {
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
/// larger of the two.
pub fn energy_is_conserved<const N: usize, M: Model<N>>(
    model: &M,
    s: &State<N>,
    tolerance: f64,
) -> Result<(), String> {
    let qdd = accelerations(model, s);
    // Central differences, Richardson-extrapolated. The step must be large against the round-off
    // of E, which holds the kinetic energy of the whole shaft, and small against the variation of
    // the position functions (smooth over it: the conservative test models use Fourier cams).
    let h = 1e-4;
    let along = |dq: &SVector<f64, N>, dqd: &SVector<f64, N>| {
        let central = |h: f64| {
            (model.energy(&(s.q + dq * h), &(s.qd + dqd * h))
                - model.energy(&(s.q - dq * h), &(s.qd - dqd * h)))
                / (2.0 * h)
        };
        (4.0 * central(h / 2.0) - central(h)) / 3.0
    };
    let zero = SVector::zeros();
    let position_part = along(&s.qd, &zero);
    let velocity_part = along(&zero, &qdd);
    let scale = position_part.abs().max(velocity_part.abs());
    let rate = position_part + velocity_part;
    if rate.abs() <= tolerance * scale && scale > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "dE/dt = {rate:e}: dE/dq q' = {position_part:e}, dE/dq' q'' = {velocity_part:e}"
        ))
    }
}
