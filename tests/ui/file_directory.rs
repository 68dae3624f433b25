use nbm_runtime::nbm_model;
nbm_model! { pub struct Folder = "tests/ui/models"; }
fn main() {}
