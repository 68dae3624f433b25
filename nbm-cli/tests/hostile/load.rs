//! Descriptors that are too big, too deep, too many or out of range: each is refused within the
//! wall limit with exit 2 and one line naming the reason, and the valid ones run.

use crate::harness::*;

/// A complete one-branch model with room for mistakes.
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

/// `n` branches of a station, a main and an additional mass each, with an override per branch.
fn branches(n: usize) -> String {
    let row = |first: &str, rest: &str| format!("  - [{first}{}]\n", format!(", {rest}").repeat(n));
    let mut src = format!("de:\n{}{}{}", row("1", "1"), row("0", "1"), row("0", "1"));
    src.push_str(&ONE_BRANCH[ONE_BRANCH.find("params:").unwrap()..]);
    src.push_str("  branches:\n");
    for j in 1..=n {
        src.push_str(&format!(
            "    {j}: {{ cam: {{ phase_deg: {} }} }}\n",
            j % 360
        ));
    }
    src
}

fn equations(name: &str, text: impl AsRef<[u8]>) -> Run {
    nbm(&["equations", &descriptor(name, text)])
}

#[test]
fn a_valid_model_runs() {
    let run = nbm(&["modes", &descriptor("valid", ONE_BRANCH)]);
    assert_eq!(run.code, Some(0), "{run:?}");
}

#[test]
fn every_example_model_is_within_the_limits() {
    for name in [
        "camshaft16",
        "valve_train",
        "valve_bounce",
        "bouncing_follower",
        "weak_spring",
    ] {
        let run = nbm(&["modes", &example(name)]);
        assert_eq!(run.code, Some(0), "{name}: {}", run.stderr);
    }
}

#[test]
fn a_huge_de_count_is_refused_before_it_is_allocated() {
    equations("huge-count", "de: [[1, 1], [0, 1000000000], [0, 1]]")
        .rejected("1:18: DE[1][1] (S2, branch 1) is 1000000000: one DE entry counts at most");
}

#[test]
fn nesting_a_hundred_thousand_levels_deep_is_refused_at_once() {
    let levels = 100_000;
    let run = equations(
        "deep",
        format!("de: {}{}", "[".repeat(levels), "]".repeat(levels)),
    );
    run.rejected("1:36: lists and mappings nest more than 32 levels deep");
}

#[test]
fn ten_thousand_branches_load_and_more_than_the_cap_are_refused() {
    let run = equations("ten-thousand", branches(10_000));
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("phi10000"));
    let run = equations(
        "too-many",
        format!("de: [[1{0}], [0{0}], [0{0}]]", ",1".repeat(100_000)),
    );
    run.rejected("DE has 100000 branch columns; a descriptor may have at most 50000 branches");
}

#[test]
fn a_fifty_megabyte_file_is_refused_without_being_read() {
    let path = descriptor("fifty-mb", ONE_BRANCH);
    std::fs::OpenOptions::new()
        .write(true)
        .open(&path)
        .and_then(|file| file.set_len(50 << 20))
        .expect("the file grows");
    let run = nbm(&["equations", &path]);
    run.rejected(&format!(
        "cannot read {path}: it has 52428800 bytes or more"
    ));
}

#[test]
fn devices_and_directories_are_refused_by_name() {
    for device in ["/dev/zero", "/dev/urandom"] {
        nbm(&["modes", device]).rejected(&format!(
            "cannot read {device}: it is a character device, not a regular file"
        ));
    }
    let dir = scratch("directory");
    let dir = dir.to_str().expect("a UTF-8 path");
    nbm(&["equations", dir]).rejected(&format!(
        "cannot read {dir}: it is a directory, not a regular file"
    ));
}

#[test]
fn tags_are_refused_at_their_position() {
    let tagged = ONE_BRANCH.replace("inertia: 0.5", "inertia: !!binary 0.5");
    equations("tag", tagged)
        .rejected("3:21: the tag `!!binary`: tags are not part of the descriptor format");
    let local = ONE_BRANCH.replace("mass: 0.3", "mass: !foo 0.3");
    equations("local-tag", local).rejected("7:19: the tag `!foo`");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let run = equations("bom", format!("\u{feff}{ONE_BRANCH}"));
    assert_eq!(run.code, Some(0), "{}", run.stderr);
}

#[test]
fn numbers_beyond_an_f64_and_float_counts_are_refused_for_what_they_are() {
    let overflow = ONE_BRANCH.replace("mass: 0.3", "mass: 1e309");
    equations("overflow", overflow).rejected("7:19: 1e309 is beyond the range of a 64-bit float");
    let count = ONE_BRANCH.replace("[0, 1], [0, 1]]", "[0, 1e9], [0, 1]]");
    equations("float-count", count)
        .rejected("1:18: de[1][1]: a count must be an integer like 2, not 1e9");
}

/// `nbm simulate` of the descriptor `text` for a revolution at 600 rpm, into a scratch folder.
fn simulate(name: &str, text: String) -> Run {
    let model = descriptor(name, text);
    // Beside the descriptor: a fresh scratch folder would remove it.
    let out = std::path::Path::new(&model).with_file_name("out");
    nbm(&[
        "simulate",
        &model,
        "--rpm",
        "600",
        "--revs",
        "1",
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn masses_out_of_range_are_refused_by_their_path() {
    let heavy = ONE_BRANCH.replace("mass: 0.3", "mass: 1e308");
    simulate("heavy", heavy)
        .rejected("7:13: `branch.main.mass` is 1e308: a mass or inertia must lie from 1e-9 to 1e6");
    let light = ONE_BRANCH.replace("mass: 0.3", "mass: 1e-300");
    nbm(&["modes", &descriptor("light", light)])
        .rejected("`branch.main.mass` is 1e-300: a mass or inertia must lie from 1e-9");
}

#[test]
fn a_shaft_stiffness_of_1e15_is_refused() {
    let stiff = ONE_BRANCH.replace("stiffness: 5.0e4", "stiffness: 1e15");
    simulate("stiff", stiff)
        .rejected("5:31: `branch.shaft.stiffness` is 1e15: a stiffness must lie from 1e-6 to 1e12");
}
