#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# 20-mcu: cross-build every MCU image and check its budgets.
#   stm32f4   NUCLEO-F446RE firmware, Cortex-M4F hard float (float path,
#             CAN service: the tick is mc_app_can_tick)
#   cortex-m0 template port on Cortex-M0, fixed-point path (MC_ARITH=fixed),
#             the same main and CAN service (tick mc_app_can_tick)
#   pil-m4, pil-m3, pil-m0  QEMU images for tools/check.d/30-pil.sh (size
#             reported, not budgeted: they carry the plant model; pil-m0
#             must still fit the microbit's 16 KiB RAM, which its linker
#             script enforces)
# Budgets (tools/fw_budget.py), and no heap or stdio symbol linked:
#   flash  stm32f4: sectors 0-1 (FLASH, 32 KiB: vectors, start-up, tick
#          path) and sector 4 (FLASH_COLD, 64 KiB: boot, parameter record
#          and store, configuration checks; hal/stm32f4/stm32f446re.ld),
#          each region budgeted on its own, as big as its sectors (RM0390
#          flash module organization; sectors 2-3 hold the parameters);
#          cortex-m0: <= 32 KiB.
#   RAM    <= 8 KiB incl. the reserved main stack.
#   stack  the main stack (_stack_size in the port's .ld) is shared by main
#          and every interrupt, so each context that can be on it at once
#          has a budget of its own (worst call path + its exception frame)
#          and the budgets plus a 64 B margin must fit the reservation:
#            stm32f4 (2 KiB): main 512 + CAN RX0 (priority 4) 192 + tick
#              (TIM6, priority 0, preempts CAN RX) 512 + two fault entries
#              (HardFault, NMI on top) 2 x 160 + 64 = 1,600 B;
#            cortex-m0 (2.5 KiB, hal/template/template.ld): main 1,664 +
#              tick 640 + two fault entries 2 x 64 + 64 = 2,496 B.
#          (Before: a fixed tick limit, 384 B on stm32f4 and 448 B on the
#          M0 "64 B under 512 B", which was never the reservation; main's
#          own depth, 1,396 B on the M0, was not checked at all.)
set -euo pipefail
cd "$(dirname "$0")/../.."
. tools/lib/deps.sh
mc_need_pkgs gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi cmake

for preset in stm32f4 cortex-m0 pil-m4 pil-m3 pil-m0; do
    echo "--> cross build: $preset"
    cmake --preset "$preset" >/dev/null
    cmake --build --preset "$preset"
done

# The budget checker must be able to fail: an image that links malloc and
# printf is rejected.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/bad.c" <<'C'
#include <stdio.h>
#include <stdlib.h>
int main(void) { char *p = malloc(4); printf("%p\n", (void *)p); return 0; }
C
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb --specs=nosys.specs -O2 "$tmp/bad.c" -o "$tmp/bad.elf"
if /usr/bin/python3 tools/fw_budget.py --elf "$tmp/bad.elf" --build-dir "$tmp" --root main \
        >"$tmp/bad.txt" 2>&1; then
    cat "$tmp/bad.txt"
    echo "20-mcu: fw_budget.py accepted an image that links malloc/printf" >&2
    exit 1
fi
grep -q "heap/stdio symbols linked" "$tmp/bad.txt"
echo "--> budget checker rejects heap/stdio (self-test passed)"
# (flash limits generous, so only the stack can fail it, and it must say so)
if /usr/bin/python3 tools/fw_budget.py --elf build/stm32f4/bin/mc_stm32f4.elf \
        --build-dir build/stm32f4 --root TIM6_DAC_IRQHandler --flash-max $((1024 * 1024)) \
        --indirect TIM6_DAC_IRQHandler=mc_app_can_tick --stack-max 64 >"$tmp/stack.txt" 2>&1 ||
        ! grep -q "BUDGET FAIL: tick stack [0-9]* B > 64 B" "$tmp/stack.txt" ||
        grep "BUDGET FAIL" "$tmp/stack.txt" | grep -vq "tick stack"; then
    cat "$tmp/stack.txt"
    echo "20-mcu: fw_budget.py accepted a 64 B tick stack limit (or failed for another reason)" >&2
    exit 1
fi
echo "--> budget checker rejects a stack over its limit (self-test passed)"

# The stm32f4 image runs only if its two flash regions hold the same image
# id (hal_stm32f4.c cm_early_init; written by tools/fw_image_id.py after the
# link): the built image must carry it, and the check must see a sector 4
# from another build (the cold copy changed) and an unpatched image.
f4elf=build/stm32f4/bin/mc_stm32f4.elf
/usr/bin/python3 tools/fw_image_id.py --check "$f4elf"
cp "$f4elf" "$tmp/other.elf"
/usr/bin/python3 - "$tmp/other.elf" <<'PY'
import sys
sys.path.insert(0, "tools")
import fw_image_id as f
elf = f.Elf32(open(sys.argv[1], "rb").read())
o = elf.symbol("f4_image_id_cold")
d = bytearray(elf.data)
d[o] ^= 1  # another build's id in sector 4
open(sys.argv[1], "wb").write(d)
PY
if /usr/bin/python3 tools/fw_image_id.py --check "$tmp/other.elf" 2>/dev/null; then
    echo "20-mcu: fw_image_id.py accepted mismatched region ids" >&2
    exit 1
fi
echo "--> stm32f4 image id in both regions; a mismatched sector 4 is rejected (self-test passed)"

# The start-up runs before .data/.bss exist: Reset_Handler must call only
# the early hook, main and the halt handler, never memcpy/memset (gcc turns
# plain copy loops into them; hal/cortex_m/cm_startup.c uses volatile stores).
reset_calls() {
    # No early exit anywhere in the pipe (pipefail would see SIGPIPE).
    arm-none-eabi-objdump -d "$1" | awk '/<Reset_Handler>:/{f=1;next} f&&/^$/{f=0} f' |
        grep -oE '\<b(l|lx)?(\.[nw])?[[:space:]]+[0-9a-f]+ <[^>]+>' | sed 's/.*<\(.*\)>/\1/' | sort -u
}
# Self-test: the start-up loops without volatile, as they were; gcc emits the
# calls and the check must see them.
sed 's/volatile uint32_t \*dst/uint32_t *dst/' hal/cortex_m/cm_startup.c >"$tmp/cm_startup_plain.c"
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -O2 -ffunction-sections -c "$tmp/cm_startup_plain.c" \
    -Ihal/cortex_m -Ifirmware/core -o "$tmp/startup_plain.o"
plain_calls="$(reset_calls "$tmp/startup_plain.o")"
if ! grep -qE 'memcpy|memset' <<<"$plain_calls"; then
    echo "20-mcu: start-up check self-test: no memcpy/memset found in the plain loops" >&2
    exit 1
fi
echo "--> start-up check sees memcpy/memset in plain copy loops (self-test passed)"
for img in stm32f4:mc_stm32f4 cortex-m0:mc_template; do
    IFS=: read -r p name <<<"$img"
    calls="$(reset_calls "build/$p/bin/$name.elf")"
    bad="$(grep -vxE 'cm_early_init|main|cm_default_handler|Reset_Handler\+0x[0-9a-f]+' <<<"$calls" || true)"
    if [ -n "$bad" ]; then
        echo "20-mcu: $name Reset_Handler calls $(tr '\n' ' ' <<<"$bad")before .data/.bss exist" >&2
        exit 1
    fi
    echo "--> $name Reset_Handler calls only: $(tr '\n' ' ' <<<"$calls")"
done

# The sine trajectory calls cosf/sinf with a phase in [0, 2 pi)
# (firmware/core/mc_traj.c raised_cosine); newlib's __ieee754_rem_pio2f
# only calls __kernel_rem_pio2f (416 B of stack) for |x| > 2^7 pi/2, so
# that edge is pruned. The unpruned figure is printed too.
prune=(--prune __ieee754_rem_pio2f=__kernel_rem_pio2f)
status=0
# Exception entry: 8 words (+4 alignment) on M0/M3; M4F with the FPU
# enabled reserves the FP context too: 26 words + 4 (ARMv7-M ARM B1.5.7).
# Indirect calls on main's path: the parameter store's read/write
# (hal_store_t) and, on the STM32F4, the flash driver's register accessors
# (flash_store_hw_t, hal/stm32f4/flash_store_f446.c); the CAN receive
# interrupt calls the application's urgency class (hal_can_set_urgent).
f4=(--elf build/stm32f4/bin/mc_stm32f4.elf --build-dir build/stm32f4 "${prune[@]}"
    --flash-max $((96 * 1024)) --region FLASH=0x08000000:$((32 * 1024))
    --region FLASH_COLD=0x08010000:$((64 * 1024)))
f4_main=(--indirect mc_params_load=fs_read --indirect mc_params_save=fs_write
         --indirect "fs_write=f446_rd,f446_wr,f446_wait,f446_flush,f446_erase_guard"
         --indirect "fs_program=f446_wr,f446_wait" --indirect fs_read=f446_rd
         --indirect fs_valid=f446_rd --indirect fs_newest=f446_rd)
m0=(--elf build/cortex-m0/bin/mc_template.elf --build-dir build/cortex-m0 "${prune[@]}")
m0_main=(--indirect mc_params_load=tpl_store_read --indirect mc_params_save=tpl_store_write)
# stack_fits NAME ELF MARGIN BUDGET...: the budgets and the margin fit the
# image's reserved main stack (_stack_size).
stack_fits() {
    local name=$1 elf=$2 margin=$3 sum reserved b
    shift 3
    sum=$margin
    for b in "$@"; do sum=$((sum + b)); done
    reserved=$(arm-none-eabi-nm "$elf" | awk '$3 == "_stack_size" {print $1}')
    reserved=$((16#${reserved:-0}))
    if [ "$sum" -gt "$reserved" ]; then
        echo "20-mcu: $name: stack budgets $* + $margin B margin = $sum B > main stack $reserved B" >&2
        return 1
    fi
    echo "--> $name: stack budgets $* + $margin B margin = $sum B <= main stack $reserved B"
}
if stack_fits self-test build/stm32f4/bin/mc_stm32f4.elf 64 512 512 512 512 >/dev/null 2>&1; then
    echo "20-mcu: stack_fits accepted 2,112 B of budgets in a 2 KiB stack" >&2
    exit 1
fi
echo "--> stack budget sum rejects budgets over the reserved stack (self-test passed)"
if /usr/bin/python3 tools/fw_budget.py --elf build/stm32f4/bin/mc_stm32f4.elf \
        --build-dir build/stm32f4 --flash-max $((96 * 1024)) \
        --region FLASH=0x08000000:16384 --region FLASH_COLD=0x08010000:$((64 * 1024)) \
        --root main --stack-max 100000 "${f4_main[@]}" >"$tmp/region.txt" 2>&1 ||
        ! grep -q "BUDGET FAIL: region FLASH .* > 16384 B" "$tmp/region.txt"; then
    cat "$tmp/region.txt"
    echo "20-mcu: fw_budget.py accepted the stm32f4 image in a 16 KiB region" >&2
    exit 1
fi
echo "--> budget checker rejects a flash region over its limit (self-test passed)"
# Each context's stack budget, written once: used for its own check and
# for the sum against the reserved stack (stack_fits).
F4_TICK=512 F4_MAIN=512 F4_CAN=192 F4_FAULT=160
M0_TICK=640 M0_MAIN=1664 M0_FAULT=64
# ctx LABEL ARGS...: one context's report. Its first run (the tick)
# prints the image-wide flash and region lines; the others leave those
# out, but never a BUDGET FAIL line (anchored on the image name).
ctx() {
    local label=$1
    shift
    echo "--> $label:"
    /usr/bin/python3 tools/fw_budget.py "$@" | grep -vE "^[^ ]+: (flash [0-9]|region [A-Z_]+ at )"
}
echo "--> stm32f4 tick (TIM6, priority 0):"
/usr/bin/python3 tools/fw_budget.py "${f4[@]}" --root TIM6_DAC_IRQHandler \
    --indirect TIM6_DAC_IRQHandler=mc_app_can_tick --frame 108 --stack-max $F4_TICK || status=1
ctx "stm32f4 main (thread mode)" "${f4[@]}" --root Reset_Handler "${f4_main[@]}" \
    --stack-max $F4_MAIN || status=1
ctx "stm32f4 CAN RX0 interrupt (priority 4)" "${f4[@]}" --root CAN1_RX0_IRQHandler \
    --indirect CAN1_RX0_IRQHandler=mc_can_id_is_urgent --frame 108 --stack-max $F4_CAN || status=1
ctx "stm32f4 fault entry (every core handler is cm_default_handler)" "${f4[@]}" \
    --root cm_default_handler --frame 108 --stack-max $F4_FAULT || status=1
stack_fits stm32f4 build/stm32f4/bin/mc_stm32f4.elf 64 $F4_MAIN $F4_TICK $F4_CAN $F4_FAULT $F4_FAULT ||
    status=1
echo "--> cortex-m0 tick:"
/usr/bin/python3 tools/fw_budget.py "${m0[@]}" --root hal_template_tick_irq_handler \
    --indirect hal_template_tick_irq_handler=mc_app_can_tick --frame 36 --stack-max $M0_TICK || status=1
ctx "cortex-m0 main (thread mode)" "${m0[@]}" --root Reset_Handler "${m0_main[@]}" \
    --stack-max $M0_MAIN || status=1
ctx "cortex-m0 fault entry" "${m0[@]}" --root cm_default_handler --frame 36 \
    --stack-max $M0_FAULT || status=1
stack_fits cortex-m0 build/cortex-m0/bin/mc_template.elf 64 $M0_MAIN $M0_TICK $M0_FAULT $M0_FAULT ||
    status=1
# The Cortex-M0 image (fixed arithmetic, CAN service and parameter store
# included) links no floating-point helper at all: the CAN values are
# checked and converted from their IEEE-754 bits in integers.
float_re='^(__aeabi_(f|d)[a-z0-9]*|__aeabi_[a-z0-9]+2(f|d)|__[a-z]+(sf|df)[0-9]?|__(fix|float)[a-z]*)$'
m0_float=$(arm-none-eabi-nm build/cortex-m0/bin/mc_template.elf | awk '{print $3}' | grep -E "$float_re" || true)
if [ -n "$m0_float" ]; then
    echo "20-mcu: FAIL: the Cortex-M0 image links floating-point helpers: $m0_float" >&2
    status=1
else
    echo "--> cortex-m0 image: no floating-point helper linked"
fi
echo "--> without the pruned edge (conservative, not budgeted):"
for spec in stm32f4:mc_stm32f4:TIM6_DAC_IRQHandler:108:mc_app_can_tick \
            cortex-m0:mc_template:hal_template_tick_irq_handler:36:mc_app_can_tick; do
    IFS=: read -r p img root frame tick <<<"$spec"
    /usr/bin/python3 tools/fw_budget.py --elf "build/$p/bin/$img.elf" --build-dir "build/$p" \
        --root "$root" --indirect "$root=$tick" --frame "$frame" --stack-max 100000 |
        grep "tick stack" || true
done
for p in pil-m4 pil-m3 pil-m0; do
    echo "--> $p (QEMU image, not budgeted):"
    arm-none-eabi-size "build/$p/bin/mc_pil.elf"
done
exit $status
