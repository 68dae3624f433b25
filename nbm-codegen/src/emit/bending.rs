//! The dense bending block of many stations as loops over the K and B tables, instead of
//! unrolled: its forces, its energy, and its entries in the matrices and Jacobians.

use nbm_core::ir::{Factor, Force, Ir, Param, Term, Var};
use proc_macro2::TokenStream;
use quote::quote;

use super::terms::index;
use super::Emitter;

/// Bending blocks with at least this many stations are emitted as loops over the K and B tables
/// instead of unrolled: the block is dense, so unrolled it is O(B²) statements in every method,
/// and LLVM's time grows faster than linearly with the size of a function.
pub const BENDING_LOOP_MIN: usize = 8;

/// The bending block as a loop: its B coordinates are `first..first + count`, the last of q.
#[derive(Clone, Copy)]
pub struct BendingLoop {
    pub first: usize,
    pub count: usize,
}

impl BendingLoop {
    /// The loop form, where the IR has the shape it relies on: the bending coordinates contiguous
    /// at the end of q, and row `w_b` holding `+ Σ_l K_bl w_l + B_bl ẇ_l` (`Force::Bending(b)`,
    /// not through a cam) with exactly those terms, and no other force holding K or B.
    pub fn of(ir: &Ir, min: usize) -> Option<BendingLoop> {
        let bendings = &ir.layout.bendings;
        let count = bendings.len();
        let first = ir.dof().checked_sub(count)?;
        if count < min
            || bendings
                .iter()
                .enumerate()
                .any(|(b, w)| w.coord != first + b)
        {
            return None;
        }
        for row in &ir.rows {
            for usage in &row.forces {
                if let Force::Bending(b) = usage.force {
                    if usage.negative || usage.through_cam.is_some() || row.coord != first + b {
                        return None;
                    }
                }
            }
        }
        for force in ir.forces() {
            let terms = ir.force_terms(force);
            let expected: Vec<Term> = match force {
                Force::Bending(b) => (0..count)
                    .flat_map(|l| {
                        let w = first + l;
                        [
                            (Param::BendingStiffness(b, l), Var::Pos(w)),
                            (Param::BendingDamping(b, l), Var::Vel(w)),
                        ]
                    })
                    .map(|(param, var)| Term {
                        gate: None,
                        negative: false,
                        param: Some(param),
                        factor: Factor::One,
                        var,
                    })
                    .collect(),
                _ if terms.iter().any(|t| {
                    matches!(
                        t.param,
                        Some(Param::BendingStiffness(..) | Param::BendingDamping(..))
                    )
                }) =>
                {
                    return None
                }
                _ => continue,
            };
            if terms != expected {
                return None;
            }
        }
        Some(BendingLoop { first, count })
    }

    /// Whether `(col, row)` of Mb, Mc, ∂r/∂q or ∂r/∂q̇ lies in the block the loop writes.
    fn contains(&self, col: usize, row: usize) -> bool {
        col >= self.first && row >= self.first
    }

    /// `let bending = [f64; B]`, `bending[b]` = Σ_l K_bl w_l + B_bl ẇ_l, accumulated column by
    /// column (independent sums per station, which vectorize).
    fn forces(&self) -> TokenStream {
        let (first, count) = (index(self.first), index(self.count));
        quote! {
            // S4 bending: the shaft's elastic and damping forces on every bending station.
            let mut bending = [0.0; #count];
            for (((k, d), w), wd) in self
                .bending_stiffness
                .iter()
                .zip(&self.bending_damping)
                .zip(q.iter().skip(#first))
                .zip(qd.iter().skip(#first))
            {
                for ((force, k), d) in bending.iter_mut().zip(k).zip(d) {
                    *force += k * w + d * wd;
                }
            }
        }
    }

    /// ½ wᵀ K w, through K w accumulated column by column.
    pub fn energy(&self) -> TokenStream {
        let (first, count) = (index(self.first), index(self.count));
        quote! {{
            // S4 bending: ½ wᵀ K w.
            let mut kw = [0.0; #count];
            for (k, w) in self.bending_stiffness.iter().zip(q.iter().skip(#first)) {
                for (kw, k) in kw.iter_mut().zip(k) {
                    *kw += k * w;
                }
            }
            let mut wkw = 0.0;
            for (kw, w) in kw.iter().zip(q.iter().skip(#first)) {
                wkw += w * kw;
            }
            0.5 * wkw
        }}
    }

    /// `dst_k[first + l][first + b] = K_bl` and `dst_d[first + l][first + b] = B_bl`, one column
    /// at a time (the tables are stored by column: `self.bending_stiffness[l][b]` is K_bl).
    pub fn copy_blocks(&self, dst_k: &TokenStream, dst_d: &TokenStream) -> TokenStream {
        let first = index(self.first);
        let copy = |dst: &TokenStream, table: TokenStream| {
            quote! {
                for (dst, src) in #dst.iter_mut().skip(#first).zip(&self.#table) {
                    for (dst, src) in dst.iter_mut().skip(#first).zip(src) {
                        *dst = *src;
                    }
                }
            }
        };
        let k = copy(dst_k, quote!(bending_stiffness));
        let d = copy(dst_d, quote!(bending_damping));
        quote! {
            // S4 bending: the K and B blocks.
            #k
            #d
        }
    }
}

impl Emitter<'_> {
    /// Whether entry `(col, row)` of Mb, Mc, ∂r/∂q or ∂r/∂q̇ is written by the loop first, so
    /// that the unrolled terms add to it.
    pub(super) fn in_bending_block(&self, col: usize, row: usize) -> bool {
        self.bending_loop
            .is_some_and(|block| block.contains(col, row))
    }

    /// `let bending = [..]`, the loop's bending forces, for the residual and the acceleration.
    pub(super) fn bending_forces(&self) -> Option<TokenStream> {
        self.bending_loop.map(|block| block.forces())
    }

    /// The parameter of the helpers of a split residual or acceleration taking those forces.
    pub(super) fn bending_param(&self) -> Option<TokenStream> {
        self.bending_loop.map(|block| {
            let b = index(block.count);
            quote! { bending: &[f64; #b], }
        })
    }

    /// The argument the callers of those helpers pass.
    pub(super) fn bending_arg(&self) -> Option<TokenStream> {
        self.bending_loop.map(|_| quote! { &bending, })
    }
}
