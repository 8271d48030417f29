"""firedevs.ensemble: many runs of a scenario with inputs drawn from its [ensemble] distributions, on one
machine or a Dask cluster, reduced to burn probability and arrival-time statistics (docs/ensemble.md).

Sits above firedevs.forest: an ensemble runs the forest model's atomic form.
"""

from firedevs.ensemble.draws import RunInputs, draw_inputs, ensemble_inputs, member_scenario, run_seed
from firedevs.ensemble.engine import (
    BatchResult,
    Checkpoint,
    EnsemblePlan,
    EnsembleResult,
    RunRecord,
    checkpoint_dir,
    compute_ensemble,
    merge_batches,
    run_batch,
    run_one,
)
from firedevs.ensemble.outputs import run_ensemble, write_ensemble_outputs
from firedevs.ensemble.sums import EnsembleError, PartialSums, arrival_bin_edges

__all__ = [
    "BatchResult",
    "Checkpoint",
    "EnsembleError",
    "EnsemblePlan",
    "EnsembleResult",
    "PartialSums",
    "RunInputs",
    "RunRecord",
    "arrival_bin_edges",
    "checkpoint_dir",
    "compute_ensemble",
    "draw_inputs",
    "ensemble_inputs",
    "member_scenario",
    "merge_batches",
    "run_batch",
    "run_ensemble",
    "run_one",
    "run_seed",
    "write_ensemble_outputs",
]
