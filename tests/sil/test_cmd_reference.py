#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The commanded trajectory a run is scored against is the host's, whatever the drive does
(host_sim takes it from the drive's own trajectory while both stand in the same state, to save
the second evaluation per tick, and evaluates its own once they part: sim_cmd_follow):
- a run whose drive faults (the drive's reference freezes or ramps) has, tick for tick, the same
  theta_ref_rad column (%.9g) as the healthy run of the same trajectory, both arithmetics, for
  the move, the sine and the multi-segment move;
- that column is the trajectory: within 2e-6 rad of the double-precision formula (quintic
  move, raised-cosine sine) on every tick, so the check above cannot pass on a constant;
- the fault did act (the faulted run latched a fault and its E% is larger).
usage: test_cmd_reference.py PATH/TO/host_sim"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

HS = sys.argv[1]
fails = []


def run(tmp, name, *opts):
    path = os.path.join(tmp, name + ".csv")
    out = subprocess.run([HS, "run", "--json", "--csv", path] + list(opts), check=True,
                         capture_output=True, text=True).stdout
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return json.loads(out), [r["theta_ref_rad"] for r in rows]


def formula(traj, k):
    t = k * 1e-3
    if traj == "move":  # 1 rad in 1 s
        x = min(t, 1.0)
        return x ** 3 * (10.0 - 15.0 * x + 6.0 * x * x)
    return 0.5 * (1.0 - math.cos(2.0 * math.pi * t / 2.0))  # sine, period 2 s


CASES = [("move", ["--fault", "amp_fault@0.4"]), ("move", ["--fault", "enc_stuck@0.3"]),
         ("sine", ["--fault", "amp_fault@0.7"]), ("multi", ["--fault", "host_silence@2.2"]),
         ("multi", ["--fault", "amp_fault@4.7"])]
with tempfile.TemporaryDirectory() as tmp:
    for arith in ("float", "fixed"):
        for i, (traj, fault) in enumerate(CASES):
            base = ["--trajectory", traj, "--arith", arith, "--duration", "7"]
            h, ref_h = run(tmp, f"h{i}{arith}", *base)
            f, ref_f = run(tmp, f"f{i}{arith}", *(base + fault))
            tag = f"{traj} {arith} {' '.join(fault)}"
            if not f.get("faults") and f.get("fault") is None:
                fails.append(f"{tag}: the fault did not act ({f})")
            if not f["max_error_pct"] > h["max_error_pct"]:
                fails.append(f"{tag}: E% {f['max_error_pct']} not above healthy "
                             f"{h['max_error_pct']}")
            diff = [k for k, (a, b) in enumerate(zip(ref_h, ref_f)) if a != b]
            if len(ref_h) != 7000 or len(ref_f) != 7000 or diff:
                fails.append(f"{tag}: commanded reference differs from the healthy run's at "
                             f"{len(diff)} ticks (first {diff[:3]})")
            if traj != "multi":
                worst = max(abs(float(v) - formula(traj, k)) for k, v in enumerate(ref_h))
                if worst > 2e-6:
                    fails.append(f"{tag}: commanded reference {worst:.3g} rad off the formula")
            print(f"{tag}: {len(ref_h)} ticks, fault {f.get('fault')}, "
                  f"E% {h['max_error_pct']} -> {f['max_error_pct']}")

for m in fails:
    print("FAIL:", m)
sys.exit(1 if fails else 0)
