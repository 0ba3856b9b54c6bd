"""Work shared out over executors: a gain map and a comparison split into shares, run on a
``ProcessPoolExecutor`` and a Dask ``LocalCluster``, joined into exactly the result of the
call in one process; a share that fails is named and the others kept; Ctrl-C cancels; a
worker killed mid-run changes nothing; the command line's ``--shard`` and merges; the
cluster document's Slurm script run task by task.

The command line is ``$BERNSTEIN_BIN`` (``scripts/test`` sets it to the binary it built).
"""

import json
import os
import signal
import subprocess
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import bernstein
from test_bernstein import without_clock

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
BIN = os.environ.get("BERNSTEIN_BIN") or str(ROOT / "target" / "debug" / "bernstein")

# A small map and a small comparison (the test wheel is optimised: each is well under a
# second in one process).
MAP = dict(x="kappa=5:40:log:5", y="phi=2:20:log:4", trials=3)
COMPARISON = dict(budget=40, seeds=3, basis=8, rollouts_per_update=4, noise_x=1e-5)


def same_map(a, b):
    assert without_clock(a.json) == without_clock(b.json)
    for name in ("final_rms", "trials_to", "v_err"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name


def same_comparison(a, b):
    assert without_clock(a.json) == without_clock(b.json)
    assert a.learners.keys() == b.learners.keys()
    for k in a.learners:
        for name in ("rollouts", "rms_median", "rms_q25", "rms_q75"):
            assert np.array_equal(a.learners[k][name], b.learners[k][name]), (k, name)


@pytest.fixture(scope="module")
def serial():
    return bernstein.sweep(**MAP), bernstein.compare(**COMPARISON)


def test_a_process_pool_gives_the_serial_results_bit_for_bit(serial):
    m, c = serial
    seen = []
    with ProcessPoolExecutor(2) as ex:
        pm = bernstein.sweep(executor=ex, shards=3, progress=seen.append, **MAP)
        pc = bernstein.compare(executor=ex, **COMPARISON)
    same_map(m, pm)
    same_comparison(c, pc)
    # Progress as the shares finish, to the end.
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)
    # Every share of the comparison is a (learner, seed): ILC runs 3 seeds in a noisy world.
    assert {l["key"]: l["seeds"] for l in pc.json["learners"]} == {"ilc": 3, "cmaes": 3, "pi2": 3, "pibb": 3, "model": 1}


def test_a_multiprocessing_pool_and_the_join_by_hand_give_the_serial_results(serial):
    import multiprocessing

    m, c = serial
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        same_map(m, bernstein.sweep(executor=pool, shards=3, **MAP))
    # The share and the join by hand, as a scheduler without an executor would call them.
    argv = bernstein._argv("compare", COMPARISON)
    docs = [bernstein.run_shard("compare", argv + [f"--shard={k}/2"]) for k in (2, 1)]
    same_comparison(c, bernstein.merge_shards("compare", docs))
    with pytest.raises(ValueError, match="compare.budget"):
        other = bernstein.run_shard("compare", bernstein._argv("compare", {**COMPARISON, "budget": 30}) + ["--shard=1/2"])
        bernstein.merge_shards("compare", [docs[0], other])


def test_shares_default_to_a_few_per_worker_and_never_exceed_the_units():
    from bernstein import _sharded

    assert _sharded.share_count(ProcessPoolExecutor(2), None, 1000) == 8
    assert _sharded.share_count(ProcessPoolExecutor(2), None, 5) == 5
    assert _sharded.share_count(object(), None, 10_000) == 4 * (os.cpu_count() or 1)
    assert _sharded.share_count(object(), 7, 3) == 3
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="shards"):
            _sharded.share_count(object(), bad, 10)


@pytest.fixture
def dask_client():
    """A Dask cluster of two worker processes on 127.0.0.1, and its client."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None, processes=True
    ) as cluster, distributed.Client(cluster) as client:
        yield client


def test_a_dask_cluster_gives_the_serial_results(serial, dask_client):
    m, c = serial
    ex = dask_client.get_executor()
    same_map(m, bernstein.sweep(executor=ex, **MAP))
    same_comparison(c, bernstein.compare(executor=ex, **COMPARISON))


def test_a_worker_killed_mid_run_changes_nothing(serial, dask_client):
    _, c = serial
    pids = list(dask_client.run(os.getpid).values())
    killed = []

    def kill_one(fraction):
        # After the first share is in, one worker dies with its share under way.
        if not killed and fraction < 1.0:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    r = bernstein.compare(executor=dask_client.get_executor(), shards=10, progress=kill_one, **COMPARISON)
    assert killed, "no worker was killed: the run ended in one share"
    same_comparison(c, r)


class Flaky(ThreadPoolExecutor):
    """Shares run on threads; the share `fail` raises `error` (once, when `once`)."""

    def __init__(self, fail, error, once=False):
        super().__init__(2)
        self.fail, self.error, self.once, self.failed = fail, error, once, 0

    def submit(self, fn, *args):
        key, argv = args
        if f"--shard={self.fail}/" in argv[-1] and not (self.once and self.failed):
            self.failed += 1
            f = Future()
            f.set_exception(self.error)
            return f
        return super().submit(fn, *args)


def test_a_share_that_fails_is_named_with_its_cells_and_the_others_are_kept(serial):
    m, _ = serial
    with Flaky(2, RuntimeError("disk full")) as ex:
        with pytest.raises(bernstein.ShardError) as e:
            bernstein.sweep(executor=ex, shards=4, **MAP)
    text = str(e.value)
    assert "shard 2/4" in text and "disk full" in text and "5 cells: kappa=" in text
    assert list(e.value.failures) == [2]
    part = e.value.partial
    # The cells of shares 1, 3, 4 are those of the whole map; share 2's are missing.
    n = 0
    for iy in range(len(m.y)):
        for ix in range(len(m.x)):
            i = iy * len(m.x) + ix
            if i % 4 == 1:
                assert np.isnan(part.final_rms[iy, ix])
            else:
                assert part.final_rms[iy, ix] == m.final_rms[iy, ix]
                n += 1
    assert n == 15 and part.json["complete"] is False


class KilledWorker(Exception):
    """Named as Dask's: a share lost with its worker."""


def test_a_share_lost_with_its_worker_is_submitted_once_more(serial):
    _, c = serial
    with Flaky(1, KilledWorker("worker gone"), once=True) as ex:
        r = bernstein.compare(executor=ex, shards=3, **COMPARISON)
    assert ex.failed == 1
    same_comparison(c, r)
    # Lost twice: reported.
    with Flaky(1, KilledWorker("worker gone")) as ex:
        with pytest.raises(bernstein.ShardError, match="shard 1/3"):
            bernstein.compare(executor=ex, shards=3, **COMPARISON)
    assert ex.failed == 2


def test_ctrl_c_cancels_what_has_not_started_and_keeps_what_finished(serial):
    m, _ = serial
    submitted = []

    class Recording(ThreadPoolExecutor):
        # One share at a time, every share after the first slow: some are still waiting
        # when the first is in.
        def submit(self, fn, *args):
            first = not submitted

            def share():
                if not first:
                    time.sleep(0.3)
                return fn(*args)

            f = super().submit(share)
            submitted.append(f)
            return f

    def interrupt(fraction):
        raise KeyboardInterrupt

    with Recording(1) as ex:
        with pytest.raises(KeyboardInterrupt) as e:
            bernstein.sweep(executor=ex, shards=10, progress=interrupt, **MAP)
    assert any(f.cancelled() for f in submitted)
    part = e.value.partial
    assert isinstance(part, bernstein.Sweep) and part.json["complete"] is False
    got = ~np.isnan(part.final_rms)
    assert 0 < got.sum() < got.size
    assert np.array_equal(part.final_rms[got], m.final_rms[got])


def test_an_executor_is_refused_with_a_shard_of_its_own_and_bad_settings_before_any_work():
    with ThreadPoolExecutor(1) as ex:
        with pytest.raises(ValueError, match="shards="):
            bernstein.sweep(executor=ex, shard="1/2", **MAP)
        with pytest.raises(ValueError, match="budget"):
            bernstein.compare(executor=ex, budget=0)
        with pytest.raises(TypeError, match="submit"):
            bernstein.sweep(executor=object(), **MAP)


def cli(*args):
    out = subprocess.run([BIN, *args], capture_output=True, text=True)
    return out


def test_the_command_lines_shares_merge_to_the_whole_comparison(tmp_path):
    assert Path(BIN).exists(), f"no command line at {BIN} (set BERNSTEIN_BIN)"
    opts = ["--budget", "30", "--seeds", "2", "--basis", "8", "--rollouts-per-update", "4"]
    whole = cli("compare", *opts, "--json", str(tmp_path / "whole.json"))
    assert whole.returncode == 0, whole.stderr
    for k in (1, 2, 3):
        r = cli("compare", *opts, "--shard", f"{k}/3", "--json", str(tmp_path / f"s{k}.json"))
        assert r.returncode == 0, r.stderr
    shares = [str(tmp_path / f"s{k}.json") for k in (3, 1, 2)]
    r = cli("compare-merge", *shares, "--json", str(tmp_path / "merged.json"), "--csv", str(tmp_path / "m.csv"))
    assert r.returncode == 0, r.stderr
    a = json.loads((tmp_path / "whole.json").read_text())
    b = json.loads((tmp_path / "merged.json").read_text())
    assert without_clock(a) == without_clock(b)
    # Two shares leave a partial comparison, said so.
    r = cli("compare-merge", *shares[:2], "--json", "-")
    assert r.returncode == 0 and "missing" in r.stderr and json.loads(r.stdout)["partial"] is True
    # A share of another comparison is refused naming the field that differs.
    other = cli("compare", *opts[:-1], "5", "--shard", "2/3", "--json", str(tmp_path / "o.json"))
    assert other.returncode == 0, other.stderr
    r = cli("compare-merge", shares[1], str(tmp_path / "o.json"))
    assert r.returncode != 0 and "compare.search.rollouts_per_update" in r.stderr, r.stderr
    # And the gain map's merge likewise.
    for k in (1, 2):
        cli("sweep", "--x", "kappa=5:40:log:3", "--y", "phi=2:20:log:2", "--trials", "2", "--shard", f"{k}/2",
            "--json", str(tmp_path / f"m{k}.json"))
    cli("sweep", "--x", "kappa=5:40:log:3", "--y", "phi=2:20:log:2", "--trials", "3", "--shard", "2/2",
        "--json", str(tmp_path / "m3.json"))
    r = cli("sweep-merge", str(tmp_path / "m1.json"), str(tmp_path / "m3.json"))
    assert r.returncode != 0 and "trials" in r.stderr, r.stderr


def test_the_slurm_scripts_body_run_for_every_task_id_merges_to_the_whole(tmp_path):
    """docs/cluster/compare.sbatch run as Slurm would, task by task, then its merge job."""
    assert Path(BIN).exists(), f"no command line at {BIN} (set BERNSTEIN_BIN)"
    script = ROOT / "docs" / "cluster" / "compare.sbatch"
    merge = ROOT / "docs" / "cluster" / "merge.sbatch"
    text = script.read_text()
    n = int(text.split("#SBATCH --array=1-")[1].split()[0])
    env = dict(os.environ, BERNSTEIN=BIN, OUT=str(tmp_path), BUDGET="30", SEEDS="2",
               EXTRA="--basis 8 --rollouts-per-update 4", SLURM_ARRAY_TASK_COUNT=str(n))
    for task in range(1, n + 1):
        r = subprocess.run(["bash", str(script)], env=dict(env, SLURM_ARRAY_TASK_ID=str(task)),
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    r = subprocess.run(["bash", str(merge)], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    whole = cli("compare", "--budget", "30", "--seeds", "2", "--basis", "8", "--rollouts-per-update", "4",
                "--json", "-")
    assert whole.returncode == 0, whole.stderr
    merged = json.loads((tmp_path / "compare.json").read_text())
    assert without_clock(merged) == without_clock(json.loads(whole.stdout))


def test_submitit_runs_the_shares_locally(serial):
    submitit = pytest.importorskip("submitit")
    m, _ = serial
    ex = submitit.LocalExecutor(folder=str(Path(os.environ.get("TMPDIR", "/tmp")) / f"submitit-{os.getpid()}"))
    ex.update_parameters(timeout_min=10)
    same_map(m, bernstein.sweep(executor=ex, shards=2, **MAP))
