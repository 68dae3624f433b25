//! Large models: every method split into `#[inline(never)]` helpers, each over the rows of a
//! bounded number of branches.

use nbm_core::ir::{Force, Row};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::terms::follower_cams;
use super::Emitter;

/// Models with more branches than this have each method split into parts of at most this many
/// branches, each an `#[inline(never)]` helper: the time of type checking and of LLVM's passes
/// (SLP vectorization, dead-store elimination) grows faster than linearly with the size of a
/// function, so bounded parts keep compile time linear in n. The 16-BM stays in one piece.
pub const BRANCHES_PER_PART: usize = 16;

/// How the methods cover the rows.
pub enum Plan<'a> {
    /// Every row in one piece, in the IR's order.
    Whole(Vec<&'a Row>),
    Split(Split<'a>),
}

/// The parts of a split model.
pub struct Split<'a> {
    /// The rows of each part, in coordinate order within a part.
    pub parts: Vec<Vec<&'a Row>>,
    /// The parts of `acceleration`: `parts` where forward substitution can follow them, or else
    /// one part of every row.
    pub acceleration_parts: Vec<Vec<&'a Row>>,
    /// The forces whose potential energy each part adds.
    pub energy_forces: Vec<Vec<Force>>,
}

impl<'a> Plan<'a> {
    pub fn new(emitter: &Emitter<'a>) -> Plan<'a> {
        let ir = emitter.ir;
        let parts = emitter.parts();
        if parts.len() <= 1 {
            return Plan::Whole(ir.rows.iter().collect());
        }
        // Forward substitution needs each cam station's acceleration before the followers of
        // the cam: in the same part, or an earlier one.
        let part_of = |coord: usize| {
            parts
                .iter()
                .position(|p| p.iter().any(|r| r.coord == coord))
        };
        let ordered = parts.iter().enumerate().all(|(k, part)| {
            follower_cams(part)
                .into_iter()
                .all(|c| part_of(ir.cam_coord(c)).is_some_and(|p| p <= k))
        });
        let acceleration_parts = if ordered {
            parts.clone()
        } else {
            vec![ir.rows.iter().collect()]
        };
        // Each potential energy goes with the part of the first row that uses the force.
        let mut energy_forces: Vec<Vec<Force>> = vec![Vec::new(); parts.len()];
        for force in ir.forces() {
            let first = parts.iter().position(|part| {
                part.iter()
                    .any(|row| row.forces.iter().any(|u| u.force == force))
            });
            energy_forces[first.unwrap_or(0)].push(force);
        }
        Plan::Split(Split {
            parts,
            acceleration_parts,
            energy_forces,
        })
    }
}

impl<'a> Emitter<'a> {
    /// The rows of each part of a split method, in coordinate order within a part. Models of at
    /// most [`BRANCHES_PER_PART`] branches have one part (no split); larger ones have parts of
    /// consecutive branches, each row going with the branch of its coordinate (the motor with
    /// the first).
    pub(super) fn parts(&self) -> Vec<Vec<&'a Row>> {
        let l = &self.ir.layout;
        let branches = l.branch_count();
        if branches <= BRANCHES_PER_PART {
            return vec![self.ir.rows.iter().collect()];
        }
        let count = branches.div_ceil(BRANCHES_PER_PART);
        let size = branches.div_ceil(count);
        let mut branch_of = vec![1; self.ir.dof()];
        let owners = l
            .stations
            .iter()
            .map(|s| (s.coord, s.branch))
            .chain(l.mains.iter().map(|m| (m.coord, m.branch)))
            .chain(l.additionals.iter().map(|a| (a.coord, a.branch)))
            .chain(l.bendings.iter().map(|w| (w.coord, w.branch)));
        for (coord, branch) in owners {
            branch_of[coord] = branch;
        }
        let mut parts = vec![Vec::new(); count];
        for row in &self.ir.rows {
            parts[(branch_of[row.coord] - 1) / size].push(row);
        }
        parts.retain(|part| !part.is_empty());
        parts
    }
}

/// The helpers of the parts of every method, in the order the methods emit them.
#[derive(Default)]
pub struct Helpers(Vec<TokenStream>);

impl Helpers {
    /// `method` part by part: for part k, a helper `__<method>_part<k>(&self, <params>) <output>`
    /// with the body `body(k, rows)`, kept here; returns the calls `call(helper)`, in order.
    pub fn split(
        &mut self,
        method: &str,
        parts: &[Vec<&Row>],
        params: &TokenStream,
        output: &TokenStream,
        body: impl Fn(usize, &[&Row]) -> TokenStream,
        call: impl Fn(&Ident) -> TokenStream,
    ) -> Vec<TokenStream> {
        parts
            .iter()
            .enumerate()
            .map(|(k, rows)| {
                let ident = format_ident!("__{method}_part{k}");
                let doc = format!("Part {k} of `{method}`: a bounded share of the model's rows.");
                let body = body(k, rows);
                self.0.push(quote! {
                    #[doc = #doc]
                    #[inline(never)]
                    fn #ident(&self, #params) #output {
                        #body
                    }
                });
                call(&ident)
            })
            .collect()
    }

    /// `impl Name` with every helper, if the model is split.
    pub fn into_impl(self, name: &Ident) -> Option<TokenStream> {
        let helpers = self.0;
        (!helpers.is_empty()).then(|| {
            quote! {
                #[allow(unused_variables, unused_mut, clippy::all)]
                impl #name {
                    #(#helpers)*
                }
            }
        })
    }
}
