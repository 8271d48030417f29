"""Run a scenario in either form of the fire model and collect its result."""

from __future__ import annotations

import dataclasses
import math
import resource
import time
import tracemalloc
from typing import Protocol

import numpy as np

from firedevs.devs import INFINITY, Coupled, Simulator
from firedevs.fire import FuelMoisture, Neighbourhood
from firedevs.forest.cell import Ash, Burning, ForestCellSpace, Nonflammable, build_coupled_model
from firedevs.forest.cellspace import CellSpaceState, ForestCellSpaceAtomic, TimePrecision, build_atomic_model
from firedevs.forest.result import CellPhase, FireResult, burning_phase
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry


def burning_phases(neighbourhood: Neighbourhood) -> np.ndarray:
    """The map phase of a burning cell by the number of its K ignition messages sent (0 to K), uint8: the
    spec's five sub-phases are of 8 messages (section 5.1), so with 16 or 24 neighbours n sent of K counts
    as floor(8 n / K) of 8 (the same share of the cell's messages); the 8-neighbourhood's own table."""
    count = int(neighbourhood)
    return np.array([burning_phase(sent * 8 // count) for sent in range(count + 1)], dtype=np.uint8)

#: Steps of the simulator between two looks at the progress bar: enough that the look costs nothing.
PROGRESS_SLICE_STEPS = 2000
#: Counting the burned cells for the bar may take at most this share of the run's wall time (the coupled
#: form counts by visiting every cell); between counts the bar shows the last count.
PROGRESS_COUNT_SHARE = 0.02


class Progress(Protocol):
    """What the simulation loop reports to: `firedevs.cli._progress.ProgressBar` is one."""

    def due(self) -> bool: ...

    def __call__(self, sim_time_s: float, cells_burned: int) -> None: ...


class _CoupledReader:
    """Reads arrival times and map phases off the ForestCell states of the coupled form."""

    __slots__ = ("space", "burning_by_sent")

    def __init__(self, space: ForestCellSpace, neighbourhood: Neighbourhood) -> None:
        self.space = space
        self.burning_by_sent = burning_phases(neighbourhood)

    def arrival(self) -> np.ndarray:
        arrival = np.full(len(self.space.cells), np.nan)
        for k, cell in enumerate(self.space.cells):
            state = cell.state
            if type(state) is Burning or type(state) is Ash:
                arrival[k] = state.arrival_s
        return arrival

    def phases(self, time_s: float) -> np.ndarray:
        """The map at ``time_s``, the time the simulation has reached."""
        phases = np.zeros(len(self.space.cells), dtype=np.uint8)
        for k, cell in enumerate(self.space.cells):
            state = cell.state
            kind = type(state)
            if kind is Burning:
                phases[k] = self.burning_by_sent[state.messages_sent()]
            elif kind is Ash:
                phases[k] = CellPhase.ASH
            elif kind is Nonflammable:
                phases[k] = CellPhase.NONFLAMMABLE
        return phases

    def end_time(self, time_s: float) -> float:
        """Time of the last transition of a cell when the simulation has reached ``time_s``."""
        return max((cell.time_last for cell in self.space.cells), default=0.0)

    def burned_count(self) -> int:
        return sum(1 for cell in self.space.cells if type(cell.state) is Burning or type(cell.state) is Ash)


class _AtomicReader:
    """Reads arrival times and map phases off the ForestCellSpace atomic's arrays."""

    __slots__ = ("space", "burning_by_sent")

    def __init__(self, space: ForestCellSpaceAtomic, neighbourhood: Neighbourhood) -> None:
        self.space = space
        self.burning_by_sent = burning_phases(neighbourhood)

    @property
    def state(self) -> CellSpaceState:
        return self.space.state  # type: ignore[no-any-return]

    def arrival(self) -> np.ndarray:
        return self.state.arrival.astype(np.float64, copy=False)

    def phases(self, time_s: float) -> np.ndarray:
        """The map at ``time_s``, the time the simulation has reached: a burning cell's sub-phase
        counts the messages it has sent by then (the front skips those to burning neighbours)."""
        # Every ignited cell is Ash but the burning ones, whose sub-phases are written over it.
        phases, cells, sent = self.state.phases(time_s, CellPhase.UNBURNED, CellPhase.NONFLAMMABLE, CellPhase.ASH)
        phases[cells] = self.burning_by_sent[sent]
        return phases

    def end_time(self, time_s: float) -> float:
        return self.state.end_time_s(time_s)

    def burned_count(self) -> int:
        return self.state.ignited_count


def build_model(scenario: Scenario, form: Form, precision: TimePrecision = TimePrecision.FLOAT64) -> tuple[Coupled, _CoupledReader | _AtomicReader]:
    """The fire model of ``scenario`` in ``form``, and a reader of its cells."""
    if form is Form.COUPLED:
        top, space = build_coupled_model(scenario)
        return top, _CoupledReader(space, scenario.neighbourhood)
    top, atomic = build_atomic_model(scenario, precision)
    return top, _AtomicReader(atomic, scenario.neighbourhood)


class _ProgressFeed:
    """Runs the simulator in slices and reports between them, the count of burned cells kept cheap."""

    def __init__(self, simulator: Simulator, reader: _CoupledReader | _AtomicReader, progress: Progress | None) -> None:
        self.simulator, self.reader, self.progress = simulator, reader, progress
        self.started = time.perf_counter()
        self.counting_s = 0.0
        self.burned = 0

    def run(self, until: float) -> None:
        simulator, progress = self.simulator, self.progress
        if progress is None:
            simulator.run(until=until)
            return
        while True:
            simulator.run(until=until, max_steps=PROGRESS_SLICE_STEPS)
            next_time = simulator.time_next
            if next_time > until or next_time == INFINITY:
                break
            if progress.due():
                self._report(progress, simulator.time)
        if progress.due():
            self._report(progress, simulator.time)

    def _report(self, progress: Progress, sim_time_s: float) -> None:
        now = time.perf_counter()
        if self.counting_s <= PROGRESS_COUNT_SHARE * (now - self.started):
            self.burned = self.reader.burned_count()
            self.counting_s += time.perf_counter() - now
        progress(sim_time_s, self.burned)


def _run(scenario: Scenario, form: Form, precision: TimePrecision, progress: Progress | None = None) -> FireResult:
    started = time.perf_counter()
    top, reader = build_model(scenario, form, precision)
    simulator = Simulator(top)
    built = time.perf_counter()
    if isinstance(reader, _AtomicReader):  # numba's one-off compilation for this model, timed apart
        warm_up(scenario.neighbourhood, (precision,), (index_kind(reader.state.classes),))
    compiled = time.perf_counter()
    until = INFINITY if scenario.until_s is None else scenario.until_s
    snapshots: dict[float, np.ndarray] = {}
    shape = (scenario.grid.rows, scenario.grid.cols)
    feed = _ProgressFeed(simulator, reader, progress)
    for report_time in scenario.report_times_s:
        if report_time > until:
            break
        feed.run(report_time)
        snapshots[report_time] = reader.phases(report_time).reshape(shape)
    feed.run(until)
    finished = time.perf_counter()
    arrival = reader.arrival().reshape(shape)
    result = FireResult(
        scenario=scenario,
        form=form,
        arrival_time_s=arrival,
        snapshots=snapshots,
        end_time_s=float(reader.end_time(until)),
        ignited_cells=int(np.count_nonzero(~np.isnan(arrival))),
        wall_s=finished - started - (compiled - built),
        simulate_s=finished - compiled,
        build_s=built - started,
        compile_s=compiled - built,
        peak_rss_mib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        model_bytes=None,
    )
    return result


#: The kinds of class index a landscape may give (``rates.py``): (dtype, a broadcast view of one class).
IndexKind = tuple[str, bool]
INDEX_KINDS: tuple[IndexKind, ...] = (("uint16", True), ("uint16", False), ("uint32", False))
_warmed_up: set[tuple[Neighbourhood, TimePrecision, IndexKind]] = set()


def index_kind(classes: np.ndarray) -> IndexKind:
    """The kind of a class index, as numba specialises the front on it."""
    return classes.dtype.name, classes.strides == (0,)


def warm_up(
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8,
    precisions: tuple[TimePrecision, ...] = tuple(TimePrecision),
    kinds: tuple[IndexKind, ...] = INDEX_KINDS,
) -> None:
    """Compile the atomic form's inner loop for ``neighbourhood`` once (numba caches it on disk), outside
    any measurement: for each of ``precisions`` and each of ``kinds`` of class index. On a fresh clone
    each pair costs about 8 s, so a run compiles only its own (``_run``)."""
    todo = [(p, kind) for p in precisions for kind in kinds if (neighbourhood, p, kind) not in _warmed_up]
    if not todo:
        return
    tiny = Scenario(
        name="warm-up",
        grid=Grid(3, 3, 1.0),
        fuel_model=1,
        moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0),
        terrain=Terrain(0.0, 0.0),
        weather=(WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(1.0, 2.0, 90.0)),
        ignitions=(Ignition(1, 1, 0.0),),
        report_times_s=(0.5,),
        neighbourhood=neighbourhood,
    )
    patchy = dataclasses.replace(tiny, nonflammable=((0, 0),))  # a class index per cell
    for precision, (dtype, broadcast) in todo:
        top, reader = build_model(tiny if broadcast else patchy, Form.ATOMIC, precision)
        state = reader.state  # type: ignore[union-attr]
        classes = state.classes
        # The nonflammable cell's class is never read, so any dtype holds the tiny landscape's classes.
        state.classes = (np.broadcast_to(classes[:1].astype(dtype), classes.shape) if broadcast
                         else classes.astype(dtype))  # fmt: skip
        simulator = Simulator(top)
        simulator.run(until=0.5)
        reader.phases(0.5)
        simulator.run()
        reader.end_time(math.inf)
        _warmed_up.add((neighbourhood, precision, (dtype, broadcast)))


def measure_model_bytes(scenario: Scenario, form: Form, precision: TimePrecision = TimePrecision.FLOAT64) -> int:
    """The model's own memory (bytes): the peak traced by tracemalloc while the model is built and
    simulated to its end, less what was traced before. One-off compilation is done beforehand;
    report-time maps and the result's arrays, which are the caller's, are not made."""
    warm_up(scenario.neighbourhood, (precision,))
    until = INFINITY if scenario.until_s is None else scenario.until_s
    tracemalloc.start()
    try:
        baseline = tracemalloc.get_traced_memory()[0]
        top, reader = build_model(scenario, form, precision)
        Simulator(top).run(until=until)
        peak = tracemalloc.get_traced_memory()[1]
        del top, reader
    finally:
        tracemalloc.stop()
    return peak - baseline


def simulate(
    scenario: Scenario,
    form: Form,
    *,
    measure_memory: bool = False,
    precision: TimePrecision = TimePrecision.FLOAT64,
    progress: Progress | None = None,
) -> FireResult:
    """Run ``scenario`` in ``form``. With ``measure_memory`` the model is also built and run once under
    tracemalloc to measure its memory; times come from a separate, untraced run.  ``progress`` is called
    with the simulated time and the cells burned between slices of `PROGRESS_SLICE_STEPS` steps, when
    its ``due()`` says it would draw."""
    model_bytes = measure_model_bytes(scenario, form, precision) if measure_memory else None
    result = _run(scenario, form, precision, progress)
    if model_bytes is None:
        return result
    return FireResult(**{**result.__dict__, "model_bytes": model_bytes})

