#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""tools/mutate.py - mutation testing of the project (issue 15).

Each mutant in tools/mutants.toml is one realistic bug: a file, an exact
anchor string, its replacement (and, if the anchor occurs more than once,
which occurrence, 1-based).  Each is applied alone to a scratch copy of the
tree (build/mutate/src, never the working tree), built incrementally in a
persistent scratch build dir (build/mutate/build, so a mutant costs
seconds), and judged by the CTest labels that should catch it.  A mutant is

  KILLED      a test of its labels failed (the table names the first)
  SURVIVED    every test of its labels passed: a gap in the tests
  EQUIV       marked equivalent in the list, with the reason (not run
              unless --run-equivalent; then KILLED means the mark is wrong)
  STALE       the anchor is not in the file any more: the list needs an
              update (a failure of the list, exit status 1)
  INVALID     the mutated tree does not build (a failure of the list)
  NO-TESTS    no test carries its labels yet (e.g. `port` before the
              stm32 port tests land): not judged, not counted

No C mutation framework is packaged in Debian (apt-cache search mutation
finds none for C/CMake), hence this small tool.  Python 3.11 stdlib only.

Exit status: 0 if no mutant survived and the list is neither stale nor
invalid, 1 otherwise, 2 on bad usage or if the unmutated tree fails its
own tests (then no verdict would mean anything).
"""
import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_LIST = os.path.join(ROOT, "tools", "mutants.toml")
# Never used to judge: PIL needs QEMU images of this tree, HIL depends on
# wall-clock scheduling of two processes (issue 15: fails 1 run in 3 here).
# socketcan: the emulated-Linux VM tests (minutes each, run by
# tools/check.d/45-socketcan.sh); the transport they test has its own
# `can` tests (transport_udp, test_hal_can_hil).
ALWAYS_EXCLUDED = ("pil", "hil", "socketcan")
# Labels of the slow tests (seconds each): a mutant runs them only after
# every quick test of its labels passed, so a kill costs seconds.
SLOW = ("equiv", "robust", "identify", "montecarlo")
# A test of the quick labels that took this long (seconds, CTest's own
# average in the scratch build's CTestCostData.txt, written by the
# baseline) runs after the other quick tests: CTest starts the costliest
# test first, so one 100 s CLI test would otherwise delay every kill.
HEAVY_S = 5.0


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def load_list(path):
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"mutate: {path}: {e}")
    muts = data.get("mutant", [])
    defaults = data.get("defaults", {})
    seen = set()
    for m in muts:
        for key, val in defaults.items():
            m.setdefault(key, val)
        for key in ("id", "file", "find", "replace", "labels", "class"):
            if key not in m:
                raise SystemExit(f"mutate: {path}: mutant {m.get('id', '?')} lacks '{key}'")
        if m["id"] in seen:
            raise SystemExit(f"mutate: {path}: duplicate id {m['id']}")
        if m["find"] == m["replace"]:
            raise SystemExit(f"mutate: {path}: {m['id']}: replacement equals the anchor")
        seen.add(m["id"])
    return muts


def tree_files():
    """Tracked and untracked-but-not-ignored files of the working tree."""
    out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"],
                         cwd=ROOT, check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p and os.path.isfile(os.path.join(ROOT, p))]


def sync_tree(src_dir):
    """Mirror the working tree into src_dir, rewriting only files whose
    content differs so that make rebuilds only what changed."""
    files = tree_files()
    wanted = set(files)
    changed = 0
    for rel in files:
        a = os.path.join(ROOT, rel)
        b = os.path.join(src_dir, rel)
        with open(a, "rb") as f:
            data = f.read()
        try:
            with open(b, "rb") as f:
                same = f.read() == data
        except OSError:
            same = False
        if not same:
            os.makedirs(os.path.dirname(b), exist_ok=True)
            with open(b, "wb") as f:
                f.write(data)
            shutil.copymode(a, b)
            changed += 1
    for dirpath, _dirs, names in os.walk(src_dir):
        for n in names:
            rel = os.path.relpath(os.path.join(dirpath, n), src_dir)
            if rel not in wanted:
                os.remove(os.path.join(dirpath, n))
    return changed


def host_cache_vars():
    with open(os.path.join(ROOT, "CMakePresets.json")) as f:
        presets = json.load(f)
    for p in presets["configurePresets"]:
        if p["name"] == "host":
            return p.get("cacheVariables", {})
    return {}


def run(cmd, cwd=None, timeout=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def configure(src_dir, bld_dir):
    if os.path.exists(os.path.join(bld_dir, "CMakeCache.txt")):
        return
    args = ["cmake", "-S", src_dir, "-B", bld_dir, "-G", "Unix Makefiles"]
    args += [f"-D{k}={v}" for k, v in host_cache_vars().items()]
    r = run(args)
    if r.returncode != 0:
        log(r.stdout + r.stderr)
        raise SystemExit("mutate: configuring the scratch build failed")


def build(bld_dir, jobs):
    r = run(["nice", "-n", "10", "cmake", "--build", bld_dir, "-j", str(jobs)], timeout=1800)
    return r.returncode == 0, r.stdout + r.stderr


def label_regex(labels):
    return "^(" + "|".join(re.escape(x) for x in labels) + ")$"


def heavy_tests(bld_dir):
    """Names of the tests whose recorded average cost is >= HEAVY_S."""
    p = os.path.join(bld_dir, "Testing", "Temporary", "CTestCostData.txt")
    names = []
    try:
        with open(p) as f:
            for ln in f:
                if ln.startswith("---"):
                    break
                parts = ln.split()
                if len(parts) == 3 and float(parts[2]) >= HEAVY_S:
                    names.append(parts[0])
    except (OSError, ValueError):
        return []
    return names


def name_regex(names):
    return "^(" + "|".join(re.escape(x) for x in names) + ")$"


def ctest_args(bld_dir, m, jobs, nice=True, stage=None, heavy=()):
    """stage None: every test of m's labels; "quick": those without a
    SLOW label (less the heavy ones, if given); "heavy": the heavy ones
    of those; "slow": those with a SLOW label (of m's labels)."""
    labels, exclude = list(m["labels"]), list(ALWAYS_EXCLUDED)
    if stage in ("quick", "heavy"):
        exclude += SLOW
    elif stage == "slow":
        labels = [lb for lb in labels if lb in SLOW]
    args = ["nice", "-n", "10"] if nice else []
    args += ["ctest", "--test-dir", bld_dir, "-L", label_regex(labels),
             "-LE", label_regex(exclude), "-j", str(jobs), "--timeout",
             str(m.get("timeout", 300))]
    if "tests" in m:
        args += ["-R", m["tests"]]
    elif stage == "quick" and heavy:
        args += ["-E", name_regex(heavy)]
    elif stage == "heavy":
        args += ["-R", name_regex(heavy)]
    return args


def count_tests(bld_dir, m):
    r = run(ctest_args(bld_dir, m, 1, nice=False) + ["-N"])
    mt = re.search(r"Total Tests:\s*(\d+)", r.stdout)
    return int(mt.group(1)) if mt else 0


def failed_tests(bld_dir):
    p = os.path.join(bld_dir, "Testing", "Temporary", "LastTestsFailed.log")
    try:
        with open(p) as f:
            return [ln.strip().split(":", 1)[-1] for ln in f if ln.strip()]
    except OSError:
        return []


def run_tests(bld_dir, m, jobs, stop_on_failure=True):
    """(exit status, failed test names): the quick stage, the heavy one,
    then (if they passed, or always without stop_on_failure) the slow one."""
    p = os.path.join(bld_dir, "Testing", "Temporary", "LastTestsFailed.log")
    rc_all, failed_all = 0, []
    heavy = [] if "tests" in m else heavy_tests(bld_dir)
    for stage in ("quick", "heavy", "slow"):
        if stage == "heavy" and not heavy:
            continue
        if stage == "slow" and not [lb for lb in m["labels"] if lb in SLOW]:
            break
        if os.path.exists(p):
            os.remove(p)
        args = ctest_args(bld_dir, m, jobs, stage=stage, heavy=heavy)
        if stop_on_failure:
            args.append("--stop-on-failure")
        r = run(args, timeout=3600)
        # "No tests were found" is not a failure of this stage.
        if r.returncode != 0 and "No tests were found" not in r.stdout + r.stderr:
            rc_all = r.returncode
            failed_all += failed_tests(bld_dir)
            if stop_on_failure:
                break
    return rc_all, failed_all


def find_occurrence(text, anchor, occ):
    """Offset of the occ-th (1-based) occurrence of anchor, or -1."""
    pos = -1
    for _ in range(occ):
        pos = text.find(anchor, pos + 1)
        if pos < 0:
            return -1
    return pos


def anchor_state(src_dir, m):
    """(offset, problem): problem is None, 'missing file', 'not found' or
    'ambiguous' (several occurrences and no occurrence index)."""
    path = os.path.join(src_dir, m["file"])
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return -1, "missing file", None
    n = text.count(m["find"])
    if "occurrence" in m:
        off = find_occurrence(text, m["find"], int(m["occurrence"]))
        return off, (None if off >= 0 else f"occurrence {m['occurrence']} not found"), text
    if n == 0:
        return -1, "not found", text
    if n > 1:
        return -1, f"ambiguous ({n} occurrences, no occurrence index)", text
    return text.find(m["find"]), None, text


def write_now(path, text):
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    now = time.time()
    os.utime(path, (now, now))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Mutant list format: see the head of tools/mutants.toml.")
    ap.add_argument("--list", default=DEFAULT_LIST, help="mutant list (TOML)")
    ap.add_argument("--only", help="comma-separated ids to run")
    ap.add_argument("--group", help="run only the mutants of this group (e.g. holdout)")
    ap.add_argument("--sample", type=int, metavar="N",
                    help="run N judgeable non-equivalent mutants chosen by --seed")
    ap.add_argument("--seed", help="hex seed of --sample (default: git HEAD hash)")
    ap.add_argument("--run-equivalent", action="store_true",
                    help="also run the mutants marked equivalent (each must survive)")
    ap.add_argument("--anchors-only", action="store_true",
                    help="only check that every anchor is found (no build)")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip the run of the unmutated tree's tests")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--workdir", default=os.path.join(ROOT, "build", "mutate"))
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    args = ap.parse_args()

    muts = load_list(args.list)
    src_dir = os.path.join(args.workdir, "src")
    bld_dir = os.path.join(args.workdir, "build")
    os.makedirs(src_dir, exist_ok=True)
    n_changed = sync_tree(src_dir)
    log(f"mutate: scratch tree {src_dir} ({n_changed} files refreshed)")

    if args.only:
        ids = args.only.split(",")
        unknown = [i for i in ids if i not in {m["id"] for m in muts}]
        if unknown:
            ap.error(f"unknown mutant id(s): {', '.join(unknown)}")
        muts = [m for m in muts if m["id"] in ids]

    if args.group:
        muts = [m for m in muts if m.get("group") == args.group]
        if not muts:
            ap.error(f"no mutant in group {args.group}")

    results = {}
    for m in muts:
        _off, prob, _t = anchor_state(src_dir, m)
        if prob is not None:
            results[m["id"]] = ("STALE", f"anchor {prob} in {m['file']}")
    if args.anchors_only:
        for m in muts:
            results.setdefault(m["id"], ("FOUND", ""))
        return report(muts, results, args)

    configure(src_dir, bld_dir)
    log("mutate: building the unmutated scratch tree")
    ok, out = build(bld_dir, args.jobs)
    if not ok:
        log(out[-4000:])
        log("mutate: the unmutated tree does not build")
        return 2

    def judgeable(m):
        return m["id"] not in results and count_tests(bld_dir, m) > 0

    if args.sample:
        stale = [m for m in muts if m["id"] in results]  # shown, and they fail the run
        # The check.sh sample draws from what the suite is known to kill:
        # a mutant marked open_gap (a known survivor, its gap named) is run
        # by the full list and counted there, never sampled.
        pool = [m for m in muts
                if "equivalent" not in m and "open_gap" not in m and judgeable(m)]
        seed = args.seed or run(["git", "rev-parse", "HEAD"], cwd=ROOT).stdout.strip() or "0"
        rng = random.Random(int(seed, 16))
        muts = rng.sample(pool, min(args.sample, len(pool))) + stale
        log(f"mutate: sample of {len(muts) - len(stale)} chosen by seed {seed[:12]}: "
            + ", ".join(m["id"] for m in muts if m not in stale))

    todo = [m for m in muts if m["id"] not in results and
            ("equivalent" not in m or args.run_equivalent)]
    for m in muts:
        if "equivalent" in m and m["id"] not in results and not args.run_equivalent:
            results[m["id"]] = ("EQUIV", m["equivalent"])
    for m in todo:
        if count_tests(bld_dir, m) == 0:
            results[m["id"]] = ("NO-TESTS", "no test has label(s) " + ",".join(m["labels"]))
    todo = [m for m in todo if m["id"] not in results]

    if todo and not args.no_baseline:
        labels = sorted({lb for m in todo for lb in m["labels"]})
        log(f"mutate: baseline: the unmutated tree's tests ({', '.join(labels)})")
        rc, failed = run_tests(bld_dir, {"labels": labels}, args.jobs, False)
        if rc != 0:
            log(f"mutate: the unmutated tree fails {', '.join(failed) or 'its tests'}: "
                "no mutant verdict would mean anything")
            return 2

    t_all = time.time()
    for k, m in enumerate(todo, 1):
        t0 = time.time()
        path = os.path.join(src_dir, m["file"])
        off, prob, text = anchor_state(src_dir, m)
        if prob is not None:  # cannot happen after the check above
            results[m["id"]] = ("STALE", prob)
            continue
        mutated = text[:off] + m["replace"] + text[off + len(m["find"]):]
        write_now(path, mutated)
        try:
            ok, out = build(bld_dir, args.jobs)
            if not ok:
                errs = [ln for ln in out.splitlines() if "error" in ln]
                results[m["id"]] = ("INVALID", (errs[0] if errs else "build failed")[:100])
            else:
                rc, failed = run_tests(bld_dir, m, args.jobs)
                if rc == 0:
                    results[m["id"]] = ("SURVIVED", "")
                else:
                    results[m["id"]] = ("KILLED", failed[0] if failed else f"ctest exit {rc}")
        finally:
            # A fresh mtime so make rebuilds the restored file's objects.
            write_now(path, text)
        st, why = results[m["id"]]
        if "equivalent" in m and st == "KILLED":
            results[m["id"]] = ("NOT-EQUIV", f"marked equivalent but killed by {why}")
        elif "equivalent" in m and st == "SURVIVED":
            results[m["id"]] = ("EQUIV", m["equivalent"] + " (confirmed: survived)")
        log(f"[{k}/{len(todo)}] {m['id']}: {results[m['id']][0]} {results[m['id']][1]} "
            f"({time.time() - t0:.0f} s)")
    if todo:
        log(f"mutate: {len(todo)} mutants in {time.time() - t_all:.0f} s")
        build(bld_dir, args.jobs)  # leave the scratch build matching the tree
    return report(muts, results, args)


def report(muts, results, args):
    w_id = max([len(m["id"]) for m in muts] + [6])
    w_f = max([len(m["file"]) for m in muts] + [4])
    print(f"{'mutant':<{w_id}}  {'file':<{w_f}}  {'class':<20}  {'result':<9}  killed by / why")
    for m in muts:
        st, why = results.get(m["id"], ("-", ""))
        print(f"{m['id']:<{w_id}}  {m['file']:<{w_f}}  {m['class']:<20}  {st:<9}  {why}")
    counts = {}
    for st, _w in results.values():
        counts[st] = counts.get(st, 0) + 1
    bad_list = counts.get("STALE", 0) + counts.get("INVALID", 0) + counts.get("NOT-EQUIV", 0)
    if counts.get("NO-TESTS"):
        print(f"not judged: {counts['NO-TESTS']} (no test carries their labels yet)")
    if bad_list:
        print(f"list failures: {counts.get('STALE', 0)} stale, {counts.get('INVALID', 0)} "
              f"invalid, {counts.get('NOT-EQUIV', 0)} wrongly marked equivalent: "
              "update tools/mutants.toml")
    if counts.get("EQUIV"):
        print(f"equivalent (kept, not counted): {counts['EQUIV']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({m["id"]: {"file": m["file"], "class": m["class"],
                                 "result": results.get(m["id"], ("-", ""))[0],
                                 "detail": results.get(m["id"], ("-", ""))[1]} for m in muts},
                      f, indent=1)
    if args.anchors_only:
        print(f"anchors: {len(muts) - counts.get('STALE', 0)} of {len(muts)} found")
        return 1 if counts.get("STALE") else 0
    killed = counts.get("KILLED", 0)
    n = killed + counts.get("SURVIVED", 0)
    pct = 100.0 * killed / n if n else 100.0
    print(f"kill rate: {killed} of {n} non-equivalent mutants killed ({pct:.1f} %)")
    return 1 if (counts.get("SURVIVED", 0) or bad_list) else 0


if __name__ == "__main__":
    # A kill (SIGTERM) still restores the mutated scratch file (finally).
    import signal
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    sys.exit(main())
