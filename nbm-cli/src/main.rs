//! `nbm`: the command-line tool for n-BM descriptors known only at run time.
//!
//! Every mistake in the arguments or the model is one line on stderr and exit status 2; work that
//! fails on the way (a diverging simulation, an analysis without a steady state, an unwritable
//! file) keeps what it computed, says why on stderr and exits with 1.

mod args;
mod equations;
mod figures;
mod model;
mod modes;
mod simulate;
mod stability;
mod sweep;

use std::ffi::OsString;
use std::process::ExitCode;

const USAGE: &str = "\
usage: nbm <command> ...

Every command that runs the model at R rpm moves a linear drive characteristic's nominal
speed to R (its torque and slope kept); a constant drive torque is kept as it is.

commands:
  equations MODEL.yaml [--format text|latex|mathematica]
      Prints the symbolic model: element forces, the residual and Mj, Mb, Mc, Feq entry by
      entry (default text). Needs the structure only: parameters may be missing.
  modes MODEL.yaml [--rpm R] [--angle-deg A] [--csv]
      Linearizes the model with every shaft station at angle A (default 0) turning at R rpm
      (default 0), every deflection 0, and prints its modes: frequency, damping ratio, kind
      and the coordinate that moves most; rigid-body rotations are listed as such. --csv
      prints only `f_hz,zeta` and one row per oscillatory mode, ascending.
  stability MODEL.yaml --rpm R [--rtol X] [--steady-tol X] [--max-revs K]
      Runs from the rigid rotation at R rpm to the steady motion (DOPRI5 at --rtol, default
      1e-8, until two revolutions agree within --steady-tol of each range, default 1e-4, in
      at most K revolutions, default 400) and prints the Floquet multipliers of one
      revolution: the trivial one of the free shaft rotation, the spectral radius of the
      others and the verdict, which applies only while every follower stays on its cam.
  sweep MODEL.yaml --rpm FROM:TO:STEP [--revs K | --steady] [--threads T] --out DIR
      Runs the model from the rigid rotation at each speed from FROM to TO rpm (TO included,
      at most 100000 speeds) for K revolutions (default 5) or to a steady state, on T threads
      (default one per core); writes DIR/sweep.csv and the resonance curve DIR/resonance.svg
      and prints the speed at which each follower leaves its cam.
  simulate MODEL.yaml --rpm R [--revs K | --steady] [--method dopri5|gen-alpha|rk4]
           [--rtol X] [--atol X] [--step H] [--rho-inf P] [--samples-per-rev S] [--plot]
           --out DIR
      Runs the model from the rigid rotation at R rpm for K revolutions (default 1, fractions
      allowed) or to a steady state, and writes DIR/states.csv and DIR/perturbations.csv.
      dopri5 (default) and gen-alpha adapt their step to --rtol (default 1e-6) and --atol
      (default rtol/1000) unless --step H fixes it; rk4 needs --step. --rho-inf is
      generalized-α's spectral radius at infinite frequency (default 0.9). --plot also writes
      DIR/branch<j>.svg for every branch, DIR/branches.svg (the three branches with the
      largest peaks) and DIR/frequencies.svg (the frequencies against the cam angle).";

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
        Some("equations") => equations::run(&raw[1..]),
        Some("modes") => modes::run(&raw[1..]),
        Some("stability") => stability::run(&raw[1..]),
        Some("sweep") => sweep::run(&raw[1..]),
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
