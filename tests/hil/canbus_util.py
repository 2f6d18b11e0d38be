# SPDX-License-Identifier: MIT
"""Helpers for tests that run the virtual drive and the HIL plant on a
private loopback bus (udp:PORT). Every process started here is stopped by
its own handle. What a test judges is the drive's answers and its ticks
(wait_ticks: the HIL DAC frame of every tick); the wall-clock limits here
are hang guards only, generous because a loaded machine slows the plant,
the drive and every python start, and each fails with a message naming
what did not happen."""
import os
import random
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools",
                                "pylib"))

SLOTS = 8
# mcdrive's reply timeout (--timeout) for the tools a test runs: a hang guard
# (the user's default, 1 s, is for a person at a real drive; a loaded machine
# can take longer to schedule the plant, the drive and the tool). A test of
# the timeout itself passes its own --timeout (given later, it wins).
TOOL_REPLY_S = float(os.environ.get("MCDRIVE_TIMEOUT", "30"))
HANG_S = 300.0  # wall-clock hang guard of a wait judged by the drive
# Plant time a chain may run (host_sim hil --duration), an upper bound only:
# the plant ticks on while each tool process starts, so a loaded machine
# spends more plant time between commands (bringup.dac_test ran its 30 s out
# beside busy loops). close() stops the plant; 4 bytes per tick are reserved.
PLANT_S = 1800.0


def load_tool(path):
    """tools/mcdrive as a module (a script with no .py suffix): for tests
    that call its functions, or its main() in this interpreter."""
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader("mcdrive_tool", path)
    spec = importlib.util.spec_from_loader("mcdrive_tool", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def free_udp_base(tries=50):
    """A base port whose 8 loopback UDP ports are all free right now."""
    # OS entropy: two tests started in the same millisecond must not pick
    # the same range (a pid/time seed can collide).
    rng = random.SystemRandom()
    for _ in range(tries):
        base = rng.randrange(40000, 60000 - SLOTS)
        socks = []
        try:
            for i in range(SLOTS):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                socks.append(s)
                s.bind(("127.0.0.1", base + i))
            return base
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    raise RuntimeError("no free UDP port range on 127.0.0.1")


class Chain:
    """virtual_drive + host_sim hil on one bus; tool() runs tools/mcdrive."""

    def __init__(self, bindir, tool, plant_args=(), duration=60.0, store=None, node=1,
                 iface=None):
        self.bindir, self.tool_path = bindir, tool
        # MC_HIL_IFACE: a SocketCAN interface (tests/socketcan runs these on vcan0).
        self.iface = iface or os.environ.get("MC_HIL_IFACE") or "udp:%d" % free_udp_base()
        self.node = node
        # --idle-exit and --max-s only clean up a drive whose test died
        # (close() stops it); wall time, so generous.
        drive = [os.path.join(bindir, "virtual_drive"), "--can", self.iface, "--node", str(node),
                 "--idle-exit", "60", "--max-s", str(4 * duration + 600)]
        if store:
            drive += ["--store", store]
        self.drive = subprocess.Popen(drive, stderr=subprocess.PIPE, text=True)
        time.sleep(0.2)
        plant = [os.path.join(bindir, "host_sim"), "hil", "--can", self.iface, "--node", str(node),
                 "--duration", str(duration), "--json", "--start-timeout", "120"] + list(plant_args)
        self.plant = subprocess.Popen(plant, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True)
        self.t_start = time.monotonic()
        self.plant_out = None
        self.wait_ticking()

    def wait_ticking(self, limit_s=HANG_S):
        """Until the drive answers (its heartbeat needs plant ticks): an
        emulated or loaded machine starts the two processes slowly. The
        limit is a hang guard: past it, or if either process ended, the
        test fails here, saying so."""
        end = time.monotonic() + limit_s
        r = None
        while time.monotonic() < end:
            if self.plant.poll() is not None or self.drive.poll() is not None:
                break
            r = self.tool("status", check=False)
            if r.returncode == 0:
                return
            time.sleep(0.1)
        raise AssertionError(
            "the virtual drive on %s never answered (plant %s, drive %s, after %.0f s); "
            "last mcdrive status: %s" % (
                self.iface, "exited %s" % self.plant.returncode if self.plant.poll() is not None
                else "running", "exited %s" % self.drive.returncode
                if self.drive.poll() is not None else "running",
                time.monotonic() - self.t_start, (r.stdout + r.stderr).strip() if r else "-"))

    def listen(self):
        """A bus on this chain's interface that sees the drive's HIL DAC
        frames (a host tool's filters leave them out)."""
        import mcdrive_can
        p = mcdrive_can.Protocol(self.node)
        flt = [{"can_id": p.can_id("hil_dac"), "can_mask": 0x7FF, "extended": False}]
        if self.iface.startswith("udp:"):
            return mcdrive_can.UdpLoopBus(self.iface, can_filters=flt)
        import can
        return can.Bus(interface="socketcan", channel=self.iface, can_filters=flt)

    def wait_ticks(self, n, limit_s=HANG_S):
        """Until the drive has run n more ticks (counted on the tick numbers
        of its HIL DAC frames, one per tick): "a while" in drive time, which
        a loaded machine stretches in wall time. limit_s is a hang guard."""
        import mcdrive_can
        p = mcdrive_can.Protocol(self.node)
        bus = self.listen()
        first = last = None
        end = time.monotonic() + limit_s
        try:
            while time.monotonic() < end:
                m = bus.recv(timeout=0.5)
                d = p.decode(m) if m is not None else None
                if not d or d[0] != "hil_dac":
                    continue
                last = int(d[1]["tick"])
                if first is None:
                    first = last
                ran = (last - first) & 0xFFFFFFFF
                if ran >= 0x80000000:
                    # A tick behind the first (a reordered frame or a drive
                    # restart), not 2^32 - k ticks ahead: start again there.
                    first = last
                elif ran >= n:
                    return last
        finally:
            bus.shutdown()
        raise AssertionError("the drive did not run %d ticks within %.0f s (first %s, last %s):"
                             " is the plant still running?" % (n, limit_s, first, last))

    def tool_cmd(self, *args):
        return [sys.executable, self.tool_path] + self.tool_opts() + [str(a) for a in args]

    def tool_opts(self):
        return ["--can", self.iface, "--node", str(self.node), "--timeout", "%g" % TOOL_REPLY_S]

    def tool(self, *args, check=True, timeout=HANG_S):
        if os.environ.get("MC_TOOL_INPROC") == "1":
            r = self._tool_inproc([str(a) for a in args])
        else:
            cmd = self.tool_cmd()
            r = subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True,
                               timeout=timeout)
        if check and r.returncode != 0:
            raise AssertionError("mcdrive %s failed (%d): %s%s" % (
                " ".join(map(str, args)), r.returncode, r.stdout, r.stderr))
        return r

    _mod = None

    def _tool_inproc(self, args):
        """mcdrive's main() in this interpreter (MC_TOOL_INPROC=1): under
        emulation (tests/socketcan) a python start with python-can costs
        seconds; the tool's behaviour is the same, its exit status too."""
        import contextlib
        import io
        if Chain._mod is None:
            Chain._mod = load_tool(self.tool_path)
        out, err = io.StringIO(), io.StringIO()
        argv = self.tool_opts() + args
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = Chain._mod.main(argv)
            except SystemExit as e:  # argparse: bad usage
                rc = e.code if isinstance(e.code, int) else 2
        return subprocess.CompletedProcess(argv, rc, out.getvalue(), err.getvalue())

    def wait_plant(self, timeout):
        out, err = self.plant.communicate(timeout=timeout)
        self.plant_out = (self.plant.returncode, out, err)
        return self.plant_out

    def close(self):
        if self.drive.stderr is None or self.drive.stderr.closed:
            return ""
        for p in (self.plant, self.drive):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(timeout=5)
        drive_err = self.drive.stderr.read()
        self.drive.stderr.close()
        for f in (self.plant.stdout, self.plant.stderr):
            if f is not None and not f.closed:
                f.close()
        return drive_err
