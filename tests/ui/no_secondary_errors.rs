// A broken descriptor reports its own error only: the user's code around it still type-checks.
use nbm_runtime::nbm_model;
nbm_model! { pub struct Broken { de: [[1, 1], [0, 0], [0, 1]] } }
fn build(params: BrokenParams) -> Result<Broken, nbm_runtime::ParamError> {
    Broken::new(params)
}
fn main() {
    let _ = build;
}
