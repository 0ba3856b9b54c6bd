//! Bad input gets a typed error naming the field, value or time; never a panic, a hang
//! or a corrupted session. Presets round-trip through TOML.

use bernstein::sim::paper::ilc::check_trial_count;
use bernstein::sim::task::settings::LearningGain;
use bernstein::sim::task::spec::CurveSpec;
use bernstein::sim::{Anchor, MAX_TRIALS, Session4, Settings, Setup, SimError, task::presets};

fn paper() -> Settings {
    presets::paper()
}

fn err_of(s: &Settings) -> SimError {
    match Setup::<4>::new(s) {
        Ok(_) => panic!("settings were accepted"),
        Err(e) => e,
    }
}

fn assert_names(e: &SimError, field: &str, value: &str) {
    let m = e.to_string();
    assert!(
        m.contains(field) && m.contains(value),
        "`{m}` should name `{field}` and `{value}`"
    );
}

#[test]
fn non_positive_or_nan_gains_are_refused_by_name() {
    type Case = (fn(&mut Settings), &'static str, &'static str);
    let cases: Vec<Case> = vec![
        (|s| s.gains.stiffness = f64::NAN, "gains.stiffness", "NaN"),
        (|s| s.gains.stiffness = 0.0, "gains.stiffness", "0"),
        (
            |s| s.gains.damping_ratio = -2.5,
            "gains.damping_ratio",
            "-2.5",
        ),
        (
            |s| s.gains.joint_damping_scale = f64::INFINITY,
            "gains.joint_damping_scale",
            "inf",
        ),
        (
            |s| s.gains.learning_gain = LearningGain::Scalar(-10.0),
            "gains.learning_gain",
            "-10",
        ),
        (
            |s| s.gains.learning_gain = LearningGain::Matrix([[1.0, 0.0], [0.0, -1.0]]),
            "gains.learning_gain",
            "-1",
        ),
        (
            |s| s.gains.learning_gain = LearningGain::Matrix([[1.0, f64::NAN], [0.0, 1.0]]),
            "gains.learning_gain",
            "NaN",
        ),
        (|s| s.arm.lengths[1] = 0.0, "arm.lengths[1]", "0"),
        (|s| s.arm.inertias[3] = -1e-5, "arm.inertias[3]", "-0.00001"),
        (|s| s.arm.masses[0] = f64::NAN, "arm.masses[0]", "NaN"),
        (|s| s.task.duration = 0.0, "task.duration", "0"),
        (|s| s.task.duration = -2.0, "task.duration", "-2"),
        (|s| s.task.dt = 0.0, "task.dt", "0"),
        (|s| s.task.dt = -0.001, "task.dt", "-0.001"),
        (|s| s.task.dt = 3.0, "task.dt", "3"),
        (|s| s.task.dt = 1e-9, "task.dt", "0.000000001"),
        (
            |s| s.task.initial_posture_deg[2] = f64::NAN,
            "task.initial_posture_deg[2]",
            "NaN",
        ),
    ];
    for (modify, field, value) in cases {
        let mut s = paper();
        modify(&mut s);
        assert_names(&err_of(&s), field, value);
    }
}

#[test]
fn wrong_number_of_links_is_refused() {
    let mut s = paper();
    s.arm.com.pop();
    assert!(
        matches!(err_of(&s), SimError::WrongLength { ref field, got: 3, expected: 4 } if field == "arm.com")
    );
    let mut s = paper();
    s.task.initial_posture_deg.push(1.0);
    assert!(matches!(err_of(&s), SimError::WrongLength { got: 5, .. }));
}

#[test]
fn a_curve_the_arm_cannot_start_on_is_refused() {
    let mut s = paper();
    s.task.anchor = Anchor::Curve;
    s.task.initial_posture_deg = vec![30.0, 60.0, 40.0, 60.0];
    let e = err_of(&s);
    assert!(matches!(e, SimError::CurveStart { .. }), "{e}");
    assert!(e.to_string().contains("anchor"), "{e}");
}

#[test]
fn a_curve_outside_the_workspace_is_refused() {
    let mut s = paper();
    s.task.curve = CurveSpec::Alpha {
        center: [0.0, 0.30],
        amplitude: [0.075, 0.6],
        frequency_ratio: 1.5,
    };
    let e = err_of(&s);
    assert!(matches!(e, SimError::OutsideWorkspace { .. }), "{e}");
}

#[test]
fn trial_counts_are_bounded() {
    assert!(check_trial_count(0).is_err());
    assert!(
        check_trial_count(MAX_TRIALS + 1)
            .unwrap_err()
            .to_string()
            .contains("trials")
    );
    assert_eq!(check_trial_count(10).unwrap(), 10);
    let mut s = Session4::new(&paper()).unwrap();
    assert!(s.run(0).is_err());
    assert!(s.run(usize::MAX).is_err());
    assert_eq!(s.trial_count(), 0);
}

#[test]
fn a_straight_start_posture_is_a_singular_jacobian() {
    let mut s = paper();
    s.task.initial_posture_deg = vec![90.0, 0.0, 0.0, 0.0];
    s.task.curve = CurveSpec::Polyline {
        points: vec![[0.0, 0.745], [0.0, 0.5]],
    };
    let e = err_of(&s);
    // The arm's reach is exactly the start point: the curve touches the workspace boundary.
    assert!(
        matches!(
            e,
            SimError::OutsideWorkspace { .. } | SimError::SingularJacobian { .. }
        ),
        "{e}"
    );
    s.task.initial_posture_deg = vec![90.0, 0.0, 0.0, 0.01];
    let mut session = Session4::new(&s).unwrap();
    let ideal_err = match session.ideal() {
        Ok(_) => panic!("the ideal signal of a stretched arm was computed"),
        Err(e) => e.to_string(),
    };
    assert!(
        ideal_err.contains("singular") && ideal_err.contains("t = 0.0000"),
        "{ideal_err}"
    );
    let e = session.step().unwrap_err();
    assert!(
        matches!(e, SimError::SingularJacobian { t, .. } if t == 0.0),
        "{e}"
    );
    assert_eq!(session.trial_count(), 0);
}

#[test]
fn stretching_out_during_a_run_is_a_singular_jacobian_with_its_time() {
    // Nearly straight start (σ_min(J) = 3.3 mm/rad) and a curve that pulls the endpoint
    // outwards to 0.5 µm short of full reach: the exact motion must straighten the arm.
    let mut s = paper();
    s.task.initial_posture_deg = vec![90.0, 0.5, 0.5, 0.5];
    s.task.curve = CurveSpec::Polyline {
        points: vec![[0.0, 0.0], [0.0, 2.75e-5]],
    };
    let session = Session4::new(&s).unwrap();
    match session.ideal() {
        Err(SimError::SingularJacobian { t, sigma_min, .. }) => {
            assert!(*t > 1.0 && *t < 2.0, "t = {t}");
            assert!(*sigma_min < 1e-3);
        }
        Err(e) => panic!("ideal: {e}"),
        Ok(_) => panic!("the ideal motion straightened the arm without an error"),
    }
}

#[test]
fn a_stiff_loop_that_rk4_cannot_follow_diverges_with_its_time() {
    // κ = 2000 N/m on a 25 g fingertip is far beyond RK4's stability at dt = 1 ms.
    let mut s = paper();
    s.gains.stiffness = 2000.0;
    let mut session = Session4::new(&s).unwrap();
    let e = session.step().unwrap_err();
    match e {
        SimError::Diverged { t, ref what } => {
            assert!(t > 0.0 && t < 0.1, "t = {t}");
            assert!(what.contains("rad/s"), "{what}");
        }
        other => panic!("{other}"),
    }
    assert_eq!(session.trial_count(), 0);
}

#[test]
fn a_diverging_run_fails_without_corrupting_earlier_trials() {
    let mut s = paper();
    s.gains.learning_gain = LearningGain::Scalar(1e7);
    let mut session = Session4::new(&s).unwrap();
    let first = session.step().unwrap();
    let v_before = session.next_signal().to_vec();
    let e = session.step().unwrap_err();
    assert!(
        matches!(
            e,
            SimError::Diverged { .. } | SimError::SingularJacobian { .. }
        ),
        "{e}"
    );
    assert_eq!(session.trial_count(), 1);
    assert_eq!(session.records().len(), 1);
    assert_eq!(session.records()[0].as_ref(), first.as_ref());
    assert_eq!(session.next_signal(), v_before.as_slice());
    // A reset session learns normally again.
    session.reset();
    assert_eq!(session.trial_count(), 0);
}

#[test]
fn presets_round_trip_through_toml() {
    for name in presets::names() {
        let s = presets::builtin(name).unwrap();
        let text = presets::to_toml(&s).unwrap();
        let back = presets::parse(name, &text).unwrap();
        assert_eq!(s, back, "{name} did not round-trip:\n{text}");
        Setup::<4>::new(&s).unwrap();
    }
    let mut s = paper();
    s.gains.learning_gain = LearningGain::Matrix([[10.0, 1.0], [-1.0, 8.0]]);
    s.task.anchor = Anchor::Curve;
    s.task.curve = CurveSpec::Polyline {
        points: vec![[0.07, 0.4], [0.1, 0.35], [0.05, 0.3]],
    };
    let back = presets::parse("custom", &presets::to_toml(&s).unwrap()).unwrap();
    assert_eq!(s, back);
}

#[test]
fn malformed_presets_name_the_problem() {
    let good = presets::to_toml(&paper()).unwrap();
    let cases = [
        (
            good.replace("stiffness = 10.0", "stifness = 10.0"),
            "stifness",
        ),
        (
            good.replace("stiffness = 10.0", "stiffness = \"ten\""),
            "stiffness",
        ),
        (good.replace("dt = 0.001\n", ""), "dt"),
        (good.replace("kind = \"alpha\"", "kind = \"beta\""), "beta"),
        ("[arm\nlengths = 1".to_string(), "line 1"),
    ];
    for (text, needle) in cases {
        let e = presets::parse("bad", &text).unwrap_err().to_string();
        assert!(
            e.contains(needle) && e.contains("bad"),
            "`{e}` should mention `{needle}`"
        );
    }
    let e = presets::builtin("no-such").unwrap_err().to_string();
    assert!(e.contains("no-such") && e.contains("paper-alpha"), "{e}");
    let e = presets::from_file(std::path::Path::new("/nonexistent/x.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/x.toml"), "{e}");
}

#[test]
fn malformed_tables_say_which_shapes_they_take() {
    use bernstein::sim::task::handwriting::HandwritingSettings;
    use bernstein::sim::task::written::parse_curve_file;
    // A surface or a curve that is not a table names what a table holds.
    let mut hw: toml::Table = presets::toml_of("t", &HandwritingSettings::proposed_table())
        .unwrap()
        .parse()
        .unwrap();
    hw.insert("surface".into(), toml::Value::Integer(5));
    let e = presets::parse_as::<HandwritingSettings>("t", &hw.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("surface table") && !e.contains("SurfaceSpec"),
        "{e}"
    );
    let mut planar: toml::Table = presets::toml_of("p", &presets::paper())
        .unwrap()
        .parse()
        .unwrap();
    planar["task"]
        .as_table_mut()
        .unwrap()
        .insert("curve".into(), toml::Value::String("big".into()));
    let e = presets::parse("p", &planar.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("curve table") && !e.contains("CurveSpec"), "{e}");
    // A TOML curve file keeps the parser's reason, on one line.
    let e = parse_curve_file("c.toml", "points = [[0, 0.3], [0.1 0.3]]")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 1") && !e.contains('\n'), "{e}");
    assert!(
        e.len() > "TOML parse error at line 1, column 10".len() + 20,
        "{e}"
    );
}

/// `--set FIELD=VALUE`: a field of the preset by its path, the same as writing it in the
/// preset file.
fn set(s: &Settings, assignments: &[&str]) -> Result<Settings, SimError> {
    let a: Vec<String> = assignments.iter().map(|s| s.to_string()).collect();
    presets::with_fields(s, &a)
}

#[test]
fn a_field_set_by_its_path_is_the_field_written_in_the_preset_file() {
    let base = paper();
    let s = set(
        &base,
        &[
            "arm.masses=[2.2, 1.1, 0.4, 0.03]",
            "gains.stiffness=12.5",
            "task.anchor=curve",
            "plant.error=\"mass=+20%\"",
        ],
    )
    .unwrap();
    let mut want = base.clone();
    want.arm.masses = vec![2.2, 1.1, 0.4, 0.03];
    want.gains.stiffness = 12.5;
    want.task.anchor = Anchor::Curve;
    want.plant.error = "mass=+20%".parse().unwrap();
    assert_eq!(s, want, "only the fields set changed");
    // The preset file with those lines edited reads as the same settings.
    let text = presets::to_toml(&want).unwrap();
    assert_eq!(presets::parse(&base.name, &text).unwrap(), s);
    // None: the settings as they were.
    assert_eq!(set(&base, &[]).unwrap(), base);
}

#[test]
fn a_field_that_cannot_be_set_is_refused_naming_the_assignment() {
    let base = paper();
    for (a, says) in [
        ("arm.mases=[1,2,3,4]", "unknown field `mases`"),
        ("armm.masses=[1,2,3,4]", "unknown field `armm`"),
        ("gains.stiffness=stiff", "stiff"),
        ("arm.masses", "expected FIELD=VALUE"),
        ("arm..masses=[1]", "dotted path"),
        ("name.x=1", "`name` is a value, not a table"),
    ] {
        let e = set(&base, &[a]).unwrap_err().to_string();
        assert!(e.starts_with(&format!("--set {a}: ")), "{e}");
        assert!(e.contains(says), "`{e}` should say `{says}`");
        assert!(!e.contains('\n'), "one line: {e}");
    }
    // The one at fault among several.
    let e = set(&base, &["gains.stiffness=12", "arm.mases=[1]"])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("--set arm.mases=[1]:"), "{e}");
    // A value the settings refuse when the experiment is set up is refused there, by name.
    let s = set(&base, &["gains.stiffness=-1"]).unwrap();
    assert_names(&err_of(&s), "gains.stiffness", "-1");
}

fn assert_lists(paths: &[String], want: &[&str]) {
    for p in want {
        assert!(paths.iter().any(|q| q == p), "{p} in {paths:?}");
    }
}

#[test]
fn the_field_paths_are_the_preset_files_and_each_can_be_set_to_itself() {
    let base = paper();
    let paths = presets::field_paths(&base);
    assert_lists(
        &paths,
        &[
            "arm.masses",
            "gains.stiffness",
            "task.curve.kind",
            "task.dt",
        ],
    );
    // Every path names a field: setting it to its own value changes nothing.
    let table = toml::Table::try_from(&base).unwrap();
    for p in &paths {
        let mut v = &toml::Value::Table(table.clone());
        for k in p.split('.') {
            v = &v[k];
        }
        let a = format!("{p}={v}");
        assert_eq!(set(&base, &[&a]).unwrap(), base, "{a}");
    }
}

#[test]
fn every_field_lists_the_tables_a_preset_leaves_out() {
    let base = paper();
    let paths = presets::settings_field_paths(&base);
    assert_lists(
        &paths,
        &[
            "plant.error",
            "plant.seed",
            "noise.x",
            "disturbance.seed",
            "gravity.acceleration",
        ],
    );
    let s = set(&base, &["noise.x=1e-4", "noise.seed=7"]).unwrap();
    assert_eq!((s.noise.x, s.noise.seed), (1e-4, 7));
}
