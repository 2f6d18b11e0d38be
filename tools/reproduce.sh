#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/reproduce.sh - reproduce the paper's experiment (Tables 1 and 2,
# Figs. 1 and 2) with the firmware's control code on the simulated RH-8D.
# Installs missing Debian packages, builds the host preset, runs the sweeps,
# prints the tables and writes everything under out/. Safe to run twice.
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/lib/deps.sh
mc_need_pkgs "${MC_BASE_PKGS[@]}"

echo "==> build (preset host)"
cmake --preset host >/dev/null
cmake --build --preset host >/dev/null
HS=build/host/bin/host_sim
mkdir -p out

echo "==> paper controller, the paper's experiment (--vary design)"
# --unchecked: the paper's design inertias delta >= 10 break the drive's
# combination and move rules (host_sim refuses them by default, as the drive
# would over CAN; README "host_sim and the drive's rules").
$HS sweep --unchecked --vary design --json out/sweep.json --csv-dir out/csv
cp out/sweep.json out/sweep_paper_design.json
for ctrl in paper robust pid; do
    for vary in design payload; do
        [ "$ctrl/$vary" = paper/design ] && continue
        echo
        echo "==> controller $ctrl, --vary $vary"
        $HS sweep --controller $ctrl --vary $vary --json out/sweep_${ctrl}_${vary}.json \
            --csv-dir out/csv
    done
done

echo
echo "==> fixed-point path (integer-only controller), paper mode"
for vary in design payload; do
    $HS sweep --unchecked --arith fixed --vary $vary --json out/sweep_paper_${vary}_fixed.json
done
echo
echo "==> fixed vs float equivalence (host_sim equiv)"
$HS equiv | tee out/equiv.txt | grep -E "^equiv"

echo
echo "==> Monte Carlo, 10,000 runs per controller, ideal and realistic plant"
# Each file is a pure function of (runs, seed, controller, plant model): a
# second run of this script rewrites the same bytes.
for model in ideal realistic; do
    for ctrl in paper robust pid; do
        $HS montecarlo --runs 10000 --seed 1 --controller $ctrl --plant-model $model --jobs 2 \
            --json out/mc_${model}_$ctrl.json | sed -n '1,6p'
    done
done
/usr/bin/python3 tools/plot_montecarlo.py out out/mc_ideal_{paper,robust,pid}.json \
    out/mc_realistic_{paper,robust,pid}.json
sed -n '/^### /,/^- worst/p' out/montecarlo.md | grep -v '^- worst'
# docs/robust_control.md figures: robust vs PID per inertia band, and tracking errors
/usr/bin/python3 tools/plot_robust.py $HS out out/mc_ideal_robust.json out/mc_ideal_pid.json

echo
echo "==> the paper's Tables 1 and 2 on the realistic plant (paper controller)"
$HS sweep --unchecked --plant-model realistic --json out/sweep_paper_design_realistic.json

echo
echo "==> identification of J, v, xi from a logged move (3x payload, 1 count noise)"
$HS run --controller pid --trajectory multi --plant-j-scale 3 --noise-counts 1 \
    --csv out/ident_log.csv >/dev/null
/usr/bin/python3 tools/identify.py out/ident_log.csv | tee out/identification.txt

echo
echo "==> figures and report"
/usr/bin/python3 tools/plot_sweep.py out/sweep.json out
/usr/bin/python3 tools/plot_sweep.py out/sweep_paper_payload.json out --prefix fig_payload
/usr/bin/python3 tools/plot_sweep.py out/sweep_robust_design.json out --prefix fig_robust
/usr/bin/python3 tools/plot_sweep.py out/sweep_pid_design.json out --prefix fig_pid
echo "==> reliability section (fault matrix, SIL + HIL CAN faults; docs/safety.md)"
/usr/bin/python3 tools/reliability.py out --hil
/usr/bin/python3 tools/report.py out

echo
echo "==> benchmark"
$HS bench
echo
echo "reproduce.sh: done; results in out/ (report.md, sweep*.json, csv/, *.png)"
