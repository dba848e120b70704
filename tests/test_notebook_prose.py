"""What a notebook may say and point at: it ends with its computed findings table, cites nothing
outside the repository, and reads PPBOOK_FAST only through ``ppbook.lessons.fast_mode``."""

from __future__ import annotations

import importlib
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
    """The last code cell shows ``lessons.nXX_<stem>.findings(...)``; the module declares CLAIMS."""
    module_name = f"n{path.stem}"
    module = importlib.import_module(f"ppbook.lessons.{module_name}")
    assert module.CLAIMS and all(isinstance(c, lessons.Claim) for c in module.CLAIMS)
    code = [s for kind, s in _cells(path) if kind == "code"]
    assert any(module_name in cell for cell in code), f"{path.name} never imports {module_name}"
    alias = re.search(rf"{module_name} as (\w+)", "\n".join(code))
    names = {module_name} | ({alias.group(1)} if alias else set())
    assert any(f"{name}.findings(" in code[-1] for name in names), \
        f"{path.name}: the last code cell must show lessons.{module_name}.findings(...)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_points_nowhere_outside_the_repository(path):
    text = "\n".join(s for _, s in _cells(path))
    for pattern in (r"FACTS(\.md)?", r"\.\./shared", r"shared/", r"/work/", r"/home/", r"/tmp/"):
        assert not re.search(pattern, text), f"{path.name} mentions {pattern!r}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_fast_mode_is_read_one_way(path):
    text = "\n".join(s for kind, s in _cells(path) if kind == "code")
    assert "os.environ" not in text and "getenv" not in text, \
        f"{path.name}: read the fast mode with ppbook.lessons.fast_mode()"
