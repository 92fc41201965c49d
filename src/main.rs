//! The `thinmap` command line. Every error reaching here is bad input or an unwritable output:
//! it is printed in one or two lines and the process exits with code 2 (1 is for failed checks).

use std::process::ExitCode;

use clap::Parser;

mod cli;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
