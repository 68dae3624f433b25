//! `nbm`: the command-line tool for n-BM descriptors known only at run time.
//!
//! Every mistake in the arguments or the model is one line on stderr and exit status 2; a
//! simulation that fails on the way keeps what it computed, says why on stderr and exits with 1.

mod args;
mod simulate;

use std::ffi::OsString;
use std::process::ExitCode;

const USAGE: &str = "\
usage: nbm <command> ...

commands:
  simulate MODEL.yaml --rpm R [--revs K | --steady] [--method dopri5|gen-alpha|rk4]
           [--rtol X] [--atol X] [--step H] [--rho-inf P] [--samples-per-rev S] --out DIR
      Runs the model from the rigid rotation at R rpm for K revolutions (default 1, fractions
      allowed) or to a steady state, and writes DIR/states.csv and DIR/perturbations.csv.
      dopri5 (default) and gen-alpha adapt their step to --rtol (default 1e-6) and --atol
      (default rtol/1000) unless --step H fixes it; rk4 needs --step. --rho-inf is
      generalized-α's spectral radius at infinite frequency (default 0.9).";

/// Why a command failed, and so the exit status.
pub enum Failure {
    /// Bad arguments or a bad model: exit status 2.
    Usage(String),
    /// The work itself failed (a diverging simulation, an unwritable file): exit status 1.
    Runtime(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Usage(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::Usage(message.to_string())
    }
}

fn main() -> ExitCode {
    match run(std::env::args_os().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => {
            eprintln!("nbm: {}", one_line(&message));
            ExitCode::from(2)
        }
        Err(Failure::Runtime(message)) => {
            eprintln!("nbm: {}", one_line(&message));
            ExitCode::from(1)
        }
    }
}

fn run(raw: Vec<OsString>) -> Result<(), Failure> {
    let raw: Vec<String> = raw
        .into_iter()
        .map(|arg| {
            arg.into_string()
                .map_err(|arg| format!("argument {arg:?} is not valid UTF-8"))
        })
        .collect::<Result<_, _>>()?;
    match raw.first().map(String::as_str) {
        Some("simulate") => simulate::run(&raw[1..]),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command {other:?} (try `nbm help`)").into()),
        None => Err("no command given (try `nbm help`)".into()),
    }
}

/// Messages with several lines (every error of a descriptor) joined into one.
fn one_line(message: &str) -> String {
    message.lines().collect::<Vec<_>>().join("; ")
}
