#!/usr/bin/python3
"""Monte Carlo contract: results depend only on (seed, index), not on --jobs;
the replay command of a run reproduces it exactly through `host_sim run`;
the printed summary is the nearest-rank percentiles of the per-run results.
usage: test_montecarlo.py PATH/TO/host_sim"""
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile

HS = sys.argv[1]
RUNS = 200
fails = []


def mc(tmp, jobs, controller, seed=11):
    path = os.path.join(tmp, f"mc_{controller}_{jobs}.json")
    subprocess.run([HS, "montecarlo", "--runs", str(RUNS), "--seed", str(seed),
                    "--controller", controller, "--jobs", str(jobs), "--json", path],
                   check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        return json.load(f)


def nearest_rank(values, p):
    v = sorted(values)
    return v[max(0, math.ceil(p / 100.0 * len(v)) - 1)]


with tempfile.TemporaryDirectory() as tmp:
    a = mc(tmp, 1, "robust")
    b = mc(tmp, 2, "robust")
    c = mc(tmp, 3, "robust")
    if a["results"] != b["results"] or a["results"] != c["results"]:
        fails.append("results differ between --jobs 1, 2 and 3")
    if len(a["results"]) != RUNS or [r["index"] for r in a["results"]] != list(range(RUNS)):
        fails.append("results are not one per run index")
    other = mc(tmp, 2, "robust", seed=12)
    if other["results"][0]["j_scale"] == a["results"][0]["j_scale"]:
        fails.append("a different seed drew the same plant")

    # The draws stay inside the documented distributions.
    for r in a["results"]:
        ok = (1 / 20 <= r["j_scale"] <= 20 and 0.5 <= r["v_scale"] <= 1.5
              and 0.5 <= r["xi_scale"] <= 1.5 and 0.8 <= r["k_scale"] <= 1.2
              and r["counts_per_rev"] in (16384, 20000, 90000, 360000)
              and 0 <= r["noise_counts"] <= 1.5 and 0.2 <= abs(r["amplitude_rad"]) <= 2
              and 0.5 <= r["move_s"] <= 2 and abs(r["duration_s"] - r["move_s"] - 2) < 1e-9)
        if not ok:
            fails.append(f"run {r['index']} drawn outside the distributions: {r}")
            break
    # Log-uniform J: about half the runs lighter than nominal.
    light = sum(1 for r in a["results"] if r["j_scale"] < 1)
    if not 0.35 * RUNS < light < 0.65 * RUNS:
        fails.append(f"{light}/{RUNS} runs lighter than nominal; J is not log-uniform")

    # Summary = percentiles of the per-run figures.
    for key in ("max_error_pct", "final_error_counts", "chatter_rms_v"):
        vals = [r[key] for r in a["results"]]
        for p, name in ((50, "p50"), (90, "p90"), (99, "p99"), (100, "max")):
            want = nearest_rank(vals, p)
            got = a[key][name]
            if abs(got - want) > 1e-5 * max(1.0, abs(want)):
                fails.append(f"{key} {name}: summary {got}, results give {want}")
    if a["stable"] != sum(1 for r in a["results"] if r["stable"]):
        fails.append("stable count does not match the results")

    # Replay: the worst run and a typical one, through `host_sim run --json`.
    for idx in (a["worst"][0], a["results"][RUNS // 2]["index"]):
        r = a["results"][idx]
        argv = shlex.split(r["replay"])
        assert argv[0] == "host_sim"
        out = subprocess.run([HS] + argv[1:] + ["--json"], check=True,
                             capture_output=True, text=True).stdout
        got = json.loads(out)
        for key in ("max_error_pct", "final_error_counts", "chatter_rms_v"):
            if abs(got[key] - r[key]) > 1e-5 * max(1.0, abs(r[key])):
                fails.append(f"replay of run {idx}: {key} {got[key]} != {r[key]}")
        if got["stable"] != r["stable"]:
            fails.append(f"replay of run {idx}: stable differs")

    # The worst run is the worst: no other run is unstable-and-worse.
    w = a["results"][a["worst"][0]]
    for r in a["results"]:
        if (not r["stable"] and w["stable"]) or (
                r["stable"] == w["stable"] and r["max_error_pct"] > w["max_error_pct"]):
            fails.append(f"run {r['index']} is worse than the reported worst")
            break

# Bad usage: exit status 2 with a message naming the option.
for argv, word in ((["--jobs", "0"], "--jobs"), (["--runs", "0"], "--runs"),
                   (["--controller", "lqr"], "--controller"), (["--bogus"], "--bogus")):
    p = subprocess.run([HS, "montecarlo"] + argv, capture_output=True, text=True)
    if p.returncode != 2 or word not in p.stderr:
        fails.append(f"montecarlo {' '.join(argv)}: rc {p.returncode}, {p.stderr.strip()}")
p = subprocess.run([HS, "run", "--plant-j-scale", "0"], capture_output=True, text=True)
if p.returncode != 2 or "--plant-j-scale" not in p.stderr:
    fails.append("run --plant-j-scale 0 was not rejected")

for f in fails:
    print("FAIL:", f)
print(f"montecarlo: {'FAILED' if fails else 'ok'}")
sys.exit(1 if fails else 0)
