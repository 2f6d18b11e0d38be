#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""On-drive identification over a bus: for each plant inertia scale, the
virtual drive + host_sim hil (payload J_plant = scale * J), `mcdrive enable`,
`mcdrive identify --json`; J, v and xi must each be within 5 % of the
plant's. The first scale also runs with --apply: j_a, v and xi are written
and saved (the store file holds them, `get` reads each back).

usage: identify_case.py --bin BIN [--scales 0.1,1,10] [--iface IFACE]
IFACE defaults to $MC_HIL_IFACE, else a private udp:PORT bus. Exit 0 all
within tolerance, 1 otherwise.
"""
import argparse
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "hil"))
from canbus_util import Chain  # noqa: E402

TOOL = os.path.join(ROOT, "tools", "mcdrive")
J, V, XI = 6.87e-5, 1.041e-3, 0.119
TOL = 0.05


def one(bindir, scale, iface, tmp, apply, cycles):
    store = os.path.join(tmp, "store_%g.bin" % scale) if apply else None
    c = Chain(bindir, TOOL, plant_args=["--vary", "payload", "--delta", repr(1.0 / scale)],
              duration=600.0, store=store, iface=iface)
    ok = True
    try:
        c.tool("enable")
        args = ["identify", "--json", "--no-plot", "--cycles", str(cycles),
                "--log", os.path.join(tmp, "id_%g.csv" % scale)]
        if apply:
            args.append("--apply")
        r = c.tool(*args, timeout=300)
        fit = json.loads(r.stdout.strip().splitlines()[-1])
        errs = {"J": fit["j_kg_m2"] / (scale * J) - 1.0, "v": fit["v_nm_s"] / V - 1.0,
                "xi": fit["xi_nm"] / XI - 1.0}
        print("J scale %-5g: J %.5g (%+.2f %%), v %.5g (%+.2f %%), xi %.5g (%+.2f %%), "
              "residual %.3g N m, %d samples, %d gaps filled%s" % (
                  scale, fit["j_kg_m2"], 100 * errs["J"], fit["v_nm_s"], 100 * errs["v"],
                  fit["xi_nm"], 100 * errs["xi"], fit["residual_rms_nm"], fit["samples_used"],
                  fit["gaps_filled"], ", applied" if fit["applied"] else ""))
        # What the link lost (the tool's own account: ticks without
        # telemetry, frames the receive queue dropped, replies lost).
        print("  telemetry lost on %d ticks, %d frames dropped by the host's receive queue, "
              "%d replies lost" % (fit["ticks_lost"], fit["frames_dropped"],
                                   fit["replies_lost"]))
        for ln in r.stderr.splitlines():
            if ln.startswith("identify:") or "no reply" in ln:
                print("  " + ln)
        for k, e in errs.items():
            if not abs(e) <= TOL:
                print("  %s off by %.2f %% > %.0f %%" % (k, 100 * e, 100 * TOL))
                ok = False
        if apply:
            # j_a, v and xi are written (issue 13.3), each read back from the drive.
            for pname, key in (("j_a", "j_kg_m2"), ("v", "v_nm_s"), ("xi", "xi_nm")):
                got = float(c.tool("get", pname).stdout.split("=")[1])
                if abs(got / fit[key] - 1.0) > 1e-6:
                    print("  %s after --apply is %g, not the fit %g" % (pname, got, fit[key]))
                    ok = False
            st = c.tool("status").stdout
            if "node 1: disabled" not in st or not os.path.getsize(store) > 0:
                print("  --apply: drive not disabled or nothing saved: %s" % st)
                ok = False
        # gamma restored after the excitation
        g = float(c.tool("get", "gamma").stdout.split("=")[1])
        if abs(g - 0.02) > 1e-9:
            print("  gamma is %g after identify, not restored to 0.02" % g)
            ok = False
    except AssertionError as e:
        print("  %s" % e)
        ok = False
    finally:
        err = c.close()
    if not ok:
        sys.stdout.write(err)
    return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--scales", default="0.1,1,10")
    ap.add_argument("--iface")
    ap.add_argument("--cycles", type=int, default=2, help="excitation cycles (2)")
    a = ap.parse_args()
    scales = [float(x) for x in a.scales.split(",")]
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for i, s in enumerate(scales):
            ok = one(a.bin, s, a.iface, tmp, apply=(i == 0), cycles=a.cycles) and ok
    print("identify on %s: %s" % (a.iface or os.environ.get("MC_HIL_IFACE") or "udp",
                                   "ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
