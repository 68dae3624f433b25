use nbm_runtime::nbm_model;
nbm_model! {
    pub struct MveShape {
        de: [[1, 1, 1], [0, 2, 1], [0, 1, 1]],
        mve: [[0, 0], [0, 0], [0, 1]],
    }
}
fn main() {}
