# SPDX-License-Identifier: MIT
"""tools/mcdrive against the virtual drive (firmware on the HIL-over-CAN
port) with the plant running, on a private loopback CAN bus."""
import os
import subprocess
import sys
import zlib

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "hil"))
from canbus_util import PLANT_S, Chain  # noqa: E402

BIN = os.environ.get("MC_BIN", os.path.join(ROOT, "build", "host", "bin"))
TOOL = os.path.join(ROOT, "tools", "mcdrive")
J = 6.87e-5


@pytest.fixture
def chain(tmp_path):
    chains = []

    def make(**kw):
        c = Chain(BIN, TOOL, duration=kw.pop("duration", PLANT_S), **kw)
        chains.append(c)
        return c

    yield make
    for c in chains:
        c.close()


def test_status_enable_disable(chain):
    c = chain()
    r = c.tool("status")
    assert "node 1: disabled, faults: none, parameters: empty_defaults" in r.stdout
    c.tool("set", "cmd_timeout", 20000)
    assert "enable: ok" in c.tool("enable").stdout
    assert "node 1: enabled" in c.tool("status").stdout
    assert "disable: ok" in c.tool("disable").stdout
    assert "node 1: disabled" in c.tool("status").stdout


def test_drive_errors_printed_by_name(chain):
    c = chain()
    r = c.tool("move", "0.5", "--duration", "1", check=False)
    assert r.returncode == 1 and "error: wrong_state (move)" in r.stderr
    # Ranges the drive applies (its own table) are checked before sending.
    r = c.tool("set", "rho", "50", check=False)
    assert r.returncode == 2 and "rho is 0.9 .. 10" in r.stderr
    r = c.tool("set", "node_id", "2.5", check=False)
    assert r.returncode == 2 and "node_id takes whole numbers" in r.stderr
    c.tool("set", "cmd_timeout", 20000)
    c.tool("enable")
    r = c.tool("set", "vel_tau", "0.005", check=False)
    assert r.returncode == 1 and "error: not_live_tunable (param_set, param vel_tau)" in r.stderr
    r = c.tool("save", check=False)
    assert r.returncode == 1 and "error: wrong_state (save)" in r.stderr
    r = c.tool("move", "1000", "--duration", "1", check=False)
    assert r.returncode == 1 and "error: out_of_range (move)" in r.stderr
    # Live-tunable gains do change while enabled.
    # In range but not with gamma 0.02 (boundary-layer slope rho/gamma <= 130).
    r = c.tool("set", "rho", "3", check=False)
    assert r.returncode == 1 and "but not with the drive's other parameters" in r.stderr, r.stderr
    assert "rho = 2.4" in c.tool("set", "rho", "2.4").stdout
    assert "rho = 2.4" in c.tool("get", "rho").stdout
    # Rejections are counted in the heartbeat.
    assert "rejected frames 5, last error out_of_range" in c.tool("status").stdout
    # Values the frame cannot carry are caught by the tool itself...
    r = c.tool("move", "1e9", "--duration", "1", check=False)
    assert r.returncode == 2 and "TARGET (rad) must be in [-2147, 2147]" in r.stderr
    # ...and so are unknown parameter names.
    r = c.tool("get", "no_such_param", check=False)
    assert r.returncode == 2 and "unknown parameter" in r.stderr


def test_parameters_persist_and_fall_back(chain, tmp_path):
    store = str(tmp_path / "params.bin")
    c = chain(store=store)
    assert "lambda = 40" in c.tool("set", "lambda", "40").stdout
    assert "j_a = 0.0001374" in c.tool("set", "j_a", "%.9g" % (2 * J)).stdout
    assert "save: parameters stored" in c.tool("save").stdout
    c.close()
    assert os.path.getsize(store) == 60  # version 2: 12 parameters (v, xi added)

    c = chain(store=store)
    assert "parameters: stored" in c.tool("status").stdout
    assert "lambda = 40" in c.tool("get", "lambda").stdout
    c.close()

    raw = bytearray(open(store, "rb").read())
    raw[12] ^= 0x01  # a bit of a value: CRC no longer matches
    open(store, "wb").write(raw)
    c = chain(store=store)
    st = c.tool("status").stdout
    assert "parameters: corrupt_defaults" in st
    # A corrupt record latches a fault the host must clear (docs/safety.md).
    assert "node 1: fault, faults: param_record_corrupt" in st
    assert "lambda = 30" in c.tool("get", "lambda").stdout
    c.tool("clear")
    assert "node 1: disabled, faults: none" in c.tool("status").stdout
    c.close()

    raw[12] ^= 0x01
    raw[4] = 0  # record version 0, intact: its CRC-32 (zlib's) made anew,
    # since the drive checks the CRC before the version (a torn record reads
    # as corrupt, never as another version; firmware/can/mc_params.c)
    raw[-4:] = zlib.crc32(bytes(raw[:-4])).to_bytes(4, "little")
    open(store, "wb").write(raw)
    c = chain(store=store)
    assert "parameters: old_version_defaults" in c.tool("status").stdout


def test_command_timeout_faults_the_drive(chain):
    c = chain()
    c.tool("set", "cmd_timeout", 300)
    c.tool("enable")
    c.tool("keepalive", "0.3")  # a streaming host that stops
    c.wait_ticks(1000)  # > cmd_timeout (300 ticks) of drive time, however slow the host
    r = c.tool("status")
    assert "node 1: fault, faults: command_timeout" in r.stdout
    r = c.tool("enable", check=False)
    assert r.returncode == 1 and "wrong_state (enable)" in r.stderr
    c.tool("clear")
    assert "node 1: disabled, faults: none" in c.tool("status").stdout


def test_keepalive_arms_the_timeout_and_typed_commands_do_not(chain):
    c = chain()
    c.tool("set", "cmd_timeout", 300)
    c.tool("enable")
    c.tool("move", "0.3", "--duration", "0.5", "--wait", "--settle", "1.0")
    assert "node 1: enabled, faults: none" in c.tool("status").stdout
    # keepalive streams: when it ends, the armed timeout fires (drive ticks).
    c.tool("keepalive", "0.5")
    c.wait_ticks(1000)  # > cmd_timeout of drive time after the stream ended
    assert "faults: command_timeout" in c.tool("status").stdout


def test_log_csv_and_plot(chain, tmp_path):
    c = chain()
    c.tool("set", "cmd_timeout", 20000)
    c.tool("enable")
    c.tool("move", "0.5", "--duration", "0.5")
    csv_path = str(tmp_path / "run.csv")
    r = c.tool("log", "--csv", csv_path, "--seconds", "1.5", "--rate", "1000", "--progress")
    assert r.stderr.count(" samples") >= 3  # the live count (\r-updated line)
    n = int(r.stdout.split("log: ")[1].split()[0])
    assert n >= 700  # 1 kHz for 1.5 s, minus start-up and a loaded machine
    lines = open(csv_path).read().splitlines()
    assert lines[0] == "seq,t_s,theta_ref_rad,theta_rad,omega_rad_s,u_v,s_rad_s,overruns"
    assert len(lines) == n + 1
    last = lines[-1].split(",")
    assert abs(float(last[2]) - 0.5) < 1e-6  # the move has ended at the target
    assert abs(float(last[3]) - 0.5) < 1e-3
    png = str(tmp_path / "run.png")
    r = c.tool("plot", csv_path, "-o", png)
    assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_socketcan_interface_error_is_reported(chain):
    c = chain()
    c.iface = "mc_no_such_can9"
    r = c.tool("status", check=False)
    assert r.returncode == 3 and "cannot open CAN interface 'mc_no_such_can9'" in r.stderr
