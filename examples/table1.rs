//! The paper's Table 1: five variants of a 2-BM, from the simplest (one main mass per branch) to
//! bending with additional masses. For each, the degrees of freedom, the coordinates and the
//! symbolic model the compiler derived.
//!
//! `cargo run --example table1` prints plain text; `cargo run --example table1 -- --latex`
//! prints LaTeX.

use nbm_runtime::nbm_model;

nbm_model! { struct TableA { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]] } }
nbm_model! { struct TableB { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0], [0, 1, 1]] } }
nbm_model! { struct TableC { de: [[1, 1, 1], [0, 1, 1], [0, 1, 1]] } }
nbm_model! { struct TableD { de: [[1, 1, 1], [0, 1, 1], [0, 1, 1], [0, 1, 1]] } }
nbm_model! { struct TableE { de: [[1, 1, 1], [0, 2, 1], [0, 0, 1]] } }

struct Variant {
    label: &'static str,
    what: &'static str,
    dof: usize,
    coordinates: &'static [&'static str],
    text: &'static str,
    latex: &'static str,
}

fn main() {
    let latex = std::env::args().any(|a| a == "--latex");
    let variants = [
        Variant {
            label: "a",
            what: "one main mass per branch",
            dof: TableA::DOF,
            coordinates: &TableA::COORDINATES,
            text: TableA::EQUATIONS_TEXT,
            latex: TableA::EQUATIONS_LATEX,
        },
        Variant {
            label: "b",
            what: "(a) with shaft bending under both cams",
            dof: TableB::DOF,
            coordinates: &TableB::COORDINATES,
            text: TableB::EQUATIONS_TEXT,
            latex: TableB::EQUATIONS_LATEX,
        },
        Variant {
            label: "c",
            what: "(a) with an additional mass on each follower",
            dof: TableC::DOF,
            coordinates: &TableC::COORDINATES,
            text: TableC::EQUATIONS_TEXT,
            latex: TableC::EQUATIONS_LATEX,
        },
        Variant {
            label: "d",
            what: "(c) with shaft bending",
            dof: TableD::DOF,
            coordinates: &TableD::COORDINATES,
            text: TableD::EQUATIONS_TEXT,
            latex: TableD::EQUATIONS_LATEX,
        },
        Variant {
            label: "e",
            what: "two main masses on branch 1, an additional mass on branch 2",
            dof: TableE::DOF,
            coordinates: &TableE::COORDINATES,
            text: TableE::EQUATIONS_TEXT,
            latex: TableE::EQUATIONS_LATEX,
        },
    ];
    for v in &variants {
        println!("==== Table 1 ({}): {}; N = {}", v.label, v.what, v.dof);
        println!("q = [{}]", v.coordinates.join(", "));
        println!("{}", if latex { v.latex } else { v.text });
    }
}
