"""Ensemble throughput: runs per second on paper-60 and paper-260 with 1 and 2 Dask workers, and the
scheduler's overhead per run (docs/performance.md, "Ensembles").

    python -m benchmarks.ensemble [--runs N] [--batch B] [--repeat R]

For each scenario: the same runs done one by one in this process without Dask (after a warm-up), then
on a LocalCluster of 1 and of 2 worker processes (cluster start-up timed apart, numba warmed up in each
worker first); each wall is the best of R.  The overhead per run is (wall on 1 worker - wall without
Dask) / N: what the scheduler, the transfer of results and the checkpoint add to each run.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from dask.distributed import Client, LocalCluster

from benchmarks.common import format_table
from firedevs.ensemble import Checkpoint, EnsemblePlan, compute_ensemble, run_batch
from firedevs.ensemble.engine import manifest
from firedevs.forest.run import warm_up
from firedevs.forest.scenario import load_scenario

SCENARIOS = (("paper-60", None), ("paper-260", 1200.0))


def _sequential_s(scenario, plan: EnsemblePlan, repeat: int) -> float:
    """The best of `repeat` walls of the runs done one batch after another in this process."""
    walls = []
    for _ in range(repeat):
        started = time.perf_counter()
        for batch in range(plan.batch_count):
            run_batch(scenario, plan, batch)
        walls.append(time.perf_counter() - started)
    return min(walls)


def _on_cluster_s(scenario, plan: EnsemblePlan, workers: int, repeat: int) -> tuple[float, float]:
    """Start-up time of a fresh LocalCluster of `workers` processes, and the best of `repeat` walls of
    the ensemble on it (each from an empty checkpoint)."""
    started = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:  # fmt: skip
        client.run(warm_up)  # numba's compilation, once per worker, outside the measure
        start_up = time.perf_counter() - started
        walls = []
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as directory:
                checkpoint = Checkpoint(Path(directory) / "checkpoint", manifest(scenario, plan))
                began = time.perf_counter()
                compute_ensemble(scenario, plan, checkpoint, scheduler=cluster.scheduler_address,
                                 progress_stream=None)  # fmt: skip
                walls.append(time.perf_counter() - began)
        return start_up, min(walls)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=64)
    parser.add_argument("--batch", type=int, default=8)
    parser.add_argument("--repeat", type=int, default=3, help="best of this many walls (default: %(default)s)")
    args = parser.parse_args()
    warm_up()
    rows, report = [], []
    for name, until in SCENARIOS:
        scenario = load_scenario(name)
        plan = EnsemblePlan(args.runs, 0, until, args.batch)
        sequential = _sequential_s(scenario, plan, args.repeat)
        start_1, wall_1 = _on_cluster_s(scenario, plan, 1, args.repeat)
        start_2, wall_2 = _on_cluster_s(scenario, plan, 2, args.repeat)
        overhead_ms = (wall_1 - sequential) / plan.runs * 1e3
        rows.append([name, plan.runs, plan.runs / sequential, plan.runs / wall_1, plan.runs / wall_2,
                     wall_1 / wall_2, overhead_ms, start_2])  # fmt: skip
        report.append({"scenario": name, "until_s": until, "runs": plan.runs, "batch": plan.batch_size,
                       "sequential_s": sequential, "wall_1_worker_s": wall_1, "wall_2_workers_s": wall_2,
                       "start_up_1_s": start_1, "start_up_2_s": start_2, "overhead_ms_per_run": overhead_ms})  # fmt: skip
    print(format_table(["scenario", "runs", "runs/s no Dask", "runs/s 1 worker", "runs/s 2 workers",
                        "speed-up 2/1", "overhead ms/run", "cluster start s"], rows))  # fmt: skip
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
