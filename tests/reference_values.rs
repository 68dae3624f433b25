//! DynamicModel's accelerations and energy at fixed states of two example models, against the
//! committed fixture nbm-py/tests/reference/acceleration.csv, which the Python package's tests
//! compare its own results with to the bit. `NBM_BLESS=1` rewrites the fixture.

use std::fmt::Write;
use std::path::Path;

use nbm_runtime::nalgebra::DVector;
use nbm_runtime::simulate::coordinates_of;
use nbm_runtime::DynamicModel;

const MODELS: [&str; 2] = ["camshaft16", "valve_train"];
const FIXTURE: &str = "nbm-py/tests/reference/acceleration.csv";

/// State `case` of `model`: shaft stations near angle 0.7·case turning near 600 rpm, every
/// deflection a few tenths of a millimetre moving at a few cm/s, all different.
fn state(model: &DynamicModel, case: usize) -> (f64, DVector<f64>, DVector<f64>) {
    let k = case as f64;
    let coordinates = coordinates_of(model);
    let mut q = DVector::zeros(model.dof());
    let mut qd = DVector::zeros(model.dof());
    for (i, coordinate) in coordinates.iter().enumerate() {
        let x = 1.3 * i as f64 + k;
        if coordinate.is_shaft_angle() {
            q[i] = 0.7 * k + 1e-3 * x.sin();
            qd[i] = 62.8 + 0.5 * x.cos();
        } else {
            q[i] = 3e-4 * x.sin();
            qd[i] = 2e-2 * x.cos();
        }
    }
    (0.01 * k, q, qd)
}

/// One line per value: model, case, t, quantity (q, qd, qdd or energy), index, value; every
/// number in the shortest text that reads back the same f64.
fn fixture() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = String::from("model,case,t,quantity,index,value\n");
    for name in MODELS {
        let path = root.join("examples/models").join(format!("{name}.yaml"));
        let model = DynamicModel::from_yaml(&std::fs::read_to_string(path).unwrap()).unwrap();
        for case in 0..3 {
            let (t, q, qd) = state(&model, case);
            let mut qdd = DVector::zeros(model.dof());
            model.acceleration(t, &q, &qd, &mut qdd);
            for (quantity, values) in [("q", &q), ("qd", &qd), ("qdd", &qdd)] {
                for (i, value) in values.iter().enumerate() {
                    writeln!(out, "{name},{case},{t},{quantity},{i},{value}").unwrap();
                }
            }
            let energy = model.energy(&q, &qd);
            writeln!(out, "{name},{case},{t},energy,0,{energy}").unwrap();
        }
    }
    out
}

#[test]
fn accelerations_and_energy_match_the_python_fixture() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(FIXTURE);
    let computed = fixture();
    if std::env::var_os("NBM_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &computed).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == computed,
        "{FIXTURE} is stale (or missing): rewrite it with \
         `NBM_BLESS=1 cargo test --test reference_values` and review the difference"
    );
}
