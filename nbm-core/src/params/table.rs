//! A cam's lift table file (`table: { file, angle, lift, smoothing }`, docs/model.md, "Position
//! functions"): read beside the descriptor, parsed into points in SI units, and checked by the
//! rules of [`LiftPoints`], each error naming the cam's key, and the file's line (and column)
//! where there is one.

use std::collections::BTreeSet;
use std::path::{Path as FilePath, PathBuf};

use crate::file::{read_lift_table, ReadProblem};
use crate::lift::{LiftPoints, Smoothing, MIN_KNOTS};
use crate::limits::{self, MAX_DESCRIPTOR_BYTES, MAX_TABLE_POINTS};
use crate::values::PositionLaw;

use super::ranges::shown;
use super::resolve::{join, named, Path, Resolver};
use super::spec::{ParamsSpec, TableFileSpec, TableSpec};

/// The angle units of a lift table file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AngleUnit {
    Degrees,
    Radians,
}

impl AngleUnit {
    const ALL: [AngleUnit; 2] = [AngleUnit::Degrees, AngleUnit::Radians];

    fn as_str(self) -> &'static str {
        match self {
            AngleUnit::Degrees => "deg",
            AngleUnit::Radians => "rad",
        }
    }

    fn radians(self, angle: f64) -> f64 {
        match self {
            AngleUnit::Degrees => angle.to_radians(),
            AngleUnit::Radians => angle,
        }
    }
}

/// The lift units of a lift table file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LiftUnit {
    Metres,
    Millimetres,
}

impl LiftUnit {
    const ALL: [LiftUnit; 2] = [LiftUnit::Metres, LiftUnit::Millimetres];

    fn as_str(self) -> &'static str {
        match self {
            LiftUnit::Metres => "m",
            LiftUnit::Millimetres => "mm",
        }
    }

    fn metres(self, lift: f64) -> f64 {
        match self {
            LiftUnit::Metres => lift,
            LiftUnit::Millimetres => lift / 1000.0,
        }
    }
}

/// A problem at a line (1-based) of a lift table file, and at a column (1-based, in characters)
/// where it is about one number.
#[derive(Clone, Debug, PartialEq)]
struct LineError {
    line: usize,
    column: Option<usize>,
    message: String,
}

/// A lift table file's points as written, with the line each is on.
#[derive(Clone, Debug, Default, PartialEq)]
struct Rows {
    lines: Vec<usize>,
    angles: Vec<f64>,
    lifts: Vec<f64>,
}

/// The points of a lift table file's text: a line holds an angle and a lift separated by a comma,
/// a tab or spaces; a blank line, or one starting with `#`, is skipped, and so is a first line
/// that is not numbers (a header). At most [`MAX_TABLE_POINTS`] points.
fn parse_lift_table(text: &str) -> Result<Rows, LineError> {
    let mut rows = Rows::default();
    let mut header_allowed = true;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let content = line.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let fields = fields(line);
        let numbers: Vec<Result<f64, usize>> = fields
            .iter()
            .map(|&(column, field)| field.parse::<f64>().map_err(|_| column))
            .collect();
        if std::mem::take(&mut header_allowed) && numbers.iter().any(Result::is_err) {
            continue;
        }
        let at = |column: usize, message: String| LineError {
            line: number,
            column: Some(column),
            message,
        };
        if fields.len() != 2 {
            let found = match fields.len() {
                1 => "one value",
                _ => "more than two values",
            };
            return Err(LineError {
                line: number,
                column: fields.get(2).map(|&(column, _)| column),
                message: format!(
                    "{found}; a line holds two, the angle and the lift, separated by a comma, a \
                     tab or spaces"
                ),
            });
        }
        let mut values = [0.0; 2];
        for ((value, number), (&(column, field), what)) in values
            .iter_mut()
            .zip(numbers)
            .zip(fields.iter().zip(["angle", "lift"]))
        {
            *value = match number {
                Ok(v) if v.is_finite() => v,
                Ok(_) => return Err(at(column, format!("the {what} `{field}` is not finite"))),
                Err(column) => {
                    return Err(at(column, format!("the {what} `{field}` is not a number")))
                }
            };
        }
        if rows.angles.len() == MAX_TABLE_POINTS {
            return Err(LineError {
                line: number,
                column: None,
                message: format!(
                    "more than {MAX_TABLE_POINTS} points: a lift table has at most \
                     {MAX_TABLE_POINTS} (docs/model.md, \"Limits\")"
                ),
            });
        }
        rows.lines.push(number);
        rows.angles.push(values[0]);
        rows.lifts.push(values[1]);
    }
    Ok(rows)
}

/// The first three fields of a line (a third is already one too many) with their 1-based
/// columns: split at commas where it has one, else at tabs and spaces.
fn fields(line: &str) -> Vec<(usize, &str)> {
    // Every field is a slice of `line`, so its offset in it is where it starts.
    let column = |field: &str| {
        let offset = field.as_ptr() as usize - line.as_ptr() as usize;
        line[..offset].chars().count() + 1
    };
    let split: Vec<&str> = if line.contains(',') {
        line.split(',').map(str::trim).take(3).collect()
    } else {
        line.split_whitespace().take(3).collect()
    };
    split
        .into_iter()
        .map(|field| (column(field), field))
        .collect()
}

/// The lift table files a `params` mapping names, as paths from `folder`, each once (the
/// files the macro tracks).
pub fn lift_table_files(spec: &ParamsSpec, folder: &FilePath) -> Vec<PathBuf> {
    let branches = spec.branch.iter().chain(spec.branches.values());
    let files: BTreeSet<PathBuf> = branches
        .filter_map(|branch| match &branch.cam.as_ref()?.table {
            Some(TableSpec::File(TableFileSpec {
                file: Some(file), ..
            })) => Some(folder.join(file)),
            _ => None,
        })
        .collect();
    files.into_iter().collect()
}

impl Resolver<'_> {
    /// The measured lift points of a `table: { file, … }` at `path`, read once however many
    /// branches it applies to.
    pub(super) fn lift_table(&mut self, table: &TableFileSpec, path: &Path) -> Option<PositionLaw> {
        if let Some(law) = self.lift_tables.get(path) {
            return law.clone();
        }
        let law = self.read_lift_table(table, path);
        self.lift_tables.insert(path.clone(), law.clone());
        law
    }

    fn read_lift_table(&mut self, table: &TableFileSpec, path: &Path) -> Option<PositionLaw> {
        let name = path.join(".");
        let angle = self.unit(
            table.angle.as_deref(),
            path,
            "angle",
            &AngleUnit::ALL,
            AngleUnit::as_str,
        );
        let lift = self.unit(
            table.lift.as_deref(),
            path,
            "lift",
            &LiftUnit::ALL,
            LiftUnit::as_str,
        );
        let smoothing = self.smoothing(table, path);
        let file_path = join(path, &["file"]);
        let Some(file) = &table.file else {
            self.missing(file_path, format!("`{name}`: `file` is not given"));
            return None;
        };
        let (angle, lift, smoothing) = (angle?, lift?, smoothing?);
        // Text has no folder, and reading any file it names (an absolute path) would let
        // whoever writes the text read that file back through the messages.
        let Some(folder) = self.folder else {
            self.invalid(
                file_path,
                format!(
                    "`{name}`: the lift table `{file}` is relative to the descriptor's folder, \
                     but the descriptor was given as text: load it from its file (a path) \
                     instead"
                ),
            );
            return None;
        };
        let full = folder.join(file);
        let text = match read_lift_table(&full) {
            Ok(text) => text,
            Err(error) => {
                let problem = match &error.problem {
                    ReadProblem::NotAFile(kind) => format!("it is {kind}, not a regular file"),
                    ReadProblem::NotUtf8 => "it is not UTF-8 text".to_string(),
                    ReadProblem::TooLarge { size } => format!(
                        "it has {size} bytes or more; a lift table has at most \
                         {MAX_DESCRIPTOR_BYTES} bytes"
                    ),
                    ReadProblem::Io(error) => error.to_string(),
                };
                self.invalid(
                    file_path,
                    format!(
                        "`{name}`: cannot read the lift table {}: {problem}",
                        full.display()
                    ),
                );
                return None;
            }
        };
        let at_line = |r: &mut Self, line: usize, column: Option<usize>, message: String| {
            let place = match column {
                Some(column) => format!("{file}:{line}:{column}"),
                None => format!("{file}:{line}"),
            };
            r.invalid(
                join(path, &["file"]),
                format!("`{name}`: {place}: {message}"),
            );
        };
        let rows = match parse_lift_table(&text) {
            Ok(rows) => rows,
            Err(error) => {
                at_line(self, error.line, error.column, error.message);
                return None;
            }
        };
        let points = LiftPoints {
            angles: rows.angles.iter().map(|&a| angle.radians(a)).collect(),
            lifts: rows.lifts.iter().map(|&y| lift.metres(y)).collect(),
            smoothing,
        };
        if let Some(k) = points
            .lifts
            .iter()
            .position(|&y| !limits::POSITION.contains(y))
        {
            let message = format!(
                "the lift {} m is beyond ±{} m (docs/model.md, \"Limits\"); if it is in \
                 millimetres, say `lift: mm`",
                shown(points.lifts[k]),
                shown(limits::POSITION.max)
            );
            at_line(self, rows.lines[k], None, message);
            return None;
        }
        if let Err(error) = points.checked() {
            match error.point.and_then(|k| rows.lines.get(k)) {
                Some(&line) => at_line(self, line, None, error.to_string()),
                None => self.invalid(file_path, format!("`{name}`: {file}: {error}")),
            }
            return None;
        }
        Some(PositionLaw::Points(points))
    }

    /// A unit key of a lift table (`angle`, `lift`): the first of `all` when not given.
    fn unit<T: Copy>(
        &mut self,
        given: Option<&str>,
        path: &Path,
        key: &str,
        all: &[T],
        as_str: fn(T) -> &'static str,
    ) -> Option<T> {
        let Some(given) = given else {
            return all.first().copied();
        };
        named(all, given, as_str)
            .map_err(|units| {
                self.invalid(
                    join(path, &[key]),
                    format!(
                        "`{}`: unknown {key} unit `{given}`; the units are {units}",
                        path.join(".")
                    ),
                )
            })
            .ok()
    }

    /// `smoothing: { knots }`: Some(None) when not given.
    fn smoothing(&mut self, table: &TableFileSpec, path: &Path) -> Option<Option<Smoothing>> {
        let Some(smoothing) = &table.smoothing else {
            return Some(None);
        };
        let knots_path = join(path, &["smoothing", "knots"]);
        let Some(knots) = smoothing.knots else {
            self.missing(
                knots_path,
                format!("`{}`: `knots` is not given", path.join(".")),
            );
            return None;
        };
        match usize::try_from(knots) {
            Ok(knots) if (MIN_KNOTS..=MAX_TABLE_POINTS).contains(&knots) => {
                Some(Some(Smoothing { knots }))
            }
            _ => {
                self.invalid(
                    knots_path,
                    format!(
                        "`{}`: smoothing with {knots} knots: the knots are a count from \
                         {MIN_KNOTS} to {MAX_TABLE_POINTS}",
                        path.join(".")
                    ),
                );
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lift_table_is_two_numbers_a_line_after_an_optional_header() {
        let text = "angle\tlift\r\n# measured 2026\n\n0\t0.5\n  90  1.5 \n180,2.5\r\n270 , 1e-1\n";
        let rows = parse_lift_table(text).unwrap();
        assert_eq!(rows.lines, [4, 5, 6, 7]);
        assert_eq!(rows.angles, [0.0, 90.0, 180.0, 270.0]);
        assert_eq!(rows.lifts, [0.5, 1.5, 2.5, 0.1]);
        // Only the first line may be a header.
        let error = parse_lift_table("angle lift\n0 0\nangle lift\n").unwrap_err();
        assert_eq!((error.line, error.column), (3, Some(1)));
        assert_eq!(error.message, "the angle `angle` is not a number");
        let error = parse_lift_table("0 0\n1\n").unwrap_err();
        assert_eq!((error.line, error.column), (2, None));
        assert!(error.message.starts_with("one value; a line holds two"));
        // A line of many values is read no further than its third.
        let many = format!("0 0\n{}\n", "1,".repeat(1_000_000));
        let error = parse_lift_table(&many).unwrap_err();
        assert_eq!((error.line, error.column), (2, Some(5)));
        assert!(error.message.starts_with("more than two values"));
        assert!(parse_lift_table("").unwrap().angles.is_empty());
    }

    #[test]
    fn a_lift_table_has_at_most_the_cap_of_points() {
        let text: String = (0..=MAX_TABLE_POINTS).map(|k| format!("{k} 0\n")).collect();
        let error = parse_lift_table(&text).unwrap_err();
        assert_eq!(error.line, MAX_TABLE_POINTS + 1);
        assert!(error.message.starts_with("more than 100000 points"));
    }
}
