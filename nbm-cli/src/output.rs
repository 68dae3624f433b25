//! stdout and stderr that never panic: a reader that stops early (`nbm modes … | head -1`) or a
//! full disk (`>/dev/full`) must not abort the work, whose files are the real output. A failed
//! write to stdout is kept and the rest of stdout skipped; the command then finishes, and
//! `main` reports the failure (but not a reader that closed the pipe, which asked for no more).

use std::fmt;
use std::io::{self, ErrorKind, Write};
use std::sync::Mutex;

static STDOUT_FAILURE: Mutex<Option<io::Error>> = Mutex::new(None);

/// `println!`, for stdout.
macro_rules! say {
    () => {
        $crate::output::stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::output::stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!`, for stderr.
macro_rules! tell {
    ($($arg:tt)*) => {
        $crate::output::stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

pub(crate) use {say, tell};

/// Writes to stdout unless an earlier write failed.
pub fn stdout(text: fmt::Arguments<'_>) {
    let mut failure = STDOUT_FAILURE.lock().unwrap_or_else(|e| e.into_inner());
    if failure.is_some() {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(text).and_then(|()| out.flush()) {
        *failure = Some(e);
    }
}

/// Writes to stderr; if even that fails, there is nowhere left to say so.
pub fn stderr(text: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(text);
}

/// Why stdout could not be written, unless its reader closed it.
pub fn stdout_failure() -> Option<String> {
    let failure = STDOUT_FAILURE.lock().unwrap_or_else(|e| e.into_inner());
    failure
        .as_ref()
        .filter(|e| e.kind() != ErrorKind::BrokenPipe)
        .map(|e| format!("cannot write to stdout: {e}"))
}
