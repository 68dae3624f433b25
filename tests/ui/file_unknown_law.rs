use nbm_runtime::nbm_model;
nbm_model! { pub struct UnknownLaw = "tests/ui/models/unknown_law.yaml"; }
fn main() {}
