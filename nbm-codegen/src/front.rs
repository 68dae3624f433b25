//! Lowering both front ends into one validated model: inline tokens through nbm-core's
//! validation, YAML files through nbm-core's loader. Every error found is kept, with its span.

use std::path::{Path, PathBuf};

use nbm_core::file::read_descriptor;
use nbm_core::ir::{ContactStructure, Ir};
use nbm_core::yaml::{self, ParamsState, SourceError};
use nbm_core::{DescriptorError, ResolvedParams, Site};
use proc_macro2::Span;
use syn::Error;

use crate::input::{Inline, Input, Source, SpannedMatrix};

pub struct Lowered {
    pub ir: Ir,
    /// The descriptor's own params, when they give every value.
    pub params: Option<ResolvedParams>,
    /// The descriptor file and the lift table files it names, tracked so that editing one
    /// rebuilds the user crate.
    pub files: Vec<PathBuf>,
}

pub struct Failure {
    pub errors: Vec<Error>,
    /// The descriptor file, when it was found.
    pub files: Vec<PathBuf>,
}

/// Lowers `input`; a descriptor file's path is relative to `manifest_dir`.
pub fn lower(input: &Input, manifest_dir: &Path) -> Result<Lowered, Failure> {
    match &input.source {
        Source::Inline(inline) => lower_inline(input, inline).map_err(|errors| Failure {
            errors,
            files: Vec::new(),
        }),
        Source::File(path) => lower_file(path, manifest_dir),
    }
}

fn lower_inline(input: &Input, inline: &Inline) -> Result<Lowered, Vec<Error>> {
    let Some(de) = &inline.de else {
        return Err(vec![Error::new(
            inline.brace,
            format!("the descriptor of `{}` has no `de` matrix", input.name),
        )]);
    };
    let mve_values = inline.mve.as_ref().map(SpannedMatrix::values);
    match nbm_core::validate::validate(&de.values(), mve_values.as_deref()) {
        Ok(layout) => {
            // An inline descriptor has no `params`, so nothing chooses another contact law or
            // a seat.
            let contacts = ContactStructure::bilateral(layout.cams.len());
            Ok(Lowered {
                ir: Ir::new(layout, &contacts),
                params: None,
                files: Vec::new(),
            })
        }
        Err(errors) => Err(errors
            .iter()
            .map(|e| Error::new(site_span(e, de, inline), &e.message))
            .collect()),
    }
}

/// The token a descriptor error is about.
fn site_span(error: &DescriptorError, de: &SpannedMatrix, inline: &Inline) -> Span {
    let in_matrix = |m: Option<&SpannedMatrix>, row: Option<usize>, col: Option<usize>| {
        let Some(m) = m else { return inline.brace };
        let Some(r) = row.and_then(|r| m.rows.get(r)) else {
            return m.span;
        };
        col.and_then(|c| r.entries.get(c))
            .map_or(r.span, |(_, span)| *span)
    };
    match error.site {
        Site::De => de.span,
        Site::DeRow(row) => in_matrix(Some(de), Some(row), None),
        Site::DeEntry { row, col } => in_matrix(Some(de), Some(row), Some(col)),
        Site::Mve => in_matrix(inline.mve.as_ref(), None, None),
        Site::MveRow(row) => in_matrix(inline.mve.as_ref(), Some(row), None),
        Site::MveEntry { row, col } => in_matrix(inline.mve.as_ref(), Some(row), Some(col)),
        Site::Descriptor | Site::Params(_) => inline.brace,
    }
}

fn lower_file(literal: &syn::LitStr, manifest_dir: &Path) -> Result<Lowered, Failure> {
    let relative = literal.value();
    let fail = |message: String| Failure {
        errors: vec![Error::new(literal.span(), message)],
        files: Vec::new(),
    };
    if Path::new(&relative).is_absolute() {
        return Err(fail(
            format!("`{relative}` is an absolute path: give the descriptor's path relative to the crate's CARGO_MANIFEST_DIR"),
        ));
    }
    let path = manifest_dir.join(&relative);
    let source = match read_descriptor(&path) {
        Ok(source) => source,
        Err(e) => {
            return Err(fail(
                format!("cannot read the descriptor `{relative}` (paths are relative to the crate's CARGO_MANIFEST_DIR): {}", e.problem),
            ))
        }
    };
    match lower_yaml(&source, path.parent()) {
        Ok(lowered) => Ok(Lowered {
            files: [path].into_iter().chain(lowered.files).collect(),
            ..lowered
        }),
        Err(errors) => Err(Failure {
            errors: errors
                .iter()
                .map(|e| Error::new(literal.span(), format!("{relative}:{e}")))
                .collect(),
            files: vec![path],
        }),
    }
}

/// Lowers the source of a YAML descriptor whose file is in `folder` (None for text); the files
/// to track are its lift table files.
pub fn lower_yaml(source: &str, folder: Option<&Path>) -> Result<Lowered, Vec<SourceError>> {
    let loaded = yaml::load_in(source, folder)?;
    Ok(Lowered {
        ir: Ir::new(loaded.layout, &loaded.contacts),
        params: match loaded.params {
            ParamsState::Complete(params) => Some(*params),
            ParamsState::Absent | ParamsState::Incomplete(_) => None,
        },
        files: loaded.lift_tables,
    })
}
