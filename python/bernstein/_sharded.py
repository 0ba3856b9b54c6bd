"""Work shared out over an executor: a gain map's cells, a comparison's (learner, seed)
units, each share one plain call into the package (:func:`run_shard`, the command line's
``--shard K/N``) submitted to any object with ``submit(fn, *args)`` returning a future
(``concurrent.futures``' executors, Dask's ``Client.get_executor()``, submitit's
executors, …) or with ``apply_async`` (``multiprocessing.Pool``, Ray's
``ray.util.multiprocessing.Pool``). The shares' JSON documents are joined
(:func:`merge`) into exactly the result of the call in one process.
"""

from __future__ import annotations

import os
import time
from typing import Any, Callable, Dict, List, Optional, Sequence

from . import _core

#: The type names of exceptions that say a share was lost with its worker (a process
#: that died, a connection that closed), not that the work failed: such a share is
#: submitted once more.
LOST_WORKER = {
    "BrokenProcessPool",
    "BrokenExecutor",
    "KilledWorker",
    "CommClosedError",
    "WorkerLostError",
    "RayActorError",
    "WorkerCrashedError",
    "NodeDiedError",
    "UncompletedJobError",
    "EOFError",
    "ConnectionError",
    "ConnectionResetError",
    "BrokenPipeError",
}

#: Shares per worker by default: a few, so that a slow share does not leave the others
#: idle at the end.
SHARES_PER_WORKER = 4


class ShardError(RuntimeError):
    """Some shares of a shared-out call raised. ``failures`` maps each failed share K (of
    N) to its exception; ``partial`` is the result of the shares that finished (``None``
    when none did)."""

    def __init__(self, message: str, failures: Dict[int, BaseException], partial: Any):
        super().__init__(message)
        self.failures = failures
        self.partial = partial


def run_shard(key: str, argv: Sequence[str]) -> str:
    """One share of the command ``key`` (``"sweep"``, ``"compare"``), ``argv`` its options
    with ``--shard=K/N`` among them, in this process: the JSON document the command line
    writes with ``--json`` (what :func:`merge` joins). A plain, picklable function: what an
    executor runs on a worker."""
    return _core.experiment(key, list(argv))["doc"]


def merge(key: str, docs: Sequence[str]) -> Dict[str, Any]:
    """Joins the JSON documents of the shares of one call of ``key`` (as
    ``bernstein sweep-merge`` / ``compare-merge``): the parts of a result and
    ``complete``."""
    return _core.merge(key, list(docs))


def workers(executor: Any) -> Optional[int]:
    """How many workers ``executor`` says it has (``None``: it does not say)."""
    client = getattr(executor, "_client", None)
    if client is not None and hasattr(client, "nthreads"):
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:
            return None
    for attr in ("_max_workers", "_processes", "max_workers", "processes"):
        n = getattr(executor, attr, None)
        if isinstance(n, int) and n > 0:
            return n
    return None


def share_count(executor: Any, shards: Optional[int], units: int) -> int:
    """The number of shares: ``shards`` when given, else a few per worker (4 × the CPU
    count when the executor does not say), never more than the units."""
    if shards is not None:
        if isinstance(shards, bool) or not isinstance(shards, int) or shards < 1:
            raise ValueError(f"shards: expected a whole number ≥ 1, got {shards!r}")
        return min(shards, max(units, 1))
    n = workers(executor) or (os.cpu_count() or 1)
    return max(1, min(SHARES_PER_WORKER * n, units))


class _Task:
    """A submitted share, whatever the executor's future looks like."""

    def __init__(self, executor: Any, fn: Callable, args: tuple):
        if hasattr(executor, "submit"):
            self.future = executor.submit(fn, *args)
            self.kind = "future"
        elif hasattr(executor, "apply_async"):
            self.future = executor.apply_async(fn, args)
            self.kind = "async"
        else:
            raise TypeError(
                f"executor: {type(executor).__name__} has neither submit(fn, *args) "
                "(concurrent.futures, Dask, submitit) nor apply_async (multiprocessing.Pool)"
            )

    def done(self) -> bool:
        if self.kind == "async":
            return self.future.ready()
        return self.future.done()

    def result(self) -> Any:
        if self.kind == "async":
            return self.future.get()
        return self.future.result()

    def cancel(self) -> None:
        cancel = getattr(self.future, "cancel", None)
        if cancel is not None:
            try:
                cancel()
            except Exception:
                pass


def _lost(e: BaseException) -> bool:
    return any(c.__name__ in LOST_WORKER for c in type(e).__mro__)


def _named(units: List[str], k: int, n: int, what: str) -> str:
    mine = [u for i, u in enumerate(units) if i % n == k - 1]
    shown = ", ".join(mine[:3]) + (", …" if len(mine) > 3 else "")
    return f"shard {k}/{n} ({len(mine)} {what}: {shown})"


def run_sharded(
    key: str,
    argv: List[str],
    executor: Any,
    shards: Optional[int],
    progress: Optional[Callable[[float], Any]],
    result: Callable[[Dict[str, Any]], Any],
    poll: float = 0.05,
) -> Any:
    """The call ``key`` with ``argv`` shared out over ``executor``; ``result`` makes the
    package's result of the joined parts."""
    if any(a == "--shard" or a.startswith("--shard=") for a in argv):
        raise ValueError(f"{key}: shard: chosen by shards= when an executor is given")
    units = _core.units(key, argv)
    if units is None:
        raise ValueError(f"{key}: its work is not shared out (an executor is for sweep and compare)")
    what = "cells" if key == "sweep" else "units"
    n = share_count(executor, shards, len(units))
    calls = {k: (key, argv + [f"--shard={k}/{n}"]) for k in range(1, n + 1)}
    tasks = {k: _Task(executor, run_shard, calls[k]) for k in calls}
    docs: Dict[int, str] = {}
    failures: Dict[int, BaseException] = {}
    again: set = set()

    def joined() -> Any:
        return result(merge(key, [docs[k] for k in sorted(docs)])) if docs else None

    try:
        while tasks:
            finished = [k for k, t in tasks.items() if t.done()]
            if not finished:
                time.sleep(poll)
                continue
            for k in finished:
                t = tasks.pop(k)
                try:
                    docs[k] = t.result()
                except Exception as e:
                    if _lost(e) and k not in again:
                        # Lost with its worker: once more.
                        again.add(k)
                        try:
                            tasks[k] = _Task(executor, run_shard, calls[k])
                        except Exception as e2:
                            failures[k] = e2
                    else:
                        failures[k] = e
            if progress is not None:
                progress(len(docs) / n)
    except KeyboardInterrupt as e:
        # What has not started is cancelled; what finished is kept.
        for t in tasks.values():
            t.cancel()
        e.partial = joined()
        raise
    if failures:
        lines = [
            f"{_named(units, k, n, what)}: {type(e).__name__}: {e}"
            for k, e in sorted(failures.items())
        ]
        raise ShardError(
            f"{key}: {len(failures)} of {n} shards failed; the others' results are in "
            f"`partial`:\n  " + "\n  ".join(lines),
            failures,
            joined(),
        )
    return joined()
