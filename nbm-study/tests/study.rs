//! A study's records against the sweep that runs each variant, their bytes, the design
//! database's resume, and its queries.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use nbm_core::yaml::with_param;
use nbm_runtime::simulate::Duration;
use nbm_runtime::sweep::{run_variant, SweepOptions};
use nbm_runtime::DynamicModel;
use nbm_study::{grid, table, Cells, Database, Query, Record, RunOptions, Study, StudyOptions};

const MODEL: &str = include_str!("../../examples/models/weak_spring.yaml");

/// Two, so that the summaries are of the second revolution, past the unloaded start.
const REVOLUTIONS: f64 = 2.0;

fn study() -> Study {
    let options = StudyOptions {
        duration: Duration::Revolutions(REVOLUTIONS),
        samples_per_revolution: 90,
        ..Default::default()
    };
    Study::new(MODEL, None, options).unwrap()
}

/// 2 masses × 3 speeds, the fastest past the follower's separation.
fn variants() -> Vec<(usize, nbm_study::Variant)> {
    grid(
        &[400.0, 800.0, 1000.0],
        &[("branch.main.mass".to_string(), vec![0.3, 0.45])],
    )
    .unwrap()
    .into_iter()
    .enumerate()
    .collect()
}

fn bytes(records: &[Record]) -> Vec<Vec<u8>> {
    records.iter().map(Record::to_bytes).collect()
}

#[test]
fn a_variant_gives_what_a_sweep_of_its_model_gives() {
    let study = study();
    let (index, variant) = &variants()[4];
    assert_eq!(variant.key(), "rpm=800;branch.main.mass=0.45");
    let record = study.run(*index, variant);
    let text = with_param(MODEL, "branch.main.mass", 0.45).unwrap();
    let model = DynamicModel::from_yaml(&text).unwrap().at_rpm(800.0);
    let options = SweepOptions {
        duration: Duration::Revolutions(REVOLUTIONS),
        samples_per_revolution: 90,
        ..Default::default()
    };
    let direct = run_variant(&model, 800.0, &options).unwrap();
    assert_eq!(record.outcome.as_ref().unwrap(), &direct);
    assert_eq!(Record::from_bytes(&record.to_bytes()).unwrap(), record);
}

#[test]
fn records_are_the_same_to_the_bit_whatever_the_threads_and_the_order() {
    let study = study();
    let all = variants();
    let never = AtomicBool::new(false);
    let one = RunOptions {
        threads: Some(1),
        progress: false,
    };
    let two = RunOptions {
        threads: Some(2),
        progress: false,
    };
    let serial = study.run_all(&all, &one, &never, |_| {}).unwrap();
    let mut reversed: Vec<_> = all.iter().rev().cloned().collect();
    reversed.rotate_left(2);
    let mut parallel = study.run_all(&reversed, &two, &never, |_| {}).unwrap();
    parallel.sort_by_key(|r| r.index);
    assert_eq!(bytes(&serial), bytes(&parallel));
    // The heavier follower at 1000 rpm leaves its cam; the light one at 400 rpm does not.
    let lost = |r: &Record| r.metrics().unwrap().lost_contact;
    assert!(!lost(&serial[0]));
    assert!(lost(&serial[5]));
}

#[test]
fn a_failed_variant_is_a_record_with_its_error() {
    let study = study();
    let bad = grid(&[600.0], &[("branch.main.mass".into(), vec![-1.0])]).unwrap();
    let record = study.run(0, &bad[0]);
    let error = record.outcome.as_ref().unwrap_err();
    assert!(error.contains("mass"), "{error}");
    let columns = table(&[record]);
    let status = columns.iter().find(|c| c.name == "status").unwrap();
    assert_eq!(status.cells, Cells::Text(vec![Some("failed".into())]));
}

#[test]
fn the_table_has_a_row_per_record_and_the_overrides_as_columns() {
    let study = study();
    let all = variants();
    let records: Vec<Record> = all.iter().map(|(i, v)| study.run(*i, v)).collect();
    let columns = table(&records);
    let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(&names[..4], ["index", "rpm", "branch.main.mass", "status"]);
    assert!(names.contains(&"peak1") && names.contains(&"leaves1_deg"));
    let mass = &columns[2].cells;
    assert_eq!(mass, &Cells::Number(vec![0.3, 0.3, 0.3, 0.45, 0.45, 0.45]));
    let min_contact = columns.iter().find(|c| c.name == "min_contact").unwrap();
    let Cells::Number(forces) = &min_contact.cells else {
        panic!("min_contact is a number")
    };
    // Contact forces fall with the speed for each mass.
    assert!(forces[0] > forces[1] && forces[1] > forces[2], "{forces:?}");
}

#[test]
fn a_study_stopped_midway_resumes_with_every_variant_once() {
    let dir = std::env::temp_dir().join(format!("nbm-study-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("study.sqlite");
    let _ = std::fs::remove_file(&path);
    let study = study();
    let all = variants();
    let one = RunOptions {
        threads: Some(1),
        progress: false,
    };

    // The first run is stopped after two variants, as a signal handler stops a sweep.
    let mut db = Database::open(&path).unwrap();
    let run = db.run(&study).unwrap();
    let stop = AtomicBool::new(false);
    let count = AtomicUsize::new(0);
    let db = Mutex::new(db);
    let first = study
        .run_all(&all, &one, &stop, |record| {
            db.lock().unwrap().insert(run, record).unwrap();
            if count.fetch_add(1, Ordering::SeqCst) + 1 == 2 {
                stop.store(true, Ordering::SeqCst);
            }
        })
        .unwrap();
    assert_eq!(first.len(), 2);
    drop(db);

    // Reopened, the database has those two; the rerun runs the other four only and gives
    // every record in grid order, as a run never stopped does.
    let mut db = Database::open(&path).unwrap();
    let grid_variants: Vec<_> = all.iter().map(|(_, v)| v.clone()).collect();
    let resumption = db.resume(&study, &grid_variants).unwrap();
    assert_eq!(resumption.run, run);
    assert_eq!(resumption.kept.len(), 2);
    assert_eq!(resumption.todo.len(), 4);
    let resumed = study
        .run_resumed(resumption, &one, &AtomicBool::new(false), db, |_| {})
        .unwrap();
    assert!(resumed.complete);
    let whole = study
        .run_all(&all, &one, &AtomicBool::new(false), |_| {})
        .unwrap();
    assert_eq!(bytes(&resumed.records), bytes(&whole));
    // A record inserted twice stays once.
    let mut db = Database::open(&path).unwrap();
    db.insert(run, &whole[5]).unwrap();
    assert_eq!(db.done(run).unwrap().len(), 6);
    assert!(db.resume(&study, &grid_variants).unwrap().todo.is_empty());

    // Another study (other options) is another run.
    let other = Study::new(
        MODEL,
        None,
        StudyOptions {
            rtol: 1e-7,
            ..*study.options()
        },
    )
    .unwrap();
    assert_ne!(db.run(&other).unwrap(), run);

    // The best variants: the smallest peak with a contact force of at least 50 N.
    let best = db
        .best(&Query {
            run: Some(run),
            by: "largest_peak".into(),
            largest: false,
            conditions: vec!["min_contact >= 50".into()],
            limit: 10,
        })
        .unwrap();
    assert!(!best.is_empty() && best.len() < 6);
    assert!(best.windows(2).all(|w| w[0].value <= w[1].value));
    assert!(best.iter().all(|r| r.min_contact >= 50.0));
    let every_kept: Vec<f64> = whole
        .iter()
        .filter_map(Record::metrics)
        .filter(|m| m.smallest_contact().is_some_and(|c| c.1 >= 50.0))
        .filter_map(|m| m.largest_peak().map(|p| p.1))
        .collect();
    assert_eq!(best.len(), every_kept.len());
    let smallest = every_kept.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(best[0].value, smallest);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A study of examples/models/measured_lift.yaml, whose cam is a lift table file.
fn measured_lift_study(folder: &std::path::Path) -> Result<Study, nbm_runtime::LoadError> {
    let text = std::fs::read_to_string(folder.join("measured_lift.yaml")).unwrap();
    let options = StudyOptions {
        duration: Duration::Revolutions(REVOLUTIONS),
        samples_per_revolution: 90,
        ..Default::default()
    };
    Study::in_folder(&text, folder, None, options)
}

#[test]
fn a_study_carries_its_lift_tables_to_wherever_its_variants_run() {
    let folder = std::env::temp_dir().join(format!("nbm-study-lift-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/models");
    for file in ["measured_lift.yaml", "measured_lift.csv"] {
        std::fs::copy(examples.join(file), folder.join(file)).unwrap();
    }
    let study = measured_lift_study(&folder).unwrap();
    assert_eq!(study.lift_tables().len(), 1);
    let variant = grid(&[900.0], &[("branch.main.mass".to_string(), vec![0.35])]).unwrap();
    let here = study.run(0, &variant[0]);
    assert!(here.outcome.is_ok(), "{:?}", here.outcome);

    // A worker rebuilds the study from its parts with the files gone, and gets the same record.
    let text = study.text().to_string();
    let tables = study.lift_tables().clone();
    std::fs::remove_dir_all(&folder).unwrap();
    let options = *study.options();
    let elsewhere = Study::with_lift_tables(&text, Some(&folder), tables, None, options).unwrap();
    assert_eq!(elsewhere.model_hash(), study.model_hash());
    assert_eq!(elsewhere.run(0, &variant[0]).to_bytes(), here.to_bytes());

    // The hash covers the table: another reading is another model.
    let mut other = study.lift_tables().clone();
    let csv = other.values_mut().next().unwrap();
    let reading = csv.replacen("\n0, -0.02\n", "\n0, -0.03\n", 1);
    assert_ne!(*csv, reading, "the first reading changed");
    *csv = reading;
    let changed = Study::with_lift_tables(&text, Some(&folder), other, None, options).unwrap();
    assert_ne!(changed.model_hash(), study.model_hash());

    // Given as text, the descriptor cannot name a file.
    let error = Study::new(&text, None, options).unwrap_err().to_string();
    assert!(error.contains("given as text"), "{error}");
}
