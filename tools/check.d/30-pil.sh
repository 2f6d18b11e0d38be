#!/usr/bin/env bash
# 30-pil: processor-in-the-loop in QEMU (after 20-mcu built the images):
# the CTest cases labelled pil (sweep rows delta 1, 1/20, 20 on mps2-an386
# and mps2-an385, each compared with host_sim), then the tick benchmark.
# A skipped PIL test is a failure here: images and QEMU must be present.
set -euo pipefail
cd "$(dirname "$0")/../.."
. tools/lib/deps.sh
mc_need_pkgs qemu-system-arm gcc-arm-none-eabi libnewlib-arm-none-eabi
for preset in pil-m4 pil-m3; do
    cmake --preset "$preset" >/dev/null
    cmake --build --preset "$preset" >/dev/null
done
cmake --preset host >/dev/null
cmake --build --preset host >/dev/null
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
ctest --preset host -L pil --no-tests=error -V >"$log" 2>&1 || { cat "$log"; exit 1; }
grep -E '^[0-9]+: ((move|sine) delta .* -> |full precision)' "$log" | sed 's/^[0-9]*: /    /'
if grep -q "(Skipped)" "$log"; then
    cat "$log"
    echo "30-pil: PIL tests were skipped (image or QEMU missing)" >&2
    exit 1
fi
grep -E "tests passed" "$log"
bash tools/bench_pil.sh
