use nbm_runtime::nbm_model;
nbm_model! { pub struct NoDe { mve: [[0, 0], [0, 0], [0, 0]] } }
fn main() {}
