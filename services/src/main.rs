//! The `hydrotwin` command line.

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;
use hydrotwin_service::cli;

fn main() -> ExitCode {
    match cli::run(cli::Cli::parse()) {
        Ok(output) => {
            // a closed pipe (`| head`) is not an error of the command
            match writeln!(std::io::stdout().lock(), "{output}") {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("error: writing stdout: {e}");
                    ExitCode::FAILURE
                }
                _ => ExitCode::SUCCESS,
            }
        }
        Err(error) => {
            // One line: the error with its context chain.
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
