use nbm_runtime::nbm_model;
nbm_model! { pub struct Fractional { de: [[1, 1], [0, 1.5], [0, 0]] } }
fn main() {}
