//! Standard output that fails: a reader that goes away (`bernstein run | head -1`) ends
//! the printing quietly and the command still succeeds; a full disk (`/dev/full`) is one
//! error line naming standard output, nothing else on standard error (no summary, no
//! note before it), and exit 1; never a panic.

use std::fs::File;
use std::process::{Command, Stdio};

/// Commands that print to standard output (a table, a list, JSON to `-`).
const PRINTING: &[&[&str]] = &[
    &["presets"],
    &["run", "--trials", "2"],
    &["run", "--trials", "2", "--json", "-"],
    &["reach", "--json", "-"],
    &["geodesic", "--json", "-"],
    &["contrast", "--json", "-"],
    &["handwriting", "--trials", "1", "--json", "-"],
    &["handwriting", "--trials", "1"],
    &[
        "run",
        "--preset",
        "paper-alpha-gravity",
        "--trials",
        "1",
        "--json",
        "-",
    ],
    &["variability", "--cases", "2", "--json", "-"],
    &[
        "sweep",
        "--x",
        "kappa=5:10:lin:2",
        "--y",
        "phi=5:10:lin:2",
        "--trials",
        "1",
        "--json",
        "-",
    ],
    &["bench", "--repeat", "1", "--trials", "1"],
];

fn bernstein(args: &[&str], stdout: Stdio) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    // A piped standard output is closed at once: the reader has gone.
    drop(child.stdout.take());
    child.wait_with_output().expect("the binary ends")
}

#[test]
fn a_closed_pipe_ends_the_printing_quietly() {
    for args in PRINTING {
        let o = bernstein(args, Stdio::piped());
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            !stderr.lines().any(|l| l.starts_with("error")),
            "{args:?}: {stderr}"
        );
        assert_eq!(o.status.code(), Some(0), "{args:?}: {stderr}");
    }
}

#[test]
fn a_full_disk_is_one_error_line_naming_standard_output() {
    for args in PRINTING {
        let full = File::options().write(true).open("/dev/full").unwrap();
        let o = bernstein(args, Stdio::from(full));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: {stderr}");
        assert!(
            lines[0].starts_with("error: cannot write to standard output"),
            "{args:?}: {stderr}"
        );
        assert_eq!(o.status.code(), Some(1), "{args:?}: {stderr}");
    }
}
