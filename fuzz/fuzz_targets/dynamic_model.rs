//! A model built at run time from arbitrary UTF-8 (`DynamicModel::from_yaml`): a model whose
//! dimension is its coordinates' count, or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nbm_runtime::DynamicModel;

fuzz_target!(|text: &str| {
    if let Ok(model) = DynamicModel::from_yaml(text) {
        assert_eq!(model.dof(), model.coordinates().len());
    }
});
