"""Run an ensemble: batches of runs as Dask tasks, each reduced to partial sums, stored as it completes.

Without a scheduler address, a `dask.distributed.LocalCluster` of worker processes on loopback; with one,
an existing cluster.  The scenario is scattered to the workers once.  Each finished batch is written
atomically into a checkpoint directory beside the output (`.<out>.ensemble/`), so a restarted ensemble
with the same arguments computes only the batches not yet there; once all are, the outputs are written
at once (forest.outputs.write_directory) and the checkpoint removed.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
import logging
import math
import os
import shutil
import tempfile
import time
import zipfile
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import CancelledError
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from firedevs import __version__
from firedevs.ensemble.draws import RunInputs, draw_inputs, member_scenario
from firedevs.ensemble.sums import EnsembleError, PartialSums, arrival_bin_edges, merge_all
from firedevs.forest.outputs import output_location
from firedevs.forest.scenario import MAX_TIME_S, Form, Scenario, scenario_to_toml

#: How long (s) a client waits for a scheduler before it gives up: an unreachable address fails fast.
CONNECT_TIMEOUT_S = 5
MANIFEST_FILE = "manifest.json"
#: Every run's record is kept in memory and in runs.csv, and a million runs already give a burn
#: probability to within 1e-3 (its standard error sqrt(p (1 - p) / N) is at most 5e-4).
MAX_RUNS = 1_000_000


@dataclass(frozen=True)
class EnsemblePlan:
    """The arguments that fix an ensemble's result: N runs, the seed, where runs stop (None: the end of
    the fire), and the runs per batch (which fixes the checkpoint's files, not the result)."""

    runs: int
    seed: int
    until_s: float | None
    batch_size: int

    def __post_init__(self) -> None:
        if isinstance(self.runs, bool) or not isinstance(self.runs, int) or self.runs < 1:
            raise EnsembleError(f"--runs: must be an integer >= 1, got {self.runs!r}")
        if self.runs > MAX_RUNS:
            raise EnsembleError(f"--runs: must be at most {MAX_RUNS:,}, got {self.runs:,}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise EnsembleError(f"--seed: must be an integer >= 0, got {self.seed!r}")
        if self.until_s is not None and not (math.isfinite(self.until_s) and 0.0 < self.until_s < MAX_TIME_S):
            raise EnsembleError(f"--until: must be a number of seconds > 0 and < {MAX_TIME_S:g} (a scenario's "
                                f"times' bound), got {self.until_s!r}")  # fmt: skip
        if isinstance(self.batch_size, bool) or not isinstance(self.batch_size, int) or self.batch_size < 1:
            raise EnsembleError(f"--batch: must be an integer >= 1, got {self.batch_size!r}")

    @property
    def batch_count(self) -> int:
        return -(-self.runs // self.batch_size)

    def batch_runs(self, batch: int) -> range:
        """The run indices of batch `batch`."""
        return range(batch * self.batch_size, min(self.runs, (batch + 1) * self.batch_size))

    def edges(self) -> np.ndarray:
        return arrival_bin_edges(self.until_s)


@dataclass(frozen=True)
class RunRecord:
    """One row of runs.csv: what the run drew and what it burned."""

    inputs: RunInputs
    burned_ha: float
    end_time_s: float


@dataclass(frozen=True)
class BatchResult:
    """A batch's runs reduced to partial sums, and their records in run order."""

    batch: int
    sums: PartialSums
    records: tuple[RunRecord, ...]


def run_one(scenario: Scenario, plan: EnsemblePlan, run: int) -> tuple[RunRecord, np.ndarray]:
    """Run `run` of the ensemble, on its own: its record and arrival times (s, NaN: never ignited)."""
    # Imported here: the simulator and its numba code load in the processes that simulate only.
    from firedevs.forest.run import simulate

    inputs = draw_inputs(scenario, plan.seed, run)
    result = simulate(member_scenario(scenario, inputs, plan.until_s), Form.ATOMIC)
    return RunRecord(inputs, result.burned_ha_at(math.inf), result.end_time_s), result.arrival_time_s


def run_batch(scenario: Scenario, plan: EnsemblePlan, batch: int) -> BatchResult:
    """The runs of batch `batch`, reduced in run order (a Dask task; also callable without Dask)."""
    records = []

    def arrivals() -> Iterator[np.ndarray]:
        for run in plan.batch_runs(batch):
            record, arrival = run_one(scenario, plan, run)
            records.append(record)
            yield arrival

    sums = PartialSums.of_runs(arrivals(), (scenario.grid.rows, scenario.grid.cols), plan.edges())
    return BatchResult(batch, sums, tuple(records))


def merge_batches(batches: Sequence[BatchResult]) -> tuple[PartialSums, tuple[RunRecord, ...]]:
    """All batches merged (in batch order; the sums are exact in any order) and all records in run order."""
    ordered = sorted(batches, key=lambda batch: batch.batch)
    return merge_all([batch.sums for batch in ordered]), tuple(record for batch in ordered for record in batch.records)


# --- The checkpoint -------------------------------------------------------------------------------------


def manifest(scenario: Scenario, plan: EnsemblePlan) -> dict[str, object]:
    """What a checkpoint must match to be resumed: the scenario as TOML, the plan, the software."""
    return {"scenario_toml": scenario_to_toml(scenario), **asdict(plan), "firedevs_version": __version__}


def checkpoint_dir(out_dir: Path) -> Path:
    """Where the finished batches of the ensemble whose outputs go to `out_dir` are kept meanwhile."""
    location = output_location(out_dir)  # beside the place the outputs go, as the system resolves it
    return location.parent / f".{location.name}.ensemble"


def _write_atomically(path: Path, write: Callable[[io.BufferedWriter], None]) -> None:
    """Write `path` through a temporary file in its directory, renamed over it once complete and synced."""
    descriptor, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
    try:
        with os.fdopen(descriptor, "wb") as stream:
            write(stream)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


_RECORD_FIELDS = ("run", "seed", "wind_speed_offset_mps", "wind_from_offset_deg", "dead_moisture_offset")


class Checkpoint:
    """The finished batches of one ensemble, one .npz file each, beside its manifest."""

    def __init__(self, directory: Path, expected: dict[str, object]) -> None:
        """The checkpoint in `directory` (which is created with the first batch stored, so an ensemble that
        fails before leaves nothing); raises an `EnsembleError` if it holds another ensemble's batches."""
        self.directory = directory
        self.expected = expected
        path = directory / MANIFEST_FILE
        if path.is_file():
            try:
                stored = json.loads(path.read_text())
            except (OSError, ValueError) as error:
                raise EnsembleError(f"{path}: cannot read the checkpoint's manifest ({error}); remove {directory} "
                                    "to start afresh") from None  # fmt: skip
            if not isinstance(stored, dict):
                raise EnsembleError(f"{path}: expected a JSON object; remove {directory} to start afresh")
            differing = [key for key in expected if stored.get(key) != expected[key]]
            if differing:
                shown = ", ".join(f"{key} {stored.get(key)!r} (now {expected[key]!r})" if key != "scenario_toml"
                                  else "the scenario" for key in differing)  # fmt: skip
                raise EnsembleError(f"{directory} holds the unfinished batches of an ensemble with other "
                                    f"arguments: {shown}; give the same arguments to resume it, or remove "
                                    f"{directory} to start afresh")  # fmt: skip
        self.expected = expected

    def _path(self, batch: int) -> Path:
        return self.directory / f"batch-{batch:06d}.npz"

    def done(self, batch: int) -> bool:
        return self._path(batch).is_file()

    def write(self, result: BatchResult) -> None:
        """Store one finished batch (atomically: a batch file is complete or absent)."""
        if not (self.directory / MANIFEST_FILE).is_file():
            self.directory.mkdir(parents=True, exist_ok=True)
            manifest_text = json.dumps(self.expected, indent=2).encode()
            _write_atomically(self.directory / MANIFEST_FILE, lambda stream: stream.write(manifest_text))
        sums = result.sums
        records = [{**{key: getattr(record.inputs, key) for key in _RECORD_FIELDS},
                    "ignition_cells": record.inputs.ignition_cells, "burned_ha": record.burned_ha,
                    "end_time_s": record.end_time_s} for record in result.records]  # fmt: skip
        arrays = {"runs": np.int64(sums.runs), "burned": sums.burned, "arrival_sum": sums.arrival_sum,
                  "arrival_min_s": sums.arrival_min_s, "arrival_max_s": sums.arrival_max_s,
                  "bins": np.int64(sums.bins), "histogram_keys": sums.histogram_keys,
                  "histogram_counts": sums.histogram_counts, "records": np.array(json.dumps(records))}  # fmt: skip
        _write_atomically(self._path(result.batch), lambda stream: np.savez(stream, **arrays))

    def read(self, batch: int) -> BatchResult:
        path = self._path(batch)
        try:
            with np.load(path) as data:
                sums = PartialSums(int(data["runs"]), int(data["bins"]), data["burned"], data["arrival_sum"],
                                   data["arrival_min_s"], data["arrival_max_s"], data["histogram_keys"],
                                   data["histogram_counts"])  # fmt: skip
                rows = json.loads(str(data["records"]))
            records = tuple(
                RunRecord(RunInputs(**{key: row[key] for key in _RECORD_FIELDS},
                                    ignition_cells=None if row["ignition_cells"] is None else
                                    tuple(tuple(cell) for cell in row["ignition_cells"])),
                          row["burned_ha"], row["end_time_s"])
                for row in rows
            )  # fmt: skip
        except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as error:
            # Batch files are written atomically, so this one was damaged after: it cannot be trusted.
            raise EnsembleError(f"{path}: cannot read this stored batch ({type(error).__name__}: {error}); delete "
                                "it and run the same command again to recompute it") from None  # fmt: skip
        return BatchResult(batch, sums, records)

    def remove(self) -> None:
        shutil.rmtree(self.directory, ignore_errors=True)


# --- The cluster ----------------------------------------------------------------------------------------


def check_workers(workers: int) -> None:
    """Raise an `EnsembleError` unless `workers` is a number of worker processes (>= 1)."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise EnsembleError(f"--workers: must be an integer >= 1, got {workers!r}")


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int) -> Iterator[object]:
    """A client of the cluster at `scheduler`, else of a LocalCluster of `workers` processes on loopback."""
    from dask.distributed import Client, LocalCluster

    if scheduler is None:
        check_workers(workers)
        # One thread per worker: a run is pure Python and numba under the GIL, so processes, not threads.
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR) as cluster:  # fmt: skip
            with Client(cluster) as client:
                yield client
        return
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as error:
        raise EnsembleError(f"--scheduler: cannot reach a Dask scheduler at {scheduler!r} within "
                            f"{CONNECT_TIMEOUT_S} s ({type(error).__name__}: {error})") from None  # fmt: skip
    with client:
        yield client


def dashboard_address(client: object, *, local: bool) -> str | None:
    """The scheduler's dashboard URL, None when it serves none.  The scheduler serves its HTTP pages
    without bokeh too, but the dashboard's plots need it: a local scheduler (this process's Python) has
    a dashboard only where bokeh is installed; a remote one is taken at its word."""
    services = client.scheduler_info().get("services", {})  # type: ignore[attr-defined]
    if "dashboard" not in services or local and importlib.util.find_spec("bokeh") is None:
        return None
    return client.dashboard_link  # type: ignore[attr-defined,no-any-return]


class Progress:
    """A one-line progress bar over runs, on a terminal stream."""

    def __init__(self, total: int, done: int, stream: TextIO | None) -> None:
        self.total, self.done, self.stream = total, done, stream
        self.started = time.perf_counter()
        self.computed = 0
        self._draw()

    def advance(self, runs: int) -> None:
        self.done += runs
        self.computed += runs
        self._draw()

    def _draw(self) -> None:
        if self.stream is None:
            return
        width = 30
        filled = width * self.done // self.total
        elapsed = time.perf_counter() - self.started
        rate = f"{self.computed / elapsed:.2f} runs/s" if self.computed and elapsed > 0 else ""
        self.stream.write(f"\rruns {self.done}/{self.total} |{'#' * filled}{'.' * (width - filled)}| {rate}  ")
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()


@dataclass(frozen=True)
class EnsembleResult:
    """An ensemble's merged sums and its run records, in run order."""

    scenario: Scenario
    plan: EnsemblePlan
    sums: PartialSums
    records: tuple[RunRecord, ...]
    computed_batches: int  # by this call; the others were read from the checkpoint


def compute_ensemble(
    scenario: Scenario,
    plan: EnsemblePlan,
    checkpoint: Checkpoint,
    *,
    scheduler: str | None = None,
    workers: int = 2,
    progress_stream: TextIO | None = None,
    on_batch: Callable[[BatchResult, object], None] | None = None,
) -> EnsembleResult:
    """Compute the batches not in `checkpoint` on a Dask cluster, storing each as it completes, and merge
    them all.  `on_batch(batch, client)` is called after each stored batch (tests use it to kill workers)."""
    missing = [batch for batch in range(plan.batch_count) if not checkpoint.done(batch)]
    done_runs = plan.runs - sum(len(plan.batch_runs(batch)) for batch in missing)
    if missing:
        from dask.distributed import as_completed
        from distributed import KilledWorker

        with dask_client(scheduler, workers) as client:
            link = dashboard_address(client, local=scheduler is None)
            if link is not None and progress_stream is not None:
                print(f"Dask dashboard: {link}", file=progress_stream, flush=True)
            progress = Progress(plan.runs, done_runs, progress_stream)
            # Sent once to every worker; the tasks carry only a reference to it.
            shared = client.scatter(scenario, broadcast=True, hash=False)  # type: ignore[attr-defined]
            futures = [client.submit(run_batch, shared, plan, batch, pure=False)  # type: ignore[attr-defined]
                       for batch in missing]  # fmt: skip
            try:
                for future in as_completed(futures):
                    batch = future.result()
                    checkpoint.write(batch)
                    progress.advance(len(batch.records))
                    if on_batch is not None:
                        on_batch(batch, client)
            except (OSError, KilledWorker, CancelledError, TimeoutError) as error:
                # The cluster failed, not the runs: what is stored stays, and the same command resumes.
                kept = sum(checkpoint.done(batch) for batch in range(plan.batch_count))
                reason = " ".join(str(error).split())
                raise EnsembleError(f"the Dask cluster failed ({type(error).__name__}: {reason}); {kept} of "
                                    f"{plan.batch_count} batches are kept in {checkpoint.directory}: run the "
                                    "same command again to resume") from error  # fmt: skip
    elif progress_stream is not None:
        Progress(plan.runs, plan.runs, progress_stream)
    sums, records = merge_batches([checkpoint.read(batch) for batch in range(plan.batch_count)])
    return EnsembleResult(scenario, plan, sums, records, len(missing))
