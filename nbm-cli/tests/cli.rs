//! `nbm simulate` end to end, on the example models: files, columns, summary and exit status.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CAMSHAFT16: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/models/camshaft16.yaml"
);
const WEAK_SPRING: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/models/weak_spring.yaml"
);

fn nbm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nbm"))
        .args(args)
        .output()
        .expect("the nbm binary runs")
}

/// A fresh folder for one test's output.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nbm-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("the CSV exists");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|line| {
            line.split(',')
                .map(|x| x.parse().unwrap_or_else(|_| panic!("not a number: {x}")))
                .collect()
        })
        .collect();
    (header, rows)
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn simulate_writes_one_row_per_sample_with_the_documented_columns() {
    let out = scratch("columns");
    let output = nbm(&[
        "simulate",
        CAMSHAFT16,
        "--rpm",
        "600",
        "--revs",
        "0.1",
        "--samples-per-rev",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let (header, rows) = read_csv(&out.join("states.csv"));
    let mut names = vec!["phi0".to_string()];
    names.extend((1..=16).map(|j| format!("phi{j}")));
    names.extend((1..=16).map(|j| format!("y{j}")));
    names.extend((1..=16).map(|j| format!("z{j}")));
    names.extend((1..=16).map(|j| format!("w{j}")));
    let mut expected = vec!["angle_deg".to_string(), "t".to_string()];
    expected.extend(names.iter().cloned());
    expected.extend(names.iter().map(|n| format!("{n}_dot")));
    expected.extend((1..=16).map(|j| format!("F{j}")));
    assert_eq!(header, expected);
    // 0.1 revolution at 100 samples a revolution: angles 0, 3.6, …, 32.4 degrees.
    assert_eq!(rows.len(), 10);
    let speed = 600.0 * std::f64::consts::TAU / 60.0;
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), expected.len());
        assert!((row[0] - 3.6 * k as f64).abs() < 1e-9, "angle {}", row[0]);
        // φ0 is the sampled angle, reached at about the nominal speed.
        assert!((row[2].to_degrees() - row[0]).abs() < 1e-6);
        assert!((row[1] - row[2] / speed).abs() < 1e-2 * row[1].max(1e-9));
    }
    // The start is the rigid rotation: every station at angle 0 and speed Ω, the rest at rest.
    assert_eq!(rows[0][1], 0.0);
    assert!(rows[0][2..2 + 65].iter().all(|&x| x == 0.0));
    assert!(rows[0][2 + 65..2 + 65 + 17].iter().all(|&x| x == speed));
    // The start has no deflection, so no contact force; the followers then settle on their
    // cams under the 280 N preload.
    assert!(rows[0][2 + 130..].iter().all(|&f| f == 0.0));
    let last = &rows[9][2 + 130..];
    assert!(last.iter().all(|&f| f > 100.0), "{last:?}");
    let text = stdout(&output);
    assert!(text.contains("every follower stays on its cam"), "{text}");
    assert!(text.contains("min contact force"), "{text}");
    assert!(text.contains("fluctuation"), "{text}");
    let (perturbation_header, perturbation_rows) = read_csv(&out.join("perturbations.csv"));
    assert_eq!(perturbation_rows.len(), 10);
    assert!(perturbation_header.contains(&"d_phi3".to_string()));
    assert!(perturbation_header.contains(&"n_z16".to_string()));
}

#[test]
fn simulate_reports_where_the_follower_leaves_its_cam() {
    let out = scratch("separation");
    for method in [
        &["--method", "dopri5"][..],
        &["--method", "gen-alpha", "--step", "2e-6"],
        &["--method", "rk4", "--step", "2e-6"],
    ] {
        let mut args = vec![
            "simulate",
            WEAK_SPRING,
            "--rpm",
            "1000",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(method);
        let output = nbm(&args);
        assert!(output.status.success(), "{method:?}: {}", stderr(&output));
        let text = stdout(&output);
        assert!(
            text.contains("followers leave their cams: branch 1 at"),
            "{method:?}: {text}"
        );
        assert!(text.contains("the follower LEAVES the cam at"), "{text}");
        let (header, rows) = read_csv(&out.join("states.csv"));
        assert_eq!(rows.len(), 360);
        let f1 = header.iter().position(|h| h == "F1").expect("an F1 column");
        assert!(rows.iter().any(|row| row[f1] < 0.0));
    }
}

#[test]
fn a_steady_run_ends_on_whole_revolutions() {
    let out = scratch("steady");
    let output = nbm(&[
        "simulate",
        WEAK_SPRING,
        "--rpm",
        "300",
        "--steady",
        "--samples-per-rev",
        "36",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("steady after"), "{text}");
    let (_, rows) = read_csv(&out.join("states.csv"));
    assert!(rows.len() >= 72 && rows.len() % 36 == 0, "{}", rows.len());
}

#[test]
fn bad_arguments_and_models_are_one_line_errors_with_status_2() {
    let out = scratch("bad");
    let dir = out.to_str().unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let broken = out.join("broken.yaml");
    std::fs::write(&broken, "de:\n  - [1, 1]\n  - [0, 1]\n  - [0, -1]\n").unwrap();
    let broken = broken.to_str().unwrap();
    // Each command line is split at spaces, then {model}, {broken} and {dir} are filled in.
    let cases = [
        ("", "no command"),
        ("frobnicate", "unknown command"),
        ("simulate {model} --out {dir}", "--rpm"),
        ("simulate {model} --rpm 600", "--out"),
        ("simulate --rpm 600 --out {dir}", "MODEL.yaml"),
        (
            "simulate {model} {model} --rpm 600 --out {dir}",
            "unexpected",
        ),
        ("simulate {model} --rpm -600 --out {dir}", "positive"),
        ("simulate {model} --rpm fast --out {dir}", "number"),
        ("simulate {model} --rpm", "needs a value"),
        ("simulate {model} --rpm 600 --rpm 700 --out {dir}", "twice"),
        (
            "simulate {model} --rpm 600 --revs 2 --steady --out {dir}",
            "exclude",
        ),
        (
            "simulate {model} --rpm 600 --method euler --out {dir}",
            "unknown method",
        ),
        (
            "simulate {model} --rpm 600 --method rk4 --out {dir}",
            "--step",
        ),
        (
            "simulate {model} --rpm 600 --samples-per-rev 0 --out {dir}",
            "samples",
        ),
        (
            "simulate {model} --rpm 600 --rho-inf 0.5 --out {dir}",
            "gen-alpha",
        ),
        (
            "simulate {model} --rpm 600 --method gen-alpha --rho-inf 2 --out {dir}",
            "rho-inf",
        ),
        (
            "simulate {model} --rpm 600 --verbose --out {dir}",
            "unknown option",
        ),
        (
            "simulate no/such/model.yaml --rpm 600 --out {dir}",
            "cannot read",
        ),
        ("simulate {broken} --rpm 600 --out {dir}", "broken.yaml:4:"),
    ];
    for (line, expected) in cases {
        let args: Vec<&str> = line
            .split_whitespace()
            .map(|word| match word {
                "{model}" => CAMSHAFT16,
                "{broken}" => broken,
                "{dir}" => dir,
                other => other,
            })
            .collect();
        let output = nbm(&args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{line}: {message}");
        assert_eq!(message.lines().count(), 1, "{line}: {message}");
        assert!(
            message.starts_with("nbm: ") && message.contains(expected),
            "{line}: {message}"
        );
    }
}

#[test]
fn a_diverging_run_exits_with_1_after_writing_what_it_computed() {
    let out = scratch("diverging");
    // RK4 at 1 ms is beyond the stability limit of the 16-BM's stiffest modes.
    let output = nbm(&[
        "simulate",
        CAMSHAFT16,
        "--rpm",
        "600",
        "--method",
        "rk4",
        "--step",
        "1e-3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(
        message.contains("diverged") && message.contains("t = "),
        "{message}"
    );
    let (_, rows) = read_csv(&out.join("states.csv"));
    assert!(!rows.is_empty() && rows.len() < 360, "{}", rows.len());
}

#[test]
fn help_lists_the_simulate_command() {
    let output = nbm(&["help"]);
    assert!(output.status.success());
    assert!(stdout(&output).contains("simulate MODEL.yaml --rpm R"));
}
