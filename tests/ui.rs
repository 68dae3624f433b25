//! Every class of descriptor error is a compile error that says what is wrong and where: at the
//! offending token for inline descriptors, at file:line:column for YAML files.

#[test]
fn descriptor_errors() {
    // trybuild compiles the cases from a copy of this crate; descriptor paths stay relative to here.
    std::env::set_var("NBM_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR"));
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
