//! Random hostile descriptors: huge counts, tiny and huge numbers, deep nesting. Every case is a
//! clean `Err` (or, where the input is valid, a model), never a panic.

use nbm_core::limits::{self, MAX_ELEMENTS_PER_ENTRY, MAX_NESTING_DEPTH};
use nbm_core::yaml::{load, ParamsState};
use proptest::prelude::*;

const PARAMS: &str = "
params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: MASS, stiffness: STIFFNESS }
";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn huge_counts_are_errors(count in (MAX_ELEMENTS_PER_ENTRY as i64 + 1)..=i64::MAX, row in 0..3usize) {
        let mut de = [[1, 1], [0, 1], [0, 0]];
        de[row][1] = count;
        let src = format!("de: {de:?}");
        let errors = load(&src).expect_err("a count past the cap is refused");
        prop_assert!(errors.iter().any(|e| e.message.contains("counts at most")), "{errors:?}");
    }

    #[test]
    fn tiny_and_huge_numbers_are_errors_or_values_in_range(
        mantissa in 1.0..10.0f64,
        exponent in -400..400i32,
        negative: bool,
        stiffness_exponent in -400..400i32,
    ) {
        let value = format!("{}{mantissa}e{exponent}", if negative { "-" } else { "" });
        let stiffness = format!("{mantissa}e{stiffness_exponent}");
        let src = format!("de: [[1, 1], [0, 1], [0, 0]]{PARAMS}")
            .replace("MASS", &value)
            .replace("STIFFNESS", &stiffness);
        let mass: f64 = value.parse().unwrap();
        let k: f64 = stiffness.parse().unwrap();
        match load(&src) {
            Ok(loaded) => {
                prop_assert!(limits::MASS.contains(mass) && limits::STIFFNESS.contains(k));
                prop_assert!((k / mass).sqrt() <= limits::MAX_NATURAL_FREQUENCY);
                let complete = matches!(loaded.params, ParamsState::Complete(_));
                prop_assert!(complete);
            }
            Err(errors) => {
                prop_assert!(!errors.is_empty());
                prop_assert!(errors.iter().all(|e| e.line > 0 && e.column > 0), "{errors:?}");
            }
        }
    }

    #[test]
    fn deep_nesting_is_an_error(opens in proptest::collection::vec(0..3u8, MAX_NESTING_DEPTH..5_000)) {
        // A random mix of flow lists, flow mappings and block lists, one line per block level.
        let mut src = String::from("de:\n");
        let mut closes = String::new();
        let mut indent = 0;
        for open in &opens {
            match open {
                0 => { src.push('['); closes.insert(0, ']'); }
                1 => { src.push_str("{a: "); closes.insert(0, '}'); }
                _ if closes.is_empty() => { src.push_str(&format!("{}- ", " ".repeat(indent))); indent += 2; }
                _ => { src.push('['); closes.insert(0, ']'); }
            }
        }
        src.push('1');
        src.push_str(&closes);
        let errors = load(&src).expect_err("nesting past the cap is refused");
        prop_assert!(errors.iter().any(|e| e.message.contains("nest more than")), "{errors:?}");
    }

    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,200}") {
        let _ = load(&src);
    }
}
