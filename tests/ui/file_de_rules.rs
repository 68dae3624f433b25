use nbm_runtime::nbm_model;
nbm_model! { pub struct Rules = "tests/ui/models/de_rules.yaml"; }
fn main() {}
