use nbm_runtime::nbm_model;
nbm_model! { pub struct BendingParamsFile = "tests/ui/models/bending_without_s4.yaml"; }
fn main() {}
