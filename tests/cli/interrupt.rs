//! Every long command stopped mid-run by SIGTERM (twice at once, as `timeout` sends it to
//! the process and its group) writes what had finished, marked partial, and exits 130:
//! the gain map's cells, the comparison's curves, the handwriting trials, the GIF's frames.
//! (`run` keeps its trials: `output::a_repeated_sigterm_mid_run_writes_the_finished_trials`.)
#![cfg(target_os = "linux")]

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Processor time `pid` has used [s] (user and system, from /proc; 100 ticks a second,
/// Linux's USER_HZ).
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    // The fields after the command's name, which is in parentheses and may hold spaces.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // utime and stime are the 14th and 15th fields, the 12th and 13th after the name.
    (ticks(11) + ticks(12)) / 100.0
}

/// `bernstein args` in `dir`, stopped by two SIGTERMs once it has worked `cpu` seconds of
/// processor time (mid-run: each command here would take minutes).
fn stopped(args: &[&str], dir: &Path, cpu: f64) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .current_dir(dir)
        .env("WGPU_BACKEND", "vulkan")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let start = Instant::now();
    while cpu_seconds(child.id()) < cpu {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            panic!(
                "{args:?} ended before it was stopped: {status}\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "{args:?} did not start working"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    crate::common::sigterm_twice(child.id());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).expect("the JSON is written");
    serde_json::from_str(&text).expect("the JSON is whole")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn an_interrupted_gain_map_writes_its_cells_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "sweep",
        "--x",
        "kappa=1:100:log:64",
        "--y",
        "phi=0.5:50:log:64",
        "--trials",
        "1",
        "--json",
        "map.json",
        "--csv",
        "map.csv",
    ];
    let out = stopped(&args, dir.path(), 3.0);
    assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
    let doc = json(&dir.path().join("map.json"));
    assert_eq!(doc["complete"], false);
    assert_eq!(doc["cells_total"], 64 * 64);
    let cells = doc["cells"].as_array().unwrap();
    assert!((1..64 * 64).contains(&cells.len()), "{}", cells.len());
    // Each a whole cell: its error, or its failure (a diverging corner of the map).
    for c in cells {
        assert!(c["final_rms"].is_number() || c["error"].is_object(), "{c}");
    }
    // The CSV has the same cells: a header and one row each.
    let csv = std::fs::read_to_string(dir.path().join("map.csv")).unwrap();
    assert_eq!(csv.lines().count(), cells.len() + 1);
}

#[test]
fn an_interrupted_comparison_writes_its_curves_so_far() {
    let dir = tempfile::tempdir().unwrap();
    // Without the basis optimum, searched before the learners: ILC begins at once.
    let args = [
        "compare",
        "--budget",
        "10000",
        "--seeds",
        "64",
        "--no-basis-optimum",
        "--json",
        "c.json",
        "--csv",
        "c.csv",
    ];
    let out = stopped(&args, dir.path(), 3.0);
    assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
    let doc = json(&dir.path().join("c.json"));
    assert_eq!(doc["partial"], true);
    assert_eq!(doc["budget"], 10_000);
    let learners = doc["learners"].as_array().unwrap();
    let ilc = learners
        .iter()
        .find(|l| l["key"] == "ilc")
        .expect("ILC, the first learner, has begun");
    let curve = ilc["curve"].as_array().unwrap();
    assert!(!curve.is_empty());
    // Its rollouts so far, in order, fewer than the budget.
    let rollouts: Vec<u64> = curve
        .iter()
        .map(|p| p["rollouts"].as_u64().unwrap())
        .collect();
    assert!(rollouts.windows(2).all(|w| w[0] < w[1]), "{rollouts:?}");
    assert!(*rollouts.last().unwrap() < 10_000);
    let csv = std::fs::read_to_string(dir.path().join("c.csv")).unwrap();
    assert!(csv.lines().filter(|l| l.starts_with("ilc,")).count() == curve.len());
}

#[test]
fn an_interrupted_handwriting_run_writes_its_trials_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "handwriting",
        "--trials",
        "500",
        "--json",
        "hw.json",
        "--csv",
        "csv",
    ];
    let out = stopped(&args, dir.path(), 4.0);
    assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
    let doc = json(&dir.path().join("hw.json"));
    let trials = doc["trials"].as_array().unwrap();
    let done = trials.len();
    assert!(done < 500);
    for (i, t) in trials.iter().enumerate() {
        assert_eq!(t["trial"], i + 1);
    }
    assert_eq!(doc["error"], format!("interrupted at trial {}", done + 1));
    // ideal.csv and one file per trial that finished.
    let files = std::fs::read_dir(dir.path().join("csv")).unwrap().count();
    assert_eq!(files, done + 1);
}

#[cfg(feature = "app")]
#[test]
fn an_interrupted_recording_writes_its_frames_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "record", "--trials", "200", "--fps", "20", "--width", "160", "--height", "100", "--out",
        "r.gif",
    ];
    let out = stopped(&args, dir.path(), 3.0);
    let line = String::from_utf8_lossy(&out.stdout).into_owned();
    let bytes = std::fs::read(dir.path().join("r.gif")).expect("the GIF is written");
    let (w, h, f) = crate::record::frames(&bytes);
    assert_eq!((w, h), (160, 100));
    let frames = f.len();
    // T = 2 s at 2× speed and 20 fps: 20 frames a trial, 4000 in all.
    assert!((1..4000).contains(&frames), "{frames}");
    assert!(
        line.contains(&format!("interrupted after {frames} of 4000 frames")),
        "{line}"
    );
}
