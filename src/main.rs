//! `touchdown`: parse the command line, run it, map errors to exit code 2.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Before any thread starts: their allocator arenas are made as they
    // first allocate.
    touchdown::memory::one_arena_under_a_limit();
    let cli = touchdown::cli::Cli::parse();
    touchdown::sink::temporary::remove_on_interrupt();
    match touchdown::cli::run(&cli) {
        Ok(code) => ExitCode::from(code as u8),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
