//! Standard output that may fail: a reader that went away (`bernstein run | head -1`)
//! ends what is printed quietly, as Unix tools do, and the command still finishes its
//! files; any other failure (a full disk) is one error line naming standard output.

use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Result, anyhow};

/// The reader of standard output has gone: nothing more is printed.
static CLOSED: AtomicBool = AtomicBool::new(false);

/// Prints `text` to standard output (flushed, so that a failure is seen here).
pub fn print(text: &str) -> Result<()> {
    if CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == ErrorKind::BrokenPipe => {
            CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(anyhow!("cannot write to standard output: {e}")),
    }
}

/// Prints `text` and a newline.
pub fn println(text: &str) -> Result<()> {
    print(&format!("{text}\n"))
}
