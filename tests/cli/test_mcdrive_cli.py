#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""tools/mcdrive as a person uses it: the README's commands one process at a
time with seconds between them, a streaming host that dies, the interactive
shell typed into a pty, and every bad input answered by one line naming the
limit with a non-zero exit (never a traceback).

Run by CTest (labels cli, can) with MC_BIN set to the directory of host_sim
and virtual_drive. Drive-side timing is in drive ticks (the plant paces
them; Chain.wait_ticks counts them); host-side waits are only hang guards
for something to happen, generous (HANG_S) because a loaded machine slows
every process, and the tools get a 30 s reply timeout for the same reason
(canbus_util.TOOL_REPLY_S; the user's 1 s default is tested on its own).
"""
import os
import pty
import re
import select
import signal
import subprocess
import sys
import termios
import time

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "hil"))
from canbus_util import HANG_S, PLANT_S, Chain, free_udp_base, load_tool  # noqa: E402

BIN = os.environ.get("MC_BIN", os.path.join(ROOT, "build", "host", "bin"))
TOOL = os.path.join(ROOT, "tools", "mcdrive")
PY = "/usr/bin/python3"


@pytest.fixture
def chain():
    made = []

    def make(**kw):
        c = Chain(BIN, TOOL, duration=kw.pop("duration", PLANT_S), **kw)
        made.append(c)
        return c

    yield make
    for c in made:
        c.close()


def run(args, env=None, timeout=HANG_S):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([PY, TOOL] + [str(a) for a in args], capture_output=True, text=True,
                          timeout=timeout, env=e)


def expect(r, rc, text):
    assert "Traceback" not in r.stderr + r.stdout, r.stderr
    assert r.returncode == rc, (r.returncode, r.stdout, r.stderr)
    assert text in r.stdout + r.stderr, (text, r.stdout, r.stderr)
    if rc != 0:
        err = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(err) == 1, r.stderr  # one line


def wait_status(c, text, limit_s=HANG_S):
    """Poll status until text shows. What is judged is the drive's state; the
    bound only stops a hung run (generous: the drive's ticks come from the
    HIL plant, which a loaded machine slows down)."""
    end = time.monotonic() + limit_s
    out = ""
    while time.monotonic() < end:
        out = c.tool("status", check=False).stdout
        if text in out:
            return out
        time.sleep(0.2)
    raise AssertionError("status never showed %r; last: %s" % (text, out))


def accepted(c):
    """The drive's count of accepted commands (heartbeat rx_ok, via status)."""
    out = c.tool("status").stdout
    return int(out.split("accepted commands ")[1].split()[0])


def wait_streaming(c, limit_s=HANG_S):
    """Until the drive has taken 3 more frames than before: a host is
    streaming heartbeats, so the command timeout is armed (judged by the
    drive's own counter, never by how long a loaded machine took to start
    the streaming process). status itself sends nothing the drive accepts."""
    base = accepted(c)
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        if accepted(c) >= base + 3:
            return
        time.sleep(0.2)
    raise AssertionError("the drive never saw the host stream heartbeats")


def test_readme_commands_one_at_a_time(chain, tmp_path):
    c = chain()
    expect(c.tool("status", check=False), 0, "node 1: disabled, faults: none")
    expect(c.tool("enable", check=False), 0, "enable: ok")
    c.wait_ticks(2000)  # a person reads the answer (4 x cmd_timeout): no timer to fight
    expect(c.tool("status", check=False), 0, "node 1: enabled, faults: none")
    expect(c.tool("move", "1.0", "--duration", "1.0", "--wait", check=False), 0,
           "move to 1 rad in 1.000 s: accepted")
    c.wait_ticks(2000)
    csv_path = str(tmp_path / "run.csv")
    r = c.tool("log", "--csv", csv_path, "--seconds", "3", check=False)
    expect(r, 0, "samples written to")
    n = int(r.stdout.split("log: ")[1].split()[0])
    assert n >= 100  # telemetry was off (tel_rate 0): the log switched it on itself
    last = open(csv_path).read().splitlines()[-1].split(",")
    assert abs(float(last[2]) - 1.0) < 1e-6 and abs(float(last[3]) - 1.0) < 2e-3
    expect(c.tool("get", "tel_rate", check=False), 0, "tel_rate = 0")  # put back
    expect(c.tool("plot", csv_path, check=False), 0, "plot: ")
    assert open(str(tmp_path / "run.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    # move --log captures the move itself, on the drive's time base.
    mv = str(tmp_path / "mv.csv")
    expect(c.tool("move", "0", "--duration", "0.5", "--log", mv, check=False), 0,
           "samples written to " + mv)
    rows = [ln.split(",") for ln in open(mv).read().splitlines()[1:]]
    assert float(rows[0][2]) > 0.99 and abs(float(rows[-1][2])) < 1e-6
    assert float(rows[-1][1]) >= 1.0 - 1e-9  # duration + settle of drive time
    expect(c.tool("status", check=False), 0, "node 1: enabled, faults: none")
    expect(c.tool("disable", check=False), 0, "disable: ok")


def test_streaming_host_that_dies_stops_the_motor(chain):
    c = chain()
    c.tool("enable")
    ka = subprocess.Popen(c.tool_cmd("keepalive", "60"), stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL)
    try:
        wait_streaming(c)  # heartbeats flow: the timeout is armed
        expect(c.tool("status", check=False), 0, "node 1: enabled, faults: none")
        ka.send_signal(signal.SIGKILL)
        ka.wait(timeout=HANG_S)
        wait_status(c, "faults: command_timeout")
    finally:
        if ka.poll() is None:
            ka.kill()
            ka.wait(timeout=5)
    # Cleared and enabled again by hand, the drive is not armed any more.
    c.tool("clear")
    c.tool("enable")
    c.wait_ticks(1500)  # three command timeouts of drive time
    expect(c.tool("status", check=False), 0, "node 1: enabled, faults: none")


def shell_on_pty(c, tmp_path, hist="h"):
    """`mcdrive shell` for chain c on a pseudo-terminal, its history in tmp_path."""
    env = dict(os.environ, MCDRIVE_HISTORY=str(tmp_path / hist), TERM="dumb")
    return Pty([PY, TOOL] + c.tool_opts() + ["shell"], env)


class Pty:
    """A program on a pseudo-terminal; type() and expect() as a person would."""

    def __init__(self, argv, env):
        self.pid, self.fd = pty.fork()
        if self.pid == 0:  # child
            os.execve(argv[0], argv, env)
        self.buf = b""

    def type(self, text):
        os.write(self.fd, text.encode())

    def expect(self, text, limit_s=HANG_S):
        end = time.monotonic() + limit_s
        while text.encode() not in self.buf:
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError("shell never printed %r; got:\n%s"
                                     % (text, self.buf.decode(errors="replace")))
            r, _, _ = select.select([self.fd], [], [], left)
            if r:
                try:
                    chunk = os.read(self.fd, 4096)
                except OSError:
                    chunk = b""
                if not chunk:
                    raise AssertionError("shell ended; got:\n%s" % self.buf.decode(errors="replace"))
                self.buf += chunk
        i = self.buf.index(text.encode()) + len(text)
        seen, self.buf = self.buf[:i], self.buf[i:]
        return seen.decode(errors="replace")

    def close(self):
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        try:
            os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass
        os.close(self.fd)

    def wait(self, limit_s=HANG_S):
        end = time.monotonic() + limit_s
        while time.monotonic() < end:
            pid, st = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                self.pid = -1
                return os.waitstatus_to_exitcode(st)
            try:
                r, _, _ = select.select([self.fd], [], [], 0.1)
                if r:
                    self.buf += os.read(self.fd, 4096)
            except OSError:
                pass
        raise AssertionError("shell did not exit")


def test_shell_typed_on_a_terminal(chain, tmp_path):
    c = chain()
    hist = str(tmp_path / "history")
    sh = shell_on_pty(c, tmp_path, "history")
    try:
        banner = sh.expect("mcdrive[1]> ")
        # The keepalive is a real-time duty of this host (a heartbeat every
        # 50 ms of wall time against the drive's timeout in its ticks). With
        # real-time priority for its thread (tools/mcdrive Keepalive: the
        # shell's own autogroup got no CPU for 3-5 s beside two busy loops
        # without it) the drive's default 500 ms holds on a loaded machine;
        # without (the banner says so) the session gets 3 s, 60 periods of
        # slack. The wait below spans 9,000 ticks either way (18 or 3
        # timeouts), so the keepalive is what holds the drive.
        cmd_timeout = 3000 if "without real-time priority" in banner else 500
        sh.type("set cmd_timeout %d\r" % cmd_timeout)
        assert "cmd_timeout = %d" % cmd_timeout in sh.expect("mcdrive[1]> ")
        sh.type("enable\r")
        sh.expect("enable: ok")
        sh.expect("mcdrive[1]> ")
        c.wait_ticks(9000)  # >= 3 x cmd_timeout of drive time: the keepalive holds it
        sh.type("sta\t\r")  # Tab completes the command
        out = sh.expect("mcdrive[1]> ")
        assert "node 1: enabled, faults: none" in out, out
        sh.type("get lam\t\r")  # and the parameter name
        assert "lambda = " in sh.expect("mcdrive[1]> ")
        sh.type("\x1b[A\x1b[A\r")  # history: up twice is status again
        out = sh.expect("mcdrive[1]> ")
        assert "node 1: enabled" in out, out
        sh.type("move 0.2 --duration 0.5 --wait\r")
        assert "accepted" in sh.expect("mcdrive[1]> ")
        sh.type("set lambda 1e40\r")  # errors print and the shell goes on
        assert "error: set lambda: 1e+40 is out of range: lambda is 10 .. 500" in \
            sh.expect("mcdrive[1]> ")
        sh.type("fly\r")
        assert "unknown command 'fly'" in sh.expect("mcdrive[1]> ")
        sh.type("move --duration\r")
        assert "error:" in sh.expect("mcdrive[1]> ")
        sh.type("\x04")  # Ctrl-D
        sh.expect("drive disabled on exit")
        assert sh.wait() == 0
    finally:
        if sh.pid > 0:
            sh.close()
    assert "Traceback" not in sh.buf.decode(errors="replace")
    expect(c.tool("status", check=False), 0, "node 1: disabled, faults: none")
    h = open(hist).read()
    assert "enable" in h and "status" in h


def proc_state(pid):
    with open("/proc/%d/stat" % pid) as f:
        return f.read().rsplit(")", 1)[1].split()[0]


def children(pid):
    """The pids whose parent is pid (from /proc/*/stat: /proc/PID/task/*/children
    is not in every kernel)."""
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                with open("/proc/%s/stat" % name) as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        out.append(int(name))
            except (OSError, IndexError, ValueError):
                pass
    return out


def test_shell_ctrl_z(chain, tmp_path):
    """Ctrl-Z suspends only a shell whose drive is disabled (or in fault):
    suspended, it sends no heartbeats, and an enabled drive would stop on
    its command timeout with nobody told why. Resumed as bash's `fg` does
    it (the terminal in bash's cooked modes, SIGCONT to the process group),
    the line editor's modes are back, the text typed echoes once, and the
    stop is not reported as a late heartbeat."""
    c = chain()
    sh = shell_on_pty(c, tmp_path)
    try:
        sh.expect("mcdrive[1]> ")
        sh.type("set cmd_timeout 3000\r")
        sh.expect("mcdrive[1]> ")
        sh.type("enable\r")
        sh.expect("enable: ok")
        sh.expect("mcdrive[1]> ")
        sh.type("\x1a")  # Ctrl-Z: the terminal sends SIGTSTP to the process group
        sh.expect("not suspended: the drive is enabled")
        sh.expect("mcdrive[1]> ")
        assert proc_state(sh.pid) != "T"
        c.wait_ticks(9000)  # 3 command timeouts: the keepalive was not stopped either
        sh.type("status\r")
        assert "node 1: enabled, faults: none" in sh.expect("mcdrive[1]> ")
        sh.type("disable\r")
        sh.expect("mcdrive[1]> ")
        # A pty master's termios calls act on the slave (Linux): the modes
        # readline set at the prompt, no ICANON and no ECHO (it echoes).
        raw = termios.tcgetattr(sh.fd)
        lmodes = termios.ICANON | termios.ECHO
        assert raw[3] & lmodes == 0, raw
        kids = children(sh.pid)
        assert len(kids) == 1, kids  # the keepalive process
        sh.type("\x1a")
        sh.expect("shell: suspended ('fg' resumes; the drive stays disabled)")
        end = time.monotonic() + HANG_S
        while proc_state(sh.pid) != "T":
            assert time.monotonic() < end, "the shell did not stop"
            time.sleep(0.05)
        assert proc_state(kids[0]) == "T"  # stopped before the shell stopped itself
        cooked = list(raw)  # bash, at a job's stop, puts its own modes back
        cooked[0] = cooked[0] | termios.ICRNL  # Enter ends a line there
        cooked[3] |= lmodes
        termios.tcsetattr(sh.fd, termios.TCSANOW, cooked)
        time.sleep(0.6)  # > KA_WARN_S stopped: a late-heartbeat report would show
        os.killpg(os.getpgid(sh.pid), signal.SIGCONT)  # as 'fg' does: the whole group
        sh.expect("shell: resumed")
        sh.expect("mcdrive[1]> ")  # the prompt again
        assert termios.tcgetattr(sh.fd)[3] & lmodes == 0  # readline's modes back
        assert proc_state(kids[0]) != "T"
        sh.type("status\r")
        out = sh.expect("mcdrive[1]> ")
        assert "node 1: disabled, faults: none" in out, out
        assert out.count("status") == 1, out  # echoed once (readline), not by the terminal too
        assert "keepalive" not in out, out  # the stop was no late heartbeat
        sh.type("status\r")  # the report of the first heartbeat after it is read by now
        out = sh.expect("mcdrive[1]> ")
        assert "node 1: disabled" in out and "keepalive" not in out, out
        sh.type("\x04")
        assert sh.wait() == 0
    finally:
        if sh.pid > 0:
            sh.close()
    assert "Traceback" not in sh.buf.decode(errors="replace")


def test_shell_suspends_only_a_disabled_or_faulted_drive():
    """The Ctrl-Z decision lists what allows a suspension, not what blocks
    it: "ready", a state with no name and a state that cannot be read keep
    the shell (and its heartbeats) running."""
    m = load_tool(TOOL)

    class Drive:
        def __init__(self, st):
            self.st = st

        def state(self):
            if isinstance(self.st, Exception):
                raise self.st
            return self.st, {}

    assert m.shell_may_suspend(Drive("disabled")) == (True, "disabled")
    assert m.shell_may_suspend(Drive("fault")) == (True, "fault")
    for st in ("enabled", "ramping", "ready", "9"):
        ok, why = m.shell_may_suspend(Drive(st))
        assert not ok and ("the drive is %s" % st) in why, why
    for e in (m.DriveError("no heartbeat from node 1: waited 1.0 s"), m.BusError("gone")):
        ok, why = m.shell_may_suspend(Drive(e))
        assert not ok and "could not be read (%s)" % e in why, why


def test_shell_killed_stops_the_motor(chain, tmp_path):
    c = chain()
    sh = shell_on_pty(c, tmp_path)
    try:
        sh.expect("mcdrive[1]> ")
        sh.type("enable\r")
        sh.expect("enable: ok")
        wait_streaming(c)  # the shell's background keepalive has armed the timeout
        os.kill(sh.pid, signal.SIGKILL)
        os.waitpid(sh.pid, 0)
        sh.pid = -1
    finally:
        if sh.pid > 0:
            sh.close()
    wait_status(c, "faults: command_timeout")


BAD = [
    (["set", "lambda", "1e40"], 2, "set lambda: 1e+40 is out of range: lambda is 10 .. 500"),
    (["set", "lambda", "nan"], 2, "VALUE must be finite, not 'nan'"),
    (["set", "tel_rate", "2.5"], 2, "tel_rate takes whole numbers"),
    (["set", "j_a", "-1"], 2, "j_a is 3e-06 .. 0.0015"),
    (["set", "bogus", "1"], 2, "unknown parameter 'bogus'"),
    (["get", "bogus"], 2, "unknown parameter 'bogus'"),
    (["log", "--csv", "/nonexistent/x.csv"], 2, "cannot write CSV '/nonexistent/x.csv'"),
    (["log", "--csv", "/tmp/x.csv", "--rate", "5000"], 2, "--rate (Hz) must be in [1, 1000]"),
    (["log", "--csv", "/tmp/x.csv", "--seconds", "inf"], 2, "--seconds must be finite"),
    (["move", "nan", "--duration", "1"], 2, "TARGET (rad) must be finite"),
    (["move", "1e9", "--duration", "1"], 2, "TARGET (rad) must be in [-2147, 2147]"),
    (["move", "1", "--duration", "0"], 2, "--duration (s) must be in [0.001, 65.535]"),
    (["move", "1", "--duration", "1", "--log", "/nonexistent/m.csv"], 2,
     "cannot write CSV '/nonexistent/m.csv'"),
    (["keepalive", "-1"], 2, "SECONDS must be in (0, 86400]"),
    (["identify", "--amplitude", "10"], 2, "--amplitude (rad) must be in [0.05, 3]"),
    (["identify", "--amplitude", "3", "--move-s", "0.2"], 2, "peak speed 28.1 rad/s > 10"),
    (["identify", "--log", "/nonexistent/i.csv"], 2, "cannot write CSV '/nonexistent/i.csv'"),
    (["identify"], 1, "the drive is disabled; it must be enabled and idle"),
    (["--node", "16", "status"], 2, "--node must be a node id 1..15, not 16"),
    (["--timeout", "-1", "status"], 2, "--timeout (s) must be in (0, 60], not -1"),
    (["fly"], 2, "invalid choice: 'fly'"),
]


def test_bad_input_one_line_and_exit_status(chain, tmp_path):
    c = chain()
    for args, rc, text in BAD:
        expect(c.tool(*args, check=False), rc, text)
    garbage = tmp_path / "g.csv"
    garbage.write_text("a,b\n1,2\n")
    notcsv = tmp_path / "bin.csv"
    notcsv.write_bytes(b"\xff\xfe\x00\x01" * 100)
    badnum = tmp_path / "n.csv"
    badnum.write_text("seq,t_s,theta_ref_rad,theta_rad,omega_rad_s,u_v,s_rad_s,overruns\n"
                      "1,0.0,x,0,0,0,0,0\n")
    for args, rc, text in [
            (["plot", "/nonexistent.csv"], 2, "cannot read '/nonexistent.csv'"),
            (["plot", str(garbage)], 2, "is not an mcdrive log: no column seq"),
            (["plot", str(notcsv)], 2, "is not"),
            (["plot", str(badnum)], 2, "line 2: theta_ref_rad is not a number"),
            (["plot", str(badnum), "-o", "/nonexistent/p.png"], 2, "not a number"),
    ]:
        expect(run(args), rc, text)
    expect(run(["--can", c.iface, "status"], env={"MCDRIVE_NODE": "abc"}), 2,
           "MCDRIVE_NODE must be a node id 1..15, not 'abc'")
    expect(run(["--can", "udp:99", "status"]), 2, "--can udp:PORT needs a port 1024..65527")
    expect(run(["--can", "x" * 20, "status"]), 2, "--can takes a SocketCAN name")
    # The drive's own refusals name the error and exit 1.
    expect(c.tool("move", "0.5", "--duration", "1", check=False), 1, "wrong_state (move)")


def test_set_node_id_follows_the_new_id(chain):
    c = chain()
    expect(c.tool("set", "node_id", "2", check=False), 0,
           "node_id = 2: the drive now answers as node 2")
    opts = c.tool_opts()
    r = run(opts + ["--node", "2", "status"])
    expect(r, 0, "node 2: disabled, faults: none")
    expect(run(opts + ["--node", "2", "set", "node_id", "1"]), 0,
           "the drive now answers as node 1")
    expect(c.tool("status", check=False), 0, "node 1: disabled")


def test_no_drive_on_the_bus():
    iface = "udp:%d" % free_udp_base()
    expect(run(["--can", iface, "--timeout", "0.3", "status"]), 1,
           "no heartbeat from node 1: waited ")
    r = run(["--can", iface, "--timeout", "0.3", "enable"])
    expect(r, 1, "no reply to enable from node 1: waited ")
    # The message gives the time waited, not the timeout: a silent bus is
    # given REPLY_SILENT (3) timeouts before the state is read (0.3 s more).
    waited = float(re.search(r"waited ([0-9.]+) s \(reply timeout 0\.3 s", r.stderr).group(1))
    assert waited >= 1.1, r.stderr
