#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/socketcan/cases.sh RESULTS - the SocketCAN cases, one after the other
# on vcan0 (vcan1: a queued interface for the full-TX-queue case). Run by
# tests/socketcan/vm.py natively or as /init's payload in the emulated Linux.
# Each case leaves RESULTS/CASE.rc (exit status) and RESULTS/CASE.log.
# Needs MC_ROOT (source tree), MC_BIN (host binaries), MC_PY (python3).
R=$1
mkdir -p "$R"
# In-process tool calls and a 10 s reply timeout: an emulated machine starts
# python slowly and runs the 1 ms plant slower than real time.
export MC_HIL_IFACE=vcan0 MC_BIN PYTHONDONTWRITEBYTECODE=1 MC_TOOL_INPROC=1 MCDRIVE_TIMEOUT=10
now() { cut -d' ' -f1 /proc/uptime; }
case_run() { # NAME command...
    name=$1
    shift
    t0=$(now)
    "$@" >"$R/$name.log" 2>&1
    echo $? >"$R/$name.rc"
    echo "MC-VM: case $name rc $(cat "$R/$name.rc") ($t0 -> $(now) s)"
}
transport() {
    "$MC_BIN/test_socketcan_tp" vcan0 vcan1 || return 1
    "$MC_BIN/test_mc_tp" vcan0
}
hil() {
    # -L: log format; -r: a large receive queue (the HIL loop is 2 kHz).
    candump -L -r 4194304 vcan0 >"$R/capture.log" 2>"$R/capture.err" &
    cpid=$!
    sleep 0.5
    "$MC_PY" "$MC_ROOT/tests/hil/hil_match.py" "$MC_BIN" "$MC_ROOT/tools/mcdrive"
    rc=$?
    sleep 0.5
    kill "$cpid"
    wait "$cpid"
    echo "candump exit status $? after SIGTERM, $(wc -l <"$R/capture.log") lines"
    return $rc
}
candump_case() { # the capture is decoded against the DBC by vm.py check candump
    test -s "$R/capture.log" && wc -l "$R/capture.log"
}
case_run transport transport
case_run hil hil
case_run candump candump_case
case_run mcdrive "$MC_PY" "$MC_ROOT/tests/socketcan/mcdrive_case.py" "$R"
# J/10 and J: python-can in the emulated machine receives 10-30 % of the
# 3,000 telemetry frames/s, and at 10 J that is not enough for a trusted fit
# within identify's 30 s of moves (it then fails, rightly, with the loss
# figures); J/10 ... 10 J is asserted on the UDP bus (identify.drive_udp).
case_run identify "$MC_PY" "$MC_ROOT/tests/socketcan/identify_case.py" --bin "$MC_BIN" \
    --scales 0.1,1 --cycles 1
