//! The symbolic model in Mathematica input form, for comparison with the original tool.

use nbm_core::ir::Ir;
use nbm_core::symbolic::{render, Format};

fn ir(descriptor: &str) -> Ir {
    let loaded = nbm_core::yaml::load(descriptor).expect("valid descriptor");
    Ir::new(loaded.layout, &loaded.contacts)
}

/// Table 1 (e) with bending under branch 1: two main masses, an additional mass, a bending
/// station. Checked by hand against docs/model.md, "Equations of motion".
#[test]
fn mathematica_form_of_a_branched_model() {
    let model = ir("de: [[1, 1, 1], [0, 2, 1], [0, 0, 1], [0, 1, 0]]\n");
    assert_eq!(
        render(&model, Format::Mathematica),
        include_str!("snapshots/table1_e_bending.m")
    );
}

/// Every form has one residual row and one diagonal Mj entry per coordinate.
#[test]
fn every_form_writes_every_equation() {
    let model = ir(include_str!("../../examples/models/camshaft16.yaml"));
    for (format, residual_prefix, diagonal) in [
        (Format::Text, "r[", "Mj[phi3, phi3] = J3"),
        (
            Format::Latex,
            "r_{",
            "M^{j}_{\\varphi_{3}, \\varphi_{3}} &= J_{3}",
        ),
        (Format::Mathematica, "r[[", "Mj[[4, 4]] = J[3];"),
    ] {
        let text = render(&model, format);
        let rows = text
            .lines()
            .filter(|l| l.starts_with(residual_prefix))
            .count();
        assert_eq!(rows, 65, "{format:?}");
        assert!(text.contains(diagonal), "{format:?}");
    }
}

/// A unilateral contact with lash and a seat print as what they are: the compression, the
/// clamped force while compressed, and the engagement that gates their terms in the matrices.
#[test]
fn unilateral_elements_print_their_law_and_its_switching_condition() {
    let model = ir(include_str!("../../examples/models/valve_bounce.yaml"));
    let text = render(&model, Format::Text);
    for line in [
        "dF1.1 = -y1.1 - L1",
        "F1.1 = max(0, -c1.1*y1.1 - b1.1*y1.1' - c1.1*L1) if dF1.1 > 0, else 0",
        "eF1.1 = 1 if F1.1 > 0, else 0",
        "dFs1.2 = xs1.2 - P1 - y1.2",
        "eFs1.2 = 1 if Fs1.2 > 0, else 0",
        "Mc[y1.2, y1.2] = c1.2 + c'1.2 + eFs1.2*ks1.2",
    ] {
        assert!(text.lines().any(|l| l == line), "no {line:?} in\n{text}");
    }
    let mathematica = render(&model, Format::Mathematica);
    assert!(
        mathematica.contains("F[1, 1] = If[dF[1, 1] > 0, Max[0, "),
        "{mathematica}"
    );
}
