#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""pil_run.py - run one PIL image in QEMU and compare it with host_sim.

  pil_run.py --qemu QEMU --machine mps2-an386 --image mc_pil.elf
             --host-sim host_sim --delta D [--vary design|payload]
             [--duration S] [--bench] [--no-compare]

Runs the image under -icount shift=0,sleep=off (deterministic virtual time:
one instruction = 1 ns, idle time skipped), reads its JSON result line from
the semihosting console, runs `host_sim run --delta D --vary V --json` with
the same options (and --arith when the image is not the float path), and
checks: same stable outcome, |dE%| <= 0.05 percentage points, final error
within 1 count, and (both sides are scored by the same metrics module,
host_sim/metrics) the same bounded and settled verdicts and chatter RMS
within TOL_CHATTER_V. Prints both results and the differences.
With --report-only a mismatch is printed but not failed (rows outside the
issue's sweep, e.g. the sine, whose end-of-run error is taken mid-motion).
Exit: 0 pass, 1 mismatch or failed run, 77 image or QEMU missing (CTest
SKIP_RETURN_CODE), 2 usage.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

SKIP = 77
TOL_E_PP = 0.05
TOL_FINAL_COUNTS = 1.0
# Chatter RMS (V): the same definition on both sides; 1 mV is ~3 DAC LSB
# (20 V / 65536), far above the x86-vs-Arm differences seen (< 1e-5 V).
TOL_CHATTER_V = 1.0e-3


def run_pil(qemu, machine, image, delta, vary, duration, traj, bench, timeout, ctrl="paper"):
    args = ["arg=pil", f"arg=delta={delta}", f"arg=vary={vary}", f"arg=duration={duration}",
            f"arg=traj={traj}"]
    if ctrl != "paper":
        args.append(f"arg=ctrl={ctrl}")
    if bench:
        args.append("arg=bench=1")
    cmd = [qemu, "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
           "-icount", "shift=0,sleep=off",
           "-semihosting-config", "enable=on,target=native," + ",".join(args),
           "-kernel", image]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    text = p.stdout + p.stderr  # QEMU writes the semihosting console to stderr
    lines = [ln for ln in text.splitlines() if ln.startswith("{")]
    if p.returncode != 0 or not lines:
        print(" ".join(cmd))
        print(text)
        raise RuntimeError(f"PIL run failed (exit {p.returncode})")
    return json.loads(lines[-1]), cmd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--host-sim")
    ap.add_argument("--host-ref", help="pil_host_ref: full-precision host metrics")
    ap.add_argument("--delta", default="1")
    ap.add_argument("--vary", default="design", choices=["design", "payload"])
    ap.add_argument("--duration", default="8")
    ap.add_argument("--trajectory", default="move", choices=["move", "sine"])
    ap.add_argument("--bench", action="store_true")
    ap.add_argument("--controller", default="paper", choices=["paper", "robust", "pid"])
    ap.add_argument("--no-compare", action="store_true")
    ap.add_argument("--report-only", action="store_true",
                    help="print the comparison but exit 0 on a mismatch (informational rows)")
    ap.add_argument("--timeout", type=float, default=300.0)
    a = ap.parse_args()

    qemu = shutil.which(a.qemu)
    if qemu is None:
        print(f"SKIP: {a.qemu} not found (Debian package qemu-system-arm)")
        return SKIP
    if not os.path.isfile(a.image):
        print(f"SKIP: PIL image {a.image} not built (tools/check.d/20-mcu.sh builds it)")
        return SKIP

    try:
        pil, _ = run_pil(qemu, a.machine, a.image, a.delta, a.vary, a.duration,
                         a.trajectory, a.bench, a.timeout, a.controller)
    except (RuntimeError, subprocess.TimeoutExpired, json.JSONDecodeError) as e:
        print(f"FAIL: {e}")
        return 1
    print("pil :", json.dumps(pil))
    if a.no_compare:
        return 0
    if not a.host_sim:
        print("FAIL: --host-sim is required to compare")
        return 2

    # --unchecked: the PIL image runs its trajectory without the CAN
    # service's combination and move rules (delta 20 breaks them).
    hcmd = [a.host_sim, "run", "--unchecked", "--delta", a.delta, "--vary", a.vary,
            "--duration", a.duration, "--trajectory", a.trajectory, "--json",
            "--controller", a.controller]
    if pil.get("arith", "float") != "float":
        hcmd += ["--arith", pil["arith"]]
    h = subprocess.run(hcmd, capture_output=True, text=True, timeout=a.timeout)
    if h.returncode != 0:
        print(" ".join(hcmd))
        print(h.stdout, h.stderr)
        print("FAIL: host_sim run failed")
        return 1
    host = json.loads(h.stdout.strip().splitlines()[-1])
    print("host:", json.dumps(host))

    ok = True
    if abs(pil["delta"] - host["delta"]) > 1e-9 * max(1.0, abs(host["delta"])):
        print(f"FAIL: the runs disagree on delta: pil {pil['delta']} host {host['delta']}")
        ok = False
    if pil["stable"] != host["stable"]:
        print(f"FAIL: stable differs: pil {pil['stable']} host {host['stable']}")
        ok = False
    d_e = None
    if pil["max_error_pct"] is None:
        print("FAIL: PIL max_error_pct is not finite")
        ok = False
    else:
        d_e = pil["max_error_pct"] - host["max_error_pct"]
        if abs(d_e) > TOL_E_PP:
            print(f"FAIL: |dE%| = {abs(d_e):.6g} pp > {TOL_E_PP}")
            ok = False
    d_f = None
    if pil["final_error_counts"] is None:
        print("FAIL: PIL final_error_counts is not finite")
        ok = False
    else:
        d_f = pil["final_error_counts"] - host["final_error_counts"]
        if abs(d_f) > TOL_FINAL_COUNTS:
            print(f"FAIL: |d final error| = {abs(d_f):.6g} counts > {TOL_FINAL_COUNTS}")
            ok = False
    for key in ("bounded", "settled"):
        if key in pil and key in host and pil[key] != host[key]:
            print(f"FAIL: {key} differs: pil {pil[key]} host {host[key]}")
            ok = False
    d_c = None
    if pil.get("chatter_rms_v") is not None and "chatter_rms_v" in host:
        d_c = pil["chatter_rms_v"] - host["chatter_rms_v"]
        if abs(d_c) > TOL_CHATTER_V:
            print(f"FAIL: |d chatter| = {abs(d_c):.6g} V > {TOL_CHATTER_V}")
            ok = False
    if pil.get("overruns", 0) != 0:
        print(f"FAIL: {pil['overruns']} tick overruns in QEMU")
        ok = False
    if a.host_ref and a.controller == "paper":  # pil_host_ref runs the paper mode
        r = subprocess.run([a.host_ref, a.delta, a.vary, a.duration, a.trajectory], capture_output=True,
                           text=True, timeout=a.timeout)
        if r.returncode == 0:
            ref = json.loads(r.stdout)
            if ref["stable"] != host["stable"]:
                print("FAIL: pil_host_ref disagrees with host_sim")
                ok = False
            if pil["max_error_pct"] is not None and pil["final_error_counts"] is not None:
                print(f"full precision: dE% = {pil['max_error_pct'] - ref['max_error_pct']:+.3e} pp, "
                      f"d final = {pil['final_error_counts'] - ref['final_error_counts']:+.3e} counts "
                      f"(PIL printed to 1e-9)")
    print(f"{a.trajectory} delta {a.delta} vary {a.vary} on {pil.get('cpu')}: dE% = "
          f"{d_e if d_e is None else f'{d_e:+.6f}'} pp, d final = "
          f"{d_f if d_f is None else f'{d_f:+.6f}'} counts, d chatter = "
          f"{d_c if d_c is None else f'{d_c:+.2e}'} V, stable {pil['stable']} -> "
          f"{'PASS' if ok else 'FAIL'}")
    if a.report_only:
        return 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
