"""The ensemble sits above the forest model: the forest loads neither it nor Dask."""

from __future__ import annotations

import json
import subprocess
import sys


def test_the_forest_model_loads_neither_the_ensemble_nor_dask() -> None:
    # Catches an import of firedevs.ensemble (or of dask) creeping into forest.scenario or forest.run.
    code = ("import json, sys, firedevs.forest.scenario, firedevs.forest.run, firedevs.forest.outputs; "
            "print(json.dumps(sorted(sys.modules)))")  # fmt: skip
    loaded = json.loads(subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout)
    assert [name for name in loaded if name.startswith(("firedevs.ensemble", "dask", "distributed"))] == []
