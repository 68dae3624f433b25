use nbm_runtime::nbm_model;
nbm_model! { pub struct Unknown { de: [[1, 1], [0, 1], [0, 0]], params: [[1]] } }
fn main() {}
