use nbm_runtime::nbm_model;
nbm_model! {
    pub struct PastChain {
        de: [[1, 1], [0, 2], [0, 1]],
        mve: [[0, 0], [0, 0], [0, 3]],
    }
}
fn main() {}
