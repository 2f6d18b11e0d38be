#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""pil_profile.py - where the instructions of the control tick go, per function.

  pil_profile.py --machine mps2-an386 --image mc_pil.elf [--duration 2] [--root mc_drive_tick]
                 [--controller paper|robust|pid] [--traj move|sine] [--m0-cycles]
                 [--worst N]

Finds every function reachable from ROOT in the image's call graph (the
same disassembly walk as fw_budget.py), runs the PIL image in QEMU with one
instruction per translation block (-singlestep) and the execution log
(-d exec,nochain) restricted to those functions (-dfilter), and counts the
executed instructions per function. Divided by the number of ticks this is
the mean cost per tick of each function, an independent cross-check of the
SysTick-timed figures of `bench=1`. Only what runs between an entry of
ROOT and its return counts: the functions outside the tick that call into
its call tree (the PIL observer's own reference, mc_traj_step ->
mc_traj_ref; set-up code) are traced as markers that the tick has
returned (before 2026-12-15 the observer's reference was counted as the
tick's, ~80 instructions a tick on the M4F).

--worst N: also prints the N ticks with the most instructions (tick index
from the first entry of ROOT, instructions, and the per-function split of
that tick), to find which ticks make the maximum of `bench=1`.

--m0-cycles (ARMv6-M images): also turns the executed instruction stream
into Cortex-M0 cycles with the timings of the Cortex-M0 Technical Reference
Manual (r0p0, table 3-1 "Cortex-M0 instruction summary"): data processing
1; LDR*/STR* 2; LDM/STM/PUSH/POP 1+N; POP with PC 4+N; B<cond> 3 taken, 1
not taken (taken = the next executed address is not the following
instruction); B, BX, BLX, MOV/ADD to PC 3; BL 4; MRS/MSR/DMB/DSB/ISB 4;
MULS 1 (the fast multiplier) or 32 (the small one), both printed. Zero
wait states (no flash wait states, no bus contention): a lower bound for a
part whose flash needs wait states. Per tick (from one entry of ROOT to
the next) it prints mean and max cycles and the time at 48 MHz and at
16 MHz (the nRF51's clock).
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile
import re
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fw_budget  # noqa: E402


def reachable(funcs, root):
    seen, todo = set(), [root]
    while todo:
        f = todo.pop()
        if f in seen or f not in funcs:
            continue
        seen.add(f)
        todo.extend(funcs[f]["calls"])
    return seen


COND = {"eq", "ne", "cs", "cc", "hs", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt",
        "gt", "le"}


def m0_instr_table(image, objdump):
    """address -> (base cycles, kind, size) from the image's disassembly."""
    table = {}
    for line in fw_budget.run([objdump, "-d", "--no-show-raw-insn", image]).splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if not m:
            continue
        addr = int(m.group(1), 16)
        mn = m.group(2).split(".")[0].lower()
        ops = m.group(3).split(";")[0].split("@")[0]
        nregs = 0
        if "{" in ops:
            inside = ops[ops.index("{") + 1:ops.index("}")] if "}" in ops else ""
            for part in inside.split(","):
                part = part.strip()
                if "-" in part:
                    a, b = part.split("-")
                    nregs += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
                elif part:
                    nregs += 1
        kind = "other"
        if mn in ("muls", "mul"):
            cyc, kind = 1, "mul"
        elif mn.startswith(("ldr", "str")):
            cyc = 2
        elif mn in ("ldm", "ldmia", "stm", "stmia", "push"):
            cyc = 1 + nregs
        elif mn == "pop":
            cyc = (4 + nregs - 1) if "pc" in ops else 1 + nregs
        elif mn == "bl":
            cyc = 4
        elif mn in ("b", "bx", "blx"):
            cyc = 3
        elif mn.startswith("b") and mn[1:] in COND:
            cyc, kind = 1, "bcond"
        elif mn in ("mov", "add") and ops.strip().startswith("pc"):
            cyc = 3
        elif mn in ("mrs", "msr", "dmb", "dsb", "isb"):
            cyc = 4
        else:
            cyc = 1
        table[addr] = [cyc, kind, 2]
    # sizes from the address of the next instruction (16- or 32-bit)
    addrs = sorted(table)
    for a, b in zip(addrs, addrs[1:]):
        table[a][2] = b - a if (b - a) in (2, 4) else 2
    return table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--duration", default="2")
    ap.add_argument("--delta", default="1")
    ap.add_argument("--root", default="mc_drive_tick")
    ap.add_argument("--controller", default="paper", choices=["paper", "robust", "pid"])
    ap.add_argument("--traj", default="move", choices=["move", "sine"])
    ap.add_argument("--prefix", default="arm-none-eabi-")
    ap.add_argument("--m0-cycles", action="store_true",
                    help="estimate Cortex-M0 cycles per tick (ARMv6-M images)")
    ap.add_argument("--worst", type=int, default=0, metavar="N",
                    help="print the N ticks with the most instructions, split per function")
    a = ap.parse_args()

    funcs = fw_budget.parse_disasm(a.image, a.prefix + "objdump")
    keep = reachable(funcs, a.root)
    # Functions outside the tick that call into it (the PIL observer's own
    # reference, mc_traj_step -> mc_traj_ref): traced too, as markers that
    # the tick has returned, so what they call is not counted as the tick's.
    marker = {f for f, v in funcs.items() if f not in keep and (v["calls"] & keep)}
    ranges, owner = [], []
    for line in fw_budget.run([a.prefix + "nm", "-S", "--defined-only", a.image]).splitlines():
        p = line.split()
        if len(p) == 4 and (p[3] in keep or p[3] in marker) and p[2] in "tTW":
            start, size = int(p[0], 16) & ~1, int(p[1], 16)
            ranges.append(f"0x{start:x}+0x{size:x}")
            owner.append((start, start + size, p[3]))
    owner.sort()

    counts = collections.Counter()
    m0 = m0_instr_table(a.image, a.prefix + "objdump") if a.m0_cycles else None
    root_start = [o[0] for o in owner if o[2] == a.root]
    root_start = root_start[0] if root_start else None
    # per tick: [instructions, cycles with MULS = 1, MULS executed]
    ticks_cyc = []
    # per tick (--worst): Counter of instructions per function
    ticks_fn = []
    with tempfile.TemporaryDirectory() as tmp:
        fifo = os.path.join(tmp, "exec.log")
        os.mkfifo(fifo)
        cmd = [a.qemu, "-M", a.machine, "-nographic", "-monitor", "none", "-serial", "none",
               "-icount", "shift=0,sleep=off", "-singlestep", "-d", "exec,nochain", "-dfilter", ",".join(ranges), "-D", fifo,
               "-semihosting-config",
               f"enable=on,target=native,arg=pil,arg=delta={a.delta},arg=duration={a.duration}"
               + f",arg=traj={a.traj}"
               + (f",arg=ctrl={a.controller}" if a.controller != "paper" else "")
               + (",arg=bench=1" if os.environ.get("PIL_PROFILE_BENCH") else ""),
               "-kernel", a.image]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        result = {}

        def reader():
            result["out"] = proc.communicate()

        t = threading.Thread(target=reader)
        t.start()
        import bisect
        starts = [o[0] for o in owner]
        prev = None
        inside = False
        with open(fifo) as f:
            for line in f:
                if not line.startswith("Trace"):
                    continue
                pc = int(line.split("[", 1)[1].split("/", 2)[1], 16)
                i = bisect.bisect_right(starts, pc) - 1
                if pc == root_start:
                    inside = True
                if i >= 0 and pc < owner[i][1] and owner[i][2] in marker:
                    inside = False
                    continue
                if not inside:
                    continue
                if i >= 0 and pc < owner[i][1]:
                    counts[owner[i][2]] += 1
                    if a.worst > 0:
                        if pc == root_start:
                            ticks_fn.append(collections.Counter())
                        if ticks_fn:
                            ticks_fn[-1][owner[i][2]] += 1
                if m0 is not None:
                    if prev is not None and ticks_cyc:
                        cyc, kind, size = m0.get(prev, (1, "other", 2))
                        if kind == "bcond" and pc != prev + size:
                            cyc = 3
                        cur = ticks_cyc[-1]
                        cur[0] += 1
                        cur[1] += cyc
                        cur[2] += 1 if kind == "mul" else 0
                    if pc == root_start:
                        ticks_cyc.append([0, 0, 0])
                    prev = pc
        t.join()
    out, err = result["out"]
    js = [ln for ln in (out + err).splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not js:
        print(out, err)
        return 1
    ticks = json.loads(js[-1])["ticks"]
    total = sum(counts.values())
    print(f"{os.path.basename(os.path.dirname(os.path.dirname(a.image)))} on {a.machine}: "
          f"{ticks} ticks, {total / ticks:.1f} instructions per tick (mean) in "
          f"{a.root} and its callees ({a.controller}, {a.traj})")
    for fn, n in counts.most_common():
        print(f"    {n / ticks:8.1f}  {100.0 * n / total:5.1f} %  {fn}")
    if a.worst > 0 and ticks_fn:
        order = sorted(range(len(ticks_fn)), key=lambda k: -sum(ticks_fn[k].values()))
        print(f"the {min(a.worst, len(order))} ticks with the most instructions (tick index from "
              f"the first {a.root}):")
        for k in order[:a.worst]:
            split = ", ".join(f"{fn} {n}" for fn, n in ticks_fn[k].most_common())
            print(f"    tick {k:6d}: {sum(ticks_fn[k].values()):6d}  ({split})")
    if m0 is not None and ticks_cyc:
        # an instruction is counted when the next traced one shows whether
        # it branched, so the last tick's final return is not counted.
        n = len(ticks_cyc)
        worst = max(ticks_cyc, key=lambda t: t[1])
        mean_i = sum(t[0] for t in ticks_cyc) / n
        mean_c = sum(t[1] for t in ticks_cyc) / n
        mean_m = sum(t[2] for t in ticks_cyc) / n
        worst_small = max(t[1] + 31 * t[2] for t in ticks_cyc)
        print(f"Cortex-M0 cycles per tick (TRM table 3-1, zero wait states), {n} ticks:")
        print(f"    fast multiplier (MULS 1): mean {mean_c:.0f} (CPI {mean_c / mean_i:.2f}), "
              f"max {worst[1]} = {worst[1] / 48.0:.1f} us at 48 MHz, "
              f"{worst[1] / 16.0:.1f} us at 16 MHz")
        print(f"    small multiplier (MULS 32): mean {mean_c + 31 * mean_m:.0f}, max {worst_small} = "
              f"{worst_small / 48.0:.1f} us at 48 MHz, {worst_small / 16.0:.1f} us at 16 MHz")
        print(f"    MULS per tick: mean {mean_m:.1f}, in the max-cycle tick {worst[2]}; "
              f"instructions in that tick {worst[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
