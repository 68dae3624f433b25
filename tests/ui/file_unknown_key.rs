use nbm_runtime::nbm_model;
nbm_model! { pub struct UnknownKey = "tests/ui/models/unknown_key.yaml"; }
fn main() {}
