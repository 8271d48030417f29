"""`firedevs devs dot` and `firedevs devs trace`: the structure and the trace of a user's model.

The model is named as ``MODULE:FACTORY``: ``MODULE`` an importable module (``mypackage.models``)
or the path of a Python file (``examples/gpt.py``), ``FACTORY`` a callable in it, taking no
argument, that returns the model (``build``, or ``Models.build`` for an attribute of an attribute).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import inspect
import sys
import traceback
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import IO

from firedevs.devs import FileFormat, Model, OutputWriter, Simulator, TraceKind, TraceWriter, to_dot
from firedevs.errors import FiredevsError, InvalidInputError, SimulationError

_TARGET_HELP = "the model: MODULE:FACTORY, MODULE a module name or a .py file, FACTORY a callable returning a model"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `devs` command and its sub-commands."""
    devs = subparsers.add_parser("devs", help="tools for any DEVS model: its structure, its trace")
    tools = devs.add_subparsers(dest="tool", required=True)

    dot = tools.add_parser(
        "dot",
        help="the structure of a model as Graphviz DOT text",
        description="Print (or write) the model's hierarchy, ports and couplings as Graphviz DOT text; "
        "render it with `dot -Tsvg model.dot -o model.svg`.",
    )
    dot.add_argument("target", metavar="MODULE:FACTORY", help=_TARGET_HELP)
    dot.add_argument("--out", type=Path, metavar="FILE", help="write the DOT text to this file (default: standard output)")
    dot.set_defaults(func=_run_dot)

    trace = tools.add_parser(
        "trace",
        help="simulate a model and stream its trace as JSON Lines or CSV",
        description="Simulate the model up to --until and write one line per output and transition "
        "(time, step, kind, model, detail) as it happens; values that JSON cannot hold are written as "
        "their repr. If the simulation fails (the kernel refuses a step, or the model's own code raises: "
        "then the message names the model, the time and the line), the file holds the trace up to the "
        "failure and the command exits with status 2.",
    )
    trace.add_argument("target", metavar="MODULE:FACTORY", help=_TARGET_HELP)
    trace.add_argument("--until", type=float, required=True, metavar="TIME", help="simulated time to stop at (events at it included)")
    trace.add_argument(
        "--model",
        action="append",
        dest="models",
        metavar="PATTERN",
        help="keep only the models whose dotted path matches this glob, and those below them (repeatable)",
    )
    trace.add_argument(
        "--kind",
        action="append",
        dest="kinds",
        type=TraceKind,
        choices=list(TraceKind),
        metavar="{" + ",".join(kind.value for kind in TraceKind) + "}",
        help="keep only this kind of record (repeatable)",
    )
    trace.add_argument(
        "--format",
        type=FileFormat,
        choices=list(FileFormat),
        default=FileFormat.JSONL,
        metavar="{jsonl,csv}",
        help="file format (default: jsonl)",
    )
    trace.add_argument("--out", type=Path, metavar="FILE", help="write the trace to this file (default: standard output)")
    trace.add_argument("--outputs", type=Path, metavar="FILE", help="also write the root model's outputs to this file")
    trace.set_defaults(func=_run_trace)


def load_model(target: str) -> Model:
    """The model that ``MODULE:FACTORY`` names (see the module documentation)."""
    module_name, colon, factory_name = target.rpartition(":")
    if not colon or not module_name or not factory_name:
        raise InvalidInputError(f"model {target!r}: expected MODULE:FACTORY, e.g. examples/gpt.py:build")
    module = _import(module_name)
    factory: object = module
    for attribute in factory_name.split("."):
        try:
            factory = getattr(factory, attribute)
        except AttributeError:
            raise InvalidInputError(f"model {target!r}: {module_name} has no {factory_name!r}") from None
    if not callable(factory):
        raise InvalidInputError(f"model {target!r}: {factory_name!r} is not callable")
    try:
        inspect.signature(factory).bind()
    except TypeError:
        raise InvalidInputError(
            f"model {target!r}: {factory_name} cannot be called without arguments; give a factory that takes none"
        ) from None
    except ValueError:
        pass  # a built-in without a signature: calling it will tell
    try:
        model = factory()
    except (FiredevsError, MemoryError):
        raise  # said as they are (a ModelError of the building names its model)
    except Exception as error:
        raise InvalidInputError(f"model {target!r}: {factory_name}() raised {_described(error)}") from error
    if not isinstance(model, Model):
        raise InvalidInputError(f"model {target!r}: {factory_name}() returned {model!r}, not a DEVS model")
    return model


def _import(module_name: str) -> ModuleType:
    if module_name.endswith(".py") or "/" in module_name or "\\" in module_name:
        return _import_file(Path(module_name))
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as error:
        if error.name == module_name or module_name.startswith(f"{error.name}."):
            raise InvalidInputError(f"no module named {module_name!r} (give a module name or a .py file)") from None
        raise  # the module was found, and one of its own imports failed: the user's traceback says which


def _import_file(path: Path) -> ModuleType:
    if not path.is_file():
        raise InvalidInputError(f"no Python file {str(path)!r}")
    # Registered under a name of its own before it runs, as a module must be for dataclasses
    # and pickling to find it; a name no real module has, so that none is shadowed.
    name = f"_firedevs_model_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise InvalidInputError(f"{str(path)!r} cannot be imported as a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def _write_text(path: Path | None, write: Callable[[IO[str]], object]) -> None:
    """Run ``write`` on the file at ``path`` (created) or on standard output."""
    if path is None:
        write(sys.stdout)
        return
    try:
        stream = path.open("w", encoding="utf-8", newline="")
    except OSError as error:
        raise InvalidInputError(f"cannot write {str(path)!r}: {error.strerror}") from None
    with stream:
        write(stream)


def _run_dot(args: argparse.Namespace) -> int:
    text = to_dot(load_model(args.target))
    _write_text(args.out, lambda stream: stream.write(text))
    return 0


def _run_trace(args: argparse.Namespace) -> int:
    if not args.until == args.until:
        raise InvalidInputError("--until must be a time, got nan")
    model = load_model(args.target)

    def simulate(stream: IO[str]) -> None:
        with TraceWriter(stream, file_format=args.format, models=args.models, kinds=args.kinds) as trace:
            simulator = None
            try:
                simulator = Simulator(model, tracer=trace)
                simulator.run(until=args.until)
            except (FiredevsError, MemoryError):
                raise  # the kernel's own refusals say what and when
            except Exception as error:
                # The user's model raised: status 2 with what a reader needs (the model, the time,
                # the line), as for the kernel's errors, rather than a traceback with status 1.
                time = 0.0 if simulator is None else simulator.time  # the initial time advances: at the start
                raiser = _raising_model(error)
                who = f"model {raiser.path!r}" if raiser is not None else f"the simulation of {model.name!r}"
                raise SimulationError(f"{who} raised {_described(error, time)}") from error
        if args.outputs is not None:
            _write_text(args.outputs, lambda out: _write_outputs(out, args.format, simulator))

    _write_text(args.out, simulate)
    return 0


def _write_outputs(stream: IO[str], file_format: FileFormat, simulator: Simulator) -> None:
    with OutputWriter(stream, file_format=file_format) as outputs:
        for event in simulator.outputs:
            outputs(event)


def _described(error: BaseException, time: float | None = None) -> str:
    """``error``'s type, the simulated ``time``, its message and where it was raised (file:line)."""
    where = traceback.extract_tb(error.__traceback__)[-1]
    at = "" if time is None else f" at time {time}"
    return f"{type(error).__name__}{at}: {error} ({where.filename}:{where.lineno}, in {where.name})"


def _raising_model(error: BaseException) -> Model | None:
    """The model whose method raised ``error``: the innermost frame of its traceback whose ``self``
    is a model (a closed model's component rather than the closed model), None if there is none
    (a tracer or writer raised)."""
    raiser = None
    frames = error.__traceback__
    while frames is not None:
        owner = frames.tb_frame.f_locals.get("self")
        if isinstance(owner, Model):
            raiser = owner
        frames = frames.tb_next
    return raiser
