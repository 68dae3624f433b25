use nbm_runtime::nbm_model;
nbm_model! { pub struct WrongType = "tests/ui/models/wrong_type.yaml"; }
fn main() {}
