//! The symbolic model as text: element forces, the residual in Newton–Euler form, and the matrix
//! form `Mj q̈ + Mb q̇ + Mc q = Feq` entry by entry. Plain text, LaTeX and Mathematica input share
//! one walk over the IR and differ only in notation.
//!
//! The Mathematica form is executable: it assigns the forces, the residual `r` and the matrices
//! `Mj`, `Mb`, `Mc`, `Feq` as functions of the coordinates `phi[0][t]`, … and the cam functions
//! `cam[j][φ]`, so that results of the original Mathematica tool can be compared with ours
//! (`Simplify[Mj . D[q, {t, 2}] + Mb . D[q, t] + Mc . q - Feq - r]` is zero).

use std::collections::BTreeMap;
use std::fmt::{self, Write};

use crate::coordinate::Kind;
use crate::ir::{Block, Factor, Force, Inertial, Ir, Param, Term, Var};

/// How the symbolic model is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Text,
    Latex,
    Mathematica,
}

/// Prints the whole symbolic model of `ir`.
pub fn render(ir: &Ir, format: Format) -> String {
    let notation = Notation { ir, format };
    let mut out = String::new();
    notation.header(&mut out);
    notation.forces(&mut out);
    notation.residual(&mut out);
    notation.matrices(&mut out);
    out
}

struct Notation<'a> {
    ir: &'a Ir,
    format: Format,
}

impl Notation<'_> {
    /// The index part of a coordinate's name: "1.2" for `y1.2`, "0" for `phi0`.
    fn suffix(&self, coord: usize) -> impl fmt::Display {
        self.ir.layout.coordinate_layout[coord].suffix()
    }

    /// A symbol with an index: `m1.2`, `m_{1.2}`, `m[1, 2]`.
    fn symbol(&self, base: &str, index: impl fmt::Display) -> String {
        match self.format {
            Format::Text => format!("{base}{index}"),
            Format::Latex => format!("{base}_{{{index}}}"),
            Format::Mathematica => format!("{base}[{}]", index.to_string().replace('.', ", ")),
        }
    }

    /// The coordinate's letter in the output's notation.
    fn coordinate_base(&self, coord: usize) -> &'static str {
        let kind = self.ir.layout.coordinate_layout[coord].kind;
        match (self.format, kind) {
            (Format::Latex, Kind::Motor | Kind::Station) => "\\varphi",
            _ => kind.letter(),
        }
    }

    fn coordinate(&self, coord: usize) -> String {
        self.derivative(coord, 0)
    }

    fn derivative(&self, coord: usize, order: usize) -> String {
        let (base, index) = (self.coordinate_base(coord), self.suffix(coord));
        let primes = "'".repeat(order);
        match (self.format, order) {
            (Format::Text, _) => format!("{}{primes}", self.symbol(base, index)),
            (Format::Latex, 0) => self.symbol(base, index),
            (Format::Latex, 1) => self.symbol(&format!("\\dot{{{base}}}"), index),
            (Format::Latex, _) => self.symbol(&format!("\\ddot{{{base}}}"), index),
            (Format::Mathematica, _) => format!("{}{primes}[t]", self.symbol(base, index)),
        }
    }

    fn param(&self, param: Param) -> String {
        let l = &self.ir.layout;
        let closing = |base: &str| match self.format {
            Format::Mathematica => format!("{base}p"),
            _ => format!("{base}'"),
        };
        match param {
            Param::Inertia(k) => {
                // By the coordinate's kind: a search of the masses would be quadratic in N.
                let base = match l.coordinate_layout.get(k).map(|c| c.kind) {
                    Some(Kind::Motor | Kind::Station) => "J",
                    Some(Kind::Main) => "m",
                    Some(Kind::Additional) => "ma",
                    _ => "mb",
                };
                self.symbol(base, self.suffix(k))
            }
            Param::ShaftStiffness(s) => self.symbol("k", self.suffix(l.stations[s].coord)),
            Param::ShaftDamping(s) => self.symbol("bk", self.suffix(l.stations[s].coord)),
            Param::ChainStiffness(i) => self.symbol("c", self.suffix(l.mains[i].coord)),
            Param::ChainDamping(i) => self.symbol("b", self.suffix(l.mains[i].coord)),
            Param::ClosingStiffness(i) => self.symbol(&closing("c"), self.suffix(l.mains[i].coord)),
            Param::ClosingDamping(i) => self.symbol(&closing("b"), self.suffix(l.mains[i].coord)),
            Param::ClosingForce(i) => self.symbol("g", self.suffix(l.mains[i].coord)),
            Param::AdditionalStiffness(a) => self.symbol("ca", self.suffix(l.additionals[a].coord)),
            Param::AdditionalDamping(a) => self.symbol("ba", self.suffix(l.additionals[a].coord)),
            Param::BendingStiffness(a, b) => self.matrix_symbol("K", a, b),
            Param::BendingDamping(a, b) => self.matrix_symbol("B", a, b),
            Param::Lash(c) => self.symbol("L", l.cams[c].branch),
            Param::SeatStiffness(s) => self.symbol("ks", self.seat_suffix(s)),
            Param::SeatDamping(s) => self.symbol("bs", self.seat_suffix(s)),
            Param::SeatPosition(s) => self.symbol("xs", self.seat_suffix(s)),
        }
    }

    /// The suffix of the main mass seat `s` stops.
    fn seat_suffix(&self, s: usize) -> impl fmt::Display {
        let main = self.ir.seats[s].main;
        self.suffix(self.ir.layout.mains[main].coord)
    }

    fn matrix_symbol(&self, base: &str, a: usize, b: usize) -> String {
        let l = &self.ir.layout;
        let (a, b) = (l.bendings[a].branch, l.bendings[b].branch);
        match self.format {
            Format::Text => format!("{base}[{a},{b}]"),
            Format::Latex => format!("{base}_{{{a},{b}}}"),
            Format::Mathematica => format!("{base}[{a}, {b}]"),
        }
    }

    /// The cam's position function or one of its derivatives along the angle.
    fn cam(&self, cam: usize, order: usize) -> String {
        let branch = self.ir.layout.cams[cam].branch;
        let primes = "'".repeat(order);
        match self.format {
            Format::Text => format!("P{primes}{branch}"),
            Format::Latex => format!("\\Pi{primes}_{{{branch}}}"),
            Format::Mathematica => {
                let angle = self.coordinate(self.ir.cam_coord(cam));
                format!("cam[{branch}]{primes}[{angle}]")
            }
        }
    }

    fn drive(&self) -> String {
        match self.format {
            Format::Text => "M0".to_string(),
            Format::Latex => "M_{0}".to_string(),
            Format::Mathematica => format!(
                "M0[t, {}, {}]",
                self.derivative(0, 0),
                self.derivative(0, 1)
            ),
        }
    }

    fn factor(&self, factor: Factor) -> Option<String> {
        match factor {
            Factor::One => None,
            Factor::Lift(c) => Some(self.cam(c, 0)),
            Factor::Slope(c) => Some(self.cam(c, 1)),
            Factor::CurvatureRate(c) => Some(format!(
                "{}{}{}",
                self.cam(c, 2),
                self.times(),
                self.derivative(self.ir.cam_coord(c), 1)
            )),
            Factor::Drive => Some(self.drive()),
        }
    }

    fn times(&self) -> &'static str {
        match self.format {
            Format::Latex => " ",
            Format::Text | Format::Mathematica => "*",
        }
    }

    fn force_name(&self, force: Force) -> String {
        let l = &self.ir.layout;
        match force {
            Force::Drive => self.drive(),
            Force::Shaft(s) => self.symbol("T", self.suffix(l.stations[s].coord)),
            Force::Chain(i) => self.symbol("F", self.suffix(l.mains[i].coord)),
            Force::Closing(i) => self.symbol("H", self.suffix(l.mains[i].coord)),
            Force::Additional(a) => self.symbol("G", self.suffix(l.additionals[a].coord)),
            Force::Bending(b) => self.symbol("S", self.suffix(l.bendings[b].coord)),
            Force::Seat(s) => self.symbol("Fs", self.seat_suffix(s)),
        }
    }

    /// The symbols of unilateral element `k`'s compression δ and engagement e (1 while it
    /// transmits force, else 0), suffixed as its force is.
    fn switch_symbols(&self, k: usize) -> (String, String) {
        let name = self.force_name(self.ir.switches[k].element);
        let (base, suffix) = name.split_at(name.find(|c: char| !c.is_alphabetic()).unwrap_or(0));
        let symbol = |letter: &str| match self.format {
            Format::Text => format!("{letter}{base}{suffix}"),
            Format::Latex => format!("{letter}^{{{base}}}{suffix}"),
            Format::Mathematica => format!("{letter}{base}{suffix}"),
        };
        match self.format {
            Format::Latex => (symbol("\\delta"), symbol("e")),
            _ => (symbol("d"), symbol("e")),
        }
    }

    /// `a*b*c` of the non-unit parts of a product.
    fn product(&self, parts: impl IntoIterator<Item = Option<String>>) -> String {
        let parts: Vec<String> = parts.into_iter().flatten().collect();
        if parts.is_empty() {
            "1".to_string()
        } else {
            parts.join(self.times())
        }
    }

    /// A signed sum of products, written with leading sign handling.
    fn sum(&self, items: &[(bool, String)]) -> String {
        let mut out = String::new();
        for (n, (negative, text)) in items.iter().enumerate() {
            match (n, negative) {
                (0, true) => out.push('-'),
                (0, false) => {}
                (_, true) => out.push_str(" - "),
                (_, false) => out.push_str(" + "),
            }
            out.push_str(text);
        }
        if out.is_empty() {
            out.push('0');
        }
        out
    }

    fn var(&self, var: Var) -> Option<String> {
        match var {
            Var::Acc(k) => Some(self.derivative(k, 2)),
            Var::Vel(k) => Some(self.derivative(k, 1)),
            Var::Pos(k) => Some(self.derivative(k, 0)),
            Var::One => None,
            Var::Constant(param) => Some(self.param(param)),
        }
    }

    /// A term as the element force writes it (no engagement: the law applies to the sum).
    fn term(&self, t: &Term) -> String {
        self.product([
            t.param.map(|p| self.param(p)),
            self.factor(t.factor),
            self.var(t.var),
        ])
    }

    /// The engagement a gated term carries in the matrices.
    fn gate(&self, t: &Term) -> Option<String> {
        t.gate.map(|k| self.switch_symbols(k).1)
    }

    fn line(&self, out: &mut String, lhs: &str, rhs: &str) {
        let _ = match self.format {
            Format::Text => writeln!(out, "{lhs} = {rhs}"),
            Format::Latex => writeln!(out, "{lhs} &= {rhs} \\\\"),
            Format::Mathematica => writeln!(out, "{lhs} = {rhs};"),
        };
    }

    fn section(&self, out: &mut String, title: &str) {
        let _ = match self.format {
            Format::Text => writeln!(out, "\n## {title}"),
            Format::Latex => writeln!(out, "% {title}\n\\begin{{aligned}}"),
            Format::Mathematica => writeln!(out, "\n(* {title} *)"),
        };
    }

    fn end_section(&self, out: &mut String) {
        if self.format == Format::Latex {
            let _ = writeln!(out, "\\end{{aligned}}");
        }
    }

    fn comment(&self, out: &mut String, text: &str) {
        let _ = match self.format {
            Format::Text => writeln!(out, "# {text}"),
            Format::Latex => writeln!(out, "% {text}"),
            Format::Mathematica => writeln!(out, "(* {text} *)"),
        };
    }

    fn header(&self, out: &mut String) {
        let l = &self.ir.layout;
        self.comment(
            out,
            &format!(
                "nbm symbolic model: n = {} branches, N = {} degrees of freedom",
                l.branch_count(),
                l.dof()
            ),
        );
        self.comment(out, &format!("q = [{}]", l.coordinates.join(", ")));
        for (c, cam) in l.cams.iter().enumerate() {
            let station = &l.coordinates[cam.station];
            self.comment(
                out,
                &format!(
                    "cam of branch {} on {station}: {} is the position function of branch {} at \
                     {station} - phase{}",
                    cam.branch,
                    self.cam(c, 0),
                    cam.branch,
                    cam.branch
                ),
            );
        }
        if self.format == Format::Mathematica {
            let q: Vec<String> = (0..l.dof()).map(|k| self.coordinate(k)).collect();
            let _ = writeln!(out, "q = {{{}}};", q.join(", "));
        }
    }

    fn forces(&self, out: &mut String) {
        self.section(out, "element forces, positive in compression");
        for force in self.ir.forces() {
            if force == Force::Drive {
                continue;
            }
            let items: Vec<(bool, String)> = self
                .ir
                .force_terms(force)
                .iter()
                .map(|t| (t.negative, self.term(t)))
                .collect();
            let value = self.sum(&items);
            match self.ir.switch_of(force) {
                Some(k) => self.unilateral(out, k, &value),
                None => self.line(out, &self.force_name(force), &value),
            }
        }
        self.end_section(out);
    }

    /// A unilateral element's law (docs/model.md, "Contact"): its compression, the clamped force
    /// while compressed, and the engagement that gates its terms in the matrices.
    fn unilateral(&self, out: &mut String, k: usize, value: &str) {
        let (delta, engaged) = self.switch_symbols(k);
        let compression: Vec<(bool, String)> = self
            .ir
            .compression_terms(k)
            .iter()
            .map(|t| (t.negative, self.term(t)))
            .collect();
        let force = self.force_name(self.ir.switches[k].element);
        self.line(out, &delta, &self.sum(&compression));
        let (law, gate) = match self.format {
            Format::Text => (
                format!("max(0, {value}) if {delta} > 0, else 0"),
                format!("1 if {force} > 0, else 0"),
            ),
            Format::Latex => (
                format!("\\begin{{cases}} \\max(0,\\ {value}) & {delta} > 0 \\\\ 0 & \\text{{otherwise}} \\end{{cases}}"),
                format!("[{force} > 0]"),
            ),
            Format::Mathematica => (
                format!("If[{delta} > 0, Max[0, {value}], 0]"),
                format!("If[{force} > 0, 1, 0]"),
            ),
        };
        self.line(out, &force, &law);
        self.line(out, &engaged, &gate);
    }

    /// The left side of row `row` of a vector or entry `(row, col)` of a matrix.
    fn entry(&self, name: &str, row: usize, col: Option<usize>) -> String {
        let names = &self.ir.layout.coordinates;
        match (self.format, col) {
            (Format::Text, None) => format!("{name}[{}]", names[row]),
            (Format::Text, Some(col)) => format!("{name}[{}, {}]", names[row], names[col]),
            (Format::Latex, None) => format!("{name}_{{{}}}", self.coordinate(row)),
            (Format::Latex, Some(col)) => {
                format!(
                    "{name}_{{{}, {}}}",
                    self.coordinate(row),
                    self.coordinate(col)
                )
            }
            (Format::Mathematica, None) => format!("{name}[[{}]]", row + 1),
            (Format::Mathematica, Some(col)) => format!("{name}[[{}, {}]]", row + 1, col + 1),
        }
    }

    /// `name = 0` of the right size, where entries are then assigned one by one.
    fn declare(&self, out: &mut String, name: &str, square: bool) {
        if self.format == Format::Mathematica {
            let n = self.ir.dof();
            let shape = if square {
                format!("{{{n}, {n}}}")
            } else {
                n.to_string()
            };
            let _ = writeln!(out, "{name} = ConstantArray[0, {shape}];");
        }
    }

    fn residual(&self, out: &mut String) {
        self.section(out, "residual (Newton-Euler, left side minus right side)");
        self.declare(out, "r", false);
        for row in &self.ir.rows {
            let inertia = self.param(Param::Inertia(row.coord));
            let acc = self.derivative(row.coord, 2);
            let mut items = vec![(
                false,
                match row.inertial {
                    Inertial::Plain => self.product([Some(inertia), Some(acc)]),
                    Inertial::Follower { cam } => {
                        // P̈ = Π′ φ̈ + Π″ φ̇², written out so that no prime means two things.
                        let phi = self.ir.cam_coord(cam);
                        let square = format!("{}^2", self.derivative(phi, 1));
                        let x = self.times();
                        format!(
                            "{inertia}{x}({}{x}{} + {}{x}{square} + {acc})",
                            self.cam(cam, 1),
                            self.derivative(phi, 2),
                            self.cam(cam, 2),
                        )
                    }
                },
            )];
            for usage in &row.forces {
                let through = usage.through_cam.map(|c| self.cam(c, 1));
                items.push((
                    usage.negative,
                    self.product([Some(self.force_name(usage.force)), through]),
                ));
            }
            self.line(out, &self.entry("r", row.coord, None), &self.sum(&items));
        }
        self.end_section(out);
    }

    fn matrices(&self, out: &mut String) {
        let mut entries: BTreeMap<(Block, usize, usize), Vec<(bool, String)>> = BTreeMap::new();
        for row in &self.ir.rows {
            for t in self.ir.row_terms(row) {
                let (block, col) = t.block();
                let constant = match t.var {
                    Var::Constant(param) => Some(self.param(param)),
                    _ => None,
                };
                let coefficient = self.product([
                    self.gate(&t),
                    t.param.map(|p| self.param(p)),
                    self.factor(t.factor),
                    constant,
                ]);
                // Feq collects the forcing terms with the sign of the right-hand side.
                let negative = t.negative ^ (block == Block::Feq);
                entries
                    .entry((block, row.coord, col.unwrap_or(0)))
                    .or_default()
                    .push((negative, coefficient));
            }
        }
        for (block, title) in [
            (Block::Mj, "Mj = dr/dq''"),
            (Block::Mb, "Mb (terms that vanish with q')"),
            (Block::Mc, "Mc (terms linear in q)"),
            (Block::Feq, "Feq"),
        ] {
            let name = match (self.format, block) {
                (Format::Latex, Block::Mj) => "M^{j}",
                (Format::Latex, Block::Mb) => "M^{b}",
                (Format::Latex, Block::Mc) => "M^{c}",
                (Format::Latex, Block::Feq) => "F^{eq}",
                (_, Block::Mj) => "Mj",
                (_, Block::Mb) => "Mb",
                (_, Block::Mc) => "Mc",
                (_, Block::Feq) => "Feq",
            };
            self.section(out, title);
            self.declare(out, name, block != Block::Feq);
            for ((_, row, col), items) in
                entries.range((block, 0, 0)..=(block, usize::MAX, usize::MAX))
            {
                let col = (block != Block::Feq).then_some(*col);
                self.line(out, &self.entry(name, *row, col), &self.sum(items));
            }
            self.end_section(out);
        }
    }
}
