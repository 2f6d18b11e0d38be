#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tools/check.d/15-fixed-m0.sh - the fixed-point path on a Cortex-M0.
#
# Compiles the integer core (firmware/core/mcq_*.c, the shared supervisor
# and trajectory clock, the schema's fixed record) and the drive
# (firmware/app/mc_drive.c with the fixed arithmetic only) for
# -mcpu=cortex-m0 -mthumb -mfloat-abi=soft -O2 and fails if the objects
# call any floating-point helper (__aeabi_f*, __aeabi_d*, __aeabi_*2f/2d,
# libgcc's __addsf3-style names) or any libm function, or if anything
# reachable from the 1 ms tick (mc_drive_tick) calls a division helper.
# Self-test: the float core compiled the same way
# must be caught by the same rule. Prints the object sizes and the integer
# helpers the tick uses.
set -euo pipefail
cd "$(dirname "$0")/../.."
. tools/lib/deps.sh
mc_need_pkgs gcc-arm-none-eabi binutils-arm-none-eabi

out=build/m0-fixed
rm -rf "$out"
mkdir -p "$out"
cflags=(-mcpu=cortex-m0 -mthumb -mfloat-abi=soft -O2 -std=c99 -ffreestanding
        -ffunction-sections -Wall -Wextra -Werror -Wconversion -Wsign-conversion
        -Wdouble-promotion -Wshadow -Wstrict-prototypes -Wmissing-prototypes
        -Wundef -Ifirmware/core -Ifirmware/app -Ihal/include)
srcs=(firmware/core/mcq_math.c firmware/core/mcq_config.c firmware/core/mcq_vel.c
      firmware/core/mcq_traj.c firmware/core/mcq_smc.c firmware/core/mcq_pid.c
      firmware/core/mcq_rsmc.c firmware/core/mcq_out.c firmware/core/mcq_supchk.c
      firmware/core/mcq_pipe.c firmware/core/mc_supsm.c firmware/core/mc_sup.c
      firmware/core/mc_traj_clock.c)
objs=()
for s in "${srcs[@]}"; do
    o="$out/$(basename "${s%.c}").o"
    arm-none-eabi-gcc "${cflags[@]}" -c "$s" -o "$o"
    objs+=("$o")
done
# The one drive, with the fixed arithmetic only (as the MC_ARITH=fixed image).
arm-none-eabi-gcc "${cflags[@]}" -DMC_HAVE_FLOAT=0 -DMC_HAVE_FIXED=1 -c firmware/app/mc_drive.c \
    -o "$out/mc_drive_fixed.o"
objs+=("$out/mc_drive_fixed.o")

float_re='^(__aeabi_(f|d)[a-z0-9]*|__aeabi_[a-z0-9]+2(f|d)|__[a-z]+(sf|df)[0-9]?|__(fix|float)[a-z]*)$'
libm_re='^(sin|cos|tan|exp|log|pow|sqrt|fabs|floor|ceil|round|lround|fmod|atan2?)f?$'

# Self-test: the float core must trip the rule.
arm-none-eabi-gcc "${cflags[@]}" -c firmware/core/mc_smc.c -o "$out/selftest_mc_smc.o"
if ! arm-none-eabi-nm -u "$out/selftest_mc_smc.o" | awk '{print $2}' | grep -Eq "$float_re"; then
    echo "15-fixed-m0: self-test failed: float mc_smc.o shows no float helper" >&2
    exit 1
fi

undef=$(arm-none-eabi-nm -u "${objs[@]}" | awk 'NF == 2 {print $2}' | sort -u)
bad=$(printf '%s\n' "$undef" | grep -E "$float_re|$libm_re" || true)
if [ -n "$bad" ]; then
    echo "15-fixed-m0: FAIL: fixed-point objects call floating-point code:" >&2
    printf '  %s\n' $bad >&2
    exit 1
fi

# Call graph from the relocations of each function section: nothing the
# tick reaches may call a division helper (the M0 has no divide).
for o in "${objs[@]}"; do arm-none-eabi-objdump -dr "$o"; done >"$out/disasm.txt"
/usr/bin/python3 - "$out/disasm.txt" <<'PY'
import re, sys
calls, cur = {}, None
for line in open(sys.argv[1]):
    m = re.match(r'^[0-9a-f]+ <([^>]+)>:', line)
    if m:
        cur = m.group(1)
        calls.setdefault(cur, set())
        continue
    m = re.search(r'R_ARM_THM_(CALL|JUMP24|JUMP11)\s+(\S+)', line)
    if m and cur:
        calls[cur].add(m.group(2))
# The tick, and the integer combination and move rules the CAN service
# runs in the tick on a PARAM_SET or MOVE (firmware/core/mcq_config.c).
for root in ('mc_drive_tick', 'mcq_config_combination_rule', 'mcq_config_check_move'):
    if root not in calls:
        print('15-fixed-m0: FAIL: %s not found in the objects' % root)
        sys.exit(1)
    seen, todo = set(), [root]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(calls.get(f, ()))
    ext = sorted(f for f in seen if f not in calls)
    div = [f for f in ext if 'div' in f]
    print('15-fixed-m0: reachable from %s: %d functions; external calls: %s'
          % (root, len(seen - set(ext)), ', '.join(ext)))
    if div:
        print('15-fixed-m0: FAIL: %s reaches division helpers: %s' % (root, ', '.join(div)))
        sys.exit(1)
PY

helpers=$(printf '%s\n' "$undef" | grep '^__aeabi' | tr '\n' ' ' || true)
echo "15-fixed-m0: integer runtime helpers referenced (all objects): ${helpers:-none}"
arm-none-eabi-size -t "${objs[@]}" | sed 's/^/  /'
echo "15-fixed-m0: OK: no floating-point helper in the Cortex-M0 fixed-point objects"
