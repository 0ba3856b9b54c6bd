//! The `bernstein` command: the app (default) and headless commands.

mod cli;

use std::process::ExitCode;

/// Trial records are megabytes that come and go with every re-learn; mimalloc keeps
/// freed pages for reuse where glibc's malloc returns them to the kernel.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    runtime_dir();
    let matches = cli::command().get_matches();
    match cli::dispatch(&matches) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line, numbers in short form (`1e-300`, not 300 digits).
            let text = format!("{e:#}");
            let line = text.lines().next().unwrap_or("");
            // A usage error made by clap reads "error: …" already.
            let line = line.strip_prefix("error: ").unwrap_or(line);
            eprintln!("error: {}", bernstein::output::short_numbers(line));
            ExitCode::FAILURE
        }
    }
}

/// The Vulkan loader (offscreen rendering, the window) warns on every start when
/// `XDG_RUNTIME_DIR` is unset or not a directory: give it a private one, so that the first
/// line a user sees is ours.
fn runtime_dir() {
    #[cfg(unix)]
    {
        let ok =
            std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
        if ok {
            return;
        }
        // One directory per user (its owner, from /proc on Linux), reused by every run.
        use std::os::unix::fs::MetadataExt;
        let who = std::fs::metadata("/proc/self").map_or(std::process::id(), |m| m.uid());
        let dir = std::env::temp_dir().join(format!("bernstein-runtime-{who}"));
        if std::fs::create_dir_all(&dir).is_ok() {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
            // SAFETY: at the very start of `main`, before any other thread exists.
            unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
        }
    }
}
