#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""tools/arrows.py [--self-test] [ROOT] - the folders' dependency arrows run one way.

    firmware/core <- firmware/can <- firmware/app <- hal/<port>   (code)
    firmware/core <- hal                                          (MC_ASSERT hook)

An arrow "A <- B" means B may include A, never the other way. Checked:
  - every `#include "X"` of a C source or header under a checked folder: X is
    resolved as the compiler would find it (the includer's folder first, then
    any folder of the tree that holds a file of that name); it must not come
    from one of the folder's forbidden folders. A name that exists both in an
    allowed and a forbidden folder is ambiguous and refused too;
  - every library a hal/ CMakeLists.txt links with target_link_libraries must
    not be defined (add_library) in a forbidden folder (firmware images built
    in hal/<port> by mc_add_image combine app and port and are not checked).
Exit 1 with one line per violation. --self-test builds a small tree with one
violation of each kind and exits 1 unless both are found.
"""
import os
import re
import sys
import tempfile

# folder -> folders it must not depend on
FORBIDDEN = {
    "hal": ("firmware/can", "firmware/app", "host_sim", "tests", "tools"),
    "firmware/core": ("hal", "firmware/app", "firmware/can", "host_sim", "tests", "tools"),
    "firmware/can": ("firmware/app", "host_sim", "tests", "tools"),
    "firmware/app": ("host_sim", "tests", "tools"),
}
SKIP_DIRS = {".git", "build"}
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
ADD_LIB_RE = re.compile(r"add_library\(\s*([A-Za-z0-9_.-]+)([^)]*)\)", re.S)
ROOT_VARS = ("${PROJECT_SOURCE_DIR}/", "${CMAKE_SOURCE_DIR}/")
LINK_RE = re.compile(r"target_link_libraries\(([^)]*)\)", re.S)
KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE"}


def under(path, folder):
    return path == folder or path.startswith(folder + "/")


def walk(root):
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS)
        for f in sorted(files):
            yield os.path.relpath(os.path.join(d, f), root).replace(os.sep, "/")


def rule_for(path):
    for folder in sorted(FORBIDDEN, key=len, reverse=True):
        if under(path, folder):
            return folder, FORBIDDEN[folder]
    return None, ()


def check(root):
    files = list(walk(root))
    by_name = {}
    for f in files:
        by_name.setdefault(os.path.basename(f), []).append(f)
    bad = []
    n_inc = 0
    for f in files:
        if not f.endswith((".c", ".h")):
            continue
        folder, forbidden = rule_for(f)
        if folder is None:
            continue
        with open(os.path.join(root, f), errors="replace") as fh:
            text = fh.read()
        for m in INCLUDE_RE.finditer(text):
            n_inc += 1
            inc = m.group(1)
            line = text.count("\n", 0, m.start()) + 1
            local = os.path.normpath(os.path.join(os.path.dirname(f), inc)).replace(os.sep, "/")
            if local in files:
                cands = [local]
            else:
                cands = [c for c in by_name.get(os.path.basename(inc), []) if c.endswith(inc)]
            hits = [c for c in cands if any(under(c, x) for x in forbidden)]
            if hits and len(hits) == len(cands):
                bad.append("%s:%d: includes %s from %s (%s must not depend on it)"
                           % (f, line, inc, hits[0], folder))
            elif hits:
                bad.append("%s:%d: %s is ambiguous: %s (one of them in a folder %s must "
                           "not depend on)" % (f, line, inc, ", ".join(cands), folder))
    # A library's home: the folder of its first source (firmware/CMakeLists.txt
    # defines mc_can from can/mc_can.c: its home is firmware/can).
    libs = {}
    for f in files:
        if os.path.basename(f) != "CMakeLists.txt" and not f.endswith(".cmake"):
            continue
        with open(os.path.join(root, f), errors="replace") as fh:
            for name, args in ADD_LIB_RE.findall(fh.read()):
                home = os.path.dirname(f)
                for w in args.split():
                    if w.endswith(".c"):
                        w = w.replace("${CMAKE_CURRENT_SOURCE_DIR}/", "")
                        for v in ROOT_VARS:
                            if w.startswith(v):
                                w = "/" + w[len(v):]
                        path = w[1:] if w.startswith("/") else os.path.join(home, w)
                        home = os.path.dirname(os.path.normpath(path)).replace(os.sep, "/")
                        break
                libs[name] = home
    n_link = 0
    for f in files:
        if os.path.basename(f) != "CMakeLists.txt" or not under(f, "hal"):
            continue
        with open(os.path.join(root, f), errors="replace") as fh:
            text = fh.read()
        for m in LINK_RE.finditer(text):
            words = m.group(1).split()
            for lib in words[1:]:
                if lib in KEYWORDS or lib not in libs:
                    continue
                n_link += 1
                home = libs[lib]
                if any(under(home, x) for x in FORBIDDEN["hal"]):
                    line = text.count("\n", 0, m.start()) + 1
                    bad.append("%s:%d: %s links %s, defined in %s (hal must not depend on it)"
                               % (f, line, words[0], lib, home))
    return bad, n_inc, n_link


def self_test():
    with tempfile.TemporaryDirectory() as t:
        for path, text in {
            "firmware/can/mc_can.h": "/* protocol */\n",
            "firmware/CMakeLists.txt": "add_library(mc_can STATIC can/mc_can.c)\n",
            "hal/include/hal.h": "/* hal */\n",
            "hal/x/port.c": '#include "hal.h"\n#include "mc_can.h"\n',
            "hal/x/CMakeLists.txt": "target_link_libraries(hal_port PUBLIC hal_api mc_can)\n",
        }.items():
            os.makedirs(os.path.join(t, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(t, path), "w") as fh:
                fh.write(text)
        bad, _, _ = check(t)
    inc = any("hal/x/port.c:2: includes mc_can.h" in b for b in bad)
    link = any("links mc_can" in b for b in bad)
    if len(bad) != 2 or not inc or not link:
        print("arrows: self-test FAILED, found:", bad)
        return 1
    print("arrows: self-test passed (an include and a link of firmware/can from hal/ refused)")
    return 0


def main(argv):
    if "--self-test" in argv:
        if self_test() != 0:
            return 1
        argv = [a for a in argv if a != "--self-test"]
    root = argv[0] if argv else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    bad, n_inc, n_link = check(root)
    for b in bad:
        print(b)
    print("arrows: %d includes and %d hal/ links checked, %d against the arrows"
          % (n_inc, n_link, len(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
