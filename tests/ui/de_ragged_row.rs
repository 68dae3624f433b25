use nbm_runtime::nbm_model;
nbm_model! { pub struct Ragged { de: [[1, 1, 1], [0, 1], [0, 0, 0]] } }
fn main() {}
