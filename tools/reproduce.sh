#!/usr/bin/env bash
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
$HS sweep --vary design --json out/sweep.json --csv-dir out/csv
echo
echo "==> paper controller, unknown payload (--vary payload)"
$HS sweep --vary payload --json out/sweep_payload.json --csv-dir out/csv

echo
echo "==> figures"
/usr/bin/python3 tools/plot_sweep.py out/sweep.json out
/usr/bin/python3 tools/plot_sweep.py out/sweep_payload.json out --prefix fig_payload

echo
echo "==> benchmark"
$HS bench
echo
echo "reproduce.sh: done; results in out/ (sweep.json, csv/, fig1.png, fig2.png)"
