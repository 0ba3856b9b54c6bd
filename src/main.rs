//! The `bernstein` command: the app (default) and headless commands.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// Trial records are megabytes that come and go with every re-learn; mimalloc keeps
/// freed pages for reuse where glibc's malloc returns them to the kernel.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
