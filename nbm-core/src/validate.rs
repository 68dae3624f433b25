//! The DE and MVE rules (docs/model.md, "Descriptor"), and the [`Layout`] of a descriptor that
//! keeps them.
//!
//! Every broken rule is collected (not only the first), each at the most precise [`Site`], with a
//! message that names the entry as the user wrote it (`DE[2][3]`, 0-based like the matrix) and in
//! model terms (row S3, branch 3), says what is wrong and what is allowed.

use crate::error::{DescriptorError, Site};
use crate::layout::{BranchLayout, Layout};
use crate::limits::{MAX_BRANCHES, MAX_DEGREES_OF_FREEDOM, MAX_ELEMENTS_PER_ENTRY};

/// Checks every DE and MVE rule (docs/model.md, "Descriptor") and builds the layout. Collects ALL
/// errors, each with the most precise [`Site`]: `DeEntry` for an entry, `DeRow` for a ragged row,
/// `De` for a wrong number of rows or no branch column; `MveEntry`, `MveRow`, `Mve` likewise.
///
/// ```
/// use nbm_core::validate::validate;
///
/// // Table 1 (e): branch 1 has two main masses, branch 2 a valve on its follower.
/// let layout = validate(&[vec![1, 1, 1], vec![0, 2, 1], vec![0, 0, 1]], None).unwrap();
/// assert_eq!(layout.dof(), 7);
/// assert_eq!(layout.coordinates, ["phi0", "phi1", "phi2", "y1.1", "y1.2", "y2", "z2"]);
///
/// // An additional mass without a main mass to hang on, and a ragged row: both reported.
/// let errors = validate(&[vec![1, 1], vec![0, 0], vec![0, 1, 0]], None).unwrap_err();
/// assert_eq!(errors.len(), 2, "{errors:?}");
/// ```
pub fn validate(de: &[Vec<i64>], mve: Option<&[Vec<i64>]>) -> Result<Layout, Vec<DescriptorError>> {
    let mut errors = Vec::new();
    let shape_ok = check_de(de, &mut errors);
    if let Some(mve) = mve {
        check_mve(mve, de, &mut errors);
    }
    if !shape_ok || !errors.is_empty() {
        return Err(errors);
    }
    // Every entry is a non-negative count here: negative ones were errors above.
    let count = |row: usize, col: usize| de[row][col] as usize;
    let branches = (1..de[0].len())
        .map(|j| {
            let mains = count(1, j);
            let chosen = mve.map_or(0, |mve| mve[2][j] as usize);
            BranchLayout {
                stations: count(0, j),
                mains,
                additionals: count(2, j),
                bending: de.len() == 4 && count(3, j) == 1,
                // 0 (or no MVE) means the last main mass; without main masses there is no
                // additional chain, and 1 keeps the index well-formed.
                anchor: if chosen > 0 { chosen } else { mains.max(1) },
            }
        })
        .collect();
    Ok(Layout::new(branches, de.len() == 4))
}

/// The subsystem a row stands for, as written in messages.
fn subsystem(row: usize) -> String {
    format!("S{}", row + 1)
}

/// `DE[r][c] (S3, branch 2)`: the entry as the user indexes it, and what it means.
fn entry_name(matrix: &str, row: usize, col: usize) -> String {
    if col == 0 {
        format!("{matrix}[{row}][0] ({}, motor column)", subsystem(row))
    } else {
        format!("{matrix}[{row}][{col}] ({}, branch {col})", subsystem(row))
    }
}

/// Checks DE; returns whether its shape (rows, columns) is sound enough to build a layout on.
fn check_de(de: &[Vec<i64>], errors: &mut Vec<DescriptorError>) -> bool {
    let mut shape_ok = true;
    if de.len() != 3 && de.len() != 4 {
        shape_ok = false;
        errors.push(DescriptorError::new(
            Site::De,
            format!(
                "DE has {} row(s); it needs 3 (S1, S2, S3) or 4 (S1, S2, S3, S4 bending)",
                de.len()
            ),
        ));
    }
    let Some(first) = de.first() else {
        return false;
    };
    let columns = first.len();
    if columns < 2 {
        shape_ok = false;
        errors.push(DescriptorError::new(
            Site::De,
            format!(
                "DE has {columns} column(s); it needs the motor column and at least one branch column"
            ),
        ));
    }
    if columns > MAX_BRANCHES + 1 {
        shape_ok = false;
        errors.push(DescriptorError::new(
            Site::De,
            format!(
                "DE has {} branch columns; a descriptor may have at most {MAX_BRANCHES} branches",
                columns - 1
            ),
        ));
    }
    for (row, entries) in de.iter().enumerate().skip(1) {
        if entries.len() != columns {
            shape_ok = false;
            errors.push(DescriptorError::new(
                Site::DeRow(row),
                format!(
                    "DE row {row} ({}) has {} entries but row 0 has {columns}: every row has one \
                     entry per column (the motor, then each branch)",
                    subsystem(row),
                    entries.len()
                ),
            ));
        }
    }
    for (row, entries) in de.iter().enumerate() {
        for (col, &value) in entries.iter().enumerate() {
            if value < 0 {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row, col },
                    format!(
                        "{} is {value}: an entry counts vibratory elements and must be a \
                         non-negative integer",
                        entry_name("DE", row, col)
                    ),
                ));
            } else if value as u64 > MAX_ELEMENTS_PER_ENTRY as u64 {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row, col },
                    format!(
                        "{} is {value}: one DE entry counts at most {MAX_ELEMENTS_PER_ENTRY} \
                         elements",
                        entry_name("DE", row, col)
                    ),
                ));
            }
        }
    }
    // Each entry is capped, but their sum is the model's size: N = 1 + the sum of the branch
    // columns (docs/model.md, "Coordinates").
    let dof = de
        .iter()
        .flat_map(|entries| entries.iter().skip(1))
        .map(|&value| value.clamp(0, MAX_ELEMENTS_PER_ENTRY as i64) as u64)
        .sum::<u64>()
        + 1;
    if dof > MAX_DEGREES_OF_FREEDOM as u64 {
        shape_ok = false;
        errors.push(DescriptorError::new(
            Site::De,
            format!(
                "DE gives the model {dof} degrees of freedom; a model may have at most \
                 {MAX_DEGREES_OF_FREEDOM}"
            ),
        ));
    }
    if de.len() == 3 || de.len() == 4 {
        check_de_columns(de, errors);
    }
    shape_ok
}

/// The per-column rules. Entries that are negative or missing (ragged rows) were reported already
/// and are skipped here, so that one mistake gives one error.
fn check_de_columns(de: &[Vec<i64>], errors: &mut Vec<DescriptorError>) {
    let entry = |row: usize, col: usize| de[row].get(col).copied().filter(|&v| v >= 0);
    for (row, entries) in de.iter().enumerate() {
        let expected = i64::from(row == 0);
        match entries.first() {
            Some(&value) if value >= 0 && value != expected => {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row, col: 0 },
                    format!(
                        "{} is {value} but must be {expected}: column 0 is the motor (S1 station \
                         0), exactly [1, 0, 0] or [1, 0, 0, 0]",
                        entry_name("DE", row, 0)
                    ),
                ));
            }
            _ => {}
        }
    }
    for col in 1..de[0].len() {
        let mains = entry(1, col);
        if let Some(bending) = de.get(3).and_then(|_| entry(3, col)) {
            if bending > 1 {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row: 3, col },
                    format!(
                        "{} is {bending}: a branch has at most one bending station (the shaft \
                         under its cam), so S4 entries are 0 or 1",
                        entry_name("DE", 3, col)
                    ),
                ));
            } else if bending == 1 && mains == Some(0) {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row: 3, col },
                    format!(
                        "{} is 1 but DE[1][{col}] is 0: a bending station sits under a cam, and \
                         only a branch with a main mass (S2) has a cam",
                        entry_name("DE", 3, col)
                    ),
                ));
            }
        }
        match entry(2, col) {
            Some(additionals) if additionals > 0 && mains == Some(0) => {
                errors.push(DescriptorError::new(
                    Site::DeEntry { row: 2, col },
                    format!(
                        "{} is {additionals} but DE[1][{col}] is 0: additional masses hang on a \
                         main mass, so a branch with S3 elements needs at least one S2 element",
                        entry_name("DE", 2, col)
                    ),
                ));
            }
            _ => {}
        }
        if de.iter().all(|row| row.get(col) == Some(&0)) {
            errors.push(DescriptorError::new(
                Site::DeEntry { row: 0, col },
                format!(
                    "DE column {col} (branch {col}) is all zeros: an empty branch; give it at \
                     least one element or remove the column"
                ),
            ));
        }
    }
}

fn check_mve(mve: &[Vec<i64>], de: &[Vec<i64>], errors: &mut Vec<DescriptorError>) {
    if mve.len() != de.len() {
        errors.push(DescriptorError::new(
            Site::Mve,
            format!(
                "MVE has {} rows but DE has {}: MVE has the shape of DE",
                mve.len(),
                de.len()
            ),
        ));
    }
    let columns = de.first().map_or(0, Vec::len);
    for (row, entries) in mve.iter().enumerate() {
        if entries.len() != columns {
            errors.push(DescriptorError::new(
                Site::MveRow(row),
                format!(
                    "MVE row {row} has {} entries but DE has {columns} columns: MVE has the shape \
                     of DE",
                    entries.len()
                ),
            ));
        }
        for (col, &value) in entries.iter().enumerate() {
            if value < 0 {
                errors.push(DescriptorError::new(
                    Site::MveEntry { row, col },
                    format!(
                        "{} is {value}: MVE entries must be non-negative integers",
                        entry_name("MVE", row, col)
                    ),
                ));
            }
        }
    }
    let (Some(anchors), Some(mains), Some(additionals)) = (mve.get(2), de.get(1), de.get(2)) else {
        return;
    };
    for (col, &anchor) in anchors.iter().enumerate() {
        let (Some(&mains), Some(&additionals)) = (mains.get(col), additionals.get(col)) else {
            continue;
        };
        if anchor <= 0 || mains < 0 || additionals < 0 {
            continue;
        }
        let what = if col == 0 {
            "the motor column".to_string()
        } else {
            format!("branch {col}")
        };
        if additionals == 0 {
            errors.push(DescriptorError::new(
                Site::MveEntry { row: 2, col },
                format!(
                    "MVE[2][{col}] is {anchor} but {what} has no additional mass (DE[2][{col}] = \
                     0): it names the main mass an additional chain hangs on, so it must be 0 here"
                ),
            ));
        } else if anchor > mains {
            errors.push(DescriptorError::new(
                Site::MveEntry { row: 2, col },
                format!(
                    "MVE[2][{col}] is {anchor} but {what} has {mains} main mass(es) (DE[1][{col}] \
                     = {mains}): it must be between 1 and {mains}, or 0 for the last one"
                ),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matrix(rows: &[&[i64]]) -> Vec<Vec<i64>> {
        rows.iter().map(|r| r.to_vec()).collect()
    }

    fn sites(errors: &[DescriptorError]) -> Vec<Site> {
        errors.iter().map(|e| e.site.clone()).collect()
    }

    #[test]
    fn table1_descriptors_give_the_papers_dof() {
        let cases: [(&[&[i64]], usize); 5] = [
            (&[&[1, 1, 1], &[0, 1, 1], &[0, 0, 0]], 5),
            (&[&[1, 1, 1], &[0, 1, 1], &[0, 0, 0], &[0, 1, 1]], 7),
            (&[&[1, 1, 1], &[0, 1, 1], &[0, 1, 1]], 7),
            (&[&[1, 1, 1], &[0, 1, 1], &[0, 1, 1], &[0, 1, 1]], 9),
            (&[&[1, 1, 1], &[0, 2, 1], &[0, 0, 1]], 7),
        ];
        for (de, dof) in cases {
            let layout = validate(&matrix(de), None).unwrap();
            assert_eq!(layout.dof(), dof, "{de:?}");
        }
    }

    #[test]
    fn mve_moves_the_anchor_and_zero_means_the_last_main_mass() {
        let de = matrix(&[&[1, 1, 1], &[0, 3, 2], &[0, 1, 1]]);
        let mve = matrix(&[&[0, 0, 0], &[0, 0, 0], &[0, 2, 0]]);
        let layout = validate(&de, Some(&mve)).unwrap();
        assert_eq!(layout.branches[0].anchor, 2);
        assert_eq!(layout.branches[1].anchor, 2);
        assert_eq!(validate(&de, None).unwrap().branches[0].anchor, 3);
    }

    #[test]
    fn every_column_rule_is_reported_at_its_entry_at_once() {
        let de = matrix(&[
            &[2, 1, 0, 1, 0],
            &[0, 1, 0, 0, 0],
            &[0, 0, 1, 0, 0],
            &[1, 2, 0, 1, 0],
        ]);
        let errors = validate(&de, None).unwrap_err();
        assert_eq!(
            sites(&errors),
            [
                Site::DeEntry { row: 0, col: 0 },
                Site::DeEntry { row: 3, col: 0 },
                Site::DeEntry { row: 3, col: 1 },
                Site::DeEntry { row: 2, col: 2 },
                Site::DeEntry { row: 3, col: 3 },
                Site::DeEntry { row: 0, col: 4 },
            ]
        );
        assert!(errors[0]
            .message
            .starts_with("DE[0][0] (S1, motor column) is 2 but must be 1"));
        assert!(errors[2].message.contains("S4 entries are 0 or 1"));
        assert!(errors[3]
            .message
            .contains("additional masses hang on a main mass"));
        assert!(errors[4]
            .message
            .contains("a bending station sits under a cam"));
        assert!(errors[5].message.contains("empty branch"));
    }

    #[test]
    fn shape_errors_name_the_matrix_or_the_row() {
        let two_rows = validate(&matrix(&[&[1, 1], &[0, 1]]), None).unwrap_err();
        assert_eq!(sites(&two_rows), [Site::De]);
        assert!(two_rows[0].message.contains("DE has 2 row(s)"));
        let no_branch = validate(&matrix(&[&[1], &[0], &[0]]), None).unwrap_err();
        assert_eq!(sites(&no_branch), [Site::De]);
        assert!(no_branch[0].message.contains("at least one branch column"));
        assert_eq!(sites(&validate(&[], None).unwrap_err()), [Site::De]);
        let ragged = validate(&matrix(&[&[1, 1], &[0, 1, 1], &[0, 0]]), None).unwrap_err();
        assert_eq!(sites(&ragged), [Site::DeRow(1)]);
        assert!(ragged[0].message.contains("has 3 entries but row 0 has 2"));
    }

    #[test]
    fn a_negative_entry_is_one_error() {
        let errors = validate(&matrix(&[&[1, 1], &[0, -1], &[-2, 0]]), None).unwrap_err();
        assert_eq!(
            sites(&errors),
            [
                Site::DeEntry { row: 1, col: 1 },
                Site::DeEntry { row: 2, col: 0 }
            ]
        );
        assert!(errors[0].message.contains("is -1"));
        assert!(errors[0].message.contains("non-negative integer"));
    }

    #[test]
    fn mve_rules() {
        let de = matrix(&[&[1, 1, 1], &[0, 2, 1], &[0, 1, 0]]);
        let bad = matrix(&[&[0, 0, 0], &[0, 0, -1], &[0, 3, 1]]);
        let errors = validate(&de, Some(&bad)).unwrap_err();
        assert_eq!(
            sites(&errors),
            [
                Site::MveEntry { row: 1, col: 2 },
                Site::MveEntry { row: 2, col: 1 },
                Site::MveEntry { row: 2, col: 2 },
            ]
        );
        assert!(errors[1].message.contains("must be between 1 and 2"));
        assert!(errors[2].message.contains("has no additional mass"));
        let short = matrix(&[&[0, 0, 0], &[0, 0, 0]]);
        assert_eq!(
            sites(&validate(&de, Some(&short)).unwrap_err()),
            [Site::Mve]
        );
        let ragged = matrix(&[&[0, 0, 0], &[0, 0], &[0, 0, 0]]);
        assert_eq!(
            sites(&validate(&de, Some(&ragged)).unwrap_err()),
            [Site::MveRow(1)]
        );
    }
}
