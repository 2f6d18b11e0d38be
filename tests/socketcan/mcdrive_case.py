#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""tools/mcdrive on python-can's socketcan interface (or any bus): the
README's first move one command at a time against the virtual drive and the
HIL plant: status, enable, move --wait, log (telemetry switched on by the
log itself), move --log, disable.

usage: mcdrive_case.py OUTDIR [--iface IFACE]   (default $MC_HIL_IFACE)
Exit 0 when every step answered as a user expects, 1 otherwise.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "hil"))
from canbus_util import Chain  # noqa: E402

TOOL = os.path.join(ROOT, "tools", "mcdrive")


def main():
    out = sys.argv[1]
    iface = sys.argv[3] if len(sys.argv) > 3 and sys.argv[2] == "--iface" else None
    bindir = os.environ.get("MC_BIN", os.path.join(ROOT, "build", "host", "bin"))
    c = Chain(bindir, TOOL, duration=600.0, iface=iface)
    fails = []

    def step(args, want, rc=0):
        r = c.tool(*args, check=False, timeout=120)
        text = r.stdout + r.stderr
        good = r.returncode == rc and want in text and "Traceback" not in text
        print("$ mcdrive --can %s %s  -> rc %d %s" % (c.iface, " ".join(args), r.returncode,
                                                     "ok" if good else "FAILED"))
        for ln in text.strip().splitlines():
            print("    " + ln)
        if not good:
            fails.append(" ".join(args))
        return r

    try:
        step(["status"], "node 1: disabled, faults: none")
        step(["enable"], "enable: ok")
        step(["status"], "node 1: enabled, faults: none")
        step(["move", "1.0", "--duration", "1.0", "--wait"], "accepted")
        csv = os.path.join(out, "mcdrive_log.csv")
        r = step(["log", "--csv", csv, "--seconds", "2"], "samples written to")
        n = int(r.stdout.split("log: ")[1].split()[0]) if "log: " in r.stdout else 0
        last = open(csv).read().splitlines()[-1].split(",") if n else ["0"] * 4
        if n < 50 or abs(float(last[2]) - 1.0) > 1e-6 or abs(float(last[3]) - 1.0) > 2e-3:
            print("log: %d samples, last %s: not at the 1 rad target" % (n, last))
            fails.append("log content")
        step(["get", "tel_rate"], "tel_rate = 0")  # the log put it back
        mv = os.path.join(out, "mcdrive_move.csv")
        step(["move", "0", "--duration", "0.5", "--log", mv], "samples written to")
        rows = open(mv).read().splitlines()[1:] if os.path.exists(mv) else []
        if not rows or abs(float(rows[-1].split(",")[2])) > 1e-6:
            print("move --log: %d rows, the reference did not end at 0" % len(rows))
            fails.append("move --log content")
        step(["status"], "node 1: enabled, faults: none")
        step(["set", "lambda", "1e40"], "lambda is 10 .. 500", rc=2)
        step(["disable"], "disable: ok")
    finally:
        err = c.close()
    if fails:
        sys.stdout.write(err)
    print("mcdrive on %s: %s" % (c.iface, "FAILED: " + "; ".join(fails) if fails else "ok"))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
