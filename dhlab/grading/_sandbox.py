"""Run a student's notebook code in a separate Python process, safely.

The parent (:func:`run_notebook`) sends a job as JSON on stdin; the child
(``python -m dhlab.grading._sandbox``) answers with one JSON line per event on its stdout.
In the child:

* the memory is bounded (``resource.setrlimit(RLIMIT_AS)``) and so is the size of any file
  it writes;
* the student's prints go to a buffer that keeps the first ``output_limit`` characters and
  only counts the rest; file descriptors 1 and 2 point at ``/dev/null``, so output from C code
  is dropped too, and the results travel on a private copy of the original stdout;
* the parts of dhlab the exercise disables are switched off before any student code runs;
* the cells run under one time limit, and each call of a student function under another
  (``signal.setitimer``); the timeout is a ``BaseException``, so ``except Exception`` in the
  student's code does not swallow it. After a timeout the rest of that task is skipped.

The parent also kills the child after ``total_timeout`` seconds and keeps the lines that
arrived. Whatever happens in the child becomes feedback; the parent never raises because
of student code.
"""

from __future__ import annotations

import io
import json
import linecache
import logging
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path

import numpy as np

__all__ = ["encode", "decode", "plain", "run_notebook", "call_cases"]

log = logging.getLogger(__name__)

VALUE_LIMIT = 200_000  # characters of JSON per returned value


# ------------------------------------------------------------------ (de)serialisation
def encode(x):
    """Arguments to JSON-able data: arrays and tuples are marked so they come back as such."""
    if isinstance(x, np.ndarray):
        return {"__nd__": x.tolist()}
    if isinstance(x, tuple):
        return {"__tuple__": [encode(v) for v in x]}
    if isinstance(x, list):
        return [encode(v) for v in x]
    if isinstance(x, dict):
        return {str(k): encode(v) for k, v in x.items()}
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    return x


def decode(x):
    if isinstance(x, dict):
        if "__nd__" in x:
            return np.array(x["__nd__"], dtype=float)
        if "__tuple__" in x:
            return tuple(decode(v) for v in x["__tuple__"])
        return {k: decode(v) for k, v in x.items()}
    if isinstance(x, list):
        return [decode(v) for v in x]
    return x


def plain(x, depth=0):
    """A student's return value as JSON-able data; anything exotic becomes a description."""
    if depth > 20:
        return {"__repr__": "a value nested more than 20 levels deep"}
    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, (int, float)):
        return float(x) if isinstance(x, float) or abs(x) < 2**53 else {"__repr__": f"int {x}"}
    if isinstance(x, (np.floating, np.integer)):
        return float(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fiub" and x.size <= 100_000:
            return {"__nd__": x.astype(float).tolist()}
        return {"__repr__": f"an array of shape {x.shape} and dtype {x.dtype}"}
    if isinstance(x, tuple):
        return {"__tuple__": [plain(v, depth + 1) for v in x[:10_000]]}
    if isinstance(x, list):
        return [plain(v, depth + 1) for v in x[:10_000]]
    if isinstance(x, dict):
        return {str(k): plain(v, depth + 1) for k, v in list(x.items())[:1000]}
    try:
        text = repr(x)[:200]
    except Exception:  # noqa: BLE001 - a student's __repr__ may raise anything
        text = "?"
    return {"__repr__": f"a {type(x).__name__} object ({text})"}


def _decode_value(x):
    if isinstance(x, dict) and "__repr__" in x:
        return x
    return decode(x)


# -------------------------------------------------------------------------- calling
class _Timeout(BaseException):
    """Raised by the timer in the student's code; a BaseException so `except Exception` lets it pass."""


def _on_alarm(signum, frame):
    raise _Timeout()


def _where(exc) -> str:
    """'line 7 of ik_2r: c2 = ...' for the innermost frame of student code."""
    frames = traceback.extract_tb(exc.__traceback__)
    here = str(Path(__file__).parent)
    student = [f for f in frames if not f.filename.startswith(here)]
    if not student:
        return ""
    f = student[-1]
    where = f.filename if f.filename.startswith("<cell") else f"function {f.name}"
    line = f" `{f.line.strip()}`" if f.line else ""
    return f"{where}, line {f.lineno}{line}"


def _error(exc) -> dict:
    msg = f"{type(exc).__name__}: {exc}"
    return {"error": msg[:1000], "type": type(exc).__name__, "where": _where(exc)[:300]}


class _Timer:
    """``with _Timer(seconds):`` raises _Timeout in this thread after ``seconds`` (main thread only)."""

    def __init__(self, seconds):
        self.seconds = seconds
        self.active = threading.current_thread() is threading.main_thread() and seconds

    def __enter__(self):
        if self.active:
            self.old = signal.signal(signal.SIGALRM, _on_alarm)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, *exc):
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.old)
        return False


def call_cases(functions: dict, tasks: list, case_timeout: float, emit) -> None:
    """Call each task's student function on its cases and ``emit`` one record per call.

    ``tasks`` is ``[{"function": name, "cases": [encoded args, ...]}, ...]``; records are
    ``{"task", "i", "value"}``, ``{"task", "i", "error", "type", "where"}``,
    ``{"task", "i", "timeout": seconds}`` or ``{"task", "missing": why}``.
    """
    for job in tasks:
        name = job["function"]
        fn = functions.get(name)
        if fn is None:
            emit({"task": name, "missing": f"there is no function named `{name}`: run its cell, "
                                           "and keep the name and the arguments of the stub"})
            continue
        if not callable(fn):
            emit({"task": name, "missing": f"`{name}` is a {type(fn).__name__}, not a function"})
            continue
        for i, args in enumerate(job["cases"]):
            args = decode(args)
            try:
                with _Timer(case_timeout):
                    value = fn(*args)
                rec = {"task": name, "i": i, "value": plain(value)}
                if len(json.dumps(rec)) > VALUE_LIMIT:
                    rec = {"task": name, "i": i, "value": {"__repr__": "a value too large to grade "
                                                           f"(more than {VALUE_LIMIT} characters)"}}
            except _Timeout:
                emit({"task": name, "i": i, "timeout": case_timeout})
                break
            except BaseException as exc:  # noqa: BLE001 - any student error is feedback
                rec = {"task": name, "i": i, **_error(exc)}
            emit(rec)


# ---------------------------------------------------------------------------- child
class _BoundedText(io.TextIOBase):
    """A text stream that keeps the first ``limit`` characters and counts the rest."""

    def __init__(self, limit):
        self.limit, self.count, self.parts = limit, 0, []

    def writable(self):
        return True

    def write(self, s):
        s = str(s)
        kept = sum(len(p) for p in self.parts)
        if kept < self.limit:
            self.parts.append(s[: self.limit - kept])
        self.count += len(s)
        return len(s)

    def text(self):
        return "".join(self.parts)


def _child_main() -> None:
    job = json.loads(sys.stdin.read())
    results = os.fdopen(os.dup(1), "w", buffering=1, encoding="utf-8")
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    captured = _BoundedText(job["output_limit"])
    sys.stdout = sys.stderr = captured
    sys.stdin = io.StringIO("")
    try:
        import resource

        limit = job["memory_mb"] * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_FSIZE, (50 * 2**20, 50 * 2**20))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    except (ImportError, ValueError, OSError):  # pragma: no cover - not on every platform
        pass

    def emit(rec):
        results.write(json.dumps(rec) + "\n")

    from ._disable import disabled

    global _DISABLED  # keep a reference: a collected generator would run its `finally` and re-enable dhlab
    _DISABLED = disabled(job["disable"])
    _DISABLED.__enter__()  # never left: the process ends after grading
    namespace = {"__name__": "__main__", "__builtins__": __builtins__}
    start = time.monotonic()
    for number, source in job["cells"]:
        remaining = job["notebook_timeout"] - (time.monotonic() - start)
        filename = f"<cell {number}>"
        linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
        try:
            with _Timer(max(remaining, 0.01)):
                exec(compile(source, filename, "exec"), namespace)
        except _Timeout:
            emit({"cell": number, "timeout": job["notebook_timeout"]})
            break
        except BaseException as exc:  # noqa: BLE001
            emit({"cell": number, **_error(exc)})
    functions = {k: v for k, v in namespace.items()}
    call_cases(functions, job["tasks"], job["case_timeout"], emit)
    emit({"done": True, "output_chars": captured.count, "output_head": captured.text()[:2000]})
    results.close()
    os._exit(0)  # skip interpreter shutdown: student objects may misbehave in __del__


# --------------------------------------------------------------------------- parent
def run_notebook(cells, disable, tasks, case_timeout=2.0, notebook_timeout=20.0, total_timeout=120.0,
                 output_limit=10_000, memory_mb=2048) -> tuple[list, str | None]:
    """Run the cells and the task calls in a child process; returns ``(records, problem)``.

    ``problem`` is ``None`` when the child finished, else why it did not (killed after the
    time limit, crashed, ran out of memory).
    """
    job = json.dumps({"cells": cells, "disable": list(disable), "tasks": tasks, "case_timeout": case_timeout,
                      "notebook_timeout": notebook_timeout, "output_limit": output_limit,
                      "memory_mb": memory_mb})
    env = dict(os.environ, DHLAB_GRADING="1", MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", PYTHONIOENCODING="utf-8")
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "") if env.get("PYTHONPATH") else root
    problem = None
    with tempfile.TemporaryDirectory(prefix="dhlab-grade-") as cwd:
        try:
            proc = subprocess.run([sys.executable, "-m", "dhlab.grading._sandbox"], input=job.encode(),
                                  capture_output=True, timeout=total_timeout, cwd=cwd, env=env)
            out, err, code = proc.stdout, proc.stderr, proc.returncode
        except subprocess.TimeoutExpired as exc:
            out, err, code = exc.stdout or b"", exc.stderr or b"", None
            problem = (f"grading stopped after {total_timeout:g} s (the notebook's code kept running); "
                       "the results so far are kept")
    records = []
    for line in out.decode("utf-8", "replace").splitlines():
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            continue
        if "value" in rec:
            rec["value"] = _decode_value(rec["value"])
        records.append(rec)
    if problem is None and not any(r.get("done") for r in records):
        tail = err.decode("utf-8", "replace").strip().splitlines()[-3:]
        how = f"exit code {code}" if code is None or code >= 0 else f"signal {-code}"
        problem = (f"the grading process ended early ({how}: the notebook's code crashed Python, "
                   "ran out of memory or called exit)") + (": " + " | ".join(tail) if tail else "")
    if problem:
        log.warning("%s", problem)
    return records, problem


if __name__ == "__main__":
    _child_main()
