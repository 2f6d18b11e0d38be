#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""mcdrive dac-test against the virtual drive on a private loopback bus:
the drive must put each step's DAC code out with the amplifier off (seen
on the bus in its HIL_DAC frames), refuse while enabled, and end at 0 V;
and mcdrive status --boot must decode an MCU boot frame.
Judged by what the drive put on the bus, tick by tick: the watch lasts
until the tool has exited and the drive has run TAIL_TICKS more ticks
(its last 0 V frame may still be queued, or not yet sent, when the tool
exits). Wall-clock limits are hang guards only (canbus_util.HANG_S).
Usage: test_dac_test.py BINDIR MCDRIVE"""
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "hil"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "pylib"))
import canbus_util  # noqa: E402
import mcdrive_can  # noqa: E402

TAIL_TICKS = 50  # drive ticks watched after the tool exits


def hang(what, proc):
    """A hang guard fired: stop the tool and fail saying what never happened."""
    if proc.poll() is None:
        proc.kill()
    out, err = proc.communicate(timeout=canbus_util.HANG_S)
    raise AssertionError("%s within %.0f s (hang guard); tool output: %s%s" % (
        what, canbus_util.HANG_S, out, err))


def code_for(v):
    """firmware/core/mc_out.h coding: 0x8000 + v / 10 V * 0x8000, saturated, nearest."""
    c = int(round(0x8000 + v / 10.0 * 0x8000))
    return max(0, min(0xFFFF, c))


def main():
    bindir, tool = sys.argv[1], sys.argv[2]
    chain = canbus_util.Chain(bindir, tool, duration=canbus_util.PLANT_S)
    try:
        proto = mcdrive_can.Protocol(1)
        # Unfiltered: a host tool's filters (open_bus) leave out the HIL DAC
        # frames, which are what this test watches.
        bus = mcdrive_can.UdpLoopBus(chain.iface)
        seen = []
        r = subprocess.Popen(chain.tool_cmd("dac-test", "--hold", "0.3"), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        end = time.monotonic() + canbus_util.HANG_S
        exited = False
        tail_from = None  # the first drive tick seen once the queue was caught up after the exit

        def watch(m):
            d = proto.decode(m) if m is not None else None
            if not d or d[0] != "hil_dac":
                return None
            code, amp = int(d[1]["dac_code"]), int(d[1]["amp_on"])
            if not seen or seen[-1] != (code, amp):
                seen.append((code, amp))
            return int(d[1]["tick"])

        while True:
            if time.monotonic() > end:
                hang("dac-test did not finish (or the drive stopped ticking)", r)
            if not exited and r.poll() is not None:
                exited = True
                while True:  # what queued up while the tool ran
                    if time.monotonic() > end:
                        hang("the bus did not drain after dac-test exited", r)
                    m = bus.recv(timeout=0)
                    if m is None:
                        break
                    watch(m)
            tick = watch(bus.recv(timeout=0.05))
            if tick is None or not exited:
                continue
            if tail_from is None:
                tail_from = tick
            if ((tick - tail_from) & 0xFFFFFFFF) >= TAIL_TICKS:
                break
        out, err = r.communicate(timeout=canbus_util.HANG_S)
        bus.shutdown()
        assert r.returncode == 0, "dac-test failed (%d): %s%s" % (r.returncode, out, err)
        assert all(amp == 0 for _, amp in seen), "amplifier on during dac-test: %s" % seen
        codes = [c for c, _ in seen]
        for v in (2.5, -2.5, 5.0, -5.0, 10.0, -10.0):
            assert code_for(v) in codes, "step %+.1f V (code 0x%04x) not seen: %s" % (
                v, code_for(v), [hex(c) for c in codes])
        order = [codes.index(code_for(v)) for v in (2.5, -2.5, 5.0, -5.0, 10.0, -10.0)]
        assert order == sorted(order), "steps out of order: %s" % [hex(c) for c in codes]
        assert codes[-1] == 0x8000, "did not end at 0 V: %s" % [hex(c) for c in codes]
        assert "DAC back at 0 V" in out, out
        # Refused while enabled (wrong_state), exit status 1, one-line error.
        chain.tool("enable")
        r2 = chain.tool("dac-test", "--hold", "0", check=False)
        assert r2.returncode == 1 and "disabled" in r2.stderr, (r2.returncode, r2.stderr)
        chain.tool("disable")
        # Bad input: exit 2 with a clear message.
        r3 = chain.tool("dac-test", "--volts", "12", check=False)
        assert r3.returncode == 2 and "--volts (V) must be in [-10, 10]" in r3.stderr, (r3.returncode, r3.stderr)
        # status --boot decodes an MCU boot frame (the virtual drive sends
        # none: this test plays the MCU's part on the bus).
        bus = mcdrive_can.open_bus(chain.iface, 1)
        st = subprocess.Popen(chain.tool_cmd("status", "--boot"), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
        boot = proto.encode("boot", fw_major=0, fw_minor=1, fw_patch=0, reset_cause=5, clk_src=1,
                            dac_ok=1, init_fail=0, param_src=2, dac_ctrl=0x268)
        # Sent until the tool exits (it waits for one after its heartbeat).
        end = time.monotonic() + canbus_util.HANG_S
        while st.poll() is None:
            if time.monotonic() > end:
                hang("status --boot did not finish", st)
            bus.send(boot)
            time.sleep(0.2)
        out, err = st.communicate(timeout=canbus_util.HANG_S)
        bus.shutdown()
        assert st.returncode == 0, (st.returncode, out, err)
        want = ("boot: firmware 0.1.0, reset iwdg, clock hsi_pll_no_hse, init none, DAC ok (0x268), "
                "parameters corrupt_defaults")
        assert want in out, out
        print("dac-test: %d distinct DAC codes seen, all with the amplifier off" % len(codes))
    finally:
        chain.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
