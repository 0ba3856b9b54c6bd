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

/// A small comparison: every learner, 12 rollouts, 2 seeds, K = 4, B = 10.
const SMALL_COMPARE: [&str; 9] = [
    "compare",
    "--budget",
    "14",
    "--seeds",
    "2",
    "--rollouts-per-update",
    "4",
    "--basis",
    "10",
];

#[test]
fn compare_writes_every_learner_with_its_curve_and_ilc_is_run_bit_for_bit() {
    let mut args = SMALL_COMPARE.to_vec();
    args.extend(["--json", "-"]);
    let doc = json_of(&args);
    let learners = doc["learners"].as_array().expect("learners");
    let keys: Vec<&str> = learners
        .iter()
        .map(|l| l["key"].as_str().unwrap())
        .collect();
    assert_eq!(keys, ["ilc", "cmaes", "pi2", "pibb", "model"]);
    for l in learners {
        for field in [
            "label",
            "settings",
            "rollouts_to_1mm",
            "rollouts_to_0_1mm",
            "rollouts_to_basis_optimum",
            "seeds_rollouts_to_1mm",
            "final_rms",
            "basis_fit",
            "basis_optimum",
            "curve",
        ] {
            assert!(l.get(field).is_some(), "{}: {field}", l["key"]);
        }
    }
    assert!(doc["plant"].is_object() && doc["seconds"].is_number());
    // The reward learners: the mean policy, then K + 1 rollouts an update (CMA-ES: its
    // population λ = 4 + ⌊3 ln 20⌋ = 12, and the mean), within budget.
    let counts = |l: &serde_json::Value| -> Vec<u64> {
        l["curve"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["rollouts"].as_u64().unwrap())
            .collect()
    };
    assert_eq!(counts(&learners[1]), [1, 14]);
    assert_eq!(counts(&learners[2]), [1, 6, 11]);
    // The basis optimum lies below v_d fitted in the basis.
    let (fit, optimum) = (num(&doc["basis_fit"]), num(&doc["basis_optimum"]));
    assert!(optimum > 0.0 && optimum < fit, "{optimum} {fit}");
    assert_eq!(num(&learners[2]["basis_fit"]), fit);
    // Not within a budget of 14: null.
    assert!(learners[2]["rollouts_to_0_1mm"].is_null());
    // ILC's curve is `run`'s error per trial, to the last bit.
    let run = json_of(&["run", "--trials", "14", "--json", "-"]);
    let trials = run["trials"].as_array().unwrap();
    let curve = learners[0]["curve"].as_array().unwrap();
    assert_eq!(curve.len(), 14);
    for (p, t) in curve.iter().zip(trials) {
        assert_eq!(num(&p["rms_median"]), num(&t["rms_pos_err"]));
    }
}

#[test]
fn compare_writes_its_csv_and_figure_and_refuses_a_budget_below_one_update() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png, svg) = (
        dir.path().join("c.csv"),
        dir.path().join("c.png"),
        dir.path().join("c.svg"),
    );
    let mut args: Vec<String> = SMALL_COMPARE.iter().map(|s| s.to_string()).collect();
    args.extend(["--learners".into(), "ilc,pibb".into()]);
    // The figures need the app's build (its fonts and rasteriser).
    let figures = cfg!(feature = "app");
    for (flag, path) in [("--csv", &csv), ("--png", &png), ("--svg", &svg)] {
        if flag != "--csv" && !figures {
            continue;
        }
        args.push(flag.into());
        args.push(path.display().to_string());
    }
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = bernstein(&refs);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("learner,rollouts,rms_median_m,rms_q25_m,rms_q75_m\n"));
    assert_eq!(text.lines().filter(|l| l.starts_with("ilc,")).count(), 14);
    assert!(text.lines().any(|l| l.starts_with("basis_fit,0,")));
    assert!(text.lines().any(|l| l.starts_with("basis_optimum,0,")));
    if figures {
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
        assert!(
            std::fs::read_to_string(&svg)
                .unwrap()
                .contains("rollouts executed")
        );
    }

    let out = bernstein(&["compare", "--budget", "5"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--budget") && err.contains('5'), "{err}");
    let out = bernstein(&["compare", "--learners", "ilc,ddpg"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("ddpg"));
}
