"""`firedevs devs dot` and `firedevs devs trace` through the dispatcher, on models named MODULE:FACTORY."""

from __future__ import annotations

import json
import math
import textwrap
from pathlib import Path

import pytest

from firedevs.cli import main
from firedevs.devs import to_dot
from tests.devs.models import PIPELINE_TRACE, nested

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_dot_of_a_factory_in_an_importable_module(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["devs", "dot", "tests.devs.models:nested"]) == 0
    assert capsys.readouterr().out == to_dot(nested())


def test_dot_of_a_factory_in_a_python_file_to_a_file(tmp_path: Path) -> None:
    out = tmp_path / "efp.dot"
    assert main(["devs", "dot", f"{EXAMPLES / 'gpt.py'}:build", "--out", str(out)]) == 0
    # The structure printed by the tools example, checked by hand when committed.
    golden = (EXAMPLES / "gpt_tools.out").read_text(encoding="utf-8")
    assert out.read_text(encoding="utf-8") == golden[golden.index("digraph {") :]


def test_a_file_with_dataclasses_imports_and_a_dotted_factory_resolves(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # dataclasses look their module up in sys.modules: a file run without registering it fails here.
    (tmp_path / "models.py").write_text(
        textwrap.dedent(
            """
            from __future__ import annotations
            import dataclasses
            from typing import ClassVar
            from tests.devs.models import Generator

            @dataclasses.dataclass(frozen=True)
            class Settings:
                count: ClassVar[int] = 2
                period: float = 0.5

            class Factories:
                @staticmethod
                def build():
                    return Generator("gen", period=Settings().period, count=Settings.count)
            """
        ),
        encoding="utf-8",
    )
    assert main(["devs", "trace", f"{tmp_path / 'models.py'}:Factories.build", "--until", "10"]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    # By hand: outputs 0 at 0.5 and 1 at 1.0, then passive.
    assert [(r["time"], r["kind"], r["detail"]) for r in lines] == [
        (0.5, "output", ["out", [0]]),
        (0.5, "internal", [1, 0.5]),
        (1.0, "output", ["out", [1]]),
        (1.0, "internal", [2, 0.5]),
    ]


def test_trace_with_filters_and_outputs_to_files(tmp_path: Path) -> None:
    trace, outputs = tmp_path / "trace.jsonl", tmp_path / "outputs.csv"
    arguments = ["devs", "trace", "tests.devs.models:pipeline", "--until", "2", "--kind", "output",
                 "--kind", "external", "--model", "*.rec", "--out", str(trace)]
    assert main(arguments) == 0
    written = [json.loads(line) for line in trace.read_text(encoding="utf-8").splitlines()]
    assert written == [
        r for r in PIPELINE_TRACE if r["time"] <= 2 and r["kind"] in ("output", "external") and r["model"] == "top.sub.rec"
    ]
    assert main([*arguments[:-2], "--format", "csv", "--out", str(trace), "--outputs", str(outputs)]) == 0
    assert trace.read_text(encoding="utf-8").splitlines()[0] == "time,step,kind,model,detail"
    assert outputs.read_text(encoding="utf-8") == "time,port,value\n1.5,out,0\n"  # 2.5 is past --until


def test_a_failing_simulation_exits_2_and_keeps_the_trace_up_to_the_failure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "broken.py").write_text(
        textwrap.dedent(
            """
            from firedevs.devs import Atomic

            class Countdown(Atomic):
                def ta(self, s):
                    return 1.0 if s > 0 else -1.0  # a negative time advance once it reaches 0
                def delta_int(self, s):
                    return s - 1

            def build():
                return Countdown("countdown", 2)
            """
        ),
        encoding="utf-8",
    )
    trace = tmp_path / "trace.jsonl"
    assert main(["devs", "trace", f"{tmp_path / 'broken.py'}:build", "--until", "5", "--out", str(trace)]) == 2
    assert "ta returned -1.0" in capsys.readouterr().err
    assert [json.loads(line)["detail"] for line in trace.read_text(encoding="utf-8").splitlines()] == [1, 0]


def test_an_exception_in_the_users_model_exits_2_naming_the_model_the_time_and_the_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """docs/kernel.md and the help promise status 2 when the simulation fails. Caught: a command
    that lets the model's ZeroDivisionError out as a traceback (status 1, nothing said about the
    model or the time), and one that names the root model, not the atomic model whose code raised."""
    (tmp_path / "boom.py").write_text(
        textwrap.dedent(
            """
            from firedevs.devs import Atomic, Coupled, OutPort

            class Boom(Atomic):
                out = OutPort(int)
                def ta(self, s):
                    return 1.5
                def output(self, s):
                    return {self.out: [s]}
                def delta_int(self, s):
                    return s + 1 // (1 - s)  # 1 at 1.5, then division by zero at 3.0

            def build():
                top = Coupled("top")
                top.add_component(Boom("boom", 0))
                return top
            """
        ),
        encoding="utf-8",
    )
    trace = tmp_path / "trace.jsonl"
    assert main(["devs", "trace", f"{tmp_path / 'boom.py'}:build", "--until", "10", "--out", str(trace)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("firedevs: error: ") and "Traceback" not in err
    assert "model 'top.boom' raised ZeroDivisionError at time 3.0: integer division or modulo by zero" in err
    assert f"({tmp_path / 'boom.py'}:11, in delta_int)" in err
    # The trace up to the failure: the two outputs and the first internal transition, by hand.
    assert [(r["time"], r["kind"], r["detail"]) for r in map(json.loads, trace.read_text(encoding="utf-8").splitlines())] == [
        (1.5, "output", ["out", [0]]),
        (1.5, "internal", 1),
        (3.0, "output", ["out", [1]]),
    ]


def test_an_exception_in_a_closed_component_names_the_component(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Caught: naming the closed model (an atomic model to the simulator) rather than its component."""
    (tmp_path / "closed.py").write_text(
        textwrap.dedent(
            """
            from firedevs.devs import Atomic, Coupled, close

            class Boom(Atomic):
                def ta(self, s):
                    return 1.0
                def delta_int(self, s):
                    raise ValueError("no next state")

            def build():
                inner = Coupled("inner")
                inner.add_component(Boom("boom", 0))
                return close(inner)
            """
        ),
        encoding="utf-8",
    )
    assert main(["devs", "trace", f"{tmp_path / 'closed.py'}:build", "--until", "10"]) == 2
    assert "model 'inner.boom' raised ValueError at time 1.0: no next state" in capsys.readouterr().err


@pytest.mark.parametrize("tool", [["dot"], ["trace", "--until", "1"]])
def test_a_factory_that_raises_exits_2_naming_the_factory(tool: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A factory that raises is a bad MODULE:FACTORY (docs/kernel.md). Caught: a command that lets
    the factory's KeyError out as a traceback with status 1."""
    (tmp_path / "factory.py").write_text("def build():\n    return {}['model']\n", encoding="utf-8")
    target = f"{tmp_path / 'factory.py'}:build"
    assert main(["devs", tool[0], target, *tool[1:]]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"model {target!r}: build() raised KeyError: 'model' ({tmp_path / 'factory.py'}:2, in build)" in captured.err


@pytest.mark.parametrize(
    ("target", "message"),
    [
        ("examples/gpt.py", "expected MODULE:FACTORY"),
        (":build", "expected MODULE:FACTORY"),
        ("no_such_module_xyz:build", "no module named 'no_such_module_xyz'"),
        ("tests.devs.no_such_module:build", "no module named 'tests.devs.no_such_module'"),
        ("no/such/file.py:build", "no Python file 'no/such/file.py'"),
        ("tests.devs.models:no_such_factory", "has no 'no_such_factory'"),
        ("tests.devs.models:PIPELINE", "has no 'PIPELINE'"),  # the name whole, not a prefix of PIPELINE_TRACE
        ("tests.devs.models:Generator.__doc__", "is not callable"),
        ("tests.devs.models:Generator", "cannot be called without arguments"),
        ("fractions:Fraction", "returned Fraction(0, 1)"),
    ],
)
def test_bad_targets_exit_2_with_a_clear_message(target: str, message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["devs", "dot", target]) == 2
    captured = capsys.readouterr()
    assert message in captured.err and captured.out == ""


def test_a_failing_import_inside_the_users_module_is_not_passed_off_as_a_missing_module(tmp_path: Path) -> None:
    (tmp_path / "needs.py").write_text("import no_such_dependency_xyz\n", encoding="utf-8")
    with pytest.raises(ModuleNotFoundError, match="no_such_dependency_xyz"):
        main(["devs", "dot", f"{tmp_path / 'needs.py'}:build"])


def test_bad_options_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = "tests.devs.models:pipeline"
    with pytest.raises(SystemExit) as exit_info:
        main(["devs", "trace", target, "--until", "1", "--kind", "outputs"])
    assert exit_info.value.code == 2
    with pytest.raises(SystemExit) as exit_info:
        main(["devs", "trace", target])  # --until is required: a model may never go passive
    assert exit_info.value.code == 2
    capsys.readouterr()
    assert main(["devs", "trace", target, "--until", str(math.nan)]) == 2
    assert "--until must be a time" in capsys.readouterr().err
    assert main(["devs", "dot", target, "--out", str(tmp_path / "no" / "such" / "dir.dot")]) == 2
    assert "cannot write" in capsys.readouterr().err
