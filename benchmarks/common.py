"""Helpers shared by the benchmark scripts: fresh-interpreter workers and table formatting."""

from __future__ import annotations

import json
import os
import platform
import resource
import statistics
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[1]


class BenchmarkError(RuntimeError):
    """A worker failed, or two simulators disagreed on the work done."""


# -- this process and this machine, as Linux reports them ---------------------------------------
def rss_bytes() -> int:
    """This process's resident set now."""
    with open("/proc/self/statm", encoding="ascii") as handle:
        return int(handle.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def max_rss_bytes() -> int:
    """This process's largest resident set so far."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def memory_available_bytes() -> int:
    """The memory the kernel says new work can take (MemAvailable)."""
    with open("/proc/meminfo", encoding="ascii") as handle:
        for line in handle:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    raise BenchmarkError("no MemAvailable in /proc/meminfo")


def loadavg() -> str:
    """The machine's load averages, as /proc/loadavg gives them."""
    with open("/proc/loadavg", encoding="ascii") as handle:
        return handle.read().strip()


def run_worker(module: str, args: Sequence[str], timeout: float = 900.0) -> dict[str, Any]:
    """Run ``python -m module *args`` in a fresh interpreter; return the JSON of its last line."""
    command = [sys.executable, "-m", module, *args]
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    done = subprocess.run(
        command, cwd=REPO_ROOT, capture_output=True, text=True, timeout=timeout, check=False, env=env
    )
    if done.returncode != 0:
        raise BenchmarkError(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    lines = done.stdout.strip().splitlines()
    if not lines:
        raise BenchmarkError(f"{' '.join(command)} printed nothing:\n{done.stderr}")
    result: dict[str, Any] = json.loads(lines[-1])
    return result


def median(values: Sequence[float]) -> float:
    return statistics.median(values)


def ratio(numerator: float, denominator: float) -> float:
    return numerator / denominator if denominator > 0 else float("inf")


def format_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A plain-text table, columns right-aligned except the first."""
    cells = [[str(h) for h in header]] + [[_cell(value) for value in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(header))]
    lines = []
    for n, row in enumerate(cells):
        parts = [row[0].ljust(widths[0])] + [value.rjust(width) for value, width in zip(row[1:], widths[1:])]
        lines.append("  ".join(parts))
        if n == 0:
            lines.append("  ".join("-" * width for width in widths))
    return "\n".join(lines)


def _cell(value: Any) -> str:
    if isinstance(value, float):
        if value == float("inf"):
            return "inf"
        if abs(value) >= 100:
            return f"{value:.0f}"
        if abs(value) >= 10:
            return f"{value:.1f}"
        return f"{value:.3f}" if abs(value) < 1 else f"{value:.2f}"
    return str(value)


def machine() -> dict[str, Any]:
    """What the figures were measured on."""
    import importlib.metadata as metadata

    versions = {}
    for package in ("firedevs", "xdevs"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = None
    return {
        "firedevs_commit": _git("rev-parse", "--short", "HEAD"),
        # Uncommitted changes to the kernel at the time of measuring, if any.
        "firedevs_src_changes": _git("status", "--porcelain", "--", "src"),
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        **versions,
    }


def machine_line(info: dict[str, Any]) -> str:
    """One line saying what was measured: versions, commit, interpreter."""
    dirty = " + uncommitted src changes" if info.get("firedevs_src_changes") else ""
    return (
        f"firedevs {info.get('firedevs')} at {info.get('firedevs_commit')}{dirty}, xdevs {info.get('xdevs')}, "
        f"{info.get('implementation')} {info.get('python')}, {info.get('cpus')} CPUs"
    )


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True, timeout=30, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None
