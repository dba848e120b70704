"""The package as a user meets it: a light import, every public name resolves, errors are ppbook's."""

from __future__ import annotations

import subprocess
import sys

import pytest

import ppbook as pp

HEAVY = ("numpy", "scipy", "matplotlib", "pandas", "numba", "control", "ipywidgets")


def test_import_is_light():
    code = "import sys, ppbook; print(','.join(m for m in %r if m in sys.modules))" % (HEAVY,)
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert loaded == "", f"import ppbook loaded {loaded}"


@pytest.mark.parametrize("name", pp.__all__)
def test_every_public_name_resolves(name):
    assert getattr(pp, name) is not None


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute"):
        pp.not_a_ppbook_name


def test_error_hierarchy():
    assert issubclass(pp.PPBookError, ValueError)
    assert issubclass(pp.PPBookFileNotFoundError, FileNotFoundError)
    assert issubclass(pp.PPBookFileNotFoundError, pp.PPBookError)
    for error in (pp.NoPathError, pp.PlanningError, pp.ParameterError, pp.MapFormatError):
        assert issubclass(error, pp.PPBookError)


@pytest.mark.parametrize("call, fragment", [
    (lambda: pp.load_map("no_such_map"), "default"),
    (lambda: pp.plan_grid([[False]], (0, 0), (1, 1), algorithm="dijkstra"), "lazy_theta_star"),
    (lambda: pp.interpolate([[0.0, 0.0]]), "two"),
    (lambda: pp.simulate([[0, 0], [1, 0]], lookahead=float("nan")), "lookahead"),
    (lambda: pp.simulate([[0, 0], [1, 0]], controller="mpc"), "pure_pursuit"),
    (lambda: pp.simulate([[0, 0], [1, 0]], no_such_parameter=1), "no_such_parameter"),
])
def test_bad_input_names_the_problem(call, fragment):
    with pytest.raises(pp.PPBookError) as info:
        call()
    assert fragment in str(info.value)


def test_atomic_write_keeps_the_old_file_when_the_writer_fails(tmp_path):
    from ppbook.files import atomic_write

    target = tmp_path / "sub" / "params.yaml"
    atomic_write(target, lambda tmp: tmp.write_text("old"))

    def failing(tmp):
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(target, failing)
    assert target.read_text() == "old"
    assert [p.name for p in target.parent.iterdir()] == ["params.yaml"]  # no temp file left


def test_readme_gives_the_two_commands_and_ci_runs_the_test_one():
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    readme = (repo / "README.md").read_text()
    lines = readme.splitlines()
    commands = {}
    for marker in ("<!-- lab-command -->", "<!-- test-command -->"):
        i = lines.index(marker)
        commands[marker] = next(line for line in lines[i + 1:] if not line.startswith("```"))
    assert "jupyter lab notebooks/" in commands["<!-- lab-command -->"]
    assert commands["<!-- test-command -->"].endswith("-m pytest")
    assert "<!-- test-command -->" in (repo / ".ci" / "run").read_text()
