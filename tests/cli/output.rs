//! Output files of the command line: checked before the work, written atomically, never
//! mixing two runs, and what finished written when a run is interrupted.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_bernstein")
}

fn bernstein(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("the binary starts")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn first_line(out: &Output) -> String {
    text(&out.stderr).lines().next().unwrap_or("").to_string()
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `bernstein args` under a file-size limit of `blocks` (`ulimit -f`), with SIGXFSZ ignored
/// so that a write past the limit fails with EFBIG as on a full disk.
fn under_file_size_limit(blocks: u32, args: &[&str], cwd: &Path) -> Output {
    let script = format!("trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" \"$@\"");
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("sh starts")
}

#[test]
fn a_full_disk_keeps_the_old_json_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let out = bernstein(&["run", "--trials", "1", "--json", json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let old = std::fs::read(&json).unwrap();
    assert!(old.len() < 4096, "the first file fits under the limit");

    // 100 trials of JSON are ~30 kB; the limit is at most 8 kB.
    let out = under_file_size_limit(
        8,
        &["run", "--trials", "100", "--json", "out.json"],
        dir.path(),
    );
    assert!(!out.status.success());
    let line = first_line(&out);
    assert!(
        line.contains("--json") && line.contains("out.json"),
        "{line}"
    );
    assert_eq!(std::fs::read(&json).unwrap(), old, "the old file is intact");
    serde_json::from_slice::<serde_json::Value>(&old).unwrap();
    assert_eq!(names(dir.path()), ["out.json"], "no temporary file is left");

    // The same for a file that did not exist: it stays absent.
    let out = under_file_size_limit(
        8,
        &["run", "--trials", "100", "--json", "new.json"],
        dir.path(),
    );
    assert!(!out.status.success());
    assert_eq!(names(dir.path()), ["out.json"]);
}

#[test]
fn a_full_disk_leaves_no_cut_csv_and_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    // A trial's CSV is ~600 kB; the limit is at most 64 kB.
    let out = under_file_size_limit(64, &["run", "--trials", "3", "--csv", "csv"], dir.path());
    assert!(!out.status.success());
    let line = first_line(&out);
    assert!(
        line.contains("--csv") && line.contains("trial-001.csv"),
        "{line}"
    );
    assert!(
        names(&dir.path().join("csv")).is_empty(),
        "no file half-written"
    );
}

#[test]
fn an_unwritable_output_is_refused_before_any_trial() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("sub")).unwrap();
    let missing = d.join("missing").join("out.json");
    let wrong_ext = d.join("out.txt");
    let sub = d.join("sub");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--json", "/proc/x.json"], "/proc/x.json"),
        (vec!["--json", missing.to_str().unwrap()], "missing"),
        (vec!["--json", wrong_ext.to_str().unwrap()], "out.txt"),
        (vec!["--json", sub.to_str().unwrap()], "sub"),
        (vec!["--csv", "/proc/csv"], "/proc/csv"),
        (vec!["--csv", "/proc/self/status/csv"], "/proc/self/status"),
    ];
    for (extra, named) in cases {
        let mut args = vec!["run", "--trials", "3"];
        args.extend(&extra);
        let out = bernstein(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let line = first_line(&out);
        assert!(
            line.contains(extra[0]) && line.contains(named),
            "{args:?}: {line}"
        );
        // The per-trial table is printed after the trials: none ran.
        assert!(out.stdout.is_empty(), "{args:?}: {}", text(&out.stdout));
    }
    assert_eq!(names(d), ["sub"]);
}

#[test]
fn a_csv_directory_of_an_earlier_run_is_refused_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("csv");
    let csv_arg = csv.to_str().unwrap();
    let out = bernstein(&["run", "--trials", "5", "--csv", csv_arg]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let first = names(&csv);
    assert_eq!(first.len(), 6);

    let out = bernstein(&["run", "--trials", "2", "--csv", csv_arg]);
    assert_eq!(out.status.code(), Some(1));
    let line = first_line(&out);
    assert!(
        line.contains("--csv") && line.contains(csv_arg) && line.contains("--force"),
        "{line}"
    );
    assert_eq!(names(&csv), first, "nothing was touched");

    let out = bernstein(&["run", "--trials", "2", "--csv", csv_arg, "--force"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        names(&csv),
        ["ideal.csv", "trial-001.csv", "trial-002.csv"],
        "only the new run's files"
    );
}

#[cfg(unix)]
#[test]
fn a_repeated_sigterm_mid_run_writes_the_finished_trials() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let csv = dir.path().join("csv");
    let mut child = Command::new(bin())
        .args(["run", "--trials", "10000", "--json"])
        .arg(&json)
        .arg("--csv")
        .arg(&csv)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until a few trials have been written, then ask it to stop.
    let start = Instant::now();
    while !csv.join("trial-003.csv").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no trial finished"
        );
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended early: {status}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    // Twice at once, as `timeout` does (to the process and to its group): a repeated
    // SIGTERM still writes what finished.
    crate::common::sigterm_twice(child.id());
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success(), "an interrupted run exits non-zero");
    assert!(
        first_line(&out).contains("interrupted at trial"),
        "{}",
        text(&out.stderr)
    );

    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).unwrap()).expect("the JSON is valid");
    let trials = doc["trials"].as_array().unwrap();
    let done = trials.len();
    assert!((3..10_000).contains(&done), "{done}");
    for (i, t) in trials.iter().enumerate() {
        assert_eq!(t["trial"], i + 1);
    }
    assert_eq!(doc["error"], format!("interrupted at trial {}", done + 1));

    // Every trial's CSV is there and whole: a header and one row per sample.
    let rows = doc["steps"].as_u64().unwrap() as usize + 2;
    let files = names(&csv);
    assert_eq!(files.len(), done + 1, "the trials and ideal.csv");
    for name in files {
        let body = std::fs::read_to_string(csv.join(&name)).unwrap();
        assert_eq!(body.lines().count(), rows, "{name}");
        assert!(body.ends_with('\n'), "{name}");
    }
}

#[cfg(feature = "app")]
#[test]
fn screenshot_refuses_a_format_it_cannot_write_and_keeps_the_file() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["jpg", "webp", "bmp"] {
        let path = dir.path().join(format!("k.{ext}"));
        std::fs::write(&path, b"precious").unwrap();
        let out = bernstein(&[
            "screenshot",
            "--trials",
            "1",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1), "{ext}");
        let line = first_line(&out);
        assert!(
            line.contains("--out") && line.contains(&format!("k.{ext}")) && line.contains(".png"),
            "{line}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"precious");
    }
}

#[test]
fn an_existing_file_survives_every_writing_command_that_fails() {
    let dir = tempfile::tempdir().unwrap();
    // Each command writes the file it is given; `--dt -1` makes each fail.
    let cases: &[(&str, &[&str])] = &[
        ("run.json", &["run", "--json"]),
        ("fig.svg", &["figure", "--fig", "5", "--out"]),
        ("shot.png", &["screenshot", "--out"]),
        ("rec.gif", &["record", "--out"]),
        ("reach.json", &["reach", "--json"]),
        ("map.json", &["sweep", "--trials", "1", "--json"]),
        ("hw.json", &["handwriting", "--json"]),
    ];
    for (name, args) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, b"keep").unwrap();
        let mut argv: Vec<&str> = args.to_vec();
        let p = path.to_str().unwrap();
        argv.extend([p, "--dt", "-1"]);
        let out = bernstein(&argv);
        assert_ne!(out.status.code(), Some(0), "{argv:?}");
        assert_eq!(
            std::fs::read(&path).unwrap(),
            b"keep",
            "{argv:?}: {}",
            text(&out.stderr)
        );
    }
    // Nothing beside the files: no temporary left behind.
    let left: Vec<String> = names(dir.path());
    assert_eq!(left.len(), cases.len(), "{left:?}");
}
