"""The `firedevs` command line: one sub-command per module, each adding its own parser."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from firedevs import __version__
from firedevs.errors import FiredevsError

# Each module defines `register(subparsers)`; its parsers set `func(args) -> int`.
_COMMAND_MODULES = (
    "firedevs.cli.bench",
    "firedevs.cli.devs_commands",
    "firedevs.cli.fire_commands",
    "firedevs.cli.forest_commands",
    "firedevs.cli.ensemble_commands",
    "firedevs.cli.view_commands",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="firedevs",
        description="Parallel DEVS simulation, closure under coupling, and cellular-DEVS wildfire spread.",
    )
    parser.add_argument("--version", action="version", version=f"firedevs {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True)
    for module_name in _COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except FiredevsError as error:
        print(f"firedevs: error: {error}", file=sys.stderr)
        return 2
    except MemoryError:
        print("firedevs: error: not enough memory for this model (try a smaller grid)", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader (`| head`) left: say nothing more, and keep Python from failing on exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as error:  # after BrokenPipeError, an OSError too
        if error.filename is None:
            raise
        # A path given on the command line or in a file that the system refuses to look at (a name too long,
        # a symbolic link loop): the path and the system's reason, not a traceback.
        print(f"firedevs: error: {error.filename}: {error.strerror or error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
