#!/usr/bin/env bash
# The Python package's tests: a virtual environment with the test dependencies from the
# Python package registry (pin, mujoco and example-robot-data are the references of
# tests/test_robot_references.py; pin is Pinocchio, the package named pinocchio is another;
# cma is pycma, the reference of tests/test_cmaes.py),
# the package installed from python/ the way a user installs it (`pip install ./python`,
# built by maturin), then pytest, which also executes the example notebook. BERNSTEIN_BIN:
# the command line the results are compared with (default target/debug/bernstein).
#
# The environment and the wheel's build directory are the machine's, not the clone's
# ($BERNSTEIN_TOOLS, else $XDG_CACHE_HOME/bernstein, else ~/.cache/bernstein), so that
# a new clone on the same machine (every CI run) reuses them; the wheel is built with
# the profile `test-wheel` (python/Cargo.toml: the release profile's optimisation with
# parallel code generation), the same numbers in a fraction of the build time.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE="${BERNSTEIN_TOOLS:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/bernstein}"
VENV="$CACHE/python-venv"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
PY="$VENV/bin/python"
"$PY" -m pip install -q --disable-pip-version-check --upgrade pip
"$PY" -m pip install -q --disable-pip-version-check "maturin>=1.7,<2" numpy pytest matplotlib cma \
    nbclient nbformat ipykernel pin mujoco example-robot-data "dask[distributed]" submitit
t0=$SECONDS
CARGO_TARGET_DIR="$CACHE/python-target" MATURIN_PEP517_ARGS="--profile test-wheel" \
    "$PY" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$ROOT/python"
echo "python/test.sh: pip install ./python took $((SECONDS - t0)) s" >&2
"$PY" -m ipykernel install --user --name python3 >/dev/null 2>&1 || true
export BERNSTEIN_BIN="${BERNSTEIN_BIN:-$ROOT/target/debug/bernstein}"
export MPLBACKEND=Agg
# From outside python/, so that `import bernstein` is the installed package, not its
# sources.
mkdir -p "$ROOT/target"
cd "$ROOT/target"
"$VENV/bin/pytest" -q -p no:cacheprovider "$ROOT/python/tests"
