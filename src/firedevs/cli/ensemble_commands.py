"""`firedevs ensemble`: many runs of a scenario with drawn inputs, on a local or an existing Dask cluster,
reduced to burn probability and arrival-time statistics (docs/ensemble.md)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from firedevs.cli._memory import available_memory_bytes, check_memory
from firedevs.cli.fire_commands import add_neighbourhood_option
from firedevs.forest.scenario import BUILTIN_SCENARIOS

DEFAULT_OUT_ROOT = Path("firedevs-out")
DEFAULT_SEED = 0
DEFAULT_BATCH = 8
# The shell's status for a process stopped by SIGINT (128 + 2).
_INTERRUPTED_EXIT = 130


def _default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)))


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `ensemble` sub-command."""
    parser = subparsers.add_parser(
        "ensemble",
        help="run a scenario many times with drawn inputs (Dask) and write its burn probability",
        description="Run N fires of a scenario with wind, moisture and ignitions drawn from its [ensemble] "
        "section (without one: a normal spread of 0.5 m/s in wind speed and 15 degrees in wind direction), in "
        "batches on a Dask cluster, and write burn_probability.tif, arrival_time_mean.tif, "
        "arrival_time_p10/p50/p90.tif, runs.csv, burn_probability.png and summary.json into --out.  Each "
        "finished batch is kept, so the same command run again after an interruption computes only the rest.",
    )
    parser.add_argument("scenario", help=f"a scenario TOML file or a built-in name ({', '.join(BUILTIN_SCENARIOS)})")
    parser.add_argument("--runs", type=int, required=True, metavar="N", help="number of runs (>= 1)")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, metavar="S",
                        help="seed of the draws; run i draws from SeedSequence([S, i]) (default: %(default)s)")
    parser.add_argument("--until", type=float, metavar="SECONDS",
                        help="stop each run at this time (default: the scenario's until_s, else the end of the fire)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="an existing Dask scheduler (tcp://host:8786); default: a local cluster")
    parser.add_argument("--workers", type=int, metavar="K", help="worker processes of the local cluster "
                        "(default: the CPUs available); not with --scheduler")
    parser.add_argument("--batch", type=int, default=DEFAULT_BATCH, metavar="B",
                        help="runs per task (default: %(default)s)")
    add_neighbourhood_option(parser, None, "default: the scenario's [run] neighbourhood, else 8")
    parser.add_argument("--out", type=Path, metavar="DIR", help="output directory (default: firedevs-out/<scenario>-ensemble)")
    parser.add_argument("--view", action="store_true", help="also write report.html, the burn probability in a browser page")
    parser.set_defaults(func=_ensemble)


def _ensemble(args: argparse.Namespace) -> int:
    from firedevs.cli.forest_commands import load_and_warn, warn
    from firedevs.ensemble import EnsembleError, EnsemblePlan, checkpoint_dir, run_ensemble
    from firedevs.forest.scenario import Form

    if args.scheduler is not None and args.workers is not None:
        raise EnsembleError("--workers: sets the size of a local cluster; an existing one (--scheduler) has its own")
    # The plan first: bad numbers are refused before the scenario's landscape is read.
    until = args.until
    plan_check = EnsemblePlan(args.runs, args.seed, until, args.batch)
    scenario = load_and_warn(args.scenario, args.neighbourhood)
    # One run at least, on one worker; its scenario keeps no report-time maps (member_scenario).
    check_memory(scenario, Form.ATOMIC, available_memory_bytes(), report_maps=False)
    plan = EnsemblePlan(plan_check.runs, plan_check.seed, until if until is not None else scenario.until_s, args.batch)
    if scenario.ensemble is None or scenario.ensemble.ignition is None:  # else every run draws its own, at 0 s
        warn(scenario.unlit_ignitions(plan.until_s))
    out_dir = args.out if args.out is not None else DEFAULT_OUT_ROOT / f"{scenario.name}-ensemble"
    workers = _default_workers() if args.workers is None else args.workers
    try:
        result = run_ensemble(scenario, plan, out_dir, scheduler=args.scheduler, workers=workers,
                              progress_stream=sys.stderr)  # fmt: skip
    except KeyboardInterrupt:
        print(f"\ninterrupted: the finished batches are kept in {checkpoint_dir(out_dir)}; run the same command "
              "again to resume", file=sys.stderr)  # fmt: skip
        return _INTERRUPTED_EXIT
    if result is None:
        print(f"{out_dir} already holds this ensemble's outputs; nothing to compute")
        return 0
    burned = [record.burned_ha for record in result.records]
    print(f"scenario {scenario.name}: {plan.runs} runs (seed {plan.seed}), "
          f"{result.computed_batches} of {plan.batch_count} batches computed now")  # fmt: skip
    print(f"burned area: mean {sum(burned) / len(burned):.4g} ha, min {min(burned):.4g} ha, max {max(burned):.4g} ha")
    if args.view:
        from firedevs.view import write_report

        write_report(out_dir)
    print(f"wrote the outputs to {out_dir}")
    return 0
