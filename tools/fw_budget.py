#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""fw_budget.py - size, heap/stdio and tick-stack budget of one firmware image.

  fw_budget.py --elf IMG.elf --build-dir DIR --root ISR [--indirect ISR=FN ...]
               [--frame BYTES] [--flash-max B] [--ram-max B] [--stack-max B]
               [--region NAME=ORIGIN:MAX ...] [--report]

Flash = text + data and RAM = data + bss from arm-none-eabi-size (bss holds
the reserved main stack, see hal/cortex_m/cm_sections.ld). --region adds a
budget per flash region: the loaded bytes (objdump -h: CONTENTS + LOAD, by
load address) of the sections that start in [ORIGIN, ORIGIN + MAX) must
not exceed MAX, and every loaded section must start in one of the regions (an image in
several non-adjacent regions, stm32f446re.ld: sectors 0-1 and sector 4).

Tick stack: the call graph comes from the disassembly of the linked image
(objdump -d: every bl/b to the start of another function, so library code
such as libgcc's soft-float helpers and libm is included); each function's
frame comes from gcc's -fstack-usage file (.su, found under DIR) and, for
library functions built without it, from the sum of every stack decrement
in its body (push/stmdb/vpush/sub sp; conservative). The worst path from ROOT is summed, plus FRAME bytes for the
exception entry (8 words, or 26 with the FP context, + 4 alignment).
An indirect call (blx/bx through a register) on the path fails the check
unless --indirect names its targets; recursion and dynamic stack fail too.
Exit status: 0 within budget, 1 over budget or unanalysable, 2 usage.
"""
import argparse
import bisect
import glob
import os
import re
import subprocess
import sys

FORBIDDEN_EXACT = {
    "malloc", "free", "calloc", "realloc", "_malloc_r", "_free_r", "_calloc_r",
    "_realloc_r", "sbrk", "_sbrk", "_sbrk_r", "puts", "fputs", "fwrite", "putchar",
    "fputc", "_write", "_write_r", "__sinit", "__sfp", "fopen", "fclose", "fflush",
    "_fflush_r", "scanf", "sscanf", "_puts_r", "__swsetup_r", "__smakebuf_r",
}
FORBIDDEN_SUBSTR = ("printf", "malloc", "sbrk", "scanf")

FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
REGLIST_RE = re.compile(r"\{([^}]*)\}")


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def count_regs(reglist, dbl):
    n = 0
    for part in reglist.split(","):
        part = part.strip()
        if not part:
            continue
        if "-" in part:
            a, b = part.split("-")
            n += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
        else:
            n += 1
    return n * (8 if dbl else 4)


BRANCH_RE = re.compile(r"^(b|bl|blx|bx|cbz|cbnz|b(?:eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al))$")
TARGET_ANY_RE = re.compile(r"\b([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")


def parse_disasm(elf, objdump):
    """Per function: callees, indirect calls, summed stack decrements."""
    funcs = {}
    starts = []
    cur = None
    for line in run([objdump, "-d", "--no-show-raw-insn", elf]).splitlines():
        m = FUNC_RE.match(line)
        if m:
            cur = {"name": m.group(2), "calls": set(), "indirect": False,
                   "prologue": 0, "dyn": False, "targets": set()}
            funcs[cur["name"]] = cur
            starts.append((int(m.group(1), 16), cur["name"]))
            continue
        if cur is None:
            continue
        m = re.match(r"^\s*[0-9a-f]+:\s+(\S+)\s*(.*)$", line)
        if not m:
            continue
        op, args = m.group(1), m.group(2)
        base = op.split(".")[0]
        # Library code is often shrink-wrapped (the push comes after an early
        # return test), so every stack decrement in the body is summed: an
        # over-estimate when several paths push, never an under-estimate.
        if base in ("push", "stmdb", "stmfd") and ("sp!" in args or base == "push"):
            rl = REGLIST_RE.search(args)
            if rl:
                cur["prologue"] += count_regs(rl.group(1), False)
        elif base == "vpush" or (base == "vstmdb" and "sp!" in args):
            rl = REGLIST_RE.search(args)
            if rl:
                cur["prologue"] += count_regs(rl.group(1), rl.group(1).strip().startswith("d"))
        elif base in ("sub", "subw") and re.match(r"sp,\s*(sp,\s*)?#", args):
            cur["prologue"] += int(args.split("#")[1].split()[0], 0)
        elif base in ("sub", "subw") and args.startswith("sp,"):
            cur["dyn"] = True  # sp moved by a register: unbounded
        if not BRANCH_RE.match(base):
            # "mov pc, rN" / "ldr pc, [...]" are the jump tables of switch
            # statements inside one function (libgcc on Armv6-M), not calls.
            continue
        t = TARGET_ANY_RE.search(args)
        if t is None:
            if base in ("blx", "bx") and args.strip() != "lr":
                cur["indirect"] = True
            continue
        # A branch into another function (also at an offset: libgcc has
        # several entry points per body) is a call or a tail call. The
        # target is resolved by address below: objdump may name it after an
        # absolute symbol (the linker script's _stack_size = 0x800) that
        # happens to precede it.
        cur["targets"].add(int(t.group(1), 16))
    starts.sort()
    addrs = [a for a, _ in starts]
    for f in funcs.values():
        for t in f.pop("targets"):
            i = bisect.bisect_right(addrs, t) - 1
            if i >= 0 and starts[i][1] != f["name"]:
                f["calls"].add(starts[i][1])
    return funcs


def parse_su(build_dir):
    su = {}
    dynamic = set()
    for path in glob.glob(os.path.join(build_dir, "**", "*.su"), recursive=True):
        if "CompilerId" in path:
            continue
        with open(path) as f:
            for line in f:
                parts = line.rstrip("\n").split("\t")
                if len(parts) < 3:
                    continue
                name = parts[0].rsplit(":", 1)[-1]
                size = int(parts[1])
                if "dynamic" in parts[2] and "bounded" not in parts[2]:
                    dynamic.add(name)
                su[name] = max(size, su.get(name, 0))
    return su, dynamic


def worst_path(root, funcs, su, dynamic, indirect, errors):
    memo = {}

    def frame(name):
        if name in su:
            return su[name], "su"
        f = funcs.get(name)
        if f is None:
            return 0, "?"
        if f["dyn"]:
            errors.append(f"{name}: stack pointer moved by a register (dynamic)")
        return f["prologue"], "disasm"

    def visit(name, stack):
        if name in stack:
            errors.append("recursion: " + " -> ".join(stack + [name]))
            return 0, [name]
        if name in memo:
            return memo[name]
        f = funcs.get(name)
        if f is None:
            errors.append(f"{name}: called but not found in the image")
            return 0, [name]
        if name in dynamic:
            errors.append(f"{name}: dynamic stack usage (.su)")
        callees = set(f["calls"])
        if f["indirect"]:
            if name in indirect:
                callees |= set(indirect[name])
            else:
                errors.append(f"{name}: indirect call with no --indirect target")
        own, _ = frame(name)
        best, best_path = 0, []
        for c in sorted(callees):
            d, p = visit(c, stack + [name])
            if d > best:
                best, best_path = d, p
        memo[name] = (own + best, [name] + best_path)
        return memo[name]

    total, path = visit(root, [])
    detail = [(n, frame(n)[0], frame(n)[1]) for n in path]
    return total, detail


def loaded_sections(elf, objdump):
    """(name, load address, size) of every section with CONTENTS and LOAD."""
    out = []
    for line in run([objdump, "-h", "-w", elf]).splitlines():
        p = line.split(None, 7)
        if len(p) == 8 and p[0].isdigit() and "LOAD" in p[7] and "CONTENTS" in p[7]:
            size, lma = int(p[2], 16), int(p[4], 16)
            if size:
                out.append((p[1], lma, size))
    return out


def check_regions(elf, objdump, specs, name):
    regions = []
    for spec in specs:
        rname, rest = spec.split("=", 1)
        org, mx = (int(v, 0) for v in rest.split(":"))
        regions.append([rname, org, mx, 0])
    fail = []
    for sec, lma, size in loaded_sections(elf, objdump):
        for r in regions:
            if r[1] <= lma < r[1] + r[2]:  # by its start: an overflow counts here
                r[3] += size
                break
        else:
            fail.append(f"section {sec} ({size} B at 0x{lma:08x}) starts in no budgeted region")
    for rname, org, mx, used in regions:
        print(f"{name}: region {rname} at 0x{org:08x}: {used} B / {mx}")
        if used > mx:
            fail.append(f"region {rname} {used} B > {mx} B")
    return fail


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--indirect", action="append", default=[],
                    help="FN=TARGET[,TARGET]: targets of FN's indirect call")
    ap.add_argument("--prune", action="append", default=[],
                    help="FN=CALLEE: a call the caller's argument range rules out "
                         "(give the reason in the calling script)")
    ap.add_argument("--frame", type=int, default=0, help="exception entry bytes")
    ap.add_argument("--flash-max", type=int, default=32 * 1024)
    ap.add_argument("--ram-max", type=int, default=8 * 1024)
    ap.add_argument("--stack-max", type=int, default=512)
    ap.add_argument("--region", action="append", default=[],
                    help="NAME=ORIGIN:MAX: flash region budget (bytes loaded at "
                         "load addresses in [ORIGIN, ORIGIN+MAX))")
    ap.add_argument("--prefix", default="arm-none-eabi-")
    a = ap.parse_args()

    name = os.path.basename(a.elf)
    fail = []
    out = run([a.prefix + "size", a.elf]).splitlines()[1].split()
    text, data, bss = int(out[0]), int(out[1]), int(out[2])
    flash, ram = text + data, data + bss

    bad = []
    for line in run([a.prefix + "nm", "--defined-only", a.elf]).splitlines():
        parts = line.split()
        if len(parts) < 3:
            continue
        sym = parts[2]
        if sym in FORBIDDEN_EXACT or any(s in sym for s in FORBIDDEN_SUBSTR):
            bad.append(sym)
    if bad:
        fail.append("heap/stdio symbols linked: " + ", ".join(sorted(set(bad))))

    indirect = {}
    for spec in a.indirect:
        k, v = spec.split("=", 1)
        indirect.setdefault(k, []).extend(v.split(","))
    funcs = parse_disasm(a.elf, a.prefix + "objdump")
    for spec in a.prune:
        k, v = spec.split("=", 1)
        if k in funcs:
            funcs[k]["calls"].discard(v)
            print(f"{name}: pruned call {k} -> {v} (documented unreachable)")
    su, dynamic = parse_su(a.build_dir)
    errors = []
    if a.root not in funcs:
        errors.append(f"root {a.root} not in the image")
        stack, detail = 0, []
    else:
        stack, detail = worst_path(a.root, funcs, su, dynamic, indirect, errors)
    stack_total = stack + a.frame
    fail += errors

    print(f"{name}: flash {flash} B (text {text} + data {data}) / {a.flash_max}, "
          f"RAM {ram} B (data {data} + bss {bss}, incl. reserved stack) / {a.ram_max}")
    print(f"{name}: tick stack {stack_total} B / {a.stack_max} "
          f"(exception frame {a.frame} + worst call path {stack}):")
    for fn, b, src in detail:
        print(f"    {b:5d} B  {fn}  [{src}]")
    if flash > a.flash_max:
        fail.append(f"flash {flash} B > {a.flash_max} B")
    if a.region:
        fail += check_regions(a.elf, a.prefix + "objdump", a.region, name)
    if ram > a.ram_max:
        fail.append(f"RAM {ram} B > {a.ram_max} B")
    if stack_total > a.stack_max:
        fail.append(f"tick stack {stack_total} B > {a.stack_max} B")
    for msg in fail:
        print(f"{name}: BUDGET FAIL: {msg}")
    if not fail:
        print(f"{name}: budgets OK (no heap or stdio symbol linked)")
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main())
