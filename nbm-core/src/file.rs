//! Reading a descriptor file: a regular file of UTF-8 text no larger than
//! [`MAX_DESCRIPTOR_BYTES`], so that `/dev/zero`, a FIFO or a huge file is an error rather than a
//! read that never ends. Every front end (the CLI, the macro's file form, Python) reads through
//! [`read_descriptor`], and the loader reads a cam's lift table file through
//! [`read_lift_table`] under the same rules.

use std::fs::{self, File};
use std::io::{self, Read};
use std::path::{Path, PathBuf};

use crate::limits::MAX_DESCRIPTOR_BYTES;

/// Why a descriptor file cannot be read: `cannot read PATH: PROBLEM`.
#[derive(Debug, thiserror::Error)]
#[error("cannot read {}: {problem}", path.display())]
pub struct ReadError {
    pub path: PathBuf,
    pub problem: ReadProblem,
}

#[derive(Debug, thiserror::Error)]
pub enum ReadProblem {
    /// What the operating system said (no such file, permission denied, ...).
    #[error("{0}")]
    Io(#[from] io::Error),
    /// A directory, a device, a FIFO or a socket.
    #[error("it is {0}, not a regular file (a descriptor is a YAML file)")]
    NotAFile(&'static str),
    #[error("it has {size} bytes or more; a descriptor has at most {MAX_DESCRIPTOR_BYTES} bytes")]
    TooLarge { size: u64 },
    #[error("it is not UTF-8 text (a descriptor is a YAML file)")]
    NotUtf8,
}

/// The text of the descriptor file at `path`.
pub fn read_descriptor(path: &Path) -> Result<String, ReadError> {
    read(path).map_err(|problem| ReadError {
        path: path.to_path_buf(),
        problem,
    })
}

/// The text of the lift table file at `path` (the same rules as a descriptor's).
pub fn read_lift_table(path: &Path) -> Result<String, ReadError> {
    read_descriptor(path)
}

fn read(path: &Path) -> Result<String, ReadProblem> {
    // Asked before opening: opening a FIFO blocks until someone writes to it.
    let metadata = fs::metadata(path)?;
    if !metadata.is_file() {
        return Err(ReadProblem::NotAFile(kind(&metadata.file_type())));
    }
    let limit = MAX_DESCRIPTOR_BYTES as u64;
    if metadata.len() > limit {
        return Err(ReadProblem::TooLarge {
            size: metadata.len(),
        });
    }
    // The file may have grown since: read one byte past the limit to tell.
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadProblem::TooLarge { size: limit + 1 });
    }
    String::from_utf8(bytes).map_err(|_| ReadProblem::NotUtf8)
}

/// What a file that is not a regular one is, for the message.
fn kind(file_type: &fs::FileType) -> &'static str {
    if file_type.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}
