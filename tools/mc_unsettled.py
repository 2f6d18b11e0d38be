#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Why did the feasible runs of a Monte Carlo not settle? Replays each one
(its `replay` command from `host_sim montecarlo --json`) with a CSV and
sorts it by what the last 0.5 s shows:

  ring    the load (true output angle) still oscillates: half its peak-to-
          peak error exceeds half the settle tolerance
  offset  it is still, but off by more than the tolerance
  fault   the supervisor stopped the move
  edge    neither (a border case of the 100 ms settle window)

The tolerance is host_sim's: max(10 counts, 0.5 % of the amplitude). For
each run it prints the load's mid error and ring amplitude next to the
motor-side encoder's mean error (counts), the inertia and the realistic
terms drawn; at the end a count per class and per inertia band.

usage: mc_unsettled.py RESULTS.json [--host-sim PATH] [--limit N]
  (the replays must use the build that wrote RESULTS.json)
"""
import argparse
import csv
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
from collections import Counter


def classify(rows, cpr, amp, fault):
    c = 2.0 * math.pi / cpr
    tol = max(10.0 * c, 0.005 * abs(amp))
    last = rows[-500:]
    el = [float(x["theta_ref_rad"]) - float(x["theta_rad"]) for x in last]
    em = [float(x["theta_ref_rad"]) - float(x["theta_meas_rad"]) for x in last]
    mid = (max(el) + min(el)) / 2.0
    half = (max(el) - min(el)) / 2.0
    if fault:
        kind = "fault"
    elif half > 0.5 * tol:
        kind = "ring"
    elif abs(mid) > tol:
        kind = "offset"
    else:
        kind = "edge"
    return kind, tol / c, mid / c, half / c, (sum(em) / len(em)) / c


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("--host-sim", default="build/host/bin/host_sim")
    ap.add_argument("--limit", type=int, default=0, help="replay at most N runs (0: all)")
    a = ap.parse_args()
    try:
        with open(a.results) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"mc_unsettled: {a.results}: {e}")
    if not os.access(a.host_sim, os.X_OK):
        sys.exit(f"mc_unsettled: {a.host_sim} is not an executable (--host-sim PATH)")
    runs = [r for r in d.get("results", []) if r["feasible"] and not r["settled"]]
    if a.limit > 0:
        runs = runs[: a.limit]
    kinds, bands = Counter(), Counter()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.csv")
        for i, r in enumerate(runs):
            argv = shlex.split(r["replay"])
            argv[0] = a.host_sim
            p = subprocess.run(argv + ["--csv", out], capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"mc_unsettled: replay of run {r['index']} failed: {p.stderr.strip()}")
            with open(out) as f:
                rows = list(csv.DictReader(f))
            kind, tol, mid, half, mot = classify(rows, r["counts_per_rev"], r["amplitude_rad"],
                                                 r["fault"])
            kinds[kind] += 1
            bands[(kind, r["band"])] += 1
            t = r.get("plant_terms") or {}
            print(f"run {r['index']:5d} J x{r['j_scale']:6.2f} cpr {r['counts_per_rev']:6d} "
                  f"A {r['amplitude_rad']:+.2f} T {r['move_s']:.2f}: tol {tol:6.1f}, load mid "
                  f"{mid:+8.1f} ring {half:7.1f}, motor mean {mot:+6.1f} counts  {kind}"
                  + (f" ({r['fault']})" if r["fault"] else "")
                  + (f"  lag {t.get('amp_tau_s', 0) * 1e3:.2f} ms, breakaway x"
                     f"{t.get('breakaway_scale', 1):.2f}, stiffness x{t.get('stiffness_scale', 0):.2f},"
                     f" hysteresis x{t.get('hysteresis_scale', 0):.2f}" if t else ""))
            print(f"mc_unsettled: {i + 1}/{len(runs)}", end="\r", file=sys.stderr)
    print(file=sys.stderr)
    print(f"{len(runs)} unsettled feasible runs: " +
          ", ".join(f"{k} {n}" for k, n in kinds.most_common()))
    for k in sorted(kinds):
        print(f"  {k:6s} per inertia band: " +
              " ".join(f"{b}:{bands[(k, b)]}" for b in range(8) if bands[(k, b)]))


if __name__ == "__main__":
    main()
