use nbm_runtime::nbm_model;
nbm_model! { pub struct NotInteger = "tests/ui/models/not_integer.yaml"; }
fn main() {}
