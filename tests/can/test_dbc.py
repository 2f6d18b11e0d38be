# SPDX-License-Identifier: MIT
"""firmware/can/mc_drive.dbc against the C definitions (mc_can_dump): ids,
DLCs, signal layout and scaling, value tables, and frames made by the C
encoders decoded with the DBC."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "pylib"))
import mcdrive_can  # noqa: E402

DUMP = os.environ.get("MC_CAN_DUMP", os.path.join(ROOT, "build", "host", "bin", "mc_can_dump"))


@pytest.fixture(scope="module")
def c_side():
    return json.loads(subprocess.run([DUMP], check=True, capture_output=True, text=True).stdout)


@pytest.fixture(scope="module")
def dbc():
    return {m.name: m for m in mcdrive_can.parse_dbc(os.path.join(ROOT, "firmware", "can",
                                                                 "mc_drive.dbc")).values()}


def test_same_messages(c_side, dbc):
    assert sorted(m["name"] for m in c_side["messages"]) == sorted(dbc)
    for m in c_side["messages"]:
        d = dbc[m["name"]]
        assert d.id == (m["msg"] << c_side["node_bits"]) | 1, m["name"]
        assert d.dlc == m["dlc"], m["name"]
        assert [s.name for s in d.signals] == [s["name"] for s in m["signals"]], m["name"]
        for cs, ds in zip(m["signals"], d.signals):
            where = "%s.%s" % (m["name"], cs["name"])
            assert (ds.start, ds.length, ds.signed, ds.is_float) == \
                (cs["start"], cs["length"], cs["signed"], cs["float"]), where
            assert ds.scale == pytest.approx(cs["scale"], rel=1e-7), where
            assert ds.offset == 0.0, where
            assert ds.unit == cs["unit"], where
            assert ds.start + ds.length <= 8 * d.dlc, where


def test_no_overlapping_signals(dbc):
    for m in dbc.values():
        used = set()
        for s in m.signals:
            bits = set(range(s.start, s.start + s.length))
            assert not used & bits, "%s.%s overlaps" % (m.name, s.name)
            used |= bits


def test_value_tables(c_side, dbc):
    errors = {int(k): v for k, v in c_side["errors"].items()}
    assert dbc["error"].signal("code").values == errors
    assert dbc["heartbeat"].signal("last_error").values == errors
    params = {p["id"]: p["name"] for p in c_side["params"]}
    for name in ("param_get", "param_set", "param_value"):
        assert dbc[name].signal("param").values == params
    faults = {int(k): v for k, v in c_side["faults"].items()}
    assert dbc["heartbeat"].signal("faults").values == faults
    assert len(faults) == 10  # every supervisor fault has a name in both
    states = {int(k): v for k, v in c_side["states"].items()}
    assert dbc["heartbeat"].signal("state").values == states
    msgs = {m["msg"]: m["name"] for m in c_side["messages"]}
    assert dbc["error"].signal("msg").values == msgs


# The values mc_can_dump.c encodes, in DBC physical units.
EXPECTED = {
    "move": {"target": -1.5, "duration": 2.5},
    "setpoint": {"theta_ref": 0.123456},
    "param_set": {"param": 2, "value": 2.5},
    "error": {"code": 6, "msg": 8, "param": 0, "count": 17},
    "heartbeat": {"state": 3, "faults": 0x0241, "param_src": 2, "last_error": 6, "rx_errors": 300,
                  "rx_ok": 65535},
    "boot": {"fw_major": 0, "fw_minor": 1, "fw_patch": 2, "reset_cause": 5, "clk_src": 1,
             "dac_ok": 1, "init_fail": 2, "param_src": 15, "dac_ctrl": 0x268},
    "dac_test": {"out": -2.5},
    "bus_status": {"rx_dropped": 7, "rx_foreign": 65535, "tx_dropped": 300, "rx_peak": 21,
                   "rx_backlog": 255},
    "hil_enc": {"tick": 70000, "counts": -45000},
    "hil_dac": {"tick": 70000, "dac_code": 0x7000, "amp_on": 1},
    "tel_ref": {"seq": 4321, "theta_ref": -1.0, "u": -2.5},
    "tel_meas": {"seq": 4321, "theta": 0.999, "overruns": 12},
    "tel_est": {"seq": 4321, "omega": -12.3456, "s": 65.4321},
}


def test_c_encoders_decode_with_dbc(c_side, dbc):
    assert sorted(s["msg"] for s in c_side["samples"]) == sorted(EXPECTED)
    for s in c_side["samples"]:
        d = dbc[s["msg"]]
        assert s["id"] == d.id - 1 + 3, s["msg"]  # node 3
        assert s["dlc"] == d.dlc
        got = {sig.name: sig.decode(s["data"]) for sig in d.signals}
        for k, v in EXPECTED[s["msg"]].items():
            assert got[k] == pytest.approx(v, rel=1e-9, abs=1e-9), "%s.%s" % (s["msg"], k)
