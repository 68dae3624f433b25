//! The test models, compiled once and shared by the tests and benchmarks.

use nbm_runtime::nbm_model;

// The paper's Table 1 (docs/model.md, "Descriptor").
nbm_model! { pub struct TableA { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]] } }
nbm_model! { pub struct TableB { de: [[1, 1, 1], [0, 1, 1], [0, 0, 0], [0, 1, 1]] } }
nbm_model! { pub struct TableC { de: [[1, 1, 1], [0, 1, 1], [0, 1, 1]] } }
nbm_model! { pub struct TableD { de: [[1, 1, 1], [0, 1, 1], [0, 1, 1], [0, 1, 1]] } }
nbm_model! { pub struct TableE { de: [[1, 1, 1], [0, 2, 1], [0, 0, 1]] } }
// The study case: 16 typical branches with bending on two bearings.
nbm_model! { pub struct Camshaft16 = "../examples/models/camshaft16.yaml"; }
// Irregular shapes: a cam on the motor station (branch 1 has no shaft station of its own) …
nbm_model! { pub struct CamOnMotor { de: [[1, 0, 1], [0, 1, 1], [0, 0, 1]] } }
// … three main masses with two additional masses hanging on the second (MVE) …
nbm_model! {
    pub struct LongBranch {
        de: [[1, 1, 1], [0, 3, 1], [0, 2, 0]],
        mve: [[0, 0, 0], [0, 0, 0], [0, 2, 0]],
    }
}
// … a branch without a cam (a gear on two shaft stations) …
nbm_model! { pub struct NoCam { de: [[1, 2, 1, 1], [0, 0, 1, 1], [0, 0, 1, 0]] } }
// … and bending on a shaft with three supports, under cams of every kind of branch.
nbm_model! {
    pub struct ThreeSupports { de: [[1, 1, 1, 1], [0, 1, 2, 1], [0, 1, 0, 2], [0, 1, 1, 1]] }
}
