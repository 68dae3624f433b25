use nbm_runtime::nbm_model;
nbm_model! { pub struct RaggedFile = "tests/ui/models/ragged.yaml"; }
fn main() {}
