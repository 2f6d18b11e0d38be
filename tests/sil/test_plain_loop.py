#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""host_sim's plain run has a loop of its own (issue 14.3: no per-tick checks
of faults, lockstep, CSV, multi-segment command or delay). A run with --csv
takes the general loop: both must give the same result, field for field, over
controllers, arithmetics, trajectories, plants, noise and inertia ratios.
usage: test_plain_loop.py HOST_SIM"""
import json
import os
import subprocess
import sys
import tempfile

sim = sys.argv[1]
cases = []
for ctl in ("paper", "robust", "pid"):
    for arith in ("float", "fixed"):
        # ("move", []) and ("sine", []) are the fastest loop (ideal plant,
        # noise-free encoder, one sub-step); the rest take its other stretches.
        for traj, extra in (("sine", []), ("move", []), ("move", ["--plant-model", "realistic"]),
                            ("sine", ["--noise-counts", "1", "--noise-seed", "5"]),
                            ("move", ["--noise-counts", "1.3", "--noise-seed", "11",
                                      "--delta", "1/7", "--vary", "payload"]),
                            ("sine", ["--substeps", "4", "--plant-breakaway", "1.5",
                                      "--amplitude", "-0.4"])):
            cases.append(["--controller", ctl, "--arith", arith, "--trajectory", traj,
                          "--duration", "3", "--unchecked"] + extra)
# The drive faults mid-run (following error) and replaces its trajectory:
# both loops must agree after it. Both share the command generator's lag and
# its replay (sim_cmd_catch_up), so these cases do not prove the replay
# itself: test_sim_harness compares it with the drive's state byte for byte,
# and sil.cmd_reference checks the commanded reference after a fault.
faulting = []
for ctl in ("paper", "robust", "pid"):
    for arith in ("float", "fixed"):
        faulting.append(["--controller", ctl, "--arith", arith, "--trajectory", "sine",
                         "--amplitude", "3", "--move-time", "0.3", "--duration", "2",
                         "--unchecked"])
cases += faulting
faulted = 0
bad = 0
with tempfile.TemporaryDirectory() as d:
    csv = os.path.join(d, "t.csv")
    for c in cases:
        plain = subprocess.run([sim, "run", "--json"] + c, capture_output=True, text=True,
                               check=True).stdout
        general = subprocess.run([sim, "run", "--json", "--csv", csv] + c,
                                 capture_output=True, text=True, check=True).stdout
        if c in faulting and json.loads(plain).get("fault") is not None:
            faulted += 1
        if json.loads(plain) != json.loads(general):
            bad += 1
            print("differs:", " ".join(c))
            print("  plain:  ", plain.strip())
            print("  general:", general.strip())
print(f"test_plain_loop: {len(cases) - bad}/{len(cases)} cases agree, "
      f"{faulted}/{len(faulting)} of the faulting ones fault")
sys.exit(1 if bad or faulted == 0 else 0)
