"""The kernel of this checkout against another source tree of firedevs on DEVStone, side by side.

Each run is a fresh interpreter whose ``firedevs`` is imported from one tree's ``src`` (through
``PYTHONPATH``, which comes before the installed package); the two trees alternate run by run
(this one first in odd repetitions, the other in even ones) and the table gives medians, so that
a change of the kernel is measured against its baseline in one sitting on one machine:

    git worktree add ../baseline COMMIT
    python -m benchmarks.compare_trees ../baseline --repeat 9
    python -m benchmarks.compare_trees ../baseline --cases HO --size 100 --json out.json
    python -m benchmarks.compare_trees ../baseline --instructions --size 50

Wall-clock times on a shared machine vary by 10 % and more from run to run. ``--instructions``
counts instead the machine instructions of ``run()`` (those of a worker that builds the model and
the simulator and runs it, less those of one that only builds them) under valgrind's cachegrind,
which does not depend on the load; it is about 50 times slower, so use a smaller size. Both trees must have ``firedevs.devs.devstone.build_devstone`` and ``Simulator``. The transition
counts of the two must agree in every run, or the script stops with an error.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from benchmarks.common import REPO_ROOT, BenchmarkError, format_table, median, ratio

MODULE = "benchmarks.compare_trees"
CASES = ("HO", "HI", "LI")


def worker(case: str, size: int, simulate: bool = True) -> dict[str, Any]:
    """One DEVStone run with whichever firedevs this interpreter imports (only the building of
    the model and the simulator, without ``simulate``)."""
    import firedevs
    from firedevs.devs import Simulator
    from firedevs.devs.devstone import DevstoneVariant, build_devstone

    started = time.perf_counter()
    model = build_devstone(DevstoneVariant(case), size, size)
    built = time.perf_counter()
    simulator = Simulator(model)
    initialised = time.perf_counter()
    stats = simulator.run() if simulate else simulator.stats
    finished = time.perf_counter()
    return {
        "source": str(Path(firedevs.__file__).resolve().parents[1]),
        "build_s": built - started,
        "init_s": initialised - built,
        "simulate_s": finished - initialised,
        "transitions": stats.transitions,
        "messages": stats.messages,
    }


def _spawn(tree: Path, case: str, size: int) -> dict[str, Any]:
    source = tree / "src"
    # Bytecode caches are written (by the warm-up run of each tree), so that no timed run
    # compiles a changed module first: its garbage would move the collector's schedule.
    env = dict(os.environ, PYTHONPATH=str(source))
    command = [sys.executable, "-m", MODULE, "--worker", case, str(size)]
    done = subprocess.run(command, cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=900, check=False)
    if done.returncode != 0:
        raise BenchmarkError(f"{' '.join(command)} with {source} failed ({done.returncode}):\n{done.stderr}")
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    if Path(result["source"]) != source.resolve():
        raise BenchmarkError(f"the worker imported firedevs from {result['source']}, not from {source}")
    return result


def _instructions(tree: Path, case: str, size: int, simulate: bool) -> int:
    """Machine instructions of one worker under cachegrind (without cache simulation)."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), PYTHONDONTWRITEBYTECODE="1", PYTHONHASHSEED="0")
    command = [
        "valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
        sys.executable, "-m", MODULE, "--worker", case, str(size), *([] if simulate else ["--no-run"]),
    ]
    done = subprocess.run(command, cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=3600, check=False)
    match = re.search(r"I\s+refs:\s+([\d,]+)", done.stderr)
    if done.returncode != 0 or match is None:
        raise BenchmarkError(f"{' '.join(command)} with {tree} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    return int(match.group(1).replace(",", ""))


def count_instructions(other: Path, cases: Sequence[str], size: int) -> str:
    """A table of the instructions of ``run()`` in both trees, per case."""
    if shutil.which("valgrind") is None:
        raise BenchmarkError("--instructions needs valgrind (apt-get install valgrind)")
    rows = []
    for case in cases:
        counts = {}
        for label, tree in (("this", REPO_ROOT), ("other", other)):
            counts[label] = _instructions(tree, case, size, True) - _instructions(tree, case, size, False)
            print(f"  {case} {label:<5} run() {counts[label] / 1e6:.1f} M instructions", file=sys.stderr, flush=True)
        rows.append([f"{case} {size}x{size}", counts["this"] / 1e6, counts["other"] / 1e6, ratio(counts["this"], counts["other"])])
    note = f"this = {REPO_ROOT}, other = {other}; machine instructions of run(), millions (valgrind cachegrind)"
    return format_table(["case", "M instr this", "M instr other", "this/other"], rows) + "\n" + note


def compare(other: Path, cases: Sequence[str], size: int, repeat: int) -> dict[str, Any]:
    """Run every case ``repeat`` times per tree, alternating them; medians and ratios."""
    trees = {"this": REPO_ROOT, "other": other}
    runs: dict[str, dict[str, list[dict[str, Any]]]] = {case: {"this": [], "other": []} for case in cases}
    for tree in trees.values():
        _spawn(tree, cases[0], 2)  # the warm-up: writes the bytecode caches
    for rep in range(repeat):
        order = ("this", "other") if rep % 2 == 0 else ("other", "this")
        for case in cases:
            for label in order:
                run = _spawn(trees[label], case, size)
                runs[case][label].append(run)
                print(
                    f"  [{rep + 1}/{repeat}] {case} {label:<5} init {run['init_s']:.3f}s simulate {run['simulate_s']:.3f}s",
                    file=sys.stderr,
                    flush=True,
                )
    summary: dict[str, Any] = {}
    for case in cases:
        counts = {(run["transitions"], run["messages"]) for label in trees for run in runs[case][label]}
        if len(counts) != 1:
            raise BenchmarkError(f"{case} {size}x{size}: the runs counted different work: {sorted(counts)}")
        entry: dict[str, Any] = {}
        for label in trees:
            mine = runs[case][label]
            entry[label] = {key: median([run[key] for run in mine]) for key in ("build_s", "init_s", "simulate_s")}
        entry["ratio_this_over_other"] = {
            key: ratio(entry["this"][key], entry["other"][key]) for key in ("init_s", "simulate_s")
        }
        summary[case] = entry
    return {"this": str(REPO_ROOT), "other": str(other), "size": size, "repeat": repeat, "cases": summary}


def format_comparison(result: dict[str, Any]) -> str:
    header = ["case", "init this", "init other", "this/other", "sim this", "sim other", "this/other"]
    rows = []
    for case, entry in result["cases"].items():
        this, other, r = entry["this"], entry["other"], entry["ratio_this_over_other"]
        rows.append(
            [f"{case} {result['size']}x{result['size']}", this["init_s"], other["init_s"], r["init_s"],
             this["simulate_s"], other["simulate_s"], r["simulate_s"]]
        )
    note = f"this = {result['this']}, other = {result['other']}; medians of {result['repeat']} fresh interpreters each"
    return format_table(header, rows) + "\n" + note


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=f"python -m {MODULE}", description=__doc__.splitlines()[0])
    parser.add_argument("--worker", nargs=2, metavar=("CASE", "SIZE"), help=argparse.SUPPRESS)
    parser.add_argument("--no-run", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--instructions", action="store_true", help="count run()'s instructions under valgrind")
    parser.add_argument("other", nargs="?", type=Path, help="the other checkout (a directory holding src/firedevs)")
    parser.add_argument("--cases", default=",".join(CASES), help="comma-separated DEVStone variants (default HO,HI,LI)")
    parser.add_argument("--size", type=int, default=100, help="width = depth (default 100)")
    parser.add_argument("--repeat", type=int, default=7, help="runs per tree and case (default 7)")
    parser.add_argument("--json", type=Path, help="also write the medians to this file")
    args = parser.parse_args(argv)
    if args.worker:
        case, size = args.worker
        print(json.dumps(worker(case, int(size), simulate=not args.no_run)))
        return 0
    if args.other is None or not (args.other / "src" / "firedevs").is_dir():
        parser.error("give the other checkout: a directory holding src/firedevs")
    cases = [case for case in args.cases.split(",") if case]
    unknown = sorted(set(cases) - set(CASES))
    if unknown or args.size < 1 or args.repeat < 1:
        parser.error(f"cases must be among {CASES} (got {unknown}), size and repeat >= 1")
    try:
        if args.instructions:
            print(count_instructions(args.other.resolve(), cases, args.size))
            return 0
        result = compare(args.other.resolve(), cases, args.size, args.repeat)
    except BenchmarkError as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    print(format_comparison(result))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
