//! Loading a descriptor is bounded, linear and strict: the caps and ranges of `nbm_core::limits`,
//! tags, a byte order mark, numbers beyond an f64, and reading descriptor files.

use std::path::Path;

use nbm_core::file::{read_descriptor, ReadProblem};
use nbm_core::limits::{
    MAX_BRANCHES, MAX_DEGREES_OF_FREEDOM, MAX_DESCRIPTOR_BYTES, MAX_ELEMENTS_PER_ENTRY,
    MAX_NESTING_DEPTH, MAX_REPORTED_ERRORS, MAX_TABLE_POINTS,
};
use nbm_core::yaml::{load, ParamsState};

/// Every error of `load`, as `line:column: message`.
fn errors(src: &str) -> Vec<String> {
    load(src)
        .expect_err("the descriptor should not load")
        .iter()
        .map(ToString::to_string)
        .collect()
}

fn one_error(src: &str) -> String {
    let errors = errors(src);
    assert_eq!(errors.len(), 1, "{errors:#?}");
    errors.into_iter().next().unwrap()
}

/// A complete one-branch model, N = 4 (phi0, phi1, y1, z1); `{mass}` and friends are replaced.
const ONE_BRANCH: &str = "\
de: [[1, 1], [0, 1], [0, 1]]
params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.01 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.3, stiffness: 5.0e6, zeta: 0.05 }
    additional: { mass: 0.1, stiffness: 1.0e7 }
";

fn complete(src: &str) {
    match load(src).unwrap_or_else(|e| panic!("{e:#?}")).params {
        ParamsState::Complete(_) => {}
        other => panic!("{other:?}"),
    }
}

/// `n` branches of one station, one main and one additional mass each, with an override per
/// branch.
fn branches(n: usize) -> String {
    let row = |first: u8, rest: u8| {
        let entries: Vec<String> = std::iter::once(first.to_string())
            .chain(std::iter::repeat_n(rest.to_string(), n))
            .collect();
        format!("  - [{}]\n", entries.join(", "))
    };
    let mut src = format!("de:\n{}{}{}", row(1, 1), row(0, 1), row(0, 1));
    src.push_str(
        "params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, zeta: 0.01 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.3, stiffness: 5.0e6, zeta: 0.05 }
    additional: { mass: 0.1, stiffness: 1.0e7 }
  branches:
",
    );
    for j in 1..=n {
        src.push_str(&format!(
            "    {j}: {{ cam: {{ phase_deg: {} }} }}\n",
            j % 360
        ));
    }
    src
}

#[test]
fn the_example_loads_and_so_does_the_study_case() {
    complete(ONE_BRANCH);
    let study = include_str!("../../examples/models/camshaft16.yaml");
    assert_eq!(load(study).unwrap().layout.dof(), 65);
}

#[test]
fn a_huge_de_count_is_an_error_at_its_entry_before_anything_is_allocated() {
    assert_eq!(
        one_error("de: [[1, 1], [0, 1000000000], [0, 1]]"),
        format!(
            "1:18: DE[1][1] (S2, branch 1) is 1000000000: one DE entry counts at most \
             {MAX_ELEMENTS_PER_ENTRY} elements"
        )
    );
    // The largest entry allowed still loads.
    let dof = load(&format!(
        "de: [[1, 1], [0, {MAX_ELEMENTS_PER_ENTRY}], [0, 0]]"
    ))
    .unwrap()
    .layout
    .dof();
    assert_eq!(dof, 2 + MAX_ELEMENTS_PER_ENTRY);
}

#[test]
fn too_many_degrees_of_freedom_are_an_error_at_de() {
    // 400 branches of 1000 stations: each entry is allowed, their sum is not.
    let n = 400;
    let stations = vec![MAX_ELEMENTS_PER_ENTRY.to_string(); n].join(", ");
    let zeros = vec!["0"; n].join(", ");
    let src = format!("de:\n  - [1, {stations}]\n  - [0, {zeros}]\n  - [0, {zeros}]\n");
    assert_eq!(
        one_error(&src),
        format!(
            "1:1: DE gives the model 400001 degrees of freedom; a model may have at most \
             {MAX_DEGREES_OF_FREEDOM}"
        )
    );
}

#[test]
fn too_many_branches_are_an_error_and_ten_thousand_load() {
    let n = MAX_BRANCHES + 1;
    let ones = vec!["1"; n].join(",");
    let zeros = vec!["0"; n].join(",");
    let src = format!("de: [[1,{ones}], [0,{zeros}], [0,{zeros}]]");
    assert_eq!(
        one_error(&src),
        format!(
            "1:1: DE has {n} branch columns; a descriptor may have at most {MAX_BRANCHES} branches"
        )
    );
    let loaded = load(&branches(10_000)).unwrap();
    assert_eq!(loaded.layout.dof(), 1 + 3 * 10_000);
}

#[test]
fn deep_nesting_is_an_error_at_the_level_past_the_cap_and_costs_no_time() {
    let levels = 100_000;
    let flow = format!("de: {}{}", "[".repeat(levels), "]".repeat(levels));
    let start = std::time::Instant::now();
    let error = one_error(&flow);
    // `de:` is one level (the top mapping); the brackets start at column 5.
    let column = 5 + MAX_NESTING_DEPTH - 1;
    assert_eq!(
        error,
        format!(
            "1:{column}: lists and mappings nest more than {MAX_NESTING_DEPTH} levels deep here; \
             a descriptor needs at most 8"
        )
    );
    assert!(start.elapsed().as_secs() < 5, "{:?}", start.elapsed());

    let block = format!("de:\n{}1\n", "- ".repeat(levels));
    assert!(one_error(&block).contains("nest more than"));
    let mappings: String = (0..200)
        .map(|k| format!("{}k{k}:\n", " ".repeat(k)))
        .collect();
    assert!(one_error(&mappings).starts_with("33:33: lists and mappings nest"));
    // The deepest real descriptors nest 8 levels; one example nests them all.
    let src = ONE_BRANCH.to_string()
        + "  branches:\n    1:\n      main:\n        - { mass: 0.3, closing: { stiffness: 1, force: 2 } }\n";
    complete(&src);
}

#[test]
fn tags_are_errors_at_their_position() {
    let src = ONE_BRANCH.replace("inertia: 0.5", "inertia: !!binary 0.5");
    assert_eq!(
        one_error(&src),
        "3:21: the tag `!!binary`: tags are not part of the descriptor format; write the value \
         alone (a number, a name, a list or a mapping)"
    );
    for (tagged, at) in [
        (ONE_BRANCH.replace("mass: 0.3", "mass: !!float 0.3"), "7:19"),
        (ONE_BRANCH.replace("linear: {", "linear: !foo {"), "6:20"),
        (
            ONE_BRANCH.replace("de: [[1, 1]", "de: [!!seq [1, 1]"),
            "1:6",
        ),
        (ONE_BRANCH.replace("  motor:", "  !!str motor:"), "3:3"),
        (format!("--- !descriptor\n{ONE_BRANCH}"), "1:5"),
        (
            ONE_BRANCH.replace("mass: 0.1", "mass: &m !!float 0.1"),
            "8:28",
        ),
    ] {
        let error = one_error(&tagged);
        assert!(
            error.starts_with(&format!("{at}: the tag `!")),
            "{at}: {error}"
        );
    }
    // An exclamation mark inside a scalar, a quoted string or a comment is no tag.
    let src = ONE_BRANCH.replace("constant: 10 } }", "constant: 10 } } # not !!binary");
    complete(&src);
    let law = "de: [[1, 1], [0, 1], [0, 0]]\nparams: { branch: { contact: 'x !y' } }\n";
    assert!(one_error(law).contains("unknown contact law `x !y`"));
}

#[test]
fn a_leading_byte_order_mark_is_accepted_and_positions_stay_right() {
    complete(&format!("\u{feff}{ONE_BRANCH}"));
    let bad = format!("\u{feff}{}", ONE_BRANCH.replace("mass: 0.3", "mass: heavy"));
    let error = one_error(&bad);
    assert!(
        error.starts_with("7:19: params.branch.main.mass"),
        "{error}"
    );
}

#[test]
fn numbers_beyond_an_f64_and_float_counts_say_what_is_wrong() {
    let src = ONE_BRANCH.replace("mass: 0.3", "mass: 1e309");
    assert_eq!(
        one_error(&src),
        "7:19: 1e309 is beyond the range of a 64-bit float (about ±1.8e308); no parameter is \
         anywhere near it (docs/model.md, \"Limits\")"
    );
    let src = ONE_BRANCH.replace("[0, 1], [0, 1]]", "[0, 1e9], [0, 1]]");
    assert_eq!(
        one_error(&src),
        "1:18: de[1][1]: a count must be an integer like 2, not 1e9"
    );
    assert_eq!(
        one_error("de: [[1, 1.5]]"),
        "1:10: de[0][1]: a count must be an integer like 2, not 1.5"
    );
}

#[test]
fn values_out_of_range_are_errors_naming_their_path_value_and_range() {
    let cases = [
        (
            ONE_BRANCH.replace("mass: 0.3", "mass: 1e308"),
            "7:13: `branch.main.mass` is 1e308: a mass or inertia must lie from 1e-9 to \
             1e6 kg (kg m² for an inertia) (docs/model.md, \"Limits\")",
        ),
        (
            ONE_BRANCH.replace("inertia: 0.5", "inertia: 1e-300"),
            "3:12: `motor.inertia` is 1e-300: a mass or inertia must lie from 1e-9 to 1e6 \
             kg (kg m² for an inertia) (docs/model.md, \"Limits\")",
        ),
        (
            ONE_BRANCH.replace("stiffness: 5.0e4", "stiffness: 1e15"),
            "5:31: `branch.shaft.stiffness` is 1e15: a stiffness must lie from 1e-6 to 1e12 N/m \
             (N m/rad for a shaft) (or 0 for none) (docs/model.md, \"Limits\")",
        ),
        (
            ONE_BRANCH.replace("zeta: 0.05", "zeta: -0.5"),
            "7:42: `branch.main.zeta` is -0.5: a damping factor ζ must lie from 1e-9 to 100 \
             (a ratio) (or 0 for none) (docs/model.md, \"Limits\")",
        ),
    ];
    for (src, expected) in cases {
        assert_eq!(one_error(&src), expected);
    }
    // Each list entry by its index in the list, under its own key.
    let src = ONE_BRANCH.replace(
        "cam: { linear: { ratio: 0.01 } }",
        "cam: { table: [0, 0.01, 2e3] }",
    );
    let error = one_error(&src);
    assert!(
        error.starts_with("6:29: `branch.cam.table.2` is 2000: a position"),
        "{error}"
    );
    let table = vec!["0"; MAX_TABLE_POINTS + 1].join(",");
    let src = ONE_BRANCH.replace(
        "cam: { linear: { ratio: 0.01 } }",
        &format!("cam: {{ table: [{table}] }}"),
    );
    let error = one_error(&src);
    let expected = format!(
        "`branch.cam.table` has {} table points: at most",
        MAX_TABLE_POINTS + 1
    );
    assert!(error.contains(&expected), "{error}");
}

#[test]
fn derived_quantities_are_checked_and_name_the_coordinate() {
    // Both in range, but √(c/m) = 3e10 rad/s.
    let src = ONE_BRANCH.replace("mass: 0.3, stiffness: 5.0e6", "mass: 1e-9, stiffness: 1e12");
    assert_eq!(
        one_error(&src),
        "7:25: y1 (branch 1, main mass 1): its natural frequency √(stiffness / mass) is \
         3.16e10 rad/s (stiffness 1e12, mass or inertia 1e-9); it must be at most \
         1e7 rad/s (docs/model.md, \"Limits\")"
    );
    let closing = ONE_BRANCH.replace(
        "mass: 0.3, stiffness: 5.0e6, zeta: 0.05 }",
        "mass: 1e-3, stiffness: 5.0e6, zeta: 0.05, closing: { stiffness: 1e12 } }",
    );
    assert!(one_error(&closing)
        .contains("y1 (branch 1, main mass 1): its natural frequency √(closing.stiffness"));
    let shaft = ONE_BRANCH.replace("stiffness: 5.0e4", "stiffness: 1e12");
    assert!(one_error(&shaft).starts_with("5:31: phi1 (branch 1, station 1): its natural"));

    let bending = "\
de: [[1, 1], [0, 1], [0, 0], [0, 1]]
params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4 }
    cam: { linear: { ratio: 0.01 } }
    main: { mass: 0.3, stiffness: 5.0e6 }
  bending:
    stations: { at: [0.5], mass: 1e-9 }
    beam: { length: 1e-6, EI: 1e15, supports: [{ at: 0, kind: clamped }] }
";
    let error = one_error(bending);
    assert!(
        error.starts_with("10:27: w1 (bending station 1): its influence"),
        "{error}"
    );
    complete(
        &bending
            .replace("1e-9 }", "1.0 }")
            .replace("length: 1e-6, EI: 1e15", "length: 1, EI: 8350"),
    );
}

#[test]
fn only_the_first_errors_are_located_and_the_rest_counted() {
    let n = 1_000;
    let src = branches(n).replace(
        "    main: { mass: 0.3, stiffness: 5.0e6, zeta: 0.05 }\n",
        "",
    );
    let ParamsState::Incomplete(missing) = load(&src).unwrap().params else {
        panic!("incomplete");
    };
    // Two values per main mass are missing: the first are reported, the rest counted.
    assert_eq!(missing.len(), MAX_REPORTED_ERRORS + 1);
    assert_eq!(
        missing[MAX_REPORTED_ERRORS].message,
        format!(
            "{} more error(s) not shown: at most {MAX_REPORTED_ERRORS} are reported",
            2 * n - MAX_REPORTED_ERRORS
        )
    );
    let negative = format!(
        "de: [[1{}], [0{}], [0{}]]",
        ",-1".repeat(n),
        ",1".repeat(n),
        ",0".repeat(n)
    );
    let errors = errors(&negative);
    assert_eq!(errors.len(), MAX_REPORTED_ERRORS + 1);
    assert!(
        errors[MAX_REPORTED_ERRORS].contains("more error(s) not shown"),
        "{}",
        errors[MAX_REPORTED_ERRORS]
    );
}

#[test]
fn a_descriptor_larger_than_the_cap_is_refused_in_memory_too() {
    let src = format!("{ONE_BRANCH}#{}\n", " ".repeat(MAX_DESCRIPTOR_BYTES));
    assert!(one_error(&src).contains(&format!("it may have at most {MAX_DESCRIPTOR_BYTES}")));
}

#[test]
fn descriptor_files_are_regular_bounded_utf8_files() {
    let dir = std::env::temp_dir().join(format!("nbm-core-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("model.yaml");
    std::fs::write(&good, ONE_BRANCH).unwrap();
    assert_eq!(read_descriptor(&good).unwrap(), ONE_BRANCH);

    let problem = |path: &Path| read_descriptor(path).unwrap_err();
    let error = problem(&dir);
    assert!(matches!(
        error.problem,
        ReadProblem::NotAFile("a directory")
    ));
    assert_eq!(
        error.to_string(),
        format!(
            "cannot read {}: it is a directory, not a regular file (a descriptor is a YAML file)",
            dir.display()
        )
    );
    for device in ["/dev/zero", "/dev/urandom"] {
        if Path::new(device).exists() {
            let error = problem(Path::new(device));
            assert!(matches!(
                error.problem,
                ReadProblem::NotAFile("a character device")
            ));
            assert!(error
                .to_string()
                .starts_with(&format!("cannot read {device}: it is")));
        }
    }
    let huge = dir.join("huge.yaml");
    let file = std::fs::File::create(&huge).unwrap();
    file.set_len(MAX_DESCRIPTOR_BYTES as u64 + 1).unwrap();
    assert!(matches!(
        problem(&huge).problem,
        ReadProblem::TooLarge { .. }
    ));
    let binary = dir.join("binary.yaml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00]).unwrap();
    assert!(matches!(problem(&binary).problem, ReadProblem::NotUtf8));
    assert!(matches!(
        problem(&dir.join("absent.yaml")).problem,
        ReadProblem::Io(_)
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
