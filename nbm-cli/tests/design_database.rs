//! `nbm sweep --db` and `nbm query` end to end: a sweep killed midway (SIGINT, SIGTERM or
//! SIGKILL) and run again completes with every variant once, and gives the table of a sweep
//! never interrupted.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use nbm_study::Database;

mod common;
use common::{command as nbm, scratch, CAMSHAFT16, WEAK_SPRING};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The 16-BM at 13 speeds on one thread: long enough to be stopped midway.
fn long_sweep(db: &Path, out: &Path) -> Vec<String> {
    [
        "sweep",
        CAMSHAFT16,
        "--rpm",
        "400:1000:50",
        "--revs",
        "2",
        "--threads",
        "1",
        "--db",
        db.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

/// Variants kept so far (the database is read while the sweep writes it).
fn kept(db: &Path) -> usize {
    let Ok(database) = Database::open(db) else {
        return 0;
    };
    database.done(1).map_or(0, |done| done.len())
}

/// Starts the long sweep and sends `signal` once it has kept two variants.
fn stopped_by(signal: &str, db: &Path, out: &Path) -> Output {
    let args = long_sweep(db, out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let child: Child = nbm(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while kept(db) < 2 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the sweep keeps no variant"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    child.wait_with_output().unwrap()
}

/// The rows of sweep.csv.
fn table(out: &Path) -> String {
    std::fs::read_to_string(out.join("sweep.csv")).unwrap()
}

#[test]
fn a_sweep_stopped_by_a_signal_resumes_to_the_table_of_one_never_stopped() {
    let dir = scratch("signals");
    let whole_db = dir.join("whole.sqlite");
    let whole_out = dir.join("whole");
    let args = long_sweep(&whole_db, &whole_out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let whole = nbm(&args).output().unwrap();
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    assert_eq!(kept(&whole_db), 13);

    for signal in ["-INT", "-TERM", "-KILL"] {
        let db = dir.join(format!("stopped{signal}.sqlite"));
        let out = dir.join(format!("stopped{signal}"));
        let stopped = stopped_by(signal, &db, &out);
        let done = kept(&db);
        assert!((2..13).contains(&done), "{signal}: {done} variants kept");
        if signal == "-KILL" {
            assert_eq!(stopped.status.code(), None, "{signal}");
        } else {
            assert_eq!(stopped.status.code(), Some(130), "{signal}");
            let message = text(&stopped.stderr);
            assert!(
                message.contains("stopped by a signal")
                    && message.contains(&format!("{done} of 13 variants done"))
                    && message.contains("the same command again"),
                "{signal}: {message}"
            );
        }

        let args = long_sweep(&db, &out);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let rerun = nbm(&args).output().unwrap();
        assert!(rerun.status.success(), "{}", text(&rerun.stderr));
        assert!(
            text(&rerun.stdout).contains(&format!("{done} of 13 variants already there")),
            "{}",
            text(&rerun.stdout)
        );
        assert_eq!(kept(&db), 13, "{signal}");
        assert_eq!(table(&out), table(&whole_out), "{signal}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn query_lists_the_best_variants_that_meet_the_conditions() {
    let dir = scratch("query");
    let db = dir.join("study.sqlite");
    let run = nbm(&[
        "sweep",
        WEAK_SPRING,
        "--rpm",
        "400",
        "--param",
        "branch.main.mass=0.2:0.6:0.1",
        "--revs",
        "2",
        "--db",
        db.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(run.status.success(), "{}", text(&run.stderr));

    // A heavier follower has a larger peak and a smaller contact force: the lightest that keeps
    // 50 N is the best by contact, the lightest overall the best by peak.
    let query = |args: &[&str]| {
        let mut all = vec!["query", db.to_str().unwrap()];
        all.extend(args);
        nbm(&all).output().unwrap()
    };
    let best = query(&["--where", "min_contact >= 50", "--top", "2"]);
    assert!(best.status.success(), "{}", text(&best.stderr));
    let lines: Vec<String> = text(&best.stdout).lines().map(String::from).collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    assert!(lines[0].contains("largest_peak") && lines[0].contains("overrides"));
    assert!(
        lines[1].ends_with(r#"{"branch.main.mass":0.2}"#),
        "{lines:?}"
    );
    assert!(lines[2].ends_with(r#"{"branch.main.mass":0.30000000000000004}"#));

    let strongest = query(&["--by", "min_contact", "--largest", "--top", "1"]);
    assert!(text(&strongest.stdout).contains(r#"{"branch.main.mass":0.2}"#));
    let none = query(&["--where", "min_contact >= 1e6"]);
    assert_eq!(text(&none.stdout).trim(), "no variant meets the conditions");

    for (args, expected) in [
        (vec!["--by", "peak"], "a metric is one of"),
        (
            vec!["--where", "min_contact >> 5"],
            "cannot read the condition",
        ),
        (vec!["--run", "7"], "no run 7"),
    ] {
        let failed = query(&args);
        assert_eq!(failed.status.code(), Some(2), "{args:?}");
        let message = text(&failed.stderr);
        assert!(message.contains(expected), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1);
    }
    let missing = nbm(&["query", dir.join("none.sqlite").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(text(&missing.stderr).contains("no such design database"));
    std::fs::remove_dir_all(&dir).unwrap();
}
