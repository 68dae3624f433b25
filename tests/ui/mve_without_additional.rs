use nbm_runtime::nbm_model;
nbm_model! {
    pub struct NoChain {
        de: [[1, 1], [0, 2], [0, 0]],
        mve: [[0, 0], [0, 0], [0, 1]],
    }
}
fn main() {}
