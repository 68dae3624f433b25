//! What the `nbm` commands leave for an engineer to read, end to end: the revolutions
//! `simulate --keep` writes, a unit at the end of every CSV column, summary.json against the
//! text summary, readers that close the pipe early, Ctrl-C in the middle of a run, and the
//! sweep that says it is not steady.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};

mod common;
use common::{nbm, scratch, stderr, stdout, CAMSHAFT16, VALVE_BOUNCE, WEAK_SPRING};

fn spawned(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_nbm"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the nbm binary runs")
}

/// The header and the rows of a CSV, every row as long as the header.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{} cannot be read: {e}", path.display()));
    assert!(
        text.ends_with('\n'),
        "{} ends in a torn row",
        path.display()
    );
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows: Vec<Vec<String>> = lines
        .map(|line| line.split(',').map(String::from).collect())
        .collect();
    for row in &rows {
        assert_eq!(row.len(), header.len(), "a torn row in {}", path.display());
    }
    (header, rows)
}

/// The column `name` of `rows` under `header`, as numbers.
fn numbers(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter()
        .map(|row| {
            row[k]
                .parse()
                .unwrap_or_else(|_| panic!("{name}: {}", row[k]))
        })
        .collect()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

/// The revolutions of states.csv (its `rev` column, each once, in order) and its size.
fn revolutions_written(out: &Path) -> (Vec<u64>, usize, u64) {
    let (header, rows) = read_csv(&out.join("states.csv"));
    let mut revolutions: Vec<u64> = numbers(&header, &rows, "rev")
        .into_iter()
        .map(|r| r as u64)
        .collect();
    revolutions.dedup();
    let size = std::fs::metadata(out.join("states.csv")).unwrap().len();
    (revolutions, rows.len(), size)
}

#[test]
fn keep_writes_every_revolution_the_steady_one_or_the_last_k() {
    let out = scratch("keep");
    let dir = out.to_str().unwrap();
    let simulate = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            WEAK_SPRING,
            "--rpm",
            "300",
            "--samples-per-rev",
            "36",
            "--out",
            dir,
        ];
        args.extend_from_slice(extra);
        let output = nbm(&args);
        assert!(output.status.success(), "{extra:?}: {}", stderr(&output));
        // No progress bar where stderr is no terminal.
        assert_eq!(stderr(&output), "", "{extra:?}");
        assert!(!out.join("states.csv.part").exists());
        (stdout(&output), revolutions_written(&out))
    };

    // --revs: every revolution by default.
    let (_, (revolutions, rows, all_size)) = simulate(&["--revs", "4"]);
    assert_eq!(revolutions, [0, 1, 2, 3]);
    assert_eq!(rows, 4 * 36);
    let (text, (revolutions, rows, last_size)) = simulate(&["--revs", "4", "--keep", "last:2"]);
    assert_eq!(revolutions, [2, 3]);
    assert_eq!(rows, 2 * 36);
    assert!(
        text.contains("wrote 72 samples (revolutions 2 to 3)"),
        "{text}"
    );
    // About half the file: the same header, half the rows.
    let ratio = last_size as f64 / all_size as f64;
    assert!(
        ratio > 0.4 && ratio < 0.6,
        "{last_size} of {all_size} bytes"
    );

    // --steady: the steady revolution, the last one, by default; every one with --keep all.
    let (text, (steady, rows, _)) = simulate(&["--steady"]);
    assert_eq!(rows, 36);
    assert_eq!(steady.len(), 1);
    let (_, (every, rows, _)) = simulate(&["--steady", "--keep", "all"]);
    assert_eq!(every, (0..=steady[0]).collect::<Vec<_>>());
    assert_eq!(rows, 36 * every.len());
    assert!(
        text.contains(&format!("steady after {} revolutions", steady[0] + 1)),
        "{text}"
    );
    let (_, (last, rows, _)) = simulate(&["--steady", "--keep", "last:2"]);
    assert_eq!(last, [steady[0] - 1, steady[0]]);
    assert_eq!(rows, 72);

    // What cannot be kept is refused before the run, in one line with status 2.
    for (keep, why) in [
        (&["--keep", "last:0"][..], "at least 1, not 0"),
        (
            &["--keep", "last:x"],
            "a whole number of revolutions, not \"x\"",
        ),
        (&["--keep", "first:2"], "expected all, steady or last:K"),
        (&["--keep", "steady", "--revs", "3"], "--keep steady keeps"),
        (
            &["--keep", "last:5", "--revs", "3"],
            "needs at least 5 whole revolutions",
        ),
    ] {
        let mut args = vec!["simulate", WEAK_SPRING, "--rpm", "300", "--out", dir];
        args.extend_from_slice(keep);
        let output = nbm(&args);
        assert_eq!(output.status.code(), Some(2), "{keep:?}");
        let message = stderr(&output);
        assert_eq!(message.lines().count(), 1, "{message}");
        assert!(message.contains(why), "{keep:?}: {message}");
    }
}

/// Whether a column's name ends with a unit (docs/model.md, "Outputs"), or is a documented
/// ratio, count, flag or text column.
fn has_a_unit(column: &str) -> bool {
    const UNITS: [&str; 14] = [
        "_s",
        "_rad",
        "_m",
        "_N",
        "_Hz",
        "_deg",
        "_rpm",
        "_rad_s",
        "_m_s",
        "_rad_s2",
        "_m_s2",
        "_of_lift",
        "_of_mean",
        "_of_critical",
    ];
    const PLAIN: [&str; 5] = ["rev", "status", "finish", "revolutions", "lost_contact"];
    UNITS.iter().any(|unit| column.ends_with(unit)) || PLAIN.contains(&column)
}

#[test]
fn every_csv_column_ends_with_its_unit() {
    let out = scratch("units");
    let dir = out.to_str().unwrap();
    let mut headers: Vec<(String, Vec<String>)> = Vec::new();
    // A valve train: two main masses (y1.1, y1.2), a unilateral contact and a seat.
    let output = nbm(&[
        "simulate",
        VALVE_BOUNCE,
        "--rpm",
        "2000",
        "--revs",
        "0.2",
        "--out",
        dir,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    for file in ["states.csv", "perturbations.csv"] {
        headers.push((file.to_string(), read_csv(&out.join(file)).0));
    }
    let states = &headers[0].1;
    for name in [
        "rev",
        "angle_deg",
        "t_s",
        "phi0_rad",
        "y1.2_m",
        "y1.2_dot_m_s",
        "y1.2_ddot_m_s2",
        "F1_N",
        "gap1_m",
        "seat_gap1_m",
        "lift1_m",
        "lift1_ddot_m_s2",
    ] {
        assert!(states.contains(&name.to_string()), "{name} in {states:?}");
    }
    assert!(headers[1].1.contains(&"y1.2_of_lift".to_string()));
    let output = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "600",
        "--param",
        "branch.main.closing.force=60:80:20",
        "--revs",
        "2",
        "--poincare",
        "phi1",
        "--keep-revs",
        "2",
        "--out",
        dir,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    for file in ["sweep.csv", "poincare.csv"] {
        headers.push((file.to_string(), read_csv(&out.join(file)).0));
    }
    assert_eq!(
        headers[2].1[..2],
        ["speed_rpm", "branch.main.closing.force_N"]
    );
    assert_eq!(
        headers[3].1,
        [
            "speed_rpm",
            "branch.main.closing.force_N",
            "rev",
            "t_s",
            "phi1_rad",
            "phi1_dot_rad_s"
        ]
    );
    let modes = nbm(&["modes", WEAK_SPRING, "--csv"]);
    let header = stdout(&modes)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    headers.push((
        "modes --csv".to_string(),
        header.split(',').map(String::from).collect(),
    ));
    assert_eq!(headers[4].1, ["f_Hz", "zeta_of_critical"]);
    for (file, header) in &headers {
        for column in header {
            assert!(has_a_unit(column), "{file}: {column} names no unit");
        }
    }
}

#[test]
fn summary_json_holds_what_the_text_summary_says() {
    let out = scratch("summary-json");
    let output = nbm(&[
        "simulate",
        WEAK_SPRING,
        "--rpm",
        "1000",
        "--revs",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let document = json(&std::fs::read_to_string(out.join("summary.json")).unwrap());
    assert_eq!(document["schema"], "nbm-summary/1");
    assert_eq!(document["command"], "simulate");
    assert_eq!(document["nbm_version"], env!("CARGO_PKG_VERSION"));
    let created = document["created_utc"].as_str().unwrap();
    assert!(
        created.len() == 20 && created.ends_with('Z') && &created[10..11] == "T",
        "{created}"
    );
    let hash = document["model"]["sha256"].as_str().unwrap();
    assert_eq!(hash.len(), 64);
    assert_eq!(
        document["model"]["coordinates"],
        json(r#"["phi0","phi1","y1"]"#)
    );
    assert_eq!(document["options"]["rpm"], 1000.0);
    assert_eq!(document["options"]["revs"], 3.0);
    assert_eq!(document["options"]["method"], "dopri5");
    assert_eq!(document["options"]["keep"], "all");
    assert_eq!(document["finish"]["Completed"]["revolutions"], 3.0);
    assert_eq!(document["error"], serde_json::Value::Null);

    // The text's numbers, to the digits it prints.
    let branch = &document["summary"]["branches"][0];
    let peak = branch["peak_follower"]["value"].as_f64().unwrap();
    assert!(
        text.contains(&format!("peak y1 = {peak:+.4e} m")),
        "{peak} in {text}"
    );
    let force = branch["min_contact_force"]["value"].as_f64().unwrap();
    assert!(
        text.contains(&format!("min contact force {force:.1} N")),
        "{force} in {text}"
    );
    let fluctuation = document["summary"]["speed"]["fluctuation"]
        .as_f64()
        .unwrap();
    assert!(
        text.contains(&format!("fluctuation {fluctuation:.4e}")),
        "{fluctuation} in {text}"
    );
    // Every loss of contact the text counts is an event, and each has its landing.
    assert!(text.contains("6 times in all"), "{text}");
    let events = document["events"].as_array().unwrap();
    let falling = events
        .iter()
        .filter(|e| e["direction"] == "Falling")
        .count();
    assert_eq!(falling, 6, "{events:?}");
    assert_eq!(events.len(), 12, "{events:?}");

    // The same model under another name has the same hash, which the design database keeps.
    let copy = out.join("copy.yaml");
    std::fs::copy(WEAK_SPRING, &copy).unwrap();
    let modes = nbm(&["modes", copy.to_str().unwrap(), "--json"]);
    assert!(modes.status.success(), "{}", stderr(&modes));
    let modes = json(&stdout(&modes));
    assert_eq!(modes["schema"], "nbm-summary/1");
    assert_eq!(modes["model"]["sha256"], hash);
    let kinds: Vec<&str> = modes["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["oscillatory", "oscillatory", "drive", "rigid-body"]);
    let drive = &modes["modes"][2];
    let (re, tau) = (
        drive["eigenvalue_per_s"]["re"].as_f64().unwrap(),
        drive["time_constant_s"].as_f64().unwrap(),
    );
    // The drive's slope over the motor's inertia, 1000 / 50: τ = 50 ms.
    assert!(
        (re + 20.0).abs() < 0.01 && (tau * re + 1.0).abs() < 1e-12,
        "{drive}"
    );

    let stability = nbm(&["stability", WEAK_SPRING, "--rpm", "600", "--json"]);
    assert!(stability.status.success(), "{}", stderr(&stability));
    let stability = json(&stdout(&stability));
    assert_eq!(stability["command"], "stability");
    assert_eq!(stability["verdict"], "stable");
    assert!((stability["mean_speed_rpm"].as_f64().unwrap() - 600.0).abs() < 0.1);
    let radius = stability["spectral_radius"].as_f64().unwrap();
    assert!(radius > 0.0 && radius < 1.0, "{radius}");
}

#[test]
fn a_reader_that_stops_after_one_line_is_no_error() {
    let out = scratch("closed-pipe");
    let dir = out.to_str().unwrap();
    let commands: [&[&str]; 4] = [
        &["modes", CAMSHAFT16],
        &["equations", CAMSHAFT16],
        &["simulate", WEAK_SPRING, "--rpm", "600", "--out", dir],
        &[
            "sweep",
            WEAK_SPRING,
            "--rpm",
            "600:800:100",
            "--revs",
            "1",
            "--out",
            dir,
        ],
    ];
    for args in commands {
        let mut child = spawned(args);
        let mut first = String::new();
        {
            let mut reader = BufReader::new(child.stdout.take().unwrap());
            reader.read_line(&mut first).unwrap();
            // Dropping the reader closes the pipe, as `head -1` does.
        }
        assert!(!first.is_empty(), "{args:?}");
        let output = child.wait_with_output().unwrap();
        let code = output.status.code();
        // 141 is a shell's report of SIGPIPE; nbm itself exits 0.
        assert!(matches!(code, Some(0) | Some(141)), "{args:?}: {code:?}");
        let message = stderr(&output);
        assert!(!message.contains("panicked"), "{args:?}: {message}");
        assert!(!message.contains("Broken pipe"), "{args:?}: {message}");
    }
}

#[test]
fn ctrl_c_in_a_long_simulation_leaves_complete_files_and_exits_130() {
    let out = scratch("ctrl-c");
    let dir = out.to_str().unwrap();
    let mut child = spawned(&[
        "simulate",
        CAMSHAFT16,
        "--rpm",
        "600",
        "--revs",
        "200",
        "--samples-per-rev",
        "36",
        "--out",
        dir,
    ]);
    // Until the first revolution is on disk (bounded: the run is far from its end by then).
    let part = out.join("states.csv.part");
    for _ in 0..6000 {
        if std::fs::metadata(&part).is_ok_and(|m| m.len() > 0) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(part.exists(), "no states.csv.part appeared");
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let _ = child.stdout.take();
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("stopped by a signal at t = "),
        "{}",
        stderr(&output)
    );
    assert!(!part.exists());
    let (header, rows) = read_csv(&out.join("states.csv"));
    assert!(
        rows.len() > 36 && rows.len() < 200 * 36,
        "{} rows",
        rows.len()
    );
    for row in &rows {
        assert!(
            row.iter().all(|cell| cell.parse::<f64>().is_ok()),
            "{row:?}"
        );
    }
    assert_eq!(header[..3], ["rev", "angle_deg", "t_s"]);
    let document = json(&std::fs::read_to_string(out.join("summary.json")).unwrap());
    assert_eq!(document["stopped_by_signal"], true);
}

#[test]
fn a_sweep_of_the_default_revolutions_says_it_is_not_steady() {
    let out = scratch("unsettled");
    let dir = out.to_str().unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", WEAK_SPRING, "--rpm", "600:700:100", "--out", dir];
        args.extend_from_slice(extra);
        let output = nbm(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        let document = json(&std::fs::read_to_string(out.join("summary.json")).unwrap());
        (output, document)
    };
    let note = "not steady: 5 revolutions from the rigid rotation";
    let (output, document) = sweep(&[]);
    assert!(
        stderr(&output).contains("may not have settled"),
        "{}",
        stderr(&output)
    );
    // The printed table opens with the note.
    let text = stdout(&output);
    let above: Vec<&str> = text
        .lines()
        .take_while(|line| !line.contains("finish"))
        .collect();
    assert_eq!(above.last(), Some(&note), "{text}");
    assert_eq!(document["may_not_have_settled"], true);
    assert_eq!(document["note"], note);
    assert_eq!(document["variants_done"], 2);
    assert_eq!(document["options"]["revs"], 5.0);
    assert_eq!(document["options"]["revs_given"], false);

    let (output, document) = sweep(&["--revs", "5"]);
    assert!(!stdout(&output).contains(note), "{}", stdout(&output));
    assert!(!stderr(&output).contains("may not have settled"));
    assert_eq!(document["may_not_have_settled"], false);
    assert_eq!(document["note"], serde_json::Value::Null);
}
