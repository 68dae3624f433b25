use nbm_runtime::nbm_model;
nbm_model! { pub struct Syntax = "tests/ui/models/syntax.yaml"; }
fn main() {}
