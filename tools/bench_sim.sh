#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/bench_sim.sh - cost of the host simulator in machine-independent
# units: instructions per simulated millisecond (valgrind callgrind), for the
# closed loop `host_sim bench` times (paper mode, float path, sine of period
# 2 s, delta 1, supervisor in the tick), split into the firmware under test
# (mc_drive_tick and what it calls, the host HAL's hal_enc_read_counts,
# hal_amp_fault, hal_tick_overruns and hal_dac_write_code included: the
# port's functions a firmware image links), the plant (the code of rh8d_plant.c
# and .h, by source line: its step is inline in the harness's loop since
# issue 14.3, and the libm expm1/log1p it calls; the encoder reading is
# inline too and counts as harness) and the harness (everything else per
# tick: the loop, the HAL's tick I/O, the command generator, metrics).
#
# Two runs of different length are measured and subtracted, so set-up and
# output cost nothing: figure = (Ir(long) - Ir(short)) / (ticks(long) -
# ticks(short)). Then `host_sim bench` prints the wall-clock companion
# (simulated seconds per wall second on this machine). Goal (issue 14):
# <= 550 instructions per simulated ms. Informational: exits 0 either way.
# usage: tools/bench_sim.sh [BUILD_DIR]      (default build/host)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/lib/deps.sh
mc_need_pkgs valgrind
bdir="${1:-build/host}"
sim="$bdir/bin/host_sim"
if [ ! -x "$sim" ]; then
    cmake --preset host >/dev/null
    cmake --build --preset host --target host_sim >/dev/null
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
short=2
long=12
for d in $short $long; do
    echo "bench_sim: callgrind, host_sim run --trajectory sine --duration $d ..." >&2
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$d" \
        "$sim" run --trajectory sine --move-time 2 --duration "$d" --json >/dev/null 2>"$tmp/vg.$d"
    callgrind_annotate --inclusive=yes --threshold=100 "$tmp/cg.$d" >"$tmp/ann.$d"
    callgrind_annotate --threshold=100 "$tmp/cg.$d" >"$tmp/exc.$d"
done
/usr/bin/python3 - "$tmp" $short $long <<'PY'
import re, sys
tmp, short, long_ = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])

def parse(d):
    total, fn = None, {}
    for line in open(f"{tmp}/ann.{d}"):
        m = re.match(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(PROGRAM TOTALS|\S+)", line)
        if not m:
            continue
        n = int(m.group(1).replace(",", ""))
        name = m.group(2)
        if name == "PROGRAM TOTALS":
            total = n
        else:
            name = name.split(":", 1)[-1]
            if re.match(r"^[A-Za-z_]\w*$", name) and name not in ("main", "__libc_start_main"):
                fn[name] = max(fn.get(name, 0), n)
    return total, fn

def plant_excl(d):
    # exclusive cost of the plant's code, by source file (its step is
    # inline in the harness's loop since issue 14.3), and of the libm
    # functions only the plant calls per tick
    n = 0
    for line in open(f"{tmp}/exc.{d}"):
        m = re.match(r"^\s*([\d,]+)\s+(?:\(\s*[\d.]+%\)\s+)?(\S+)", line)
        if m and (("host_sim/plant/" in m.group(2) and "rh8d_plant." in m.group(2)) or
                  re.search(r":(__)?(expm1|log1p)(_fma)?\b", m.group(2))):
            n += int(m.group(1).replace(",", ""))
    return n

t0, f0 = parse(short)
t1, f1 = parse(long_)
ticks = (long_ - short) * 1000
def per(name):
    return (f1.get(name, 0) - f0.get(name, 0)) / ticks
total = (t1 - t0) / ticks
fw = per("mc_drive_tick")
plant = (plant_excl(long_) - plant_excl(short)) / ticks
print(f"bench_sim: {total:.0f} instructions per simulated ms (callgrind, closed-loop paper mode, "
      f"sine, delta 1; goal 550: {'met' if total <= 550 else 'NOT met'})")
print(f"    firmware tick (mc_drive_tick incl.) {fw:7.1f}")
print(f"    plant (rh8d_plant.c/.h code, libm)  {plant:7.1f}")
print(f"    harness (the rest)                  {total - fw - plant:7.1f}")
rows = sorted(((per(n), n) for n in f1), reverse=True)
print("    top inclusive per simulated ms:")
for v, n in rows[:20]:
    if v >= 2.0:
        print(f"      {v:8.1f}  {n}")
PY
echo "bench_sim: wall-clock companion (this machine):" >&2
"$sim" bench --duration 200 | head -2
