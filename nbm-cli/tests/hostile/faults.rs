//! Faults against the files they leave: a run stopped by SIGINT or SIGTERM keeps every whole
//! revolution or variant, a full disk is a clean error with no file under its final name, and
//! a second run into a busy folder fails without touching the first one's files.

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::thread::sleep;
use std::time::{Duration, Instant};

use crate::harness::*;

/// A CSV's header and rows, every cell a number or empty (or, with `text_columns`, any text in
/// those columns).
fn read_csv(path: &Path, text_columns: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{} cannot be read: {e}", path.display()));
    assert!(
        text.ends_with('\n'),
        "{} ends in a torn row",
        path.display()
    );
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<String>> = lines
        .map(|line| line.split(',').map(String::from).collect())
        .collect();
    for row in &rows {
        assert_eq!(row.len(), header.len(), "a torn row in {}", path.display());
        for (name, cell) in header.iter().zip(row) {
            let number = cell.is_empty() || cell.parse::<f64>().is_ok();
            assert!(
                number || text_columns.contains(&name.as_str()),
                "{name} = {cell:?} in {}",
                path.display()
            );
        }
    }
    (header, rows)
}

/// No `*.part` file is left in `dir`.
fn no_parts(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name();
        assert!(
            !name.to_string_lossy().ends_with(".part"),
            "{name:?} left in {}",
            dir.display()
        );
    }
}

/// Waits until `path` exists and holds more than `bytes`, or the run has ended.
fn wait_for(child: &mut Child, path: &Path, bytes: u64) {
    let start = Instant::now();
    while std::fs::metadata(path).map_or(true, |m| m.len() <= bytes) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended too soon"
        );
        assert!(
            start.elapsed() < WALL_LIMIT,
            "{} never grew",
            path.display()
        );
        sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

/// A long simulation of the 16-BM into `out`, 36 samples a revolution, started.
fn long_simulation(out: &Path) -> (Child, Vec<String>) {
    long_simulation_sampled(out, 36)
}

fn long_simulation_sampled(out: &Path, samples_per_revolution: usize) -> (Child, Vec<String>) {
    let args: Vec<String> = [
        "simulate",
        &example("camshaft16"),
        "--rpm",
        "600",
        "--revs",
        "2000",
        "--samples-per-rev",
        &samples_per_revolution.to_string(),
        "--out",
        out.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    (command(&refs).spawn().expect("nbm starts"), args)
}

fn stopped_simulation_keeps_whole_revolutions(name: &str, how: &str) {
    let out = scratch(name).join("out");
    let (mut child, args) = long_simulation(&out);
    wait_for(&mut child, &out.join("states.csv.part"), 100_000);
    signal(&child, how);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = wait(child, &refs);
    assert_eq!(run.code, Some(130), "{run:?}");
    assert!(
        run.stderr.contains("stopped by a signal at t = "),
        "{run:?}"
    );
    no_parts(&out);
    let (header, states) = read_csv(&out.join("states.csv"), &[]);
    let (_, perturbations) = read_csv(&out.join("perturbations.csv"), &[]);
    assert_eq!(header[..3], ["rev", "angle_deg", "t_s"]);
    assert_eq!(states.len(), perturbations.len());
    // Whole revolutions and the sample that opens the next: 36 k + 1 rows, the last at 0° of
    // revolution k.
    assert!(states.len() > 36, "{} rows", states.len());
    assert_eq!(states.len() % 36, 1, "{} rows", states.len());
    let last = states.last().unwrap();
    let revolutions = states.len() / 36;
    assert_eq!(
        last[0],
        revolutions.to_string(),
        "ends in revolution {}",
        last[0]
    );
    assert_eq!(last[1], "0", "ends at {}°", last[1]);
}

#[test]
fn a_simulation_stopped_by_sigint_keeps_every_whole_revolution() {
    stopped_simulation_keeps_whole_revolutions("sigint-simulate", "INT");
}

#[test]
fn a_simulation_stopped_by_sigterm_keeps_every_whole_revolution() {
    stopped_simulation_keeps_whole_revolutions("sigterm-simulate", "TERM");
}

/// A sweep of 40 variants of the 16-BM, stopped after a few are done.
fn stopped_sweep_keeps_its_variants(name: &str, how: &str) {
    let out = scratch(name).join("out");
    let args = [
        "sweep",
        &example("camshaft16"),
        "--rpm",
        "500:2450:50",
        "--revs",
        "4",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    let mut child = command(&args).spawn().expect("nbm starts");
    // The header and at least two rows.
    let part = out.join("sweep.csv.part");
    let start = Instant::now();
    while std::fs::read_to_string(&part).map_or(true, |text| text.lines().count() < 3) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended too soon"
        );
        assert!(start.elapsed() < WALL_LIMIT, "no variant finished");
        sleep(Duration::from_millis(20));
    }
    signal(&child, how);
    let run = wait(child, &args);
    assert_eq!(run.code, Some(130), "{run:?}");
    assert!(run.stderr.contains("variants done"), "{run:?}");
    // The table of the variants done is printed too.
    assert!(run.stdout.contains("min contact force [N]"), "{run:?}");
    no_parts(&out);
    let (header, rows) = read_csv(
        &out.join("sweep.csv"),
        &["status", "finish", "lost_contact"],
    );
    assert_eq!(header[0], "speed_rpm");
    assert!(rows.len() >= 2 && rows.len() < 40, "{} rows", rows.len());
    assert!(rows.iter().all(|row| row[1] == "ok"), "{rows:?}");
    let done = format!("with {} of 40 variants done", rows.len());
    assert!(run.stderr.contains(&done), "{done:?} not in {run:?}");
}

#[test]
fn a_sweep_stopped_by_sigint_keeps_every_finished_variant() {
    stopped_sweep_keeps_its_variants("sigint-sweep", "INT");
}

#[test]
fn a_sweep_stopped_by_sigterm_keeps_every_finished_variant() {
    stopped_sweep_keeps_its_variants("sigterm-sweep", "TERM");
}

/// A tmpfs of `size` mounted at a fresh folder, unmounted when dropped; `None` where this test
/// may not mount one.
struct SmallDisk(PathBuf);

impl SmallDisk {
    fn mount(name: &str, size: &str) -> Option<Self> {
        let dir = scratch(name).join("disk");
        std::fs::create_dir_all(&dir).unwrap();
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&dir)
            .output()
            .is_ok_and(|output| output.status.success());
        if !mounted {
            eprintln!(
                "SKIPPED: cannot mount a tmpfs here (not root?); the full-disk case did not run"
            );
            return None;
        }
        Some(SmallDisk(dir))
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// A sweep of the bouncing follower over `rpm`, one revolution a speed, into `out`.
fn sweep_into(out: &Path, rpm: &str) -> Run {
    nbm(&[
        "sweep",
        &example("bouncing_follower"),
        "--rpm",
        rpm,
        "--revs",
        "1",
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn a_full_disk_is_a_clean_error_that_leaves_no_file_under_its_final_name() {
    let Some(disk) = SmallDisk::mount("full-disk", "64k") else {
        return;
    };
    let out = disk.0.join("simulate");
    let run = nbm(&[
        "simulate",
        &example("camshaft16"),
        "--rpm",
        "600",
        "--revs",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    run.failed("No space left on device");
    assert!(run.stderr.contains("cannot write"), "{run:?}");
    assert!(!out.join("states.csv").exists());
    assert!(!out.join("perturbations.csv").exists());
    no_parts(&out);

    // A disk of one page fills in the middle of the sweep: it stops, prints what it did and
    // names the file.
    let Some(disk) = SmallDisk::mount("filling-disk", "4k") else {
        return;
    };
    let out = disk.0.join("sweep");
    let run = sweep_into(&out, "300:1800:25");
    run.failed("No space left on device");
    assert!(run.stderr.contains("sweep.csv"), "{run:?}");
    let printed = run.stdout.matches(" completed ").count();
    assert!(
        (10..61).contains(&printed),
        "{printed} rows printed: {run:?}"
    );
    assert!(!out.join("sweep.csv").exists());
    no_parts(&out);
    drop(disk);

    // The table fits, the figure does not.
    let Some(disk) = SmallDisk::mount("fuller-disk", "16k") else {
        return;
    };
    let out = disk.0.join("sweep");
    let run = sweep_into(&out, "600:700:100");
    run.failed("No space left on device");
    assert!(run.stderr.contains("resonance.svg"), "{run:?}");
    assert!(!out.join("resonance.svg").exists());
    read_csv(
        &out.join("sweep.csv"),
        &["status", "finish", "lost_contact"],
    );
    no_parts(&out);
}

#[test]
fn a_second_run_into_a_busy_folder_fails_and_leaves_the_first_intact() {
    let out = scratch("busy").join("out");
    let (mut first, args) = long_simulation(&out);
    wait_for(&mut first, &out.join("states.csv.part"), 0);
    let second = nbm(&[
        "simulate",
        &example("bouncing_follower"),
        "--rpm",
        "600",
        "--out",
        out.to_str().unwrap(),
    ]);
    second.failed("another nbm run is writing into");
    signal(&first, "INT");
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let first = wait(first, &refs);
    assert_eq!(first.code, Some(130), "{first:?}");
    // The first run's files, whole, with the 16-BM's 65 coordinates.
    let (header, rows) = read_csv(&out.join("states.csv"), &[]);
    assert_eq!(
        header.iter().filter(|h| h.contains("_dot_")).count(),
        65 + 16
    );
    assert_eq!(rows.len() % 36, 1);
    // Free again once the first has ended.
    nbm(&[
        "simulate",
        &example("bouncing_follower"),
        "--rpm",
        "600",
        "--revs",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ])
    .succeeded();
}

/// The resident memory of a running process, KiB.
fn resident_kib(child: &Child) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn a_long_run_writes_as_it_goes_in_flat_memory() {
    let out = scratch("flat-memory").join("out");
    let (mut child, args) = long_simulation_sampled(&out, 720);
    let part = out.join("states.csv.part");
    wait_for(&mut child, &part, 1 << 20);
    let (early, written_early) = (
        resident_kib(&child),
        std::fs::metadata(&part).unwrap().len(),
    );
    wait_for(&mut child, &part, 16 * written_early);
    let late = resident_kib(&child);
    signal(&child, "INT");
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_eq!(wait(child, &refs).code, Some(130));
    // Sixteen times the samples written (each kept would take a third of its row), within 2 MiB.
    assert!(late < early + 2048, "{early} KiB, then {late} KiB");
}

#[test]
fn more_revolutions_than_the_cap_are_refused() {
    let out = scratch("revolution-cap").join("out");
    let run = nbm(&[
        "simulate",
        &example("bouncing_follower"),
        "--rpm",
        "600",
        "--revs",
        "1e9",
        "--out",
        out.to_str().unwrap(),
    ]);
    run.rejected("must be at most 1000000");
    assert!(!out.exists());
}

#[test]
fn a_simulation_killed_outright_leaves_what_it_flushed() {
    let out = scratch("sigkill-simulate").join("out");
    let (mut child, args) = long_simulation(&out);
    let part = out.join("states.csv.part");
    // A revolution of the 16-BM's rows (262 numbers each) at 36 samples is about 190 kB, and
    // its buffered writes reach the disk as they fill: past 400 kB, one is whole.
    wait_for(&mut child, &part, 400_000);
    signal(&child, "KILL");
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_eq!(wait(child, &refs).code, None);
    // Every revolution flushed is there, whole, under the temporary name only; a row being
    // written when the process died may be cut short.
    assert!(!out.join("states.csv").exists());
    let text = std::fs::read_to_string(&part).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    if !text.ends_with('\n') {
        lines.pop();
    }
    let columns = lines[0].split(',').count();
    assert!(lines.len() > 36, "{} lines", lines.len());
    for line in &lines[1..] {
        let cells: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(cells.len(), columns);
    }
}
