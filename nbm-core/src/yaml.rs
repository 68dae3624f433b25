//! YAML front end: text → [`Layout`] and [`ResolvedParams`], every error with
//! its line and column.
//!
//! The YAML crate (yaml_serde, the YAML organization's maintained fork of the archived
//! serde_yaml) positions syntax and type errors itself. Errors found later (DE rules, parameter
//! resolution) carry a [`Site`], a path into the document; its position comes from the YAML crate
//! too: a probe (a `DeserializeSeed`) walks the document along the path and fails at the node it
//! reaches, and the YAML crate marks a failure inside a `Deserialize` impl with the position of the
//! node being read. So there is one parser, and positions agree with those of type errors by construction.
//!
//! This is the only module that names the YAML crate: swapping it for another fork of
//! serde_yaml is the `use` below.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use yaml_serde as yaml;

use crate::error::{DescriptorError, Site};
use crate::ir::ContactStructure;
use crate::layout::Layout;
use crate::limits::{MAX_DESCRIPTOR_BYTES, MAX_REPORTED_ERRORS};
use crate::params::{
    contact_structure, lift_table_files, resolve, resolve_in, ParamsSpec, ResolveError,
};
use crate::prescan::prescan;
use crate::validate::validate;
use crate::values::ResolvedParams;

/// A problem in a YAML descriptor at a 1-based line and column (line and column 0 only when the
/// position is truly unknown).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct SourceError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// What a descriptor's `params` amount to.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamsState {
    /// No `params` key.
    Absent,
    /// Some values are not given (each error names one); they may be supplied at run time.
    Incomplete(Vec<SourceError>),
    /// Boxed: every record of the model, next to variants of a few words.
    Complete(Box<ResolvedParams>),
}

/// A loaded, valid descriptor.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    pub layout: Layout,
    /// The contact law of each cam and whether its branch is seated, in cam order (bilateral and
    /// unseated where `params` says nothing).
    pub contacts: ContactStructure,
    pub params: ParamsState,
    /// The lift table files `params` names (`table: { file }`), from the descriptor's folder:
    /// what, besides the descriptor, the model is made of.
    pub lift_tables: Vec<PathBuf>,
}

/// Parses a whole descriptor (keys `de` (required), `mve`, `params`), validates DE/MVE and
/// resolves params. Missing parameter values make `params` [`ParamsState::Incomplete`] (the user
/// may supply them at run time); syntax errors, wrong types, unknown keys, DE/MVE rule violations
/// and invalid params are `Err`, with every error found, sorted by position.
///
/// A descriptor given as text has no folder to read a lift table file from: naming one is an
/// error here, and [`load_in`] reads it.
pub fn load(src: &str) -> Result<Loaded, Vec<SourceError>> {
    load_in(src, None)
}

/// [`load`] for a descriptor in `folder` (the folder of its file; None for text), from which its
/// lift table files are read.
pub fn load_in(src: &str, folder: Option<&Path>) -> Result<Loaded, Vec<SourceError>> {
    let src = checked_text(src)?;
    // serde stops at the first error, so the top-level keys, the matrices and `params` are read
    // in separate passes: an error in one part does not hide those of another. A syntax error
    // stops every pass alike, so it is reported once, by the first.
    let keys = yaml::from_str::<TopKeys>(src).map_err(|e| vec![source_error(&e)])?;
    let mut errors = Report::new(src);
    // A repeated key is located at its first occurrence: report it once.
    let mut unknown: BTreeSet<&String> = BTreeSet::new();
    for key in &keys.0 {
        if !DESCRIPTOR_KEYS.contains(&key.as_str()) && unknown.insert(key) {
            errors.at_path(
                std::slice::from_ref(key),
                format!("unknown field `{key}`, expected one of `de`, `mve`, `params`"),
            );
        }
    }
    let matrices = yaml::from_str::<Matrices>(src)
        .map_err(|e| errors.push(source_error(&e)))
        .ok();
    let params = yaml::from_str::<ParamsOnly>(src)
        .map_err(|e| errors.push(source_error(&e)))
        .ok()
        .and_then(|p| p.params);

    let (de, mve) = match matrices {
        Some(Matrices { de: Some(de), mve }) => (Some(de.0), mve.map(|m| m.0)),
        Some(Matrices { de: None, .. }) => {
            errors.push(SourceError {
                line: 1,
                column: 1,
                message: "the descriptor has no `de`: the DE matrix is required (rows S1, S2, \
                          S3 and optionally S4; columns the motor, then branch 1..n)"
                    .to_string(),
            });
            (None, None)
        }
        None => (None, None),
    };
    let layout = de.as_ref().and_then(|de| {
        validate(de, mve.as_deref())
            .map_err(|e| e.iter().for_each(|e| errors.at_site(e, PARAMS_KEY)))
            .ok()
    });
    let state = match (&params, &layout) {
        (Some(spec), Some(layout)) => match resolve_in(spec, layout, folder) {
            Ok(resolved) => ParamsState::Complete(Box::new(resolved)),
            Err(ResolveError { missing, invalid }) => {
                invalid.iter().for_each(|e| errors.at_site(e, PARAMS_KEY));
                let mut unset = Report::new(src);
                missing.iter().for_each(|e| unset.at_site(e, PARAMS_KEY));
                ParamsState::Incomplete(unset.finish())
            }
        },
        _ => ParamsState::Absent,
    };
    // A `contact` naming no law is among `resolve`'s errors.
    let contacts = layout.as_ref().and_then(|layout| {
        contact_structure(params.as_ref().unwrap_or(&ParamsSpec::default()), layout)
    });
    match (de, layout, contacts) {
        (Some(_), Some(layout), Some(contacts)) if errors.is_empty() => Ok(Loaded {
            layout,
            contacts,
            params: state,
            lift_tables: params.as_ref().map_or_else(Vec::new, |spec| {
                lift_table_files(spec, folder.unwrap_or(Path::new("")))
            }),
        }),
        _ => Err(errors.finish()),
    }
}

/// Errors as they are found, each located in the text, up to [`MAX_REPORTED_ERRORS`]: locating
/// one reads the document again, so locating every one of a huge descriptor's errors would make
/// loading quadratic, and nobody reads more. The rest are counted.
struct Report<'s> {
    src: &'s str,
    errors: Vec<SourceError>,
    left_out: usize,
}

impl<'s> Report<'s> {
    fn new(src: &'s str) -> Report<'s> {
        Report {
            src,
            errors: Vec::new(),
            left_out: 0,
        }
    }

    fn room(&mut self) -> bool {
        let room = self.errors.len() < MAX_REPORTED_ERRORS;
        if !room {
            self.left_out += 1;
        }
        room
    }

    fn push(&mut self, error: SourceError) {
        if self.room() {
            self.errors.push(error);
        }
    }

    fn at_site(&mut self, error: &DescriptorError, params: &[&str]) {
        if self.room() {
            self.errors.push(at_site(self.src, error, params));
        }
    }

    fn at_path(&mut self, path: &[String], message: String) {
        if self.room() {
            let (line, column) = locate(self.src, path);
            self.errors.push(SourceError {
                line,
                column,
                message,
            });
        }
    }

    fn is_empty(&self) -> bool {
        self.errors.is_empty()
    }

    /// The errors by position, then how many were left out, at the last one's position.
    fn finish(self) -> Vec<SourceError> {
        let mut errors = sorted(self.errors);
        if let (Some(last), true) = (errors.last(), self.left_out > 0) {
            let more = SourceError {
                line: last.line,
                column: last.column,
                message: format!(
                    "{} more error(s) not shown: at most {MAX_REPORTED_ERRORS} are reported",
                    self.left_out
                ),
            };
            errors.push(more);
        }
        errors
    }
}

/// Parameters for an already-known layout, from either a bare `params` mapping or a whole
/// descriptor (recognised by a top-level `de` key; its DE/MVE must then describe the same
/// layout). Missing values are errors here.
pub fn load_params(src: &str, layout: &Layout) -> Result<ResolvedParams, Vec<SourceError>> {
    let src = checked_text(src)?;
    let keys = yaml::from_str::<TopKeys>(src).map_err(|e| vec![source_error(&e)])?;
    if !keys.0.iter().any(|key| key == "de") {
        let spec: ParamsSpec = yaml::from_str(src).map_err(|e| vec![source_error(&e)])?;
        return resolve(&spec, layout).map_err(|ResolveError { missing, invalid }| {
            let mut errors = Report::new(src);
            missing
                .iter()
                .chain(&invalid)
                .for_each(|e| errors.at_site(e, &[]));
            errors.finish()
        });
    }
    let loaded = load(src)?;
    if loaded.layout != *layout {
        let error = DescriptorError::new(Site::De, mismatch(&loaded.layout, layout));
        return Err(vec![at_site(src, &error, PARAMS_KEY)]);
    }
    match loaded.params {
        ParamsState::Complete(params) => Ok(*params),
        ParamsState::Incomplete(missing) => Err(missing),
        ParamsState::Absent => Err(vec![SourceError {
            line: 1,
            column: 1,
            message: "the descriptor has no `params`".to_string(),
        }]),
    }
}

/// `src` without a leading byte order mark (the parser would take it for a second document),
/// once it is known to be no larger than [`MAX_DESCRIPTOR_BYTES`] and free of what
/// [`prescan`] rejects.
fn checked_text(src: &str) -> Result<&str, Vec<SourceError>> {
    if src.len() > MAX_DESCRIPTOR_BYTES {
        return Err(vec![SourceError {
            line: 1,
            column: 1,
            message: format!(
                "the descriptor has {} bytes; it may have at most {MAX_DESCRIPTOR_BYTES}",
                src.len()
            ),
        }]);
    }
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let errors = prescan(src);
    if errors.is_empty() {
        Ok(src)
    } else {
        Err(errors)
    }
}

fn mismatch(found: &Layout, expected: &Layout) -> String {
    if found.coordinates == expected.coordinates {
        return "the descriptor's DE/MVE describe a different model than the one the parameters \
                are for: the same coordinates, but the additional chains hang on other main \
                masses (MVE)"
            .to_string();
    }
    format!(
        "the descriptor's DE/MVE describe a different model than the one the parameters are for: \
         N = {} ({}) instead of N = {} ({})",
        found.dof(),
        found.coordinates.join(", "),
        expected.dof(),
        expected.coordinates.join(", ")
    )
}

/// The keys of a whole descriptor.
const DESCRIPTOR_KEYS: &[&str] = &["de", "mve", "params"];

/// Where `params` sits in a whole descriptor.
const PARAMS_KEY: &[&str] = &["params"];

/// Why a parameter cannot be set by its path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// The descriptor is not YAML, or not a mapping.
    #[error("{0}")]
    Source(SourceError),
    /// The path leads nowhere a number can go.
    #[error("`{path}`: {reason}")]
    Path { path: String, reason: String },
}

/// The descriptor `source` with one parameter set to `value`, as YAML text: `path` names it by
/// its keys under `params`, dot-separated (`branch.main.mass`, `branches.3.cam.phase_deg`,
/// `motor.drive.linear.torque`); a number names a branch under `branches` and an entry of a
/// list (`branch.main.0.mass`, the first main mass where `main` is a list). Mappings on the way
/// that are not written yet are made, so an override can start a branch of its own. Whether the
/// result is a valid descriptor is for [`load`] to say.
pub fn with_param(source: &str, path: &str, value: f64) -> Result<String, OverrideError> {
    let path_error = |reason: String| OverrideError::Path {
        path: path.to_string(),
        reason,
    };
    let source =
        checked_text(source).map_err(|mut errors| OverrideError::Source(errors.remove(0)))?;
    let mut document: yaml::Value =
        yaml::from_str(source).map_err(|e| OverrideError::Source(source_error(&e)))?;
    if !document.is_mapping() {
        return Err(path_error("the descriptor is not a mapping".to_string()));
    }
    let keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|key| key.is_empty()) {
        return Err(path_error(
            "expected keys separated by dots, such as `branch.main.mass`".to_string(),
        ));
    }
    let mut node = &mut document;
    for key in PARAMS_KEY.iter().chain(&keys) {
        node = match node {
            yaml::Value::Mapping(mapping) => {
                // `branches` keys are branch numbers: YAML integers, as the schema reads them.
                let key = match key.parse::<u64>() {
                    Ok(number) => yaml::Value::from(number),
                    Err(_) => yaml::Value::from(*key),
                };
                mapping
                    .entry(key)
                    .or_insert_with(|| yaml::Value::Mapping(yaml::Mapping::new()))
            }
            yaml::Value::Sequence(list) => {
                let entries = list.len();
                key.parse::<usize>()
                    .ok()
                    .and_then(|index| list.get_mut(index))
                    .ok_or_else(|| {
                        path_error(format!(
                            "`{key}` is not an entry of a list of {entries} (counted from 0)"
                        ))
                    })?
            }
            _ => {
                return Err(path_error(format!(
                    "`{key}` is below a value, not a mapping"
                )))
            }
        };
    }
    *node = yaml::Value::from(value);
    yaml::to_string(&document).map_err(|e| path_error(e.to_string()))
}

/// The top-level keys of a document, in order.
struct TopKeys(Vec<String>);

impl<'de> Deserialize<'de> for TopKeys {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TopKeysVisitor;
        impl<'de> Visitor<'de> for TopKeysVisitor {
            type Value = TopKeys;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a descriptor mapping (keys `de`, `mve`, `params`)")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TopKeys, A::Error> {
                let mut keys = Vec::new();
                while let Some(key) = map.next_key_seed(Key { fail_on: None })? {
                    map.next_value::<IgnoredAny>()?;
                    keys.push(key);
                }
                Ok(TopKeys(keys))
            }
            // An empty document (reported as having no `de`); an explicit null is not a mapping.
            fn visit_none<E: de::Error>(self) -> Result<TopKeys, E> {
                Ok(TopKeys(Vec::new()))
            }
        }
        deserializer.deserialize_any(TopKeysVisitor)
    }
}

/// The matrices (other keys ignored).
#[derive(Deserialize)]
struct Matrices {
    de: Option<Matrix>,
    mve: Option<Matrix>,
}

/// `params` (other keys ignored).
#[derive(Deserialize)]
struct ParamsOnly {
    params: Option<ParamsSpec>,
}

/// DE or MVE as written. Entries stay signed so that a negative one is reported by the rule it
/// breaks; the visitors exist for messages in descriptor terms rather than Rust types.
struct Matrix(Vec<Vec<i64>>);

struct Row(Vec<i64>);

struct Count(i64);

impl<'de> Deserialize<'de> for Matrix {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MatrixVisitor;
        impl<'de> Visitor<'de> for MatrixVisitor {
            type Value = Matrix;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a matrix: a list of rows, e.g. [[1, 1, 1], [0, 1, 1], [0, 0, 0]]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Matrix, A::Error> {
                let mut rows = Vec::new();
                while let Some(Row(row)) = seq.next_element()? {
                    rows.push(row);
                }
                Ok(Matrix(rows))
            }
        }
        deserializer.deserialize_seq(MatrixVisitor)
    }
}

impl<'de> Deserialize<'de> for Row {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RowVisitor;
        impl<'de> Visitor<'de> for RowVisitor {
            type Value = Row;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a row: a list of integers, e.g. [1, 1, 1]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Row, A::Error> {
                let mut entries = Vec::new();
                while let Some(Count(entry)) = seq.next_element()? {
                    entries.push(entry);
                }
                Ok(Row(entries))
            }
        }
        deserializer.deserialize_seq(RowVisitor)
    }
}

impl<'de> Deserialize<'de> for Count {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct CountVisitor;
        impl<'de> Visitor<'de> for CountVisitor {
            type Value = Count;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an integer (a number of elements)")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Count, E> {
                Ok(Count(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Count, E> {
                i64::try_from(v)
                    .map(Count)
                    .map_err(|_| E::invalid_value(de::Unexpected::Unsigned(v), &self))
            }
            // serde would say "invalid type: floating point `1000000000`", which hides that the
            // number was written as 1e9 and that only the notation is wrong.
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Count, E> {
                let written = if v.fract() == 0.0 && v.abs() >= 1e6 {
                    format!("{v:e}")
                } else {
                    v.to_string()
                };
                Err(E::custom(format!(
                    "a count must be an integer like 2, not {written}"
                )))
            }
        }
        // `any` rather than `i64`, so that a float reaches `visit_f64` and its message.
        deserializer.deserialize_any(CountVisitor)
    }
}

/// How many steps of `path` the document has: map keys match by their text, list entries by
/// their decimal index.
struct Depth<'p>(&'p [String]);

/// Fails at the end of a path the document has: at the key for a map key (the key names what
/// is wrong, and a block mapping's own position would be its first child), at the entry for a
/// list index, at the root for an empty path.
struct Probe<'p>(&'p [String]);

/// Reads a scalar map key as text; fails at the key instead when it is `fail_on` (so that the
/// failure carries the key's position).
struct Key<'k> {
    fail_on: Option<&'k str>,
}

/// The failure a probe marks a position with; the position is all that is read from it.
fn here<E: de::Error>() -> E {
    E::custom("position probe")
}

/// A path step as a list index.
fn list_index(step: &str) -> Option<usize> {
    step.parse().ok()
}

impl<'de> DeserializeSeed<'de> for Depth<'_> {
    type Value = usize;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<usize, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Depth<'_> {
    type Value = usize;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML node")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<usize, A::Error> {
        let mut depth = 0;
        if let Some((key, rest)) = self.0.split_first() {
            while let Some(found) = map.next_key_seed(Key { fail_on: None })? {
                if found == *key {
                    depth = 1 + map.next_value_seed(Depth(rest))?;
                    break;
                }
                map.next_value::<IgnoredAny>()?;
            }
        }
        // The YAML crate requires a mapping to be read to its end.
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(depth)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<usize, A::Error> {
        let mut depth = 0;
        if let Some((index, rest)) = self.0.split_first() {
            if let Some(index) = list_index(index) {
                let mut skipped = 0;
                while skipped < index && seq.next_element::<IgnoredAny>()?.is_some() {
                    skipped += 1;
                }
                if skipped == index {
                    if let Some(d) = seq.next_element_seed(Depth(rest))? {
                        depth = 1 + d;
                    }
                }
            }
        }
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(depth)
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_i64<E: de::Error>(self, _: i64) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_i128<E: de::Error>(self, _: i128) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_u64<E: de::Error>(self, _: u64) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_u128<E: de::Error>(self, _: u128) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_f64<E: de::Error>(self, _: f64) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_str<E: de::Error>(self, _: &str) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_unit<E: de::Error>(self) -> Result<usize, E> {
        Ok(0)
    }

    fn visit_none<E: de::Error>(self) -> Result<usize, E> {
        Ok(0)
    }
}

impl<'de> DeserializeSeed<'de> for Probe<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Probe<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("nothing (this error only marks a position)")
    }

    // A scalar takes the default methods, which fail at the scalar: the end of the path.

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        if let Some((key, rest)) = self.0.split_first() {
            let fail_on = rest.is_empty().then_some(key.as_str());
            while let Some(found) = map.next_key_seed(Key { fail_on })? {
                if found == *key {
                    return map.next_value_seed(Probe(rest));
                }
                map.next_value::<IgnoredAny>()?;
            }
        }
        Err(here())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        if let Some((index, rest)) = self.0.split_first() {
            if let Some(index) = list_index(index) {
                for _ in 0..index {
                    seq.next_element::<IgnoredAny>()?;
                }
                seq.next_element_seed(Probe(rest))?;
            }
        }
        Err(here())
    }
}

impl<'de> DeserializeSeed<'de> for Key<'_> {
    type Value = String;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<String, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl Key<'_> {
    fn text<E: de::Error>(&self, text: String) -> Result<String, E> {
        if self.fail_on == Some(text.as_str()) {
            Err(here())
        } else {
            Ok(text)
        }
    }
}

// A non-scalar key takes a default method and fails there: it cannot be on a `Site` path, and
// its position is still a sound answer for the probe.
impl<'de> Visitor<'de> for Key<'_> {
    type Value = String;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a scalar key")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<String, E> {
        self.text(v.to_string())
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<String, E> {
        self.text(v.to_string())
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<String, E> {
        self.text(v.to_string())
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<String, E> {
        self.text(v.to_string())
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<String, E> {
        self.text(v.to_string())
    }
}

/// The 1-based line and column of `path`'s end (see [`Probe`]), or of its deepest existing
/// step when the document does not have all of it.
fn locate(src: &str, path: &[String]) -> (usize, usize) {
    let depth = Depth(path)
        .deserialize(yaml::Deserializer::from_str(src))
        .unwrap_or(path.len());
    Probe(&path[..depth.min(path.len())])
        .deserialize(yaml::Deserializer::from_str(src))
        .err()
        .and_then(|e| e.location())
        .map_or((0, 0), |l| (l.line(), l.column()))
}

/// A descriptor error at its position; `params` is the path of the `params` mapping (empty for a
/// bare one).
fn at_site(src: &str, error: &DescriptorError, params: &[&str]) -> SourceError {
    let index = |i: &usize| i.to_string();
    let path: Option<Vec<String>> = match &error.site {
        Site::Descriptor => None,
        Site::De => Some(vec!["de".to_string()]),
        Site::DeRow(row) => Some(vec!["de".to_string(), index(row)]),
        Site::DeEntry { row, col } => Some(vec!["de".to_string(), index(row), index(col)]),
        Site::Mve => Some(vec!["mve".to_string()]),
        Site::MveRow(row) => Some(vec!["mve".to_string(), index(row)]),
        Site::MveEntry { row, col } => Some(vec!["mve".to_string(), index(row), index(col)]),
        Site::Params(keys) => Some(
            params
                .iter()
                .map(|k| k.to_string())
                .chain(keys.iter().cloned())
                .collect(),
        ),
    };
    let (line, column) = path.map_or((1, 1), |path| locate(src, &path));
    SourceError {
        line,
        column,
        message: error.message.clone(),
    }
}

/// A YAML crate error as a [`SourceError`]: its position, and its message without the position
/// the crate appends, with Rust type names put in descriptor terms.
fn source_error(error: &yaml::Error) -> SourceError {
    let mut message = error.to_string();
    let (line, column) = match error.location() {
        Some(location) => {
            // The YAML crate writes a mark at line 1, column 1 as its byte offset.
            let suffixes = [
                format!(" at line {} column {}", location.line(), location.column()),
                format!(" at position {}", location.index()),
            ];
            if let Some(at) = suffixes
                .iter()
                .find_map(|s| message.find(s.as_str()).map(|i| (i, s.len())))
            {
                message.replace_range(at.0..at.0 + at.1, "");
            }
            (location.line(), location.column())
        }
        None => (0, 0),
    };
    // serde's primitive visitors expect Rust types by name.
    let message = message
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected an integer");
    SourceError {
        line,
        column,
        message,
    }
}

fn sorted(mut errors: Vec<SourceError>) -> Vec<SourceError> {
    errors.sort_by_key(|e| (e.line, e.column));
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::values::ContactLaw;
    use crate::values::{Damping, PositionLaw};

    /// Every error of `load`, as `line:column: message`.
    fn errors(src: &str) -> Vec<String> {
        load(src)
            .expect_err("the descriptor should not load")
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// The positions of every error of `load`.
    fn positions(src: &str) -> Vec<(usize, usize)> {
        load(src)
            .expect_err("the descriptor should not load")
            .iter()
            .map(|e| (e.line, e.column))
            .collect()
    }

    fn loaded(src: &str) -> Loaded {
        load(src).unwrap_or_else(|e| panic!("{e:?}"))
    }

    fn complete(src: &str) -> ResolvedParams {
        match loaded(src).params {
            ParamsState::Complete(params) => *params,
            other => panic!("{other:?}"),
        }
    }

    fn incomplete(src: &str) -> Vec<String> {
        match loaded(src).params {
            ParamsState::Incomplete(missing) => missing.iter().map(ToString::to_string).collect(),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn table1_descriptors_load_with_the_papers_dof() {
        let cases = [
            ("de: [[1, 1, 1], [0, 1, 1], [0, 0, 0]]", 5),
            ("de: [[1, 1, 1], [0, 1, 1], [0, 0, 0], [0, 1, 1]]", 7),
            ("de:\n  - [1, 1, 1]\n  - [0, 1, 1]\n  - [0, 1, 1]\n", 7),
            (
                "de:\n- [1, 1, 1]\n- [0, 1, 1]\n- [0, 1, 1]\n- [0, 1, 1]\n",
                9,
            ),
            (
                "de: [[1, 1, 1], [0, 2, 1], [0, 0, 1]]\nmve: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]",
                7,
            ),
        ];
        for (src, dof) in cases {
            let loaded = loaded(src);
            assert_eq!(loaded.layout.dof(), dof, "{src}");
            assert_eq!(loaded.params, ParamsState::Absent);
        }
    }

    #[test]
    fn de_rules_are_reported_together_at_their_entries_block_style() {
        let src = "\
de:
  - [1, 1, 0, 1]
  - [0, 1, 0, 0]
  - [0, 2, 0, 1]
  - [0, 2, 0, 1]
";
        assert_eq!(positions(src), [(2, 12), (4, 15), (5, 9), (5, 15)]);
        let errors = errors(src);
        assert!(errors[0].starts_with("2:12: DE column 2 (branch 2) is all zeros: an empty branch"));
        assert!(errors[1].starts_with(
            "4:15: DE[2][3] (S3, branch 3) is 1 but DE[1][3] is 0: additional masses hang on a \
             main mass"
        ));
        assert!(errors[2].starts_with(
            "5:9: DE[3][1] (S4, branch 1) is 2: a branch has at most one bending station"
        ));
        assert!(errors[3].contains("a bending station sits under a cam"));
    }

    #[test]
    fn de_rules_in_nested_block_sequences_and_in_flow_style() {
        let nested = "de:\n  - - 1\n    - 1\n  - - 0\n    - -1\n  - - 0\n    - 0\n";
        assert_eq!(
            errors(nested),
            ["5:7: DE[1][1] (S2, branch 1) is -1: an entry counts vibratory elements and must be \
              a non-negative integer"]
        );
        let flow = "{de: [[1, 1], [0, 1], [0, 0], [0, 2]], mve: [[0, 0], [0, 0], [0, 1], [0, 0]]}";
        assert_eq!(positions(flow), [(1, 35), (1, 66)]);
        assert!(errors(flow)[1]
            .contains("MVE[2][1] is 1 but branch 1 has no additional mass (DE[2][1] = 0)"));
    }

    #[test]
    fn shape_errors_point_at_the_row_or_the_matrix() {
        let ragged = "de:\n  - [1, 1, 1]\n  - [0, 1]\n  - [0, 0, 0]\n";
        assert_eq!(
            errors(ragged),
            [
                "3:5: DE row 1 (S2) has 2 entries but row 0 has 3: every row has one entry per \
              column (the motor, then each branch)"
            ]
        );
        let two_rows = "# a comment\nde:\n  - [1, 1]\n  - [0, 1]\n";
        assert_eq!(
            errors(two_rows),
            ["2:1: DE has 2 row(s); it needs 3 (S1, S2, S3) or 4 (S1, S2, S3, S4 bending)"]
        );
        let mve = "de: [[1, 1], [0, 1], [0, 1]]\nmve: [[0, 0], [0, 0]]\n";
        assert_eq!(
            errors(mve),
            ["2:1: MVE has 2 rows but DE has 3: MVE has the shape of DE"]
        );
    }

    #[test]
    fn mve_must_point_into_the_chain_of_a_branch_with_additional_masses() {
        let past = "\
de:
  - [1, 1, 1]
  - [0, 2, 1]
  - [0, 1, 1]
mve:
  - [0, 0, 0]
  - [0, 0, 0]
  - [0, 3, 0]
";
        assert_eq!(
            errors(past),
            [
                "8:9: MVE[2][1] is 3 but branch 1 has 2 main mass(es) (DE[1][1] = 2): it must be \
              between 1 and 2, or 0 for the last one"
            ]
        );
        let without_s3 = past.replace("[0, 1, 1]\nmve", "[0, 0, 1]\nmve");
        assert_eq!(positions(&without_s3), [(8, 9)]);
        assert!(errors(&without_s3)[0].contains("has no additional mass"));
        let anchored = without_s3.replace("[0, 3, 0]", "[0, 0, 0]");
        assert_eq!(loaded(&anchored).layout.branches[0].anchor, 2);
    }

    #[test]
    fn type_and_syntax_errors_have_positions() {
        assert_eq!(
            errors("de: [[1, 1.5]]"),
            ["1:10: de[0][1]: a count must be an integer like 2, not 1.5"]
        );
        assert_eq!(
            errors("de: [1, 1, 1]"),
            ["1:6: de[0]: invalid type: integer `1`, expected a row: a list of integers, e.g. [1, \
              1, 1]"]
        );
        assert_eq!(
            errors("de:\n  - [1, 1]\n - [0, 1]\n"),
            ["3:2: did not find expected key, while parsing a block mapping"]
        );
        assert_eq!(
            errors("de: [[1, 1], [0, 1], [0, 0]]\nparams:\n  motor: {inertia: 1\n"),
            [
                "4:1: did not find expected ',' or '}', while parsing a flow mapping at line 3 \
              column 10"
            ]
        );
        let heavy = "de: [[1, 1], [0, 1], [0, 0]]\nparams:\n  branch:\n    main: { mass: heavy }\n";
        assert_eq!(
            errors(heavy),
            ["4:19: params.branch.main.mass: invalid type: string \"heavy\", expected a number"]
        );
        assert_eq!(
            errors("~"),
            [
                "1:1: invalid type: unit value, expected a descriptor mapping (keys `de`, `mve`, \
              `params`)"
            ]
        );
        assert_eq!(
            errors("[1, 2]"),
            [
                "1:1: invalid type: sequence, expected a descriptor mapping (keys `de`, `mve`, \
              `params`)"
            ]
        );
    }

    #[test]
    fn unknown_keys_name_the_expected_ones() {
        let src = "\
de: [[1, 1], [0, 1], [0, 0]]
model: 16-BM
params:
  branch:
    main: { mass: 0.3, stifness: 1.0e6 }
";
        assert_eq!(
            errors(src),
            [
                "2:1: unknown field `model`, expected one of `de`, `mve`, `params`",
                "5:24: params.branch.main: unknown field `stifness`, expected one of `mass`, \
                 `stiffness`, `zeta`, `b`, `closing`, `seat`",
            ]
        );
        assert_eq!(
            errors("params: {}"),
            [
                "1:1: the descriptor has no `de`: the DE matrix is required (rows S1, S2, S3 and \
              optionally S4; columns the motor, then branch 1..n)"
            ]
        );
    }

    #[test]
    fn errors_of_every_part_are_collected_at_once() {
        let src = "\
de:
  - [1, 1]
  - [0, -1]
  - [0, 0]
params:
  motor: { inertia: heavy }
extra: 1
";
        assert_eq!(positions(src), [(3, 9), (6, 21), (7, 1)]);
    }

    const CHAIN: &str = "\
de:
  - [1, 1, 1]
  - [0, 3, 1]
  - [0, 0, 0]
params:
  motor: { inertia: 0.5, drive: { constant: 10 } }
  branch:
    shaft: { inertia: 2.0e-3, stiffness: 5.0e4, b: 3 }
    cam: { linear: { ratio: 1 } }
    main:
      - { mass: 0.3, stiffness: 5.0e6 }
      - { mass: 0.2, stiffness: 4.0e6, closing: { stiffness: 2.0e4, force: 300 } }
  branches:
    2: { main: { mass: 0.5 }, cam: { phase_deg: 180 } }
";

    #[test]
    fn defaults_overrides_and_short_lists() {
        let params = complete(CHAIN);
        let masses: Vec<f64> = params.mains.iter().map(|m| m.mass).collect();
        let stiffnesses: Vec<f64> = params.mains.iter().map(|m| m.stiffness).collect();
        let forces: Vec<f64> = params.mains.iter().map(|m| m.closing.force).collect();
        assert_eq!(masses, [0.3, 0.2, 0.2, 0.5]);
        assert_eq!(stiffnesses, [5.0e6, 4.0e6, 4.0e6, 5.0e6]);
        assert_eq!(forces, [0.0, 300.0, 300.0, 0.0]);
        assert_eq!(params.stations[0].damping, Damping::Coefficient(3.0));
        assert_eq!(params.cams[0].position, PositionLaw::Linear { ratio: 1.0 });
        assert_eq!(params.cams[0].phase, 0.0);
        assert!((params.cams[1].phase - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn a_missing_value_leaves_params_incomplete_naming_the_coordinate() {
        let src = CHAIN.replace("{ mass: 0.2, stiffness: 4.0e6,", "{ stiffness: 4.0e6,");
        assert_eq!(
            incomplete(&src),
            [
                "12:9: y1.2 (branch 1, main mass 2): `mass` is not given",
                "12:9: y1.3 (branch 1, main mass 3): `mass` is not given",
            ]
        );
        let no_motor = CHAIN.replace("  motor: { inertia: 0.5, drive: { constant: 10 } }\n", "");
        assert_eq!(
            incomplete(&no_motor)[0],
            "5:1: phi0 (motor): `inertia` is not given"
        );
    }

    #[test]
    fn invalid_params_are_errors_at_their_keys() {
        let both = CHAIN.replace("b: 3 }", "b: 3, zeta: 0.1 }");
        assert_eq!(
            errors(&both),
            [
                "8:49: both `zeta` and `b` are given; give one (the damping factor ζ, or the \
              coefficient b itself)"
            ]
        );
        let keys = CHAIN.replace("    2: {", "    0: {}\n    3: {}\n    2: {");
        assert_eq!(
            errors(&keys),
            [
                "14:5: branch key 0: `branches` are numbered 1 to 2, one per DE branch column",
                "15:5: branch key 3: `branches` are numbered 1 to 2, one per DE branch column",
            ]
        );
        let bending = format!("{CHAIN}  bending:\n    zeta: 0.02\n");
        assert_eq!(
            errors(&bending),
            [
                "15:3: `bending` is given but DE has 3 rows (no S4 bending); add the S4 row to DE \
              or remove `bending`"
            ]
        );
        let law = CHAIN.replace(
            "{ linear: { ratio: 1 } }",
            "{ profile: [{ rise: { law: cubic, angle_deg: 180, lift: 0.01 } }] }",
        );
        assert_eq!(
            errors(&law),
            [
                "9:32: cam profile segment 1 (rise): unknown law `cubic`; the laws are cycloidal, \
              harmonic, poly345, poly4567, modified_sine, modified_trapezoid"
            ]
        );
    }

    #[test]
    fn cam_forms_and_their_errors() {
        let cam = |cam: &str| CHAIN.replace("{ linear: { ratio: 1 } }", cam);
        let table = complete(&cam("{ table: [0, 0.01, 0.005] }"));
        assert_eq!(
            table.cams[0].position,
            PositionLaw::Table(vec![0.0, 0.01, 0.005])
        );
        let fourier = complete(&cam("{ fourier: { a: [0.01] } }"));
        assert_eq!(
            fourier.cams[1].position,
            PositionLaw::Fourier {
                a0: 0.0,
                a: vec![0.01],
                b: vec![]
            }
        );
        assert_eq!(
            errors(&cam("{ table: { file: lift.csv, smooth: 1 } }")),
            [
                "9:37: params.branch.cam.table: unknown field `smooth`, expected one of `file`, \
              `angle`, `lift`, `smoothing`"
            ]
        );
        assert_eq!(
            errors(&cam("{ table: 0.5 }")),
            [
                "9:19: params.branch.cam.table: invalid type: floating point `0.5`, expected a \
              `table`: a list of lift samples, or `{ file, angle, lift, smoothing }`"
            ]
        );
        assert_eq!(
            errors(&cam("{ table: [0, 1], linear: { ratio: 1 } }")),
            [
                "9:27: cam: `table` and `linear` are both given; a cam has exactly one position \
              function (`profile`, `table`, `fourier` or `linear`)"
            ]
        );
        // A default's problem is reported once, not once per branch it applies to.
        let profile = "{ profile: [{ rise: { law: harmonic, angle: 3.14159 } }, \
                       { dwell: { angle: 1, angle_deg: 57 } }] }";
        assert_eq!(
            errors(&cam(profile)),
            ["9:88: both `angle` (radians) and `angle_deg` (degrees) are given; give one"]
        );
        let profile = "{ profile: [{ rise: { law: harmonic, angle: 3.14159 } }] }";
        assert_eq!(
            incomplete(&cam(profile)),
            ["9:24: cam profile segment 1 (rise): `lift` is not given"]
        );
    }

    #[test]
    fn contact_laws_default_to_bilateral_and_follow_branch_and_branches() {
        assert_eq!(
            loaded("de: [[1, 1, 1, 1], [0, 1, 0, 2], [0, 0, 0, 1]]")
                .contacts
                .laws,
            [ContactLaw::Bilateral; 2]
        );
        assert_eq!(loaded(CHAIN).contacts.laws, [ContactLaw::Bilateral; 2]);
        let named = CHAIN
            .replace("  branch:\n", "  branch:\n    contact: bilateral\n")
            .replace("    2: {", "    2: { contact: bilateral,");
        assert_eq!(loaded(&named).contacts.laws, [ContactLaw::Bilateral; 2]);
        assert_eq!(complete(&named), complete(CHAIN));
        // The laws do not wait for the values: a model is built with them either way.
        let incomplete = named.replace("  motor: { inertia: 0.5, drive: { constant: 10 } }\n", "");
        let loaded = loaded(&incomplete);
        assert!(matches!(loaded.params, ParamsState::Incomplete(_)));
        assert_eq!(loaded.contacts.laws, [ContactLaw::Bilateral; 2]);
    }

    #[test]
    fn an_unknown_contact_law_is_an_error_at_its_key_listing_the_laws() {
        let default = CHAIN.replace("  branch:\n", "  branch:\n    contact: glued\n");
        assert_eq!(
            errors(&default),
            ["8:5: unknown contact law `glued`; the contact laws are: bilateral, unilateral"]
        );
        let over = CHAIN.replace("    2: {", "    2: { contact: { sticky: { lash: 1e-4 } },");
        assert_eq!(
            errors(&over),
            ["14:19: params.branches.2.contact: unknown field `sticky`, expected `unilateral`"]
        );
        let over = CHAIN.replace(
            "    2: {",
            "    2: { contact: { unilateral: { lash: -1e-4 } },",
        );
        assert_eq!(
            errors(&over),
            ["14:35: the lash is -1e-4; it must be a length from 0 to 1 m"]
        );
        let over = CHAIN.replace("    2: {", "    2: { contact: groove,");
        assert_eq!(
            errors(&over),
            ["14:10: unknown contact law `groove`; the contact laws are: bilateral, unilateral"]
        );
        let camless = "\
de: [[1, 1, 1], [0, 1, 0], [0, 0, 0]]
params:
  branches:
    2: { contact: bilateral }
";
        assert_eq!(
            errors(camless),
            ["4:10: branch 2 has no main mass, hence no cam (DE[1][2] = 0), so `contact` cannot \
              apply to it"]
        );
    }

    #[test]
    fn load_params_reads_a_bare_mapping_or_a_whole_descriptor_of_the_same_layout() {
        let layout = loaded(CHAIN).layout;
        let (_, bare) = CHAIN.split_once("params:\n").unwrap();
        let bare = bare.replace("\n  ", "\n");
        let bare = bare.trim_start();
        assert_eq!(load_params(bare, &layout), Ok(complete(CHAIN)));
        assert_eq!(load_params(CHAIN, &layout), Ok(complete(CHAIN)));

        let missing = bare.replace("{ mass: 0.3, stiffness: 5.0e6 }", "{ mass: 0.3 }");
        let missing: Vec<String> = load_params(&missing, &layout)
            .unwrap_err()
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            missing,
            [
                "6:7: y1.1 (branch 1, main mass 1): `stiffness` is not given",
                "9:8: y2 (branch 2, main mass 1): `stiffness` is not given",
            ]
        );

        let other = load("de: [[1, 1], [0, 1], [0, 0]]").unwrap().layout;
        let error = load_params(CHAIN, &other).unwrap_err();
        assert_eq!(error.len(), 1);
        assert_eq!((error[0].line, error[0].column), (1, 1));
        assert!(
            error[0]
                .message
                .contains("N = 7 (phi0, phi1, phi2, y1.1, y1.2, y1.3, y2)"),
            "{}",
            error[0].message
        );
        assert!(error[0]
            .message
            .contains("instead of N = 3 (phi0, phi1, y1)"));
    }

    #[test]
    fn a_parameter_is_set_by_its_path() {
        let masses =
            |src: &str| -> Vec<f64> { complete(src).mains.iter().map(|m| m.mass).collect() };
        assert_eq!(masses(CHAIN), [0.3, 0.2, 0.2, 0.5]);

        // A default, an entry of a default's list, a branch override, a branch with none yet.
        let set = |path: &str, value: f64| with_param(CHAIN, path, value).unwrap();
        assert_eq!(
            masses(&set("branches.2.main.mass", 0.7)),
            [0.3, 0.2, 0.2, 0.7]
        );
        assert_eq!(
            masses(&set("branch.main.1.mass", 0.25)),
            [0.3, 0.25, 0.25, 0.5]
        );
        assert_eq!(
            masses(&set("branches.1.main.mass", 0.4)),
            [0.4, 0.4, 0.4, 0.5]
        );
        let phase = complete(&set("branches.1.cam.phase_deg", 90.0)).cams[0].phase;
        assert!((phase - std::f64::consts::FRAC_PI_2).abs() < 1e-15);

        // A key the schema lacks is the loader's to report, by name.
        let unknown = load(&set("branch.shaft.inertiaa", 0.4)).unwrap_err();
        assert!(
            unknown[0].message.contains("unknown field `inertiaa`"),
            "{unknown:?}"
        );

        let error = |path: &str| with_param(CHAIN, path, 1.0).unwrap_err().to_string();
        assert_eq!(
            error("branch.main.5.mass"),
            "`branch.main.5.mass`: `5` is not an entry of a list of 2 (counted from 0)"
        );
        assert_eq!(
            error("motor.inertia.value"),
            "`motor.inertia.value`: `value` is below a value, not a mapping"
        );
        assert!(error("branch..mass").contains("separated by dots"));
        assert!(matches!(
            with_param("de: [", "motor.inertia", 1.0),
            Err(OverrideError::Source(_))
        ));
    }
}
