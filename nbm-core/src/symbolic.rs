//! The symbolic model as text: element forces, the residual in Newton–Euler form, and the matrix
//! form `Mj q̈ + Mb q̇ + Mc q = Feq` entry by entry. Plain text and LaTeX share one walk over the IR
//! and differ only in notation.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::ir::{Block, Factor, Force, Inertial, Ir, Param, Term, Var};

/// How the symbolic model is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Text,
    Latex,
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
    fn latex(&self) -> bool {
        self.format == Format::Latex
    }

    /// The index part of a coordinate name: "1.2" for `y1.2`, "0" for `phi0`.
    fn suffix(&self, coord: usize) -> &str {
        let name = &self.ir.layout.coordinates[coord];
        name.trim_start_matches(|c: char| c.is_ascii_alphabetic())
    }

    fn symbol(&self, base: &str, index: &str) -> String {
        if self.latex() {
            format!("{base}_{{{index}}}")
        } else {
            format!("{base}{index}")
        }
    }

    /// The coordinate's name split into its letter and its index, in the output's notation.
    fn coordinate_parts(&self, coord: usize) -> (&str, &str) {
        let name = &self.ir.layout.coordinates[coord];
        let base = name.trim_end_matches(|c: char| c.is_ascii_digit() || c == '.');
        let base = match (self.latex(), base) {
            (true, "phi") => "\\varphi",
            _ => base,
        };
        (base, self.suffix(coord))
    }

    fn coordinate(&self, coord: usize) -> String {
        self.derivative(coord, 0)
    }

    fn derivative(&self, coord: usize, order: usize) -> String {
        let (base, index) = self.coordinate_parts(coord);
        match (self.latex(), order) {
            (_, 0) => self.symbol(base, index),
            (true, 1) => self.symbol(&format!("\\dot{{{base}}}"), index),
            (true, _) => self.symbol(&format!("\\ddot{{{base}}}"), index),
            (false, 1) => format!("{}'", self.symbol(base, index)),
            (false, _) => format!("{}''", self.symbol(base, index)),
        }
    }

    fn param(&self, param: Param) -> String {
        let l = &self.ir.layout;
        match param {
            Param::Inertia(k) => {
                let base = if k == 0 || k <= l.stations.len() {
                    "J"
                } else if l.mains.iter().any(|m| m.coord == k) {
                    "m"
                } else if l.additionals.iter().any(|a| a.coord == k) {
                    "ma"
                } else {
                    "mb"
                };
                self.symbol(base, self.suffix(k))
            }
            Param::ShaftStiffness(s) => self.symbol("k", self.suffix(l.stations[s].coord)),
            Param::ShaftDamping(s) => self.symbol("bk", self.suffix(l.stations[s].coord)),
            Param::ChainStiffness(i) => self.symbol("c", self.suffix(l.mains[i].coord)),
            Param::ChainDamping(i) => self.symbol("b", self.suffix(l.mains[i].coord)),
            Param::ClosingStiffness(i) => self.symbol("c'", self.suffix(l.mains[i].coord)),
            Param::ClosingDamping(i) => self.symbol("b'", self.suffix(l.mains[i].coord)),
            Param::ClosingForce(i) => self.symbol("g", self.suffix(l.mains[i].coord)),
            Param::AdditionalStiffness(a) => self.symbol("ca", self.suffix(l.additionals[a].coord)),
            Param::AdditionalDamping(a) => self.symbol("ba", self.suffix(l.additionals[a].coord)),
            Param::BendingStiffness(a, b) => self.matrix_symbol("K", a, b),
            Param::BendingDamping(a, b) => self.matrix_symbol("B", a, b),
        }
    }

    fn matrix_symbol(&self, base: &str, a: usize, b: usize) -> String {
        let l = &self.ir.layout;
        let index = format!("{},{}", l.bendings[a].branch, l.bendings[b].branch);
        if self.latex() {
            format!("{base}_{{{index}}}")
        } else {
            format!("{base}[{index}]")
        }
    }

    fn cam(&self, cam: usize, order: usize) -> String {
        let branch = self.ir.layout.cams[cam].branch.to_string();
        let primes = "'".repeat(order);
        if self.latex() {
            format!("\\Pi{primes}_{{{branch}}}")
        } else {
            format!("P{primes}{branch}")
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
            Factor::Drive => Some(if self.latex() {
                "M_{0}".to_string()
            } else {
                "M0".to_string()
            }),
        }
    }

    fn times(&self) -> &'static str {
        if self.latex() {
            " "
        } else {
            "*"
        }
    }

    fn force_name(&self, force: Force) -> String {
        let l = &self.ir.layout;
        match force {
            Force::Drive => self.factor(Factor::Drive).unwrap_or_default(),
            Force::Shaft(s) => self.symbol("T", self.suffix(l.stations[s].coord)),
            Force::Chain(i) => self.symbol("F", self.suffix(l.mains[i].coord)),
            Force::Closing(i) => self.symbol("H", self.suffix(l.mains[i].coord)),
            Force::Additional(a) => self.symbol("G", self.suffix(l.additionals[a].coord)),
            Force::Bending(b) => self.symbol("S", self.suffix(l.bendings[b].coord)),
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
        }
    }

    fn term(&self, t: &Term) -> String {
        self.product([
            t.param.map(|p| self.param(p)),
            self.factor(t.factor),
            self.var(t.var),
        ])
    }

    fn line(&self, out: &mut String, lhs: &str, rhs: &str) {
        if self.latex() {
            let _ = writeln!(out, "{lhs} &= {rhs} \\\\");
        } else {
            let _ = writeln!(out, "{lhs} = {rhs}");
        }
    }

    fn section(&self, out: &mut String, title: &str) {
        if self.latex() {
            let _ = writeln!(out, "% {title}\n\\begin{{aligned}}");
        } else {
            let _ = writeln!(out, "\n## {title}");
        }
    }

    fn end_section(&self, out: &mut String) {
        if self.latex() {
            let _ = writeln!(out, "\\end{{aligned}}");
        }
    }

    fn header(&self, out: &mut String) {
        let l = &self.ir.layout;
        let comment = if self.latex() { "%" } else { "#" };
        let _ = writeln!(
            out,
            "{comment} nbm symbolic model: n = {} branches, N = {} degrees of freedom",
            l.branch_count(),
            l.dof()
        );
        let _ = writeln!(out, "{comment} q = [{}]", l.coordinates.join(", "));
        for (c, cam) in l.cams.iter().enumerate() {
            let _ = writeln!(
                out,
                "{comment} cam of branch {} on {}: {} = Pi_{}({} - phase_{})",
                cam.branch,
                l.coordinates[cam.station],
                self.cam(c, 0),
                cam.branch,
                l.coordinates[cam.station],
                cam.branch
            );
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
            self.line(out, &self.force_name(force), &self.sum(&items));
        }
        self.end_section(out);
    }

    fn residual(&self, out: &mut String) {
        self.section(out, "residual (Newton-Euler, left side minus right side)");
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
                        let rate = self.derivative(phi, 1);
                        let square = format!("{rate}^2");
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
            let lhs = if self.latex() {
                format!("r_{{{}}}", self.coordinate(row.coord))
            } else {
                format!("r[{}]", self.ir.layout.coordinates[row.coord])
            };
            self.line(out, &lhs, &self.sum(&items));
        }
        self.end_section(out);
    }

    fn matrices(&self, out: &mut String) {
        let mut entries: BTreeMap<(Block, usize, usize), Vec<(bool, String)>> = BTreeMap::new();
        for row in &self.ir.rows {
            for t in self.ir.row_terms(row) {
                let (block, col) = t.block();
                let coefficient =
                    self.product([t.param.map(|p| self.param(p)), self.factor(t.factor)]);
                // Feq collects the forcing terms with the sign of the right-hand side.
                let negative = t.negative ^ (block == Block::Feq);
                entries
                    .entry((block, row.coord, col.unwrap_or(0)))
                    .or_default()
                    .push((negative, coefficient));
            }
        }
        let names = &self.ir.layout.coordinates;
        for (block, title) in [
            (Block::Mj, "Mj = dr/dq''"),
            (Block::Mb, "Mb (terms that vanish with q')"),
            (Block::Mc, "Mc (terms linear in q)"),
            (Block::Feq, "Feq"),
        ] {
            self.section(out, title);
            for ((_, row, col), items) in
                entries.range((block, 0, 0)..=(block, usize::MAX, usize::MAX))
            {
                let label = format!("{block:?}");
                let lhs = match (self.latex(), block) {
                    (false, Block::Feq) => format!("Feq[{}]", names[*row]),
                    (false, _) => format!("{label}[{}, {}]", names[*row], names[*col]),
                    (true, Block::Feq) => format!("F^{{eq}}_{{{}}}", self.coordinate(*row)),
                    (true, _) => format!(
                        "{}^{{{}}}_{{{}, {}}}",
                        &label[..1],
                        &label[1..],
                        self.coordinate(*row),
                        self.coordinate(*col)
                    ),
                };
                self.line(out, &lhs, &self.sum(items));
            }
            self.end_section(out);
        }
    }
}
