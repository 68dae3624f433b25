use nbm_runtime::nbm_model;
nbm_model! { pub struct EmptyFile = "tests/ui/models/empty_branch.yaml"; }
fn main() {}
