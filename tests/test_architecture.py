"""The package's layers: the kernel knows no fire science, the fire science knows no kernel. And the tests' own:
no test module imports another (what tests share lives in helper modules and conftest.py)."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest


def _modules_loaded_by(module: str) -> list[str]:
    code = f"import json, sys, {module}; print(json.dumps(sorted(sys.modules)))"
    return json.loads(subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout)


@pytest.mark.parametrize(
    ("module", "forbidden"),
    [
        ("firedevs.devs", ("firedevs.fire", "firedevs.forest", "numpy", "numba", "rasterio")),
        ("firedevs.fire", ("firedevs.devs", "firedevs.forest")),
    ],
)
def test_layer_imports_nothing_from_the_other(module: str, forbidden: tuple[str, ...]) -> None:
    loaded = _modules_loaded_by(module)
    assert [name for name in loaded if name.startswith(forbidden)] == []


TESTS = Path(__file__).resolve().parent


def _test_modules_imported(source: str, module: str) -> list[str]:
    """The test modules (``test_*``) that ``source``, the text of the dotted ``module`` under tests/, imports,
    at any depth in it (inside functions too), relative imports resolved."""
    package = module.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            anchor = package[: len(package) - node.level + 1] if node.level else []
            base = ".".join([*anchor, node.module] if node.module else anchor)
            names = [base, *(f"{base}.{alias.name}" for alias in node.names)]
        else:
            continue
        found += [name for name in names if name.split(".")[-1].startswith("test_")]
    return found


def test_no_test_module_imports_another() -> None:
    """Catches a test module reaching into another for a fixture or helper (as tests/cli did into
    tests/devs/test_dot.py): it runs the other's module-level code and ties both to its private names."""
    offenders = {}
    for path in sorted(TESTS.rglob("*.py")):
        module = ".".join(path.relative_to(TESTS.parent).with_suffix("").parts)
        if imported := _test_modules_imported(path.read_text(encoding="utf-8"), module):
            offenders[module] = imported
    assert offenders == {}


def test_the_import_check_sees_every_form() -> None:
    module = "tests.forest.test_here"
    assert _test_modules_imported("from .test_other import helper", module) == ["tests.forest.test_other"]
    assert _test_modules_imported("from . import test_other as other", module) == ["tests.forest.test_other"]
    assert _test_modules_imported("from ..gis.test_vectors import _write", module) == ["tests.gis.test_vectors"]
    assert _test_modules_imported("def f():\n    import tests.devs.test_dot", module) == ["tests.devs.test_dot"]
    assert _test_modules_imported("from tests.forest import oracle, landscapes", module) == []
