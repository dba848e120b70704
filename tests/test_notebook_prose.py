"""What a notebook may say and point at: it ends with its computed findings table, cites nothing
outside the repository, and reads PPBOOK_FAST only through ``ppbook.studies.fast_mode``."""

from __future__ import annotations

import importlib
import importlib.util
import json
import re
from pathlib import Path

import pytest

from ppbook import lessons

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("[0-9][0-9]_*.ipynb"))


def _cells(path):
    return [(c["cell_type"], "".join(c["source"])) for c in json.loads(path.read_text())["cells"]]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_ends_with_its_computed_findings(path):
    number = path.name[:2]
    code = [s for kind, s in _cells(path) if kind == "code"]
    module = f"n{number}_{path.stem[3:]}"
    if importlib.util.find_spec(f"ppbook.lessons.{module}") is not None:
        # the lesson module of the claim protocol: its findings(...) is the last cell
        assert callable(getattr(importlib.import_module(f"ppbook.lessons.{module}"), "findings", None))
        assert re.search(rf"\b(n{number}|{module})\.findings\(", code[-1]), \
            f"{path.name}: the last code cell must show {module}.findings(...)"
        return
    assert hasattr(lessons, f"findings_{number}"), f"ppbook.lessons has no findings_{number}"
    assert f"lessons.findings_{number}(" in code[-1] and "findings_table" in code[-1], \
        f"{path.name}: the last code cell must show pp.findings_table(lessons.findings_{number}(...))"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_points_nowhere_outside_the_repository(path):
    text = "\n".join(s for _, s in _cells(path))
    for pattern in (r"FACTS(\.md)?", r"\.\./shared", r"shared/", r"/work/", r"/home/", r"/tmp/"):
        assert not re.search(pattern, text), f"{path.name} mentions {pattern!r}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_fast_mode_is_read_one_way(path):
    text = "\n".join(s for kind, s in _cells(path) if kind == "code")
    assert "os.environ" not in text and "getenv" not in text, \
        f"{path.name}: read the fast mode with ppbook.studies.fast_mode()"
