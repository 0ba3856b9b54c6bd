"""The comparison's CMA-ES (``bernstein.cmaes``) against pycma, the reference
implementation of Hansen's tutorial: on the sphere, the ellipsoid (condition 1e6) and
Rosenbrock's function in 10 and 40 dimensions, the median number of evaluations to
f ≤ 1e-8 over 10 seeds lies within ±25 % of pycma's with its default settings (the same
start and step size). pycma's counts take minutes (its 40-D Rosenbrock and ellipsoid;
its seeds run in parallel, one process a core; ours take seconds): they are kept per
pycma version in the machine's cache of the tests (``$BERNSTEIN_TOOLS``, else
``~/.cache/bernstein``, as ``python/test.sh``'s environment), computed again only for a
version of pycma not seen before.
"""

import json
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import bernstein

cma = pytest.importorskip("cma")

SEEDS = range(1, 11)
TARGET = 1e-8


def elli(x):
    n = len(x)
    return float(sum(10 ** (6 * i / (n - 1)) * v * v for i, v in enumerate(x)))


PYTHON = {
    "sphere": lambda x: float(np.dot(x, x)),
    "ellipsoid": elli,
    "rosenbrock": lambda x: float(sum(100 * (x[:-1] ** 2 - x[1:]) ** 2 + (x[:-1] - 1) ** 2)),
}
# The start and step size of each function (Rosenbrock from the origin).
START = {"sphere": (1.0, 1.0), "ellipsoid": (1.0, 1.0), "rosenbrock": (0.0, 0.5)}


def pycma_evaluations(name, n, seed):
    x0, sigma0 = START[name]
    es = cma.CMAEvolutionStrategy(
        [x0] * n, sigma0, {"seed": seed, "ftarget": TARGET, "verbose": -9, "tolfun": 0, "tolx": 0}
    )
    f = getattr(cma.ff, {"sphere": "sphere", "ellipsoid": "elli", "rosenbrock": "rosen"}[name])
    while not es.stop():
        xs = es.ask()
        es.tell(xs, [f(x) for x in xs])
    return int(es.result.evaluations) if es.result.fbest <= TARGET else None


def cache_file():
    base = os.environ.get("BERNSTEIN_TOOLS") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.environ.get("HOME") or "/tmp", ".cache"),
        "bernstein",
    )
    return Path(base) / "pycma-evaluations.json"


def pycma_counts(name, n):
    """pycma's evaluations to the target for every seed (from the cache when this version
    of pycma has run them)."""
    path = cache_file()
    try:
        cache = json.loads(path.read_text())
    except (OSError, ValueError):
        cache = {}
    key = f"cma {cma.__version__} {name} {n}"
    if sorted(cache.get(key, {})) != sorted(str(s) for s in SEEDS):
        with ProcessPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            counts = pool.map(pycma_evaluations, [name] * len(SEEDS), [n] * len(SEEDS), SEEDS)
            cache[key] = {str(s): c for s, c in zip(SEEDS, counts)}
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(cache, indent=1, sort_keys=True))
        tmp.replace(path)
    return [cache[key][str(s)] for s in SEEDS]


def ours(name, n, seed):
    x0, sigma0 = START[name]
    r = bernstein.cmaes(name, [x0] * n, sigma0, seed=seed, ftarget=TARGET)
    return r["evaluations"] if r["reached"] else np.inf


@pytest.mark.parametrize("n", [10, 40])
@pytest.mark.parametrize("name", ["sphere", "ellipsoid", "rosenbrock"])
def test_evaluations_to_1e_8_are_pycma_s_within_a_quarter(name, n):
    mine = np.median([ours(name, n, s) for s in SEEDS])
    theirs = np.median([np.inf if c is None else c for c in pycma_counts(name, n)])
    assert np.isfinite(theirs), f"pycma did not reach {TARGET} on {name} in {n}-D"
    assert 0.75 * theirs <= mine <= 1.25 * theirs, f"{name} {n}-D: ours {mine}, pycma {theirs}"


def test_a_python_callable_is_the_built_in_function_and_the_seed_decides():
    a = bernstein.cmaes(PYTHON["ellipsoid"], [1.0] * 6, 1.0, seed=4, ftarget=TARGET)
    b = bernstein.cmaes("ellipsoid", [1.0] * 6, 1.0, seed=4, ftarget=TARGET)
    assert a["reached"] and a["evaluations"] == b["evaluations"]
    assert np.allclose(a["x"], b["x"], rtol=1e-9, atol=1e-12)
    c = bernstein.cmaes("ellipsoid", [1.0] * 6, 1.0, seed=5, ftarget=TARGET)
    assert c["evaluations"] != b["evaluations"] or not np.array_equal(c["x"], b["x"])
    capped = bernstein.cmaes("sphere", [1.0] * 6, 1.0, max_evals=50)
    assert capped["evaluations"] == 50 and not capped["reached"]
    with pytest.raises(ValueError, match="test function"):
        bernstein.cmaes("nope", [1.0], 1.0)
    with pytest.raises(TypeError):
        bernstein.cmaes(3, [1.0], 1.0)
    with pytest.raises(ValueError, match="sigma0"):
        bernstein.cmaes("sphere", [1.0, 2.0], -1.0)
