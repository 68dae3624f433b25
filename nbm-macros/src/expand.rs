//! Emitting the model: the struct, its parameters, validation, and `impl Model<N>` as straight-line
//! code over structural nonzeros only, read off the IR.

use std::collections::BTreeMap;
use std::path::Path;

use nbm_core::ir::{Factor, Force, Inertial, Ir, Param, Row, Term, Var};
use nbm_core::symbolic::{self, Format};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::front::Lowered;
use crate::input::Input;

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
    let text = symbolic::render(ir, Format::Text);
    let latex = symbolic::render(ir, Format::Latex);
    let descriptor = descriptor_yaml(ir);
    let track = track_file(model.file.as_deref());
    let bending_field = (!l.bendings.is_empty()).then(|| {
        quote! { pub bending: ::nbm_runtime::params::BendingParams<#b>, }
    });
    let new = constructor(ir, &params_name);
    let model_impl = Emitter { ir }.model_impl(name);
    let from_values = crate::values::from_values(ir, name, &params_name);
    let default = model
        .params
        .as_ref()
        .map(|p| crate::values::default_impl(ir, &params_name, p));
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
            /// The structure (DE and MVE) this model was compiled from, as YAML.
            pub const DESCRIPTOR: &'static str = #descriptor;

            #new

            /// The position function of each cam, in branch order.
            pub fn cams(&self) -> &[::nbm_runtime::position::Cam; #c] {
                &self.cams
            }
        }

        #from_values
        #default
        #model_impl
    }
}

/// The descriptor's structure as YAML, for loading parameters at run time against it.
fn descriptor_yaml(ir: &Ir) -> String {
    let l = &ir.layout;
    let rows = if l.four_rows { 4 } else { 3 };
    let row = |k: usize| {
        let mut entries = vec![usize::from(k == 0)];
        entries.extend(l.branches.iter().map(|b| match k {
            0 => b.stations,
            1 => b.mains,
            2 => b.additionals,
            _ => usize::from(b.bending),
        }));
        format!("{entries:?}")
    };
    let de: Vec<String> = (0..rows).map(row).collect();
    let mut yaml = format!("de: [{}]\n", de.join(", "));
    if l.branches
        .iter()
        .any(|b| b.additionals > 0 && b.anchor != b.mains)
    {
        let zeros = format!("{:?}", vec![0; l.branches.len() + 1]);
        let mut anchors = vec![0];
        anchors.extend(
            l.branches
                .iter()
                .map(|b| if b.additionals > 0 { b.anchor } else { 0 }),
        );
        let mut mve = vec![zeros.clone(), zeros.clone(), format!("{anchors:?}")];
        if l.four_rows {
            mve.push(zeros);
        }
        yaml.push_str(&format!("mve: [{}]\n", mve.join(", ")));
    }
    yaml
}

/// `Name::new`: validates every parameter, naming the element, and precomputes coefficients.
fn constructor(ir: &Ir, params_name: &proc_macro2::Ident) -> TokenStream {
    let l = &ir.layout;
    let names = &l.coordinates;
    let nbm = quote! { ::nbm_runtime::__private };
    let mut inertia = vec![quote! { #nbm::positive(params.motor.inertia, "phi0", "inertia")? }];
    for (i, station) in l.stations.iter().enumerate() {
        let (i, name) = (index(i), &names[station.coord]);
        inertia.push(quote! { #nbm::positive(params.stations[#i].inertia, #name, "inertia")? });
    }
    for (i, main) in l.mains.iter().enumerate() {
        let (i, name) = (index(i), &names[main.coord]);
        inertia.push(quote! { #nbm::positive(params.mains[#i].mass, #name, "mass")? });
    }
    for (i, additional) in l.additionals.iter().enumerate() {
        let (i, name) = (index(i), &names[additional.coord]);
        inertia.push(quote! { #nbm::positive(params.additionals[#i].mass, #name, "mass")? });
    }
    for i in 0..l.bendings.len() {
        let i = index(i);
        inertia.push(quote! { bending.masses[#i] });
    }

    // One stiffness/damping pair per element kind: (field prefix, params array, accessor, coordinates).
    let spring = |records: TokenStream,
                  member: TokenStream,
                  label: &str,
                  coords: Vec<usize>,
                  stiffness: &str,
                  damping: &str| {
        let stiffness_field = format_ident!("{stiffness}");
        let damping_field = format_ident!("{damping}");
        let stiffness_label = format!("{label}stiffness");
        let damping_label = format!("{label}damping");
        let k: Vec<TokenStream> = coords
            .iter()
            .enumerate()
            .map(|(i, &coord)| {
                let (i, name) = (index(i), &names[coord]);
                quote! { #nbm::non_negative(params.#records[#i] #member .stiffness, #name, #stiffness_label)? }
            })
            .collect();
        let d: Vec<TokenStream> = coords
            .iter()
            .enumerate()
            .map(|(i, &coord)| {
                let (i, name, c) = (index(i), &names[coord], index(coord));
                quote! {
                    #nbm::damping_coefficient(
                        params.#records[#i] #member .damping,
                        #stiffness_field[#i],
                        inertia[#c],
                        #name,
                        #damping_label,
                    )?
                }
            })
            .collect();
        quote! {
            let #stiffness_field = [#(#k),*];
            let #damping_field = [#(#d),*];
        }
    };
    let shafts = spring(
        quote!(stations),
        quote!(),
        "",
        l.stations.iter().map(|s| s.coord).collect(),
        "shaft_stiffness",
        "shaft_damping",
    );
    let chains = spring(
        quote!(mains),
        quote!(),
        "",
        l.mains.iter().map(|m| m.coord).collect(),
        "chain_stiffness",
        "chain_damping",
    );
    let closings = spring(
        quote!(mains),
        quote!(.closing),
        "closing.",
        l.mains.iter().map(|m| m.coord).collect(),
        "closing_stiffness",
        "closing_damping",
    );
    let additionals = spring(
        quote!(additionals),
        quote!(),
        "",
        l.additionals.iter().map(|a| a.coord).collect(),
        "additional_stiffness",
        "additional_damping",
    );
    let forces = l.mains.iter().enumerate().map(|(i, main)| {
        let (i, name) = (index(i), &names[main.coord]);
        quote! { #nbm::finite(params.mains[#i].closing.force, #name, "closing.force")? }
    });
    let cams = l.cams.iter().enumerate().map(|(i, cam)| {
        let (i, name) = (index(i), format!("cam{}", cam.branch));
        quote! { #nbm::cam(&params.cams[#i], #name)? }
    });
    let b = index(l.bendings.len());
    let bending = if l.bendings.is_empty() {
        quote! {
            let bending_stiffness: [[f64; 0]; 0] = [];
            let bending_damping: [[f64; 0]; 0] = [];
        }
    } else {
        let bending_names = l.bendings.iter().map(|w| &names[w.coord]);
        quote! {
            let bending: #nbm::Bending<#b> = #nbm::bending(&params.bending, [#(#bending_names),*])?;
            // K and B are symmetric, so the column-major storage reads as rows.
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
            let inertia = [#(#inertia),*];
            #shafts
            #chains
            #closings
            #additionals
            let closing_force = [#(#forces),*];
            let cams = [#(#cams),*];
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

struct Emitter<'a> {
    ir: &'a Ir,
}

/// Which matrix of `Jacobians` an entry belongs to.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Partial {
    Q,
    Qd,
    Qdd,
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
            Param::BendingStiffness(a, b) => {
                let (a, b) = (index(a), index(b));
                return quote! { self.bending_stiffness[#a][#b] };
            }
            Param::BendingDamping(a, b) => {
                let (a, b) = (index(a), index(b));
                return quote! { self.bending_damping[#a][#b] };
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

    /// Bindings `camK` for every cam: the position function evaluated once per call.
    fn cam_bindings(&self) -> TokenStream {
        let bindings = self.ir.layout.cams.iter().enumerate().map(|(c, cam)| {
            let (ident, ci, phi) = (Self::cam(c), index(c), index(cam.station));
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

    /// One binding per element force, in the order the rows first use them.
    fn force_bindings(&self) -> TokenStream {
        let bindings = self.ir.forces().into_iter().map(|force| {
            let ident = Self::force_ident(force);
            if force == Force::Drive {
                return quote! { let drive = self.drive.torque(t, q[0], qd[0]); };
            }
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
            let value = signed_sum(&terms);
            quote! { let #ident = #value; }
        });
        quote! { #(#bindings)* }
    }

    /// `Σ ± force` of a row (the residual without its inertial part).
    fn row_forces(&self, row: &Row) -> TokenStream {
        let items: Vec<(bool, TokenStream)> = row
            .forces
            .iter()
            .map(|usage| {
                let ident = Self::force_ident(usage.force);
                let value = if usage.force == Force::Drive {
                    quote! { #ident.value }
                } else {
                    quote! { #ident }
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

    /// `P̈` of each cam from the accelerations in `source`.
    fn cam_accelerations(&self, source: &TokenStream) -> TokenStream {
        let bindings = self.ir.layout.cams.iter().enumerate().map(|(c, cam)| {
            let (ident, pdd, phi) = (
                Self::cam(c),
                format_ident!("lift_acc{c}"),
                index(cam.station),
            );
            quote! { let #pdd = #ident.d1 * #source[#phi] + #ident.d2 * qd[#phi] * qd[#phi]; }
        });
        quote! { #(#bindings)* }
    }

    fn residual(&self) -> TokenStream {
        let rows = self.ir.rows.iter().map(|row| {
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
        let cams = self.cam_bindings();
        let forces = self.force_bindings();
        let lift_acc = self.cam_accelerations(&quote!(qdd));
        quote! {
            #cams
            #forces
            #lift_acc
            #(#rows)*
        }
    }

    /// Forward substitution on the lower-triangular Mj: shaft and bending rows hold one
    /// acceleration each; follower rows add Π′ φ̈ of their cam station, known by then.
    fn acceleration(&self) -> TokenStream {
        let solve = |row: &Row| {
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
        let plain = self
            .ir
            .rows
            .iter()
            .filter(|row| row.inertial == Inertial::Plain)
            .map(solve);
        let followers = self
            .ir
            .rows
            .iter()
            .filter(|row| row.inertial != Inertial::Plain)
            .map(solve);
        let cams = self.cam_bindings();
        let forces = self.force_bindings();
        let lift_acc = self.cam_accelerations(&quote!(qdd));
        quote! {
            #cams
            #forces
            #(#plain)*
            #lift_acc
            #(#followers)*
        }
    }

    fn matrices(&self) -> TokenStream {
        let n = index(self.ir.dof());
        let mut entries: BTreeMap<(u8, usize, usize), Vec<(bool, TokenStream)>> = BTreeMap::new();
        for row in &self.ir.rows {
            for t in self.ir.row_terms(row) {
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
        let writes = entries.iter().map(|((matrix, col, row), items)| {
            let value = signed_sum(items);
            let (col, row) = (index(*col), index(*row));
            match matrix {
                0 => quote! { mj[#col][#row] = #value; },
                1 => quote! { mb[#col][#row] = #value; },
                2 => quote! { mc[#col][#row] = #value; },
                _ => quote! { feq[#row] = #value; },
            }
        });
        let cams = self.cam_bindings();
        quote! {
            #cams
            let drive = self.drive.torque(t, q[0], qd[0]);
            let mj = &mut out.mj.data.0;
            let mb = &mut out.mb.data.0;
            let mc = &mut out.mc.data.0;
            let [feq] = &mut out.feq.data.0;
            *mj = [[0.0; #n]; #n];
            *mb = [[0.0; #n]; #n];
            *mc = [[0.0; #n]; #n];
            *feq = [0.0; #n];
            #(#writes)*
        }
    }

    /// Analytic partials of every term: through its variable, and through its kinematic factor
    /// (Π → Π′ → Π″ → Π‴ along the cam angle, Π″ φ̇ along the cam speed, the drive's partials).
    fn jacobians(&self) -> TokenStream {
        let n = index(self.ir.dof());
        let mut entries: BTreeMap<(Partial, usize, usize), Vec<(bool, TokenStream)>> =
            BTreeMap::new();
        let mut add = |partial, col, row, negative, value| {
            entries
                .entry((partial, col, row))
                .or_default()
                .push((negative, value));
        };
        for row in &self.ir.rows {
            for t in self.ir.row_terms(row) {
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
        let writes = entries.iter().map(|((partial, col, row), items)| {
            let value = signed_sum(items);
            let (col, row) = (index(*col), index(*row));
            let matrix = match partial {
                Partial::Q => quote!(dq),
                Partial::Qd => quote!(dqd),
                Partial::Qdd => quote!(dqdd),
            };
            quote! { #matrix[#col][#row] = #value; }
        });
        let cams = self.cam_bindings();
        quote! {
            #cams
            let drive = self.drive.torque(t, q[0], qd[0]);
            let dq = &mut out.dr_dq.data.0;
            let dqd = &mut out.dr_dqd.data.0;
            let dqdd = &mut out.dr_dqdd.data.0;
            *dq = [[0.0; #n]; #n];
            *dqd = [[0.0; #n]; #n];
            *dqdd = [[0.0; #n]; #n];
            #(#writes)*
        }
    }

    fn energy(&self) -> TokenStream {
        let l = &self.ir.layout;
        let mut parts = Vec::new();
        for row in &self.ir.rows {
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
        for force in self.ir.forces() {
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
                    let (ident, y) = (Self::cam(main.cam), index(main.coord));
                    let c = self.param(Param::ClosingStiffness(i));
                    let g = self.param(Param::ClosingForce(i));
                    parts.push(quote! {{ let x = #ident.value + q[#y]; (0.5 * #c * x + #g) * x }});
                }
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
        let cams = self.cam_bindings();
        quote! {
            #cams
            #(#parts)+*
        }
    }

    fn model_impl(&self, name: &proc_macro2::Ident) -> TokenStream {
        let n = index(self.ir.dof());
        let residual = self.residual();
        let acceleration = self.acceleration();
        let matrices = self.matrices();
        let jacobians = self.jacobians();
        let energy = self.energy();
        let vector = quote! { ::nbm_runtime::nalgebra::SVector<f64, #n> };
        quote! {
            #[allow(unused_variables, clippy::all)]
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
                    #jacobians
                }

                fn energy(&self, q: &#vector, qd: &#vector) -> f64 {
                    let [q] = &q.data.0;
                    let [qd] = &qd.data.0;
                    #energy
                }
            }
        }
    }
}
