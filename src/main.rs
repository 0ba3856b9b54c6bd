//! The `bernstein` command: the app (default) and headless commands.

mod cli;

use std::process::ExitCode;

/// Trial records are megabytes that come and go with every re-learn; mimalloc keeps
/// freed pages for reuse where glibc's malloc returns them to the kernel.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let matches = cli::command().get_matches();
    match cli::dispatch(&matches) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
