//! The commands run the model compiled by the JIT, and `--no-jit` the interpreter: the same
//! states, modes and sweeps to rounding; a compilation that fails falls back with a one-line
//! notice and the interpreter's results.

mod common;

use std::path::Path;

use common::{nbm, scratch, stderr, stdout, CAMSHAFT16, VALVE_BOUNCE};

/// The columns of a CSV file: header, then one vector of numbers per column.
fn columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("the CSV was written");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for line in lines {
        for (column, cell) in columns.iter_mut().zip(line.split(',')) {
            column.push(cell.parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    (header, columns)
}

/// The largest difference between two CSV files, per column relative to the range the column
/// sweeps in the first (columns that do not move are compared absolutely).
fn largest_difference(a: &Path, b: &Path) -> f64 {
    let ((head_a, a), (head_b, b)) = (columns(a), columns(b));
    assert_eq!(head_a, head_b);
    let mut worst = 0.0_f64;
    for ((name, x), y) in head_a.iter().zip(&a).zip(&b) {
        assert_eq!(x.len(), y.len(), "{name}: {} rows vs {}", x.len(), y.len());
        let (lo, hi) = x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let range = if hi > lo { hi - lo } else { 1.0 };
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / range);
        }
    }
    worst
}

fn simulate(model: &str, rpm: &str, revs: &str, step: &str, out: &Path, extra: &[&str]) {
    let out = out.to_str().expect("a UTF-8 path");
    let mut args = vec![
        "simulate", model, "--rpm", rpm, "--revs", revs, "--method", "rk4", "--step", step,
        "--out", out,
    ];
    args.extend(extra);
    let run = nbm(&args);
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn a_run_gives_the_same_states_with_and_without_the_jit() {
    let folder = scratch("same-states");
    for (name, model, rpm, revs) in [
        ("camshaft16", CAMSHAFT16, "600", "0.25"),
        // Unilateral contacts and seats: the follower flies and lands, the valve bounces.
        ("valve_bounce", VALVE_BOUNCE, "2700", "1"),
    ] {
        let (jit, interpreted) = (folder.join(name), folder.join(format!("{name}-no-jit")));
        simulate(model, rpm, revs, "2e-5", &jit, &[]);
        simulate(model, rpm, revs, "2e-5", &interpreted, &["--no-jit"]);
        for file in ["states.csv", "perturbations.csv"] {
            let difference = largest_difference(&jit.join(file), &interpreted.join(file));
            assert!(
                difference <= 1e-11,
                "{name} {file}: {difference:e} of the range"
            );
        }
    }
}

#[test]
fn a_failed_compilation_falls_back_to_the_interpreter_with_a_notice() {
    let folder = scratch("fallback");
    let (failed, interpreted) = (folder.join("failed"), folder.join("no-jit"));
    let out = failed.to_str().unwrap();
    let run = common::command(&[
        "simulate", CAMSHAFT16, "--rpm", "600", "--revs", "0.1", "--method", "rk4", "--step",
        "2e-5", "--out", out,
    ])
    .env("NBM_JIT_INJECT_FAILURE", "1")
    .output()
    .unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
    let messages = stderr(&run);
    let notes: Vec<&str> = messages
        .lines()
        .filter(|line| line.contains("JIT"))
        .collect();
    assert_eq!(
        notes,
        [
            "nbm: note: the JIT could not compile the model: a failure injected by a test; \
             running the interpreter (the same results, slower)"
        ]
    );
    simulate(
        CAMSHAFT16,
        "600",
        "0.1",
        "2e-5",
        &interpreted,
        &["--no-jit"],
    );
    // Both ran the interpreter: the very same numbers.
    let (a, b) = (failed.join("states.csv"), interpreted.join("states.csv"));
    assert_eq!(largest_difference(&a, &b), 0.0);
}

#[test]
fn modes_and_sweeps_agree_with_and_without_the_jit() {
    let csv = |extra: &[&str]| {
        let mut args = vec!["modes", CAMSHAFT16, "--rpm", "600", "--csv"];
        args.extend(extra);
        let run = nbm(&args);
        assert!(run.status.success(), "{}", stderr(&run));
        stdout(&run)
    };
    let (jit, interpreted) = (csv(&[]), csv(&["--no-jit"]));
    let numbers = |text: &str| -> Vec<f64> {
        text.lines()
            .skip(1)
            .flat_map(|line| line.split(',').map(|x| x.parse::<f64>().unwrap()))
            .collect()
    };
    let (a, b) = (numbers(&jit), numbers(&interpreted));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 40, "{jit}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-3), "{x} vs {y}");
    }

    let folder = scratch("sweep");
    let sweep = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "sweep",
            VALVE_BOUNCE,
            "--rpm",
            "2000:2800:400",
            "--revs",
            "1",
            "--threads",
            "2",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let run = nbm(&args);
        assert!(run.status.success(), "{}", stderr(&run));
    };
    let (jit, interpreted) = (folder.join("jit"), folder.join("no-jit"));
    sweep(&jit, &[]);
    sweep(&interpreted, &["--no-jit"]);
    let difference = largest_difference(&jit.join("sweep.csv"), &interpreted.join("sweep.csv"));
    assert!(difference <= 1e-9, "sweep.csv: {difference:e} of the range");
}
