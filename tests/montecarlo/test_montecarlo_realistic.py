#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Robust mode on the realistic plant (issue 11), on Monte Carlo runs of a fixed seed:
  100 % of runs bounded; E% p50, p90, p99 over feasible runs at or below the PID baseline's;
  at least MIN_SETTLED of the feasible runs settled (the issue's goal is 99 %, not met: this
  is the regression floor, docs/robust_control.md §8: 91.5 %, main 912d577 gives 91.0 % (fails
  it), the compliant-gear feed-forward 91.8 % (917 of 999)); and the gear stiffness the host
  configures for a compliant gear (host_sim's default, the size-8 catalogue value) settles
  more runs than the same drive configured rigid (--gear-stiffness 0), which is what the
  configuration is for.
usage: test_montecarlo_realistic.py PATH/TO/host_sim [RUNS] [SEED]"""
import json
import os
import subprocess
import sys
import tempfile

HS = sys.argv[1]
RUNS = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
SEED = int(sys.argv[3]) if len(sys.argv) > 3 else 20261216
# Measured on seed 20261216, 1,000 runs: 91.1 % (configured rigid 88.9 %, PID 63.5 %); 2,000 runs of
# seeds 5 / 31337 / 77 / 2024: 90.0-91.5 %.
MIN_SETTLED = 0.915
fails = []


def mc(tmp, controller, *extra):
    path = os.path.join(tmp, f"real_{controller}{len(extra)}.json")
    subprocess.run([HS, "montecarlo", "--plant-model", "realistic", "--runs", str(RUNS),
                    "--seed", str(SEED), "--controller", controller, "--jobs", "2", "--json",
                    path, *extra], check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        return json.load(f)


with tempfile.TemporaryDirectory() as tmp:
    rob = mc(tmp, "robust")
    rigid = mc(tmp, "robust", "--gear-stiffness", "0")
    pid = mc(tmp, "pid")

share = rob["feasible_settled"] / rob["feasible"]
share_rigid = rigid["feasible_settled"] / rigid["feasible"]
e, q = rob["max_error_pct"], pid["max_error_pct"]
print(f"realistic, {RUNS} runs, seed {SEED}: robust bounded {rob['bounded']}/{rob['count']}, "
      f"feasible settled {rob['feasible_settled']}/{rob['feasible']} ({100 * share:.1f} %; "
      f"configured rigid {100 * share_rigid:.1f} %, PID "
      f"{100 * pid['feasible_settled'] / pid['feasible']:.1f} %)")
print(f"  E% p50/p90/p99 robust {e['p50']:.3f}/{e['p90']:.3f}/{e['p99']:.2f}, "
      f"PID {q['p50']:.3f}/{q['p90']:.3f}/{q['p99']:.2f}")
if rob["bounded"] != rob["count"]:
    fails.append(f"{rob['count'] - rob['bounded']} runs not bounded (goal: all)")
for p in ("p50", "p90", "p99"):
    if not e[p] <= q[p]:
        fails.append(f"E% {p} robust {e[p]:.3f} > PID {q[p]:.3f}")
if not share >= MIN_SETTLED:
    fails.append(f"{100 * share:.1f} % of feasible runs settled (floor {100 * MIN_SETTLED:.1f} %)")
if not rob["feasible_settled"] > rigid["feasible_settled"]:
    fails.append(f"configured stiffness settles {rob['feasible_settled']}, not more than "
                 f"configured rigid ({rigid['feasible_settled']})")
for x in fails:
    print("FAIL:", x)
print(f"montecarlo realistic: {'FAILED' if fails else 'ok'}")
sys.exit(1 if fails else 0)
