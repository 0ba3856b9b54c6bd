//! The headless command line: `run` (table, JSON, CSV), `bench`, bad input.

use std::process::Command;

fn bernstein(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .output()
        .expect("the binary starts")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn run_writes_json_with_every_setting_and_per_trial_metrics() {
    let out = bernstein(&["run", "--trials", "3", "--json", "-"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(doc["dt"], 0.001);
    assert_eq!(doc["duration"], 2.0);
    assert_eq!(doc["params"]["gains"]["stiffness"], 10.0);
    assert_eq!(doc["params"]["gains"]["learning_gain"], 10.0);
    assert_eq!(doc["params"]["arm"]["lengths"][2], 0.095);
    assert_eq!(doc["params"]["task"]["initial_posture_deg"][0], 21.02);
    let vmax = doc["ideal"]["v_max"].as_array().unwrap();
    assert!(vmax.iter().all(|v| v.as_f64().unwrap() > 0.1));
    let trials = doc["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 3);
    for (i, t) in trials.iter().enumerate() {
        assert_eq!(t["trial"], i + 1);
        for key in ["rms_pos_err", "max_pos_err", "rms_v_err", "rms_q_err"] {
            assert!(t[key].as_f64().unwrap() > 0.0, "{key}");
        }
        assert!(t["max_pos_err"].as_f64() >= t["rms_pos_err"].as_f64());
    }
    // The table goes to stderr when JSON takes stdout.
    let table = text(&out.stderr);
    assert!(
        table.contains("trial") && table.lines().count() >= 4,
        "{table}"
    );
}

#[test]
fn run_prints_a_table_and_writes_csv_series() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let csv = dir.path().join("csv");
    let out = bernstein(&[
        "run",
        "--trials",
        "2",
        "--json",
        json.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    let rows: Vec<&str> = table.lines().collect();
    assert_eq!(rows.len(), 3, "{table}");
    assert!(rows[0].contains("rms|dx| [mm]"));
    assert!(json.exists());
    for name in ["trial-001.csv", "trial-002.csv", "ideal.csv"] {
        let body = std::fs::read_to_string(csv.join(name)).unwrap();
        let mut lines = body.lines();
        let header = lines.next().unwrap();
        assert!(header.starts_with("t,q1,q2,q3,q4"), "{name}: {header}");
        let cols = header.split(',').count();
        let data: Vec<&str> = lines.collect();
        assert_eq!(data.len(), 2001, "{name}");
        assert!(data.iter().all(|l| l.split(',').count() == cols));
        let last_t: f64 = data[2000].split(',').next().unwrap().parse().unwrap();
        assert!((last_t - 2.0).abs() < 1e-12);
    }
}

#[test]
fn bad_input_is_a_clear_error_and_a_non_zero_exit() {
    let cases: &[(&[&str], &str)] = &[
        (&["run", "--trials", "0"], "trials"),
        (&["run", "--trials", "100000"], "10 000"),
        (&["run", "--dt", "-1"], "task.dt"),
        (&["run", "--dt", "5"], "task.dt"),
        (&["run", "--preset", "nope"], "nope"),
        (
            &["run", "--config", "/nonexistent.toml"],
            "/nonexistent.toml",
        ),
    ];
    for (args, needle) in cases {
        let out = bernstein(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = text(&out.stderr);
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` should mention `{needle}`"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[gains]\nstiffness = -3\n").unwrap();
    let out = bernstein(&["run", "--config", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("missing field"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn a_diverging_config_reports_the_trial_and_keeps_the_finished_ones() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("wild.toml");
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/presets/paper-alpha.toml"
    ))
    .unwrap()
    .replace("learning_gain = 10.0", "learning_gain = 1e7");
    std::fs::write(&cfg, src).unwrap();
    let out = bernstein(&[
        "run",
        "--config",
        cfg.to_str().unwrap(),
        "--trials",
        "5",
        "--json",
        "-",
    ]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(err.contains("trial 2 failed (1 trials finished)"), "{err}");
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["trials"].as_array().unwrap().len(), 1);
    assert!(doc["error"].as_str().unwrap().contains("t = "));
}

#[test]
fn bench_prints_the_median_on_its_last_line() {
    let out = bernstein(&["bench", "--repeat", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let last = stdout.lines().last().unwrap();
    assert!(
        last.starts_with("median ") && last.ends_with(" ms per experiment"),
        "{last}"
    );
    let ms: f64 = last.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(ms > 0.0);
}

#[test]
fn run_with_the_gravity_preset_reports_what_v_takes_over() {
    let out = bernstein(&[
        "run",
        "--preset",
        "paper-alpha-gravity",
        "--trials",
        "2",
        "--json",
        "-",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(doc["params"]["gravity"]["compensation"], "null-space");
    let g = &doc["gravity"];
    assert_eq!(g["compensation"], "null-space");
    assert!(g["rms_task_force"].as_f64().unwrap() > 1.0, "{g}");
    assert!(g["rms_g2"].as_f64().unwrap() > 0.1, "{g}");
    // g2 fed forward: the ideal joint motion is Section 5's.
    assert!(g["rms_q_shift"].as_f64().unwrap() < 1e-9, "{g}");
    assert!(text(&out.stderr).contains("compensation null-space"));
    // The horizontal preset has no gravity section.
    let out = bernstein(&["run", "--trials", "1", "--json", "-"]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc["gravity"].is_null());
}

#[test]
fn gravity_flags_put_any_preset_in_a_vertical_plane() {
    let out = bernstein(&[
        "run",
        "--gravity",
        "9.81",
        "--compensation",
        "full",
        "--trials",
        "2",
        "--json",
        "-",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["params"]["gravity"]["acceleration"], 9.81);
    assert_eq!(doc["gravity"]["compensation"], "full");
    // Full compensation is Section 5: the paper's trial-1 error.
    let plain = bernstein(&["run", "--trials", "2", "--json", "-"]);
    let plain: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    let (a, b) = (
        doc["trials"][1]["rms_pos_err"].as_f64().unwrap(),
        plain["trials"][1]["rms_pos_err"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
    // A bad g is named.
    let bad = bernstein(&["run", "--gravity", "-1"]);
    assert!(!bad.status.success());
    assert!(
        text(&bad.stderr).contains("gravity.acceleration"),
        "{}",
        text(&bad.stderr)
    );
}

#[test]
fn run_in_another_world_writes_the_true_arm_and_the_measured_error() {
    let out = bernstein(&[
        "run",
        "--trials",
        "3",
        "--plant-error",
        "mass=+20%,length=[+1%,0,0,0]",
        "--noise-x",
        "1e-4",
        "--noise-seed",
        "5",
        "--disturbance",
        "curl=5",
        "--json",
        "-",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let masses = v["plant"]["true_arm"]["masses"].as_array().unwrap();
    let model = v["params"]["arm"]["masses"].as_array().unwrap();
    for (t, m) in masses.iter().zip(model) {
        assert_eq!(t.as_f64().unwrap(), m.as_f64().unwrap() * 1.2);
    }
    assert_eq!(
        v["params"]["plant"]["error"],
        "mass=+20%,length=[+1%,+0%,+0%,+0%]"
    );
    assert_eq!(v["noise"]["x"], 1e-4);
    assert_eq!(v["disturbance"]["curl"], 5.0);
    assert!(v["model_ideal"]["rms_diff_from_true"].as_f64().unwrap() > 0.0);
    for t in v["trials"].as_array().unwrap() {
        assert!(t["rms_pos_err_measured"].as_f64().unwrap() > 0.0);
    }
    // The table has the measured column; the paper's world has neither.
    assert!(text(&out.stderr).contains("measured [mm]"));
    let paper = bernstein(&["run", "--trials", "1", "--json", "-"]);
    let p: serde_json::Value = serde_json::from_slice(&paper.stdout).unwrap();
    for key in ["plant", "noise", "disturbance", "learning", "model_ideal"] {
        assert!(p.get(key).is_none(), "{key} in the paper's JSON");
    }
    assert!(p["trials"][0].get("rms_pos_err_measured").is_none());
    assert!(p["params"].get("plant").is_none());
}

#[test]
fn the_model_based_modes_note_that_they_leave_the_world_out() {
    let out = bernstein(&["reach", "--plant-error", "mass=+20%"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("runs the model's arm"),
        "{}",
        text(&out.stderr)
    );
    let out = bernstein(&["contrast", "--plant-error", "mass=+20%"]);
    assert!(!text(&out.stderr).contains("runs the model's arm"));
}

#[test]
fn runs_that_failed_exit_non_zero_and_still_write_what_finished() {
    let dir = tempfile::tempdir().unwrap();
    let preset = |name: &str| {
        std::fs::read_to_string(format!(
            "{}/assets/presets/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    };
    let write = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let last_line = |o: &std::process::Output| {
        text(&o.stderr)
            .lines()
            .last()
            .unwrap_or_default()
            .to_string()
    };
    // The α in 0.1 s: trial 1 runs, the ideal signal's joints spin past their limit.
    let fast = write(
        "fast.toml",
        preset("paper-alpha").replace("duration = 2.0", "duration = 0.1"),
    );
    let json = dir.path().join("fast.json");
    let out = bernstein(&["run", "--config", &fast, "--trials", "1", "--json"])
        .status
        .code();
    assert_eq!(out, Some(2), "--json needs its value");
    let out = bernstein(&[
        "run",
        "--config",
        &fast,
        "--trials",
        "1",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        last_line(&out).contains("no ideal signal"),
        "{}",
        last_line(&out)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["trials"].as_array().unwrap().len(), 1);
    assert!(v["ideal_error"].is_string());
    // Handwriting whose learning gain blows trial 2 up.
    let wild = write(
        "wild.toml",
        preset("handwriting-table").replace("learning_gain = 10.0", "learning_gain = 1e300"),
    );
    let hw = dir.path().join("hw.json");
    let out = bernstein(&[
        "handwriting",
        "--config",
        &wild,
        "--trials",
        "3",
        "--json",
        hw.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        last_line(&out).contains("stopped after 1 trial:"),
        "{}",
        last_line(&out)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&hw).unwrap()).unwrap();
    assert!(v["error"].is_string());
    // A sphere too small for the α wrapped round it.
    let small = write(
        "small.toml",
        preset("handwriting-sphere").replace("radius = 0.20", "radius = 0.002"),
    );
    let out = bernstein(&["handwriting", "--config", &small]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        last_line(&out).contains("surface.radius"),
        "{}",
        last_line(&out)
    );
}

/// The run's JSON without its timing fields.
fn untimed(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    let mut doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    if let Some(o) = doc.as_object_mut() {
        o.retain(|k, _| !k.contains("seconds") && !k.ends_with("_ms"));
    }
    doc
}

#[test]
fn set_writes_any_field_of_the_preset_as_the_preset_file_would() {
    let tmp = tempfile::tempdir().unwrap();
    // The paper's preset with the masses and the curve's amplitude edited in the file.
    let src = include_str!("../../assets/presets/paper-alpha.toml")
        .replace(
            "masses = [1.96, 1.12, 0.395, 0.025]",
            "masses = [2.2, 1.1, 0.4, 0.03]",
        )
        .replace("amplitude = [0.075, 0.100]", "amplitude = [0.06, 0.09]");
    assert!(src.contains("[2.2, 1.1") && src.contains("[0.06, 0.09]"));
    let file = tmp.path().join("edited.toml");
    std::fs::write(&file, src).unwrap();
    let by_file = untimed(&bernstein(&[
        "run",
        "--trials",
        "2",
        "--config",
        file.to_str().unwrap(),
        "--json",
        "-",
    ]));
    let by_set = untimed(&bernstein(&[
        "run",
        "--trials",
        "2",
        "--set",
        "arm.masses=[2.2, 1.1, 0.4, 0.03]",
        "--set=task.curve.amplitude=[0.06,0.09]",
        "--json",
        "-",
    ]));
    assert_eq!(by_set["params"]["arm"]["masses"][0], 2.2);
    // The name of the settings differs (the file's path); the rest is the same run.
    let strip = |mut d: serde_json::Value| {
        d["params"]["name"] = serde_json::Value::Null;
        d
    };
    assert_eq!(strip(by_set), strip(by_file));

    // The modes and handwriting take it too; a wrong field is one line naming it.
    let out = bernstein(&["reach", "--set", "arm.mases=[1,2,3,4]"]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("--set arm.mases=[1,2,3,4]: unknown field `mases`"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let out = bernstein(&[
        "handwriting",
        "--trials",
        "1",
        "--set",
        "gains.force_gain=0.25",
        "--kappa",
        "7",
        "--phi",
        "4",
        "--json",
        "-",
    ]);
    let doc = untimed(&out);
    assert_eq!(doc["params"]["gains"]["force_gain"], 0.25, "{doc}");
    // The gain map's names are handwriting's gains too (eqs. 76–77).
    assert_eq!(doc["params"]["gains"]["stiffness"], 7.0, "{doc}");
    assert_eq!(doc["params"]["gains"]["learning_gain"], 4.0, "{doc}");
}
