#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""SocketCAN cases on a real kernel CAN stack (tests/socketcan/README.md).

    vm.py run   --bindir BIN --out DIR   run every case; results in DIR/results
    vm.py check CASE --out DIR           CTest case: CASE's result (fails if absent)

Where this kernel has AF_CAN and vcan (and we are root), the cases run
natively on vcan interfaces. Otherwise they run in an emulated Linux built
here from Debian packages only: qemu-system-x86 (qemu-system-x86_64, TCG),
linux-image-amd64 (kernel and the modules can-dev, can, can-raw, vcan,
sch_netem), busybox-static, can-utils (candump), python3-can (and numpy,
iproute2's tc, the C libraries the binaries need, as ldd lists them), plus
the project's own binaries and scripts. The initramfs is cached under DIR
(rebuilt when an input changes). Results come back over the serial console
as a base64 tar between two marker lines.

MC_SOCKETCAN_STRICT=1 (tools/check.d/45-socketcan.sh): a case that cannot
run is a failure, never a skip. Otherwise (a developer's plain ctest) a
missing package gives exit 77 (skipped) with the reason.
"""
import argparse
import base64
import glob
import hashlib
import io
import json
import os
import shutil
import socket
import stat
import subprocess
import sys
import tarfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CASES = ["transport", "hil", "candump", "mcdrive", "identify"]
MODULES = ["can-dev", "can", "can-raw", "vcan", "sch_netem"]
PKGS = ["qemu-system-x86", "linux-image-amd64", "busybox-static", "can-utils", "python3-can",
        "python3-numpy", "iproute2", "cpio"]
BIN_NAMES = ["virtual_drive", "host_sim", "test_socketcan_tp", "test_mc_tp"]
TOOLS = ["/usr/bin/candump", "/usr/bin/cangen", "/usr/sbin/tc"]
PY_SKIP = {"test", "idlelib", "tkinter", "turtledemo", "ensurepip", "lib2to3", "pydoc_data",
           "distutils", "site-packages", "dist-packages", "venv"}
PY_DIST = ["can", "wrapt", "typing_extensions.py", "numpy", "packaging", "pkg_resources"]
BEGIN, END = "==MC-RESULTS-BEGIN==", "==MC-RESULTS-END=="
# A watchdog for a hung VM, not a measure: the emulated machine (TCG, two
# vCPUs) slows with the host's load; with both host cores busy its identify
# case alone took 400 s (python-can keeps less telemetry, identify runs its
# bounded extra cycles), about 2.5 x the idle run.
VM_TIMEOUT_S = int(os.environ.get("MC_SOCKETCAN_VM_TIMEOUT", "1080"))
STRICT = os.environ.get("MC_SOCKETCAN_STRICT") == "1"


class Skip(Exception):
    pass


def log(msg):
    print("socketcan: " + msg, flush=True)


# --- where the cases can run ----------------------------------------------------------------
def native_vcan():
    """True if this kernel can run the cases itself (AF_CAN, vcan, root)."""
    try:
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
    except (OSError, AttributeError):
        return False
    if os.geteuid() != 0:
        return False
    r = subprocess.run(["ip", "link", "add", "dev", "mcvcan_probe", "type", "vcan"],
                       capture_output=True)
    subprocess.run(["ip", "link", "del", "mcvcan_probe"], capture_output=True)
    return r.returncode == 0


def missing_pkgs():
    out = []
    for p in PKGS:
        r = subprocess.run(["dpkg-query", "-W", "-f=${Status}", p], capture_output=True,
                           text=True)
        if "install ok installed" not in r.stdout:
            out.append(p)
    return out


def kernel():
    """(version, vmlinuz) of the newest installed Debian amd64 kernel."""
    cands = sorted(glob.glob("/boot/vmlinuz-*-amd64"))
    if not cands:
        raise Skip("no /boot/vmlinuz-*-amd64 (Debian linux-image-amd64)")
    vm = cands[-1]
    ver = os.path.basename(vm)[len("vmlinuz-"):]
    return ver, vm


def find_module(ver, name):
    base = "/lib/modules/%s/kernel" % ver
    for pat in (name, name.replace("-", "_")):
        for ext in (".ko", ".ko.xz", ".ko.zst"):
            hits = glob.glob("%s/**/%s%s" % (base, pat, ext), recursive=True)
            if hits:
                return hits[0]
    raise Skip("kernel module %s not found under %s" % (name, base))


# --- the initramfs ------------------------------------------------------------------------
def ldd(path):
    r = subprocess.run(["ldd", path], capture_output=True, text=True)
    libs = []
    for line in r.stdout.splitlines():
        parts = line.split()
        if "=>" in parts:
            i = parts.index("=>")
            if i + 1 < len(parts) and parts[i + 1].startswith("/"):
                libs.append(parts[i + 1])
        elif parts and parts[0].startswith("/"):
            libs.append(parts[0])
    return libs


def is_elf(path):
    try:
        with open(path, "rb") as f:
            return f.read(4) == b"\x7fELF"
    except OSError:
        return False


def inputs(bindir, ver, vmlinuz):
    """Every file the image is made of: (source, destination in the image)."""
    files = [("/bin/busybox", "/bin/busybox")]
    for m in MODULES:
        files.append((find_module(ver, m), "/mods/%s%s" % (m, ".ko")))
    for b in BIN_NAMES:
        p = os.path.join(bindir, b)
        if not os.path.exists(p):
            raise Skip("%s not built (cmake --build --preset host)" % p)
        files.append((p, "/mc/bin/" + b))
    for t in TOOLS:
        if not os.path.exists(t):
            raise Skip("%s missing (can-utils / iproute2)" % t)
        files.append((t, t))
    py = os.path.realpath("/usr/bin/python3")
    files.append((py, py))
    pylib = "/usr/lib/python3.%d" % sys.version_info[1] if py.endswith(
        "3.%d" % sys.version_info[1]) else None
    if pylib is None or not os.path.isdir(pylib):
        pylib = glob.glob("/usr/lib/python3.[0-9]*")[0]
    for dirpath, dirnames, filenames in os.walk(pylib):
        rel = os.path.relpath(dirpath, pylib)
        if rel == ".":
            dirnames[:] = [d for d in dirnames if d not in PY_SKIP and not d.startswith("config-")]
        for fn in filenames:
            p = os.path.join(dirpath, fn)
            files.append((p, p))
    for name in PY_DIST:
        src = os.path.join("/usr/lib/python3/dist-packages", name)
        if not os.path.exists(src):
            continue
        if os.path.isfile(src):
            files.append((src, src))
            continue
        for dirpath, _, filenames in os.walk(src):
            for fn in filenames:
                p = os.path.join(dirpath, fn)
                files.append((p, p))
    for rel in ["tools/mcdrive", "tools/identify.py", "firmware/can/mc_drive.dbc",
                "docs/can.md"] + \
            [os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "tools/pylib/*.py"))] + \
            [os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "tests/hil/*.py"))] + \
            [os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "tests/socketcan/*"))
             if not p.endswith(".c") and os.path.isfile(p)]:
        files.append((os.path.join(ROOT, rel), "/mc/" + rel))
    # Shared libraries of every ELF file (binaries, python, numpy's .so).
    libs = set()
    for src, _ in files:
        if is_elf(src) and not src.endswith(".ko"):
            libs.update(ldd(src))
    for lib in sorted(libs):
        files.append((os.path.realpath(lib), lib))
    files.append(("/lib64/ld-linux-x86-64.so.2", "/lib64/ld-linux-x86-64.so.2"))
    return files


def image_key(files, extra):
    h = hashlib.sha256(extra.encode())
    for src, dst in sorted(files, key=lambda x: x[1]):
        st = os.stat(src)
        h.update(("%s %s %d %d\n" % (src, dst, st.st_size, int(st.st_mtime_ns))).encode())
        if dst.startswith("/mc/"):  # project files: by content
            with open(src, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest()


INIT = r"""#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin:/usr/bin:/usr/sbin:/sbin HOME=/root TERM=dumb PYTHONDONTWRITEBYTECODE=1
mkdir -p /proc /sys /dev /tmp /root /results
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
for m in %(mods)s; do insmod /mods/$m.ko || echo "MC-VM: insmod $m failed"; done
ip link set lo up
ip link add dev vcan0 type vcan && ip link set up vcan0
ip link add dev vcan1 type vcan
/usr/sbin/tc qdisc add dev vcan1 root netem delay 300ms limit 8 || echo "MC-VM: tc netem failed"
ip link set up vcan1
echo "MC-VM: up at $(cut -d' ' -f1 /proc/uptime) s"
MC_ROOT=/mc MC_BIN=/mc/bin MC_PY=/usr/bin/python3 sh /mc/tests/socketcan/cases.sh /results
echo "MC-VM: cases done at $(cut -d' ' -f1 /proc/uptime) s"
echo "%(begin)s"
tar -C /results -c . | gzip -1 | base64
echo "%(end)s"
poweroff -f
"""


def build_image(bindir, out):
    ver, vmlinuz = kernel()
    files = inputs(bindir, ver, vmlinuz)
    init = INIT % {"mods": " ".join(MODULES), "begin": BEGIN, "end": END}
    key = image_key(files, init + ver)
    img = os.path.join(out, "initramfs.cpio")
    keyf = os.path.join(out, "initramfs.key")
    if os.path.exists(img) and os.path.exists(keyf) and open(keyf).read() == key:
        log("initramfs up to date (%s, %.1f MB)" % (img, os.path.getsize(img) / 1e6))
        return vmlinuz, img
    t0 = time.monotonic()
    stage = os.path.join(out, "root")
    shutil.rmtree(stage, ignore_errors=True)
    for src, dst in files:
        d = os.path.join(stage, dst.lstrip("/"))
        os.makedirs(os.path.dirname(d), exist_ok=True)
        shutil.copy2(src, d)
    with open(os.path.join(stage, "init"), "w") as f:
        f.write(init)
    os.chmod(os.path.join(stage, "init"), 0o755)
    os.makedirs(os.path.join(stage, "usr/bin"), exist_ok=True)
    py = os.path.realpath("/usr/bin/python3")
    if not os.path.exists(os.path.join(stage, "usr/bin/python3")):
        os.symlink(os.path.basename(py), os.path.join(stage, "usr/bin/python3"))
    tmp = img + ".tmp"
    with open(tmp, "wb") as o:
        find = subprocess.Popen(["find", "."], cwd=stage, stdout=subprocess.PIPE)
        cpio = subprocess.Popen(["cpio", "-o", "-H", "newc", "--quiet"], cwd=stage,
                                stdin=find.stdout, stdout=subprocess.PIPE)
        # Not compressed: gunzip of 40 MB takes the emulated kernel ~28 s.
        find.stdout.close()
        shutil.copyfileobj(cpio.stdout, o)
        if cpio.wait() or find.wait():
            raise RuntimeError("cpio of the initramfs failed")
    os.replace(tmp, img)
    with open(keyf, "w") as f:
        f.write(key)
    shutil.rmtree(stage, ignore_errors=True)
    log("initramfs built in %.1f s: %d files, %.1f MB (%s)" % (
        time.monotonic() - t0, len(files), os.path.getsize(img) / 1e6, img))
    return vmlinuz, img


def boot(vmlinuz, img, out):
    cmd = ["qemu-system-x86_64", "-machine", "q35", "-cpu", "max", "-smp", "2", "-m", "1024",
           "-accel", "tcg", "-nographic", "-no-reboot", "-nic", "none",
           "-kernel", vmlinuz, "-initrd", img,
           "-append", "console=ttyS0 panic=-1 quiet loglevel=3 no_timer_check rdinit=/init"]
    # no_timer_check: the kernel's boot-time test of the IO-APIC timer counts
    # timer interrupts (host wall time under TCG) against a delay loop (the
    # emulated CPU's speed); beside busy loops it panicked, "IO-APIC + timer
    # doesn't work!" (socketcan.run, two loaded cores). The emulated timer
    # works; only that wall-clock comparison fails on a loaded host.
    # Software emulation (TCG): the /dev/kvm of this machine hangs the guest
    # at "Booting from ROM". MC_SOCKETCAN_KVM=1 tries KVM first.
    if os.environ.get("MC_SOCKETCAN_KVM") == "1" and os.access("/dev/kvm", os.R_OK | os.W_OK):
        i = cmd.index("-accel")
        cmd[i:i + 2] = ["-accel", "kvm", "-accel", "tcg"]
    log("booting: " + " ".join(cmd))
    t0 = time.monotonic()
    console = os.path.join(out, "console.log")
    with open(console, "w") as con:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=con, stderr=subprocess.STDOUT)
        try:
            p.wait(timeout=VM_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            raise RuntimeError("the VM did not finish within %d s (console: %s)"
                               % (VM_TIMEOUT_S, console))
    text = open(console, errors="replace").read()
    for line in text.splitlines():
        if line.startswith("MC-VM:"):
            log("  " + line)
    if BEGIN not in text or END not in text:
        tail = "\n".join(text.splitlines()[-20:])
        raise RuntimeError("no results on the VM console (booted? console %s):\n%s"
                           % (console, tail))
    blob = text.split(BEGIN, 1)[1].split(END, 1)[0]
    data = base64.b64decode("".join(blob.split()))
    res = os.path.join(out, "results")
    shutil.rmtree(res, ignore_errors=True)
    os.makedirs(res)
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as t:
        t.extractall(res, filter="data") if hasattr(tarfile, "data_filter") else t.extractall(res)
    log("VM ran %.1f s (wall)" % (time.monotonic() - t0))


def run_native(bindir, out):
    res = os.path.join(out, "results")
    shutil.rmtree(res, ignore_errors=True)
    os.makedirs(res)
    for cmd in (["ip", "link", "add", "dev", "vcan0", "type", "vcan"],
                ["ip", "link", "set", "up", "vcan0"],
                ["ip", "link", "add", "dev", "vcan1", "type", "vcan"],
                ["tc", "qdisc", "replace", "dev", "vcan1", "root", "netem", "delay", "300ms",
                 "limit", "8"],
                ["ip", "link", "set", "up", "vcan1"]):
        subprocess.run(cmd, capture_output=True)
    env = dict(os.environ, MC_ROOT=ROOT, MC_BIN=bindir, MC_PY="/usr/bin/python3")
    subprocess.run(["sh", os.path.join(HERE, "cases.sh"), res], env=env)


def cmd_run(a):
    os.makedirs(a.out, exist_ok=True)
    t0 = time.monotonic()
    try:
        if native_vcan():
            log("this kernel has AF_CAN and vcan: the cases run natively")
            run_native(a.bindir, a.out)
        else:
            log("no AF_CAN/vcan here: the cases run in an emulated Linux")
            miss = missing_pkgs()
            if miss:
                raise Skip("Debian packages missing: %s (tools/check.d/45-socketcan.sh "
                           "installs them)" % " ".join(miss))
            vmlinuz, img = build_image(a.bindir, a.out)
            boot(vmlinuz, img, a.out)
    except Skip as e:
        with open(os.path.join(a.out, "skip.txt"), "w") as f:
            f.write(str(e))
        if STRICT:
            log("error: %s" % e)
            return 1
        log("SKIP: %s" % e)
        return 77
    except RuntimeError as e:
        log("error: %s" % e)
        return 1
    res = os.path.join(a.out, "results")
    bad = []
    for c in CASES:
        rcf = os.path.join(res, c + ".rc")
        rc = open(rcf).read().strip() if os.path.exists(rcf) else "missing"
        if c == "candump" and rc == "0":
            rc = str(check_candump(res, quiet=True))
        log("  %-10s %s" % (c, "ok" if rc == "0" else "FAILED (%s)" % rc))
        if rc != "0":
            bad.append(c)
    log("all cases in %.1f s%s" % (time.monotonic() - t0, ", failed: " + " ".join(bad)
                                  if bad else ""))
    return 1 if bad else 0


# --- per-case checks --------------------------------------------------------------------
def check_candump(res, quiet=False):
    """Every frame of the candump -L capture of the HIL run decodes against the
    DBC (known id for node 1, the message's DLC, signals in range)."""
    sys.path.insert(0, os.path.join(ROOT, "tools", "pylib"))
    import mcdrive_can
    msgs = mcdrive_can.parse_dbc()
    by_code = {m.code: m for m in msgs.values()}
    path = os.path.join(res, "capture.log")
    counts, bad, n = {}, [], 0
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        print("no capture: %s" % e)
        return 1
    for ln in lines:
        parts = ln.split()
        if len(parts) != 3 or "#" not in parts[2]:
            bad.append("not a candump -L line: %r" % ln)
            continue
        cid, data = parts[2].split("#", 1)
        n += 1
        try:
            can_id = int(cid, 16)
            payload = bytes.fromhex(data)
        except ValueError:
            bad.append("unparsable frame %r" % parts[2])
            continue
        m = by_code.get(can_id >> 4)
        if len(cid) != 3 or m is None or (can_id & 0xF) != 1:
            bad.append("unknown id %s" % cid)
            continue
        if len(payload) != m.dlc:
            bad.append("%s with %d bytes (DBC: %d)" % (m.name, len(payload), m.dlc))
            continue
        for s in m.signals:
            s.decode(payload)  # every signal decodes (little-endian, sized)
        counts[m.name] = counts.get(m.name, 0) + 1
    if not quiet or bad:
        print("candump -L capture: %d frames, %d unknown or malformed" % (n, len(bad)))
        for name in sorted(counts):
            print("  %-15s %6d" % (name, counts[name]))
        for b in bad[:10]:
            print("  BAD: " + b)
    need = {"hil_enc", "hil_dac", "heartbeat", "enable", "move", "ack", "tel_ref", "tel_meas",
            "tel_est", "param_set", "param_value"}
    missing = need - set(counts)
    if missing and not quiet:
        print("messages the run must have used but the capture lacks: %s" % sorted(missing))
    return 0 if (n > 1000 and not bad and not missing) else 1


def cmd_check(a):
    res = os.path.join(a.out, "results")
    skipf = os.path.join(a.out, "skip.txt")
    if os.path.exists(skipf) and not os.path.exists(os.path.join(res, a.case + ".rc")):
        msg = open(skipf).read()
        if STRICT:
            print("FAILED: the SocketCAN cases could not run: " + msg)
            return 1
        print("SKIP: " + msg)
        return 77
    logf = os.path.join(res, a.case + ".log")
    if os.path.exists(logf):
        sys.stdout.write(open(logf, errors="replace").read())
    rcf = os.path.join(res, a.case + ".rc")
    if not os.path.exists(rcf):
        print("FAILED: no result for %s (did socketcan.run run? %s)" % (a.case, res))
        return 1
    rc = int(open(rcf).read().strip() or "1")
    if a.case == "candump" and rc == 0:
        rc = check_candump(res)
    print("%s: %s" % (a.case, "ok" if rc == 0 else "FAILED (%d)" % rc))
    return 0 if rc == 0 else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("run")
    p.add_argument("--bindir", required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(fn=cmd_run)
    p = sub.add_parser("check")
    p.add_argument("case", choices=CASES)
    p.add_argument("--out", required=True)
    p.set_defaults(fn=cmd_check)
    a = ap.parse_args()
    return a.fn(a)


if __name__ == "__main__":
    sys.exit(main())
