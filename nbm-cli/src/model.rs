//! Reading a descriptor file: the model for the numeric commands, the structure alone for the
//! symbolic one; every error with the file in front of its position.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nbm_core::file::read_descriptor;

use nbm_core::yaml::SourceError;
use nbm_jit::Engine;
use nbm_runtime::simulate::Duration;
use nbm_runtime::{ContactLaw, DynamicModel, LiftTables, LoadError};
use nbm_study::{Study, StudyOptions};

use crate::output::tell;
use crate::Failure;

/// The text of the descriptor at `path` (a regular file of bounded size).
pub fn read(path: &str) -> Result<String, Failure> {
    read_descriptor(Path::new(path)).map_err(|e| Failure::Usage(e.to_string()))
}

/// A descriptor file as the commands that run it read it: its text and the lift table files it
/// names (read beside it), each read once, so that the model, its hash and a study's variants
/// are all made of the same bytes.
pub struct Descriptor {
    pub path: String,
    text: String,
    lift_tables: BTreeMap<PathBuf, String>,
}

impl Descriptor {
    pub fn read(path: &str) -> Result<Descriptor, Failure> {
        let text = read(path)?;
        let lift_tables =
            nbm_study::lift_tables(&text, folder(path)).map_err(|e| load_error(path, e))?;
        Ok(Descriptor {
            path: path.to_string(),
            text,
            lift_tables,
        })
    }

    /// The whole model (every parameter given), interpreted, every contact under `contact` when
    /// given (`--contact`); its errors located in the file.
    pub fn dynamic(&self, contact: Option<ContactLaw>) -> Result<DynamicModel, Failure> {
        let tables = LiftTables::Texts {
            folder: folder(&self.path),
            texts: &self.lift_tables,
        };
        DynamicModel::from_yaml_in(&self.text, tables, contact)
            .map_err(|e| load_error(&self.path, e))
    }

    /// The whole model (every parameter given), every contact under `contact` when given
    /// (`--contact`), compiled unless `evaluation` says `--no-jit`; a compilation that fails
    /// falls back to the interpreter, with a notice.
    pub fn model(
        &self,
        contact: Option<ContactLaw>,
        evaluation: Evaluation,
    ) -> Result<Engine, Failure> {
        let (engine, notice) = Engine::new(self.dynamic(contact)?, evaluation.jit());
        notify(notice);
        Ok(engine)
    }

    /// The study of the descriptor under `options`, every contact under `contact` when given,
    /// its variants compiled as [`Descriptor::model`] is.
    pub fn study(
        &self,
        contact: Option<ContactLaw>,
        options: StudyOptions,
        evaluation: Evaluation,
    ) -> Result<Study, Failure> {
        let (folder, tables) = (Some(folder(&self.path)), self.lift_tables.clone());
        let study = Study::with_lift_tables(&self.text, folder, tables, contact, options)
            .map_err(|e| load_error(&self.path, e))?;
        let (study, notice) = study.with_jit(evaluation.jit());
        notify(notice);
        Ok(study)
    }

    /// The model's hash, as the design database has it ([`nbm_study::model_hash`]).
    pub fn hash(&self) -> String {
        nbm_study::model_hash(&self.text, &self.lift_tables)
    }
}

/// How a command evaluates the model: `--no-jit`, the same for every command that runs one.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct Evaluation {
    /// Interprets the model instead of compiling it to machine code first: the same results
    /// (to rounding), several times slower; for a machine where the JIT cannot run
    #[arg(long)]
    no_jit: bool,
}

impl Evaluation {
    fn jit(self) -> bool {
        !self.no_jit
    }
}

/// The JIT's fallback notice, when there is one, on stderr.
fn notify(notice: Option<String>) {
    if let Some(notice) = notice {
        tell!("nbm: note: {notice}");
    }
}

/// The folder of the descriptor file at `path`, where its lift table files are.
fn folder(path: &str) -> &Path {
    Path::new(path).parent().unwrap_or(Path::new(""))
}

/// The help of `--contact`, the same for every command that runs a model.
pub const CONTACT_DOC: &str =
    "Overrides the contact law of every branch with a cam: bilateral (the \
                           follower is held on its cam) or unilateral (it lifts off, flies and \
                           lands; docs/model.md, \"Contact\")";

/// A descriptor's errors with the file in front of each position.
pub fn load_error(path: &str, error: LoadError) -> Failure {
    match error {
        LoadError::Source(errors) => source_errors(path, &errors),
        other => Failure::Usage(format!("{path}: {other}")),
    }
}

pub fn source_errors(path: &str, errors: &[SourceError]) -> Failure {
    Failure::Usage(
        errors
            .iter()
            .map(|e| format!("{path}:{e}"))
            .collect::<Vec<_>>()
            .join("; "),
    )
}

/// What `DynamicModel::at_rpm` means for the user, in the help of every command that runs at a
/// speed.
pub const AT_RPM: &str = "A command that runs the model at R rpm moves a linear drive \
                          characteristic's nominal speed to R (its torque and slope kept); a \
                          constant drive torque is kept as it is.";

pub use nbm_runtime::drive::rad_per_s;

/// `--revs K`, or `--steady` (which clap keeps from coming with an explicit `--revs`).
pub fn duration(revolutions: f64, steady: bool) -> Duration {
    if steady {
        Duration::steady_state()
    } else {
        Duration::Revolutions(revolutions)
    }
}
