"""A seeded, stratified sample of mutmut's mutants, per module, with a 95 % interval.

``make mutation`` runs every mutant (``[tool.mutmut]`` in pyproject.toml): hours for
``dhlab/ik/`` alone on 2 cores. This script measures a random sample instead, so that the
score is an estimate with an honest interval, in a time that is known beforehand:

1. copy the working tree to ``artifacts/mutation-sample/<package>/`` and give the copy its own
   ``[tool.mutmut]``: the package's modules, a focused test selection (tests that judge by
   an independent oracle), mutmut's fail-fast (``-x``), a per-mutant CPU limit;
2. let mutmut generate the mutants (of the lines the selection covers) and collect its stats
   (which tests run which function, and how long they take);
3. draw ``--per-module`` mutants of every module with a fixed seed (all of them if fewer),
   print the worst-case time (every sampled mutant surviving its tests), and run
   ``mutmut run --max-children 2 <names>`` on them;
4. print a table per module: mutants, sampled, killed, timeout, survived, no tests, other,
   score and its 95 % Wilson interval; and the package's score, the modules weighted by their
   number of mutants (a stratified estimate), with a Wilson interval of its effective size.

A timeout counts as killed (as mutmut counts it); a mutant that no test runs ("no tests")
counts as survived. ``--rerun-survivors`` copies the current ``tests/`` into the copy and runs
the sampled survivors again (after new tests were written). The tables go to
``artifacts/mutation-sample/<package>/report.md`` and the survivors' diffs to ``survivors.diff``.

Usage::

    nice -n 19 .venv/bin/python tools/mutation_sample.py ik --per-module 30
    nice -n 19 .venv/bin/python tools/mutation_sample.py grading --per-module 20
    nice -n 19 .venv/bin/python tools/mutation_sample.py ik --rerun-survivors

The interval (Wilson 1927, "Probable inference, the law of succession, and statistical
inference", J. Am. Stat. Assoc. 22, 209-212) of ``k`` killed of ``n``, at ``z = 1.96``:

    (p + z^2/2n -/+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n),   p = k/n

>>> [round(x, 3) for x in wilson(36, 40)]
[0.769, 0.96]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORK = ROOT / "artifacts" / "mutation-sample"
Z95 = 1.96

# The focused selection per package: the tests that judge IK by FK and plain numpy (the
# oracle in tests/oracle.py, tests/helpers_ik.py), and the grading tests for grading/.
PACKAGES = {
    "ik": {
        "mutate": ["dhlab/ik/*"],
        "tests": [
            "tests/test_ik_*.py",
            "tests/test_singular_ik.py",
            "tests/test_singular_rank.py",
            "tests/test_subproblems.py",
            "tests/test_branch_names.py",
        ],
    },
    "grading": {
        "mutate": ["dhlab/grading/*"],
        "tests": [
            "tests/test_grading.py",
            "tests/test_grading_*.py",
            "tests/grading/",
            "tests/test_exercises.py",  # the exercises' graders (dhlab/grading/exercises/)
            "tests/test_exercise_*.py",
        ],
        # the sandbox's child imports dhlab through the editable install's .pth, not the
        # parent's sys.path: a copy of the venv (hard links) whose .pth names the mutants
        "own_venv": True,
    },
}
# Tests that fail on the unmutated code are left out (mutmut needs a green clean run); the
# report names them. Fill in from `pytest` on the tree being measured.
DESELECT = [
    # (none: the sp6 batch/scalar test that failed on 2337480 passes since the real quartic)
]


# --rerun-survivors runs these again: the survivors (after new tests), and the timeouts (with
# the limit of this run: a timeout counts as killed, so it is checked once more)
# (and those a stopped first run did not reach)
RERUN = ("survived", "no tests", "timeout", "not checked")


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of ``k`` successes in ``n`` trials (``n`` may be fractional)."""
    if n <= 0:
        return 0.0, 1.0
    p = k / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    d = 1 + z * z / n
    return max(0.0, (centre - half) / d), min(1.0, (centre + half) / d)


def stratified(rows: list[dict]) -> tuple[float, float, float]:
    """The package's score from per-module samples, weighted by each module's mutants.

    p = sum_h W_h p_h, var = sum_h W_h^2 (1 - n_h/N_h) p_h (1 - p_h) / (n_h - 1), W_h = N_h/N;
    the interval is Wilson's at the effective size n_eff = p (1 - p) / var (Kish).
    """
    rows = [r for r in rows if r["sampled"]]
    total = sum(r["mutants"] for r in rows)
    p = sum(r["mutants"] / total * r["score"] for r in rows)
    var = 0.0
    for r in rows:
        n, big, ph = r["sampled"], r["mutants"], r["score"]
        if n > 1 and n < big:
            var += (big / total) ** 2 * (1 - n / big) * ph * (1 - ph) / (n - 1)
    if var <= 0:
        n_eff = float(sum(r["sampled"] for r in rows))
    else:
        n_eff = p * (1 - p) / var
    lo, hi = wilson(p * n_eff, n_eff)
    return p, lo, hi


def tracked_files() -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    return [Path(p) for p in out.splitlines() if p and not p.startswith("artifacts/")]


def copy_tree(dest: Path) -> None:
    for rel in tracked_files():
        src = ROOT / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)


def sync_tests(tree: Path, cfg: str) -> None:
    """The current tests/ and config into the copy (mutmut re-collects stats of changed tests)."""
    for dest in (tree / "tests", tree / "mutants" / "tests"):
        shutil.copytree(ROOT / "tests", dest, dirs_exist_ok=True)
    write_config(tree, cfg)
    text = (tree / "pyproject.toml").read_text()
    (tree / "pyproject.toml").write_text(
        text.replace("mutate_only_covered_lines = true", "mutate_only_covered_lines = false")
    )
    shutil.copy2(tree / "pyproject.toml", tree / "mutants" / "pyproject.toml")


def mutmut_table(package: str, max_children: int, multiplier: float, constant: float) -> str:
    spec = PACKAGES[package]
    tests = sorted(
        {str(p.relative_to(ROOT)) + ("/" if p.is_dir() else "") for t in spec["tests"] for p in ROOT.glob(t)}
    )
    selection = tests + [a for d in DESELECT for a in ("--deselect", d)] + ["-p", "no:cacheprovider"]
    xdist = ["-n", str(max_children)] if max_children > 1 else []
    lines = [
        "[tool.mutmut]",
        "# written by tools/mutation_sample.py for this copy only",
        'source_paths = ["dhlab/"]',
        f"only_mutate = {json.dumps(spec['mutate'])}",
        f"pytest_add_cli_args_test_selection = {json.dumps(selection)}",
        f"pytest_add_cli_args_stats_run = {json.dumps(xdist)}",
        f"pytest_add_cli_args_clean_run = {json.dumps(xdist)}",
        "mutate_only_covered_lines = true",
        f"timeout_multiplier = {multiplier}",
        f"timeout_constant = {constant}",
        "use_git_change_detection = false",
        'also_copy = ["exercises/", "benchmarks/", "tools/", "README.md", "Makefile"]',
        "",
    ]
    return "\n".join(lines)


def write_config(tree: Path, table: str) -> None:
    text = (ROOT / "pyproject.toml").read_text()
    text = re.sub(r"\[tool\.mutmut\]\n(?:(?!\n\[).)*\n", table + "\n", text, count=1, flags=re.S)
    (tree / "pyproject.toml").write_text(text)


# Step 2 runs inside the copy, with mutmut's own functions (mutmut 3.10): generate the mutants
# (after a coverage run of the selection) and collect the stats, then list every mutant with
# the time its tests take. `mutmut run <names>` later reuses both.
_GENERATE = r"""
import json, os, sys
from mutmut.__main__ import (copy_also_copy_files, copy_src_dir, collect_or_load_stats,
    create_mutants, estimated_worst_case_time, setup_source_paths, store_lines_covered_by_tests)
from mutmut.configuration import config, get_mutants_dir
from mutmut.mutation.data import SourceFileMutationData
from mutmut.mutation.trampoline import set_mutant_under_test
from mutmut.utils.file_utils import walk_mutatable_files
from mutmut.workers.isolation import get_mutant_runner

children = int(sys.argv[1])
set_mutant_under_test("mutant_generation")
config()
os.makedirs(get_mutants_dir(), exist_ok=True)
copy_src_dir(); copy_also_copy_files(); setup_source_paths(); store_lines_covered_by_tests()
create_mutants(children)
collect_or_load_stats(get_mutant_runner(children))
out = {}
for path in walk_mutatable_files():
    m = SourceFileMutationData(path=path)
    m.load()
    out[str(path)] = {k: estimated_worst_case_time(k.replace("__init__.", "")) for k in m.exit_code_by_key}
json.dump(out, open("mutants.json", "w"), indent=0)
"""

_RESULTS = r"""
import json
from mutmut.mutation.data import SourceFileMutationData
from mutmut.stats import status_by_exit_code
from mutmut.utils.file_utils import walk_mutatable_files
out = {}
for path in walk_mutatable_files():
    m = SourceFileMutationData(path=path)
    m.load()
    out.update({k: status_by_exit_code[v] for k, v in m.exit_code_by_key.items()})
json.dump(out, open("status.json", "w"), indent=0)
"""


PYTHON = [sys.executable]


def py(tree: Path, code: str, *args: str) -> None:
    subprocess.run([*PYTHON, "-c", code, *args], cwd=tree, check=True)


def mutmut(tree: Path, *args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([*PYTHON, "-m", "mutmut", *args], cwd=tree, **kw)


def own_venv(work: Path, tree: Path) -> str:
    """A hard-linked copy of this venv whose editable dhlab points at the copy's mutants."""
    venv = work / "venv"
    if not venv.exists():
        subprocess.run(["cp", "-al", sys.prefix, str(venv)], check=True)
    site = venv / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    for pth in site.glob("__editable__.dhlab*.pth"):
        pth.unlink()  # a hard link: never write through it
        pth.write_text(f"{tree / 'mutants'}\n")
    return str(venv / "bin" / "python")


def draw(mutants: dict, per_module: int, seed: int) -> dict:
    """``per_module`` names of each module's mutants, the same for the same seed and mutants."""
    sample = {}
    for path, names in sorted(mutants.items()):
        keys = sorted(names)
        rng = random.Random(f"{seed}:{path}")
        sample[path] = sorted(rng.sample(keys, min(per_module, len(keys))))
    return sample


def minutes(seconds: float) -> str:
    return f"{seconds / 60:.1f} min"


def table(mutants: dict, sample: dict, status: dict) -> tuple[list[dict], str]:
    rows = []
    for path in sorted(mutants):
        names = sample.get(path, [])
        st = [status.get(n, "not checked") for n in names]
        unrun = st.count("not checked")  # a stopped run: left out of the score, and said so
        st = [x for x in st if x != "not checked"]
        killed, timeout = st.count("killed"), st.count("timeout")
        survived, none = st.count("survived"), st.count("no tests")
        other = len(st) - killed - timeout - survived - none
        score = (killed + timeout) / len(st) if st else 0.0
        rows.append(
            dict(
                module=path,
                mutants=len(mutants[path]),
                sampled=len(st),
                killed=killed,
                timeout=timeout,
                survived=survived,
                no_tests=none,
                other=other,
                unrun=unrun,
                score=score,
            )
        )
    head = "| module | mutants | sampled | killed | timeout | survived | no tests | other | score | 95 % interval |"
    lines = [head, "|---|---|---|---|---|---|---|---|---|---|"]
    if any(r["unrun"] for r in rows):
        lines.insert(0, "not run (left out): " + ", ".join(f"`{r['module']}` {r['unrun']}" for r in rows if r["unrun"]))
        lines.insert(1, "")
    for r in rows:
        if not r["mutants"]:
            continue
        if not r["sampled"]:
            lines.append(f"| `{r['module']}` | {r['mutants']} | 0 | | | | | | not run | |")
            continue
        lo, hi = wilson(r["killed"] + r["timeout"], r["sampled"])
        lines.append(
            f"| `{r['module']}` | {r['mutants']} | {r['sampled']} | {r['killed']} | {r['timeout']} | "
            f"{r['survived']} | {r['no_tests']} | {r['other']} | {100 * r['score']:.1f} % | "
            f"{100 * lo:.0f}-{100 * hi:.0f} % |"
        )
    p, lo, hi = stratified(rows)
    n = sum(r["sampled"] for r in rows)
    k = sum(r["killed"] + r["timeout"] for r in rows)
    lines.append(
        f"| **all** | {sum(r['mutants'] for r in rows)} | {n} | {sum(r['killed'] for r in rows)} | "
        f"{sum(r['timeout'] for r in rows)} | {sum(r['survived'] for r in rows)} | "
        f"{sum(r['no_tests'] for r in rows)} | {sum(r['other'] for r in rows)} | "
        f"**{100 * p:.1f} %** (weighted; pooled {100 * k / max(n, 1):.1f} %) | {100 * lo:.1f}-{100 * hi:.1f} % |"
    )
    return rows, "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("package", choices=sorted(PACKAGES))
    ap.add_argument("--per-module", type=int, default=30, help="mutants drawn per module (all if fewer)")
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--max-children", type=int, default=2)
    # mutmut stops a mutant after m (t + c) s of wall clock (and 2 m (t + c) s of CPU), t its
    # tests' time in the stats run: generous, since the machine is shared (a test that took 0.5 s
    # in the stats run took 10 s at a load of 15, and a timeout counts as killed)
    ap.add_argument("--timeout-multiplier", type=float, default=10.0, help="mutmut's m: wall limit m (t + c)")
    ap.add_argument("--timeout-constant", type=float, default=10.0, help="mutmut's c, seconds")
    ap.add_argument(
        "--rerun-survivors", action="store_true", help="copy tests/ again, rerun the sampled survivors and timeouts"
    )
    ap.add_argument("--report-only", action="store_true", help="print the table of the last run")
    ap.add_argument("--dry-run", action="store_true", help="generate, draw and print the ETA; run nothing")
    ap.add_argument("--reuse", action="store_true", help="reuse the mutants and stats of the last generation")
    args = ap.parse_args(argv)

    work = WORK / args.package
    tree = work / "tree"
    cfg = mutmut_table(args.package, args.max_children, args.timeout_multiplier, args.timeout_constant)
    t0 = time.monotonic()
    if PACKAGES[args.package].get("own_venv") and (work / "venv").exists():
        PYTHON[:] = [own_venv(work, tree)]
    if args.rerun_survivors:
        sync_tests(tree, cfg)
        sample = json.loads((work / "sample.json").read_text())
        py(tree, _RESULTS)  # the first run's results (also when it was stopped), kept beside the new ones
        status = json.loads((tree / "status.json").read_text())
        if not (work / "status-first.json").exists():
            shutil.copy2(tree / "status.json", work / "status-first.json")
        names = [n for ns in sample.values() for n in ns if status.get(n) in RERUN]
        print(f"re-running {len(names)} sampled survivors and timeouts with the current tests/", flush=True)
    elif not args.report_only:
        if args.reuse and (tree / "mutants.json").exists():
            sync_tests(tree, cfg)
        else:
            if work.exists():
                shutil.rmtree(work)
            tree.mkdir(parents=True)
            copy_tree(tree)
            write_config(tree, cfg)
            if PACKAGES[args.package].get("own_venv"):
                PYTHON[:] = [own_venv(work, tree)]
            print(f"[{minutes(time.monotonic() - t0)}] generating mutants and stats in {tree}", flush=True)
            py(tree, _GENERATE, str(args.max_children))
        mutants = json.loads((tree / "mutants.json").read_text())
        sample = draw(mutants, args.per_module, args.seed)
        (work / "sample.json").write_text(json.dumps(sample, indent=1))
        names = [n for ns in sample.values() for n in ns]
        worst = sum(mutants[p][n] for p, ns in sample.items() for n in ns)
        print(
            f"[{minutes(time.monotonic() - t0)}] {sum(map(len, mutants.values()))} mutants in "
            f"{len(mutants)} modules; sampled {len(names)} (seed {args.seed}, {args.per_module} per module). "
            f"ETA at most {minutes(worst / args.max_children)} of test time if every one survived "
            f"(killed mutants stop at their first failing test; plus ~2 clean runs of the selection)",
            flush=True,
        )
        if args.dry_run:
            return 0
    if not args.report_only:
        # mutate_only_covered_lines only decides which mutants exist, and they exist now:
        # switching it off spares `mutmut run` a second coverage run of the whole selection.
        text = (
            (tree / "pyproject.toml")
            .read_text()
            .replace("mutate_only_covered_lines = true", "mutate_only_covered_lines = false")
        )
        (tree / "pyproject.toml").write_text(text)
        done = mutmut(tree, "run", "--max-children", str(args.max_children), *names)
        print(f"[{minutes(time.monotonic() - t0)}] mutmut done", flush=True)
        if done.returncode:
            print(f"mutmut failed (exit {done.returncode}): see its output above; no table", file=sys.stderr)
            return done.returncode

    py(tree, _RESULTS)
    mutants = json.loads((tree / "mutants.json").read_text())
    sample = json.loads((work / "sample.json").read_text())
    status = json.loads((tree / "status.json").read_text())
    if (work / "status-first.json").exists():
        # a changed test selection makes mutmut forget every result: the re-run's stand where it
        # ran a mutant, the first run's elsewhere
        before = json.loads((work / "status-first.json").read_text())
        status = {**before, **{k: v for k, v in status.items() if v != "not checked"}}
        (tree / "status.json").write_text(json.dumps(status, indent=0))
    rows, md = table(mutants, sample, status)
    if (work / "status-first.json").exists():
        _, first = table(mutants, sample, before)
        md = f"first run (the tests before --rerun-survivors):\n\n{first}\n\nnow:\n\n{md}"
    survivors = [n for ns in sample.values() for n in ns if status.get(n) in ("survived", "no tests")]
    with open(work / "survivors.diff", "w") as f:
        for n in survivors:
            f.write(f"## {n} ({status[n]})\n")
            f.write(mutmut(tree, "show", n, capture_output=True, text=True).stdout + "\n")
    header = (
        f"mutmut 3.10 sample of `{args.package}` (seed {args.seed}, {args.per_module} per module); "
        "a timeout counts as killed, 'no tests' as survived; deselected: "
        + (", ".join(f"`{d}`" for d in DESELECT) or "none")
    )
    (work / "report.md").write_text(header + "\n\n" + md + "\n")
    print(header + "\n\n" + md)
    print(f"\nsurvivors ({len(survivors)}): {work / 'survivors.diff'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
