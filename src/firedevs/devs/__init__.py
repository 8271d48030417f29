"""firedevs.devs: a Parallel DEVS modeling and simulation kernel (standard library only).

It imports nothing from the fire or GIS code of firedevs.
"""

from firedevs.devs._model import (
    INFINITY,
    Atomic,
    Coupled,
    Coupling,
    CouplingKind,
    Inputs,
    Model,
    Outputs,
    claim,
    iter_atomics,
    iter_models,
    step_toward,
    time_until,
)
from firedevs.devs._ports import Direction, InPort, OutPort, Port
from firedevs.devs._simulator import (
    OutputEvent,
    Semantics,
    SimulationStats,
    Simulator,
    TraceKind,
    TraceRecord,
    TraceRecorder,
)
from firedevs.devs.closure import ClosedModel, ClosureState, close
from firedevs.devs.dot import to_dot
from firedevs.devs.trace_files import FileFormat, OutputWriter, PathFilter, TraceWriter, to_json_value

__all__ = [
    "INFINITY",
    "Atomic",
    "ClosedModel",
    "ClosureState",
    "Coupled",
    "Coupling",
    "CouplingKind",
    "Direction",
    "FileFormat",
    "InPort",
    "Inputs",
    "Model",
    "OutPort",
    "OutputEvent",
    "OutputWriter",
    "Outputs",
    "PathFilter",
    "Port",
    "Semantics",
    "SimulationStats",
    "Simulator",
    "TraceKind",
    "TraceRecord",
    "TraceRecorder",
    "TraceWriter",
    "claim",
    "close",
    "iter_atomics",
    "iter_models",
    "step_toward",
    "time_until",
    "to_dot",
    "to_json_value",
]
