"""Every notebook is committed without outputs and executes with no error output.

An exception inside an ipywidgets callback does not fail ``nbconvert --execute`` (the traceback
lands in an Output widget), so the executed notebook's widget state is searched for error
outputs too.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import time
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("[0-9][0-9]_*.ipynb"))
IDS = [p.stem for p in NOTEBOOKS]


def test_every_numbered_notebook_is_here():
    numbers = {p.name[:2] for p in NOTEBOOKS}
    assert {"00", "01", "02"} <= numbers, f"missing notebooks; found {sorted(numbers)}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_committed_without_outputs(path):
    nb = json.loads(path.read_text())
    dirty = [i for i, c in enumerate(nb["cells"])
             if c["cell_type"] == "code" and (c.get("outputs") or c.get("execution_count"))]
    assert not dirty, f"{path.name}: code cells {dirty} carry outputs; clear them before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_imports_the_package_not_paths(path):
    source = "\n".join("".join(c["source"]) for c in json.loads(path.read_text())["cells"]
                       if c["cell_type"] == "code")
    assert "import ppbook as pp" in source
    assert "sys.path" not in source


def _errors_in(outputs):
    return [o for o in outputs if o.get("output_type") == "error"
            or (o.get("name") == "stderr" and "Traceback" in "".join(o.get("text", "")))]


def _execute(path, monkeypatch):
    """Execute the notebook at ``path``; returns (notebook, seconds)."""
    import nbformat                      # imported here: jsonschema's import costs every
    from nbclient import NotebookClient  # worker seconds at collection, notebook tests or not

    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    monkeypatch.setenv("PPBOOK_FAST", os.environ.get("PPBOOK_FAST", "1"))
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", store_widget_state=True,
                            resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    return nb, time.perf_counter() - start


def _error_outputs(nb):
    errors = [(i, e) for i, c in enumerate(nb.cells) if c.cell_type == "code"
              for e in _errors_in(c.get("outputs", []))]
    state = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {})
    for model in state.get("state", {}).values():
        errors += [("widget", e) for e in _errors_in(model.get("state", {}).get("outputs", []))]
    return errors


def _chromium_installed():
    return Path(shutil.which("chromium") or "/usr/bin/chromium").exists()


@pytest.mark.notebook
@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_executes_without_errors(path, monkeypatch):
    """The teacher's copy runs with no error output. Where Debian's Chromium is installed
    (always in CI), tests/test_browser.py runs every cell of it in JupyterLab instead: the
    student copy, then the teacher's solutions and their grading cells (equivalent, by
    :func:`test_no_cell_but_its_grading_cell_uses_a_solution`); this runs it with nbclient on a
    machine without Chromium."""
    if _chromium_installed():
        pytest.skip("the teacher's cells run in JupyterLab (tests/test_browser.py, same assertion)")
    nb, elapsed = _execute(path, monkeypatch)
    errors = _error_outputs(nb)
    assert not errors, f"{path.name}: error outputs {errors[:3]}"
    print(f"{path.name}: executed in {elapsed:.1f} s")


EXERCISED = [p for p in NOTEBOOKS if "exercises.check(" in p.read_text()]


def test_every_notebook_from_01_has_its_exercises():
    from ppbook import exercises

    for path in NOTEBOOKS[1:]:
        text = path.read_text()
        for name in exercises.list_exercises(path.name[:2]):
            assert f"exercises.check('{name}'" in text and "### BEGIN SOLUTION" in text, \
                f"{path.name} lacks the exercise {name}"


@pytest.mark.notebook
@pytest.mark.parametrize("path", EXERCISED, ids=[p.stem for p in EXERCISED])
def test_the_student_copy_executes_and_reports_not_done(path, monkeypatch, tmp_path):
    """The released copy (solutions replaced by a stub) runs with no error output, and every
    grading cell says "not done yet". Where Debian's Chromium is installed (always in CI),
    tests/test_browser.py runs the student copies in JupyterLab, where a student opens them,
    with the same two assertions; this executes them with nbclient on a machine without it."""
    from ppbook.exercises.release import release_notebook

    if _chromium_installed():
        pytest.skip("the student copy runs in JupyterLab (tests/test_browser.py, same assertions)")

    copy = release_notebook(path, tmp_path)
    nb, _ = _execute(copy, monkeypatch)
    assert not _error_outputs(nb), f"student copy of {path.name}: {_error_outputs(nb)[:3]}"
    graded = [c for c in nb.cells if c.cell_type == "code" and "exercises.check(" in c.source]
    assert graded and all("not done" in str(c.outputs) for c in graded)


def _defined_functions(source):
    return {node.name for node in ast.parse(source).body
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}


@pytest.mark.parametrize("path", EXERCISED, ids=[p.stem for p in EXERCISED])
def test_no_cell_but_its_grading_cell_uses_a_solution(path):
    """Running a notebook's student copy and then its solution cells and grading cells is
    running the teacher's copy (what lets tests/test_browser.py do both in one Run All): every
    solution block lies inside a function the cell defines, and no other cell names that
    function except a grading cell (``exercises.check(``)."""
    from ppbook.exercises.release import BEGIN

    cells = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]
             if c["cell_type"] == "code"]
    solutions = [s for s in cells if BEGIN in s]
    assert solutions, f"{path.name} calls exercises.check but has no solution block"
    for source in solutions:
        defined = _defined_functions(source)
        outside = [line for line in source.split("\n") if line.strip() == BEGIN
                   and not line.startswith((" ", "\t"))]
        assert defined and not outside, (
            f"{path.name}: a solution block must lie inside a function the cell defines")
        for other in cells:
            if other is source or "exercises.check(" in other:
                continue
            used = {n.id for n in ast.walk(ast.parse(other)) if isinstance(n, ast.Name)}
            assert not defined & used, (f"{path.name}: a cell other than the grading cell uses "
                                        f"the solution {sorted(defined & used)}")
