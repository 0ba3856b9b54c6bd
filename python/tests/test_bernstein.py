"""The Python package against the command line (one schema, the same numbers), its arrays'
shapes and units, its errors, Ctrl-C, the GIL and the example notebook.

The command line is ``$BERNSTEIN_BIN`` (``scripts/test`` sets it to the binary it built).
"""

import _thread
import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import bernstein

HERE = Path(__file__).resolve().parent
BIN = os.environ.get("BERNSTEIN_BIN") or str(HERE.parents[1] / "target" / "debug" / "bernstein")


def cli_json(*args):
    """The JSON of ``bernstein ARGS --json -``."""
    assert Path(BIN).exists(), f"no command line at {BIN} (set BERNSTEIN_BIN)"
    out = subprocess.run([BIN, *args, "--json", "-"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def without_clock(doc):
    """The document without its wall-clock times (which differ from run to run)."""
    if isinstance(doc, dict):
        return {k: without_clock(v) for k, v in doc.items() if k not in ("seconds", "compute_seconds")}
    if isinstance(doc, list):
        return [without_clock(v) for v in doc]
    return doc


def test_run_equals_the_command_line_and_has_the_documented_arrays():
    r = bernstein.run(preset="paper-alpha", trials=4, kappa=12.0, phi=8.0)
    assert r.json == cli_json("run", "--preset", "paper-alpha", "--trials", "4", "--kappa", "12", "--phi", "8")
    assert r.json["params"]["gains"]["stiffness"] == 12.0
    n = r.json["steps"] + 1
    assert r.t.shape == (n,) and r.t[1] - r.t[0] == pytest.approx(r.json["dt"])
    assert r.x_d.shape == (n, 2) and r.v_d.shape == (n, 2) and r.q_d.shape == (n, 4)
    assert len(r.trials) == 4 and [t.trial for t in r.trials] == [1, 2, 3, 4]
    for t in r.trials:
        assert t.x.shape == (n, 2) and t.x_dot.shape == (n, 2) and t.v.shape == (n, 2)
        assert t.q.shape == (n, 4) and t.q_dot.shape == (n, 4) and t.v_next.shape == (n, 2)
    # Each trial applies what the one before it learnt (eq. 41).
    assert np.array_equal(r.trials[1].v, r.trials[0].v_next)
    # The per-trial errors are the JSON's, and the endpoint error is its RMS over time.
    assert r.rms_pos_err.shape == (4,)
    assert list(r.rms_pos_err) == [m["rms_pos_err"] for m in r.json["trials"]]
    e = np.sqrt(np.mean(np.sum((r.trials[3].x - r.x_d) ** 2, axis=1)))
    assert e == pytest.approx(r.rms_pos_err[3], rel=1e-9)
    assert r.units["x_d"] == "m" and r.units["v_d"] == "N" and r.units["q_d"] == "rad"


def test_series_keeps_the_trials_asked_for():
    assert [t.trial for t in bernstein.run(trials=3, series="last").trials] == [3]
    assert bernstein.run(trials=3, series="none").trials == []
    with pytest.raises(ValueError, match="series"):
        bernstein.run(trials=1, series="some")


@pytest.mark.parametrize(
    "name, options, args",
    [
        ("reach", {"target": (-0.05, 0.3)}, ["--target=-0.05,0.3"]),
        ("geodesic", {}, []),
        ("variability", {"cases": 3, "trials": 2}, ["--cases", "3", "--trials", "2"]),
        ("contrast", {}, []),
        ("handwriting", {"trials": 2}, ["--trials", "2"]),
        ("arm", {"robot": "planar3", "trials": 2}, ["--robot", "planar3", "--trials", "2"]),
        (
            "sweep",
            {"x": "kappa=5:20:log:2", "y": "phi=2:10:log:2", "trials": 3},
            ["--x", "kappa=5:20:log:2", "--y", "phi=2:10:log:2", "--trials", "3"],
        ),
        (
            "compare",
            {"budget": 14, "seeds": 2, "rollouts_per_update": 4, "basis": 10},
            ["--budget", "14", "--seeds", "2", "--rollouts-per-update", "4", "--basis", "10"],
        ),
    ],
)
def test_every_experiment_equals_its_command(name, options, args):
    r = getattr(bernstein, name)(**options)
    assert without_clock(r.json) == without_clock(cli_json(name, *args))
    assert r.summary and r.failure is None


def test_compare_on_an_arm_from_a_file_is_the_command():
    # robot, tip, lock and q0 are the command's options; preset names an arm preset.
    r = bernstein.compare(
        robot="planar3", preset="arm-planar3", tip="tip", lock=["wrist=83.43"],
        q0=[21.02, 69.47], learners="ilc,pibb", budget=8, seeds=1, rollouts_per_update=4,
        basis=6, dt=0.004,
    )
    assert without_clock(r.json) == without_clock(cli_json(
        "compare", "--robot", "planar3", "--preset", "arm-planar3", "--tip", "tip",
        "--lock", "wrist=83.43", "--q0", "21.02,69.47", "--learners", "ilc,pibb",
        "--budget", "8", "--seeds", "1", "--rollouts-per-update", "4", "--basis", "6",
        "--dt", "0.004",
    ))
    assert r.json["robot"]["locked"] == ["wrist=83.43"] and r.json["robot"]["task_dims"] == 2
    assert set(r.learners) == {"ilc", "pibb"}
    with pytest.raises(ValueError, match="planar arm"):
        bernstein.compare(robot="planar3", learners="ilc,model", budget=2)


def test_a_run_on_an_arm_from_a_file_is_the_arm_command():
    # run(robot=…) is bernstein arm; the file's joints, its tip, and the series in 3-D.
    r = bernstein.run(robot="planar3", trials=3, lock=None, kappa=10.0)
    assert isinstance(r, bernstein.ArmRun)
    assert without_clock(r.json) == without_clock(
        cli_json("run", "--robot", "planar3", "--trials", "3", "--kappa", "10")
    )
    assert r.robot["joints"] == ["shoulder", "elbow", "wrist"] and r.robot["tip"]["frame"] == "tip"
    assert len(r.rms_pos_err) == 3 and r.rms_pos_err[2] < r.rms_pos_err[0]
    assert r.x.shape[1] == 3 and r.q.shape == (len(r.x), 3)
    with pytest.raises(ValueError, match="robot.lock"):
        bernstein.run(robot="planar3", trials=1, lock=["no_such_joint"])


def test_the_experiments_series_are_arrays_of_the_documented_shapes():
    r = bernstein.reach(target=(-0.05, 0.3))
    n = len(r.t)
    assert r.q.shape == (n, 4) and r.x.shape == (n, 2) and r.speed.shape == (n,)
    assert r.units["x"] == "m" and r.units["energy"] == "J"
    # The reach ends near its target (the JSON's final error, from the same series).
    assert np.hypot(*(r.x[-1] - np.array([-0.05, 0.3]))) == pytest.approx(r["summary"]["final_error"], rel=1e-9)
    v = bernstein.variability(cases=3, trials=2)
    assert v.endpoint_paths.shape[0] == 3 and v.endpoint_paths.shape[2] == 2
    c = bernstein.contrast()
    assert c.torque.shape == (len(c.t), 4) and c.x_arm.shape == (len(c.t), 2)
    h = bernstein.handwriting(trials=2)
    assert h.x.shape[1] == 3 and h.force.shape == (len(h.x),)
    g = bernstein.geodesic()
    assert g.q.shape == (len(g.s), 4)
    with pytest.raises(AttributeError):
        g.no_such_series


def test_the_gain_map_on_an_arm_takes_the_robots_keywords_and_equals_the_command_line():
    # The robot's keywords are the command's options.
    argv = bernstein._argv(
        "sweep", {"robot": "planar3", "tip": "tip", "lock": ["wrist=0"], "q0": [10.0, 20.0]}
    )
    assert argv == ["--robot=planar3", "--tip=tip", "--lock=wrist=0", "--q0=10.0,20.0"]
    q0 = [21.02, 69.47, 83.43]
    m = bernstein.sweep(
        robot="planar3", tip="tip", q0=q0, dt=0.002, x="kappa=5:20:log:2", y="phi=5:20:log:1",
        trials=1,
    )
    assert m.json["robot"]["file"] == "planar3" and "settings" not in m.json
    assert m.json["arm_settings"]["robot"]["initial_posture"] == q0
    assert m.final_rms.shape == (1, 2)
    cli = cli_json(
        "sweep", "--robot", "planar3", "--tip", "tip", "--q0", "21.02,69.47,83.43", "--dt",
        "0.002", "--x", "kappa=5:20:log:2", "--y", "phi=5:20:log:1", "--trials", "1",
    )
    assert m.json["cells"] == cli["cells"]


def test_the_gain_map_and_the_comparison_as_arrays():
    m = bernstein.sweep(x="kappa=5:20:log:3", y="phi=2:10:log:2", trials=3)
    assert m.x.shape == (3,) and m.y.shape == (2,) and m.x_name == "kappa" and m.y_name == "phi"
    assert m.final_rms.shape == (2, 3) and np.all(np.isfinite(m.final_rms))
    cell = m.json["cells"][0]
    assert m.final_rms[cell["iy"], cell["ix"]] == cell["final_rms"]
    c = bernstein.compare(learners="ilc,pibb", budget=12, seeds=2, rollouts_per_update=4, basis=10)
    assert set(c.learners) == {"ilc", "pibb"}
    ilc = c.learners["ilc"]
    assert list(ilc["rollouts"]) == list(range(1, 13))
    # ILC's curve is the learning run's error per trial.
    assert list(ilc["rms_median"]) == list(bernstein.run(trials=12, series="none").rms_pos_err)
    assert list(c.learners["pibb"]["rollouts"]) == [1, 6, 11]


def test_overrides_are_the_command_lines_too():
    # `--kappa` and `--phi` exist on the command line with the same meaning.
    doc = cli_json("run", "--trials", "1", "--kappa", "20", "--phi", "5", "--zeta1", "0.9")
    gains = doc["params"]["gains"]
    assert gains["stiffness"] == 20.0 and gains["learning_gain"] == 5.0 and gains["damping_ratio"] == 0.9


def test_the_presets_fields_by_name_are_the_command_lines_set():
    # A field of the preset by its name in the file (one field has it), or by its dotted
    # path in set=, is `--set FIELD=VALUE`: the same run as the command line's.
    r = bernstein.run(trials=2, masses=[2.2, 1.1, 0.4, 0.03], set={"task.curve.amplitude": (0.06, 0.09)})
    assert r.json == cli_json(
        "run", "--trials", "2", "--set", "arm.masses=[2.2, 1.1, 0.4, 0.03]", "--set", "task.curve.amplitude=[0.06, 0.09]"
    )
    assert r.json["params"]["arm"]["masses"] == [2.2, 1.1, 0.4, 0.03]
    assert r.json["params"]["task"]["curve"]["amplitude"] == [0.06, 0.09]
    h = bernstein.handwriting(trials=1, force_gain=0.25)
    assert h.json["params"]["gains"]["force_gain"] == 0.25
    # A name that is more than one field, or none, is a ValueError that says so.
    with pytest.raises(ValueError, match="seed.*more than one field"):
        bernstein.run(trials=1, seed=3)
    with pytest.raises(ValueError, match="mases.*neither an option nor a field"):
        bernstein.reach(mases=[1, 2, 3, 4])
    with pytest.raises(ValueError, match="--set arm.mases"):
        bernstein.run(trials=1, set={"arm.mases": [1, 2, 3, 4]})


def test_bad_keywords_and_values_raise_value_error_naming_them():
    with pytest.raises(ValueError, match="kapa"):
        bernstein.run(trials=1, kapa=10.0)
    # A keyword is named as it was given, with the field it sets; a field by its path.
    with pytest.raises(ValueError, match=r"^`kappa` \(gains.stiffness\) = -1: must be greater"):
        bernstein.run(trials=1, kappa=-1.0)
    with pytest.raises(ValueError, match=r"`q_filter` \(learning.q_filter_hz\)"):
        bernstein.run(trials=1, q_filter=1e6)
    with pytest.raises(ValueError, match=r"`zeta1` \(gains.damping_ratio\)"):
        bernstein.compare(zeta1=-1.0)
    with pytest.raises(ValueError, match=r"`noise_force` \(noise.force\)"):
        bernstein.handwriting(trials=1, noise_force=-1.0)
    with pytest.raises(ValueError, match=r"invalid parameter `gains.stiffness` = -1"):
        bernstein.run(trials=1, set={"gains.stiffness": -1.0})
    # Specs and lists: an empty one is not "none".
    with pytest.raises(ValueError, match="empty"):
        bernstein.run(trials=1, plant_error="")
    with pytest.raises(ValueError, match="empty"):
        bernstein.run(trials=1, disturbance="")
    with pytest.raises(ValueError, match="empty learner"):
        bernstein.compare(learners="ilc,")
    with pytest.raises(ValueError, match="trials"):
        bernstein.run(trials=0)
    with pytest.raises(ValueError, match="budget"):
        bernstein.compare(budget=5)
    with pytest.raises(ValueError, match="no-such-preset"):
        bernstein.reach(preset="no-such-preset")
    with pytest.raises(ValueError, match="noise"):
        bernstein.run(trials=1, noise_x=float("nan"))


def test_a_progress_that_cannot_be_called_is_a_type_error_before_any_work():
    for call in (
        lambda: bernstein.run(trials=1, progress=3),
        lambda: bernstein.sweep(progress="yes"),
    ):
        with pytest.raises(TypeError, match="progress"):
            call()


def test_none_leaves_a_keyword_out():
    assert len(bernstein.run(trials=None, series="none").rms_pos_err) == 10


def test_progress_reaches_one():
    seen = []
    bernstein.run(trials=4, series="none", progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)


def test_ctrl_c_stops_a_long_sweep_within_a_cell_and_keeps_what_finished():
    # The map is some seconds of work on an idle machine (4096 cells); Ctrl-C comes after
    # a fraction of one.
    import signal

    # Python's own Ctrl-C handler, also when the tests were started with SIGINT ignored (a
    # background job of a shell without job control), where interrupt_main does nothing.
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            bernstein.sweep(x="kappa=1:100:log:64", y="phi=0.5:50:log:64", trials=10)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, old)
    stopped = time.monotonic() - t0
    # A cell is ten trials: far less than the whole map.
    assert stopped < 15, stopped
    partial = e.value.partial
    assert isinstance(partial, bernstein.Sweep)
    assert 0 < len(partial.json["cells"]) < 64 * 64


def test_the_gil_is_released_while_a_call_works():
    counts = [0]
    running = threading.Event()

    def count():
        running.set()
        while running.is_set():
            counts[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.monotonic()
    bernstein.run(trials=30, series="none")
    elapsed = time.monotonic() - t0
    running.clear()
    t.join()
    # The other thread ran through the call (about one count per millisecond).
    assert counts[0] > 0.2 * elapsed * 1000, (counts[0], elapsed)


def test_presets_and_experiments_are_listed():
    assert "paper-alpha" in bernstein.presets()
    keys = [k for k, _, _ in bernstein.experiments()]
    assert {"reach", "sweep", "compare", "handwriting"} <= set(keys)


def test_every_experiment_of_the_registry_has_its_function():
    # A mode added to the registry with a command needs `bernstein.<key>`: exported, with
    # a docstring naming its command and the signature every experiment's function has.
    import inspect

    for key, label, _ in bernstein.experiments():
        f = getattr(bernstein, key, None)
        assert callable(f), f"bernstein.{key} is missing (the registry has {label})"
        assert key in bernstein.__all__, key
        assert f.__doc__ and f"bernstein {key}" in f.__doc__, key
        params = inspect.signature(f).parameters
        assert list(params)[:3] == ["preset", "config", "progress"], (key, list(params))
        assert any(p.kind is p.VAR_KEYWORD for p in params.values()), key
        assert inspect.signature(f).return_annotation in ("Result", "Sweep", "Compare", "ArmRun"), key


def test_the_example_notebook_executes():
    import nbclient
    import nbformat

    nb = nbformat.read(HERE.parent / "examples" / "paper.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3").execute(
        cwd=str(HERE.parent / "examples")
    )
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # Figs. 5–7 and the gain map are drawn.
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 4, len(images)
