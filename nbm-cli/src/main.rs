//! `nbm`: the command-line tool for n-BM descriptors known only at run time.
//!
//! Every mistake in the arguments or the model is one line on stderr and exit status 2; work that
//! fails on the way (a diverging simulation, an analysis without a steady state, an unwritable
//! file) keeps what it computed, says why on stderr and exits with 1.

// The doc comments of the argument structs are clap's --help text, written for a terminal
// (`DIR/branch<j>.svg`), not for rustdoc's HTML.
#![allow(rustdoc::invalid_html_tags)]

mod cams;
mod codegen;
mod equations;
mod figures;
mod files;
mod fixed_step;
mod model;
mod modes;
mod output;
mod progress;
mod query;
mod simulate;
mod stability;
mod summary_json;
mod sweep;
mod values;

use std::ffi::OsString;
use std::process::ExitCode;

use clap::error::ErrorKind;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use output::tell;

#[derive(Parser)]
#[command(name = "nbm", version, about, after_help = model::AT_RPM)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Cams(cams::Args),
    Codegen(codegen::Args),
    Equations(equations::Args),
    Modes(modes::Args),
    Stability(stability::Args),
    Sweep(sweep::Args),
    Query(query::Args),
    Simulate(simulate::Args),
}

/// The command line: every command's own usage (kept beside its options) listed in one.
fn command_line() -> clap::Command {
    let usage = [
        cams::USAGE,
        codegen::USAGE,
        equations::USAGE,
        modes::USAGE,
        stability::USAGE,
        sweep::USAGE,
        query::USAGE,
        simulate::USAGE,
    ]
    // "Usage: " is as wide as the indent, so continuation lines stay aligned.
    .join("\n       ");
    Cli::command().override_usage(usage)
}

/// Why a command failed, and so the exit status.
pub enum Failure {
    /// Bad arguments or a bad model: exit status 2.
    Usage(String),
    /// The work itself failed (a diverging simulation, an unwritable file): exit status 1.
    Runtime(String),
    /// A signal stopped the work, which kept what it had done: exit status 130.
    Interrupted(String),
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
    let raw: Vec<OsString> = std::env::args_os().collect();
    let command = match parse(&raw) {
        Ok(cli) => cli.command,
        Err(status) => return status,
    };
    let outcome = match command {
        Command::Cams(args) => cams::run(args),
        Command::Codegen(args) => codegen::run(args),
        Command::Equations(args) => equations::run(args),
        Command::Modes(args) => modes::run(args),
        Command::Stability(args) => stability::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Query(args) => query::run(args),
        Command::Simulate(args) => simulate::run(args),
    };
    // A command whose work succeeded fails if its printed results were lost (a full disk).
    let outcome = outcome.and_then(|()| match output::stdout_failure() {
        Some(failure) => Err(Failure::Runtime(failure)),
        None => Ok(()),
    });
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => {
            tell!("nbm: {}", one_line(&message));
            ExitCode::from(2)
        }
        Err(Failure::Runtime(message)) => {
            tell!("nbm: {}", one_line(&message));
            ExitCode::from(1)
        }
        Err(Failure::Interrupted(message)) => {
            tell!("nbm: {}", one_line(&message));
            ExitCode::from(130)
        }
    }
}

/// The command `raw` asks for; or the help or version printed (status 0), or a one-line
/// error (status 2).
fn parse(raw: &[OsString]) -> Result<Cli, ExitCode> {
    let mut command_line = command_line();
    let error = match command_line
        .try_get_matches_from_mut(raw)
        .and_then(|mut matches| Cli::from_arg_matches_mut(&mut matches))
    {
        Ok(cli) => return Ok(cli),
        Err(error) => error,
    };
    match error.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => match error.print() {
            // A reader that closes the pipe early (`nbm --help | head`) wants no more.
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                tell!("nbm: cannot write to stdout: {e}");
                Err(ExitCode::from(1))
            }
            _ => Err(ExitCode::SUCCESS),
        },
        // Alone, `nbm` says so rather than printing the whole help to stderr.
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            tell!("nbm: no command given (try 'nbm --help')");
            Err(ExitCode::from(2))
        }
        _ => {
            let help = help_hint(&command_line, raw);
            tell!("nbm: {} (try '{help}')", clap_one_line(&error));
            Err(ExitCode::from(2))
        }
    }
}

/// Where the options of the command in `raw` are described: its own help when it names one.
fn help_hint(command_line: &clap::Command, raw: &[OsString]) -> String {
    match raw.get(1).and_then(|name| name.to_str()) {
        Some(name) if name != "help" && command_line.find_subcommand(name).is_some() => {
            format!("nbm {name} --help")
        }
        _ => "nbm --help".to_string(),
    }
}

/// clap's message on one line: the error with its list (the missing arguments, the possible
/// values) and its tips ("a similar argument exists"), without the usage and the pointer to
/// the help, which the caller replaces by its own.
fn clap_one_line(error: &clap::Error) -> String {
    let rendered = error.render().to_string();
    rendered
        .trim_start_matches("error: ")
        .split("\n\n")
        .take_while(|part| !part.starts_with("Usage:") && !part.starts_with("For more information"))
        .map(|part| {
            let mut lines = part.lines().map(str::trim).filter(|line| !line.is_empty());
            let head = lines.next().unwrap_or_default();
            let list: Vec<&str> = lines.collect();
            if list.is_empty() {
                head.to_string()
            } else {
                format!("{head} {}", list.join(", "))
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Messages with several lines (every error of a descriptor) joined into one.
fn one_line(message: &str) -> String {
    message.lines().collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks of every command and option.
    #[test]
    fn the_command_line_is_consistent() {
        super::command_line().debug_assert();
    }
}
