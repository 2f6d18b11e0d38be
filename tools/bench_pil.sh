#!/usr/bin/env bash
# tools/bench_pil.sh - instructions per control tick on the PIL images.
#
# For each image (pil-m4: Cortex-M4F float path on mps2-an386; pil-m3:
# Cortex-M3 on mps2-an385, fixed-point path, MC_ARITH=fixed) runs the
# default experiment (delta 1, 1 rad move in 1 s, 8 s), paper and robust mode, with bench=1 under
# -icount shift=0 (1 instruction = 1 ns of virtual time), prints median /
# min / max instructions of mc_drive_tick per tick (resolution 1 instruction,
# see hal/qemu_mps2/pil_main.c), then the per-function breakdown from the
# QEMU execution log (tools/pil_profile.py). Goals: M4F float <= 600,
# M3 fixed <= 1000.
# usage: tools/bench_pil.sh [DURATION_S]      (default 8)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/lib/deps.sh
mc_need_pkgs gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
dur="${1:-8}"
for spec in pil-m4:mps2-an386:600 pil-m3:mps2-an385:1000; do
    IFS=: read -r preset machine goal <<<"$spec"
    cmake --preset "$preset" >/dev/null
    cmake --build --preset "$preset" >/dev/null
    img="build/$preset/bin/mc_pil.elf"
    for ctrl in paper robust; do
        json="$(/usr/bin/python3 tools/pil_run.py --machine "$machine" --image "$img" \
                --duration "$dur" --bench --no-compare --controller "$ctrl" | sed -n 's/^pil : //p')"
        /usr/bin/python3 - "$preset" "$machine" "$goal" "$json" <<'PY'
import json, sys
preset, machine, goal, js = sys.argv[1], sys.argv[2], int(sys.argv[3]), json.loads(sys.argv[4])
print(f"{preset} ({js['cpu']}, {machine}, arith {js['arith']}, {js['controller']}): instructions per tick over "
      f"{js['ticks']} ticks: median {js['tick_instr_median']}, min {js['tick_instr_min']}, "
      f"max {js['tick_instr_max']} (goal {goal}, set for the {'float' if goal == 600 else 'fixed'} path: "
      f"{'met' if js['tick_instr_max'] <= goal else 'NOT met'}); resolution "
      f"{js['bench_resolution_instr']} instr, time-base check 1000 NOPs = "
      f"{js['bench_1000_nops_instr']}")
PY
    done
    /usr/bin/python3 tools/pil_profile.py --machine "$machine" --image "$img" --duration 2 \
        --root mc_drive_tick
done
