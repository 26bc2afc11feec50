"""Run a student's notebook in a bubblewrap sandbox, and read back plain JSON.

:func:`run` starts ``bwrap`` (Debian's ``bubblewrap``) around ``python _child.py`` (see
:mod:`dhlab.grading._child`), sends the job as JSON on stdin and reads one JSON record per
line from its stdout. The sandbox

* sees the system (``/usr``), the Python installation and the virtualenv read-only;
* sees the exercise's view of dhlab (:mod:`dhlab.grading._view`) where dhlab is installed,
  so the grader's reference code, the solutions and the forbidden modules are not there;
* has a private, empty home (holding a read-only copy of its own notebook) and ``/tmp``, both
  small tmpfs, no network (``--unshare-net``), its own pid namespace (``--unshare-pid``: it
  cannot see or signal another process, and everything it forks dies with it) and dies with
  the grader (``--die-with-parent``);
* runs under rlimits on memory, CPU time, file size and processes; when the grader runs as
  root (where ``RLIMIT_NPROC`` does not apply) it also gets its own ``pids`` and ``memory``
  cgroup when ``/sys/fs/cgroup`` allows it;
* has its output capped: the student's prints are counted, not kept, and the parent reads at
  most :data:`READ_LIMIT` bytes.

Without bubblewrap (macOS, Windows, a kernel without user namespaces) :func:`run` starts the
same child as a plain subprocess with the view on ``PYTHONPATH``: the feedback is the same,
but nothing is isolated, and the result says so (``isolated=False``).

Why a sandbox can die of signal 9, and how the result tells the cases apart
(:func:`explain_exit`): the grader's own time limit (it kills the sandbox and says so); the
CPU limit (the kernel sends SIGXCPU, then SIGKILL; the rusage shows the CPU time); the
sandbox's memory cgroup (its ``oom_kill`` count); the machine's out-of-memory killer
(``/proc/vmstat`` ``oom_kill`` grew while it ran); or the student's own code (the child's
audit hook saw ``os.kill``, a subprocess or ctypes). ``RLIMIT_AS`` never sends a signal: an
allocation past it fails with ``MemoryError``.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from ._view import package_dir, robots_dir

__all__ = ["Limits", "SandboxResult", "bwrap_available", "run", "explain_exit"]

log = logging.getLogger(__name__)

READ_LIMIT = 20_000_000  # bytes read from the sandbox's stdout in all
LINE_LIMIT = 1_000_000  # a longer line is not a record
SANDBOX_HOME = "/home/student"


@dataclass(frozen=True)
class Limits:
    """The limits of one sandbox run (seconds, MiB, counts)."""

    case_timeout: float = 2.0  # one call of a student function
    task_timeout: float = 30.0  # all the calls of one task
    notebook_timeout: float = 30.0  # running the notebook's cells
    total_timeout: float = 180.0  # the whole sandbox, wall clock; then it is killed
    memory_mb: int = 2048  # RLIMIT_AS (and the memory cgroup when there is one)
    cpu_seconds: int = 120  # RLIMIT_CPU
    file_mb: int = 20  # RLIMIT_FSIZE, and the size of the tmpfs home and /tmp
    processes: int = 64  # RLIMIT_NPROC (pids.max of the cgroup)
    output_limit: int = 10_000  # characters of the student's prints kept (the rest is counted)


@dataclass
class SandboxResult:
    records: list
    problem: str | None = None
    isolated: bool = True
    signal: int | None = None
    machine_kill: bool = False
    notes: list = field(default_factory=list)


# ---------------------------------------------------------------------- availability
_bwrap_ok: dict = {}


def bwrap_available() -> bool:
    """True when ``bwrap`` is installed and can create the namespaces here (tested once)."""
    exe = shutil.which("bwrap")
    if exe is None:
        return False
    if exe not in _bwrap_ok:
        try:
            p = subprocess.run(
                [exe, "--unshare-all", "--die-with-parent", "--ro-bind", "/", "/", "true"],
                capture_output=True,
                timeout=20,
            )
            _bwrap_ok[exe] = p.returncode == 0
            if p.returncode:
                log.warning("bwrap cannot create a sandbox here: %s", p.stderr.decode(errors="replace").strip())
        except (OSError, subprocess.TimeoutExpired):
            _bwrap_ok[exe] = False
    return _bwrap_ok[exe]


# ------------------------------------------------------------------------- commands
def _system_binds() -> list:
    args = []
    for d in ("/usr", "/lib", "/lib64", "/lib32", "/bin", "/sbin"):
        p = Path(d)
        if p.is_symlink():
            args += ["--symlink", os.readlink(p), d]
        elif p.is_dir():
            args += ["--ro-bind", d, d]
    for f in (
        "/etc/ld.so.cache",
        "/etc/ld.so.conf",
        "/etc/ld.so.conf.d",
        "/etc/localtime",
        "/etc/fonts",
        "/etc/alternatives",
        "/etc/mime.types",
    ):
        args += ["--ro-bind-try", f, f]
    return args


def _python_binds() -> list:
    """The Python installation, the virtualenv and its site-packages, read-only."""
    import site

    roots = {Path(sys.base_prefix).resolve(), Path(sys.prefix).resolve(), Path(sys.prefix)}
    roots |= {Path(p) for p in site.getsitepackages() if Path(p).is_dir()}
    exe = Path(sys.executable)
    roots |= {exe.parent, exe.resolve().parent.parent}
    args = []
    for r in sorted(roots, key=lambda p: len(str(p))):
        if str(r).startswith(("/usr/", "/lib")) or r == Path("/usr") or str(r) == "/":
            continue
        args += ["--ro-bind", str(r), str(r)]
    return args


def _bwrap_command(view: Path, notebook: Path | None, limits: Limits) -> list:
    size = str(limits.file_mb * 2**20)
    # the empty /tmp and home come first: binds made after them show through, so a virtualenv or a
    # clone that lives under /tmp (a CI checkout, say) is still there, read-only, inside the sandbox
    cmd = [
        shutil.which("bwrap"),
        "--unshare-all",
        "--die-with-parent",
        "--new-session",
        "--hostname",
        "grader",
        *_system_binds(),
        "--proc",
        "/proc",
        "--dev",
        "/dev",
        "--size",
        size,
        "--tmpfs",
        "/tmp",
        "--size",
        size,
        "--tmpfs",
        SANDBOX_HOME,
        *_python_binds(),
        "--ro-bind",
        str(view / "dhlab"),
        str(package_dir()),
    ]
    if (view / "robots").is_dir() and robots_dir() is not None:
        cmd += ["--ro-bind", str(view / "robots"), str(robots_dir())]
    cmd += ["--ro-bind", str(view / "_grader"), "/grader"]
    if notebook is not None:
        cmd += ["--ro-bind", str(notebook), f"{SANDBOX_HOME}/{notebook.name}"]
    cmd += ["--chdir", SANDBOX_HOME, "--clearenv"]
    for k, v in _environment(limits).items():
        cmd += ["--setenv", k, v]
    cmd += ["--", sys.executable, "-I", "-B", "/grader/_child.py"]
    return cmd


def _environment(limits: Limits) -> dict:
    env = {
        "HOME": SANDBOX_HOME,
        "TMPDIR": "/tmp",
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "LANG": "C.UTF-8",
        "DHLAB_GRADING": "1",
        "MPLBACKEND": "Agg",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        "PYTHONIOENCODING": "utf-8",
        "PYTHONHASHSEED": "0",
    }
    # mutation testing (tools/mutation_sample.py, mutmut) names the mutant under test here; the
    # child's copy of _child.py reads it, so a mutant of the child is exercised in the sandbox too
    if os.environ.get("MUTANT_UNDER_TEST"):
        env["MUTANT_UNDER_TEST"] = os.environ["MUTANT_UNDER_TEST"]
    return env


# ---------------------------------------------------------------------- cgroups (root)
class _Cgroups:
    """Per-sandbox ``pids`` and ``memory`` cgroups (v1 or v2) when the grader may make them."""

    def __init__(self, limits: Limits):
        self.dirs, self.procs = [], []
        if os.geteuid() != 0:
            return
        name = f"dhlab-grade-{os.getpid()}-{uuid.uuid4().hex[:12]}"  # the grader's pid: whose it is
        base = Path("/sys/fs/cgroup")
        if (base / "cgroup.controllers").exists():  # cgroup v2: one group with both controllers
            d = base / name
            try:
                d.mkdir()
                (d / "pids.max").write_text(str(limits.processes))
                (d / "memory.max").write_text(str(limits.memory_mb * 2**20))
                self.dirs.append(d)
                self.procs.append(str(d / "cgroup.procs"))
            except OSError:
                if d.is_dir() and not self.dirs:
                    d.rmdir()
            return
        wanted = {
            "pids": ("pids.max", str(limits.processes)),
            "memory": ("memory.limit_in_bytes", str(limits.memory_mb * 2**20)),
        }
        for ctl, (knob, value) in wanted.items():
            d = base / ctl / name
            try:
                d.mkdir()
                (d / knob).write_text(value)
                self.dirs.append(d)
                self.procs.append(str(d / "cgroup.procs"))
            except OSError:
                if d.is_dir():
                    d.rmdir()

    def wrap(self, cmd: list) -> list:
        """``cmd`` started by a shell that first moves itself into the cgroups."""
        if not self.procs:
            return cmd
        script = 'for f; do [ "$f" = -- ] && break; echo $$ > "$f" || exit 125; shift; done; shift; exec "$@"'
        return ["/bin/sh", "-c", script, "sh", *self.procs, "--", *cmd]

    def memory_oom_kills(self) -> int:
        for d in self.dirs:
            for f in (d / "memory.oom_control", d / "memory.events"):  # v1, v2
                if f.exists():
                    for line in f.read_text().splitlines():
                        if line.startswith("oom_kill "):
                            return int(line.split()[1])
        return 0

    def remove(self) -> None:
        for d in self.dirs:
            for _ in range(50):
                try:
                    d.rmdir()
                    break
                except OSError:
                    time.sleep(0.05)


def machine_oom_kills() -> int:
    """How many processes the kernel's out-of-memory killer has killed since boot (-1 if unknown)."""
    try:
        for line in Path("/proc/vmstat").read_text().splitlines():
            if line.startswith("oom_kill "):
                return int(line.split()[1])
    except OSError:
        pass
    return -1


# ---------------------------------------------------------------------------- running
def _reader(stream, out: list, limit: int):
    total = 0
    while True:
        chunk = stream.read(65536)
        if not chunk:
            break
        if total < limit:
            out.append(chunk[: limit - total])
        total += len(chunk)


def _parse(data: bytes) -> list:
    records = []
    for line in data.split(b"\n"):
        if not line or len(line) > LINE_LIMIT:
            continue
        try:
            rec = json.loads(line)
        except (json.JSONDecodeError, UnicodeDecodeError):
            continue
        if isinstance(rec, dict):
            records.append(rec)
    return records


def run(
    cells, tasks, view: Path, limits: Limits = Limits(), notebook: Path | None = None, sandbox: bool = True
) -> SandboxResult:
    """Run the cells and the task calls in a sandbox; the records and why it stopped, if it did."""
    job = json.dumps(
        {
            "cells": cells,
            "tasks": tasks,
            "case_timeout": limits.case_timeout,
            "task_timeout": limits.task_timeout,
            "notebook_timeout": limits.notebook_timeout,
            "output_limit": limits.output_limit,
            "limits": {
                "memory_mb": limits.memory_mb,
                "cpu_seconds": limits.cpu_seconds,
                "file_mb": limits.file_mb,
                "processes": limits.processes,
            },
        }
    ).encode()
    isolated = sandbox and bwrap_available()
    groups = _Cgroups(limits) if isolated else None
    with tempfile.TemporaryDirectory(prefix="dhlab-grade-") as tmp:
        nb_copy = None
        if notebook is not None:
            nb_copy = Path(tmp) / Path(notebook).name
            shutil.copyfile(notebook, nb_copy)
            nb_copy.chmod(0o444)
        if isolated:
            cmd, env, cwd = groups.wrap(_bwrap_command(view, nb_copy, limits)), {}, tmp
        else:
            env = dict(_environment(limits), PYTHONPATH=str(view), PATH=os.environ.get("PATH", ""))
            if "SYSTEMROOT" in os.environ:  # pragma: no cover - Windows
                env["SYSTEMROOT"] = os.environ["SYSTEMROOT"]
            cmd, cwd = [sys.executable, "-s", "-B", str(view / "_grader" / "_child.py")], tmp
        oom_before = machine_oom_kills()
        start = time.monotonic()
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            cwd=cwd,
            env=env,
            start_new_session=True,
        )
        out, err = [], []
        readers = [
            threading.Thread(target=_reader, args=(proc.stdout, out, READ_LIMIT), daemon=True),
            threading.Thread(target=_reader, args=(proc.stderr, err, 20_000), daemon=True),
        ]
        for t in readers:
            t.start()
        try:
            proc.stdin.write(job)
            proc.stdin.close()
        except OSError:
            pass
        killed = False
        status, usage = None, None
        while status is None:
            pid, st, ru = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                status, usage = st, ru
                break
            if time.monotonic() - start > limits.total_timeout:
                killed = True
                _kill(proc)
                _, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.02)
        proc.returncode = os.waitstatus_to_exitcode(status)
        if not isolated:
            _kill(proc)  # whatever the notebook left in its session
        for t in readers:
            t.join(timeout=2.0)
        for s in (proc.stdout, proc.stderr):
            try:
                s.close()
            except OSError:
                pass
        cg_oom = groups.memory_oom_kills() if groups else 0
        if groups:
            groups.remove()
    records = _parse(b"".join(out))
    res = SandboxResult(records, isolated=isolated)
    if killed:
        res.problem = (
            f"grading stopped after {limits.total_timeout:g} s (the notebook's code kept running); "
            "the results so far are kept"
        )
    elif not any(r.get("done") is True for r in records):
        res.problem, res.signal, res.machine_kill = explain_exit(
            proc.returncode,
            usage,
            isolated,
            records,
            limits,
            cg_oom,
            oom_before,
            machine_oom_kills(),
            b"".join(err).decode("utf-8", "replace"),
        )
    if res.problem:
        log.warning("%s", res.problem)
    return res


def _kill(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def explain_exit(code, usage, isolated, records, limits, cgroup_oom=0, oom_before=-1, oom_after=-1, stderr=""):
    """Why a sandbox ended without finishing: ``(problem, signal or None, killed by the machine)``."""
    sig = None
    if code is not None and code < 0:
        sig = -code
    elif isolated and code is not None and code > 128:  # bwrap reports a child's signal as 128 + N
        sig = code - 128
    own = sorted({r["event"] for r in records if isinstance(r.get("event"), str)})
    cpu = (usage.ru_utime + usage.ru_stime) if usage is not None else 0.0
    tail = " | ".join(stderr.strip().splitlines()[-3:])[:500]
    if sig is None and not records and stderr.lstrip().startswith("bwrap:"):
        return (
            f"the sandbox could not start (a problem of the grading machine, not of the notebook): {tail}",
            None,
            False,
        )
    if sig is None:
        return (
            f"the grading process ended early (exit code {code}): the notebook's code called exit() or "
            "os._exit(), or crashed Python" + (f": {tail}" if tail else ""),
            None,
            False,
        )
    name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else f"signal {sig}"
    if sig == signal.SIGXCPU or (sig == signal.SIGKILL and cpu >= limits.cpu_seconds - 0.5):
        return (
            f"the notebook's code used more than {limits.cpu_seconds} s of CPU time (the limit) and was "
            f"stopped ({name})",
            sig,
            False,
        )
    if sig == signal.SIGKILL and cgroup_oom > 0:
        return (
            f"the notebook's code used more than {limits.memory_mb} MiB of memory (the limit) and was "
            "stopped (signal 9)",
            sig,
            False,
        )
    if sig == signal.SIGKILL and oom_before >= 0 and oom_after > oom_before:
        return (
            "killed by the machine (out of memory: the kernel's OOM killer ran while this notebook was "
            "graded), not by your code",
            sig,
            True,
        )
    if own:
        return (f"your code ended with signal {sig} ({name}); it used {', '.join(own)}", sig, False)
    if sig == signal.SIGKILL:
        return (
            "killed by the machine (out of memory?): signal 9 came from outside the sandbox, nothing in "
            "your code sent it",
            sig,
            True,
        )
    return (
        f"your code ended with signal {sig} ({name}): it crashed Python" + (f": {tail}" if tail else ""),
        sig,
        False,
    )
