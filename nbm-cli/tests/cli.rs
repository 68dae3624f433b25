//! The `nbm` commands end to end, on the example models and small models written by the tests:
//! files, columns, printed results against closed forms and the CSVs, and exit statuses.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{nbm, scratch, stderr, stdout, CAMSHAFT16, WEAK_SPRING};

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
    let unit = |n: &String| if n.starts_with("phi") { "rad" } else { "m" };
    let mut expected: Vec<String> = ["rev", "angle_deg", "t_s"].map(String::from).to_vec();
    expected.extend(names.iter().map(|n| format!("{n}_{}", unit(n))));
    expected.extend(names.iter().map(|n| format!("{n}_dot_{}_s", unit(n))));
    expected.extend(names.iter().map(|n| format!("{n}_ddot_{}_s2", unit(n))));
    expected.extend((1..=16).map(|j| format!("F{j}_N")));
    for j in 1..=16 {
        expected.extend([
            format!("lift{j}_m"),
            format!("lift{j}_dot_m_s"),
            format!("lift{j}_ddot_m_s2"),
        ]);
    }
    assert_eq!(header, expected);
    // 0.1 revolution at 100 samples a revolution: angles 0, 3.6, …, 32.4 degrees.
    assert_eq!(rows.len(), 10);
    let speed = 600.0 * std::f64::consts::TAU / 60.0;
    let (q, qd, forces) = (3, 3 + 65, 3 + 3 * 65);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), expected.len());
        assert_eq!(row[0], 0.0, "every sample lies in revolution 0");
        assert!((row[1] - 3.6 * k as f64).abs() < 1e-9, "angle {}", row[1]);
        // φ0 is the sampled angle, reached at about the nominal speed.
        assert!((row[q].to_degrees() - row[1]).abs() < 1e-6);
        assert!((row[2] - row[q] / speed).abs() < 1e-2 * row[2].max(1e-9));
    }
    // The start is the rigid rotation: every station at angle 0 and speed Ω, the rest at rest.
    assert_eq!(rows[0][2], 0.0);
    assert!(rows[0][q..q + 65].iter().all(|&x| x == 0.0));
    assert!(rows[0][qd..qd + 17].iter().all(|&x| x == speed));
    // The start has no deflection, so no contact force; the followers then settle on their
    // cams under the 280 N preload.
    assert!(rows[0][forces..forces + 16].iter().all(|&f| f == 0.0));
    let last = &rows[9][forces..forces + 16];
    assert!(last.iter().all(|&f| f > 100.0), "{last:?}");
    let text = stdout(&output);
    assert!(text.contains("every follower stays on its cam"), "{text}");
    assert!(text.contains("min contact force"), "{text}");
    assert!(text.contains("fluctuation"), "{text}");
    let (perturbation_header, perturbation_rows) = read_csv(&out.join("perturbations.csv"));
    assert_eq!(perturbation_rows.len(), 10);
    assert_eq!(
        perturbation_header[..5],
        ["rev", "angle_deg", "t_s", "phi0_dot_rad_s", "d_phi1_rad"]
    );
    assert!(perturbation_header.contains(&"d_y3_dot_m_s".to_string()));
    assert!(perturbation_header.contains(&"z16_of_lift".to_string()));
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
        let f1 = header
            .iter()
            .position(|h| h == "F1_N")
            .expect("an F1_N column");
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
    assert!(
        text.lines().any(|line| line.starts_with("steady after")),
        "{text}"
    );
    // By default only the steady revolution, the last one, is written: 36 samples of one
    // revolution, at least the third (the first two cannot be compared with one before).
    let (header, rows) = read_csv(&out.join("states.csv"));
    assert_eq!(header[..3], ["rev", "angle_deg", "t_s"]);
    assert_eq!(rows.len(), 36);
    let revolution = rows[0][0];
    assert!(revolution >= 2.0 && rows.iter().all(|row| row[0] == revolution));
    let angles: Vec<f64> = rows.iter().map(|row| row[1]).collect();
    assert_eq!(angles, (0..36).map(|k| 10.0 * k as f64).collect::<Vec<_>>());
    assert!(
        text.contains(&format!("wrote 36 samples (revolution {revolution})")),
        "{text}"
    );
}

#[test]
fn bad_arguments_and_models_are_one_line_errors_with_status_2() {
    let out = scratch("bad");
    let dir = out.to_str().unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let broken = out.join("broken.yaml");
    std::fs::write(&broken, "de:\n  - [1, 1]\n  - [0, 1]\n  - [0, -1]\n").unwrap();
    let broken = broken.to_str().unwrap();
    // A structure without parameters: enough for the equations, not for a run.
    let structure = out.join("structure.yaml");
    std::fs::write(&structure, "de: [[1, 1], [0, 1], [0, 0]]\n").unwrap();
    let structure = structure.to_str().unwrap();
    // Each command line is split at spaces, then {model}, {broken}, {structure} and {dir} are
    // filled in.
    let cases = [
        ("", "no command"),
        ("frobnicate", "unrecognized subcommand 'frobnicate'"),
        ("simulate {model} --out {dir}", "--rpm"),
        ("simulate {model} --rpm 600", "--out"),
        ("simulate --rpm 600 --out {dir}", "MODEL.yaml"),
        (
            "simulate {model} {model} --rpm 600 --out {dir}",
            "unexpected",
        ),
        ("simulate {model} --rpm -600 --out {dir}", "positive"),
        ("simulate {model} --rpm fast --out {dir}", "number"),
        (
            "simulate {model} --rpm",
            "a value is required for '--rpm <R>'",
        ),
        (
            "simulate {model} --rpm 600 --rpm 700 --out {dir}",
            "'--rpm <R>' cannot be used multiple times",
        ),
        (
            "simulate {model} --rpm 600 --revs 2 --steady --out {dir}",
            "'--revs <K>' cannot be used with '--steady'",
        ),
        (
            "simulate {model} --rpm 600 --method euler --out {dir}",
            "invalid value 'euler' for '--method <METHOD>'",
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
            "unexpected argument '--verbose'",
        ),
        (
            "simulate no/such/model.yaml --rpm 600 --out {dir}",
            "cannot read",
        ),
        ("simulate {broken} --rpm 600 --out {dir}", "broken.yaml:4:"),
        ("simulate {structure} --rpm 600 --out {dir}", "params"),
        (
            "simulate {model} --rpm 600 --plot=yes --out {dir}",
            "unexpected value 'yes' for '--plot'",
        ),
        ("equations", "MODEL.yaml"),
        (
            "equations {model} --format pdf",
            "invalid value 'pdf' for '--format <FORMAT>'",
        ),
        ("equations {broken}", "broken.yaml:4:"),
        ("equations {model} --rpm 600", "unexpected argument '--rpm'"),
        ("modes {model} --rpm -5", "non-negative"),
        ("modes {model} --angle-deg east", "number"),
        ("modes {model} --csv --csv", "cannot be used multiple times"),
        ("modes {model} --lowest 0", "must be at least 1"),
        ("modes {model} --lowest many", "whole number"),
        (
            "modes {model} --lowest 66",
            "--lowest 66: the model has only 65 coordinates",
        ),
        ("modes {structure}", "params"),
        ("modes {broken} --csv", "broken.yaml:4:"),
        ("stability {model}", "--rpm"),
        ("stability {model} --rpm 0", "positive"),
        ("stability {model} --rpm 300 --steady-tol 2", "below 1"),
        ("stability {model} --rpm 300 --max-revs 1", "at least 2"),
        ("sweep {model} --rpm 100:200 --out {dir}", "FROM:TO:STEP"),
        ("sweep {model} --rpm 100:x:10 --out {dir}", "number"),
        (
            "sweep {model} --rpm 100:200:0 --out {dir}",
            "STEP must be positive",
        ),
        (
            "sweep {model} --rpm 100:200:-10 --out {dir}",
            "STEP must be positive",
        ),
        ("sweep {model} --rpm 300:200:10 --out {dir}", "above TO"),
        (
            "sweep {model} --rpm 0:200:10 --out {dir}",
            "FROM must be positive",
        ),
        (
            "sweep {model} --rpm 1:1000000:1 --out {dir}",
            "more than 100000",
        ),
        ("sweep {model} --out {dir}", "--rpm"),
        ("sweep {model} --rpm 100:200:10", "--out"),
        (
            "sweep {model} --rpm 100:200:10 --threads 0 --out {dir}",
            "--threads",
        ),
        (
            "sweep {model} --rpm 100:200:10 --threads 1099511627776 --out {dir}",
            "a core",
        ),
        (
            "simulate {model} --rpm 600 --samples-per-rev 1000000000 --out {dir}",
            "must be at most 100000",
        ),
        (
            "simulate {model} --rpm 600 --samples-per-rev 18446744073709551615 --out {dir}",
            "must be at most 100000",
        ),
        (
            "sweep {model} --rpm 100:200:10 --revs 2 --steady --out {dir}",
            "cannot be used with '--steady'",
        ),
        ("sweep {structure} --rpm 100:200:10 --out {dir}", "params"),
        (
            "sweep {model} --rpm 100:200:10 --poincare y1 --keep-revs 0 --out {dir}",
            "--keep-revs",
        ),
        (
            "sweep {model} --rpm 100:200:10 --keep-revs 4 --out {dir}",
            "--poincare",
        ),
        (
            "sweep {model} --rpm 100:200:10 --poincare q7 --out {dir}",
            "has no coordinate \"q7\"; its coordinates are phi0, phi1, ",
        ),
        (
            "sweep {model} --rpm 100:200:10 --poincare y1 --revs 2.5 --out {dir}",
            "whole revolutions",
        ),
    ];
    for (line, expected) in cases {
        let args: Vec<&str> = line
            .split_whitespace()
            .map(|word| match word {
                "{model}" => CAMSHAFT16,
                "{broken}" => broken,
                "{structure}" => structure,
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
    // RK4 at 1 ms is beyond the stability limit of the 16-BM's stiffest modes: refused, and
    // run only with --force.
    let output = nbm(&[
        "simulate",
        CAMSHAFT16,
        "--rpm",
        "600",
        "--method",
        "rk4",
        "--step",
        "1e-3",
        "--force",
        "--out",
        out.to_str().unwrap(),
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(
        message.starts_with("warning: the fixed step 1e-3 s is above rk4's stability limit"),
        "{message}"
    );
    assert!(
        message.contains("diverged") && message.contains("t = "),
        "{message}"
    );
    let (_, rows) = read_csv(&out.join("states.csv"));
    assert!(!rows.is_empty() && rows.len() < 360, "{}", rows.len());
    // summary.json says so too.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["error"].as_str().unwrap().contains("diverged"),
        "{summary}"
    );
    assert_eq!(summary["finish"], serde_json::Value::Null);
    assert!(
        summary["summary"]["withheld"]["RunFailed"]["t"].is_number(),
        "{summary}"
    );
}

#[test]
fn help_lists_every_command() {
    let output = nbm(&["help"]);
    assert!(output.status.success());
    let text = stdout(&output);
    for usage in [
        "equations MODEL.yaml [--format text|latex|mathematica]",
        "modes MODEL.yaml [--rpm R] [--angle-deg A] [--lowest K] [--csv | --json]",
        "stability MODEL.yaml --rpm R",
        "sweep MODEL.yaml --rpm FROM:TO:STEP | --rpm R --param PATH=FROM:TO:STEP",
        "[--revs K | --steady] [--poincare COORD [--keep-revs K]] [--threads T]",
        "[--contact bilateral|unilateral]",
        "codegen MODEL.yaml [--name NAME]",
        "simulate MODEL.yaml --rpm R",
        "[--plot]",
    ] {
        assert!(text.contains(usage), "{usage}: {text}");
    }
}

#[test]
fn help_and_help_subcommand_print_the_same_on_stdout() {
    let help = nbm(&["--help"]);
    assert!(help.status.success(), "{}", stderr(&help));
    assert!(help.stderr.is_empty(), "{}", stderr(&help));
    assert_eq!(stdout(&nbm(&["help"])), stdout(&help));
    let text = stdout(&help);
    for command in [
        "equations",
        "modes",
        "stability",
        "sweep",
        "simulate",
        "help",
    ] {
        assert!(
            text.lines()
                .any(|line| line.trim_start().starts_with(command)),
            "{command}: {text}"
        );
    }
    assert!(text.contains("nominal speed to R"), "{text}");
}

#[test]
fn every_command_has_its_help_with_the_defaults() {
    let cases: [(&str, &[&str]); 5] = [
        (
            "equations",
            &[
                "MODEL.yaml",
                "--format <FORMAT>",
                "[default: text]",
                "mathematica",
            ],
        ),
        (
            "modes",
            &["--rpm <R>", "--angle-deg <A>", "[default: 0]", "--csv"],
        ),
        (
            "stability",
            &[
                "--rpm <R>",
                "[default: 1e-8]",
                "--steady-tol <X>",
                "[default: 1e-4]",
                "--max-revs <K>",
                "[default: 400]",
            ],
        ),
        (
            "sweep",
            &[
                "--rpm <FROM:TO:STEP>",
                "[default: 5]",
                "--steady",
                "--threads <T>",
                "--out <DIR>",
            ],
        ),
        (
            "simulate",
            &[
                "--revs <K>",
                "[default: 1]",
                "[default: dopri5]",
                "gen-alpha",
                "[default: 1e-6]",
                "rtol/1000",
                "--step <H>",
                "--rho-inf <P>",
                "[default: 360]",
                "--plot",
                "--out <DIR>",
            ],
        ),
    ];
    for (command, expected) in cases {
        let output = nbm(&[command, "--help"]);
        assert!(output.status.success(), "{command}: {}", stderr(&output));
        assert!(output.stderr.is_empty(), "{command}: {}", stderr(&output));
        let text = stdout(&output);
        assert!(
            text.contains(&format!("Usage: nbm {command} MODEL.yaml")),
            "{command}: {text}"
        );
        for option in expected {
            assert!(text.contains(option), "{command}, {option}: {text}");
        }
        assert_eq!(stdout(&nbm(&["help", command])), text, "{command}");
        // -h: the same options, in short.
        let short = nbm(&[command, "-h"]);
        assert!(short.status.success(), "{command}: {}", stderr(&short));
        assert!(stdout(&short).contains("--help"), "{command}");
    }
}

#[test]
fn version_is_the_workspace_version() {
    let output = nbm(&["--version"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(
        stdout(&output).trim_end(),
        format!("nbm {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn a_mistyped_flag_or_command_gets_a_suggestion_on_one_line() {
    for (args, suggestion) in [
        (
            &[
                "simulate", CAMSHAFT16, "--rpm", "600", "--stedy", "--out", "x",
            ][..],
            "a similar argument exists: '--steady'",
        ),
        (
            &["modes", CAMSHAFT16, "--angle", "30"],
            "a similar argument exists: '--angle-deg'",
        ),
        (
            &["simulat", CAMSHAFT16],
            "a similar subcommand exists: 'simulate'",
        ),
        (
            &[
                "simulate", CAMSHAFT16, "--rpm", "600", "--method", "rk5", "--out", "x",
            ],
            "a similar value exists: 'rk4'",
        ),
    ] {
        let output = nbm(args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        assert!(
            message.starts_with("nbm: ") && message.contains(suggestion),
            "{args:?}: {message}"
        );
        assert!(message.contains("--help'"), "{args:?}: {message}");
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

/// Writes `text` as `name` in a fresh folder and returns the file's path.
fn model_file(name: &str, text: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn equations_print_the_symbolic_model_in_each_format() {
    let text = nbm(&["equations", CAMSHAFT16]);
    assert!(text.status.success(), "{}", stderr(&text));
    let text = stdout(&text);
    assert!(
        text.starts_with("# nbm symbolic model: n = 16 branches, N = 65 degrees of freedom"),
        "{}",
        &text[..200]
    );
    assert!(text.contains("## element forces, positive in compression"));
    assert!(text.contains("r[phi0] = J0*phi0'' - M0 + T1"), "{text}");
    assert!(text.contains("Mj[y1, phi1] = m1*P'1"));
    assert_eq!(
        stdout(&nbm(&["equations", CAMSHAFT16, "--format", "text"])),
        text
    );

    let latex = stdout(&nbm(&["equations", CAMSHAFT16, "--format", "latex"]));
    assert!(latex.starts_with("% nbm symbolic model: n = 16 branches"));
    assert!(latex.contains("\\begin{aligned}") && latex.contains("\\end{aligned}"));
    assert!(latex.contains("J_{0} \\ddot{\\varphi}_{0}"), "{latex}");

    let mathematica = stdout(&nbm(&["equations", CAMSHAFT16, "--format", "mathematica"]));
    assert!(mathematica.starts_with("(* nbm symbolic model: n = 16 branches"));
    assert!(mathematica.contains("q = {phi[0][t], phi[1][t],"));
    assert!(
        mathematica.contains("r[[1]] = J[0]*phi[0]''[t]"),
        "{mathematica}"
    );
    assert!(mathematica.contains("cam[1][phi[1][t]]"));

    // The structure alone is enough: Table 1's variant (a) without parameters, N = 5.
    let structure = model_file("structure", "de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]\n");
    let output = nbm(&["equations", structure.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("n = 2 branches, N = 5 degrees of freedom"),
        "{text}"
    );
    assert!(text.contains("# q = [phi0, phi1, phi2, y1, y2]"), "{text}");
}

/// The rows of `nbm modes --csv`, after checking that stdout is exactly the header and rows.
fn modes_csv(args: &[&str]) -> Vec<(f64, f64)> {
    let mut full = vec!["modes"];
    full.extend_from_slice(args);
    full.push("--csv");
    let output = nbm(&full);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("f_Hz,zeta_of_critical"), "{text}");
    let rows: Vec<(f64, f64)> = lines
        .map(|line| {
            let (f, zeta) = line.split_once(',').expect("two columns");
            (f.parse().expect("f_hz"), zeta.parse().expect("zeta"))
        })
        .collect();
    assert!(
        rows.windows(2).all(|w| w[0].0 <= w[1].0),
        "not ascending: {rows:?}"
    );
    rows
}

#[test]
fn modes_lowest_gives_the_lowest_rows_of_the_whole_table() {
    let args = [CAMSHAFT16, "--rpm", "600", "--angle-deg", "30"];
    let all = modes_csv(&args);
    let lowest = modes_csv(&[&args[..], &["--lowest", "7"]].concat());
    assert_eq!(lowest.len(), 7, "{lowest:?}");
    // The same modes to the accuracy of the low eigenvalues (about 1e-7 inside the cluster of
    // follower modes near 410–450 Hz).
    for (&(f, zeta), &(f_all, zeta_all)) in lowest.iter().zip(&all) {
        assert!((f - f_all).abs() < 1e-6 * f_all, "{f} vs {f_all}");
        assert!((zeta - zeta_all).abs() < 1e-6, "{zeta} vs {zeta_all}");
    }
    let output = nbm(&["modes", CAMSHAFT16, "--lowest", "3", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let document: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(document["options"]["lowest"], 3);
}

#[test]
fn modes_csv_has_one_ascending_row_per_oscillatory_mode() {
    let rows = modes_csv(&[CAMSHAFT16, "--rpm", "600", "--angle-deg", "30"]);
    // 65 coordinates: 64 vibrations beside the shaft's rotation and the drive's speed decay.
    assert_eq!(rows.len(), 64, "{rows:?}");
    assert!(rows
        .iter()
        .all(|&(f, zeta)| f > 0.0 && (0.0..1.0).contains(&zeta)));

    let output = nbm(&["modes", CAMSHAFT16, "--rpm", "600", "--angle-deg", "30"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let table = stdout(&output);
    assert!(table.contains("linearized at 30° and 600 rpm"), "{table}");
    assert!(
        table.contains(&format!("main frequency: {:.6} Hz", rows[0].0)),
        "{table}"
    );
    // The shaft turning as a whole against its drive and the cams' torque: two real poles, each
    // with its time constant, and no free rotation (the drive holds the speed, the cams the
    // angle).
    let poles: Vec<&str> = table
        .lines()
        .filter(|line| line.contains("drive pole τ "))
        .collect();
    assert_eq!(poles.len(), 2, "{table}");
    assert!(!table.contains("rigid-body rotation "), "{table}");
    assert!(
        table.contains("64 oscillatory, 0 overdamped, 2 drive poles"),
        "{table}"
    );
    assert!(table.contains("0 rigid-body rotations"), "{table}");
    // Entries of different units are compared apart: the largest translation names a y, z or
    // w, the largest rotation a φ.
    assert!(
        table.contains("largest [m]") && table.contains("largest [rad]"),
        "{table}"
    );
    for pole in poles {
        let cells: Vec<&str> = pole.split_whitespace().collect();
        // rank, -, -, drive, pole, τ, value, s, largest [m], largest [rad], eigenvalue
        let tau: f64 = cells[6].parse().unwrap();
        let eigenvalue: f64 = cells[10].parse().unwrap();
        assert!((tau * eigenvalue + 1.0).abs() < 1e-3, "{pole}");
        assert!(cells[9].starts_with("phi"), "{pole}");
        assert!(!cells[8].starts_with("phi"), "{pole}");
    }
    // The table's first row is the main frequency, with its damping ratio and kind.
    let first = table
        .lines()
        .find(|line| line.trim_start().starts_with("1 "))
        .expect("a first mode");
    assert!(first.contains(&format!("{:.6}", rows[0].0)), "{first}");
    assert!(first.contains("oscillatory"), "{first}");
}

#[test]
fn modes_of_a_free_free_torsional_chain_match_the_closed_form() {
    // Five equal inertias (the motor and four stations) joined by four equal shaft segments,
    // free at both ends and undamped: ω_m = 2 √(k/J) sin(mπ/10), m = 1..4, and one rigid
    // rotation.
    let (inertia, stiffness): (f64, f64) = (0.02, 3.0e4);
    let chain = model_file(
        "chain",
        &format!(
            "de: [[1, 4], [0, 0], [0, 0]]\nparams:\n  motor: {{ inertia: {inertia}, drive: {{ \
             constant: 0.0 }} }}\n  branch:\n    shaft: {{ inertia: {inertia}, stiffness: \
             {stiffness}, zeta: 0.0 }}\n"
        ),
    );
    let chain = chain.to_str().unwrap();
    let rows = modes_csv(&[chain]);
    assert_eq!(rows.len(), 4, "{rows:?}");
    for (m, &(f, zeta)) in rows.iter().enumerate() {
        let omega = 2.0
            * (stiffness / inertia).sqrt()
            * (((m + 1) as f64) * std::f64::consts::PI / 10.0).sin();
        let expected = omega / std::f64::consts::TAU;
        assert!(
            ((f - expected) / expected).abs() < 1e-9,
            "mode {}: {f} Hz against {expected} Hz",
            m + 1
        );
        assert!(zeta.abs() < 1e-9, "{zeta}");
    }
    // The free rotation (a double eigenvalue 0) is listed after the vibrations, without a
    // frequency.
    let table = stdout(&nbm(&["modes", chain]));
    let rigid: Vec<&str> = table
        .lines()
        .filter(|line| line.contains("rigid-body rotation  "))
        .collect();
    assert!(!rigid.is_empty(), "{table}");
    for row in rigid {
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert!(cells[0].parse::<usize>().unwrap() > 4, "{table}");
        assert_eq!(&cells[1..3], ["-", "-"], "{table}");
    }
    assert!(
        table.contains(&format!("main frequency: {:.6} Hz", rows[0].0)),
        "{table}"
    );
}

#[test]
fn stability_gives_a_verdict_while_contact_holds_and_says_when_it_does_not() {
    let run = |rpm: &str| {
        let output = nbm(&["stability", WEAK_SPRING, "--rpm", rpm, "--max-revs", "20"]);
        assert!(output.status.success(), "{rpm} rpm: {}", stderr(&output));
        stdout(&output)
    };
    let value = |text: &str, key: &str| -> f64 {
        let line = text
            .lines()
            .find(|line| line.starts_with(key))
            .unwrap_or_else(|| panic!("no {key:?} in {text}"));
        line[key.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let slow = run("300");
    assert!(slow.contains("verdict: stable"), "{slow}");
    assert!(slow.contains("period 0.2"), "{slow}");
    assert!(
        slow.contains("trivial multiplier (free shaft rotation): 1.0000"),
        "{slow}"
    );
    // Apart from the shaft's rotation, the slowest decay is the drive's: exp(−(slope/J) T).
    let radius = value(&slow, "spectral radius (every other multiplier): ");
    let expected = (-1000.0_f64 / 50.0 * 0.2).exp();
    assert!((radius - expected).abs() < 1e-3 * expected, "{slow}");
    assert!(slow.contains("largest multipliers (6 of 6):"), "{slow}");
    assert!(slow.contains("|μ| = 1.000000"), "{slow}");

    let fast = run("1000");
    assert!(
        fast.contains("verdict: does not apply: the follower of branch 1 leaves its cam"),
        "{fast}"
    );
    assert!(!fast.contains("verdict: stable") && !fast.contains("verdict: unstable"));

    // Without a steady state there is no analysis: exit status 1, one line, and a hint.
    let output = nbm(&["stability", WEAK_SPRING, "--rpm", "300", "--max-revs", "2"]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("no steady state after 2 revolutions") && message.contains("--rtol"),
        "{message}"
    );
}

#[test]
fn a_sweep_writes_one_row_per_speed_and_brackets_the_separation_speed() {
    let out = scratch("sweep");
    let dir = out.to_str().unwrap();
    // Two revolutions each: the summary then describes the second, away from the unloaded
    // start.
    let sweep = |threads: &str| {
        let output = nbm(&[
            "sweep",
            WEAK_SPRING,
            "--rpm",
            "200:1000:200",
            "--revs",
            "2",
            "--threads",
            threads,
            "--out",
            dir,
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        (
            stdout(&output),
            std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        )
    };
    let (text, csv) = sweep("2");
    assert!(text.contains("5 speeds from 200 to 1000 rpm"), "{text}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (rpm, status, force) = (
        column("speed_rpm"),
        column("status"),
        column("min_contact1_N"),
    );
    let rows: Vec<Vec<&str>> = lines.map(|line| line.split(',').collect()).collect();
    let speeds: Vec<f64> = rows.iter().map(|r| r[rpm].parse().unwrap()).collect();
    assert_eq!(speeds, [200.0, 400.0, 600.0, 800.0, 1000.0]);
    assert!(rows.iter().all(|r| r[status] == "ok"), "{csv}");
    let forces: Vec<f64> = rows.iter().map(|r| r[force].parse().unwrap()).collect();
    let last_positive = (0..5)
        .rev()
        .find(|&k| forces[k] > 0.0)
        .expect("contact kept");
    let first_negative = (0..5).find(|&k| forces[k] < 0.0).expect("contact lost");
    assert_eq!(first_negative, last_positive + 1, "{forces:?}");
    let lost: Vec<&str> = rows.iter().map(|r| r[column("lost_contact")]).collect();
    for (k, lost) in lost.iter().enumerate() {
        assert_eq!(
            *lost,
            if forces[k] < 0.0 { "true" } else { "false" },
            "{csv}"
        );
    }

    let line = text
        .lines()
        .find(|line| line.starts_with("branch 1: the follower leaves its cam from "))
        .unwrap_or_else(|| panic!("no separation speed: {text}"));
    let separation: f64 = line
        .trim_start_matches("branch 1: the follower leaves its cam from ")
        .trim_end_matches(" rpm")
        .parse()
        .unwrap();
    assert!(
        speeds[last_positive] < separation && separation < speeds[first_negative],
        "{separation} rpm, forces {forces:?}"
    );
    let svg = std::fs::read_to_string(out.join("resonance.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("</svg>"));
    // The same table on one thread.
    assert_eq!(sweep("1").1, csv);

    // Below the separation every branch keeps its contact up to the top speed.
    let output = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "300:500:100",
        "--revs",
        "2",
        "--out",
        dir,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("branch 1: keeps contact up to 500 rpm"),
        "{}",
        stdout(&output)
    );
}

#[test]
fn a_poincare_sweep_writes_k_points_a_speed_and_one_dot_each() {
    let out = scratch("poincare");
    let dir = out.to_str().unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            WEAK_SPRING,
            "--revs",
            "2",
            "--poincare",
            "y1",
            "--keep-revs",
            "3",
            "--out",
            dir,
        ];
        args.extend(extra);
        let output = nbm(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        stdout(&output)
    };
    let text = sweep(&["--rpm", "600:1000:200"]);
    assert!(
        text.contains("then 3 more for the Poincaré section of y1"),
        "{text}"
    );
    let (header, rows) = read_csv(&out.join("poincare.csv"));
    assert_eq!(header, ["speed_rpm", "rev", "t_s", "y1_m", "y1_dot_m_s"]);
    assert_eq!(rows.len(), 3 * 3);
    // φ0 ≡ 0 is in the dwell before the rise, where the follower rests on the cam with the
    // closing spring's preload F0 through the contact: y1 = −F0 / (c1 + c′).
    let resting = -60.0 / (1.0e8 + 1.0e3);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], [600.0, 800.0, 1000.0][k / 3], "{row:?}");
        assert_eq!(row[1], (3 + k % 3) as f64, "{row:?}");
        // The motor turns at about the speed asked for (its drive holds it within 1e-3).
        let period = 60.0 / row[0];
        assert!((row[2] / (row[1] * period) - 1.0).abs() < 1e-3, "{row:?}");
        assert!((row[3] / resting - 1.0).abs() < 1e-4, "{row:?}");
        assert!(row[4].abs() < 1e-3, "{row:?}");
    }
    // 1000 rpm loses contact: its dots are grey, with the legend saying so.
    assert!(
        text.contains("1 of 3 variants lose contact and are non-physical"),
        "{text}"
    );
    let figure = std::fs::read_to_string(out.join("bifurcation.svg")).unwrap();
    let document = roxmltree::Document::parse(&figure).expect("the figure is XML");
    let circles: Vec<roxmltree::Node> = document
        .descendants()
        .filter(|n| n.tag_name().name() == "circle")
        .collect();
    let dots = |fill: &str| {
        circles
            .iter()
            .filter(|c| c.attribute("r") == Some("2") && c.attribute("fill") == Some(fill))
            .count()
    };
    assert_eq!(dots("#1F77B4"), 2 * 3);
    assert_eq!(dots("#969696"), 3);
    let legend = "non-physical: follower held on its cam (bilateral contact)";
    assert!(document
        .descendants()
        .any(|n| n.text().map(str::trim) == Some(legend)));

    // Over a parameter, against the parameter; no variant loses contact, so no legend.
    sweep(&[
        "--rpm",
        "600",
        "--param",
        "branch.main.closing.force=60:80:20",
    ]);
    let (header, rows) = read_csv(&out.join("poincare.csv"));
    assert_eq!(
        header,
        [
            "speed_rpm",
            "branch.main.closing.force_N",
            "rev",
            "t_s",
            "y1_m",
            "y1_dot_m_s"
        ]
    );
    assert_eq!(rows.len(), 2 * 3);
    for row in &rows {
        assert!(
            (row[4] / (-row[1] / (1.0e8 + 1.0e3)) - 1.0).abs() < 1e-4,
            "{row:?}"
        );
    }
    let figure = std::fs::read_to_string(out.join("bifurcation.svg")).unwrap();
    let document = roxmltree::Document::parse(&figure).expect("the figure is XML");
    let circles = document
        .descendants()
        .filter(|n| n.tag_name().name() == "circle")
        .count();
    assert_eq!(circles, 2 * 3);
}

fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.contains("<svg") && text.contains("</svg>"),
        "{}",
        path.display()
    );
    // Every text reads at print size: at least 14 px on the 1500 px page.
    let document = roxmltree::Document::parse(&text).unwrap();
    for node in document.descendants().filter(|n| n.has_tag_name("text")) {
        let size: f64 = node.attribute("font-size").unwrap().parse().unwrap();
        assert!(size >= 14.0, "{}: a text of {size} px", path.display());
    }
    text
}

#[test]
fn simulate_plot_writes_the_figures() {
    let out = scratch("plot");
    let output = nbm(&[
        "simulate",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--revs",
        "2",
        "--plot",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    for name in ["branch1.svg", "branches.svg", "frequencies.svg"] {
        let path = out.join(name);
        assert!(
            text.contains(&format!("wrote {}", path.display())),
            "{name}: {text}"
        );
        svg(&path);
        // Each with its PNG beside it.
        let png = path.with_extension("png");
        assert!(
            text.contains(&format!("wrote {}", png.display())),
            "{name}: {text}"
        );
        assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    }
    assert!(!out.join("branch2.svg").exists());

    // Sixteen branches: a figure for each, and the three whose followers move most compared.
    let out = scratch("plot16");
    let output = nbm(&[
        "simulate",
        CAMSHAFT16,
        "--rpm",
        "600",
        "--revs",
        "0.25",
        "--samples-per-rev",
        "180",
        "--plot",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    for j in 1..=16 {
        svg(&out.join(format!("branch{j}.svg")));
    }
    let compared = svg(&out.join("branches.svg"));
    let mut shown: Vec<usize> = (1..=16)
        .filter(|j| compared.contains(&format!("branch {j}:")))
        .collect();
    shown.sort_unstable();
    // The largest normalized follower perturbation of each branch, from the CSV.
    let (header, rows) = read_csv(&out.join("perturbations.csv"));
    let mut peaks: Vec<(usize, f64)> = (1..=16)
        .map(|j| {
            let peak = header
                .iter()
                .enumerate()
                .filter(|(_, h)| *h == &format!("y{j}_of_lift") || *h == &format!("z{j}_of_lift"))
                .flat_map(|(i, _)| rows.iter().map(move |row| row[i].abs()))
                .fold(0.0, f64::max);
            (j, peak)
        })
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut largest: Vec<usize> = peaks[..3].iter().map(|&(j, _)| j).collect();
    largest.sort_unstable();
    assert_eq!(shown, largest, "{peaks:?}");
    svg(&out.join("frequencies.svg"));
}

#[test]
fn a_parameter_sweep_runs_each_value_at_one_speed() {
    let out = scratch("parameter-sweep");
    let dir = out.to_str().unwrap();
    let output = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--param",
        "branch.main.closing.force=20:100:40",
        "--revs",
        "2",
        "--out",
        dir,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("branch.main.closing.force from 20 to 100 in 3 values at 1000 rpm"),
        "{text}"
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (value, rpm, force) = (
        column("branch.main.closing.force_N"),
        column("speed_rpm"),
        column("min_contact1_N"),
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            [value, rpm, force]
                .map(|k| cells[k].parse().unwrap())
                .to_vec()
        })
        .collect();
    assert_eq!(
        rows.iter().map(|r| r[0]).collect::<Vec<_>>(),
        [20.0, 60.0, 100.0]
    );
    assert!(rows.iter().all(|r| r[1] == 1000.0), "{csv}");
    // Quasi-statically the preload reaches the cam through the contact spring in series with the
    // closing spring: 40 N more preload, c₁/(c₁ + c′) · 40 N more contact force.
    let share = 1.0e8 / (1.0e8 + 1.0e3);
    for pair in rows.windows(2) {
        let rise = pair[1][2] - pair[0][2];
        assert!((rise - 40.0 * share).abs() < 0.05, "{rise} N: {csv}");
    }

    let svg = std::fs::read_to_string(out.join("resonance.svg")).unwrap();
    assert!(
        svg.contains("Sweep over branch.main.closing.force"),
        "{svg}"
    );

    // The sweep's speed is one speed, and a path the schema lacks fails its rows, not the run.
    let usage = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "600:1000:200",
        "--param",
        "branch.main.mass=0.2:0.4:0.1",
        "--out",
        dir,
    ]);
    assert_eq!(usage.status.code(), Some(2));
    assert!(
        stderr(&usage).contains("--rpm is the one speed"),
        "{}",
        stderr(&usage)
    );
    let unknown = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "600",
        "--param",
        "branch.main.masss=0.2:0.4:0.1",
        "--revs",
        "0.1",
        "--out",
        dir,
    ]);
    assert_eq!(unknown.status.code(), Some(1));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(csv.contains("unknown field `masss`"), "{csv}");
}

#[test]
fn codegen_prints_the_code_the_macro_generates() {
    let output = nbm(&["codegen", WEAK_SPRING, "--name", "WeakSpring"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let code = stdout(&output);
    for item in [
        "pub struct WeakSpring {",
        "pub struct WeakSpringParams {",
        "impl ::nbm_runtime::Model<3> for WeakSpring {",
        "fn acceleration(",
        "impl ::core::default::Default for WeakSpringParams {",
    ] {
        assert!(code.contains(item), "{item}:\n{code}");
    }
    let keyword = nbm(&["codegen", WEAK_SPRING, "--name", "fn"]);
    assert_eq!(keyword.status.code(), Some(2));
    assert!(stderr(&keyword).contains("`fn` cannot name the model"));
}

#[test]
fn unilateral_contact_flies_reports_its_separations_and_gets_a_verdict() {
    let out = scratch("unilateral");
    let output = nbm(&[
        "simulate",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--revs",
        "2",
        "--contact",
        "unilateral",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("    contact: "), "{text}");
    assert!(
        text.contains("separation(s), the first lifts off at"),
        "{text}"
    );
    assert!(text.contains("impacts/rev, peak impact force"), "{text}");
    assert!(
        text.contains("followers leave their cams: branch 1 at"),
        "{text}"
    );
    let (header, rows) = read_csv(&out.join("states.csv"));
    let column = |name: &str| header.iter().position(|h| h == name).expect(name);
    let (force, gap) = (column("F1_N"), column("gap1_m"));
    assert!(rows.iter().all(|row| row[force] >= 0.0 && row[gap] >= 0.0));
    assert!(
        rows.iter().any(|row| row[gap] > 0.0),
        "the follower never flies"
    );
    assert!(rows
        .iter()
        .filter(|row| row[gap] > 0.0)
        .all(|row| row[force] == 0.0));

    let output = nbm(&[
        "stability",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--contact",
        "unilateral",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("verdict: stable"), "{text}");
    assert!(
        text.contains("switches of unilateral elements in the revolution"),
        "{text}"
    );

    let output = nbm(&[
        "simulate",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--contact",
        "glued",
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("not a contact law (the laws are: bilateral, unilateral)"));
}

#[test]
fn a_closed_or_full_stdout_never_panics_and_loses_no_file() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;

    // A reader that stops after the first line, as `nbm modes … | head -1`.
    for _ in 0..3 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_nbm"))
            .args(["modes", CAMSHAFT16])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        assert!(!first.is_empty());
        let output = child.wait_with_output().unwrap();
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        assert!(stderr(&output).is_empty(), "{}", stderr(&output));
    }

    // A full disk: the work is done and its files written, and the lost summary is an error.
    if std::fs::File::create("/dev/full").is_err() {
        eprintln!("no /dev/full on this machine: the full-stdout half of this test is skipped");
        return;
    }
    let out = scratch("full-stdout");
    for args in [
        vec!["help".to_string()],
        vec!["equations".into(), WEAK_SPRING.into()],
        vec![
            "simulate".into(),
            WEAK_SPRING.into(),
            "--rpm".into(),
            "600".into(),
            "--out".into(),
            out.display().to_string(),
        ],
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_nbm"))
            .args(&args)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1), "{args:?}");
        let message = stderr(&output);
        assert_eq!(
            message.trim(),
            "nbm: cannot write to stdout: No space left on device (os error 28)",
            "{args:?}"
        );
    }
    assert!(out.join("states.csv").is_file() && out.join("perturbations.csv").is_file());
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn an_empty_output_folder_is_refused_and_a_sweep_that_all_failed_says_so() {
    for command in ["simulate", "sweep"] {
        let output = nbm(&[command, WEAK_SPRING, "--rpm", "600", "--out", ""]);
        assert_eq!(output.status.code(), Some(2), "{command}");
        assert!(
            stderr(&output).contains("an output folder cannot be empty"),
            "{command}: {}",
            stderr(&output)
        );
    }
    let out = scratch("all-failed");
    let output = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "600",
        "--param",
        "branch.main.mass=-2:-1:1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(
        message.contains("2 of 2 variants failed") && !message.contains("plot"),
        "{message}"
    );
    assert!(out.join("sweep.csv").is_file() && !out.join("resonance.svg").exists());
    std::fs::remove_dir_all(&out).unwrap();
}

/// A default length that can mislead says so: a sweep's 5 revolutions may not have settled,
/// and a simulation of under two revolutions summarizes its unloaded start.
#[test]
fn default_lengths_say_what_their_results_cover() {
    let out = scratch("default-lengths");
    let dir = out.to_str().unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", WEAK_SPRING, "--rpm", "600:700:100", "--out", dir];
        args.extend(extra);
        nbm(&args)
    };
    let defaulted = sweep(&[]);
    assert!(defaulted.status.success(), "{}", stderr(&defaulted));
    assert!(
        stderr(&defaulted)
            .contains("note: each variant runs 5 revolutions from the rigid rotation"),
        "{}",
        stderr(&defaulted)
    );
    // The resonance figure says so too, and its PNG is beside it.
    let figure = std::fs::read_to_string(out.join("resonance.svg")).unwrap();
    assert!(
        figure.contains("not a steady state: 2 of 2 ran 5 revolutions from the rigid rotation"),
        "{figure}"
    );
    assert!(stdout(&defaulted).contains(&format!("{}", out.join("resonance.png").display())));
    let explicit = sweep(&["--revs", "5"]);
    assert!(explicit.status.success(), "{}", stderr(&explicit));
    assert_eq!(stderr(&explicit), "");
    // The same rows either way, the defaulted table under its note.
    let note = "not steady: 5 revolutions from the rigid rotation\n";
    assert_eq!(stdout(&defaulted).replacen(note, "", 1), stdout(&explicit));
    assert!(stdout(&defaulted).contains(note), "{}", stdout(&defaulted));

    let simulate = |revs: &str| {
        nbm(&[
            "simulate",
            WEAK_SPRING,
            "--rpm",
            "600",
            "--revs",
            revs,
            "--out",
            dir,
        ])
    };
    let note = "note: the summary covers the whole run, from the rigid rotation";
    let short = simulate("1");
    assert!(short.status.success(), "{}", stderr(&short));
    assert!(stdout(&short).contains(note), "{}", stdout(&short));
    let long = simulate("2");
    assert!(long.status.success(), "{}", stderr(&long));
    assert!(!stdout(&long).contains(note), "{}", stdout(&long));
}
