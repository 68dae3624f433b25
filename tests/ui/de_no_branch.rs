use nbm_runtime::nbm_model;
nbm_model! { pub struct MotorOnly { de: [[1], [0], [0]] } }
fn main() {}
