//! Shaft bending (docs/model.md, "Bending"): influence coefficients of an Euler–Bernoulli beam on supports, and
//! the modal damping matrix of the lumped bending masses.

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{Cholesky, DMatrix, SymmetricEigen};

use crate::values::record;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportKind {
    /// w = 0.
    Pinned,
    /// w = 0 and w′ = 0.
    Clamped,
}

record! {
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Support {
        /// Position along the shaft (m), from 0 to the length.
        pub at: f64,
        pub kind: SupportKind,
    }
}

record! {
    /// An Euler–Bernoulli shaft; ends without a support are free.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Beam {
        /// (m)
        pub length: f64,
        /// Bending stiffness [N m²].
        pub ei: f64,
        pub supports: Vec<Support>,
    }
}

/// Why a beam cannot give influence coefficients. Indices are 0-based; the messages count from 1.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BeamError {
    #[error("the beam's length must be positive")]
    NonPositiveLength,
    #[error("the beam's bending stiffness EI must be positive")]
    NonPositiveStiffness,
    #[error("support {} at {at} m lies outside the beam", index + 1)]
    SupportOutsideBeam { index: usize, at: f64 },
    #[error("station {} at {at} m lies outside the beam", index + 1)]
    StationOutsideBeam { index: usize, at: f64 },
    /// The layout cannot carry load.
    #[error(
        "the supports cannot carry load: the shaft needs a clamped support or two pinned ones"
    )]
    Mechanism,
    #[error("a length, position or stiffness is not finite")]
    NonFinite,
}

/// Points closer than this (relative to the length) are one node: a shorter element would only
/// ruin the conditioning.
const MERGE: f64 = 1e-12;

impl Beam {
    /// α_ab: deflection at station a under a unit force at station b, in m/N.
    ///
    /// Exact for point loads (Euler–Bernoulli). Cubic Hermite elements span the ends and the
    /// supports (coincident points merged), supports are imposed as constraints (pinned: w = 0;
    /// clamped: w = 0, w′ = 0), and the stations are condensed out analytically: a station's unit
    /// force enters as its exact nodal load, and its deflection is the Hermite interpolation of the
    /// nodal solution plus, within the loaded element, the clamped–clamped particular solution.
    /// This is what nodes at the stations with static condensation give, without the ill
    /// conditioning of the very short elements between nearby stations. A station on a support
    /// has zero row and column.
    pub fn flexibility(&self, stations: &[f64]) -> Result<DMatrix<f64>, BeamError> {
        let length = self.length;
        if !length.is_finite() || !self.ei.is_finite() {
            return Err(BeamError::NonFinite);
        }
        if length <= 0.0 {
            return Err(BeamError::NonPositiveLength);
        }
        if self.ei <= 0.0 {
            return Err(BeamError::NonPositiveStiffness);
        }
        // Work in ξ = x/L with EI = 1 (so that deflection and slope unknowns are of one size) and
        // scale by L³/EI at the end.
        let normalize = |at: f64| -> Option<f64> {
            let xi = at / length;
            (-MERGE..=1.0 + MERGE)
                .contains(&xi)
                .then(|| xi.clamp(0.0, 1.0))
        };
        let supports = self
            .supports
            .iter()
            .enumerate()
            .map(|(index, support)| match normalize(support.at) {
                Some(xi) => Ok((xi, support.kind)),
                None if !support.at.is_finite() => Err(BeamError::NonFinite),
                None => Err(BeamError::SupportOutsideBeam {
                    index,
                    at: support.at,
                }),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let stations = stations
            .iter()
            .enumerate()
            .map(|(index, &at)| match normalize(at) {
                Some(xi) => Ok(xi),
                None if !at.is_finite() => Err(BeamError::NonFinite),
                None => Err(BeamError::StationOutsideBeam { index, at }),
            })
            .collect::<Result<Vec<_>, _>>()?;
        if !carries_load(&supports) {
            return Err(BeamError::Mechanism);
        }

        let mut nodes: Vec<f64> = [0.0, 1.0]
            .into_iter()
            .chain(supports.iter().map(|&(xi, _)| xi))
            .collect();
        nodes.sort_by(f64::total_cmp);
        nodes.dedup_by(|next, kept| *next - *kept <= MERGE);
        let elements = nodes.len() - 1;
        // The element holding ξ (the first one for a point on a node: both give the same answer).
        let element_of = |xi: f64| {
            nodes
                .partition_point(|&node| node < xi - MERGE)
                .saturating_sub(1)
                .min(elements - 1)
        };

        // Unknowns (w, w′) per node; a support removes its node's w, a clamp its w′ as well.
        let mut fixed = vec![false; 2 * nodes.len()];
        for &(xi, kind) in &supports {
            let node = nodes
                .partition_point(|&node| node < xi - MERGE)
                .min(nodes.len() - 1);
            fixed[2 * node] = true;
            if kind == SupportKind::Clamped {
                fixed[2 * node + 1] = true;
            }
        }
        let mut free_index = vec![None; fixed.len()];
        let mut free = 0;
        for (slot, &is_fixed) in free_index.iter_mut().zip(&fixed) {
            if !is_fixed {
                *slot = Some(free);
                free += 1;
            }
        }
        let dofs = |element: usize| [0, 1, 2, 3].map(|k| free_index[2 * element + k]);

        let mut stiffness = DMatrix::<f64>::zeros(free, free);
        for element in 0..elements {
            let local = element_stiffness(nodes[element + 1] - nodes[element]);
            let dofs = dofs(element);
            for (i, row) in dofs.iter().enumerate() {
                for (j, column) in dofs.iter().enumerate() {
                    if let (Some(r), Some(c)) = (row, column) {
                        stiffness[(*r, *c)] += local[i][j];
                    }
                }
            }
        }

        // Where each station sits: its element, its offset in it, and the element's length.
        let placed: Vec<(usize, f64, f64)> = stations
            .iter()
            .map(|&xi| {
                let element = element_of(xi);
                let h = nodes[element + 1] - nodes[element];
                (element, (xi - nodes[element]).clamp(0.0, h), h)
            })
            .collect();
        // Column b: the exact nodal load of a unit force at station b, which is also the row of
        // interpolation weights that reads the nodal solution's deflection at b.
        let mut loads = DMatrix::<f64>::zeros(free, stations.len());
        for (column, &(element, offset, h)) in placed.iter().enumerate() {
            for (dof, weight) in dofs(element).iter().zip(hermite(offset, h)) {
                if let Some(row) = dof {
                    loads[(*row, column)] = weight;
                }
            }
        }
        // The nodal part Fᵀ K⁻¹ F = (L⁻¹F)ᵀ(L⁻¹F) is a Gram matrix, exactly symmetric (Maxwell)
        // and positive semidefinite in floating point too.
        let factor = Cholesky::new(stiffness).ok_or(BeamError::Mechanism)?;
        let y = factor
            .l()
            .solve_lower_triangular(&loads)
            .ok_or(BeamError::Mechanism)?;
        let mut alpha = y.tr_mul(&y);
        for (a, &(element_a, x, h)) in placed.iter().enumerate() {
            for (b, &(element_b, z, _)) in placed.iter().enumerate() {
                if element_a == element_b {
                    alpha[(a, b)] += clamped_clamped(x.min(z), x.max(z), h);
                }
            }
        }
        Ok(alpha * (length * length * length / self.ei))
    }
}

/// The Hermite shape functions of an element of length h at offset x: the weights of
/// (w₁, w₁′, w₂, w₂′) in the deflection there.
fn hermite(x: f64, h: f64) -> [f64; 4] {
    let s = x / h;
    let s2 = s * s;
    let s3 = s2 * s;
    [
        1.0 - 3.0 * s2 + 2.0 * s3,
        h * (s - 2.0 * s2 + s3),
        3.0 * s2 - 2.0 * s3,
        h * (s3 - s2),
    ]
}

/// Deflection at x of a unit-EI beam of length h clamped at both ends under a unit force at
/// a ≥ x.
fn clamped_clamped(x: f64, a: f64, h: f64) -> f64 {
    let b = h - a;
    b * b * x * x * (3.0 * a * h - (3.0 * a + b) * x) / (6.0 * h * h * h)
}

/// A continuous beam's only zero-energy motions are the rigid ones, w = a + b x; the supports stop
/// them all exactly when there is a clamp or two distinct pinned points.
fn carries_load(supports: &[(f64, SupportKind)]) -> bool {
    let clamped = supports
        .iter()
        .any(|&(_, kind)| kind == SupportKind::Clamped);
    let mut positions = supports.iter().map(|&(xi, _)| xi);
    let spread = positions
        .next()
        .is_some_and(|first| positions.any(|xi| libm::fabs(xi - first) > MERGE));
    clamped || spread
}

/// Stiffness of a unit-EI Hermite element of length h, unknowns (w₁, w₁′, w₂, w₂′).
fn element_stiffness(h: f64) -> [[f64; 4]; 4] {
    let k = 1.0 / (h * h * h);
    let (a, b, c, d) = (12.0 * k, 6.0 * h * k, 4.0 * h * h * k, 2.0 * h * h * k);
    [[a, b, -a, b], [b, c, -b, d], [-a, -b, a, -b], [b, d, -b, c]]
}

/// The bending damping matrix B = 2 ζ M^½ (M^-½ K M^-½)^½ M^½ with M = diag(masses), K symmetric
/// positive definite, so that every bending mode gets damping ratio ζ.
///
/// Inputs are expected to be validated (see `params::bending`); where they are not (sizes that do
/// not match, masses not positive, entries not finite) the result is all NaN rather than a panic.
pub fn modal_damping(stiffness: &DMatrix<f64>, masses: &[f64], zeta: f64) -> DMatrix<f64> {
    let n = masses.len();
    let usable = stiffness.shape() == (n, n)
        && stiffness.iter().all(|k| k.is_finite())
        && masses.iter().all(|&m| m.is_finite() && m > 0.0)
        && zeta.is_finite();
    if !usable {
        return DMatrix::from_element(n, n, f64::NAN);
    }
    let root_mass: Vec<f64> = masses.iter().map(|&m| libm::sqrt(m)).collect();
    let scaled = DMatrix::from_fn(n, n, |i, j| {
        0.5 * (stiffness[(i, j)] + stiffness[(j, i)]) / (root_mass[i] * root_mass[j])
    });
    let eigen = SymmetricEigen::new(scaled);
    // Rounding can leave a tiny negative eigenvalue of a nearly singular K; its root is 0.
    let roots = eigen.eigenvalues.map(|lambda| libm::sqrt(lambda.max(0.0)));
    let vectors = &eigen.eigenvectors;
    let root = vectors * DMatrix::from_diagonal(&roots) * vectors.transpose();
    // Each factor is symmetric in (i, j) as computed, so B is exactly symmetric.
    DMatrix::from_fn(n, n, |i, j| {
        2.0 * zeta * (0.5 * (root[(i, j)] + root[(j, i)])) * (root_mass[i] * root_mass[j])
    })
}
