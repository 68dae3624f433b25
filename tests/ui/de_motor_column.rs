use nbm_runtime::nbm_model;
nbm_model! { pub struct BadMotor { de: [[2, 1], [1, 1], [0, 0]] } }
fn main() {}
