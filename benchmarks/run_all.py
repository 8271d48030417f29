"""Run every benchmark in turn (``make bench``): about 9 minutes on 2 cores before paper, peers and scale
(an hour or more with them).

Each benchmark runs as ``python -m benchmarks.<name>`` from the repository root, so this file
may be run as a script.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = (
    ["benchmarks.compare_xdevs"],
    ["benchmarks.compare_xdevs", "--build-scaling"],
    ["benchmarks.memory_per_atomic"],
    ["benchmarks.coupling_fanout"],
    ["benchmarks.fan_in"],
    ["benchmarks.forest"],
    ["benchmarks.paper_validation"],
    # The spec's section 5 and its peers (firedevs bench paper / peers / scale); paper's maxima need
    # 20 GiB free and take the better part of an hour, scale's 10^8 cells a few minutes per case.
    ["benchmarks.paper"],
    ["benchmarks.peers"],
    ["benchmarks.scale", "--billion", "--plot", "docs/img/scale.png"],
)


def main() -> int:
    failed = 0
    for command in COMMANDS:
        print(f"\n$ python -m {' '.join(command)}", flush=True)
        failed |= subprocess.run([sys.executable, "-m", *command], cwd=ROOT, check=False).returncode
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
