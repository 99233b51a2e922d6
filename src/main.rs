//! The blinn command line: parse, dispatch to a subcommand of `cli`, and map what went wrong
//! to an exit code: 2 for bad input or usage (clap's usage errors too), 1 for anything else.

mod cli;

use cli::Command;
use std::process::ExitCode;

fn main() -> ExitCode {
    cli::mark_start();
    let result = match cli::parse() {
        Command::Render(cmd) => cli::render::run(*cmd),
        Command::Capture(cmd) => cli::capture::run(*cmd),
        Command::View(cmd) => cli::view::run(*cmd),
        Command::Bench(cmd) => cli::bench::run(*cmd),
        Command::Plan(cmd) => cli::plan::run(*cmd),
        Command::Info(args) => cli::info::run(args),
        Command::Study(cmd) => cli::study::run(cmd),
        Command::BakeAo(cmd) => cli::bake_ao::run(cmd),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("blinn: {err:#}");
            let code = err.downcast_ref::<blinn::Error>().map(blinn::Error::exit_code).unwrap_or(1);
            ExitCode::from(code as u8)
        }
    }
}
