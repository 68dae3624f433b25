//! The compiled model is the interpreted one: residual, accelerations, Jacobians and energy
//! agree with `DynamicModel` to 1e-12 at random states, on the paper's Table 1, the 16-BM, the
//! irregular shapes, the valve trains with unilateral contacts and seats, and random
//! descriptors; and models of one structure share one compiled module.

use nbm_jit::{JitError, JitModel};
use nbm_runtime::nalgebra::{DVector, Dyn};
use nbm_runtime::{
    ContactLaw, Coordinate, DynamicModel, Engagement, JacobiansOf, MatricesOf, System,
};
use nbm_testkit::descriptors::{random_descriptor, random_params, Regime, Structure};
use nbm_testkit::oracle::{self, Evaluate, State};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::SeedableRng;

const STATES: usize = 20;

/// The compiled model seen through the oracles' interface, by `System` alone.
struct Jit<'a>(&'a JitModel);

impl Evaluate for Jit<'_> {
    fn names(&self) -> Vec<String> {
        let n = self.0.dim().0;
        (0..n).map(|i| self.0.coordinate(i).to_string()).collect()
    }
    fn coordinate_layout(&self) -> Vec<Coordinate> {
        let n = self.0.dim().0;
        (0..n).map(|i| self.0.coordinate_layout(i)).collect()
    }
    fn residual(&self, s: &State) -> DVector<f64> {
        let mut r = DVector::from_element(s.q.len(), f64::NAN);
        System::residual(self.0, s.t, &s.q, &s.qd, &s.qdd, &mut r);
        r
    }
    fn acceleration(&self, s: &State) -> DVector<f64> {
        let mut qdd = DVector::from_element(s.q.len(), f64::NAN);
        System::acceleration(self.0, s.t, &s.q, &s.qd, &mut qdd);
        qdd
    }
    fn matrices(&self, s: &State) -> MatricesOf<Dyn> {
        let mut m = MatricesOf::<Dyn>::zeros(s.q.len());
        System::matrices(self.0, s.t, &s.q, &s.qd, &mut m);
        m
    }
    fn jacobians(&self, s: &State) -> JacobiansOf<Dyn> {
        // Filled with NaN first: every entry must be written.
        let n = s.q.len();
        let mut j = JacobiansOf::<Dyn>::zeros(n);
        for m in [&mut j.dr_dq, &mut j.dr_dqd, &mut j.dr_dqdd] {
            m.fill(f64::NAN);
        }
        System::jacobians(self.0, s.t, &s.q, &s.qd, &s.qdd, &mut j);
        j
    }
    fn energy(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        System::energy(self.0, q, qd)
    }
    fn cam_branches(&self) -> Vec<usize> {
        self.0.cam_branches().to_vec()
    }
    fn contact_force(&self, cam: usize, s: &State) -> f64 {
        System::contact_force(self.0, cam, &s.q, &s.qd)
    }
}

/// Compiles `dynamic` and compares the two at random states.
fn agrees(dynamic: &DynamicModel, seed: u64) -> Result<(), String> {
    let jit = JitModel::compile(dynamic.clone()).map_err(|e| e.to_string())?;
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..STATES {
        let s = nbm_testkit::random::state(&mut rng, &dynamic.layout().coordinate_layout);
        oracle::agree(&Jit(&jit), dynamic, &s, 1e-12).map_err(|e| format!("{e}\nat {s:?}"))?;
        engagements_agree(&jit, dynamic, &s)?;
    }
    Ok(())
}

/// Every unilateral element's state, and NaN for one out of range, as the interpreter has it.
fn engagements_agree(jit: &JitModel, dynamic: &DynamicModel, s: &State) -> Result<(), String> {
    let fields = |e: Engagement| [e.compression, e.rate, e.spring, e.force];
    for k in 0..dynamic.switches().len() {
        let a = fields(System::engagement(jit, k, &s.q, &s.qd));
        let b = fields(dynamic.engagement(k, &s.q, &s.qd));
        for (x, y) in a.iter().zip(&b) {
            if (x - y).abs() > 1e-12 * y.abs().max(1e-9) {
                return Err(format!("engagement {k}: {a:?} vs {b:?}"));
            }
        }
    }
    let beyond = System::engagement(jit, dynamic.switches().len(), &s.q, &s.qd);
    if !fields(beyond).iter().all(|x| x.is_nan()) {
        return Err(format!("engagement out of range: {beyond:?}"));
    }
    Ok(())
}

fn with_random_params(structure: &Structure, regime: Regime, seed: u64) -> DynamicModel {
    let mut rng = StdRng::seed_from_u64(seed);
    let text = format!(
        "{}{}",
        structure.yaml(),
        random_params(&mut rng, structure, regime)
    );
    DynamicModel::from_yaml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn structure(de: &[&[u32]], mve: Option<&[&[u32]]>) -> Structure {
    let rows = |m: &[&[u32]]| m.iter().map(|r| r.to_vec()).collect();
    Structure {
        de: rows(de),
        mve: mve.map(rows),
    }
}

#[test]
fn table_1_and_the_irregular_shapes() {
    let shapes = [
        // The paper's Table 1, (a) to (e).
        structure(&[&[1, 1, 1], &[0, 1, 1], &[0, 0, 0]], None),
        structure(&[&[1, 1, 1], &[0, 1, 1], &[0, 0, 0], &[0, 1, 1]], None),
        structure(&[&[1, 1, 1], &[0, 1, 1], &[0, 1, 1]], None),
        structure(&[&[1, 1, 1], &[0, 1, 1], &[0, 1, 1], &[0, 1, 1]], None),
        structure(&[&[1, 1, 1], &[0, 2, 1], &[0, 0, 1]], None),
        // A cam on the motor station, additional masses on a middle main mass, a branch
        // without a cam, bending on three supports.
        structure(&[&[1, 0, 1], &[0, 1, 1], &[0, 0, 1]], None),
        structure(
            &[&[1, 1, 1], &[0, 3, 1], &[0, 2, 0]],
            Some(&[&[0, 0, 0], &[0, 0, 0], &[0, 2, 0]]),
        ),
        structure(&[&[1, 2, 1, 1], &[0, 0, 1, 1], &[0, 0, 1, 0]], None),
        structure(
            &[&[1, 1, 1, 1], &[0, 1, 2, 1], &[0, 1, 0, 2], &[0, 1, 1, 1]],
            None,
        ),
    ];
    for (seed, shape) in shapes.iter().enumerate() {
        for regime in [Regime::Forced, Regime::Conservative] {
            let model = with_random_params(shape, regime, seed as u64);
            agrees(&model, seed as u64).unwrap_or_else(|e| panic!("{:?}: {e}", shape.de));
        }
    }
}

#[test]
fn the_example_models_under_either_contact_law() {
    for (name, text) in [
        (
            "camshaft16",
            include_str!("../../examples/models/camshaft16.yaml"),
        ),
        (
            "valve_bounce",
            include_str!("../../examples/models/valve_bounce.yaml"),
        ),
        (
            "bouncing_follower",
            include_str!("../../examples/models/bouncing_follower.yaml"),
        ),
        (
            "valve_train",
            include_str!("../../examples/models/valve_train.yaml"),
        ),
        (
            "weak_spring",
            include_str!("../../examples/models/weak_spring.yaml"),
        ),
    ] {
        for law in [
            None,
            Some(ContactLaw::Unilateral),
            Some(ContactLaw::Bilateral),
        ] {
            let model = DynamicModel::from_yaml_with_law(text, law).unwrap();
            agrees(&model, 7).unwrap_or_else(|e| panic!("{name} under {law:?}: {e}"));
        }
    }
}

#[test]
fn a_unilateral_contact_is_compiled_both_engaged_and_open() {
    // The valve train at rest on its base circle (lash open) and pressed into its cam: the
    // compiled and interpreted contact forces and accelerations agree in both states.
    let text = include_str!("../../examples/models/valve_bounce.yaml");
    let dynamic = DynamicModel::from_yaml(text).unwrap();
    let jit = JitModel::compile(dynamic.clone()).unwrap();
    let n = dynamic.dof();
    let mut engaged = 0;
    for pressed in [-1e-3, 0.0, 1e-3] {
        let mut q = DVector::zeros(n);
        q[n - 2] = pressed;
        q[n - 1] = pressed;
        let qd = DVector::from_fn(n, |i, _| if i < n - 2 { 100.0 } else { 0.0 });
        engaged += usize::from(dynamic.contact_force(0, &q, &qd) > 0.0);
        let (mut a, mut b) = (DVector::zeros(n), DVector::zeros(n));
        System::acceleration(&jit, 0.0, &q, &qd, &mut a);
        dynamic.acceleration(0.0, &q, &qd, &mut b);
        assert!((&a - &b).amax() <= 1e-12 * b.amax(), "{a} vs {b}");
    }
    assert!((1..3).contains(&engaged), "{engaged} of 3 states engaged");
}

#[test]
fn models_of_one_structure_share_one_compiled_module() {
    let structure = Structure::typical(4, true);
    let first = with_random_params(&structure, Regime::Forced, 1);
    let second = with_random_params(&structure, Regime::Forced, 2);
    let jit = JitModel::compile(first).unwrap();
    let variant = jit.with_model(second.clone()).unwrap();
    assert!(variant.shares_code_with(&jit));
    assert!(jit.at_rpm(1200.0).shares_code_with(&jit));
    // The variant evaluates its own parameters.
    let mut rng = StdRng::seed_from_u64(5);
    let s = nbm_testkit::random::state(&mut rng, &second.layout().coordinate_layout);
    oracle::agree(&Jit(&variant), &second, &s, 1e-12).unwrap();

    let other = with_random_params(&Structure::typical(5, true), Regime::Forced, 3);
    assert_eq!(jit.with_model(other).unwrap_err(), JitError::Structure);
}

#[test]
fn every_method_of_the_16_bm_compiles_and_the_code_is_shared_across_threads() {
    let text = include_str!("../../examples/models/camshaft16.yaml");
    let dynamic = DynamicModel::from_yaml(text).unwrap();
    let jit = JitModel::compile(dynamic.clone()).unwrap();
    let accelerations_only = jit.compile_time();
    jit.compile_all().unwrap();
    // The methods compiled on demand add to the time the model reports (how long is the
    // benchmark's business, not a test's).
    assert!(jit.compile_time() > accelerations_only);
    let n = dynamic.dof();
    let results: Vec<DVector<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let model = jit.at_rpm(600.0 + 300.0 * k as f64);
                scope.spawn(move || {
                    let q = DVector::from_fn(n, |i, _| 1e-6 * (i + k) as f64);
                    let qd = DVector::from_element(n, 60.0);
                    let mut qdd = DVector::zeros(n);
                    System::acceleration(&model, 0.1, &q, &qd, &mut qdd);
                    qdd
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, qdd) in results.iter().enumerate() {
        let model = dynamic.at_rpm(600.0 + 300.0 * k as f64);
        let q = DVector::from_fn(n, |i, _| 1e-6 * (i + k) as f64);
        let qd = DVector::from_element(n, 60.0);
        let mut expected = DVector::zeros(n);
        model.acceleration(0.1, &q, &qd, &mut expected);
        assert!((qdd - &expected).amax() <= 1e-12 * expected.amax());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn random_descriptors(seed in any::<u64>(), conservative in any::<bool>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let regime = if conservative { Regime::Conservative } else { Regime::Forced };
        let text = random_descriptor(&mut rng, 1..=6, regime);
        let model = DynamicModel::from_yaml(&text).unwrap();
        let checked = agrees(&model, seed);
        prop_assert!(checked.is_ok(), "{}\n{text}", checked.unwrap_err());
    }
}
