#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# cppcheck + MISRA C:2012 addon over firmware/ and hal/, once per port:
# every port defines the one HAL interface (hal.h) and some define main(),
# so a whole-tree run would report the ports against each other (rule 8.6,
# one external definition). Each group is what one image links.
# Deviations: tools/static/misra_suppressions.txt (project-wide) and
# inline "cppcheck-suppress" comments tagged MISRA-DEV-nn; both are listed
# in docs/static_analysis.md.
# usage: tools/static/misra.sh OUTDIR   -> OUTDIR/misra_findings.txt (deduplicated,
#        file:line:rule), OUTDIR/misra_files.txt; exit 1 if any finding.
#        MISRA_RAW=1 runs without the deviations.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-build/static}"
mkdir -p "$out"

fw_common=$(find firmware/core firmware/can -name '*.c' | sort)
fw_app=$(find firmware/app -name '*.c' ! -name mc_main.c | sort)
inc=(-Ifirmware/core -Ifirmware/app -Ifirmware/can -Ihal/include -Ihal/cortex_m)
# The MCU ports are analysed with 32-bit pointers (uintptr_t = uint32_t).
declare -A plat=([stm32f4]=--platform=unix32 [qemu_mps2]=--platform=unix32
                 [template]=--platform=unix32)
# hal/common: what every image links (the rule check), the no-filter CAN
# calls (host, can_hil, qemu) and the boot frame (stm32f4).
hal_rules=hal/common/hal_can_rules.c
hal_nofilter=hal/common/hal_can_nofilter.c
declare -A groups=(
    [host]="hal/host/hal_host.c $hal_rules $hal_nofilter"
    [can_hil]="hal/can_hil/hal_can_hil.c hal/can_hil/hal_can_hil_frame.c $hal_rules $hal_nofilter"
    [stm32f4]="firmware/app/mc_main.c $(ls hal/stm32f4/*.c) hal/cortex_m/cm_startup.c $hal_rules
               hal/common/hal_boot_frame.c"
    [qemu_mps2]="$(ls hal/qemu_mps2/*.c) hal/cortex_m/cm_startup.c $hal_rules $hal_nofilter"
    [template]="firmware/app/mc_main.c hal/template/hal_template.c hal/cortex_m/cm_startup.c $hal_rules"
)
# (The microbit port is the qemu_mps2 group's code, unchanged: hal/qemu_microbit
# holds only its board header and linker script.)
# MISRA_RAW=1: no deviations applied (to count what they cover).
if [ "${MISRA_RAW:-0}" = 1 ]; then
    supp=()
else
    supp=(--inline-suppr --suppressions-list=tools/static/misra_suppressions.txt)
fi
pids=()
for g in "${!groups[@]}"; do
    port_inc=()
    for f in ${groups[$g]}; do port_inc+=("-I$(dirname "$f")"); done
    # Own build dir per group: the addon's dump and ctu-info files must not
    # be shared between the parallel runs (they analyse the same sources).
    rm -rf "$out/cppcheck_$g"
    mkdir -p "$out/cppcheck_$g"
    # shellcheck disable=SC2086
    cppcheck --addon=misra --std=c99 -q ${plat[$g]:-} "${supp[@]}" \
        --cppcheck-build-dir="$out/cppcheck_$g" \
        --suppress=missingIncludeSystem \
        "${inc[@]}" "${port_inc[@]}" \
        --template='{file}:{line}:{id}:{message}' \
        $fw_common $fw_app ${groups[$g]} 2>"$out/misra_$g.txt" >/dev/null &
    pids+=($!)
    # two cores: at most two groups at a time
    if [ ${#pids[@]} -ge 2 ]; then
        wait "${pids[0]}" || { echo "misra: cppcheck failed ($g)" >&2; exit 2; }
        pids=("${pids[@]:1}")
    fi
done
for p in "${pids[@]}"; do wait "$p" || { echo "misra: cppcheck failed" >&2; exit 2; }; done
cat "$out"/misra_{host,can_hil,stm32f4,qemu_mps2,template}.txt |
    sed 's/:misra violation.*//' | sort -u >"$out/misra_findings.txt"
{ echo $fw_common $fw_app; for g in "${!groups[@]}"; do echo ${groups[$g]}; done; } |
    tr ' ' '\n' | grep . | sort -u >"$out/misra_files.txt"
n=$(wc -l <"$out/misra_findings.txt")
echo "misra: $(wc -l <"$out/misra_files.txt") files, $n findings"
[ "$n" -eq 0 ]
