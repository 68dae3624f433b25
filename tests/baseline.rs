//! The dense baseline of the benchmarks computes what the generated model computes, so the
//! benchmark compares equal work; it is also a second, independent reading of the IR.

use nbm::baseline::DenseModel;
use nbm::models::Camshaft16;
use nbm_runtime::nalgebra::{DVector, SVector};
use nbm_runtime::{Matrices, Model};
use rand::SeedableRng;

#[test]
fn dense_baseline_agrees_with_the_generated_16bm() {
    let model = Camshaft16::new(Default::default()).unwrap();
    let dense = DenseModel::from_yaml(include_str!("../examples/models/camshaft16.yaml")).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for _ in 0..50 {
        let s = nbm::random::state(&mut rng, &Camshaft16::COORDINATES);
        let dyn_vec = |v: &SVector<f64, 65>| DVector::from_column_slice(v.as_slice());
        let (q, qd, qdd) = (dyn_vec(&s.q), dyn_vec(&s.qd), dyn_vec(&s.qdd));

        let mut generated = Box::new(Matrices::zeros());
        model.matrices(s.t, &s.q, &s.qd, &mut generated);
        let m = dense.matrices(s.t, &q, &qd);
        let scale = generated.mc.amax();
        for (a, b) in [
            (generated.mj.as_slice(), m.mj.as_slice()),
            (generated.mb.as_slice(), m.mb.as_slice()),
            (generated.mc.as_slice(), m.mc.as_slice()),
            (generated.feq.as_slice(), m.feq.as_slice()),
        ] {
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
            }
        }

        let mut r = SVector::zeros();
        model.residual(s.t, &s.q, &s.qd, &s.qdd, &mut r);
        let dense_r = dense.residual(s.t, &q, &qd, &qdd);
        let scale = nbm::oracle::row_scales(&generated, &s);
        for i in 0..65 {
            assert!(
                (r[i] - dense_r[i]).abs() <= 1e-12 * scale[i],
                "residual row {i}"
            );
        }

        let mut qdd_generated = SVector::zeros();
        model.acceleration(s.t, &s.q, &s.qd, &mut qdd_generated);
        let qdd_dense = dense.acceleration(s.t, &q, &qd).expect("Mj is regular");
        for i in 0..65 {
            let tolerance = 1e-9 * qdd_generated.amax();
            assert!(
                (qdd_generated[i] - qdd_dense[i]).abs() <= tolerance,
                "acceleration of {}",
                Camshaft16::COORDINATES[i]
            );
        }
    }
}
