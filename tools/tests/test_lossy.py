# SPDX-License-Identifier: MIT
"""tools/mcdrive on a bus that loses frames (a host that falls behind and
whose receive queue overflows, a real bus with errors): against the virtual
drive and the plant, through a wrapper that drops chosen frames. A lost
reply must not be fatal, a command must not take effect twice, the kernel's
drop count must reach the user, and a late keepalive must be reported.
What is judged is the drive's state, its reference in the telemetry and the
frames counted on the wire; the reply timeout is a hang guard."""
import os
import socket
import sys
import time

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "hil"))
sys.path.insert(0, os.path.join(ROOT, "tools", "pylib"))
from canbus_util import PLANT_S, Chain, load_tool  # noqa: E402
import mcdrive_can  # noqa: E402

BIN = os.environ.get("MC_BIN", os.path.join(ROOT, "build", "host", "bin"))
TOOL = os.path.join(ROOT, "tools", "mcdrive")
REPLY_S = 2.0  # the tool's reply timeout here: a lost reply costs one


mcdrive = load_tool(TOOL)


class LossyBus:
    """Wraps a host bus: drop_rx(name, sig) / drop_tx(name) say which
    decoded frames are lost; every frame sent is counted by name."""

    def __init__(self, bus, proto, drop_rx=None, drop_tx=None):
        self.bus, self.proto = bus, proto
        self.drop_rx, self.drop_tx = drop_rx, drop_tx
        self.sent, self.lost = {}, []

    @property
    def dropped(self):
        return self.bus.dropped

    def send(self, msg, timeout=None):
        d = self.proto.decode(msg)
        name = d[0] if d else "?"
        self.sent[name] = self.sent.get(name, 0) + 1
        if self.drop_tx is not None and self.drop_tx(name):
            self.lost.append(("tx", name))
            return
        self.bus.send(msg, timeout)

    def recv_raw(self, timeout):
        end = time.monotonic() + (timeout or 0.0)
        while True:
            r = self.bus.recv_raw(max(0.0, end - time.monotonic()))
            if r is None:
                return None
            d = self.proto.decode_raw(r[0], r[1])
            if d is not None and self.drop_rx is not None and self.drop_rx(*d):
                self.lost.append(("rx", d[0]))
                continue
            return r

    def drain(self):
        self.bus.drain()

    def set_filters(self, f):
        self.bus.set_filters(f)

    def shutdown(self):
        self.bus.shutdown()


@pytest.fixture
def drive():
    made = []

    def make(**kw):
        c = Chain(BIN, TOOL, duration=PLANT_S)
        d = mcdrive.Drive(c.iface, 1, REPLY_S)
        d.bus = LossyBus(d.bus, d.proto, **kw)
        made.append((c, d))
        return c, d

    yield make
    for c, d in made:
        d.close()
        c.close()


def first_only(pred):
    """A drop rule that loses the first frame pred matches, no other."""
    state = {"done": False}

    def rule(*a):
        if not state["done"] and pred(*a):
            state["done"] = True
            return True
        return False
    return rule


def test_lost_ack_of_enable_is_not_fatal_and_not_sent_twice(drive, capsys):
    ack_of = mcdrive_can.Protocol(1).by_name["enable"].code
    c, d = drive(drop_rx=first_only(lambda n, s: n == "ack" and int(s["msg"]) == ack_of))
    d.set("cmd_timeout", 20000.0)
    d.command("enable")  # before the fix: DriveError "no reply to enable"
    assert d.bus.lost == [("rx", "ack")]
    assert d.bus.sent["enable"] == 1  # the state showed it took effect: not sent again
    assert d.state()[0] == "enabled"
    assert "the command took effect (reply lost)" in capsys.readouterr().err


def test_lost_enable_frame_is_sent_again(drive):
    c, d = drive(drop_tx=first_only(lambda n: n == "enable"))
    d.set("cmd_timeout", 20000.0)
    d.command("enable")
    assert d.bus.lost == [("tx", "enable")] and d.bus.sent["enable"] == 2
    assert d.state()[0] == "enabled"


def test_lost_param_value_is_read_again(drive):
    c, d = drive(drop_rx=first_only(lambda n, s: n == "param_value"))
    assert d.set("tel_rate", 250.0) == 250.0
    assert d.bus.sent["param_set"] == 2 and d.bus.lost == [("rx", "param_value")]
    assert d.get("tel_rate") == 250.0


def test_identify_move_without_ack_is_taken_from_the_telemetry(drive):
    """Every ack of a move lost: identify's moves are still taken, once
    each (the telemetry shows the reference leave), and reach the target."""
    c, d = drive(drop_rx=lambda n, s: n == "ack" and int(s["msg"]) == d.proto.by_name[
        "move"].code)
    d.set("cmd_timeout", 20000.0)
    d.command("enable")
    d.set("tel_rate", 1000.0)
    cap = mcdrive.Capture(frames=mcdrive.ID_FRAMES)
    mcdrive.set_tel_filters(d, mcdrive.ID_FRAMES)
    probe = mcdrive.Capture(frames=mcdrive.ID_FRAMES)
    mcdrive.run_capture(d, probe, until=lambda r: len(probe.rows) >= 20)
    prev = probe.rows[-1][2]
    for target in (prev + 0.2, prev):
        mcdrive.move_tracked(d, cap, prev, target, 0.2)
        assert mcdrive.run_capture(d, cap, until=lambda r: abs(r[2] - target) < 1e-6)
        prev = target
    assert d.bus.sent["move"] == 2  # one per move: none started twice
    assert sum(1 for k, n in d.bus.lost if n == "ack") == 2
    assert d.lost_replies == 0
    # The capture kept the frames read while the ack was waited for: no gap
    # at the start of the move.
    seqs = [r[1] for r in cap.rows]
    assert max(b - a for a, b in zip(seqs, seqs[1:])) < 0.0015


def test_identify_move_lost_on_the_way_is_sent_again(drive):
    c, d = drive(drop_tx=first_only(lambda n: n == "move"))
    d.set("cmd_timeout", 20000.0)
    d.command("enable")
    d.set("tel_rate", 1000.0)
    cap = mcdrive.Capture()
    probe = mcdrive.Capture()
    mcdrive.run_capture(d, probe, until=lambda r: len(probe.rows) >= 20)
    p0 = probe.rows[-1][2]
    mcdrive.move_tracked(d, cap, p0, p0 + 0.1, 0.2)
    assert mcdrive.run_capture(d, cap, until=lambda r: abs(r[2] - (p0 + 0.1)) < 1e-6)
    assert d.bus.sent["move"] == 2 and d.lost_replies == 1


def test_receive_queue_drops_are_counted(drive):
    """A host that stops reading while the drive streams: the kernel's
    count of frames its queue dropped (SO_RXQ_OVFL) reaches the tool."""
    c, d = drive()
    d.set("tel_rate", 1000.0)
    raw = d.bus.bus
    raw.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # a few frames
    d.flush()
    assert d.dropped() == 0
    c.wait_ticks(300)  # 900 telemetry frames while nobody reads
    for _ in range(50):
        d._recv(0.1)
    assert d.dropped() > 100, d.dropped()
    assert "receive queue dropped %d frames" % d.dropped() in mcdrive.loss_report(d, "log")
    d.set("tel_rate", 0.0)


def test_keepalive_reports_a_late_heartbeat():
    """The keepalive process reports an interval between two heartbeats
    longer than KA_WARN_S (here its send stalls 0.6 s once), once."""
    class SlowOnce:
        n = 0

        def send(self, name):  # runs in the keepalive process
            self.n += 1
            if self.n == 3:
                time.sleep(0.6)  # this host did not run the keepalive for 0.6 s

    ka = mcdrive.Keepalive(SlowOnce())
    ka.start()
    try:
        assert ka.realtime is not None  # the process said whether it runs real-time
        w = None
        end = time.monotonic() + 60  # hang guard
        while w is None and time.monotonic() < end:
            time.sleep(0.1)
            w = ka.gap_warning()
        assert w is not None and "between two host heartbeats" in w, w
        g = float(w.split("keepalive: ")[1].split()[0])
        # At least the stall; no upper bound: a loaded host stretches it.
        assert g >= 0.6, w
        # Reported once: the same gap does not come back (a later gap on a
        # loaded host may, but it is a different one, not >= the stall).
        w2 = ka.gap_warning()
        assert w2 is None or float(w2.split("keepalive: ")[1].split()[0]) != g, w2
        assert ka.error is None
    finally:
        ka.close()


class Counted:
    """A drive stand-in for the keepalive process: every send appends a
    byte to a file (the process's heartbeats, counted from outside it);
    fail=text makes every send raise DriveError(text)."""

    def __init__(self, tmp_path, fail=None):
        self.path = str(tmp_path / "sends")
        self.fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
        self.fail = fail

    def send(self, name):
        os.write(self.fd, b"x")
        if self.fail:
            raise mcdrive.DriveError(self.fail)

    def count(self):
        return os.path.getsize(self.path)

    def wait(self, n, guard_s=60):
        end = time.monotonic() + guard_s  # hang guard
        while self.count() < n and time.monotonic() < end:
            time.sleep(0.05)
        return self.count()


def test_keepalive_survives_ctrl_c(tmp_path):
    """Ctrl-C at the shell goes to the whole process group: the keepalive
    process ignores it and keeps sending (before the fix it ended with a
    KeyboardInterrupt and the drive faulted command_timeout)."""
    import signal
    d = Counted(tmp_path)
    ka = mcdrive.Keepalive(d)
    ka.start()
    try:
        n = d.wait(3)
        pid = ka.pid
        os.kill(pid, signal.SIGINT)
        assert d.wait(n + 10) >= n + 10  # ten more heartbeats after the Ctrl-C
        assert ka.alive() and ka.pid == pid and ka.restart() is None
    finally:
        ka.close()


def test_keepalive_that_ended_is_restarted_then_given_up(tmp_path):
    import signal
    d = Counted(tmp_path)
    ka = mcdrive.Keepalive(d)
    ka.start()
    try:
        for i in range(mcdrive.KA_RESTARTS):
            old = ka.pid
            os.kill(old, signal.SIGKILL)
            end = time.monotonic() + 30  # hang guard
            while ka.alive() and time.monotonic() < end:
                time.sleep(0.01)
            n = d.count()
            msg = ka.restart()
            assert "killed by signal %d" % signal.SIGKILL in msg and "started again" in msg
            assert ka.pid != old and d.wait(n + 3) >= n + 3  # heartbeats again
        os.kill(ka.pid, signal.SIGKILL)
        end = time.monotonic() + 30
        while ka.alive() and time.monotonic() < end:
            time.sleep(0.01)
        with pytest.raises(RuntimeError, match="restarted %d times" % mcdrive.KA_RESTARTS):
            ka.restart()
    finally:
        ka.close()


def test_keepalive_whose_shell_died_before_it_ran_sends_nothing(tmp_path):
    """The parent is taken before the fork: a process whose shell is gone
    by the time it runs (its parent is now the reaper, and the death
    signal asked for afterwards never comes) ends without a heartbeat."""
    d = Counted(tmp_path)
    ka = mcdrive.Keepalive(d)
    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:
        code = 0
        try:
            os.close(rfd)
            ka._child(wfd, os.getppid() + 1 if os.getppid() > 1 else 2)  # not its parent
        except BaseException:
            code = 1
        os._exit(code)
    os.close(wfd)
    _, status = os.waitpid(pid, 0)  # it ended by itself
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
    assert d.count() == 0 and os.read(rfd, 100) == b""  # no heartbeat, no report
    os.close(rfd)


def test_keepalive_does_not_block_on_a_full_report_pipe(tmp_path):
    """The shell reads the reports only between commands: at an idle prompt
    the pipe fills up (here every send fails, and the pipe holds ~20
    reports). The heartbeats go on; the reports are coalesced and every
    error is counted once the shell reads."""
    import fcntl
    d = Counted(tmp_path, fail="x" * 150)
    ka = mcdrive.Keepalive(d)
    ka.start()
    try:
        fcntl.fcntl(ka.rfd, getattr(fcntl, "F_SETPIPE_SZ", 1031), 4096)
        # ~4096 / 160 reports fit; 80 sends is four times that, unread.
        assert d.wait(80) >= 80, "the keepalive process blocked on its report pipe"
        end = time.monotonic() + 60  # hang guard
        while ka.errors < 80 and time.monotonic() < end:
            ka._read(0.1)
        assert ka.errors >= 80 and ka.errors <= d.count()
        assert ka.error is not None
    finally:
        ka.close()


def test_late_param_value_of_another_parameter_is_not_the_answer(drive):
    c, d = drive()
    d.set("tel_rate", 0.0)
    lam = d.get("lambda")
    assert d.get("tel_rate") == 0.0 and lam != 0.0
    # The late reply: lambda's param_value, queued ahead of the drive's
    # answer to the next read (of tel_rate).
    late = d.proto.encode("param_value", param=d.proto.param_id("lambda"), value=lam)
    bus = d.bus
    real_send, real_recv = bus.send, bus.recv_raw
    queued = []  # frames handed in ahead of the bus's

    def send(msg, timeout=None):
        real_send(msg, timeout)
        if msg.arbitration_id >> mcdrive_can.NODE_BITS == d.proto.by_name["param_get"].code \
                and bus.sent["param_get"] == 1:
            queued.append((late.arbitration_id, bytes(late.data), time.time()))

    def recv_raw(timeout):
        return queued.pop(0) if queued else real_recv(timeout)
    bus.send, bus.recv_raw = send, recv_raw
    bus.sent.clear()
    assert d.get("tel_rate") == 0.0  # before the fix: lambda's value
    assert bus.sent == {"param_get": 1} and not queued  # the late frame was read, once


def test_drive_not_scheduled_answers_late_in_wall_time_not_lost(drive):
    """The drive's process is not run for longer than the reply timeout
    just after a command went out (a loaded host): its reply comes late in
    wall time but in its first tick. That is not a lost reply: the command
    is not sent again and no reply is counted lost (before: re-sent after
    the wall-time deadline)."""
    import signal
    import threading
    c, d = drive()
    d.get("tel_rate")  # the drive answers
    real_send = d.bus.send

    resume = threading.Timer(1.5 * REPLY_S, os.kill, (c.drive.pid, signal.SIGCONT))

    def send(msg, timeout=None):
        real_send(msg, timeout)
        if msg.arbitration_id >> mcdrive_can.NODE_BITS == d.proto.by_name["param_get"].code \
                and not resume.is_alive() and not resume.finished.is_set():
            os.kill(c.drive.pid, signal.SIGSTOP)  # not run for 1.5 reply timeouts
            resume.start()
    d.bus.send = send
    d.bus.sent.clear()
    try:
        v = d.get("tel_rate")
    finally:
        resume.join()
        os.kill(c.drive.pid, signal.SIGCONT)
    assert v >= 0.0 and d.bus.sent == {"param_get": 1} and d.lost_replies == 0
