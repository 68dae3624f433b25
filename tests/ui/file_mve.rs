use nbm_runtime::nbm_model;
nbm_model! { pub struct MveFile = "tests/ui/models/mve.yaml"; }
fn main() {}
