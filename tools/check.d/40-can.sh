#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/check.d/40-can.sh - CAN: protocol/transport/HIL CTest cases (again,
# now that python3-can is surely installed), pytest of tools/mcdrive against
# the virtual drive, and the bus-load figures. Safe to run twice.
set -euo pipefail
cd "$(dirname "$0")/../.."
. tools/lib/deps.sh
mc_need_pkgs python3-can python3-matplotlib python3-pytest

if /usr/bin/python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()' 2>/dev/null; then
    echo "--- kernel has AF_CAN: SocketCAN tests run if vcan0 is up (tools/vcan_up.sh)"
else
    echo "--- kernel has no AF_CAN: SocketCAN tests SKIP; CAN tests use the udp:PORT loopback bus"
fi

cmake --preset host >/dev/null
cmake --build --preset host
# The emulated-Linux SocketCAN cases (label socketcan) run once, strictly, in
# 45-socketcan.sh.
ctest --preset host -L can -LE socketcan

echo "--- pytest tools/tests (mcdrive against the virtual drive)"
set +e
/usr/bin/python3 -m pytest -q -p no:cacheprovider tools/tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "40-can.sh: pytest collected no tests" >&2
    exit 1
fi
[ "$rc" -eq 0 ] || exit "$rc"

build/host/bin/host_sim busload
