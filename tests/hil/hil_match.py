#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""HIL case: tool -> virtual drive -> plant over the loopback CAN bus must
match the SIL result of the same case (same stable outcome, |dE%| <= 0.1 pp).

usage: hil_match.py BINDIR TOOL [plant options as for host_sim run/hil]
Noise-free cases only: the move starts at a tick the tool decides, so a
noise sequence would be sampled at other instants than in SIL.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from canbus_util import Chain  # noqa: E402

J_NOMINAL = 6.87e-5
SIL_S = 3.0        # the SIL run: the move starts at t = 0 and lasts this long
PLANT_MAX_S = 600.0  # the plant waits this long (plant time) for the move at most: the
# plant ticks while each tool starts, so a loaded machine spends more of it first


def frac(text):
    if "/" in text:
        a, b = text.split("/")
        return float(a) / float(b)
    return float(text)


def main():
    try:
        import can  # noqa: F401  (tools/mcdrive needs Debian python3-can)
    except ImportError:
        print("SKIP: python3-can is not installed (tools/check.d/40-can.sh installs it)")
        return 77
    bindir, tool, opts = sys.argv[1], sys.argv[2], sys.argv[3:]
    sil_opts = [o for o in opts]
    for hil_only in ("--inject-loss", "--fault", "--inject-spoof"):  # options of the HIL transport
        while hil_only in sil_opts:
            i = sil_opts.index(hil_only)
            del sil_opts[i:i + 2]
    sil = subprocess.run([os.path.join(bindir, "host_sim"), "run", "--json", "--duration",
                          str(SIL_S)]
                         + sil_opts, capture_output=True, text=True, timeout=120)
    if sil.returncode != 0:
        print("SIL run failed:", sil.stderr)
        return 1
    sil = json.loads(sil.stdout)
    delta = frac(opts[opts.index("--delta") + 1]) if "--delta" in opts else 1.0
    design = "payload" not in opts
    # The plant runs until SIL_S of plant time after the drive's reference
    # started to move (host_sim hil --after-move), so how long the tool
    # takes to send its commands (a loaded machine) changes nothing; the
    # run is judged by plant ticks. The commands go one process at a time,
    # as a person types them: the command timeout is left at its default.
    chain = Chain(bindir, tool, plant_args=opts + ["--after-move", str(SIL_S)],
                  duration=PLANT_MAX_S)
    try:
        chain.tool("status")
        chain.tool("set", "tel_rate", 1000)
        if design and delta != 1.0:
            chain.tool("set", "j_a", "%.9g" % (delta * J_NOMINAL))
        chain.tool("enable")
        chain.tool("move", "1.0", "--duration", "1.0")
        if chain.plant.poll() is not None:
            print("plant finished before the move was accepted")
            return 1
        rc, out, err = chain.wait_plant(timeout=PLANT_MAX_S * 3)
    finally:
        drive_err = chain.close()
    sys.stderr.write(err + drive_err)
    if rc != 0:
        print("host_sim hil failed with %d" % rc)
        return 1
    hil = json.loads(out)
    h = hil["hil"]
    print("SIL: E%% = %.6f, stable %s" % (sil["max_error_pct"], sil["stable"]))
    print("HIL: E%% = %.6f, stable %s (%d ticks with reference, %d injected losses, "
          "%d re-sends, %d stale, "
          "latency p50 %d us p99 %d us max %d us, period jitter std %.1f us)"
          % (hil["max_error_pct"], hil["stable"], h["ref_samples"], h["injected_losses"],
             h["resends"], h["stale"],
             h["latency_us"]["p50"], h["latency_us"]["p99"], h["latency_us"]["max"],
             h["period_jitter_us"]["std"]))
    ok = True
    print("move from plant tick %d, %d ticks judged after it" % (
        h["move_start_tick"], h["ticks_after_move"]))
    if h["move_start_tick"] < 0 or h["ticks_after_move"] != int(round(SIL_S * 1000)):
        print("the run did not cover %.1f s of plant time after the move started" % SIL_S)
        ok = False
    if "--inject-loss" in opts and h["injected_losses"] < 50:
        print("fault injection did not happen")
        ok = False
    if "--inject-spoof" in opts:
        # One forged encoder frame from the future: the drive must count and
        # drop it (virtual_drive's stats) and go on tracking as in SIL.
        import re
        m = re.search(r"(\d+) future encoder frames dropped", drive_err)
        print("spoofed frames sent %d, drive dropped %s as from the future"
              % (h["spoofed"], m.group(1) if m else "?"))
        if h["spoofed"] != 1 or m is None or int(m.group(1)) < 1:
            print("the spoofed frame was not sent or not dropped")
            ok = False
    if "--fault" in opts:
        # CAN frame faults (tests/fault): each must have hit the bus, and the
        # drive must keep tracking as in SIL (a supervisor fault would cut
        # the amplifier and the comparison below would fail).
        cf = h["can_faults"]
        print("CAN faults injected: %s" % cf)
        for i, o in enumerate(opts):
            if o == "--fault":
                kind = opts[i + 1].split("@")[0]
                key = {"can_lost": "lost", "can_late": "late", "can_dup": "duplicated",
                       "can_reorder": "reordered"}[kind]
                if cf[key] < 1:
                    print("fault %s was not injected" % opts[i + 1])
                    ok = False
    if hil["stable"] != sil["stable"]:
        print("stable differs")
        ok = False
    if abs(hil["max_error_pct"] - sil["max_error_pct"]) > 0.1:
        print("|dE%%| = %.4f > 0.1 pp" % abs(hil["max_error_pct"] - sil["max_error_pct"]))
        ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
