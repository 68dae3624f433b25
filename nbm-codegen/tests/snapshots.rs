//! The formatted code generated for the models of the paper's Table 1, (a) to (e).
//!
//! The snapshots are committed in `tests/snapshots/`. After a deliberate change to the generated
//! code, re-bless them with cargo-insta (`cargo insta test -p nbm-codegen --test snapshots
//! --review`, or `cargo insta review` after a failed run), or without it with
//! `INSTA_UPDATE=always cargo test -p nbm-codegen --test snapshots`, and review the diff in git.
//! Where `CI` is set, insta writes nothing: any difference fails the test.

use std::path::Path;

/// The expansion of `nbm_model! { <macro_input> }`, formatted.
fn formatted_expansion(macro_input: &str) -> String {
    let tokens = macro_input.parse().expect("the macro input is tokens");
    let expansion = nbm_codegen::expand(tokens, Path::new(env!("CARGO_MANIFEST_DIR")));
    prettyplease::unparse(&syn::parse2(expansion).expect("the expansion is Rust items"))
}

/// Checks the code of the inline descriptor `de` against the snapshot `snapshot`, and that the
/// same descriptor in YAML gives the same code through `generated_code`.
fn check(snapshot: &str, struct_name: &str, de: &str) {
    let code = formatted_expansion(&format!("pub struct {struct_name} {{ de: {de} }}"));
    let from_yaml = nbm_codegen::generated_code(struct_name, &format!("de: {de}\n"))
        .expect("the descriptor is valid");
    assert_eq!(from_yaml, code);
    insta::assert_snapshot!(snapshot, code);
}

#[test]
fn table1_a() {
    check("table1_a", "TableA", "[[1, 1, 1], [0, 1, 1], [0, 0, 0]]");
}

#[test]
fn table1_b() {
    check(
        "table1_b",
        "TableB",
        "[[1, 1, 1], [0, 1, 1], [0, 0, 0], [0, 1, 1]]",
    );
}

#[test]
fn table1_c() {
    check("table1_c", "TableC", "[[1, 1, 1], [0, 1, 1], [0, 1, 1]]");
}

#[test]
fn table1_d() {
    check(
        "table1_d",
        "TableD",
        "[[1, 1, 1], [0, 1, 1], [0, 1, 1], [0, 1, 1]]",
    );
}

#[test]
fn table1_e() {
    check("table1_e", "TableE", "[[1, 1, 1], [0, 2, 1], [0, 0, 1]]");
}

/// Table 1 (e)'s branches with unilateral contacts, a lash on branch 2 and a seat under branch
/// 1's valve: the laws and their engagement in every method.
#[test]
fn unilateral_with_lash_and_seat() {
    let yaml = "\
de: [[1, 1, 1], [0, 2, 1], [0, 0, 1]]
params:
  motor: { inertia: 1.0, drive: { constant: 0.0 } }
  branch:
    shaft: { inertia: 1.0e-3, stiffness: 1.0e5 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.1, stiffness: 1.0e7, b: 10.0, closing: { stiffness: 1.0e4, force: 100.0 } }
    additional: { mass: 0.05, stiffness: 1.0e6 }
    contact: unilateral
  branches:
    1:
      main:
        - { mass: 0.1 }
        - { mass: 0.2, seat: { stiffness: 1.0e8, zeta: 0.2, position: 0.0 } }
    2: { contact: { unilateral: { lash: 2.0e-4 } } }
";
    let code = nbm_codegen::generated_code("Unilateral", yaml).expect("the descriptor is valid");
    insta::assert_snapshot!("unilateral_with_lash_and_seat", code);
}
