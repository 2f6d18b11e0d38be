#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Monte Carlo mechanics (always on; ctest -L montecarlo):
- the JSON file depends only on (runs, seed, controller, plant model): byte-identical
  for --jobs 1, 2 and 3, and a merge of --shard I/K files is byte-identical to it;
- every run carries u_req_max_v, feasible, bounded, settled, fault, stable, band;
  u_req_max_v is recomputed here from the drawn plant and move (independently, in
  Python), feasible is u_req_max_v <= 8 V, stable is bounded and settled and no fault;
- band is the log band of the drawn J, and every summary figure (overall over
  feasible runs, all runs, per band) is the nearest-rank percentile of the results;
- the replay command of a run reproduces it exactly through `host_sim run`;
- hand-made moves of known voltage are feasible or not as the closed form says;
- bad usage is refused with exit status 2 and a message naming the option, and a
  bad output path fails before any run.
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
J, V, XI, K, N = 6.87e-5, 1.041e-3, 0.119, 0.21, 50.0
fails = []


def mc(tmp, jobs, controller, seed=11, extra=(), name=None):
    path = os.path.join(tmp, name or f"mc_{controller}_{jobs}_{seed}.json")
    subprocess.run([HS, "montecarlo", "--runs", str(RUNS), "--seed", str(seed),
                    "--controller", controller, "--jobs", str(jobs), "--json", path]
                   + list(extra), check=True, stdout=subprocess.DEVNULL)
    with open(path, "rb") as f:
        raw = f.read()
    return json.loads(raw), raw


def nearest_rank(values, p):
    v = sorted(values)
    return v[max(0, math.ceil(p / 100.0 * len(v)) - 1)]


def u_req(r):
    """Peak (J n a + v n w + xi sign w)/k over the 1 ms ticks of the quintic move."""
    j, v, xi, k = J * r["j_scale"], V * r["v_scale"], XI * r["xi_scale"], K * r["k_scale"]
    amp, nt = r["amplitude_rad"], round(r["move_s"] * 1000)
    d = nt / 1000.0
    peak = 0.0
    for i in range(nt):
        x = i / nt
        w = amp * x * x * (30 - 60 * x + 30 * x * x) / d
        a = amp * x * (60 - 180 * x + 120 * x * x) / (d * d)
        s = (w > 0) - (w < 0)
        peak = max(peak, abs((j * N * a + v * N * w + xi * s) / k))
    return peak


def band(js):
    x = (math.log(js) + math.log(20)) / (2 * math.log(20)) * 8
    return min(7, max(0, int(x)))


def check_summary(d, tag):
    res = d["results"]
    feas = [r for r in res if r["feasible"] and not r["rejected"]]
    for key in ("max_error_pct", "final_error_counts", "chatter_rms_v"):
        for subset, summ, what in ((feas, d[key], "feasible"),
                                   ([r for r in res if not r["rejected"]], d["all_runs"][key],
                                    "all")):
            vals = [r[key] for r in subset]
            if summ["n"] != len(vals):
                fails.append(f"{tag} {what} {key}: n {summ['n']} != {len(vals)}")
                continue
            for p, name in ((50, "p50"), (90, "p90"), (99, "p99"), (100, "max")):
                want = nearest_rank(vals, p)
                if abs(summ[name] - want) > 1e-5 * max(1.0, abs(want)):
                    fails.append(f"{tag} {what} {key} {name}: summary {summ[name]}, "
                                 f"results give {want}")
    for b in d["bands"]:
        inb = [r for r in res if r["band"] == b["band"]]
        if b["count"] != len(inb) or b["feasible"] != sum(r["feasible"] for r in inb):
            fails.append(f"{tag} band {b['band']}: counts do not match the results")
        fb = [r["max_error_pct"] for r in inb if r["feasible"] and not r["rejected"]]
        if fb and abs(b["max_error_pct"]["p90"] - nearest_rank(fb, 90)) > 1e-5 * max(
                1.0, nearest_rank(fb, 90)):
            fails.append(f"{tag} band {b['band']}: E% p90 is not the results' percentile")
        lo, hi = b["j_scale_lo"], b["j_scale_hi"]
        if any(not (lo * (1 - 1e-5) <= r["j_scale"] <= hi * (1 + 1e-5)) for r in inb):
            fails.append(f"{tag} band {b['band']}: a run's J is outside [{lo}, {hi}]")
    for key in ("stable", "feasible", "bounded", "settled"):
        if d[key] != sum(1 for r in res if r[key]):
            fails.append(f"{tag}: {key} count does not match the results")
    if d["faulted"] != sum(1 for r in res if r["fault"] is not None):
        fails.append(f"{tag}: faulted count does not match the results")


with tempfile.TemporaryDirectory() as tmp:
    a, araw = mc(tmp, 1, "robust")
    _, braw = mc(tmp, 2, "robust")
    _, craw = mc(tmp, 3, "robust")
    if araw != braw or araw != craw:
        fails.append("the JSON differs between --jobs 1, 2 and 3")
    if len(a["results"]) != RUNS or [r["index"] for r in a["results"]] != list(range(RUNS)):
        fails.append("results are not one per run index")
    other, _ = mc(tmp, 2, "robust", seed=12)
    if other["results"][0]["j_scale"] == a["results"][0]["j_scale"]:
        fails.append("a different seed drew the same plant")
    if a["plant_model"] != "ideal" or any("plant_terms" in r for r in a["results"]):
        fails.append("the default Monte Carlo is not on the ideal plant")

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
    light = sum(1 for r in a["results"] if r["j_scale"] < 1)
    if not 0.35 * RUNS < light < 0.65 * RUNS:
        fails.append(f"{light}/{RUNS} runs lighter than nominal; J is not log-uniform")

    # Per-run fields, recomputed.
    for r in a["results"]:
        want = u_req(r)
        if abs(r["u_req_max_v"] - want) > 1e-9 * max(1.0, want):
            fails.append(f"run {r['index']}: u_req_max_v {r['u_req_max_v']}, recomputed {want}")
            break
        if r["feasible"] != (r["u_req_max_v"] <= 8.0):
            fails.append(f"run {r['index']}: feasible {r['feasible']} at {r['u_req_max_v']} V")
        if r["stable"] != (r["bounded"] and r["settled"] and r["fault"] is None):
            fails.append(f"run {r['index']}: stable is not bounded && settled && no fault")
        if r["band"] != band(r["j_scale"]):
            fails.append(f"run {r['index']}: band {r['band']} for J scale {r['j_scale']}")
    check_summary(a, "robust seed 11")

    # Shards: three files merged = the unsharded file, byte for byte; the
    # merge refuses a missing, a doubled or a foreign shard.
    parts = []
    for i in (1, 2, 3):
        d, _ = mc(tmp, 2, "robust", extra=("--shard", f"{i}/3"), name=f"shard{i}.json")
        parts.append(os.path.join(tmp, f"shard{i}.json"))
        if d["shard"] != f"{i}/3" or len(d["results"]) != d["count"]:
            fails.append(f"shard {i}/3: header does not describe its share")
        check_summary(d, f"shard {i}/3")
    merged = os.path.join(tmp, "merged.json")
    subprocess.run([HS, "montecarlo-merge"] + parts[::-1] + ["--json", merged], check=True,
                   stdout=subprocess.DEVNULL)
    with open(merged, "rb") as f:
        if f.read() != araw:
            fails.append("montecarlo-merge of 3 shards is not byte-identical to the unsharded run")
    for argv, word in ((parts[:2], "missing"), (parts + parts[:1], "twice"),
                       (parts[:2] + [os.path.join(tmp, "mc_robust_2_12.json")], "shard file")):
        p = subprocess.run([HS, "montecarlo-merge"] + argv, capture_output=True, text=True)
        if p.returncode != 2 or word not in p.stderr:
            fails.append(f"merge of {len(argv)} files: rc {p.returncode}, {p.stderr.strip()}")
    # A shard run with another configured gear stiffness is another study.
    d, _ = mc(tmp, 2, "robust", extra=("--shard", "3/3", "--gear-stiffness", "440"),
              name="shard3k.json")
    if d.get("gear_stiffness_nm_rad") != 440:
        fails.append("--gear-stiffness is not recorded in the header")
    p = subprocess.run([HS, "montecarlo-merge"] + parts[:2] + [os.path.join(tmp, "shard3k.json")],
                       capture_output=True, text=True)
    if p.returncode != 2 or "another study" not in p.stderr:
        fails.append(f"merge across gear stiffnesses: rc {p.returncode}, {p.stderr.strip()}")

    # Replay: the worst run and a typical one, through `host_sim run --json`.
    for idx in (a["worst"][0], a["results"][RUNS // 2]["index"]):
        r = a["results"][idx]
        argv = shlex.split(r["replay"])
        assert argv[0] == "host_sim"
        got = json.loads(subprocess.run([HS] + argv[1:] + ["--json"], check=True,
                                        capture_output=True, text=True).stdout)
        for key in ("max_error_pct", "final_error_counts", "chatter_rms_v", "u_req_max_v"):
            if abs(got[key] - r[key]) > 1e-5 * max(1.0, abs(r[key])):
                fails.append(f"replay of run {idx}: {key} {got[key]} != {r[key]}")
        for key in ("stable", "feasible", "bounded", "settled", "fault"):
            if got[key] != r[key]:
                fails.append(f"replay of run {idx}: {key} differs")

    # The worst run is the worst: no other run is unstable-and-worse.
    w = a["results"][a["worst"][0]]
    for r in a["results"]:
        if (not r["stable"] and w["stable"]) or (
                r["stable"] == w["stable"] and r["max_error_pct"] > w["max_error_pct"]):
            fails.append(f"run {r['index']} is worse than the reported worst")
            break

    # A realistic-plant study draws the terms, and its replays carry them.
    rl, _ = mc(tmp, 2, "pid", extra=("--plant-model", "realistic"), name="real.json")
    t = [r.get("plant_terms") for r in rl["results"]]
    if rl["plant_model"] != "realistic" or any(x is None for x in t):
        fails.append("realistic Monte Carlo runs carry no plant_terms")
    elif not all(5e-5 <= x["amp_tau_s"] <= 5e-4 and x["delay_ticks"] == 1
                 and 1 <= x["breakaway_scale"] <= 1.6 and 0.7 <= x["stiffness_scale"] <= 1.3
                 for x in t):
        fails.append("realistic draws outside their documented ranges")
    else:
        r = rl["results"][rl["worst"][0]]
        got = json.loads(subprocess.run([HS] + shlex.split(r["replay"])[1:] + ["--json"],
                                        check=True, capture_output=True, text=True).stdout)
        if abs(got["max_error_pct"] - r["max_error_pct"]) > 1e-5 * max(1, r["max_error_pct"]):
            fails.append("replay of a realistic run does not reproduce it")
    if [r["j_scale"] for r in rl["results"]] != [r["j_scale"] for r in
                                                  mc(tmp, 1, "pid")[0]["results"]]:
        fails.append("the realistic study drew other ideal parameters than the ideal one")

# Hand-made moves: u_req of a move of A rad in D s on a plant of J scale F is
# recomputed here on the same 1 ms ticks; 20 x J, 1 rad in 0.5 s needs 8.55 V
# (not feasible), in 0.6 s 6.17 V (feasible).
for js, amp, move, want_feasible in ((1, 1.0, 1.0, True), (20, 1.0, 0.5, False),
                                     (20, -1.0, 0.6, True), (5, 0.5, 0.3, True)):
    out = subprocess.run([HS, "run", "--json", "--amplitude", str(amp), "--move-time", str(move),
                          "--duration", "2", "--plant-j-scale", str(js)],
                         check=True, capture_output=True, text=True).stdout
    got = json.loads(out)
    want = u_req({"j_scale": js, "v_scale": 1, "xi_scale": 1, "k_scale": 1,
                  "amplitude_rad": amp, "move_s": move})
    if abs(got["u_req_max_v"] - want) > 1e-5 * want or got["feasible"] != want_feasible \
            or (want <= 8.0) != want_feasible:
        fails.append(f"move {amp} rad in {move} s at {js} x J: u_req {got['u_req_max_v']} "
                     f"(want {want}), feasible {got['feasible']} (want {want_feasible})")

# Bad usage: exit status 2 with a message naming the option.
for argv, word in ((["--jobs", "0"], "--jobs"), (["--runs", "0"], "--runs"),
                   (["--controller", "lqr"], "--controller"), (["--bogus"], "--bogus"),
                   (["--shard", "0/3"], "--shard"), (["--shard", "4/3"], "--shard"),
                   (["--shard", "1/3x"], "--shard"), (["--shard", "1/0"], "--shard"),
                   (["--plant-model", "rigid"], "--plant-model"),
                   (["--gear-stiffness", "-1"], "--gear-stiffness")):
    p = subprocess.run([HS, "montecarlo"] + argv, capture_output=True, text=True)
    if p.returncode != 2 or word not in p.stderr:
        fails.append(f"montecarlo {' '.join(argv)}: rc {p.returncode}, {p.stderr.strip()}")
p = subprocess.run([HS, "run", "--plant-j-scale", "0"], capture_output=True, text=True)
if p.returncode != 2 or "--plant-j-scale" not in p.stderr:
    fails.append("run --plant-j-scale 0 was not rejected")
# The output path is checked before the runs: a million runs would take many
# minutes, a refused path returns at once (the timeout only catches a regression).
try:
    p = subprocess.run([HS, "montecarlo", "--runs", "1000000", "--json", "/nonexistent/x.json"],
                       capture_output=True, text=True, timeout=300)
    if p.returncode != 1 or "cannot write" not in p.stderr:
        fails.append(f"bad --json path: rc {p.returncode}, {p.stderr.strip()}")
except subprocess.TimeoutExpired:
    fails.append("bad --json path was only noticed after the runs")

for f in fails:
    print("FAIL:", f)
print(f"montecarlo: {'FAILED' if fails else 'ok'}")
sys.exit(1 if fails else 0)
