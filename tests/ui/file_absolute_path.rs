use nbm_runtime::nbm_model;
nbm_model! { pub struct Absolute = "/etc/camshaft.yaml"; }
fn main() {}
