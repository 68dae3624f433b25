use nbm_runtime::nbm_model;
nbm_model! { pub struct Missing = "tests/ui/models/does_not_exist.yaml"; }
fn main() {}
