//! Handwriting (Sections 7–8) through the public API and the command line: the presets on
//! every surface learn as docs/handwriting.md ("What learning shows") expects, bad inputs are refused with the field
//! named, and `bernstein handwriting --json` writes the documented fields.

use std::process::Command;

use bernstein::sim::paper::handwriting::HandwritingRun;
use bernstein::sim::task::handwriting::{HandwritingTask, PressingForce};
use bernstein::sim::task::handwriting_presets as hw;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bernstein"))
}

#[test]
fn every_surface_learns_to_write_and_press() {
    for name in hw::names() {
        let mut run = HandwritingRun::new(&hw::builtin(name).unwrap()).unwrap();
        run.run(12).unwrap();
        let m = run.metrics();
        let (first, last) = (m[0], m[m.len() - 1]);
        // Tens of mm at first, well below a millimetre after 12 trials.
        assert!(first.rms_tangential_err > 0.01, "{name}: {first:?}");
        assert!(last.rms_tangential_err < 1e-3, "{name}: {last:?}");
        assert!(
            last.max_force_err < 0.5 * first.max_force_err,
            "{name}: {last:?}"
        );
        // Early trials would lift the pen on a few per cent of the samples; reported.
        assert!(
            first.lift_fraction > 0.0 && first.min_force < 0.0,
            "{name}: {first:?}"
        );
        assert_eq!(last.lift_fraction, 0.0, "{name}");
        assert!(m.iter().all(|m| m.max_phi < 1e-8), "{name}: contact drift");
    }
}

#[test]
fn bad_inputs_are_refused_with_the_field_named() {
    let base = hw::default_settings();
    let mut s = base.clone();
    s.gains.force_gain = 1.5;
    let e = HandwritingTask::new(&s).unwrap_err().to_string();
    assert!(e.contains("gains.force_gain"), "{e}");
    let mut s = base.clone();
    s.task.pressing_force = PressingForce::Constant(-1.0);
    let e = HandwritingTask::new(&s).unwrap_err().to_string();
    assert!(e.contains("task.pressing_force"), "{e}");
    let mut s = base.clone();
    s.task.assemble = false;
    s.task.initial_posture_deg[1] += 2.0;
    let e = HandwritingTask::new(&s).unwrap_err().to_string();
    assert!(
        e.contains("task.initial_posture_deg") && e.contains("assemble"),
        "{e}"
    );
    let src = include_str!("../../assets/presets/handwriting-sphere.toml")
        .replace("radius = 0.20", "radius = -0.20");
    let e = HandwritingTask::new(&hw::parse("bad", &src).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("surface.radius"), "{e}");
    // A preset's force profile with a key of no meaning, or a word for a force, is
    // refused naming the field and the shapes it takes (not a type of the program).
    let table = include_str!("../../assets/presets/handwriting-table.toml");
    let line = table
        .lines()
        .find(|l| l.starts_with("pressing_force"))
        .unwrap();
    for bad in [
        "pressing_force = { times = [0.0, 1.0], values = [1.0, 1.0], extra = 1 }",
        "pressing_force = \"big\"",
    ] {
        let e = hw::parse("bad", &table.replace(line, bad))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("task.pressing_force") && e.contains("a profile") && !e.contains("enum"),
            "{e}"
        );
    }
}

#[test]
fn the_command_writes_the_table_and_the_json() {
    let out = bin()
        .args([
            "handwriting",
            "--preset",
            "handwriting-incline",
            "--trials",
            "2",
            "--json",
            "-",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("rms Δx_t mm") && err.contains("proposed"),
        "{err}"
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["surface"]["kind"], "plane");
    assert_eq!(j["dt"], 0.001);
    assert_eq!(j["duration"], 2.0);
    assert!(j["ideal"]["sigma_d_range"].as_array().unwrap().len() == 2);
    let trials = j["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 2);
    for key in [
        "trial",
        "rms_tangential_err",
        "max_tangential_err",
        "rms_force_err",
        "max_force_err",
        "min_force",
        "lift_fraction",
        "max_phi",
        "rms_v_err",
        "rms_q_err",
    ] {
        assert!(trials[1][key].is_number(), "{key}");
    }
    assert!(j["error"].is_null());
    // --surface swaps the surface; a bad preset name or value is a usage error.
    let out = bin()
        .args([
            "handwriting",
            "--surface",
            "cylinder",
            "--trials",
            "1",
            "--json",
            "-",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["surface"]["kind"], "cylinder");
    let out = bin()
        .args(["handwriting", "--preset", "nope"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no such built-in handwriting preset"));
    let out = bin()
        .args(["handwriting", "--force-gain", "1.2", "--trials", "1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("gains.force_gain"));
}

#[test]
fn csv_writes_the_ideal_and_each_trial_and_never_mixes_two_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hw");
    let run = |extra: &[&str]| {
        bin()
            .args(["handwriting", "--trials", "2", "--csv"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["ideal.csv", "trial-001.csv", "trial-002.csv"]);
    let trial = std::fs::read_to_string(out.join("trial-002.csv")).unwrap();
    assert!(trial.starts_with("t,q1,q2,q3,q4,x,y,z,"));
    // 2 s at 1 ms: 2001 samples and the header.
    assert_eq!(trial.lines().count(), 2002);
    // A second run into the same directory is refused before the work…
    let o = run(&[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--csv") && err.contains("--force"), "{err}");
    // …and with --force replaces the earlier run's files.
    let o = bin()
        .args(["handwriting", "--trials", "1", "--force", "--csv"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("trial-002.csv").exists());
    assert!(out.join("trial-001.csv").exists());
}

#[test]
fn the_common_compensation_option_is_applied_not_ignored() {
    for (option, json) in [
        ("none", "none"),
        ("null-space", "null-space"),
        ("full", "full"),
    ] {
        let out = bin()
            .args(["handwriting", "--trials", "1", "--compensation", option])
            .args(["--json", "-"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let found = doc.pointer("/params/gravity/compensation");
        assert_eq!(found.and_then(|v| v.as_str()), Some(json), "{doc:#}");
    }
}
