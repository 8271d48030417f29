"""The checks a scenario document's readers share: the scenario's own (`firedevs.forest.scenario`) and a
FARSITE project's (`firedevs.forest.farsite_project`).

Each failure is a `ScenarioError` naming the key at fault in the file's terms ("[grid] rows",
"[[ignition]] 2: row"), and the value at fault in TOML's words.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, NoReturn

from firedevs.errors import ScenarioError
from firedevs.fire import FireInputError, Neighbourhood, neighbourhood_of

TOML_TYPE_NAMES = {bool: "a boolean", int: "an integer", float: "a float", str: "a string", list: "an array",
                   tuple: "an array", dict: "a table"}  # fmt: skip


def fail(where: str, message: str) -> NoReturn:
    """Raise the `ScenarioError` "where: message"."""
    raise ScenarioError(f"{where}: {message}")


def describe(value: object) -> str:
    """A value and its type in TOML's words: "'12' (a string)"."""
    kind = next((name for kind, name in TOML_TYPE_NAMES.items() if type(value) is kind), type(value).__name__)
    return f"{value!r} ({kind})"


def reason(error: FireInputError) -> str:
    """The fire package's message without its own argument prefix, to be restated with the scenario key."""
    return str(error).removeprefix(f"{error.argument}: ")


def check_keys(where: str, table: Mapping[str, Any], required: tuple[str, ...], optional: tuple[str, ...]) -> None:
    """The table at `where` has every `required` key, and no key that is neither required nor `optional`."""
    unknown = [key for key in table if key not in required + optional]
    if unknown:
        expected = ", ".join(required + optional)
        fail(where, f"unknown key{'s' * (len(unknown) > 1)} {', '.join(map(repr, unknown))} (expected: {expected})")
    missing = [key for key in required if key not in table]
    if missing:
        fail(where, f"missing key{'s' * (len(missing) > 1)} {', '.join(map(repr, missing))}")


def choice(where: str, value: object, choices: tuple[str, ...]) -> str:
    """`value`, a string among `choices`."""
    if not isinstance(value, str) or value not in choices:
        fail(where, f"must be one of {', '.join(map(repr, choices))}, got {describe(value)}")
    return value


def file_path(where: str, value: object, base_dir: Path) -> Path:
    """The path a non-empty string names, a relative one taken from `base_dir` (``~`` expanded)."""
    if not isinstance(value, str) or not value:
        fail(where, f"must be a file path (a string), got {describe(value)}")
    return base_dir / Path(value).expanduser()


def neighbourhood_at(where: str, value: object) -> Neighbourhood:
    """A neighbourhood from its member or its count of cells (`firedevs.fire.neighbourhood_of`), at ``where``."""
    try:
        return neighbourhood_of(value)
    except FireInputError as error:
        fail(where, reason(error))
