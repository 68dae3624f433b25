use nbm_runtime::nbm_model;
nbm_model! { pub struct TwoBendings { de: [[1, 1], [0, 1], [0, 0], [0, 2]] } }
fn main() {}
