#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/check.sh - build everything and run every test. Safe to run twice.
#
# Installs missing Debian packages, configures and builds the host preset,
# runs CTest, then each tools/check.d/*.sh step (cross builds, QEMU, fuzzing,
# static analysis...) in name order. Exit status is non-zero if anything failed.
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/lib/deps.sh

mc_need_pkgs "${MC_BASE_PKGS[@]}"

# Each step's wall time, printed as it ends and in a table at the end, so a
# slow run shows where its time went (figures only: nothing is judged on them).
t_all=$SECONDS
times=()
timed() {  # timed NAME COMMAND...
    local t0=$SECONDS name="$1"
    shift
    "$@"
    times+=("$(printf '%-16s %5d s' "$name" $((SECONDS - t0)))")
    echo "<-- $name: $((SECONDS - t0)) s"
}

echo "==> host build (preset host)"
cmake --preset host >/dev/null
timed "host build" cmake --build --preset host
echo "==> host tests"
# The PIL cases run in check.d/30-pil.sh, after their QEMU images are
# rebuilt from this tree (images left from an older tree would be stale);
# the SocketCAN cases in check.d/45-socketcan.sh (packages, no skips).
timed "host tests" ctest --preset host -LE "pil|socketcan"

for step in tools/check.d/*.sh; do
    [ -e "$step" ] || continue
    echo "==> $(basename "$step")"
    timed "$(basename "$step" .sh)" bash "$step"
done
echo "==> check.sh: all steps passed in $((SECONDS - t_all)) s"
printf '    %s\n' "${times[@]}"
