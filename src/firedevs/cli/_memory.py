"""A grid too large for this machine's memory is refused before the model is built, instead of the process
being killed by the kernel's out-of-memory killer part-way (on Linux, memory is promised freely and taken
only as it is touched, so the allocation that exceeds it does not fail: the process dies later)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from firedevs.errors import InvalidInputError
from firedevs.forest.scenario import Form, Scenario

# Lower bounds of the memory a run takes per cell, whatever the neighbourhood and precision.  Atomic form:
# the result's float64 arrival times (8 B) and the model's one slot per cell (4 B in float32).  Coupled form:
# one atomic model per cell with its ports and couplings, measured at 785 to 1,228 B/cell
# (docs/performance.md); half of the least, so that trims of the coupled form keep it a lower bound.
MIN_BYTES_PER_CELL: Mapping[Form, float] = {Form.ATOMIC: 12.0, Form.COUPLED: 390.0}
_MEMINFO = Path("/proc/meminfo")
_CGROUP = Path("/sys/fs/cgroup")
_KIB = 1024


def available_memory_bytes() -> int | None:
    """The memory this process may still take: Linux's MemAvailable, or the cgroup's limit left if smaller
    (its use less the page cache the kernel would reclaim first, memory.stat's inactive_file, as
    `docker stats` counts it); None where neither is known (another system)."""
    found = []
    try:
        for line in _MEMINFO.read_text().splitlines():
            if line.startswith("MemAvailable:"):
                found.append(int(line.split()[1]) * _KIB)
    except (OSError, ValueError, IndexError):
        pass
    try:
        limit = (_CGROUP / "memory.max").read_text().strip()
        if limit != "max":
            used = int((_CGROUP / "memory.current").read_text()) - _reclaimable_cache_bytes()
            found.append(int(limit) - max(used, 0))
    except (OSError, ValueError):
        pass
    return min(found) if found else None


def _reclaimable_cache_bytes() -> int:
    """The cgroup's inactive page cache (memory.stat), 0 where it is not told."""
    try:
        for line in (_CGROUP / "memory.stat").read_text().splitlines():
            name, _, value = line.partition(" ")
            if name == "inactive_file":
                return int(value)
    except (OSError, ValueError):
        pass
    return 0


def require_memory(needed_bytes: float, available_bytes: int | None, what: str, advice: str) -> None:
    """Raise an `InvalidInputError` when `needed_bytes` (a lower bound of what `what` takes) exceeds
    `available_bytes` (None: unknown, nothing is checked)."""
    if available_bytes is not None and needed_bytes > available_bytes:
        raise InvalidInputError(f"{what} need at least {_size(needed_bytes)}, more than the "
                                f"{_size(available_bytes)} of memory available; {advice}")  # fmt: skip


def _size(size_bytes: float) -> str:
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20)):
        if size_bytes >= scale:
            return f"{size_bytes / scale:,.1f} {unit}"
    return f"{size_bytes / _KIB:,.1f} KiB"


def check_memory(scenario: Scenario, form: Form, available_bytes: int | None, *, report_maps: bool = True) -> None:
    """Raise an `InvalidInputError` when even the least memory `form` takes on `scenario`'s grid exceeds
    `available_bytes` (None: unknown, nothing is checked); `report_maps`: the run keeps its report-time maps
    (an ensemble's runs keep none)."""
    grid = scenario.grid
    # The run also keeps a map of the cells' phases (one byte per cell) for each report time.
    report_times = scenario.report_times_s if report_maps else ()
    per_cell = MIN_BYTES_PER_CELL[form] + len(report_times)
    maps = f" and {len(report_times):,} report-time maps" if report_times else ""
    require_memory(scenario.cells * per_cell, available_bytes,
                   f"scenario {scenario.name!r}: {grid.rows:,} x {grid.cols:,} = {scenario.cells:,} cells in the "
                   f"{form.value} form{maps} ({per_cell:g} B/cell)",
                   "use a smaller grid" + (" or the atomic form" if form is Form.COUPLED else "")
                   + (" or fewer report times" if report_times else ""))  # fmt: skip
