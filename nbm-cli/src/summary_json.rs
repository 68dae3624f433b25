//! summary.json: what a run computed, with what it ran and how, for a program to read
//! (docs/model.md, "summary.json"). Every document has the same head; each command adds its own
//! results.

use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

use serde_json::{json, Map, Value};

use crate::files::{publish_with, Folder};
use crate::model::Descriptor;
use crate::Failure;

/// The schema and its version: a reader checks it before reading further, and a change that
/// renames or removes a field gets a new number.
pub const SCHEMA: &str = "nbm-summary/1";

/// The head of every document: the schema, the command, the version of nbm, the time, and the
/// model (its path, its hash as the design database has it, and its coordinates).
pub fn head(command: &str, descriptor: &Descriptor, coordinates: &[String]) -> Map<String, Value> {
    let mut head = Map::new();
    head.insert("schema".into(), json!(SCHEMA));
    head.insert("command".into(), json!(command));
    head.insert("nbm_version".into(), json!(env!("CARGO_PKG_VERSION")));
    head.insert("created_utc".into(), json!(rfc3339(SystemTime::now())));
    head.insert(
        "model".into(),
        json!({
            "path": descriptor.path,
            "sha256": descriptor.hash(),
            "coordinates": coordinates,
        }),
    );
    head
}

/// Writes `document` to DIR/summary.json (as NAME.part until complete).
pub fn write(folder: &Folder, document: &Map<String, Value>) -> Result<PathBuf, Failure> {
    let path = folder.join("summary.json");
    publish_with(&path, |out| {
        serde_json::to_writer_pretty(&mut *out, document)?;
        std::io::Write::write_all(out, b"\n")
    })?;
    Ok(path)
}

/// `document` as the text a command prints with `--json`.
pub fn text(document: &Map<String, Value>) -> String {
    serde_json::to_string_pretty(document).unwrap_or_default()
}

/// A value as JSON; a number JSON cannot hold (NaN, infinity) becomes null.
pub fn value(of: &impl serde::Serialize) -> Value {
    serde_json::to_value(of).unwrap_or(Value::Null)
}

/// `time` in UTC as RFC 3339, to the second: `2026-12-15T17:42:44Z`.
fn rfc3339(time: SystemTime) -> String {
    let seconds = time
        .duration_since(UNIX_EPOCH)
        .map_or(0, |since| since.as_secs() as i64);
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let (year, month, day) = civil_date(days);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        second_of_day / 3600,
        second_of_day / 60 % 60,
        second_of_day % 60
    )
}

/// The Gregorian date `days` after 1970-01-01 (H. Hinnant's `civil_from_days`): eras of 400
/// years, each of 146 097 days, counted from a year that starts in March so that the leap day
/// comes last.
fn civil_date(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let month_from_march = (5 * day_of_year + 2) / 153;
    let day = (day_of_year - (153 * month_from_march + 2) / 5 + 1) as u32;
    let month = if month_from_march < 10 {
        month_from_march + 3
    } else {
        month_from_march - 9
    } as u32;
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn dates_are_gregorian() {
        assert_eq!(civil_date(0), (1970, 1, 1));
        assert_eq!(civil_date(11_016), (2000, 2, 29));
        assert_eq!(civil_date(19_723), (2024, 1, 1));
        assert_eq!(civil_date(-1), (1969, 12, 31));
        let time = UNIX_EPOCH + Duration::from_secs(1_781_545_364);
        assert_eq!(rfc3339(time), "2026-06-15T17:42:44Z");
    }
}
