"""`firedevs bench`: benchmarks that print their figures (never timed unit tests)."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

from firedevs.cli._memory import MIN_BYTES_PER_CELL, available_memory_bytes, require_memory
from firedevs.devs.devstone import DevstoneVariant, expected_counts, run_devstone
from firedevs.errors import InvalidInputError
from firedevs.forest.scenario import Form
from firedevs.gis import MAX_CELLS

# A lower bound of a DEVStone atomic model's memory with its share of the couplings: half the least measured,
# LI's 247 B per atomic (tracemalloc of build_devstone at 50 x 50; HI 297, HO 383, HOmod 298).
_MIN_BYTES_PER_DEVSTONE_ATOMIC = 120.0


def register(subparsers: argparse._SubParsersAction) -> None:
    bench = subparsers.add_parser("bench", help="run a benchmark and print its figures")
    kinds = bench.add_subparsers(dest="benchmark", required=True)
    devstone = kinds.add_parser("devstone", help="DEVStone LI, HI, HO or HOmod")
    devstone.add_argument("--model", type=DevstoneVariant, choices=list(DevstoneVariant), default=DevstoneVariant.HO,
                          metavar="{LI,HI,HO,HOmod}")
    devstone.add_argument("--width", type=int, default=100)
    devstone.add_argument("--depth", type=int, default=100)
    devstone.add_argument("--prep-time", type=float, default=0.0, help="time advance of an active atomic (default 0)")
    devstone.add_argument("--closure", action="store_true",
                          help="simulate the model's closure under coupling (one atomic model)")
    devstone.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    devstone.set_defaults(func=_devstone)
    front = kinds.add_parser("front", help="the atomic form's front: uniform and 53-fuel patchwork landscapes "
                             "(needs a source checkout: benchmarks/front.py)")  # fmt: skip
    front.add_argument("--cells", type=int, action="append",
                       help="cells of the square grid (repeatable; default 4,000,000 and 100,000,000)")
    front.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    front.add_argument("--baseline", type=Path, help="a checkout of older code (with its .venv) to run the "
                       "uniform case with too")  # fmt: skip
    front.set_defaults(func=_front)
    register_paper_benchmarks(kinds)


def _front(args: argparse.Namespace) -> int:
    # The benchmark lives beside the package, in the checkout's benchmarks/, and runs each case in
    # a fresh interpreter; a package installed without its checkout has no benchmark to run.
    root = Path(__file__).resolve().parents[3]
    if not (root / "benchmarks" / "front.py").is_file():
        print(f"firedevs: error: bench front needs a source checkout; no benchmarks/front.py under {root}",
              file=sys.stderr)  # fmt: skip
        return 2
    if args.cells and min(args.cells) < 9:
        print(f"firedevs: error: --cells: each must be at least 9 (a 3 x 3 grid), got {min(args.cells)}",
              file=sys.stderr)  # fmt: skip
        return 2
    if args.cells and max(args.cells) > MAX_CELLS:
        raise InvalidInputError(f"--cells: each must be at most {MAX_CELLS:,}, got {max(args.cells):,}")
    for cells in args.cells or ():
        require_memory(cells * MIN_BYTES_PER_CELL[Form.ATOMIC], available_memory_bytes(),
                       f"--cells {cells:,}: the atomic form's {MIN_BYTES_PER_CELL[Form.ATOMIC]:g} B/cell",
                       "give fewer cells")  # fmt: skip
    command = [sys.executable, "-m", "benchmarks.front"]
    for cells in args.cells or ():
        command += ["--cells", str(cells)]
    if args.json:
        command.append("--json")
    if args.baseline is not None:
        command += ["--baseline", str(args.baseline.resolve())]
    return subprocess.run(command, cwd=root, check=False).returncode


def _devstone(args: argparse.Namespace) -> int:
    wrap = None
    if args.closure:
        from firedevs.devs.closure import close

        wrap = close
    # The closed forms first: they check the sizes, and say how many atomics the model will hold.
    expected = expected_counts(args.model, args.width, args.depth)
    require_memory(expected.atomics * _MIN_BYTES_PER_DEVSTONE_ATOMIC, available_memory_bytes(),
                   f"DEVStone {args.model.value} {args.width}x{args.depth}: {expected.atomics:,} atomic models "
                   f"({_MIN_BYTES_PER_DEVSTONE_ATOMIC:g} B each)", "give a smaller --width or --depth")  # fmt: skip
    print(f"DEVStone {args.model.value} {args.width}x{args.depth}: building and simulating...", file=sys.stderr)
    result = run_devstone(args.model, args.width, args.depth, args.prep_time, wrap=wrap)
    agrees = (result.internal_transitions, result.external_transitions, result.events) == (
        expected.internal_transitions,
        expected.external_transitions,
        expected.events,
    )
    record = {
        "model": args.model.value,
        "width": args.width,
        "depth": args.depth,
        "closure": args.closure,
        "atomics": result.atomics,
        "internal_transitions": result.internal_transitions,
        "external_transitions": result.external_transitions,
        "events": result.events,
        "counts_match_closed_forms": agrees,
        "build_s": round(result.build_s, 6),
        "simulate_s": round(result.simulate_s, 6),
    }
    if args.json:
        print(json.dumps(record))
    else:
        for key, value in record.items():
            print(f"{key:>26}  {value}")
    if not agrees:
        print("firedevs: error: the counts differ from DEVStone's closed forms", file=sys.stderr)
        return 1
    return 0


# -- the spec's section 5 and its peers (benchmarks/paper.py, peers.py, scale.py) ----------------
def register_paper_benchmarks(kinds: argparse._SubParsersAction) -> None:
    """`bench paper`, `bench peers` and `bench scale`: each runs its module of the checkout's benchmarks/."""
    paper = kinds.add_parser("paper", help="the spec's Tables 1 and 2: both forms on 60 x 60 and 600 x 600, the "
                             "largest grid each holds (needs a source checkout: benchmarks/paper.py)")  # fmt: skip
    paper.add_argument("--quick", action="store_true", help="under 3 minutes: the maxima extrapolated from the "
                       "measured bytes per cell, the coupled form's larger grid 200 x 200")  # fmt: skip
    paper.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    paper.add_argument("--memory-budget-gib", type=float, default=20.0,
                       help="RSS budget for the largest grids (default 20)")  # fmt: skip
    paper.set_defaults(func=_paper)
    peers = kinds.add_parser("peers", help="the same fire on xDEVS, pyretechnics and both firedevs forms "
                             "(the peers come with .[bench,peers]; needs benchmarks/peers.py)")  # fmt: skip
    peers.add_argument("--rows", type=int, default=60, help="side of the square grid (default 60)")
    peers.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    peers.set_defaults(func=_peers)
    scale = kinds.add_parser("scale", help="the atomic form on 10^4 to 10^8 cells, uniform and heterogeneous "
                             "(needs benchmarks/scale.py)")  # fmt: skip
    scale.add_argument("--max-cells", type=int, default=10**8, help="largest grid, cells (default 10^8)")
    scale.add_argument("--billion", action="store_true", help="also 10^9 cells with float32 times, if memory allows")
    scale.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    scale.add_argument("--plot", type=Path, metavar="FILE.png", help="write a log-log plot of time and memory")
    scale.set_defaults(func=_scale)


def _checkout_root(module_file: str) -> Path | None:
    # The benchmarks live beside the package, in the checkout's benchmarks/, and run each case in a
    # fresh interpreter; a package installed without its checkout has none to run.
    root = Path(__file__).resolve().parents[3]
    return root if (root / "benchmarks" / module_file).is_file() else None


def _run_benchmark(module: str, arguments: list[str]) -> int:
    root = _checkout_root(f"{module}.py")
    if root is None:
        print(f"firedevs: error: this benchmark needs a source checkout with benchmarks/{module}.py",
              file=sys.stderr)  # fmt: skip
        return 2
    return subprocess.run([sys.executable, "-m", f"benchmarks.{module}", *arguments], cwd=root, check=False).returncode


def _paper(args: argparse.Namespace) -> int:
    if not args.memory_budget_gib > 0:
        print(f"firedevs: error: --memory-budget-gib: expected a positive number, got {args.memory_budget_gib}",
              file=sys.stderr)  # fmt: skip
        return 2
    arguments = ["--memory-budget-gib", repr(args.memory_budget_gib)]
    arguments += ["--quick"] * args.quick + ["--json"] * args.json
    return _run_benchmark("paper", arguments)


def _peers(args: argparse.Namespace) -> int:
    if args.rows < 3:
        print(f"firedevs: error: --rows: expected at least 3, got {args.rows}", file=sys.stderr)
        return 2
    return _run_benchmark("peers", ["--rows", str(args.rows)] + ["--json"] * args.json)


def _scale(args: argparse.Namespace) -> int:
    if args.max_cells < 10**4:
        print(f"firedevs: error: --max-cells: expected at least 10000, got {args.max_cells}", file=sys.stderr)
        return 2
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        print(f"firedevs: error: --plot: expected a .png file, got {args.plot}", file=sys.stderr)
        return 2
    arguments = ["--max-cells", str(args.max_cells)] + ["--billion"] * args.billion + ["--json"] * args.json
    if args.plot is not None:
        arguments += ["--plot", str(args.plot.resolve())]
    return _run_benchmark("scale", arguments)
