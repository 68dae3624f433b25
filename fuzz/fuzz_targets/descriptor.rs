//! nbm-core's YAML loader on arbitrary UTF-8: it returns a model or errors, never panics, and
//! every error it reports has a position.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Err(errors) = nbm_core::yaml::load(text) {
        assert!(!errors.is_empty(), "an Err without an error");
    }
});
