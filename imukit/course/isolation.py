"""Linux namespaces for the grader's sandbox, through ctypes (Python 3.11 has no os.unshare).

A sandbox worker enters, once, a new user, mount, network, IPC and UTS namespace, and builds
a root of its own: a small read-only tmpfs holding only what Python and imukit need (the
system's /usr, /lib*, /etc, the interpreter and site-packages, the imukit package), each
bound read-only, nothing else of the machine. Per exercise it forks a child that enters a new
PID and mount namespace: every process the student's code starts lives and dies there.

The root has these mount points: ``/box`` (the exercise's size-limited tmpfs: its copy of the
student's files and its ``/tmp``), ``/.jobs`` (where the grader stages the student's files;
unmounted before the student's code runs), ``/tmp``, ``/dev`` (null, zero, full, random,
urandom) and ``/proc``.
"""

from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

import imukit
from imukit.resources import data_dir

CLONE_NEWNS = 0x00020000
CLONE_NEWUTS = 0x04000000
CLONE_NEWIPC = 0x08000000
CLONE_NEWUSER = 0x10000000
CLONE_NEWPID = 0x20000000
CLONE_NEWNET = 0x40000000

MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC = 1, 2, 4, 8
MS_REMOUNT, MS_NOATIME, MS_NODIRATIME, MS_BIND = 32, 1024, 2048, 4096
MS_REC, MS_PRIVATE, MS_RELATIME = 16384, 1 << 18, 1 << 21
MNT_DETACH = 2
PR_SET_PDEATHSIG, PR_SET_NO_NEW_PRIVS, PR_SET_CHILD_SUBREAPER = 1, 38, 36
_SYS_PIVOT_ROOT = {"x86_64": 155, "aarch64": 41, "riscv64": 41, "ppc64le": 203, "s390x": 217}
_SYS_CAPSET = {"x86_64": 126, "aarch64": 91, "riscv64": 91, "ppc64le": 184, "s390x": 185}

_libc = ctypes.CDLL(None, use_errno=True)
_libc.mount.argtypes = [
    ctypes.c_char_p,
    ctypes.c_char_p,
    ctypes.c_char_p,
    ctypes.c_ulong,
    ctypes.c_void_p,
]
_libc.umount2.argtypes = [ctypes.c_char_p, ctypes.c_int]

DEVICES = ("null", "zero", "full", "random", "urandom")


def _check(ret: int, what: str) -> None:
    if ret != 0:
        e = ctypes.get_errno()
        raise OSError(e, f"{what}: {os.strerror(e)}")


def unshare(flags: int) -> None:
    _check(_libc.unshare(flags), "unshare")


def mount(src: str | None, target: str, fstype: str | None, flags: int, data: str | None = None):
    _check(
        _libc.mount(
            src.encode() if src else None,
            target.encode(),
            fstype.encode() if fstype else None,
            flags,
            data.encode() if data else None,
        ),
        f"mount {target}",
    )


def umount(target: str) -> None:
    _check(_libc.umount2(target.encode(), MNT_DETACH), f"umount {target}")


def prctl(option: int, arg: int) -> None:
    _check(_libc.prctl(option, ctypes.c_ulong(arg), 0, 0, 0), "prctl")


def die_with_parent() -> None:
    """SIGKILL this process when its parent ends (a worker never outlives the grader)."""
    import signal

    prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def _arch() -> str:
    return os.uname().machine


def drop_capabilities() -> None:
    """No capability left, none to regain (no_new_privs): the student's code is unprivileged."""
    nr = _SYS_CAPSET.get(_arch())
    if nr is not None:

        class Header(ctypes.Structure):
            _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

        class Data(ctypes.Structure):
            _fields_ = [(n, ctypes.c_uint32) for n in ("effective", "permitted", "inheritable")]

        h, d = Header(0x20080522, 0), (Data * 2)()
        _check(_libc.syscall(nr, ctypes.byref(h), ctypes.byref(d)), "capset")
    prctl(PR_SET_NO_NEW_PRIVS, 1)


def _locked_flags(path: str) -> int:
    """The flags a bind mount of ``path`` must keep when remounted in a user namespace."""
    f = os.statvfs(path).f_flag
    out = 0
    for st, ms in (
        (os.ST_NOSUID, MS_NOSUID),
        (os.ST_NODEV, MS_NODEV),
        (os.ST_NOEXEC, MS_NOEXEC),
        (os.ST_NOATIME, MS_NOATIME),
        (os.ST_NODIRATIME, MS_NODIRATIME),
        (os.ST_RELATIME, MS_RELATIME),
    ):
        if f & st:
            out |= ms
    return out


def bind_readonly(src: str, dst: str) -> None:
    mount(src, dst, None, MS_BIND)
    mount(None, dst, None, MS_REMOUNT | MS_BIND | MS_RDONLY | MS_NOSUID | _locked_flags(dst))


def _mkpath(root: str, path: str, is_dir: bool) -> str:
    dst = root + path
    if is_dir:
        os.makedirs(dst, exist_ok=True)
    else:
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if not os.path.exists(dst):
            open(dst, "w").close()
    return dst


def needed_paths(hide: list[str]) -> list[str]:
    """What the student's Python needs to see: the system, the interpreter, the libraries,
    the imukit package — never a folder that holds one of ``hide`` (exercises' solutions,
    instructor tests, submissions, results)."""
    cands = ["/usr", "/bin", "/sbin", "/lib", "/lib64", "/lib32", "/libx32", "/etc", "/opt"]
    cands += [sys.prefix, sys.base_prefix, sys.exec_prefix]
    cands += [p for p in sys.path if p and os.path.isabs(p) and os.path.isdir(p)]
    pkg = str(Path(imukit.__file__).resolve().parent)
    out: list[str] = []
    hide_real = [os.path.realpath(h) for h in hide]
    for c in cands:
        if not os.path.exists(c):
            continue
        real = os.path.realpath(c)
        if any(h == real or real.startswith(h.rstrip("/") + "/") for h in hide_real):
            continue  # a hidden folder itself (folders holding one get it masked instead)
        # A checkout on sys.path (an editable install) is replaced by its package.
        if os.path.isfile(os.path.join(real, "imukit", "__init__.py")) and os.path.isdir(
            os.path.join(real, "exercises")
        ):
            if pkg.startswith(real.rstrip("/") + "/"):
                out.append(pkg)
            continue
        out.append(c)
    out.append(pkg)

    for public in ("datasets", "lessons"):  # course material every student has
        try:
            out.append(str(data_dir(public).resolve()))
        except Exception:  # noqa: BLE001 - not in this installation
            pass
    # keep the outermost of nested paths, in order
    uniq: list[str] = []
    for p in sorted(set(out), key=len):
        if not any(p == q or p.startswith(q.rstrip("/") + "/") for q in uniq):
            uniq.append(p)
    return uniq


def build_root(root: str, binds: list[str], mask: list[str], stage: str) -> None:
    """In the worker's new mount namespace: make ``root`` the filesystem's root (see above)."""
    mount(None, "/", None, MS_REC | MS_PRIVATE)
    mount("tmpfs", root, "tmpfs", MS_NOSUID | MS_NODEV, "size=4m,mode=0755")
    for p in binds:
        if os.path.islink(p) and os.path.dirname(p) == "/":
            os.symlink(os.readlink(p), root + p)  # /bin -> usr/bin on merged-/usr systems
            continue
        real = os.path.realpath(p)
        dst = _mkpath(root, p, os.path.isdir(real))
        bind_readonly(real, dst)
    for m in mask:  # inside a bound folder: covered by an empty read-only tmpfs
        if os.path.isdir(root + m):
            mount("tmpfs", root + m, "tmpfs", MS_RDONLY | MS_NOSUID | MS_NODEV, "size=4k,mode=0555")
    for d in ("/box", "/.jobs", "/tmp", "/proc", "/dev"):
        os.makedirs(root + d, exist_ok=True)
    mount("tmpfs", root + "/dev", "tmpfs", MS_NOSUID | MS_NOEXEC, "size=4k,mode=0755")
    for dev in DEVICES:
        if os.path.exists("/dev/" + dev):
            dst = _mkpath(root, "/dev/" + dev, False)
            mount("/dev/" + dev, dst, None, MS_BIND)
    mount(None, root + "/dev", None, MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NOEXEC)
    mount(stage, root + "/.jobs", None, MS_BIND)
    mount(
        None,
        root + "/.jobs",
        None,
        MS_REMOUNT | MS_BIND | MS_RDONLY | MS_NOSUID | MS_NODEV | _locked_flags(root + "/.jobs"),
    )
    nr = _SYS_PIVOT_ROOT.get(_arch())
    if nr is None:
        raise OSError(f"pivot_root: unknown architecture {_arch()}")
    os.chdir(root)
    _check(_libc.syscall(nr, b".", b"."), "pivot_root")
    umount(".")  # the old root, stacked under the new one
    os.chdir("/")
    mount(None, "/", None, MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV)


def write_maps(pid: int, as_root: bool) -> tuple[int, int]:
    """Map the worker's user namespace (run by the grader, outside it).

    As root: 0 inside is root (the worker builds the root and reads what root can), and
    1–65535 inside are 100001–165535 outside, so the student's uid (1000 + the worker's
    number) is an unprivileged uid of the machine with no capability. Otherwise only the
    grader's own uid can be mapped (as 0 inside); the student's code then runs with no
    capability. Returns the outside (uid, gid) of the student's inside 0."""
    if as_root:
        for f in ("uid_map", "gid_map"):
            Path(f"/proc/{pid}/{f}").write_text("0 0 1\n1 100001 65535\n")
        return 0, 0
    uid, gid = os.geteuid(), os.getegid()
    Path(f"/proc/{pid}/uid_map").write_text(f"0 {uid} 1\n")
    Path(f"/proc/{pid}/setgroups").write_text("deny\n")
    Path(f"/proc/{pid}/gid_map").write_text(f"0 {gid} 1\n")
    return uid, gid
