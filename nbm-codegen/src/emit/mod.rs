//! Emitting the model: the struct, its parameters, validation, and `impl Model<N>` as straight-line
//! code over structural nonzeros only, read off the IR.
//!
//! Compile time is kept linear in the number of branches (`scripts/compile-times.sh`): a dense
//! bending block is a loop over the K and B tables ([`BENDING_LOOP_MIN`]), large models split
//! every method into `#[inline(never)]` parts of a bounded number of branches
//! ([`BRANCHES_PER_PART`]), `new` validates each kind of element in a loop, and no expression or
//! array literal grows with n in a way rustc handles quadratically.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use nbm_core::ir::{Factor, Force, Inertial, Ir, Param, Row, Term, Var};
use nbm_core::symbolic::{self, Format};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::front::Lowered;
use crate::input::Input;

mod values;

/// `include_bytes!` of the descriptor file, so that cargo rebuilds the user crate when it changes.
pub fn track_file(file: Option<&Path>) -> TokenStream {
    match file.and_then(Path::to_str) {
        Some(path) => quote! { const _: &[u8] = ::core::include_bytes!(#path); },
        None => TokenStream::new(),
    }
}

fn index(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

pub fn expand(input: &Input, model: &Lowered) -> TokenStream {
    let ir = &model.ir;
    let l = &ir.layout;
    let vis = &input.vis;
    let name = &input.name;
    let params_name = format_ident!("{}Params", name);
    let n = index(l.dof());
    let s = index(l.stations.len());
    let c = index(l.cams.len());
    let r = index(l.mains.len());
    let a = index(l.additionals.len());
    let b = index(l.bendings.len());
    let coordinates = &l.coordinates;
    let cam_branches = l.cams.iter().map(|cam| index(cam.branch));
    let text = symbolic::render(ir, Format::Text);
    let latex = symbolic::render(ir, Format::Latex);
    let mathematica = symbolic::render(ir, Format::Mathematica);
    let descriptor = l.descriptor_yaml();
    let track = track_file(model.file.as_deref());
    let bending_field = (!l.bendings.is_empty()).then(|| {
        quote! { pub bending: ::nbm_runtime::params::BendingParams<#b>, }
    });
    let new = constructor(ir, &params_name);
    let model_impl = Emitter::new(ir).model_impl(name);
    let from_values = values::from_values(ir, name, &params_name);
    let default = model
        .params
        .as_ref()
        .map(|p| values::default_impl(ir, &params_name, p));
    let params_doc =
        format!("Every parameter of [`{name}`], element by element in coordinate order (SPEC §3).");
    let model_doc = format!(
        "An n-BM with {} branches and {} degrees of freedom, compiled by `nbm_model!`.\n\n\
         Coordinates: `{}`.",
        l.branch_count(),
        l.dof(),
        coordinates.join("`, `")
    );

    quote! {
        #track

        #[doc = #params_doc]
        #[derive(Clone, Debug)]
        #vis struct #params_name {
            pub motor: ::nbm_runtime::params::MotorParams,
            pub stations: [::nbm_runtime::params::StationParams; #s],
            pub cams: [::nbm_runtime::params::CamParams; #c],
            pub mains: [::nbm_runtime::params::MainParams; #r],
            pub additionals: [::nbm_runtime::params::AdditionalParams; #a],
            #bending_field
        }

        #[doc = #model_doc]
        #[derive(Clone, Debug)]
        #vis struct #name {
            inertia: [f64; #n],
            inv_inertia: [f64; #n],
            shaft_stiffness: [f64; #s],
            shaft_damping: [f64; #s],
            chain_stiffness: [f64; #r],
            chain_damping: [f64; #r],
            closing_stiffness: [f64; #r],
            closing_damping: [f64; #r],
            closing_force: [f64; #r],
            additional_stiffness: [f64; #a],
            additional_damping: [f64; #a],
            bending_stiffness: [[f64; #b]; #b],
            bending_damping: [[f64; #b]; #b],
            cams: [::nbm_runtime::position::Cam; #c],
            drive: ::nbm_runtime::drive::Drive,
        }

        #[allow(clippy::all)]
        impl #name {
            /// Degrees of freedom, N.
            pub const DOF: usize = #n;
            /// Coordinate names in order (SPEC §2.3).
            pub const COORDINATES: [&'static str; #n] = [#(#coordinates),*];
            /// The symbolic model (element forces, residual, Mj, Mb, Mc, Feq) as plain text.
            pub const EQUATIONS_TEXT: &'static str = #text;
            /// The symbolic model as LaTeX.
            pub const EQUATIONS_LATEX: &'static str = #latex;
            /// The symbolic model as Mathematica input, to compare with the original tool.
            pub const EQUATIONS_MATHEMATICA: &'static str = #mathematica;
            /// The structure (DE and MVE) this model was compiled from, as YAML.
            pub const DESCRIPTOR: &'static str = #descriptor;

            /// The branch (1-based) of each cam, in the order of `Model::cams` (SPEC §2.1).
            pub const CAM_BRANCHES: [usize; #c] = [#(#cam_branches),*];

            #new
        }

        #from_values
        #default
        #model_impl
    }
}

/// The first coordinate of a block of elements, whose coordinates are consecutive (SPEC §2.3).
fn first_coord(coords: impl IntoIterator<Item = usize>, after: usize) -> usize {
    let coords: Vec<usize> = coords.into_iter().collect();
    let first = coords.first().copied().unwrap_or(after);
    assert!(
        coords.iter().enumerate().all(|(i, &c)| c == first + i),
        "nbm-macros: the coordinates of a block are consecutive"
    );
    first
}

/// `Name::new`: validates every parameter, naming the element, and precomputes coefficients.
///
/// Each kind of element is validated by a loop over its parameter records, zipped with the
/// coordinate names: the code is the same size for any number of branches, and the elements are
/// checked in the same order as unrolled (coordinate order, kind after kind).
fn constructor(ir: &Ir, params_name: &proc_macro2::Ident) -> TokenStream {
    let l = &ir.layout;
    let nbm = quote! { ::nbm_runtime::__private };
    let n = index(l.dof());
    let stations = first_coord(l.stations.iter().map(|s| s.coord), 1);
    let mains = first_coord(l.mains.iter().map(|m| m.coord), 1 + l.stations.len());
    let additionals = first_coord(l.additionals.iter().map(|a| a.coord), mains + l.mains.len());
    let bendings = first_coord(
        l.bendings.iter().map(|w| w.coord),
        additionals + l.additionals.len(),
    );

    // The inertia of every coordinate: (params records, member, label, first coordinate).
    let inertia_loop = |records: TokenStream, member: TokenStream, label: &str, first: usize| {
        let first = index(first);
        quote! {
            for ((inertia, record), name) in inertia
                .iter_mut()
                .skip(#first)
                .zip(&params.#records)
                .zip(names.iter().skip(#first))
            {
                *inertia = #nbm::positive(record.#member, name, #label)?;
            }
        }
    };
    let station_inertia = inertia_loop(quote!(stations), quote!(inertia), "inertia", stations);
    let main_inertia = inertia_loop(quote!(mains), quote!(mass), "mass", mains);
    let additional_inertia = inertia_loop(quote!(additionals), quote!(mass), "mass", additionals);
    let bending_inertia = (!l.bendings.is_empty()).then(|| {
        let first = index(bendings);
        quote! {
            for (inertia, mass) in inertia.iter_mut().skip(#first).zip(bending.masses) {
                *inertia = mass;
            }
        }
    });

    // One stiffness/damping pair per element kind: (params records, member path, label prefix,
    // first coordinate, field names, count).
    let spring = |records: TokenStream,
                  member: TokenStream,
                  label: &str,
                  first: usize,
                  stiffness: &str,
                  damping: &str,
                  count: usize| {
        let stiffness_field = format_ident!("{stiffness}");
        let damping_field = format_ident!("{damping}");
        let stiffness_label = format!("{label}stiffness");
        let damping_label = format!("{label}damping");
        let (first, count) = (index(first), index(count));
        quote! {
            let mut #stiffness_field = [0.0; #count];
            for ((stiffness, record), name) in #stiffness_field
                .iter_mut()
                .zip(&params.#records)
                .zip(names.iter().skip(#first))
            {
                *stiffness = #nbm::non_negative(record #member .stiffness, name, #stiffness_label)?;
            }
            let mut #damping_field = [0.0; #count];
            for ((((damping, record), stiffness), inertia), name) in #damping_field
                .iter_mut()
                .zip(&params.#records)
                .zip(&#stiffness_field)
                .zip(inertia.iter().skip(#first))
                .zip(names.iter().skip(#first))
            {
                *damping = #nbm::damping_coefficient(
                    record #member .damping,
                    *stiffness,
                    *inertia,
                    name,
                    #damping_label,
                )?;
            }
        }
    };
    let (s, r, a) = (l.stations.len(), l.mains.len(), l.additionals.len());
    let shafts = spring(
        quote!(stations),
        quote!(),
        "",
        stations,
        "shaft_stiffness",
        "shaft_damping",
        s,
    );
    let chains = spring(
        quote!(mains),
        quote!(),
        "",
        mains,
        "chain_stiffness",
        "chain_damping",
        r,
    );
    let closings = spring(
        quote!(mains),
        quote!(.closing),
        "closing.",
        mains,
        "closing_stiffness",
        "closing_damping",
        r,
    );
    let additional_springs = spring(
        quote!(additionals),
        quote!(),
        "",
        additionals,
        "additional_stiffness",
        "additional_damping",
        a,
    );
    let (first_main, r) = (index(mains), index(r));
    let forces = quote! {
        let mut closing_force = [0.0; #r];
        for ((force, record), name) in closing_force
            .iter_mut()
            .zip(&params.mains)
            .zip(names.iter().skip(#first_main))
        {
            *force = #nbm::finite(record.closing.force, name, "closing.force")?;
        }
    };
    // One `let` per cam rather than an array of `?`s: each early return then drops the cams built
    // so far through one shared chain of drops, where in an array literal every `?` would drop
    // all of the elements before it on its own (O(C²) code).
    let cam_idents: Vec<_> = (0..l.cams.len()).map(|i| format_ident!("cam{i}")).collect();
    let cams = l.cams.iter().enumerate().map(|(i, cam)| {
        let (ident, i, name) = (&cam_idents[i], index(i), format!("cam{}", cam.branch));
        quote! { let #ident = #nbm::cam(&params.cams[#i], #name)?; }
    });
    let b = index(l.bendings.len());
    let bending = if l.bendings.is_empty() {
        quote! {
            let bending_stiffness: [[f64; 0]; 0] = [];
            let bending_damping: [[f64; 0]; 0] = [];
        }
    } else {
        let bending_names = l.bendings.iter().map(|w| &l.coordinates[w.coord]);
        quote! {
            let bending: #nbm::Bending<#b> = #nbm::bending(&params.bending, [#(#bending_names),*])?;
            // By column, as nalgebra stores them: `bending_stiffness[l][b]` is K_bl.
            let bending_stiffness = bending.stiffness.data.0;
            let bending_damping = bending.damping.data.0;
        }
    };

    quote! {
        /// Validates `params` and builds the model. The error names the element (by its
        /// coordinate, or `cam<j>`) and the parameter.
        pub fn new(params: #params_name) -> ::core::result::Result<Self, ::nbm_runtime::ParamError> {
            #nbm::validate_drive(&params.motor.drive, "phi0")?;
            #bending
            let names = Self::COORDINATES;
            let mut inertia = [0.0; #n];
            inertia[0] = #nbm::positive(params.motor.inertia, "phi0", "inertia")?;
            #station_inertia
            #main_inertia
            #additional_inertia
            #bending_inertia
            #shafts
            #chains
            #closings
            #additional_springs
            #forces
            #(#cams)*
            let cams = [#(#cam_idents),*];
            ::core::result::Result::Ok(Self {
                inv_inertia: inertia.map(|i| 1.0 / i),
                inertia,
                shaft_stiffness,
                shaft_damping,
                chain_stiffness,
                chain_damping,
                closing_stiffness,
                closing_damping,
                closing_force,
                additional_stiffness,
                additional_damping,
                bending_stiffness,
                bending_damping,
                cams,
                drive: params.motor.drive,
            })
        }
    }
}

/// A signed sum `a - b + c` (`0.0` when empty).
fn signed_sum(items: &[(bool, TokenStream)]) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, (negative, item)) in items.iter().enumerate() {
        out.extend(match (k, negative) {
            (0, false) => quote! { #item },
            (0, true) => quote! { -#item },
            (_, false) => quote! { + #item },
            (_, true) => quote! { - #item },
        });
    }
    if out.is_empty() {
        quote! { 0.0 }
    } else {
        out
    }
}

/// A product of the non-unit factors (`1.0` when all are unit).
fn product(parts: impl IntoIterator<Item = Option<TokenStream>>) -> TokenStream {
    parts
        .into_iter()
        .flatten()
        .reduce(|product, part| quote! { #product * #part })
        .unwrap_or_else(|| quote! { 1.0 })
}

/// Bending blocks with at least this many stations are emitted as loops over the K and B tables
/// instead of unrolled: the block is dense, so unrolled it is O(B²) statements in every method,
/// and LLVM's time grows faster than linearly with the size of a function.
const BENDING_LOOP_MIN: usize = 8;

/// Models with more branches than this have each method split into parts of at most this many
/// branches, each an `#[inline(never)]` helper: the time of type checking and of LLVM's passes
/// (SLP vectorization, dead-store elimination) grows faster than linearly with the size of a
/// function, so bounded parts keep compile time linear in n. The 16-BM stays in one piece.
const BRANCHES_PER_PART: usize = 16;

/// The bending block as a loop: its B coordinates are `first..first + count`, the last of q.
#[derive(Clone, Copy)]
struct BendingLoop {
    first: usize,
    count: usize,
}

impl BendingLoop {
    /// The loop form, where the IR has the shape it relies on: the bending coordinates contiguous
    /// at the end of q, and row `w_b` holding `+ Σ_l K_bl w_l + B_bl ẇ_l` (`Force::Bending(b)`,
    /// not through a cam) with exactly those terms, and no other force holding K or B.
    fn of(ir: &Ir, min: usize) -> Option<BendingLoop> {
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
    fn energy(&self) -> TokenStream {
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
    fn copy_blocks(&self, dst_k: &TokenStream, dst_d: &TokenStream) -> TokenStream {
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

struct Emitter<'a> {
    ir: &'a Ir,
    /// Set when the bending block is emitted as loops (see [`BENDING_LOOP_MIN`]).
    bending_loop: Option<BendingLoop>,
}

/// Which matrix of `Jacobians` an entry belongs to.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Partial {
    Q,
    Qd,
    Qdd,
}

impl<'a> Emitter<'a> {
    fn new(ir: &'a Ir) -> Emitter<'a> {
        Emitter {
            ir,
            bending_loop: BendingLoop::of(ir, BENDING_LOOP_MIN),
        }
    }

    /// The terms of a row, without those of the bending forces where the loop writes them.
    fn row_terms(&self, row: &Row) -> Vec<Term> {
        if self.bending_loop.is_none() {
            return self.ir.row_terms(row);
        }
        let unrolled = Row {
            forces: row
                .forces
                .iter()
                .filter(|usage| !matches!(usage.force, Force::Bending(_)))
                .copied()
                .collect(),
            ..row.clone()
        };
        self.ir.row_terms(&unrolled)
    }
}

impl Emitter<'_> {
    fn param(&self, param: Param) -> TokenStream {
        let (field, i) = match param {
            Param::Inertia(k) => ("inertia", k),
            Param::ShaftStiffness(s) => ("shaft_stiffness", s),
            Param::ShaftDamping(s) => ("shaft_damping", s),
            Param::ChainStiffness(i) => ("chain_stiffness", i),
            Param::ChainDamping(i) => ("chain_damping", i),
            Param::ClosingStiffness(i) => ("closing_stiffness", i),
            Param::ClosingDamping(i) => ("closing_damping", i),
            Param::ClosingForce(i) => ("closing_force", i),
            Param::AdditionalStiffness(a) => ("additional_stiffness", a),
            Param::AdditionalDamping(a) => ("additional_damping", a),
            // K and B are stored by column (nalgebra's layout): entry (a, b) is `[b][a]`.
            Param::BendingStiffness(a, b) => {
                let (a, b) = (index(a), index(b));
                return quote! { self.bending_stiffness[#b][#a] };
            }
            Param::BendingDamping(a, b) => {
                let (a, b) = (index(a), index(b));
                return quote! { self.bending_damping[#b][#a] };
            }
        };
        let field = format_ident!("{field}");
        let i = index(i);
        quote! { self.#field[#i] }
    }

    fn cam(cam: usize) -> proc_macro2::Ident {
        format_ident!("cam{cam}")
    }

    fn cam_rate(&self, cam: usize) -> TokenStream {
        let phi = index(self.ir.cam_coord(cam));
        quote! { qd[#phi] }
    }

    fn factor(&self, factor: Factor) -> Option<TokenStream> {
        match factor {
            Factor::One => None,
            Factor::Lift(c) => {
                let cam = Self::cam(c);
                Some(quote! { #cam.value })
            }
            Factor::Slope(c) => {
                let cam = Self::cam(c);
                Some(quote! { #cam.d1 })
            }
            Factor::CurvatureRate(c) => {
                let (cam, rate) = (Self::cam(c), self.cam_rate(c));
                Some(quote! { (#cam.d2 * #rate) })
            }
            Factor::Drive => Some(quote! { drive.value }),
        }
    }

    fn var(var: Var) -> Option<TokenStream> {
        match var {
            Var::Acc(k) => {
                let k = index(k);
                Some(quote! { qdd[#k] })
            }
            Var::Vel(k) => {
                let k = index(k);
                Some(quote! { qd[#k] })
            }
            Var::Pos(k) => {
                let k = index(k);
                Some(quote! { q[#k] })
            }
            Var::One => None,
        }
    }

    fn coefficient(&self, t: &Term) -> TokenStream {
        product([t.param.map(|p| self.param(p)), self.factor(t.factor)])
    }

    /// Bindings `camK` for the cams in `cams`: each position function evaluated once per call.
    fn cam_bindings(&self, cams: &BTreeSet<usize>) -> TokenStream {
        let bindings = cams.iter().map(|&c| {
            let (ident, ci, phi) = (Self::cam(c), index(c), index(self.ir.cam_coord(c)));
            quote! { let #ident = self.cams[#ci].eval(q[#phi]); }
        });
        quote! { #(#bindings)* }
    }

    fn force_ident(force: Force) -> proc_macro2::Ident {
        match force {
            Force::Drive => format_ident!("drive"),
            Force::Shaft(s) => format_ident!("shaft{s}"),
            Force::Chain(i) => format_ident!("chain{i}"),
            Force::Closing(i) => format_ident!("closing{i}"),
            Force::Additional(a) => format_ident!("additional{a}"),
            Force::Bending(b) => format_ident!("bending{b}"),
        }
    }

    /// The forces the rows use, once each, in the order the rows first use them; without the
    /// bending forces when the loop computes them.
    fn forces_of(&self, rows: &[&Row]) -> Vec<Force> {
        let mut forces = Vec::new();
        for usage in rows.iter().flat_map(|row| &row.forces) {
            let looped = matches!(usage.force, Force::Bending(_)) && self.bending_loop.is_some();
            if !looped && !forces.contains(&usage.force) {
                forces.push(usage.force);
            }
        }
        forces
    }

    /// The cams whose lift the rows' residual or acceleration needs: in their forces' terms,
    /// forces acting through a cam, and follower inertia.
    fn force_cams(&self, rows: &[&Row]) -> BTreeSet<usize> {
        let mut cams: BTreeSet<usize> = self
            .forces_of(rows)
            .into_iter()
            .filter(|&force| force != Force::Drive)
            .flat_map(|force| self.ir.force_terms(force))
            .filter_map(|t| factor_cam(t.factor))
            .collect();
        for row in rows {
            cams.extend(row.forces.iter().filter_map(|usage| usage.through_cam));
        }
        cams.extend(follower_cams(rows));
        cams
    }

    /// The value of an element force other than the drive: the signed sum of its terms, each
    /// `param * factor * var`, in the IR's order.
    fn force_value(&self, force: Force) -> TokenStream {
        let terms: Vec<(bool, TokenStream)> = self
            .ir
            .force_terms(force)
            .iter()
            .map(|t| {
                (
                    t.negative,
                    product([
                        t.param.map(|p| self.param(p)),
                        self.factor(t.factor),
                        Self::var(t.var),
                    ]),
                )
            })
            .collect();
        signed_sum(&terms)
    }

    /// One binding per element force the rows use; the drive as `drive`.
    fn force_bindings(&self, rows: &[&Row]) -> TokenStream {
        let bindings = self.forces_of(rows).into_iter().map(|force| {
            let ident = Self::force_ident(force);
            if force == Force::Drive {
                return quote! { let drive = self.drive.torque(t, q[0], qd[0]); };
            }
            let value = self.force_value(force);
            quote! { let #ident = #value; }
        });
        quote! { #(#bindings)* }
    }

    /// The body of `contact_force`: one arm per cam with the value of its contact force (the
    /// chain element of its first main mass), as the rows compute it, and NaN for any other
    /// index.
    fn contact_force(&self) -> TokenStream {
        let cams = self.ir.layout.cams.len();
        if cams == 0 {
            return quote! { f64::NAN };
        }
        let arms = (0..cams).map(|c| {
            let force = self
                .ir
                .contact(c)
                .expect("nbm-macros: every cam drives a first main mass");
            let needed: BTreeSet<usize> = self
                .ir
                .force_terms(force)
                .iter()
                .filter_map(|t| factor_cam(t.factor))
                .collect();
            let bindings = self.cam_bindings(&needed);
            let value = self.force_value(force);
            let c = index(c);
            quote! { #c => { #bindings #value } }
        });
        quote! {
            let [q] = &q.data.0;
            let [qd] = &qd.data.0;
            match cam {
                #(#arms)*
                _ => f64::NAN,
            }
        }
    }

    /// `Σ ± force` of a row (the residual without its inertial part).
    fn row_forces(&self, row: &Row) -> TokenStream {
        let items: Vec<(bool, TokenStream)> = row
            .forces
            .iter()
            .map(|usage| {
                let ident = Self::force_ident(usage.force);
                let value = match usage.force {
                    Force::Drive => quote! { #ident.value },
                    Force::Bending(b) if self.bending_loop.is_some() => {
                        let b = index(b);
                        quote! { bending[#b] }
                    }
                    _ => quote! { #ident },
                };
                let through = usage.through_cam.map(|c| {
                    let cam = Self::cam(c);
                    quote! { #cam.d1 }
                });
                (usage.negative, product([Some(value), through]))
            })
            .collect();
        signed_sum(&items)
    }

    /// `P̈` of each cam in `cams` from the accelerations in `source`.
    fn cam_accelerations(&self, cams: &BTreeSet<usize>, source: &TokenStream) -> TokenStream {
        let bindings = cams.iter().map(|&c| {
            let (ident, pdd, phi) = (
                Self::cam(c),
                format_ident!("lift_acc{c}"),
                index(self.ir.cam_coord(c)),
            );
            quote! { let #pdd = #ident.d1 * #source[#phi] + #ident.d2 * qd[#phi] * qd[#phi]; }
        });
        quote! { #(#bindings)* }
    }

    /// The residual of `rows`.
    fn residual(&self, rows: &[&Row]) -> TokenStream {
        let statements = rows.iter().map(|row| {
            let k = index(row.coord);
            let inertia = self.param(Param::Inertia(row.coord));
            let forces = self.row_forces(row);
            match row.inertial {
                Inertial::Plain => quote! { r[#k] = #inertia * qdd[#k] + #forces; },
                Inertial::Follower { cam } => {
                    let pdd = format_ident!("lift_acc{cam}");
                    quote! { r[#k] = #inertia * (#pdd + qdd[#k]) + #forces; }
                }
            }
        });
        let cams = self.cam_bindings(&self.force_cams(rows));
        let forces = self.force_bindings(rows);
        let lift_acc = self.cam_accelerations(&follower_cams(rows), &quote!(qdd));
        quote! {
            #cams
            #forces
            #lift_acc
            #(#statements)*
        }
    }

    /// Forward substitution on the lower-triangular Mj for `rows`: shaft and bending rows hold
    /// one acceleration each; follower rows add Π′ φ̈ of their cam station, known by then (in
    /// `rows`, or in a part before).
    fn acceleration(&self, rows: &[&Row]) -> TokenStream {
        let solve = |row: &&Row| {
            let k = index(row.coord);
            let forces = self.row_forces(row);
            match row.inertial {
                Inertial::Plain => quote! { qdd[#k] = -(#forces) * self.inv_inertia[#k]; },
                Inertial::Follower { cam } => {
                    let pdd = format_ident!("lift_acc{cam}");
                    quote! { qdd[#k] = -(#forces) * self.inv_inertia[#k] - #pdd; }
                }
            }
        };
        let plain = rows
            .iter()
            .filter(|row| row.inertial == Inertial::Plain)
            .map(solve);
        let followers = rows
            .iter()
            .filter(|row| row.inertial != Inertial::Plain)
            .map(solve);
        let cams = self.cam_bindings(&self.force_cams(rows));
        let forces = self.force_bindings(rows);
        let lift_acc = self.cam_accelerations(&follower_cams(rows), &quote!(qdd));
        quote! {
            #cams
            #forces
            #(#plain)*
            #lift_acc
            #(#followers)*
        }
    }

    /// The writes of `rows`' entries of Mj, Mb, Mc and Feq (the matrices zeroed, and the bending
    /// block written by its loop, before).
    fn matrices(&self, rows: &[&Row]) -> TokenStream {
        let mut entries: BTreeMap<(u8, usize, usize), Vec<(bool, TokenStream)>> = BTreeMap::new();
        let mut cams = BTreeSet::new();
        let mut drive = false;
        for row in rows {
            for t in self.row_terms(row) {
                cams.extend(factor_cam(t.factor));
                drive |= t.factor == Factor::Drive;
                let coefficient = self.coefficient(&t);
                let (matrix, col, negative) = match t.var {
                    Var::Acc(k) => (0, k, t.negative),
                    Var::Vel(k) => (1, k, t.negative),
                    Var::Pos(k) => (2, k, t.negative),
                    Var::One => (3, 0, !t.negative),
                };
                entries
                    .entry((matrix, col, row.coord))
                    .or_default()
                    .push((negative, coefficient));
            }
        }
        let in_block = |col: usize, row: usize| {
            self.bending_loop
                .is_some_and(|block| block.contains(col, row))
        };
        let writes = entries.iter().map(|((matrix, col, row), items)| {
            let value = signed_sum(items);
            // Inside the bending block the loop has written K or B already.
            let assign = if *matrix != 0 && in_block(*col, *row) {
                quote!(+=)
            } else {
                quote!(=)
            };
            let (col, row) = (index(*col), index(*row));
            match matrix {
                0 => quote! { mj[#col][#row] #assign #value; },
                1 => quote! { mb[#col][#row] #assign #value; },
                2 => quote! { mc[#col][#row] #assign #value; },
                _ => quote! { feq[#row] = #value; },
            }
        });
        let cams = self.cam_bindings(&cams);
        let drive = drive.then(|| quote! { let drive = self.drive.torque(t, q[0], qd[0]); });
        quote! {
            #cams
            #drive
            #(#writes)*
        }
    }

    /// The writes of `rows`' entries of the Jacobians (zeroed, and the bending block written,
    /// before): analytic partials of every term, through its variable and through its kinematic
    /// factor (Π → Π′ → Π″ → Π‴ along the cam angle, Π″ φ̇ along the cam speed, the drive's
    /// partials).
    fn jacobians(&self, rows: &[&Row]) -> TokenStream {
        let mut entries: BTreeMap<(Partial, usize, usize), Vec<(bool, TokenStream)>> =
            BTreeMap::new();
        let mut add = |partial, col, row, negative, value| {
            entries
                .entry((partial, col, row))
                .or_default()
                .push((negative, value));
        };
        let mut cams = BTreeSet::new();
        let mut drive = false;
        for row in rows {
            for t in self.row_terms(row) {
                cams.extend(factor_cam(t.factor));
                drive |= t.factor == Factor::Drive;
                let coefficient = self.coefficient(&t);
                match t.var {
                    Var::Acc(k) => add(Partial::Qdd, k, row.coord, t.negative, coefficient),
                    Var::Vel(k) => add(Partial::Qd, k, row.coord, t.negative, coefficient),
                    Var::Pos(k) => add(Partial::Q, k, row.coord, t.negative, coefficient),
                    Var::One => {}
                }
                let param = t.param.map(|p| self.param(p));
                let var = Self::var(t.var);
                let along_angle = |cam: usize, derivative: TokenStream| {
                    (
                        self.ir.cam_coord(cam),
                        product([param.clone(), Some(derivative), var.clone()]),
                    )
                };
                match t.factor {
                    Factor::One => {}
                    Factor::Lift(c) => {
                        let cam = Self::cam(c);
                        let (col, value) = along_angle(c, quote! { #cam.d1 });
                        add(Partial::Q, col, row.coord, t.negative, value);
                    }
                    Factor::Slope(c) => {
                        let cam = Self::cam(c);
                        let (col, value) = along_angle(c, quote! { #cam.d2 });
                        add(Partial::Q, col, row.coord, t.negative, value);
                    }
                    Factor::CurvatureRate(c) => {
                        let (cam, rate) = (Self::cam(c), self.cam_rate(c));
                        let (col, value) = along_angle(c, quote! { (#cam.d3 * #rate) });
                        add(Partial::Q, col, row.coord, t.negative, value);
                        let (col, value) = along_angle(c, quote! { #cam.d2 });
                        add(Partial::Qd, col, row.coord, t.negative, value);
                    }
                    Factor::Drive => {
                        let d_angle =
                            product([param.clone(), Some(quote! { drive.d_angle }), var.clone()]);
                        let d_speed =
                            product([param.clone(), Some(quote! { drive.d_speed }), var.clone()]);
                        add(Partial::Q, 0, row.coord, t.negative, d_angle);
                        add(Partial::Qd, 0, row.coord, t.negative, d_speed);
                    }
                }
            }
        }
        let in_block = |col: usize, row: usize| {
            self.bending_loop
                .is_some_and(|block| block.contains(col, row))
        };
        let writes = entries.iter().map(|((partial, col, row), items)| {
            let value = signed_sum(items);
            // Inside the bending block the loop has written K or B already.
            let assign = if *partial != Partial::Qdd && in_block(*col, *row) {
                quote!(+=)
            } else {
                quote!(=)
            };
            let (col, row) = (index(*col), index(*row));
            let matrix = match partial {
                Partial::Q => quote!(dq),
                Partial::Qd => quote!(dqd),
                Partial::Qdd => quote!(dqdd),
            };
            quote! { #matrix[#col][#row] #assign #value; }
        });
        let cams = self.cam_bindings(&cams);
        let drive = drive.then(|| quote! { let drive = self.drive.torque(t, q[0], qd[0]); });
        quote! {
            #cams
            #drive
            #(#writes)*
        }
    }

    /// The energy of `rows` (kinetic) and of `forces` (potential), as a sum of one statement
    /// per part: type checking a chain of a thousand `+`s takes time quadratic in its length.
    fn energy(&self, rows: &[&Row], forces: &[Force]) -> TokenStream {
        let l = &self.ir.layout;
        let mut parts = Vec::new();
        for row in rows {
            let k = index(row.coord);
            let inertia = self.param(Param::Inertia(row.coord));
            parts.push(match row.inertial {
                Inertial::Plain => quote! { 0.5 * #inertia * qd[#k] * qd[#k] },
                Inertial::Follower { cam } => {
                    let (ident, rate) = (Self::cam(cam), self.cam_rate(cam));
                    quote! {{ let v = #ident.d1 * #rate + qd[#k]; 0.5 * #inertia * v * v }}
                }
            });
        }
        let mut cams = follower_cams(rows);
        for &force in forces {
            match force {
                Force::Drive => {}
                Force::Shaft(_) | Force::Chain(_) | Force::Additional(_) => {
                    let Some((stiffness, _)) = self.ir.spring(force) else {
                        continue;
                    };
                    let Some(ends) = self.ir.ends(force) else {
                        continue;
                    };
                    let stiffness = self.param(stiffness);
                    let to = index(ends.to);
                    let stretch = match ends.from {
                        Some(from) => {
                            let from = index(from);
                            quote! { q[#from] - q[#to] }
                        }
                        None => quote! { -q[#to] },
                    };
                    parts.push(quote! {{ let d = #stretch; 0.5 * #stiffness * d * d }});
                }
                Force::Closing(i) => {
                    let main = &l.mains[i];
                    cams.insert(main.cam);
                    let (ident, y) = (Self::cam(main.cam), index(main.coord));
                    let c = self.param(Param::ClosingStiffness(i));
                    let g = self.param(Param::ClosingForce(i));
                    parts.push(quote! {{ let x = #ident.value + q[#y]; (0.5 * #c * x + #g) * x }});
                }
                // The loop's ½ wᵀ K w is added by the caller.
                Force::Bending(_) if self.bending_loop.is_some() => {}
                Force::Bending(b) => {
                    let wb = index(l.bendings[b].coord);
                    let row = l.bendings.iter().enumerate().map(|(m, other)| {
                        let k = self.param(Param::BendingStiffness(b, m));
                        let wm = index(other.coord);
                        quote! { #k * q[#wm] }
                    });
                    parts.push(quote! { 0.5 * q[#wb] * (#(#row)+*) });
                }
            }
        }
        let cams = self.cam_bindings(&cams);
        let mut parts = parts.into_iter();
        let first = parts.next().unwrap_or_else(|| quote! { 0.0 });
        quote! {
            #cams
            let mut energy = #first;
            #(energy += #parts;)*
            energy
        }
    }

    /// The rows of each part of a split method, in coordinate order within a part. Models of at
    /// most [`BRANCHES_PER_PART`] branches have one part (no split); larger ones have parts of
    /// consecutive branches, each row going with the branch of its coordinate (the motor with
    /// the first).
    fn parts(&self) -> Vec<Vec<&Row>> {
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

    fn model_impl(&self, name: &proc_macro2::Ident) -> TokenStream {
        let n = index(self.ir.dof());
        let vector = quote! { ::nbm_runtime::nalgebra::SVector<f64, #n> };
        let array = quote! { [f64; #n] };
        let matrix = quote! { [[f64; #n]; #n] };
        let mut parts = self.parts();
        let split = parts.len() > 1;
        let all: Vec<&Row> = self.ir.rows.iter().collect();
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
                .all(|c| part_of(self.ir.cam_coord(c)).is_some_and(|p| p <= k))
        });
        // Each potential energy goes with the part of the first row that uses the force.
        let mut energy_forces: Vec<Vec<Force>> = vec![Vec::new(); parts.len()];
        for force in self.ir.forces() {
            let first = parts.iter().position(|part| {
                part.iter()
                    .any(|row| row.forces.iter().any(|u| u.force == force))
            });
            energy_forces[first.unwrap_or(0)].push(force);
        }

        let bending_loop = self.bending_loop;
        let bending_forces = bending_loop.map(|block| block.forces());
        let bending_param = bending_loop.map(|block| {
            let b = index(block.count);
            quote! { bending: &[f64; #b], }
        });
        let bending_arg = bending_loop.map(|_| quote! { &bending, });
        let copy_mc_mb = bending_loop.map(|block| block.copy_blocks(&quote!(mc), &quote!(mb)));
        let copy_dq_dqd = bending_loop.map(|block| block.copy_blocks(&quote!(dq), &quote!(dqd)));
        let bending_energy = bending_loop.map(|block| {
            let energy = block.energy();
            quote! { energy += #energy; }
        });

        let mut helpers = Vec::new();
        let mut helper =
            |method: &str, k: usize, params: TokenStream, output, body: TokenStream| {
                let ident = format_ident!("__{method}_part{k}");
                let doc = format!("Part {k} of `{method}`: a bounded share of the model's rows.");
                helpers.push(quote! {
                    #[doc = #doc]
                    #[inline(never)]
                    fn #ident(&self, #params) #output {
                        #body
                    }
                });
                ident
            };
        let (residual, acceleration, matrices, jacobians, energy);
        if split {
            let calls: Vec<TokenStream> = parts
                .iter()
                .enumerate()
                .map(|(k, rows)| {
                    let params = quote! {
                        t: f64, q: &#array, qd: &#array, qdd: &#array, #bending_param r: &mut #array
                    };
                    let f = helper("residual", k, params, quote!(), self.residual(rows));
                    quote! { self.#f(t, q, qd, qdd, #bending_arg r); }
                })
                .collect();
            residual = quote! { #bending_forces #(#calls)* };

            if !ordered {
                parts = vec![all.clone()];
            }
            let calls: Vec<TokenStream> = parts
                .iter()
                .enumerate()
                .map(|(k, rows)| {
                    let params = quote! {
                        t: f64, q: &#array, qd: &#array, #bending_param qdd: &mut #array
                    };
                    let f = helper("acceleration", k, params, quote!(), self.acceleration(rows));
                    quote! { self.#f(t, q, qd, #bending_arg qdd); }
                })
                .collect();
            acceleration = quote! { #bending_forces #(#calls)* };
            parts = self.parts();

            let calls: Vec<TokenStream> = parts
                .iter()
                .enumerate()
                .map(|(k, rows)| {
                    let params = quote! {
                        t: f64, q: &#array, qd: &#array,
                        mj: &mut #matrix, mb: &mut #matrix, mc: &mut #matrix, feq: &mut #array
                    };
                    let f = helper("matrices", k, params, quote!(), self.matrices(rows));
                    quote! { self.#f(t, q, qd, mj, mb, mc, feq); }
                })
                .collect();
            matrices = quote! { #(#calls)* };

            let calls: Vec<TokenStream> = parts
                .iter()
                .enumerate()
                .map(|(k, rows)| {
                    let params = quote! {
                        t: f64, q: &#array, qd: &#array, qdd: &#array,
                        dq: &mut #matrix, dqd: &mut #matrix, dqdd: &mut #matrix
                    };
                    let f = helper("jacobians", k, params, quote!(), self.jacobians(rows));
                    quote! { self.#f(t, q, qd, qdd, dq, dqd, dqdd); }
                })
                .collect();
            jacobians = quote! { #(#calls)* };

            let calls: Vec<TokenStream> = parts
                .iter()
                .zip(&energy_forces)
                .enumerate()
                .map(|(k, (rows, forces))| {
                    let params = quote! { q: &#array, qd: &#array };
                    let body = self.energy(rows, forces);
                    let f = helper("energy", k, params, quote!(-> f64), body);
                    quote! { self.#f(q, qd) }
                })
                .collect();
            let (first, rest) = calls.split_first().expect("a model has rows");
            energy = quote! {
                let mut energy = #first;
                #(energy += #rest;)*
                #bending_energy
                energy
            };
        } else {
            let body = self.residual(&all);
            residual = quote! { #bending_forces #body };
            let body = self.acceleration(&all);
            acceleration = quote! { #bending_forces #body };
            matrices = self.matrices(&all);
            jacobians = self.jacobians(&all);
            let forces = self.ir.forces();
            let body = self.energy(&all, &forces);
            energy = quote! {
                let mut energy = { #body };
                #bending_energy
                energy
            };
        }
        let contact_force = self.contact_force();
        let helpers = (!helpers.is_empty()).then(|| {
            quote! {
                #[allow(unused_variables, unused_mut, clippy::all)]
                impl #name {
                    #(#helpers)*
                }
            }
        });

        quote! {
            #helpers

            #[allow(unused_variables, unused_mut, clippy::all)]
            impl ::nbm_runtime::Model<#n> for #name {
                fn coordinates(&self) -> [&'static str; #n] {
                    Self::COORDINATES
                }

                fn residual(&self, t: f64, q: &#vector, qd: &#vector, qdd: &#vector, r: &mut #vector) {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    let [qdd] = &qdd.data.0;
                    let [r] = &mut r.data.0;
                    #residual
                }

                fn acceleration(&self, t: f64, q: &#vector, qd: &#vector, qdd: &mut #vector) {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    let [qdd] = &mut qdd.data.0;
                    #acceleration
                }

                fn matrices(&self, t: f64, q: &#vector, qd: &#vector, out: &mut ::nbm_runtime::Matrices<#n>) {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    let mj = &mut out.mj.data.0;
                    let mb = &mut out.mb.data.0;
                    let mc = &mut out.mc.data.0;
                    let [feq] = &mut out.feq.data.0;
                    *mj = [[0.0; #n]; #n];
                    *mb = [[0.0; #n]; #n];
                    *mc = [[0.0; #n]; #n];
                    *feq = [0.0; #n];
                    #copy_mc_mb
                    #matrices
                }

                fn jacobians(
                    &self,
                    t: f64,
                    q: &#vector,
                    qd: &#vector,
                    qdd: &#vector,
                    out: &mut ::nbm_runtime::Jacobians<#n>,
                ) {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    let [qdd] = &qdd.data.0;
                    let dq = &mut out.dr_dq.data.0;
                    let dqd = &mut out.dr_dqd.data.0;
                    let dqdd = &mut out.dr_dqdd.data.0;
                    *dq = [[0.0; #n]; #n];
                    *dqd = [[0.0; #n]; #n];
                    *dqdd = [[0.0; #n]; #n];
                    #copy_dq_dqd
                    #jacobians
                }

                fn energy(&self, q: &#vector, qd: &#vector) -> f64 {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    #energy
                }

                fn cams(&self) -> &[::nbm_runtime::position::Cam] {
                    &self.cams
                }

                fn cam_branches(&self) -> &[usize] {
                    &Self::CAM_BRANCHES
                }

                fn contact_force(&self, cam: usize, q: &#vector, qd: &#vector) -> f64 {
                    #contact_force
                }
            }
        }
    }
}

/// The cam of a kinematic factor.
fn factor_cam(factor: Factor) -> Option<usize> {
    match factor {
        Factor::Lift(c) | Factor::Slope(c) | Factor::CurvatureRate(c) => Some(c),
        Factor::One | Factor::Drive => None,
    }
}

/// The cams of the follower rows among `rows`.
fn follower_cams(rows: &[&Row]) -> BTreeSet<usize> {
    rows.iter()
        .filter_map(|row| match row.inertial {
            Inertial::Follower { cam } => Some(cam),
            Inertial::Plain => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A typical n-BM: every branch a station, a main mass, an additional mass and bending.
    fn typical(n: usize, bending: bool) -> Ir {
        let row = |first: i64| {
            let mut row = vec![1; n + 1];
            row[0] = first;
            row
        };
        let mut de = vec![row(1), row(0), row(0)];
        if bending {
            de.push(row(0));
        }
        Ir::new(nbm_core::validate::validate(&de, None).expect("valid descriptor"))
    }

    #[test]
    fn the_bending_block_of_many_stations_is_a_loop_over_the_last_coordinates() {
        let ir = typical(16, true);
        let block = BendingLoop::of(&ir, BENDING_LOOP_MIN).expect("the IR has the loop's shape");
        assert_eq!((block.first, block.count), (49, 16));
        assert!(BendingLoop::of(&typical(4, true), BENDING_LOOP_MIN).is_none());
        assert!(BendingLoop::of(&typical(16, false), BENDING_LOOP_MIN).is_none());
        // The loop form leaves no bending term to the unrolled code.
        let emitter = Emitter::new(&ir);
        let unrolled = ir.rows.iter().flat_map(|row| emitter.row_terms(row));
        assert!(!unrolled.into_iter().any(|t| matches!(
            t.param,
            Some(Param::BendingStiffness(..) | Param::BendingDamping(..))
        )));
    }

    #[test]
    fn large_models_split_by_branch_and_small_ones_do_not() {
        assert_eq!(Emitter::new(&typical(16, true)).parts().len(), 1);
        let ir = typical(64, true);
        let emitter = Emitter::new(&ir);
        let parts = emitter.parts();
        assert_eq!(parts.len(), 4);
        // Every row in exactly one part, the motor in the first, and branch j's rows together.
        let mut coords: Vec<usize> = parts.iter().flatten().map(|row| row.coord).collect();
        coords.sort_unstable();
        assert_eq!(coords, (0..ir.dof()).collect::<Vec<_>>());
        assert!(parts[0].iter().any(|row| row.coord == 0));
        let first_of_branch_17 = [17, 65 + 16, 129 + 16, 193 + 16];
        assert!(first_of_branch_17
            .iter()
            .all(|&c| parts[1].iter().any(|row| row.coord == c)));
        let sizes: Vec<usize> = parts.iter().map(Vec::len).collect();
        assert_eq!(sizes, [65, 64, 64, 64]);
    }
}
