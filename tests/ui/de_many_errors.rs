// Every broken rule is reported, each at its own entry.
use nbm_runtime::nbm_model;
nbm_model! { pub struct Many { de: [[1, 1, 0, 1], [0, 0, 0, 1], [0, 1, 0, 0], [1, 0, 0, 3]] } }
fn main() {}
