"""Every notebook is committed without outputs and executes with no error output.

An exception inside an ipywidgets callback does not fail ``nbconvert --execute`` (the traceback
lands in an Output widget), so the executed notebook's widget state is searched for error
outputs too.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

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


@pytest.mark.notebook
@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_executes_without_errors(path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    monkeypatch.setenv("PPBOOK_FAST", os.environ.get("PPBOOK_FAST", "1"))
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", store_widget_state=True,
                            resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - start
    errors = [(i, e) for i, c in enumerate(nb.cells) if c.cell_type == "code"
              for e in _errors_in(c.get("outputs", []))]
    state = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {})
    for model in state.get("state", {}).values():
        errors += [("widget", e) for e in _errors_in(model.get("state", {}).get("outputs", []))]
    assert not errors, f"{path.name}: error outputs {errors[:3]}"
    print(f"{path.name}: executed in {elapsed:.1f} s")
