use nbm_runtime::nbm_model;
nbm_model! { pub struct TwoRows { de: [[1, 1], [0, 1]] } }
fn main() {}
