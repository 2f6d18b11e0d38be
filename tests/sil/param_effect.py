#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Every drive parameter reaches the control law, on both arithmetics.

usage: param_effect.py HOST_SIM NAME ARITH    one case (ctest param.NAME.ARITH)
       param_effect.py HOST_SIM --list        the case names

Each case sets one parameter the way a user does (`host_sim run --param
NAME=VALUE`, the CAN PARAM_SET name, range and mapping: mc_params_check,
mc_params_to_config) to a value far from its default and asserts the change
the control law predicts against a run with the default on the same
arithmetic, and that the other arithmetic agrees on the changed run (so a
path that ignored the parameter fails even where the effect is in the same
direction). The reference figures come from the default run, never from
constants. The CAN-service parameters (tel_rate, node_id, cmd_timeout,
pos_limit) are tested through CAN frames in tests/can/test_mc_app_can.c.
"""
import json
import subprocess
import sys

J = 6.87e-5  # the paper's J, kg m^2


def run(host_sim, arith, param=None):
    # --unchecked: several cases (j_a 20 J, rho 0.9, ...) are sets the drive
    # refuses; the point here is that each value reaches the law.
    cmd = [host_sim, "run", "--json", "--unchecked", "--arith", arith]
    if param:
        cmd += ["--param", param]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise SystemExit("FAIL: %s exited %d: %s" % (" ".join(cmd), p.returncode, p.stderr))
    return json.loads(p.stdout)


# name: (NAME=VALUE, [(description, predicate(changed, nominal))]).
# Why each effect: eqs. (10)-(11), s = lambda e + de, u = k_eq w - rho s/(|s|+gamma).
CASES = {
    # A 20x design inertia (the paper's delta = 20): k_eq and the model are
    # wrong by 20x; Table 1 shows E% growing with delta.
    "j_a": ("j_a=%g" % (20 * J), [
        ("E% at least 10x the default's", lambda c, n: c["max_error_pct"] > 10 * n["max_error_pct"]),
    ]),
    # A slower sliding pole: the error decays at 10/s instead of 30/s.
    "lambda": ("lambda=10", [
        ("E% at least 1.5x the default's", lambda c, n: c["max_error_pct"] > 1.5 * n["max_error_pct"]),
        ("final error at least 2x the default's",
         lambda c, n: c["final_error_counts"] > 2 * n["final_error_counts"]),
    ]),
    # A switching gain of 0.9 V (the range's minimum, 1.6 x the 0.57 V
    # breakaway) barely overcomes the friction: the move lags far behind.
    "rho": ("rho=0.9", [
        ("|u| max <= rho (0.91 V)", lambda c, n: c["u_max_abs_v"] <= 0.91),
        ("E% at least 10x the default's", lambda c, n: c["max_error_pct"] > 10 * n["max_error_pct"]),
    ]),
    # A 10x boundary layer: a smoother, weaker law near s = 0.
    "gamma": ("gamma=0.2", [
        ("final error at least 5x the default's",
         lambda c, n: c["final_error_counts"] > 5 * n["final_error_counts"]),
        ("chatter below 0.2x the default's",
         lambda c, n: c["chatter_rms_v"] < 0.2 * n["chatter_rms_v"]),
    ]),
    # The output clamp at the range's minimum (the stale-encoder voltage,
    # 1.5 V): the default run needs more than 1.6 V.
    "u_limit": ("u_limit=1.5", [
        ("the default run needs > 1.6 V", lambda c, n: n["u_max_abs_v"] > 1.6),
        ("|u| max <= 1.5 V + 1 DAC LSB", lambda c, n: c["u_max_abs_v"] <= 1.5 + 20.0 / 65536),
        ("E% above the default's", lambda c, n: c["max_error_pct"] > n["max_error_pct"]),
    ]),
    # A 10x slower velocity filter: the phase lag costs tracking.
    "vel_tau": ("vel_tau=0.02", [
        ("E% at least 2x the default's", lambda c, n: c["max_error_pct"] > 2 * n["max_error_pct"]),
    ]),
}


def main():
    host_sim = sys.argv[1]
    if sys.argv[2] == "--list":
        print("\n".join("%s %s" % (n, a) for n in CASES for a in ("float", "fixed")))
        return 0
    name, arith = sys.argv[2], sys.argv[3]
    other = "fixed" if arith == "float" else "float"
    param, checks = CASES[name]
    nominal = run(host_sim, arith)
    changed = run(host_sim, arith, param)
    changed_other = run(host_sim, other, param)
    problems = []
    for what, ok in checks:
        if not ok(changed, nominal):
            problems.append(what)
    # Same parameter, other arithmetic: same closed loop (the equiv limit
    # is 0.05 pp; 2 % of E% more for the saturated, stalled cases).
    d = abs(changed["max_error_pct"] - changed_other["max_error_pct"])
    if d > 0.05 + 0.02 * changed["max_error_pct"]:
        problems.append("%s and %s disagree: E%% %.4f vs %.4f" % (
            arith, other, changed["max_error_pct"], changed_other["max_error_pct"]))
    keys = ("max_error_pct", "final_error_counts", "u_max_abs_v", "chatter_rms_v")
    print("param %s (%s): default %s" % (param, arith, " ".join(
        "%s=%.4g" % (k, nominal[k]) for k in keys)))
    print("    changed %s; %s changed E%% %.4g" % (" ".join(
        "%s=%.4g" % (k, changed[k]) for k in keys), other, changed_other["max_error_pct"]))
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
