#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Sample the robust mode's whole design range with `host_sim run` (wider
than `host_sim montecarlo`'s draw): J log-uniform over [J/20, 20 J], v and xi
+/-50 %, k +/-20 %, amplitude log-uniform 0.05..3 rad with random sign, move
time 0.3..3 s, a quarter of the runs the multi-segment move with reversals,
encoder 16384/20000/90000/360000 counts/rev, noise NOISE counts RMS (1 by
default; 'draw' draws 0..1.5). Only feasible runs count (peak voltage the
real plant needs <= 8 V). A run meets the goal when E% <= 1.0 (or the max
error <= 10 counts on small moves) and the final error <= 2 counts.

usage: robust_range.py HOST_SIM [--runs N] [--seed S] [--controller C]
                       [--noise RMS|draw] [--jobs J]
Prints the pass rate, percentiles and the worst runs with their commands.
"""
import argparse
import json
import math
import random
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

J, V, K, XI, N = 6.87e-5, 1.041e-3, 0.21, 0.119, 50.0
MULTI = [(1.0, 1.0), (-0.5, 1.5), (0.25, 0.6), (0.0, 0.4)]  # target x A, duration x T
MULTI_START_S = [0.0, 2.0, 4.5, 5.5]  # commanded at these times (host_sim sim_opts.c)
REST_S = 2.0  # every move is judged after 2 s at rest


def duration(p):
    """The move's end plus REST_S: for the multi move the last segment's end (6 T + 3 s, used
    before, left 0.3 s after it at T = 0.5 s and ended before it below T = 0.45 s)."""
    if p["traj"] == "move":
        return p["T"] + REST_S
    return max(t0 + d * p["T"] for t0, (_, d) in zip(MULTI_START_S, MULTI)) + REST_S


def seg_peak(a, t, j, v, k, xi):
    peak = 0.0
    for i in range(1, 200):
        x = i / 200.0
        w = abs(a) * x * x * (30 - 60 * x + 30 * x * x) / t
        acc = abs(a) * x * (60 - 180 * x + 120 * x * x) / (t * t)
        peak = max(peak, abs(j * N * acc + v * N * w + xi) / k)
    return peak


def u_req(p):
    j, v = J * p["j"], V * p["v"]
    k, xi = K * p["k"], XI * p["xi"]
    if p["traj"] == "move":
        return seg_peak(p["amp"], p["T"], j, v, k, xi)
    prev, peak = 0.0, 0.0
    for tgt, dur in MULTI:
        peak = max(peak, seg_peak((tgt - prev) * p["amp"], dur * p["T"], j, v, k, xi))
        prev = tgt
    return peak


def draw(rng, noise):
    p = {"j": math.exp(rng.uniform(-math.log(20), math.log(20))),
         "v": rng.uniform(0.5, 1.5), "xi": rng.uniform(0.5, 1.5), "k": rng.uniform(0.8, 1.2),
         "amp": math.exp(rng.uniform(math.log(0.05), math.log(3.0))) * rng.choice((-1, 1)),
         "T": rng.uniform(0.3, 3.0), "cpr": rng.choice((16384, 20000, 90000, 360000)),
         "noise": rng.uniform(0.0, 1.5) if noise == "draw" else float(noise),
         "traj": "multi" if rng.random() < 0.25 else "move", "seed": rng.randrange(1, 2**31)}
    p["dur"] = duration(p)
    return p


def cmd(hs, c, p):
    return [hs, "run", "--controller", c, "--trajectory", p["traj"], "--amplitude",
            repr(p["amp"]), "--move-time", repr(p["T"]), "--duration", repr(p["dur"]),
            "--counts-per-rev", str(p["cpr"]), "--noise-counts", repr(p["noise"]),
            "--noise-seed", str(p["seed"]), "--plant-j-scale", repr(p["j"]),
            "--plant-v-scale", repr(p["v"]), "--plant-xi-scale", repr(p["xi"]),
            "--plant-k-scale", repr(p["k"]), "--json"]


def pct(vals, q):
    v = sorted(vals)
    return v[max(0, math.ceil(q / 100.0 * len(v)) - 1)] if v else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("host_sim")
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--controller", default="robust")
    ap.add_argument("--noise", default="1")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    draws = [draw(rng, a.noise) for _ in range(a.runs)]
    feas = [p for p in draws if u_req(p) <= 8.0]

    def one(p):
        out = subprocess.run(cmd(a.host_sim, a.controller, p), capture_output=True, text=True,
                             check=True).stdout
        r = json.loads(out)
        cnt = 2 * math.pi / p["cpr"]
        p["E"] = r["max_error_pct"]
        p["maxc"] = r["max_error_pct"] / 100.0 * abs(p["amp"]) / cnt
        p["fin"] = r["final_error_counts"]
        p["ch"] = r["chatter_rms_v"]
        p["ok"] = (p["E"] <= 1.0 or p["maxc"] <= 10.0) and p["fin"] <= 2.0
        return p

    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        res = list(ex.map(one, feas))
    ok = sum(1 for p in res if p["ok"])
    print(f"{a.controller}: {len(draws)} drawn, {len(res)} feasible, goal met {ok}/{len(res)} "
          f"({100.0 * ok / max(1, len(res)):.1f} %)")
    for key in ("E", "fin", "ch"):
        vals = [p[key] for p in res]
        print(f"  {key:4s} p50 {pct(vals, 50):8.4g} p90 {pct(vals, 90):8.4g} "
              f"p99 {pct(vals, 99):8.4g} max {max(vals):8.4g}")
    print(f"  final error above 2 counts: {sum(1 for p in res if p['fin'] > 2.0)}/{len(res)}")
    for tr in ("move", "multi"):
        sub = [p for p in res if p["traj"] == tr]
        if sub:
            print(f"  {tr:5s}: goal met {sum(1 for p in sub if p['ok'])}/{len(sub)}")
    bad = sorted((p for p in res if not p["ok"]), key=lambda p: -p["E"])
    print(f"failing runs ({len(bad)}), worst first:")
    for p in bad[:8]:
        print(f"  E% {p['E']:.3f} ({p['maxc']:.1f} counts) final {p['fin']:.2f} chatter "
              f"{p['ch']:.3f}\n    " + " ".join(cmd("host_sim", a.controller, p)[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
