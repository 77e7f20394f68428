#!/usr/bin/env python3
"""Run a command next to a real SocketCAN vcan0, inside a small qemu VM (for hosts without CAN).

Boots Debian 12's kernel under qemu-system-x86_64 (TCG) from an initramfs that holds busybox,
dash, iproute2's ip, can-utils and the project's binaries; inside, loads the CAN and virtio-9p
modules, creates and raises vcan0, mounts the host folder OUT at /out and runs COMMAND from
there, the project binaries first on PATH. COMMAND's stdout and stderr come back on this tool's
stdout and stderr after the VM stops; its exit status is this tool's.

  tools/vcan-vm.py [options] -- COMMAND [ARG...]
  tools/vcan-vm.py [options] --script FILE [-- ARG...]     (FILE runs under sh, i.e. dash)

Examples:
  tools/vcan-vm.py --bin-dir build/default -- sftc-sil run --scenario nominal --controller apid-smc \
      --bus vcan0 --out /out/run                  # results in out/vcan-vm/run
  tools/vcan-vm.py --out /tmp/o -- sh -c 'candump -L -n 1 vcan0 >/out/one.log & sleep 0.5;
      cansend vcan0 123#DEADBEEF; wait'

Inside: /out is OUT (read-write, 9p: keep many small writes in /tmp and copy them over), /tmp is a
RAM disk, root, PATH starts with /opt/sftc/bin (the project binaries, under their own names), then
iproute2, can-utils, busybox applets. VCAN_VM=1 and VCAN_VM_OUT=/out are set. With more than one
guest CPU (--smp, default 2: twice as fast for a lockstep pair) vcan hands each frame to the
receiving sockets one after another, so frames sent at the same moment on two CPUs can reach two
sockets in different orders; each sender's frames keep their order.

Exit status: COMMAND's; 124 when the wall-clock limit (--timeout, boot included) expired; 125 when
the VM failed before COMMAND ran or gave no status (kernel panic, missing module, 9p mount...);
2 for a usage or host-side setup error. The guest's console is kept in OUT/.vcan-vm/console.log
and the timings (boot, command, total) in OUT/.vcan-vm/timing.json.

Cache (--cache, default $SFTC_VCAN_VM_CACHE, else $XDG_CACHE_HOME/sftc-vcan-vm when XDG_CACHE_HOME
is set, else build/vcan-vm-cache in the repository): the kernel package (apt-get download of
linux-image-<abi>-amd64-unsigned for the ABI linux-image-amd64 points at, checked once a day;
no install), its vmlinuz, and the base initramfs (busybox, dash, ip, can-utils, modules, init),
rebuilt only when one of its inputs changes; the project binaries are added on every run. Host
packages: qemu-system-x86 busybox-static can-utils (tools/ensure-deps.sh), dash, iproute2.
"""
import argparse
import contextlib
import fcntl
import glob
import gzip
import hashlib
import io
import json
import lzma
import os
import re
import shlex
import shutil
import stat
import struct
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Bump when the base initramfs layout or the init script changes in a way the hash misses.
BASE_RECIPE = "vcan-vm base 1"
# The modules the guest loads (their dependencies first, resolved from each module's .modinfo).
BASE_MODULES = ["virtio_pci", "9pnet_virtio", "9p", "can", "can_raw", "can_dev", "vcan"]
# The project binaries put on the guest's PATH, looked up in --bin-dir (and its sil/ folder).
PROJECT_BINARIES = ["sftc-sil", "sftc-ecu", "sftc-plant", "sftc-can-proxy"]
MARKER = "@@vcan-vm"
KERNEL_RECHECK_S = 24 * 3600  # how long the answer to "which kernel is current" is kept
EXIT_TIMEOUT = 124
EXIT_VM_FAILED = 125
EXIT_SETUP = 2

GUEST_INIT = r"""#!/bin/sh
# vcan-vm guest init (PID 1): modules, /out over 9p, vcan0, then the command.
/bin/busybox mkdir -p /proc /sys /dev /tmp /run /out /bb
/bin/busybox --install -s /bb
export PATH=/opt/sftc/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin:/bb
export HOME=/tmp TERM=dumb VCAN_VM=1 VCAN_VM_OUT=/out
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev 2>/dev/null
mount -t tmpfs tmpfs /tmp
say() { echo "@@vcan-vm $(cut -d' ' -f1 /proc/uptime) $*"; }
halt_vm() { sync; umount /out 2>/dev/null; poweroff -f; sleep 5; reboot -f; }
die() { say "fail $*"; halt_vm; }
say init
while read -r m; do
  insmod "/lib/modules/vcan-vm/$m.ko" || die "insmod $m"
done </etc/vcan-vm/modules
say modules
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 out /out || die "mount -t 9p out /out"
mkdir -p /out/.vcan-vm || die "mkdir /out/.vcan-vm"
ip link set lo up
ip link add dev vcan0 type vcan || die "ip link add dev vcan0 type vcan"
ip link set up vcan0 || die "ip link set up vcan0"
sysctl -q -w net.core.rmem_max=33554432 net.core.wmem_max=33554432 2>/dev/null
say vcan0
cd /out
say run
sh /etc/vcan-vm/command </dev/null >/out/.vcan-vm/stdout 2>/out/.vcan-vm/stderr
rc=$?
echo "$rc" >/out/.vcan-vm/status
say "exit $rc"
halt_vm
"""


def progress(text):
    print(f"vcan-vm: {text}", file=sys.stderr, flush=True)


class SetupError(Exception):
    pass


def run(cmd, **kwargs):
    try:
        return subprocess.run(cmd, check=True, **kwargs)
    except FileNotFoundError as e:
        raise SetupError(f"{cmd[0]} not found (tools/ensure-deps.sh installs the packages)") from e
    except subprocess.CalledProcessError as e:
        err = e.stderr.decode(errors="replace").strip() if isinstance(e.stderr, bytes) else ""
        raise SetupError(f"{' '.join(map(str, cmd))} failed ({e.returncode}) {err}") from e


# ---------------------------------------------------------------------------------------------
# cpio "newc" writer (no root or fakeroot needed: owners and device nodes are just numbers)

class Cpio:
    def __init__(self):
        self.buf = io.BytesIO()
        self.ino = 1000
        self.names = set()

    def _entry(self, name, mode, data=b"", rdev=(0, 0)):
        name = name.lstrip("/")
        if name in self.names:
            return
        self.names.add(name)
        self.ino += 1
        encoded = name.encode() + b"\0"
        fields = [self.ino, mode, 0, 0, 1, 0, len(data), 0, 0, rdev[0], rdev[1], len(encoded), 0]
        self.buf.write(b"070701" + b"".join(b"%08X" % f for f in fields) + encoded)
        self._pad()
        self.buf.write(data)
        self._pad()

    def _pad(self):
        self.buf.write(b"\0" * (-self.buf.tell() % 4))

    def dir(self, name, mode=0o755):
        parts = name.strip("/").split("/")
        for i in range(1, len(parts) + 1):
            self._entry("/".join(parts[:i]), stat.S_IFDIR | mode)

    def _parent(self, name):
        parent = os.path.dirname(name.strip("/"))
        if parent:
            self.dir(parent)

    def file(self, name, data, mode=0o755):
        self._parent(name)
        self._entry(name, stat.S_IFREG | mode, data)

    def symlink(self, name, target):
        self._parent(name)
        self._entry(name, stat.S_IFLNK | 0o777, target.encode())

    def chardev(self, name, major, minor, mode=0o600):
        self._entry(name, stat.S_IFCHR | mode, rdev=(major, minor))

    def finish(self):
        self._entry("TRAILER!!!", 0)
        return self.buf.getvalue()


def host_path_in_image(path):
    """Where a host file goes in the image: its directory resolved (merged-/usr hosts keep their
    top-level symlinks, added by add_usr_links), its own name kept (the content dereferenced)."""
    return os.path.join(os.path.realpath(os.path.dirname(path)), os.path.basename(path))


def add_usr_links(cpio):
    for top in ("bin", "sbin", "lib", "lib64"):
        host = "/" + top
        if os.path.islink(host):
            target = os.readlink(host)
            cpio.dir(os.path.normpath(os.path.join("/", target)))
            cpio.symlink(top, target)


def shared_libraries(executable):
    """The ELF's shared libraries from ldd (none for a static binary)."""
    out = subprocess.run(["ldd", executable], capture_output=True, text=True)
    if out.returncode != 0:
        if "not a dynamic executable" in out.stdout + out.stderr:
            return []
        raise SetupError(f"ldd {executable}: {out.stderr.strip() or out.stdout.strip()}")
    libs = []
    for line in out.stdout.splitlines():
        if "not found" in line:
            raise SetupError(f"{executable}: {line.strip()}")
        m = re.search(r"=>\s*(/\S+)", line) or re.match(r"\s*(/\S+)\s+\(", line)
        if m:
            libs.append(m.group(1))
    return libs


def add_executable(cpio, path, image_path=None, seen_libs=None):
    with open(path, "rb") as f:
        cpio.file(image_path or host_path_in_image(path), f.read(), 0o755)
    for lib in shared_libraries(path):
        where = host_path_in_image(lib)
        if seen_libs is not None:
            if where in seen_libs:
                continue
            seen_libs.add(where)
        with open(lib, "rb") as f:
            cpio.file(where, f.read(), 0o755)


# ---------------------------------------------------------------------------------------------
# kernel modules: dependencies from the ELF .modinfo section (no modinfo/depmod on the host)

def read_module(path):
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".xz"):
        data = lzma.decompress(data)
    elif path.endswith(".gz"):
        data = gzip.decompress(data)
    elif not path.endswith(".ko"):
        raise SetupError(f"{path}: unsupported module compression")
    return data


def module_depends(data, path):
    if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
        raise SetupError(f"{path}: not a little-endian ELF64 module")
    shoff = struct.unpack_from("<Q", data, 0x28)[0]
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x3A)
    sections = [struct.unpack_from("<IIQQQQ", data, shoff + i * shentsize) for i in range(shnum)]
    names_at = sections[shstrndx][4]
    for name_off, _type, _flags, _addr, offset, size in sections:
        start = names_at + name_off
        if data[start:data.index(b"\0", start)] == b".modinfo":
            for field in data[offset:offset + size].split(b"\0"):
                if field.startswith(b"depends="):
                    value = field[len(b"depends="):].decode()
                    return [d for d in value.split(",") if d]
            return []
    raise SetupError(f"{path}: no .modinfo section")


def norm(name):
    return name.replace("-", "_")


def resolve_modules(modules_dir, wanted):
    """[(name, data)] with every module after its dependencies."""
    index = {}
    for path in glob.glob(os.path.join(modules_dir, "kernel", "**", "*.ko*"), recursive=True):
        index[norm(re.sub(r"\.ko(\.\w+)?$", "", os.path.basename(path)))] = path
    builtin = set()
    builtin_list = os.path.join(modules_dir, "modules.builtin")
    if os.path.exists(builtin_list):
        with open(builtin_list) as f:
            builtin = {norm(re.sub(r"\.ko$", "", os.path.basename(l.strip()))) for l in f}
    ordered, state = [], {}

    def visit(name, chain):
        name = norm(name)
        if state.get(name) == "done":
            return
        if state.get(name) == "visiting":
            raise SetupError(f"module dependency cycle: {' -> '.join(chain + [name])}")
        if name not in index:
            if name in builtin:
                state[name] = "done"
                return
            raise SetupError(f"module {name} is not in the kernel package "
                             f"(lib/modules/{os.path.basename(modules_dir)})")
        state[name] = "visiting"
        data = read_module(index[name])
        for dep in module_depends(data, index[name]):
            visit(dep, chain + [name])
        state[name] = "done"
        ordered.append((name, data))

    for name in wanted:
        visit(name, [])
    return ordered


# ---------------------------------------------------------------------------------------------
# cache: kernel package and base initramfs

@contextlib.contextmanager
def locked(cache):
    os.makedirs(cache, exist_ok=True)
    with open(os.path.join(cache, ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def current_kernel_package():
    """linux-image-<abi>-amd64-unsigned for the ABI Debian's linux-image-amd64 depends on."""
    try:
        out = subprocess.run(["apt-cache", "depends", "linux-image-amd64"], capture_output=True,
                             text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    m = re.search(r"Depends:\s*(linux-image-[\w.+-]+-amd64)\b", out)
    return m.group(1) + "-unsigned" if m else None


def resolved_kernel_package(cache):
    """current_kernel_package(), asked of apt-cache at most once a day (it takes seconds)."""
    note = os.path.join(cache, "kernel-package")
    with contextlib.suppress(OSError):
        if time.time() - os.path.getmtime(note) < KERNEL_RECHECK_S:
            with open(note) as f:
                return f.read().strip() or None
    package = current_kernel_package()
    if package is not None:
        with open(note, "w") as f:
            f.write(package + "\n")
    return package


class KernelPackage:
    """The cached kernel package: its .deb, its vmlinuz and, unpacked on demand into a temporary
    folder (dpkg-deb -x, no install), its modules."""

    def __init__(self, cache, package):
        self.cache = cache
        self.deb = self._deb(package)
        self.vmlinuz = re.sub(r"\.deb$", ".vmlinuz", self.deb)
        self._tmp = None
        if not os.path.exists(self.vmlinuz):
            found = glob.glob(os.path.join(self.unpacked(), "boot", "vmlinuz-*"))
            if not found:
                raise SetupError(f"{self.deb} holds no /boot/vmlinuz-*")
            shutil.copyfile(found[0], self.vmlinuz + ".tmp")
            os.replace(self.vmlinuz + ".tmp", self.vmlinuz)
        # A newer kernel replaces the older ones in the cache.
        for old in glob.glob(os.path.join(cache, "linux-image-*-amd64-unsigned_*")):
            if old not in (self.deb, self.vmlinuz):
                os.remove(old)

    def _deb(self, package):
        debs = sorted(glob.glob(os.path.join(self.cache, f"{package}_*.deb")))
        if debs:
            return debs[-1]
        progress(f"downloading {package} (apt-get download, once; kept in {self.cache})")
        try:
            with tempfile.TemporaryDirectory(dir=self.cache) as tmp:
                run(["apt-get", "download", "-q", package], cwd=tmp, capture_output=True)
                got = glob.glob(os.path.join(tmp, f"{package}_*.deb"))
                if not got:
                    raise SetupError(f"apt-get download {package} produced no .deb")
                final = os.path.join(self.cache, os.path.basename(got[0]))
                os.replace(got[0], final)
                return final
        except SetupError as e:
            older = sorted(glob.glob(os.path.join(self.cache, "linux-image-*-amd64-unsigned_*.deb")))
            if not older:
                raise
            progress(f"warning: {e}; using the cached {os.path.basename(older[-1])}")
            return older[-1]

    def unpacked(self):
        if self._tmp is None:
            self._tmp = tempfile.TemporaryDirectory(dir=self.cache)
            run(["dpkg-deb", "-x", self.deb, self._tmp.name])
        return self._tmp.name

    def modules_dir(self):
        dirs = glob.glob(os.path.join(self.unpacked(), "lib", "modules", "*"))
        if len(dirs) != 1:
            raise SetupError(f"{self.deb}: expected one lib/modules/<version>, found {len(dirs)}")
        return dirs[0]

    def close(self):
        if self._tmp is not None:
            self._tmp.cleanup()


def can_utils_binaries():
    try:
        listing = subprocess.run(["dpkg", "-L", "can-utils"], capture_output=True, text=True,
                                 check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        raise SetupError("can-utils is not installed (apt-get install -y can-utils)")
    return sorted(p for p in listing if re.match(r"^/usr/s?bin/[^/]+$", p) and os.path.isfile(p))


def host_tool(name, candidates):
    for path in candidates:
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    raise SetupError(f"{name} not found (tools/ensure-deps.sh installs the packages)")


def file_stamp(path):
    st = os.stat(path)
    return f"{path}:{st.st_size}:{int(st.st_mtime)}"


def base_initramfs(cache, kernel, modules):
    busybox = host_tool("busybox (busybox-static)", ["/bin/busybox", "/usr/bin/busybox"])
    if shared_libraries(busybox):
        raise SetupError(f"{busybox} is not static: install busybox-static")
    dash = host_tool("dash", ["/usr/bin/dash", "/bin/dash"])
    tools = can_utils_binaries()
    try:  # iproute2's ip; without it busybox's (it creates a vcan too, with less to show)
        tools.insert(0, host_tool("ip", ["/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"]))
    except SetupError:
        progress("note: no iproute2 on the host; the guest uses busybox's ip")
    stamps = [BASE_RECIPE, GUEST_INIT, os.path.basename(kernel.deb), ",".join(modules)]
    stamps += [file_stamp(p) for p in [busybox, dash] + tools]
    key = hashlib.sha256("\n".join(stamps).encode()).hexdigest()[:16]
    path = os.path.join(cache, f"base-{key}.cpio.gz")
    if os.path.exists(path):
        return path, False
    progress("building the base initramfs (busybox, ip, can-utils, modules)")
    cpio = Cpio()
    add_usr_links(cpio)
    for d in ("dev", "proc", "sys", "tmp", "run", "out", "etc/vcan-vm", "lib/modules/vcan-vm"):
        cpio.dir(d)
    cpio.chardev("dev/console", 5, 1)
    cpio.chardev("dev/null", 1, 3, 0o666)
    with open(busybox, "rb") as f:
        cpio.file("bin/busybox", f.read(), 0o755)
    # /bin/sh is dash: Debian's busybox runs its own applets before anything on PATH (ip would be
    # busybox's, not iproute2's), so busybox only provides the applets, last on PATH.
    seen = set()
    add_executable(cpio, dash, "bin/sh", seen)
    for tool in tools:
        add_executable(cpio, tool, seen_libs=seen)
    ordered = resolve_modules(kernel.modules_dir(), modules)
    for name, data in ordered:
        cpio.file(f"lib/modules/vcan-vm/{name}.ko", data, 0o644)
    cpio.file("etc/vcan-vm/modules", "".join(f"{n}\n" for n, _ in ordered).encode(), 0o644)
    cpio.file("init", GUEST_INIT.encode(), 0o755)
    data = gzip.compress(cpio.finish(), compresslevel=6)
    tmp_path = path + f".tmp{os.getpid()}"
    with open(tmp_path, "wb") as f:
        f.write(data + b"\0" * (-len(data) % 4))
    os.replace(tmp_path, path)
    for old in glob.glob(os.path.join(cache, "base-*.cpio.gz")):
        if old != path:
            os.remove(old)
    progress(f"  modules, in load order: {' '.join(n for n, _ in ordered)}")
    return path, True


def find_project_binary(bin_dir, name):
    for candidate in (os.path.join(bin_dir, name), os.path.join(bin_dir, "bin", name)):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    return None


def overlay_initramfs(binaries, command_text, script):
    cpio = Cpio()
    add_usr_links(cpio)
    cpio.dir("opt/sftc/bin")
    seen = set()
    for path in binaries:
        add_executable(cpio, path, f"opt/sftc/bin/{os.path.basename(path)}", seen)
    if script is not None:
        with open(script, "rb") as f:
            cpio.file("etc/vcan-vm/script", f.read(), 0o755)
    cpio.file("etc/vcan-vm/command", command_text.encode(), 0o755)
    return cpio.finish()


# ---------------------------------------------------------------------------------------------
# the VM

def boot(args, vmlinuz, initrd, out_dir, meta_dir):
    cmd = ["qemu-system-x86_64", "-accel", "tcg", "-cpu", "max", "-smp", str(args.smp),
           "-m", str(args.memory), "-nographic", "-no-reboot", "-nic", "none",
           "-kernel", vmlinuz, "-initrd", initrd,
           "-append", "console=ttyS0 quiet panic=-1",
           "-virtfs", f"local,path={out_dir},mount_tag=out,security_model=none"] + args.qemu_arg
    console_path = os.path.join(meta_dir, "console.log")
    events = {}
    start = time.monotonic()
    try:
        vm = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT)
    except FileNotFoundError:
        raise SetupError("qemu-system-x86_64 not found (apt-get install -y qemu-system-x86)")
    panic = []

    def pump():
        with open(console_path, "w", errors="replace") as console:
            for raw in iter(vm.stdout.readline, b""):
                line = raw.decode(errors="replace").rstrip("\r\n")
                console.write(line + "\n")
                console.flush()
                if "Kernel panic" in line:
                    panic.append(line.strip())
                at = line.find(MARKER + " ")
                if at < 0:
                    continue
                parts = line[at + len(MARKER) + 1:].split(" ", 1)
                if len(parts) != 2:
                    continue
                uptime, event = parts
                now = time.monotonic() - start
                word = event.split(" ", 1)[0]
                events.setdefault(word, (now, float(uptime) if re.match(r"^[\d.]+$", uptime) else 0))
                if word == "init":
                    progress(f"[{now:5.1f} s] guest init running (kernel booted)")
                elif word == "modules":
                    progress(f"[{now:5.1f} s] CAN and 9p modules loaded")
                elif word == "vcan0":
                    progress(f"[{now:5.1f} s] /out mounted, vcan0 up")
                elif word == "run":
                    progress(f"[{now:5.1f} s] running the command")
                elif word == "exit":
                    progress(f"[{now:5.1f} s] command finished ({event})")
                elif word == "fail":
                    progress(f"[{now:5.1f} s] guest setup failed: {event[5:]}")

    reader = threading.Thread(target=pump, daemon=True)
    reader.start()
    timed_out = False
    try:
        vm.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        vm.kill()
        vm.wait()
    reader.join(timeout=5)
    total = time.monotonic() - start
    return {"timed_out": timed_out, "qemu_status": vm.returncode, "events": events,
            "total_s": total, "panic": panic, "console": console_path}


def main():
    parser = argparse.ArgumentParser(
        prog="tools/vcan-vm.py", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    parser.add_argument("--bin-dir", default=os.path.join(REPO, "build", "default"),
                        help="build folder with " + ", ".join(PROJECT_BINARIES) +
                        " (in it or in its sil/); default build/default")
    parser.add_argument("--bin", action="append", default=[], metavar="FILE",
                        help="one more executable for /opt/sftc/bin (repeatable)")
    parser.add_argument("--out", default="out/vcan-vm",
                        help="host folder shared as /out, the command's working folder "
                        "(default out/vcan-vm)")
    parser.add_argument("--timeout", type=float, default=600,
                        help="wall-clock limit for boot and command [s] (default 600)")
    parser.add_argument("--script", metavar="FILE", help="run FILE with sh instead of COMMAND")
    parser.add_argument("--module", action="append", default=[], metavar="NAME",
                        help="one more kernel module to load, e.g. can_gw (repeatable)")
    parser.add_argument("--smp", type=int, default=2, help="guest CPUs (default 2)")
    parser.add_argument("--memory", type=int, default=256, help="guest RAM [MiB] (default 256)")
    parser.add_argument("--qemu-arg", action="append", default=[], metavar="ARG",
                        help="one more qemu-system-x86_64 argument (repeatable)")
    parser.add_argument("--cache", help="cache folder (see below)")
    parser.add_argument("--kernel-package",
                        help="Debian kernel package (default: linux-image-<abi>-amd64-unsigned "
                        "of the current linux-image-amd64)")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND [ARG...]")
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if args.script is None and not command:
        parser.error("give -- COMMAND [ARG...] or --script FILE")
    if args.script is not None and not os.path.isfile(args.script):
        parser.error(f"--script {args.script}: no such file")

    try:
        return run_vm(args, command)
    except SetupError as e:
        progress(f"error: {e}")
        return EXIT_SETUP


def run_vm(args, command):
    wall_start = time.monotonic()
    cache = args.cache or os.environ.get("SFTC_VCAN_VM_CACHE") or (
        os.path.join(os.environ["XDG_CACHE_HOME"], "sftc-vcan-vm")
        if os.environ.get("XDG_CACHE_HOME") else os.path.join(REPO, "build", "vcan-vm-cache"))
    cache = os.path.abspath(cache)

    binaries = []
    for name in PROJECT_BINARIES:
        found = find_project_binary(args.bin_dir, name)
        if found is None:
            raise SetupError(f"{name} not found in {args.bin_dir} or {args.bin_dir}/sil "
                             "(build it, or pass --bin-dir)")
        binaries.append(found)
    for extra in args.bin:
        if not (os.path.isfile(extra) and os.access(extra, os.X_OK)):
            raise SetupError(f"--bin {extra}: not an executable file")
        binaries.append(extra)

    with locked(cache):
        package = args.kernel_package or resolved_kernel_package(cache)
        if package is None:
            cached = sorted(glob.glob(os.path.join(cache, "linux-image-*-amd64-unsigned_*.deb")))
            if not cached:
                raise SetupError("cannot tell the current Debian kernel (apt-cache depends "
                                 "linux-image-amd64 failed) and none is cached; pass "
                                 "--kernel-package")
            package = os.path.basename(cached[-1]).split("_")[0]
        kernel = KernelPackage(cache, package)
        try:
            modules = BASE_MODULES + [norm(m) for m in args.module]
            base, built = base_initramfs(cache, kernel, modules)
        finally:
            kernel.close()
    vmlinuz = kernel.vmlinuz
    progress(f"kernel {os.path.basename(kernel.deb)}, base initramfs "
             f"{'built' if built else 'cached'} ({os.path.basename(base)})")

    if args.script is not None:
        command_text = "exec sh /etc/vcan-vm/script " + " ".join(shlex.quote(a) for a in command)
    else:
        command_text = "exec " + " ".join(shlex.quote(a) for a in command)
    out_dir = os.path.abspath(args.out)
    meta_dir = os.path.join(out_dir, ".vcan-vm")
    os.makedirs(meta_dir, exist_ok=True)
    for stale in ("status", "stdout", "stderr", "console.log", "timing.json"):
        with contextlib.suppress(FileNotFoundError):
            os.remove(os.path.join(meta_dir, stale))

    with tempfile.TemporaryDirectory(prefix="vcan-vm-") as tmp:
        initrd = os.path.join(tmp, "initrd")
        with open(base, "rb") as src, open(initrd, "wb") as dst:
            shutil.copyfileobj(src, dst)
            dst.write(overlay_initramfs(binaries, command_text + "\n", args.script))
        progress(f"booting qemu (TCG, {args.smp} CPU, {args.memory} MiB, limit {args.timeout:g} s)"
                 f"; /out = {out_dir}")
        result = boot(args, vmlinuz, initrd, out_dir, meta_dir)

    events = result["events"]
    timing = {"total_s": round(time.monotonic() - wall_start, 2),
              "vm_s": round(result["total_s"], 2)}
    if "init" in events:
        timing["boot_s"] = round(events["init"][0], 2)
    if "run" in events and "exit" in events:
        timing["command_s"] = round(events["exit"][1] - events["run"][1], 2)
    with open(os.path.join(meta_dir, "timing.json"), "w") as f:
        json.dump(timing, f, indent=1)

    for name, stream in (("stdout", sys.stdout), ("stderr", sys.stderr)):
        path = os.path.join(meta_dir, name)
        if os.path.exists(path):
            with open(path, "rb") as f:
                stream.flush()
                stream.buffer.write(f.read())
                stream.flush()

    summary = ", ".join(f"{k[:-2]} {v:.1f} s" for k, v in timing.items())
    status_path = os.path.join(meta_dir, "status")
    if result["timed_out"]:
        progress(f"error: timeout after {args.timeout:g} s; VM stopped (console: {result['console']})")
        tail(result["console"])
        return EXIT_TIMEOUT
    if not os.path.exists(status_path):
        why = result["panic"][0] if result["panic"] else (
            "guest setup failed" if "fail" in events else "no exit status from the guest")
        progress(f"error: {why} (qemu exit {result['qemu_status']}; console: {result['console']})")
        tail(result["console"])
        return EXIT_VM_FAILED
    with open(status_path) as f:
        text = f.read().strip()
    status = int(text) if text.isdigit() else EXIT_VM_FAILED
    progress(f"{'ok' if status == 0 else f'command failed with status {status}'} ({summary})")
    return status


def tail(console, lines=25):
    with contextlib.suppress(OSError), open(console, errors="replace") as f:
        for line in f.readlines()[-lines:]:
            line = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]|\x1bc|[\x00-\x08\x0b-\x1f]", "", line.rstrip())
            print(f"  | {line}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
