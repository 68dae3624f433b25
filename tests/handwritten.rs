//! The hand-written 16-BM (`nbm_testkit::handwritten`), derived on paper without the IR, against the
//! generated study case: both must be the same model, or the benchmarks would compare different
//! work (and a disagreement would point at one of the two derivations).

use nbm_runtime::nalgebra::DMatrix;
use nbm_testkit::handwritten::Handwritten16;
use nbm_testkit::models::{Camshaft16, Camshaft16Params};
use nbm_testkit::oracle::{self, Evaluate, Generated, State};
use rand::SeedableRng;

fn states(seed: u64, count: usize) -> Vec<State> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| nbm_testkit::random::state(&mut rng, &Camshaft16::COORDINATE_LAYOUT))
        .collect()
}

fn models() -> (Camshaft16, Handwritten16) {
    let generated = Camshaft16::new(Camshaft16Params::default()).expect("valid parameters");
    let hand = Handwritten16::new(&Camshaft16Params::default()).expect("valid parameters");
    (generated, hand)
}

/// Every entry of `a` equals `b` to `tolerance` of the largest entry of its row in either.
fn rows_agree(a: &DMatrix<f64>, b: &DMatrix<f64>, tolerance: f64, what: &str) {
    for i in 0..a.nrows() {
        let scale = a.row(i).amax().max(b.row(i).amax());
        for k in 0..a.ncols() {
            let error = (a[(i, k)] - b[(i, k)]).abs();
            assert!(
                error <= tolerance * scale,
                "{what}[{}, {}]: generated {:e}, hand-written {:e} (row scale {scale:e})",
                Camshaft16::COORDINATES[i],
                Camshaft16::COORDINATES[k],
                a[(i, k)],
                b[(i, k)]
            );
        }
    }
}

/// Residual (to each row's scale), accelerations, matrices, Jacobians, energy, cam branches and
/// contact forces agree at 50 random states; the Jacobians also row by row, which is stricter than `agree`'s per-matrix
/// scale for the light rows (stations, bending) beside the stiff ones.
#[test]
fn handwritten_agrees_with_generated() {
    let (generated, hand) = models();
    let (g, h) = (Generated(&generated), Generated(&hand));
    for (k, s) in states(65, 50).iter().enumerate() {
        oracle::agree(&g, &h, s, 1e-12).unwrap_or_else(|e| panic!("state {k}: {e}"));
        let (jg, jh) = (g.jacobians(s), h.jacobians(s));
        rows_agree(&jg.dr_dq, &jh.dr_dq, 1e-12, "dr/dq");
        rows_agree(&jg.dr_dqd, &jh.dr_dqd, 1e-12, "dr/dq'");
        rows_agree(&jg.dr_dqdd, &jh.dr_dqdd, 1e-12, "dr/dq''");
    }
}

/// The same cams, branch by branch: the same position function at every angle, and the contact
/// force of each (in `handwritten_agrees_with_generated`) with the cam of the same branch.
#[test]
fn handwritten_cams_are_the_generated_ones() {
    use nbm_runtime::Model;
    let (generated, hand) = models();
    assert_eq!(Model::cam_branches(&hand), Model::cam_branches(&generated));
    let (gc, hc) = (Model::cams(&generated), Model::cams(&hand));
    assert_eq!(gc.len(), 16);
    assert_eq!(hc.len(), gc.len());
    for (k, (g, h)) in gc.iter().zip(hc).enumerate() {
        for step in 0..72 {
            let angle = f64::from(step) * std::f64::consts::TAU / 72.0 + 0.01;
            assert_eq!(g.eval(angle), h.eval(angle), "cam {k} at {angle}");
        }
    }
}

/// The hand-written model on its own passes the forced oracles (matrix form, acceleration,
/// Jacobians against finite differences), so that agreement above is not two shared mistakes.
#[test]
fn handwritten_passes_the_oracles() {
    let (_, hand) = models();
    for (k, s) in states(16, 10).iter().enumerate() {
        oracle::check_forced(&Generated(&hand), s).unwrap_or_else(|e| panic!("state {k}: {e}"));
    }
}

/// The benchmarks build the hand-written model from `benches/models/typical_16_bending.yaml`
/// and compare it with the generated model of that file: it must be the study case itself.
#[test]
fn bench_model_is_the_study_case() {
    let (generated, _) = models();
    let params =
        Camshaft16Params::from_yaml(include_str!("../benches/models/typical_16_bending.yaml"))
            .expect("the bench's 16-BM has the study case's structure");
    let hand = Handwritten16::new(&params).expect("valid parameters");
    let (g, h) = (Generated(&generated), Generated(&hand));
    for (k, s) in states(1, 5).iter().enumerate() {
        oracle::agree(&g, &h, s, 1e-12).unwrap_or_else(|e| panic!("state {k}: {e}"));
    }
}
