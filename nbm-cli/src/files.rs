//! Output that survives faults. A file is written under a temporary name beside its final one
//! (`NAME.part`) and renamed into place once complete, so a reader never sees it torn; a failed
//! write is an error naming the file and the cause, and leaves no part behind. A command
//! writing into a folder holds a lock on it, so two runs cannot interleave their files.
//! SIGINT and SIGTERM raise a flag the long commands watch, to stop at the next whole
//! revolution or variant with their files complete.

use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

use crate::Failure;

/// The file in an output folder that a run holds locked while it writes there.
const LOCK_FILE: &str = ".nbm.lock";

/// An output folder, made if missing, locked until this is dropped (the kernel lets go of the
/// lock when the process ends, however it ends).
pub struct Folder {
    path: PathBuf,
    _lock: File,
}

impl Folder {
    /// Makes and locks `path`; another run holding it is an error.
    pub fn lock(path: &str) -> Result<Self, Failure> {
        fs::create_dir_all(path)
            .map_err(|e| format!("cannot create the output folder {path}: {e}"))?;
        let lock_path = Path::new(path).join(LOCK_FILE);
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|e| format!("cannot lock the output folder {path}: {e}"))?;
        match lock.try_lock() {
            Ok(()) => Ok(Folder {
                path: PathBuf::from(path),
                _lock: lock,
            }),
            Err(TryLockError::WouldBlock) => Err(Failure::Runtime(format!(
                "another nbm run is writing into {path} (it holds {}): wait for it to end, or \
                 choose another --out",
                lock_path.display()
            ))),
            Err(TryLockError::Error(e)) => {
                Err(format!("cannot lock the output folder {path}: {e}").into())
            }
        }
    }

    pub fn join(&self, name: impl AsRef<Path>) -> PathBuf {
        self.path.join(name)
    }
}

/// A file being written under its temporary name. Dropped before [`PartFile::finish`], it
/// removes what it wrote.
pub struct PartFile {
    path: PathBuf,
    part: PathBuf,
    out: BufWriter<File>,
    finished: bool,
}

fn part_of(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    path.with_file_name(name)
}

fn cannot_write(path: &Path, error: impl std::fmt::Display) -> Failure {
    Failure::Runtime(format!("cannot write {}: {error}", path.display()))
}

impl PartFile {
    pub fn create(path: PathBuf) -> Result<Self, Failure> {
        let part = part_of(&path);
        let file = File::create(&part).map_err(|e| cannot_write(&path, e))?;
        Ok(PartFile {
            path,
            part,
            out: BufWriter::new(file),
            finished: false,
        })
    }

    /// Writes with `write` and flushes, so that what was written is on disk even if the process
    /// is killed: an error names the file.
    pub fn append(
        &mut self,
        write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> Result<(), Failure> {
        write(&mut self.out)
            .and_then(|()| self.out.flush())
            .map_err(|e| cannot_write(&self.path, e))
    }

    /// Puts the complete file in place under its final name.
    pub fn finish(mut self) -> Result<PathBuf, Failure> {
        self.out
            .flush()
            .and_then(|()| self.out.get_ref().sync_all())
            .and_then(|()| fs::rename(&self.part, &self.path))
            .map_err(|e| cannot_write(&self.path, e))?;
        self.finished = true;
        Ok(self.path.clone())
    }
}

impl Drop for PartFile {
    fn drop(&mut self) {
        if !self.finished {
            let _ = fs::remove_file(&self.part);
        }
    }
}

/// Writes the file `path` whole with `write`, which takes the temporary path to write to (a
/// figure's back end opens the file itself): only a complete file appears under `path`.
pub fn publish<E: std::fmt::Display>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), Failure> {
    let part = part_of(path);
    let written = write(&part)
        .map_err(|e| cannot_write(path, e))
        .and_then(|()| {
            File::open(&part)
                .and_then(|file| file.sync_all())
                .map_err(|e| cannot_write(path, e))
        })
        .and_then(|()| fs::rename(&part, path).map_err(|e| cannot_write(path, e)));
    if written.is_err() {
        let _ = fs::remove_file(&part);
    }
    written
}

/// Writes `path` whole through a buffered writer (see [`publish`]).
pub fn publish_with(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), Failure> {
    publish(path, |part| {
        let mut out = BufWriter::new(File::create(part)?);
        write(&mut out)?;
        out.flush()
    })
}

/// The flag SIGINT and SIGTERM raise, watched for from the first call on.
pub fn stop_flag() -> Result<&'static AtomicBool, Failure> {
    static RAISED: AtomicBool = AtomicBool::new(false);
    static WATCHING: OnceLock<Result<(), String>> = OnceLock::new();
    WATCHING
        .get_or_init(|| {
            ctrlc::set_handler(|| RAISED.store(true, Ordering::SeqCst))
                .map_err(|e| format!("cannot watch for SIGINT and SIGTERM: {e}"))
        })
        .clone()
        .map(|()| &RAISED)
        .map_err(Failure::Runtime)
}
