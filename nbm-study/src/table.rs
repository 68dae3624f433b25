//! A study's records as a table, one row per variant: what the Python package turns into a
//! DataFrame, the same for every way the records were made.

use std::collections::{BTreeSet, HashMap};

use crate::study::{as_sweep, Record};

/// One column of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    pub cells: Cells,
}

/// A column's values, one per row. A number a row does not have (a failed variant, a branch
/// without a follower) is NaN; text it does not have is `None`.
#[derive(Clone, Debug, PartialEq)]
pub enum Cells {
    Number(Vec<f64>),
    Integer(Vec<i64>),
    Flag(Vec<bool>),
    Text(Vec<Option<String>>),
}

/// The table of `records`, in their order. Columns: `index`, `rpm`, each parameter overridden
/// (by its path), `status` (`ok` or `failed`), `error`, `finish`, `revolutions`,
/// `speed_fluctuation`, `lost_contact`, `held_on_cam`, `largest_peak` and `largest_peak_branch`,
/// `min_contact` and `min_contact_branch`, `steps`, then for each branch `j` that any record
/// reports: `peak<j>` (normalized by the lift where there is one), `peak<j>_m`, `min_contact<j>`
/// (N), `min_contact<j>_deg`, `leaves<j>_deg` (the cam angle where the follower first leaves) and
/// `separation<j>_rpm`: the speed at which the follower of the row's design (its overrides)
/// leaves its cam over the speeds the records hold for that design, as `Sweep::separation_speeds`
/// finds it (NaN where it keeps contact throughout).
pub fn table(records: &[Record]) -> Vec<Column> {
    let metrics: Vec<_> = records.iter().map(Record::metrics).collect();
    let number = |name: &str, value: &dyn Fn(usize) -> Option<f64>| Column {
        name: name.to_string(),
        cells: Cells::Number(
            (0..records.len())
                .map(|row| value(row).unwrap_or(f64::NAN))
                .collect(),
        ),
    };
    let flag = |name: &str, value: &dyn Fn(usize) -> bool| Column {
        name: name.to_string(),
        cells: Cells::Flag((0..records.len()).map(value).collect()),
    };
    let text = |name: &str, value: &dyn Fn(usize) -> Option<String>| Column {
        name: name.to_string(),
        cells: Cells::Text((0..records.len()).map(value).collect()),
    };
    let integer = |name: &str, value: &dyn Fn(usize) -> i64| Column {
        name: name.to_string(),
        cells: Cells::Integer((0..records.len()).map(value).collect()),
    };

    let mut columns = vec![
        integer("index", &|row| records[row].index as i64),
        number("rpm", &|row| Some(records[row].variant.rpm)),
    ];
    let mut paths: Vec<&str> = Vec::new();
    for record in records {
        for (path, _) in &record.variant.overrides {
            if !paths.contains(&path.as_str()) {
                paths.push(path);
            }
        }
    }
    for path in paths {
        columns.push(number(path, &|row| {
            records[row]
                .variant
                .overrides
                .iter()
                .find(|(p, _)| p == path)
                .map(|&(_, value)| value)
        }));
    }
    columns.extend([
        text("status", &|row| {
            Some(
                if records[row].outcome.is_ok() {
                    "ok"
                } else {
                    "failed"
                }
                .to_string(),
            )
        }),
        text("error", &|row| records[row].outcome.clone().err()),
        text("finish", &|row| {
            metrics[row].as_ref().map(|m| m.finish.to_string())
        }),
        number("revolutions", &|row| {
            metrics[row].as_ref().map(|m| m.revolutions)
        }),
        number("speed_fluctuation", &|row| {
            metrics[row].as_ref().map(|m| m.speed_fluctuation)
        }),
        flag("lost_contact", &|row| {
            metrics[row].as_ref().is_some_and(|m| m.lost_contact)
        }),
        flag("held_on_cam", &|row| {
            metrics[row].as_ref().is_some_and(|m| m.held_on_cam)
        }),
        number("largest_peak", &|row| {
            metrics[row]
                .as_ref()
                .and_then(|m| m.largest_peak())
                .map(|p| p.1)
        }),
        number("largest_peak_branch", &|row| {
            metrics[row]
                .as_ref()
                .and_then(|m| m.largest_peak())
                .map(|p| p.0 as f64)
        }),
        number("min_contact", &|row| {
            metrics[row]
                .as_ref()
                .and_then(|m| m.smallest_contact())
                .map(|c| c.1)
        }),
        number("min_contact_branch", &|row| {
            metrics[row]
                .as_ref()
                .and_then(|m| m.smallest_contact())
                .map(|c| c.0 as f64)
        }),
        integer("steps", &|row| {
            records[row]
                .outcome
                .as_ref()
                .map_or(0, |r| r.stats.steps as i64)
        }),
    ]);
    let branches: BTreeSet<usize> = metrics
        .iter()
        .flatten()
        .flat_map(|m| m.branches.iter().map(|b| b.branch))
        .collect();
    let separation = separation_speeds(records);
    for j in branches {
        let of = |row: usize| {
            metrics[row]
                .as_ref()
                .and_then(|m| m.branches.iter().find(|b| b.branch == j).copied())
        };
        columns.extend([
            number(&format!("peak{j}"), &|row| of(row).and_then(|b| b.peak)),
            number(&format!("peak{j}_m"), &|row| of(row).and_then(|b| b.peak_m)),
            number(&format!("min_contact{j}"), &|row| {
                of(row).and_then(|b| b.min_contact)
            }),
            number(&format!("min_contact{j}_deg"), &|row| {
                of(row).and_then(|b| b.min_contact_deg)
            }),
            number(&format!("leaves{j}_deg"), &|row| {
                of(row).and_then(|b| b.leaves_deg)
            }),
            number(&format!("separation{j}_rpm"), &|row| {
                separation[row]
                    .iter()
                    .find(|(branch, _)| *branch == j)
                    .and_then(|&(_, rpm)| rpm)
            }),
        ]);
    }
    columns
}

/// For each record, the separation speed of each branch over the speeds of its design.
fn separation_speeds(records: &[Record]) -> Vec<Vec<(usize, Option<f64>)>> {
    let mut designs: HashMap<String, Vec<usize>> = HashMap::new();
    for (row, record) in records.iter().enumerate() {
        designs
            .entry(record.variant.overrides_json())
            .or_default()
            .push(row);
    }
    let mut speeds = vec![Vec::new(); records.len()];
    for rows in designs.values() {
        let design: Vec<Record> = rows.iter().map(|&row| records[row].clone()).collect();
        let separation = as_sweep("rpm", &design).separation_speeds();
        for &row in rows {
            speeds[row] = separation.clone();
        }
    }
    speeds
}
