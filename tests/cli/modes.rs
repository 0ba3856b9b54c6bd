//! The experiment subcommands of the command line: `reach`, `geodesic`, `variability`,
//! `contrast` (JSON on standard output, bad input).

use std::process::Command;

fn bernstein(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .output()
        .expect("the binary starts")
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = bernstein(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The human summary goes to stderr when the JSON takes stdout.
    assert!(!out.stderr.is_empty());
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn reach_writes_its_numbers() {
    let doc = json_of(&["reach", "--target=-0.05,0.3", "--json", "-"]);
    assert_eq!(doc["settings"]["stiffness"], 10.0);
    assert_eq!(doc["settings"]["target"][0], -0.05);
    let s = &doc["summary"];
    assert!(num(&s["final_error"]) < 1e-3);
    assert_eq!(s["speed_peaks"], 1);
    assert!(num(&s["energy_residual"]) < 1e-4 * num(&s["energy_initial"]));
}

#[test]
fn geodesic_distance_is_the_shortest() {
    let doc = json_of(&["geodesic", "--steps", "200", "--json", "-"]);
    let d = num(&doc["distance"]);
    assert!(d > 0.0 && d <= num(&doc["shortest_other"]));
    assert!(num(&doc["range_jt"]["length"]) >= d);
    assert!(num(&doc["transversal"]["residual"]) <= 1e-9);
}

#[test]
fn variability_and_contrast_write_their_numbers() {
    let doc = json_of(&[
        "variability",
        "--cases",
        "3",
        "--trials",
        "2",
        "--mode",
        "null",
        "--json",
        "-",
    ]);
    assert_eq!(doc["initial_postures"].as_array().unwrap().len(), 3);
    assert!(num(&doc["ideal"]["ratio"]) < 1e-6);
    let doc = json_of(&[
        "contrast",
        "--null-space",
        "centre",
        "--dt",
        "0.004",
        "--json",
        "-",
    ]);
    assert!(num(&doc["primary"]["ik_endpoint_error_max"]) < 1e-9);
    assert!(num(&doc["ik_paths_rms_difference"]) > 1e-3);
    assert!(num(&doc["ik_paths_endpoint_difference_max"]) < 1e-9);
}

#[test]
fn bad_experiment_input_names_the_field() {
    for (args, field) in [
        (&["reach", "--target", "1,1"][..], "reach.target"),
        (&["reach", "--target", "nan,0.3"][..], "reach.target.x"),
        (&["variability", "--cases", "1"][..], "variability.cases"),
        (
            &["variability", "--spread", "-2"][..],
            "variability.spread_deg",
        ),
        (&["contrast", "--bandwidth", "0"][..], "contrast.bandwidth"),
        (&["geodesic", "--steps", "3"][..], "geodesic.steps"),
    ] {
        let out = bernstein(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field), "{args:?}: {err}");
    }
}
