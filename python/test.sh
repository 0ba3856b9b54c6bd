#!/usr/bin/env bash
# The Python package's tests: a virtual environment (target/python-venv) with the test
# dependencies from the Python package registry, the package installed from python/ the
# way a user installs it (`pip install ./python`, built by maturin), then pytest, which
# also executes the example notebook. BERNSTEIN_BIN: the command line the results are
# compared with (default target/debug/bernstein).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
VENV="$ROOT/target/python-venv"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
PY="$VENV/bin/python"
"$PY" -m pip install -q --disable-pip-version-check --upgrade pip
"$PY" -m pip install -q --disable-pip-version-check "maturin>=1.7,<2" numpy pytest matplotlib \
    nbclient nbformat ipykernel
t0=$SECONDS
"$PY" -m pip install -q --disable-pip-version-check "$ROOT/python"
echo "python/test.sh: pip install ./python took $((SECONDS - t0)) s" >&2
"$PY" -m ipykernel install --user --name python3 >/dev/null 2>&1 || true
export BERNSTEIN_BIN="${BERNSTEIN_BIN:-$ROOT/target/debug/bernstein}"
export MPLBACKEND=Agg
# From outside python/, so that `import bernstein` is the installed package, not its
# sources.
cd "$ROOT/target"
"$VENV/bin/pytest" -q -p no:cacheprovider "$ROOT/python/tests"
