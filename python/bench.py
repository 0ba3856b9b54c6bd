"""The paper experiment (ideal signal + 10 trials) from Python against the command line's
`bernstein bench`, six rounds of 30 runs each, interleaved; prints each round's medians
and the best of each (the machine's speed varies from round to round).

    target/python-venv/bin/python python/bench.py [BINARY]   (default target/release/bernstein)
"""
import sys
from pathlib import Path

import re
import statistics
import subprocess
import time

import bernstein

BIN = sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).resolve().parents[1] / "target" / "release" / "bernstein")
bernstein.run(trials=10, series="none")
pys=[]; nats=[]
for rnd in range(6):
    ts=[]
    for _ in range(30):
        t0=time.perf_counter(); bernstein.run(trials=10, series="none"); ts.append((time.perf_counter()-t0)*1e3)
    pys.append(statistics.median(ts))
    out = subprocess.run([BIN,"bench","--repeat","30"],capture_output=True,text=True).stdout.strip().splitlines()[-1]
    nats.append(float(re.search(r"median ([0-9.]+)", out).group(1)))
print("python medians", [round(x,2) for x in pys]); print("native medians", nats)
print("best python %.3f ms, best native %.3f ms, ratio %.2f" % (min(pys), min(nats), min(pys)/min(nats)))
