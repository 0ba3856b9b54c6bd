//! Bad command lines: each gives its exit code and a first line of stderr that names the
//! option or field, in a few words (no number printed in hundreds of digits).

use std::process::Command;

/// argv, the exit code, and words the first line of stderr must contain.
type Case = (&'static [&'static str], i32, &'static [&'static str]);

const CASES: &[Case] = &[
    // clap's own errors (exit 2) name the option; negative numbers reach the parser.
    (&["run", "--trials", "-1"], 2, &["'-1'", "--trials"]),
    (&["run", "--trials", "x"], 2, &["--trials"]),
    (&["bench", "--trials", "-1"], 2, &["--trials"]),
    // Our validation (exit 1) names the field and its value.
    (&["run", "--trials", "0"], 1, &["trials", "0"]),
    (&["run", "--trials", "10001"], 1, &["trials", "10001"]),
    (&["run", "--dt", "-inf"], 1, &["task.dt", "-inf"]),
    (&["run", "--dt", "-0.001"], 1, &["task.dt", "-0.001"]),
    (&["run", "--dt", "nan"], 1, &["task.dt", "NaN"]),
    (&["run", "--dt", "1e-300"], 1, &["task.dt", "1e-300"]),
    (&["run", "--dt", "1e-6"], 1, &["task.dt", "GB", "larger dt"]),
    (&["run", "--gravity", "-inf"], 1, &["gravity", "-inf"]),
    (&["run", "--preset", "nope"], 1, &["nope"]),
    (
        &["run", "--json", "/proc/x.json"],
        1,
        &["--json", "/proc/x.json"],
    ),
    (
        &["run", "--json", "results.txt"],
        1,
        &["--json", "results.txt", ".json"],
    ),
    (&["run", "--csv", "/proc/csv"], 1, &["--csv", "/proc/csv"]),
    // Every option takes a value that starts with '-' (the default box of the help, a
    // negative offset), and refuses it for what it is, naming the option.
    (
        &[
            "run",
            "--text",
            "ab",
            "--fit",
            "-0.16,0.25,0.16,0.37",
            "--trials",
            "1",
        ],
        0,
        &[],
    ),
    (&["variability", "--seed", "-1"], 2, &["'-1'", "--seed"]),
    (
        &[
            "sweep",
            "--threshold",
            "-inf",
            "--x",
            "kappa=5:10:lin:2",
            "--y",
            "phi=5:10:lin:2",
        ],
        1,
        &["--threshold", "-inf"],
    ),
    // bench keeps the limits of run, and of its own repeats.
    (&["bench", "--trials", "100000"], 1, &["trials", "100000"]),
    (
        &["bench", "--repeat", "100000000"],
        1,
        &["--repeat", "100000000"],
    ),
    (&["bench", "--repeat", "0"], 1, &["--repeat", "0"]),
    // A usage error found while the command line is read says "error:" once.
    (&["handwriting", "--preset", "nope"], 1, &["preset", "nope"]),
    // A setting that does nothing is said, and the run goes on.
    (
        &["run", "--trials", "1", "--compensation", "full"],
        0,
        &["note", "--compensation full", "gravity"],
    ),
    // The world outside the paper's: specs and sizes named.
    (
        &["run", "--plant-error", "mass=+20"],
        2,
        &["--plant-error", "percentage"],
    ),
    (
        &["run", "--plant-error", "length=-100%"],
        2,
        &["--plant-error", "±90"],
    ),
    (
        &["run", "--plant-error", "weight=+5%"],
        2,
        &["--plant-error", "`weight` is not a kind of model error"],
    ),
    (
        &["run", "--plant-error", "mass=NaN%"],
        2,
        &["--plant-error"],
    ),
    (
        &["run", "--plant-error", "mass=[+1%,0]"],
        1,
        &["plant.error", "2 entries"],
    ),
    (&["run", "--noise-x", "-1e-3"], 1, &["noise.x", "negative"]),
    (&["run", "--noise-xdot", "NaN"], 1, &["noise.x_dot", "NaN"]),
    (
        &["run", "--disturbance", "wind=3"],
        2,
        &["--disturbance", "`wind` is not a kind of disturbance"],
    ),
    (
        &["run", "--disturbance", "const=1e9,0"],
        2,
        &["--disturbance", "100 N"],
    ),
    (
        &["run", "--forget", "1"],
        1,
        &["learning.forgetting", "[0, 1)"],
    ),
    (
        &["run", "--q-filter", "1e6"],
        1,
        &["`--q-filter` (learning.q_filter_hz) = 1000000", "Nyquist"],
    ),
    (
        &["sweep", "--x", "mass_error=-2:0.5:lin:3"],
        2,
        &["--x", "±0.9"],
    ),
    (
        &["handwriting", "--forget", "0.1"],
        1,
        &["--forget", "handwriting"],
    ),
    (
        &["handwriting", "--plant-error", "length=+1%"],
        1,
        &["plant.error", "lengths"],
    ),
    (
        &["handwriting", "--noise-force", "-1"],
        1,
        &["`--noise-force` (noise.force) = -1", "negative"],
    ),
    (
        &["run", "--text", "hi", "--fit", "0,0,0,0"],
        1,
        &["--fit", "X1 > X0"],
    ),
    (
        &[
            "run",
            "--text",
            "hi",
            "--fit",
            "-0.16,0.25,0.16,0.37",
            "--trials",
            "x",
        ],
        2,
        &["--trials"],
    ),
    (
        &["sweep", "--x", "T=1:1e6:log:3"],
        1,
        &["--x", "T = 1000000", "task.duration"],
    ),
    (
        &["sweep", "--y", "dt=1e-9:1e-3:log:3"],
        1,
        &["--y", "dt = 0.000000001", "task.dt"],
    ),
    // An error of a field names the option the user typed, with the field; a field set
    // by its path (`--set`, a preset file) is named by the path.
    (
        &["run", "--kappa", "-1"],
        1,
        &["`--kappa` (gains.stiffness) = -1: must be greater than zero"],
    ),
    (
        &["run", "--zeta1", "-1"],
        1,
        &["`--zeta1` (gains.damping_ratio) = -1"],
    ),
    (
        &["run", "--zeta0", "-1"],
        1,
        &["`--zeta0` (gains.joint_damping_scale) = -1"],
    ),
    (
        &["run", "--phi", "nan"],
        1,
        &["`--phi` (gains.learning_gain) = NaN"],
    ),
    (&["run", "--dt", "-1"], 1, &["`--dt` (task.dt) = -1"]),
    (
        &["run", "--duration", "-1"],
        1,
        &["`--duration` (task.duration) = -1"],
    ),
    (
        &["handwriting", "--kappa", "-1"],
        1,
        &["`--kappa` (gains.stiffness) = -1"],
    ),
    (
        &["compare", "--zeta1", "-1"],
        1,
        &["`--zeta1` (gains.damping_ratio) = -1"],
    ),
    (
        &["reach", "--kappa", "-1"],
        1,
        &["`--kappa` (reach.stiffness) = -1"],
    ),
    (
        &["run", "--set", "gains.stiffness=-1"],
        1,
        &["invalid parameter `gains.stiffness` = -1"],
    ),
    // Two outputs on one path, or one inside the other, refused before any work.
    (
        &[
            "run", "--trials", "1", "--json", "x.json", "--csv", "x.json",
        ],
        1,
        &["--json and --csv both name x.json"],
    ),
    (
        &[
            "handwriting",
            "--trials",
            "1",
            "--json",
            "x.json",
            "--csv",
            "./x.json",
        ],
        1,
        &["--json and --csv both name ./x.json"],
    ),
    (
        &[
            "run",
            "--trials",
            "1",
            "--json",
            "x.json",
            "--csv",
            "x.json/csv",
        ],
        1,
        &["--csv x.json/csv lies inside --json x.json"],
    ),
    (
        &[
            "handwriting",
            "--trials",
            "1",
            "--json",
            "x.json",
            "--csv",
            "x.json/csv",
        ],
        1,
        &["--csv x.json/csv lies inside --json x.json"],
    ),
    // Every other command with two outputs: the files' extensions differ, so one path is
    // a special file (standard output, here a pipe) named twice.
    (
        &[
            "sweep",
            "--x",
            "kappa=5:10:lin:2",
            "--y",
            "phi=5:10:lin:2",
            "--csv",
            "/dev/stdout",
            "--png",
            "/dev/stdout",
        ],
        1,
        &["--csv and --png both name /dev/stdout"],
    ),
    (
        &["compare", "--json", "/dev/stdout", "--svg", "/dev/stdout"],
        1,
        &["--json and --svg both name /dev/stdout"],
    ),
    (
        &[
            "sweep-merge",
            "a.json",
            "--json",
            "/dev/stdout",
            "--csv",
            "/dev/stdout",
        ],
        1,
        &["--json and --csv both name /dev/stdout"],
    ),
    (
        &[
            "compare-merge",
            "a.json",
            "--json",
            "/dev/stdout",
            "--svg",
            "/dev/stdout",
        ],
        1,
        &["--json and --svg both name /dev/stdout"],
    ),
    (
        &["compare-merge", "missing.json"],
        1,
        &["cannot read missing.json"],
    ),
    (&["compare", "--shard", "3/2"], 2, &["--shard", "1 ≤ K ≤ N"]),
    // A spec or a list that says nothing, or says it twice.
    (
        &["run", "--plant-error", ""],
        2,
        &["--plant-error", "empty: write `none`"],
    ),
    (
        &["run", "--disturbance", ""],
        2,
        &["--disturbance", "empty: write `none`"],
    ),
    (
        &["run", "--plant-error", "mass=20 %"],
        2,
        &["--plant-error", "`20 %` has a space inside the number"],
    ),
    (
        &["run", "--plant-error", "mass=+1%,mass=+2%"],
        2,
        &["--plant-error", "`mass` is given twice"],
    ),
    (
        &["run", "--disturbance", "const=1,0;const=2,0"],
        2,
        &["--disturbance", "`const` is given twice"],
    ),
    (
        &["run", "--plant-error", "mass=+20%,"],
        2,
        &["--plant-error", "an empty item"],
    ),
    (
        &["compare", "--learners", "ilc,"],
        2,
        &["--learners", "an empty learner name"],
    ),
    (
        &["compare", "--learners", "ilc,,pi2"],
        2,
        &["--learners", "an empty learner name"],
    ),
    // What a field holds, not the name of a type.
    (
        &["run", "--set", "arm=1"],
        1,
        &["--set arm=1", "`arm` holds a table (", "lengths", "masses"],
    ),
    // A comparison stopped by its random force says which learner, which seed, and why.
    (
        &[
            "compare",
            "--disturbance",
            "random=60",
            "--budget",
            "20",
            "--seeds",
            "2",
            "--learners",
            "ilc",
        ],
        1,
        &[
            "ilc: seed 1 of 2",
            "singular",
            "the disturbance drove it there",
        ],
    ),
    // A gain map whose every cell would fail for what the settings are.
    (
        &[
            "sweep",
            "--preset",
            "letter-a",
            "--set",
            "task.duration=0.5",
            "--trials",
            "1",
            "--x",
            "kappa=5:10:lin:2",
            "--y",
            "phi=5:10:lin:2",
        ],
        1,
        &["too fast for T = 0.5 s", "task.duration"],
    ),
];

#[cfg(feature = "app")]
const APP_CASES: &[Case] = &[
    (
        &["screenshot", "--out", "k.jpg"],
        1,
        &["--out", "k.jpg", ".png"],
    ),
    (
        &["screenshot", "--trials", "-1", "--out", "a.png"],
        2,
        &["--trials"],
    ),
    (
        &["screenshot", "--time", "-inf", "--out", "a.png"],
        1,
        &["--time", "-inf"],
    ),
    (
        &["screenshot", "--time", "1e9", "--out", "a.png"],
        1,
        &["--time", "after the end", "T ="],
    ),
    (
        &["screenshot", "--width", "-5", "--out", "a.png"],
        2,
        &["--width"],
    ),
    (
        &["screenshot", "--dt", "1e-300", "--out", "a.png"],
        1,
        &["task.dt", "1e-300"],
    ),
];

#[cfg(not(feature = "app"))]
const APP_CASES: &[Case] = &[];

#[test]
fn every_bad_input_names_its_option_in_one_short_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (args, code, words) in CASES.iter().chain(APP_CASES) {
        let out = Command::new(env!("CARGO_BIN_EXE_bernstein"))
            .args(*args)
            .current_dir(dir.path())
            .output()
            .expect("the binary starts");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let line = stderr.lines().next().unwrap_or("");
        let missing: Vec<&&str> = words.iter().filter(|w| !line.contains(**w)).collect();
        let twice = line.starts_with("error: error:");
        // A type's name is internal (`expected struct ArmParams`).
        let internal = line.contains("struct ");
        if out.status.code() != Some(*code)
            || !missing.is_empty()
            || line.chars().count() > 300
            || twice
            || internal
        {
            failures.push(format!(
                "{args:?}: exit {:?} (want {code}), first line {line:?}, missing {missing:?}",
                out.status.code()
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
