#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/bench_pil.sh - instructions per control tick on the PIL images.
#
# For each image (pil-m4: Cortex-M4F float path on mps2-an386; pil-m3:
# Cortex-M3 on mps2-an385 and pil-m0: Cortex-M0 on microbit, both on the
# fixed-point path, MC_ARITH=fixed) runs the default experiment (delta 1,
# 1 rad move in 1 s, 8 s), paper and robust mode, with bench=1 under
# -icount shift=0 (1 instruction = 1 ns of virtual time), prints median /
# min / max instructions of mc_drive_tick per tick (whole tick: encoder,
# estimator, reference, control, supervisor, DAC, incl. HAL calls;
# resolution 1 instruction, see tests/pil/target/pil_main.c), then the
# per-function breakdown from the QEMU execution log (tools/pil_profile.py)
# and, on the Cortex-M0, the cycle estimate from the executed instruction
# mix (Cortex-M0 TRM timings, pil_profile.py --m0-cycles).
# Goals at the max (issue 14): M4F float 600; M3 fixed paper 1000, robust
# 1500; M0 fixed paper 1500, robust 2500. Informational: exits 0 whether or
# not a goal is met (the figures are the result, not a test).
# usage: tools/bench_pil.sh [DURATION_S] [PRESET...]   (default 8, all)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/lib/deps.sh
mc_need_pkgs gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
dur="${1:-8}"
shift || true
want=" ${*:-pil-m4 pil-m3 pil-m0} "
for spec in pil-m4:mps2-an386:600:600 pil-m3:mps2-an385:1000:1500 pil-m0:microbit:1500:2500; do
    IFS=: read -r preset machine goal_paper goal_robust <<<"$spec"
    [[ "$want" == *" $preset "* ]] || continue
    cmake --preset "$preset" >/dev/null
    cmake --build --preset "$preset" >/dev/null
    img="build/$preset/bin/mc_pil.elf"
    for ctrl in paper robust; do
        goal=$goal_paper
        [ "$ctrl" = robust ] && goal=$goal_robust
        json="$(/usr/bin/python3 tools/pil_run.py --machine "$machine" --image "$img" \
                --duration "$dur" --bench --no-compare --controller "$ctrl" | sed -n 's/^pil : //p')"
        /usr/bin/python3 - "$preset" "$machine" "$goal" "$json" <<'PY'
import json, sys
preset, machine, goal, js = sys.argv[1], sys.argv[2], int(sys.argv[3]), json.loads(sys.argv[4])
binw = js.get('bench_median_bin_instr', 1)
print(f"{preset} ({js['cpu']}, {machine}, arith {js['arith']}, {js['controller']}): instructions per tick over "
      f"{js['ticks']} ticks: median {js['tick_instr_median']}"
      f"{'' if binw == 1 else f' (bins of {binw})'}, min {js['tick_instr_min']}, "
      f"max {js['tick_instr_max']} (goal at the max {goal}: "
      f"{'met' if js['tick_instr_max'] <= goal else 'NOT met'}); resolution "
      f"{js['bench_resolution_instr']} instr, time-base check 1000 NOPs = "
      f"{js['bench_1000_nops_instr']}")
PY
    done
    for ctrl in paper robust; do
        extra=()
        [ "$preset" = pil-m0 ] && extra=(--m0-cycles)
        /usr/bin/python3 tools/pil_profile.py --machine "$machine" --image "$img" --duration 2 \
            --root mc_drive_tick --controller "$ctrl" "${extra[@]}"
    done
done
